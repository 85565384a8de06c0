//! The local-plane fast path (`Terrain::local_plane`) changes nothing beyond rounding: from the
//! same state, a step on a terrain equals (1e-12 relative in position) the same step on a wrapper
//! that forwards everything but `local_plane` (so the step probes the terrain every time), on
//! Castalia (data/castalia, exact gravity, spinning) and on a flat plate with a boulder.
//! The trajectory mixes resting, wheel spin-up, braking (tumbles and hops), a thruster pulse and
//! bounces, so steps run on the plane, leave its ball, and fall back.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use hopswarm_asteroid::{Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_dynamics::{rest_on, step, Actuation, LanderParams, LanderState};
use hopswarm_terrain::{
    load_castalia_text, Boulder, Boulders, FlatTerrain, GravityAt, LocalPlane, MeshTerrain, RayHit, SiteFrame,
    SurfaceProbe, Terrain, CASTALIA_DENSITY_KG_M3, CASTALIA_SOURCE, CASTALIA_SPIN_PERIOD_S,
};
use nalgebra::{Point3, Unit, Vector3};

/// Forwards everything to `inner` except `local_plane` (never a plane), or counts the planes it
/// hands out.
#[derive(Debug)]
struct Wrapped<'a> {
    inner: &'a dyn Terrain,
    planes: bool,
    asked: AtomicUsize,
    given: AtomicUsize,
}

impl<'a> Wrapped<'a> {
    fn new(inner: &'a dyn Terrain, planes: bool) -> Wrapped<'a> {
        Wrapped { inner, planes, asked: AtomicUsize::new(0), given: AtomicUsize::new(0) }
    }
}

impl Terrain for Wrapped<'_> {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        self.inner.probe(p, max_dist_m)
    }
    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        self.inner.gravity(p)
    }
    fn spin(&self) -> Vector3<f64> {
        self.inner.spin()
    }
    fn effective_gravity(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.inner.effective_gravity(p)
    }
    fn surface_along(&self, origin: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_dist_m: f64) -> Option<RayHit> {
        self.inner.surface_along(origin, dir, max_dist_m)
    }
    fn bounds(&self) -> Option<hopswarm_terrain::Bounds> {
        self.inner.bounds()
    }
    fn local_plane(&self, centre: &Point3<f64>, radius_m: f64) -> Option<LocalPlane> {
        if !self.planes {
            return None;
        }
        self.asked.fetch_add(1, Ordering::Relaxed);
        let plane = self.inner.local_plane(centre, radius_m);
        self.given.fetch_add(usize::from(plane.is_some()), Ordering::Relaxed);
        plane
    }
}

/// Wheel spin-ups, brakes (tumbles and hops), a thruster pulse, on a repeating schedule.
fn lively(k: usize) -> Actuation {
    let mut a = Actuation::IDLE;
    match k % 120 {
        0..=39 => a.wheel_torque_nm = [2e-4, -1e-4, 5e-5],
        40..=49 => a.wheel_torque_nm = [0.01, 0.0, 0.0],
        50..=52 => a.brake = [true; 3],
        60 => a.thruster_on = true,
        70..=79 => a.wheel_torque_nm = [0.0, -0.01, 0.004],
        80..=83 => a.brake = [true; 3],
        _ => a.wheel_torque_nm = [1e-5, 0.0, 0.0],
    }
    a
}

/// Gentle wheel torques (awake, resting and creeping on the ground), then a brake hop and a
/// thruster pulse at the end.
fn gentle(k: usize) -> Actuation {
    let mut a = Actuation::IDLE;
    match k {
        0..=299 => a.wheel_torque_nm = [2e-4 * ((k / 50) as f64 - 2.5), -1e-4, 5e-5],
        300..=309 => a.wheel_torque_nm = [0.01, 0.0, 0.0],
        310..=312 => a.brake = [true; 3],
        330 => a.thruster_on = true,
        _ => a.wheel_torque_nm = [1e-5, 0.0, 0.0],
    }
    a
}

/// Runs `steps` steps of `dt_s` in `substeps` on the plain terrain; before each, the same step on
/// the plane-serving terrain from the same state must land on the same pose. Returns (steps
/// compared while near the ground, planes handed out).
fn compare(
    terrain: &dyn Terrain,
    start: LanderState,
    params: &LanderParams,
    steps: usize,
    actuation: fn(usize) -> Actuation,
) -> (usize, usize) {
    let fast = Wrapped::new(terrain, true);
    let plain = Wrapped::new(terrain, false);
    let (dt_s, substeps) = (0.1, 20);
    let mut s = start;
    let mut max_rel: f64 = 0.0;
    for k in 0..steps {
        let act = actuation(k);
        let mut f = s;
        let rf = step(&mut f, params, &act, &fast, dt_s, substeps);
        let rp = step(&mut s, params, &act, &plain, dt_s, substeps);
        let scale = s.pos_m.coords.norm().max(1.0);
        let rel = (f.pos_m - s.pos_m).norm() / scale;
        max_rel = max_rel.max(rel);
        assert!(rel <= 1e-12, "step {k}: positions differ by {rel:e} relative ({:?} vs {:?})", f.pos_m, s.pos_m);
        assert!((f.vel_m_s - s.vel_m_s).norm() <= 1e-9 * (1.0 + s.vel_m_s.norm()), "step {k}: velocity");
        assert!(f.terrain_from_body.angle_to(&s.terrain_from_body) <= 1e-9, "step {k}: attitude");
        assert_eq!(rf.substeps_run, rp.substeps_run, "step {k}");
        // Keep the compared steps starting from identical inputs (no chaotic accumulation).
        assert_eq!(rf.contacts_touching, rp.contacts_touching, "step {k}");
    }
    let (asked, given) = (fast.asked.into_inner(), fast.given.into_inner());
    println!("{steps} steps: planes asked {asked}, given {given}; max relative position difference {max_rel:e}");
    (asked, given)
}

#[test]
fn castalia_steps_with_and_without_the_plane_agree() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path} ({e}): {CASTALIA_SOURCE}"));
    let mesh = load_castalia_text(&text, 1000.0).unwrap();
    let g = Arc::new(Polyhedron::new(&mesh, CASTALIA_DENSITY_KG_M3, GRAVITATIONAL_CONSTANT).unwrap());
    let t = MeshTerrain::new(mesh, g, CASTALIA_SPIN_PERIOD_S).unwrap();
    let params = LanderParams::default();
    let mut total_given = 0;
    for dir in [Vector3::new(-1.0, 0.2, 0.1), Vector3::new(0.3, 1.0, -0.2)] {
        let site = SiteFrame::new(&t, &dir).unwrap();
        let start = rest_on(&t, &site.from_map([0.0, 0.0], 1.0), 0.3, &params).unwrap();
        let (asked, given) = compare(&t, start, &params, 360, gentle);
        assert!(asked > 100, "the lander stayed near the ground: {asked} steps asked");
        total_given += given;
    }
    assert!(total_given > 100, "the plane served steps: {total_given}");
}

#[test]
fn plate_with_a_boulder_steps_with_and_without_the_plane_agree() {
    let params = LanderParams::default();
    // Starts away from the boulder (planes), beside it (none: it is within reach), on it.
    let b = Boulders::new(vec![Boulder { centre: Point3::new(0.5, 0.0, 0.1), radius_m: 0.2 }]).unwrap();
    let t = FlatTerrain::new(1.62e-3 * 100.0).with_boulders(b);
    let (mut asked, mut given) = (0, 0);
    for x in [-0.6, 0.0, 0.45] {
        let start = rest_on(&t, &Point3::new(x, 0.0, 1.0), 0.0, &params).unwrap();
        let (a, g) = compare(&t, start, &params, 240, lively);
        (asked, given) = (asked + a, given + g);
    }
    assert!(asked > 300 && given > 100 && given < asked, "asked {asked}, given {given}");
}
