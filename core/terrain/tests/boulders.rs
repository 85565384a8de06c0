//! Boulders as obstacles: seeded scattering on Castalia and on the plate, and the probe of the
//! union (mesh or plate plus spheres) against brute force.

mod common;

use common::*;
use hopswarm_terrain::{Boulders, FlatTerrain, Scatter, SiteFrame, Terrain, CASTALIA_SPIN_PERIOD_S};
use nalgebra::{Point3, Vector3};

fn spec(around: Point3<f64>, seed: u64) -> Scatter {
    Scatter { around, radius_m: 60.0, count: 40, radius_min_m: 0.5, radius_max_m: 3.0, sink_fraction: 0.3, seed }
}

#[test]
fn scatter_on_castalia_is_seeded_and_embedded() {
    let t = castalia_terrain(CASTALIA_SPIN_PERIOD_S);
    let site = SiteFrame::new(&t, &Vector3::new(0.3, 0.8, 0.5)).unwrap();
    let a = Boulders::scatter(&t, &spec(site.origin(), 42)).unwrap();
    assert_eq!(a, Boulders::scatter(&t, &spec(site.origin(), 42)).unwrap(), "same seed, same boulders");
    assert_ne!(a, Boulders::scatter(&t, &spec(site.origin(), 43)).unwrap());
    assert_eq!(a.len(), 40);
    for b in a.as_slice() {
        assert!((0.5..3.0).contains(&b.radius_m));
        // The centre is above the surface by (1 - 0.3) r along the local normal (less where the
        // ground curves or folds within the sphere), so the sphere is partly embedded.
        let s = t.probe_mesh(&b.centre, 10.0).unwrap();
        assert!(s.distance_m > 0.0 && s.distance_m <= 0.7 * b.radius_m + 1e-9, "{b:?}: {}", s.distance_m);
        let (xy, _) = site.to_map(&b.centre);
        assert!(xy[0].hypot(xy[1]) < 60.0 + 3.0, "{xy:?}");
    }
}

#[test]
fn union_probe_matches_brute_force() {
    let mesh = castalia_mesh();
    let bare = castalia_terrain(0.0);
    let site = SiteFrame::new(&bare, &Vector3::new(-0.9, 0.2, 0.3)).unwrap();
    let boulders = Boulders::scatter(&bare, &spec(site.origin(), 7)).unwrap();
    let t = bare.with_boulders(boulders.clone());
    let mut rng = SplitMix64(99);
    let (mut on_boulder, mut in_boulder) = (0, 0);
    for i in 0..300 {
        // Points around the boulders, or anywhere in the patch.
        let p = if i % 2 == 0 {
            let b = boulders.as_slice()[i / 2 % boulders.len()];
            b.centre + direction(&mut rng) * (b.radius_m * rng.range(0.0, 1.6))
        } else {
            site.from_map([rng.range(-60.0, 60.0), rng.range(-60.0, 60.0)], rng.range(-3.0, 6.0))
        };
        let mesh_d = brute_distance(&mesh, &p) * if winding_number(&mesh, &p) > 0.5 { -1.0 } else { 1.0 };
        let sphere_d =
            boulders.as_slice().iter().map(|b| (p - b.centre).norm() - b.radius_m).fold(f64::INFINITY, f64::min);
        let want = mesh_d.min(sphere_d);
        let got = t.probe(&p, f64::INFINITY).unwrap();
        assert!((got.distance_m - want).abs() < 1e-9, "point {i}: {} vs {want}", got.distance_m);
        assert!((p - got.point).dot(&got.normal) * got.distance_m >= 0.0, "point {i}: normal not outward");
        if sphere_d < mesh_d {
            on_boulder += 1;
            in_boulder += usize::from(sphere_d < 0.0);
        }
        match t.probe(&p, 1.0) {
            Some(s) => assert_eq!(s, got),
            None => assert!(got.distance_m > 1.0),
        }
    }
    assert!(on_boulder > 100 && in_boulder > 30, "{on_boulder} nearest a boulder, {in_boulder} inside one");
    // Bounds grow to hold boulders, and a ray from above lands on a boulder top.
    let b = boulders.as_slice()[0];
    let up = (b.centre - t.centroid()).normalize();
    let start = b.centre + up * 100.0;
    let hit = t.surface_along(&start, &nalgebra::Unit::new_normalize(-up), 200.0).unwrap();
    assert!(((hit.point - b.centre).norm() - b.radius_m).abs() < 1e-9);
}

#[test]
fn scatter_on_the_plate() {
    let plate = FlatTerrain::new(1e-3);
    let boulders = Boulders::scatter(&plate, &spec(Point3::origin(), 5)).unwrap();
    for b in boulders.as_slice() {
        assert!((b.centre.z - 0.7 * b.radius_m).abs() < 1e-12, "{b:?}");
        assert!(b.centre.x.hypot(b.centre.y) <= 60.0);
    }
    let t = plate.clone().with_boulders(boulders.clone());
    let b = boulders.as_slice()[3];
    let top = b.centre + Vector3::z() * (b.radius_m + 0.01);
    let s = t.probe(&top, 0.1).unwrap();
    assert!((s.distance_m - 0.01).abs() < 1e-9 && (*s.normal - Vector3::z()).norm() < 1e-9);
    assert_eq!(FlatTerrain::new(1e-3).probe(&top, 0.1), None);
    // Bad specs fail with the reason.
    let mut bad = spec(Point3::origin(), 1);
    bad.sink_fraction = 1.5;
    assert!(Boulders::scatter(&plate, &bad).unwrap_err().to_string().contains("sink"));
    bad = spec(Point3::origin(), 1);
    bad.radius_min_m = 4.0;
    assert!(Boulders::scatter(&plate, &bad).is_err());
}
