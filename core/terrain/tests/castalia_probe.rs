//! Surface queries on Castalia (data/castalia/castalia.obj, km -> m) against brute force:
//! unsigned distance over every face (Ericson's closest point on a triangle) and the sign from
//! the generalised winding number. Tolerances: distance to 1e-9 m + 1e-12 relative (both are
//! exact closest-point computations in f64 on coordinates of ~1e3 m).

mod common;

use common::*;
use hopswarm_terrain::Terrain;
use nalgebra::{Point3, Unit, Vector3};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 + 1e-12 * b.abs()
}

#[test]
fn signed_distance_matches_brute_force_near_the_surface() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    let mut rng = SplitMix64(0x5eed_0001);
    let (mut inside, mut outside) = (0, 0);
    for i in 0..400 {
        let (s, _) = surface_point(&mesh, &mut rng);
        // Mostly within 30 m of the surface (contact range), some up to 300 m out or 150 m in.
        let h = if i % 4 == 0 { rng.range(-150.0, 300.0) } else { rng.range(-30.0, 30.0) };
        let p = s + direction(&mut rng) * h;
        let got = t.probe(&p, f64::INFINITY).unwrap();
        let want = brute_distance(&mesh, &p);
        let w = winding_number(&mesh, &p);
        let is_inside = w > 0.5;
        assert!((w - 1.0).abs() < 1e-6 || w.abs() < 1e-6, "winding {w} at {p:?}");
        assert!(close(got.distance_m.abs(), want), "point {i} {p:?}: probe {} vs brute {want}", got.distance_m);
        assert_eq!(got.distance_m < 0.0, is_inside, "point {i} {p:?}: sign (d = {}, winding {w})", got.distance_m);
        assert!(close((p - got.point).norm(), want));
        // The normal is outward: the query point is on its positive side outside, negative inside.
        let along = (p - got.point).dot(&got.normal);
        assert!(along * got.distance_m >= 0.0, "point {i}: normal {:?} not outward", got.normal);
        assert!((got.normal.norm() - 1.0).abs() < 1e-12);
        if is_inside {
            inside += 1
        } else {
            outside += 1
        }
        // With a limit: the same answer when within it, None only when outside beyond it.
        match t.probe(&p, 10.0) {
            Some(s) => assert_eq!(s, got, "point {i}"),
            None => assert!(got.distance_m > 10.0, "point {i}: rejected at d = {}", got.distance_m),
        }
    }
    assert!(inside > 100 && outside > 100, "{inside} inside, {outside} outside");
}

#[test]
fn contact_queries_match_brute_force() {
    // Limits up to the contact band take the grid's fast path; points within 3 m of the surface.
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    assert!(t.contact_band_m() >= 2.0);
    let mut rng = SplitMix64(0xc0ffee);
    let (mut answered, mut inside) = (0, 0);
    for i in 0..600 {
        let (s, _) = surface_point(&mesh, &mut rng);
        let p = s + direction(&mut rng) * rng.range(0.0, 3.0);
        let want = brute_distance(&mesh, &p) * if winding_number(&mesh, &p) > 0.5 { -1.0 } else { 1.0 };
        for max_dist in [0.05, 1.0, t.contact_band_m()] {
            match t.probe(&p, max_dist) {
                Some(s) => {
                    assert!(
                        close(s.distance_m.abs(), want.abs()) && (s.distance_m < 0.0) == (want < 0.0),
                        "point {i}: {} vs {want}",
                        s.distance_m
                    );
                    assert!((p - s.point).dot(&s.normal) * s.distance_m >= 0.0);
                    answered += 1;
                    inside += usize::from(want < 0.0);
                }
                None => assert!(want > max_dist, "point {i}: rejected at {want} m with max_dist {max_dist}"),
            }
        }
    }
    assert!(answered > 600 && inside > 300, "{answered} answered, {inside} inside");
}

#[test]
fn face_interiors_give_the_face_normal() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    for f in (0..mesh.faces().len()).step_by(7) {
        let n = face_normal(&mesh, f);
        for h in [1e-3, -1e-3] {
            let p = face_centroid(&mesh, f) + n * h;
            let s = t.probe(&p, 1.0).unwrap();
            // The nearest point may be on a neighbour face in a concave fold; check where it is ours.
            if (s.point - face_centroid(&mesh, f)).norm() < 1e-9 {
                assert!((*s.normal - n).norm() < 1e-12, "face {f}");
                assert!((s.distance_m - h).abs() < 1e-9, "face {f}: {} vs {h}", s.distance_m);
            } else {
                assert!(s.distance_m.abs() <= h.abs() + 1e-12, "face {f}");
            }
        }
    }
}

#[test]
fn probes_exactly_on_vertices_and_edges_are_finite() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    let finite = |p: &Point3<f64>| {
        let s = t.probe(p, 1.0).unwrap();
        assert!(s.distance_m.abs() < 1e-9, "{p:?}: {}", s.distance_m);
        assert!(s.normal.iter().all(|x| x.is_finite()) && (s.normal.norm() - 1.0).abs() < 1e-12, "{p:?}");
        assert!(s.point.iter().all(|x| x.is_finite()));
        s
    };
    for v in mesh.vertices() {
        let p = p3(*v);
        let s = finite(&p);
        // Just off the vertex along its pseudo-normal: outside; against it: inside.
        for (h, out) in [(1e-4, true), (-1e-4, false)] {
            let q = t.probe(&(p + s.normal.as_ref() * h), 1.0).unwrap();
            assert_eq!(q.distance_m > 0.0, out, "vertex {v:?} offset {h}: {}", q.distance_m);
        }
    }
    for f in mesh.faces() {
        for k in 0..3 {
            let (a, b) = (p3(mesh.vertices()[f[k] as usize]), p3(mesh.vertices()[f[(k + 1) % 3] as usize]));
            finite(&Point3::from((a.coords + b.coords) * 0.5));
        }
    }
}

#[test]
fn rejects_only_points_beyond_max_dist() {
    // Points from -2 to 400 m above (and a little below) the surface, against several limits:
    // `None` only when the true distance exceeds the limit (the coarse far-field grid and the
    // bounding box must stay conservative).
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    let mut rng = SplitMix64(0xfa7);
    let mut rejected = 0;
    for i in 0..300 {
        let (s, f) = surface_point(&mesh, &mut rng);
        let p = s + face_normal(&mesh, f) * rng.range(-2.0, 400.0);
        let want = brute_distance(&mesh, &p);
        for max_dist in [0.0, 0.5, 5.0, 50.0, 150.0] {
            match t.probe(&p, max_dist) {
                None => {
                    assert!(want > max_dist, "point {i} at {want} m rejected with max_dist {max_dist}");
                    rejected += 1;
                }
                Some(s) => {
                    assert!(close(s.distance_m.abs(), want), "point {i}");
                    // MeshTerrain's stronger contract: None exactly when outside beyond the limit.
                    assert!(
                        s.distance_m <= max_dist,
                        "point {i}: answered at {} with max_dist {max_dist}",
                        s.distance_m
                    );
                }
            }
        }
    }
    assert!(rejected > 500, "{rejected}");
}

#[test]
fn far_points_are_rejected_and_deep_points_answered() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    assert!(t.probe(&Point3::new(5000.0, 0.0, 0.0), 1.0).is_none());
    assert!(t.probe(&Point3::new(0.0, 0.0, 2000.0), 100.0).is_none());
    // The centre is deep inside: always answered, with the true depth.
    let c = Point3::new(0.0, 0.0, 0.0);
    let s = t.probe(&c, 0.01).unwrap();
    assert!(s.distance_m < -100.0 && close(-s.distance_m, brute_distance(&mesh, &c)), "{}", s.distance_m);
}

#[test]
fn rays_from_outside_hit_the_outermost_surface() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    let b = t.bounds().unwrap();
    assert!(mesh.vertices().iter().all(|v| (p3(*v) - b.centre).norm() <= b.radius_m));
    let mut rng = SplitMix64(7);
    for _ in 0..100 {
        let d = Unit::new_normalize(direction(&mut rng));
        let start = b.centre + d.as_ref() * (b.radius_m + 10.0);
        let hit = t.surface_along(&start, &-d, 3.0 * b.radius_m).unwrap();
        assert!(brute_distance(&mesh, &hit.point) < 1e-6, "{hit:?}");
        // Outward normal: the ray comes from outside, so it meets the face against its normal.
        assert!(hit.normal.dot(&d) > 0.0);
        // Everything before the hit is outside.
        for k in 1..8 {
            let p = start - d.as_ref() * (hit.distance_m * k as f64 / 8.0);
            assert!(winding_number(&mesh, &p) < 0.5);
        }
        // Too short a ray misses.
        assert!(t.surface_along(&start, &-d, hit.distance_m * 0.999).is_none());
    }
    assert!(t.surface_along(&Point3::new(5000.0, 0.0, 0.0), &Vector3::x_axis(), 1e6).is_none());
}

#[test]
fn queries_are_deterministic() {
    let (a, b) = (castalia_terrain(0.0), castalia_terrain(0.0));
    let mut rng = SplitMix64(11);
    let mesh = castalia_mesh();
    for _ in 0..200 {
        let (s, _) = surface_point(&mesh, &mut rng);
        let p = s + direction(&mut rng) * rng.range(-5.0, 5.0);
        // Through the tree (10 m) and through the band grid (0.5 m).
        for max_dist in [10.0, 0.5] {
            let (x, y) = (a.probe(&p, max_dist), b.probe(&p, max_dist));
            assert_eq!(x.map(|s| s.distance_m.to_bits()), y.map(|s| s.distance_m.to_bits()));
            assert_eq!(x, y);
        }
    }
}
