//! Landers rest inside a crater bowl (`hopswarm_terrain::Cratered`, the SCI crater's size: R =
//! 7.25 m from Arakawa et al. 2020's D = 14.5 m, d/D = 0.2 after Melosh 1989) on the flat plate at
//! Ryugu-like gravity and on Castalia (data/castalia, exact gravity, spinning): `rest_on` from just
//! above the bowl's surface settles them upright on the bowl's wall or floor, below the original
//! surface, with spikes in contact, and they stay put. (Here rather than in the terrain crate: terrain cannot depend on
//! dynamics.)

use std::sync::Arc;

use hopswarm_asteroid::{Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_dynamics::{is_at_rest, rest_on, spikes_touching, step, Actuation, LanderParams, LanderState};
use hopswarm_terrain::{
    load_castalia_text, Bowl, Cratered, FlatTerrain, MeshTerrain, SiteFrame, Terrain, CASTALIA_DENSITY_KG_M3,
    CASTALIA_SOURCE, CASTALIA_SPIN_PERIOD_S, SIMPLE_CRATER_DEPTH_TO_DIAMETER,
};
use nalgebra::{Point3, Unit, Vector3};

const R_M: f64 = 7.25;

/// Rests a lander on the surface below `from` (cast along `-up`), from 1 mm above it as the world
/// places landers; checks it settled upright on the bowl, then holds still for 100 s.
fn rest_in_bowl(t: &Cratered, from: Point3<f64>, up: &Unit<Vector3<f64>>, params: &LanderParams) -> LanderState {
    let hit = t.surface_along(&from, &-*up, 100.0).expect("the bowl below");
    assert!(t.bowl().cavity_m(&hit.point).abs() < 1e-9, "lands on the bowl, not the original ground");
    let s = rest_on(t, &(hit.point + up.as_ref() * 1e-3), 0.4, params).expect("placed");
    assert!(is_at_rest(&s, params), "at rest: {:?}", s.sleep);
    // Upright on the bowl: body +z along the bowl's normal there, the centre of mass at the
    // spikes' height above it.
    let body_z = s.terrain_from_body.transform_vector(&Vector3::z());
    assert!(body_z.dot(&hit.normal) > 0.99, "upright: {body_z:?} vs {:?}", hit.normal);
    let probe = t.probe(&s.pos_m, 1.0).unwrap();
    assert!((probe.distance_m - params.bottom_tip_depth_m()).abs() < 0.01, "{probe:?}");
    // Below the original surface.
    assert!(t.base().probe(&s.pos_m, 10.0).unwrap().distance_m < params.bottom_tip_depth_m() - 0.05);
    // Stays put, spikes in contact, integrated (sleeping off) for 100 s in the world's 0.1 s ticks.
    let mut awake = *params;
    awake.sleep.enabled = false;
    let mut held = s;
    held.wake();
    let mut touching = 0;
    for _ in 0..1000 {
        let r = step(&mut held, &awake, &Actuation::IDLE, t, 0.1, 20);
        touching = spikes_touching(&r);
    }
    assert!(touching >= 3, "{touching} spikes touch");
    assert!((held.pos_m - s.pos_m).norm() < 1e-4, "drift {:e} m", (held.pos_m - s.pos_m).norm());
    s
}

#[test]
fn landers_rest_in_the_bowl_on_the_plate() {
    let params = LanderParams::default();
    let bowl = Bowl::new(Point3::origin(), Vector3::z(), R_M, SIMPLE_CRATER_DEPTH_TO_DIAMETER).unwrap();
    let t = Cratered::new(Arc::new(FlatTerrain::new(1.3e-4)), bowl);
    for xy in [[0.0, 0.0], [2.0, 1.0], [-3.0, 2.5], [0.5, -4.5]] {
        let s = rest_in_bowl(&t, Point3::new(xy[0], xy[1], 5.0), &Vector3::z_axis(), &params);
        let floor =
            t.bowl().sphere_centre().z - (t.bowl().sphere_radius_m().powi(2) - xy[0].hypot(xy[1]).powi(2)).sqrt();
        println!("plate {xy:?}: centre of mass at z = {:.4} m (bowl surface {floor:.4} m)", s.pos_m.z);
        assert!(s.pos_m.z < 0.0);
    }
}

#[test]
fn landers_rest_in_the_bowl_on_castalia() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path} ({e}): {CASTALIA_SOURCE}"));
    let mesh = load_castalia_text(&text, 1000.0).unwrap();
    let g = Arc::new(Polyhedron::new(&mesh, CASTALIA_DENSITY_KG_M3, GRAVITATIONAL_CONSTANT).unwrap());
    let base = Arc::new(MeshTerrain::new(mesh, g, CASTALIA_SPIN_PERIOD_S).unwrap());
    let params = LanderParams::default();
    let site = SiteFrame::new(base.as_ref(), &Vector3::new(-1.0, 0.2, 0.1)).unwrap();
    // The crater's axis: the surface normal at the site (16 deg off the local vertical there).
    let normal = base.probe(&site.origin(), 1.0).unwrap().normal;
    let bowl = Bowl::new(site.origin(), normal.into_inner(), R_M, SIMPLE_CRATER_DEPTH_TO_DIAMETER).unwrap();
    let t = Cratered::new(base, bowl);
    for xy in [[0.0, 0.0], [2.0, 1.0], [-3.0, 2.0]] {
        let from = site.origin() + site.east().as_ref() * xy[0] + site.north().as_ref() * xy[1] + normal.as_ref() * 5.0;
        let s = rest_in_bowl(&t, from, &normal, &params);
        let depth = -(s.pos_m - site.origin()).dot(&normal);
        println!("castalia {xy:?}: centre of mass {depth:.4} m below the site's tangent plane");
        assert!(depth > 0.5, "{depth}");
    }
}
