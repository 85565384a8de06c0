//! The crater bowl (`Cratered`, a spherical cap removed from the solid) on the flat plate and on
//! Castalia (data/castalia), with the SCI crater's size (D = 14.5 m, Arakawa et al. 2020)
//! and the simple-crater depth d/D = 0.2 (d = 2.9 m; Melosh 1989):
//! - the floor is d below the original surface at the centre, the rim is at the original surface;
//! - far from the bowl the probe (and the local plane) are the base's, bit for bit;
//! - the probe is continuous (1-Lipschitz) across the rim, right in sign everywhere, exact inside
//!   the solid and in the cavity, and a lower bound elsewhere (against brute-force distances to
//!   sampled surface points);
//! - ray casts down into the bowl hit the bowl, and random rays agree (1e-6 m) with a brute-force
//!   march over the members' own distances;
//! - local planes are offered only clear of the bowl, and agree with the probe there.

mod common;

use std::sync::{Arc, OnceLock};

use common::*;
use hopswarm_terrain::{
    Bowl, Cratered, FlatTerrain, MeshTerrain, SiteFrame, Terrain, CASTALIA_SPIN_PERIOD_S,
    SIMPLE_CRATER_DEPTH_TO_DIAMETER,
};
use nalgebra::{Point3, Unit, Vector3};

/// The SCI crater's radius, m (D = 14.5 m, Arakawa et al. 2020, Science 368, 67-71).
const R_M: f64 = 7.25;
/// Its depth with d/D = 0.2, m.
const D_M: f64 = 2.9;

fn flat_cratered() -> Cratered {
    let bowl = Bowl::new(Point3::origin(), Vector3::z(), R_M, SIMPLE_CRATER_DEPTH_TO_DIAMETER).unwrap();
    Cratered::new(Arc::new(FlatTerrain::new(1.3e-4)), bowl)
}

/// Castalia (exact gravity, spinning) with the crater at the site in direction (-1, 0.2, 0.1),
/// its axis the surface normal there (the site's up, the local vertical, is 16 deg off it: on
/// that slope a bowl about the vertical would leave its downhill rim inside R); and a chart at
/// the site whose up is that normal.
fn castalia_cratered() -> (Cratered, SiteFrame) {
    static T: OnceLock<(Cratered, SiteFrame)> = OnceLock::new();
    T.get_or_init(|| {
        let base: Arc<MeshTerrain> = Arc::new(castalia_terrain(CASTALIA_SPIN_PERIOD_S));
        let site = SiteFrame::new(base.as_ref(), &Vector3::new(-1.0, 0.2, 0.1)).unwrap();
        let normal = base.probe(&site.origin(), 1.0).unwrap().normal;
        let slope_deg = normal.dot(&site.up()).acos().to_degrees();
        println!("castalia site: surface normal {slope_deg:.2} deg off the local vertical");
        assert!(slope_deg < 20.0, "slope {slope_deg} deg");
        let bowl = Bowl::new(site.origin(), normal.into_inner(), R_M, SIMPLE_CRATER_DEPTH_TO_DIAMETER).unwrap();
        let chart = SiteFrame::at(&Tilted(normal), site.origin(), 1000.0).unwrap();
        (Cratered::new(base, bowl), chart)
    })
    .clone()
}

/// Map coordinates (east, north) and height about the crater centre to a terrain point.
type Chart = Box<dyn Fn([f64; 2], f64) -> Point3<f64>>;

/// The cratered plate and Castalia, each with its chart about the crater.
fn both() -> [(Cratered, Chart); 2] {
    let (t, site) = castalia_cratered();
    [
        (flat_cratered(), Box::new(|xy, z| Point3::new(xy[0], xy[1], z))),
        (t, Box::new(move |xy, z| site.from_map(xy, z))),
    ]
}

/// A stand-in terrain whose local vertical is `0` everywhere, to build a chart about it.
#[derive(Debug)]
struct Tilted(Unit<Vector3<f64>>);

impl Terrain for Tilted {
    fn probe(&self, _p: &Point3<f64>, _max_dist_m: f64) -> Option<hopswarm_terrain::SurfaceProbe> {
        None
    }
    fn gravity(&self, _p: &Point3<f64>) -> hopswarm_terrain::GravityAt {
        hopswarm_terrain::GravityAt { potential: 0.0, accel: -self.0.into_inner() }
    }
    fn spin(&self) -> Vector3<f64> {
        Vector3::zeros()
    }
}

/// Inside the new solid, by the members alone: in the base solid and outside the removed ball.
fn inside(t: &Cratered, p: &Point3<f64>) -> bool {
    t.base().probe(p, f64::INFINITY).unwrap().distance_m <= 0.0 && t.bowl().cavity_m(p) <= 0.0
}

/// The first crossing of the new surface along a ray by a march whose steps are the smaller of
/// the members' unsigned distances (no member boundary can be crossed inside a step; 1e-5 m at
/// least), then bisection to 1e-10 m. Uses only the base's probe and the sphere.
fn march(t: &Cratered, o: &Point3<f64>, dir: &Unit<Vector3<f64>>, max_m: f64) -> Option<f64> {
    let at = |s: f64| o + dir.as_ref() * s;
    let start = inside(t, o);
    let (mut prev, mut s) = (0.0, 0.0);
    while s <= max_m + 1e-3 {
        let p = at(s);
        if inside(t, &p) != start {
            let (mut lo, mut hi) = (prev, s);
            while hi - lo > 1e-10 {
                let mid = 0.5 * (lo + hi);
                if inside(t, &at(mid)) == start {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return (hi <= max_m).then_some(hi);
        }
        let d_base = t.base().probe(&p, f64::INFINITY).unwrap().distance_m.abs();
        let d_ball = t.bowl().cavity_m(&p).abs();
        prev = s;
        s += d_base.min(d_ball).max(1e-5);
    }
    None
}

#[test]
fn floor_is_the_depth_below_the_centre_and_the_rim_is_the_original_surface() {
    let flat = flat_cratered();
    let down = -Vector3::z_axis();
    let hit = flat.surface_along(&Point3::new(0.0, 0.0, 10.0), &down, 100.0).unwrap();
    assert!((hit.point.z + D_M).abs() < 1e-12 && (*hit.normal - Vector3::z()).norm() < 1e-15, "{hit:?}");
    let s = flat.probe(&Point3::new(0.0, 0.0, -D_M + 0.01), 0.5).unwrap();
    assert!((s.distance_m - 0.01).abs() < 1e-12 && (s.point.z + D_M).abs() < 1e-12, "{s:?}");
    // The bowl's profile: z = k - sqrt(Rs^2 - rho^2) inside the rim, 0 at and beyond it.
    let (rs, kz) = (flat.bowl().sphere_radius_m(), flat.bowl().sphere_centre().z);
    for rho in [0.5, 2.0, 5.0, 7.0, R_M - 1e-6, R_M, R_M + 1e-6, 8.0, 20.0] {
        let want = if rho < R_M { kz - (rs * rs - rho * rho).sqrt() } else { 0.0 };
        let o = Point3::new(rho * 0.6, rho * 0.8, 10.0);
        let z = flat.surface_along(&o, &down, 100.0).unwrap().point.z;
        assert!((z - want).abs() < 1e-12, "rho {rho}: {z} vs {want}");
    }
    // Rim: the sphere meets the plate at R (to rounding), continuously.
    assert!(flat.surface_along(&Point3::new(R_M - 1e-6, 0.0, 1.0), &down, 10.0).unwrap().point.z > -1e-5);

    // Castalia: d below the site along up; at 1.05 R the original surface, at 0.95 R below it.
    let (t, site) = castalia_cratered();
    let base = t.base();
    let up = site.up();
    let h = t.surface_along(&site.from_map([0.0, 0.0], 10.0), &-up, 100.0).unwrap();
    assert!((h.distance_m - (10.0 + D_M)).abs() < 1e-9, "{h:?}");
    assert!((*h.normal - *up).norm() < 1e-9);
    for (k, angle) in [0.0f64, 1.3, 2.9, 4.4].into_iter().enumerate() {
        let at = |rho: f64| site.from_map([rho * angle.cos(), rho * angle.sin()], 10.0);
        let outside = at(1.05 * R_M);
        let (a, b) =
            (t.surface_along(&outside, &-up, 100.0).unwrap(), base.surface_along(&outside, &-up, 100.0).unwrap());
        assert!(
            (a.distance_m - b.distance_m).abs() < 1e-9 && (*a.normal - *b.normal).norm() < 1e-9,
            "{k}: {a:?} vs {b:?}"
        );
        let inner = at(0.95 * R_M);
        let (a, b) = (t.surface_along(&inner, &-up, 100.0).unwrap(), base.surface_along(&inner, &-up, 100.0).unwrap());
        // The wall at 0.95 R is 0.33 m below the tangent plane.
        assert!(a.distance_m > b.distance_m + 0.1, "{k}: {} vs {}", a.distance_m, b.distance_m);
        // And the rim itself is on the original surface: the probe at the base's surface point
        // just outside the rim is zero.
        let ground = base.surface_along(&at(1.001 * R_M), &-up, 100.0).unwrap().point;
        assert!(t.probe(&ground, 0.1).unwrap().distance_m.abs() < 1e-9, "{k}");
    }
}

#[test]
fn far_from_the_bowl_the_probe_and_plane_are_the_base() {
    let mut rng = SplitMix64(11);
    for (terrain, from_map) in &both() {
        let mut planes = 0;
        for _ in 0..2000 {
            let rho = rng.range(1.6 * R_M, 60.0);
            let phi = rng.range(0.0, std::f64::consts::TAU);
            let p = from_map([rho * phi.cos(), rho * phi.sin()], rng.range(-1.0, 2.0));
            for max in [0.05, 0.5, 3.0, f64::INFINITY] {
                assert_eq!(terrain.probe(&p, max), terrain.base().probe(&p, max), "{p:?} {max}");
            }
            let r = rng.range(0.05, 0.5);
            let plane = terrain.local_plane(&p, r);
            if plane.is_some() {
                planes += 1;
                assert_eq!(plane, terrain.base().local_plane(&p, r));
            }
        }
        println!("planes away from the bowl: {planes} of 2000");
        assert!(planes > 100, "planes away from the bowl: {planes}");
    }
}

#[test]
fn probe_is_continuous_across_the_rim_and_a_lower_bound() {
    let mut rng = SplitMix64(5);
    for (terrain, from_map) in &both() {
        // Lines across the rim at several heights and bearings: 1-Lipschitz (no jump at the rim).
        for _ in 0..20 {
            let phi = rng.range(0.0, std::f64::consts::TAU);
            let z = rng.range(-0.3, 0.3);
            let n = 2000;
            let mut last: Option<(Point3<f64>, f64)> = None;
            for i in 0..=n {
                let rho = R_M - 0.5 + i as f64 / n as f64;
                let p = from_map([rho * phi.cos(), rho * phi.sin()], z);
                let d = terrain.probe(&p, f64::INFINITY).unwrap().distance_m;
                if let Some((q, dq)) = last {
                    assert!((d - dq).abs() <= (p - q).norm() * (1.0 + 1e-9) + 1e-12, "rho {rho} z {z}: {dq} -> {d}");
                }
                last = Some((p, d));
            }
        }
    }
    // On the plate: the sign is the membership everywhere; inside the solid and in the cavity the
    // distance is the exact distance to the surface (analytic, below), elsewhere never above it.
    let flat = flat_cratered();
    let mut exact = 0;
    for _ in 0..20000 {
        let p = Point3::new(rng.range(-12.0, 12.0), rng.range(-12.0, 12.0), rng.range(-5.0, 8.0));
        let s = flat.probe(&p, f64::INFINITY).unwrap();
        assert_eq!(s.distance_m <= 0.0, inside(&flat, &p), "{p:?}: {s:?}");
        let truth = flat_distance(&flat, &p);
        if s.distance_m <= 0.0 || (p.z < 0.0 && flat.bowl().cavity_m(&p) > 0.0) {
            exact += 1;
            assert!((s.distance_m.abs() - truth).abs() < 1e-9, "{p:?}: {} vs {truth}", s.distance_m);
        } else {
            assert!(s.distance_m <= truth + 1e-12, "{p:?}: {} above {truth}", s.distance_m);
        }
        // The witness point is where it says.
        assert!(((p - s.point).norm() - s.distance_m.abs()).abs() < 1e-9, "{p:?}: {s:?}");
    }
    assert!(exact > 5000, "{exact}");
}

/// Unsigned distance from `p` to the cratered plate's surface (centre at the origin, up +z): the
/// nearer of the plate outside the rim circle and the floor cap (the part of the sphere below
/// z = 0), each the radial projection when it lands on the part, else the rim circle (on a sphere
/// the distance grows with the angle from `p`'s direction, so a cap's nearest point is its
/// boundary when the projection misses it).
fn flat_distance(t: &Cratered, p: &Point3<f64>) -> f64 {
    let (rs, k) = (t.bowl().sphere_radius_m(), t.bowl().sphere_centre());
    let rho = p.x.hypot(p.y);
    let to_rim = (rho - R_M).hypot(p.z);
    let plate = if rho >= R_M { p.z.abs() } else { to_rim };
    let r = (p - k).norm();
    let q = k + (p - k) * (rs / r);
    let cap = if q.z <= 0.0 { (r - rs).abs() } else { to_rim };
    plate.min(cap)
}

#[test]
fn ray_casts_into_the_bowl_hit_the_bowl() {
    let mut rng = SplitMix64(23);
    let (t, site) = castalia_cratered();
    let flat = flat_cratered();
    for (name, terrain, centre, up, rays) in
        [("flat", &flat, Point3::origin(), Vector3::z_axis(), 2000), ("castalia", &t, site.origin(), site.up(), 500)]
    {
        let (mut into_bowl, mut hits) = (0, 0);
        for k in 0..rays {
            // Origins around the crater (in the air above it, in the cavity, in the ground below
            // and beside it), directions mostly downward.
            let o = centre + direction(&mut rng) * rng.range(0.0, 15.0) + up.as_ref() * rng.range(-2.0, 6.0);
            let mut d = direction(&mut rng);
            if k % 3 != 0 && d.dot(&up) > 0.0 {
                d -= up.as_ref() * (2.0 * d.dot(&up));
            }
            let dir = Unit::new_normalize(d);
            let max = 30.0;
            let got = terrain.surface_along(&o, &dir, max);
            let want = march(terrain, &o, &dir, max);
            match (got, want) {
                (Some(h), Some(w)) => {
                    hits += 1;
                    assert!((h.distance_m - w).abs() < 1e-6, "{name} ray {k}: {} vs march {w}", h.distance_m);
                    assert!(((o + dir.as_ref() * h.distance_m) - h.point).norm() < 1e-9);
                    into_bowl += usize::from(terrain.bowl().cavity_m(&h.point).abs() < 1e-9);
                    // The normal is outward: the probe just off the surface along it is positive.
                    let off = h.point + h.normal.as_ref() * 1e-4;
                    if !inside(terrain, &(h.point - h.normal.as_ref() * 1e-4)) {
                        continue; // a rim edge: the normal is one face's
                    }
                    assert!(!inside(terrain, &off), "{name} ray {k}: normal {:?} at {:?}", h.normal, h.point);
                }
                (None, None) => {}
                (g, w) => {
                    // Only at the range limit.
                    let at = g.map_or_else(|| w.unwrap(), |h| h.distance_m);
                    assert!((at - max).abs() < 1e-6, "{name} ray {k}: cast {g:?}, march {w:?}");
                }
            }
        }
        println!("{name}: {into_bowl} of {rays} rays hit the bowl, {hits} hit anything");
        assert!(into_bowl > rays / 10, "{name}: {into_bowl} of {rays} rays hit the bowl");
    }
}

#[test]
fn local_planes_only_clear_of_the_bowl_and_true_to_the_probe() {
    let mut rng = SplitMix64(41);
    let (t, site) = castalia_cratered();
    let flat = flat_cratered();
    // Right at the crater: none.
    assert!(flat.local_plane(&Point3::new(3.0, 0.0, -2.0), 0.3).is_none());
    assert!(flat.local_plane(&Point3::new(R_M + 0.2, 0.0, 0.1), 0.3).is_none());
    assert!(t.local_plane(&site.from_map([2.0, 1.0], -1.5), 0.3).is_none());
    for (terrain, from_map) in &both() {
        let mut given = 0;
        for _ in 0..3000 {
            let rho = rng.range(0.0, 3.0 * R_M);
            let phi = rng.range(0.0, std::f64::consts::TAU);
            let c = from_map([rho * phi.cos(), rho * phi.sin()], rng.range(-0.5, 0.5));
            let r = rng.range(0.05, 0.6);
            let Some(plane) = terrain.local_plane(&c, r) else { continue };
            given += 1;
            for _ in 0..20 {
                let p = c + direction(&mut rng) * (r * rng.unit().cbrt());
                for max in [0.01, 0.5, f64::INFINITY] {
                    match (terrain.probe(&p, max), plane.probe(&p, max)) {
                        (Some(a), Some(b)) => {
                            assert!((a.distance_m - b.distance_m).abs() < 1e-12 && (a.point - b.point).norm() < 1e-12);
                            assert!((*a.normal - *b.normal).norm() < 1e-12);
                        }
                        (None, None) => {}
                        (a, b) => assert!((plane.distance_m(&p) - max).abs() < 1e-12, "{p:?}: {a:?} vs {b:?}"),
                    }
                }
            }
        }
        assert!(given > 300, "planes given: {given}");
    }
}
