//! The built-in two-lobed body: Castalia's extents and volume (the Hudson & Ostro 1994 model,
//! data/castalia/README.md), a valid mesh, gravity into the surface everywhere, spin
//! axis z.

mod common;

use common::{exact_gravity, face_centroid, face_normal};
use hopswarm_asteroid::Mesh;
use hopswarm_terrain::{max_moment_axis, two_lobed_mesh, TWO_LOBED_EXTENTS_M, TWO_LOBED_VOLUME_M3};

#[test]
fn has_castalias_extents_and_volume_and_is_valid() {
    let m = two_lobed_mesh();
    // Validation again from the raw arrays: closed, manifold, outward.
    let again = Mesh::new(m.vertices().to_vec(), m.faces().to_vec()).unwrap();
    assert_eq!(again, m);
    assert_eq!((m.vertices().len(), m.faces().len()), (2050, 4096));
    let (lo, hi) = m.bounding_box_m();
    let ext: [f64; 3] = std::array::from_fn(|k| hi[k] - lo[k]);
    eprintln!("two-lobed extents {ext:?} m, volume {} m^3, centroid {:?}", m.volume_m3(), m.centroid_m());
    // The brief's nominal 1.63 x 1.00 x 0.84 km within 3 %, and the constant to 1e-9.
    for (k, nominal) in [1630.0, 1000.0, 840.0].into_iter().enumerate() {
        assert!((ext[k] / nominal - 1.0).abs() < 0.03, "axis {k}: {} m", ext[k]);
        assert!((ext[k] / TWO_LOBED_EXTENTS_M[k] - 1.0).abs() < 1e-9, "axis {k}: {} m", ext[k]);
    }
    // Castalia's 0.667817 km^3 to 0.1 % (in fact to 1e-9).
    assert!((m.volume_m3() / 0.667817e9 - 1.0).abs() < 1e-9, "{}", m.volume_m3());
    assert_eq!(TWO_LOBED_VOLUME_M3, 0.667817e9);
    for c in m.centroid_m() {
        assert!(c.abs() < 1e-6, "centroid {:?}", m.centroid_m());
    }
    // Deterministic: same bits twice.
    assert_eq!(two_lobed_mesh().content_hash(), m.content_hash());
}

#[test]
fn has_two_lobes() {
    // The neck: the body is thinner at the waist than at both lobes.
    let m = two_lobed_mesh();
    let half_width =
        |x0: f64| m.vertices().iter().filter(|v| (v[0] - x0).abs() < 40.0).map(|v| v[1].abs()).fold(0.0, f64::max);
    let (lo, hi) = m.bounding_box_m();
    let big = (0..40).map(|i| half_width(lo[0] + 20.0 * i as f64)).fold(0.0, f64::max);
    let small = (0..40).map(|i| half_width(hi[0] - 20.0 * i as f64)).fold(0.0, f64::max);
    let waist =
        (-10..10).map(|i| half_width(lo[0] + 0.55 * (hi[0] - lo[0]) + 20.0 * i as f64)).fold(f64::INFINITY, f64::min);
    eprintln!("half widths: big lobe {big:.1} m, small lobe {small:.1} m, waist {waist:.1} m");
    assert!(waist < 0.95 * small && small < big, "{big} {small} {waist}");
}

#[test]
fn gravity_points_into_the_surface_at_every_face_centroid() {
    let m = two_lobed_mesh();
    let g = exact_gravity(&m);
    let mut worst: f64 = -1.0;
    for f in 0..m.faces().len() {
        let c = face_centroid(&m, f);
        let (_, a) = g.accel_potential([c.x, c.y, c.z]);
        let a = nalgebra::Vector3::from(a);
        let cos = a.dot(&face_normal(&m, f)) / a.norm();
        assert!(cos < 0.0, "face {f}: gravity leaves the surface (cos {cos})");
        worst = worst.max(cos);
    }
    eprintln!("two-lobed: largest cos(gravity, outward normal) = {worst:.3}");
}

#[test]
fn spins_about_z() {
    let axis = max_moment_axis(&two_lobed_mesh());
    eprintln!("two-lobed max-moment axis {:?}", axis.as_slice());
    // The grid's diagonals break the mirror symmetry slightly: within 1e-3 rad of z.
    assert!(axis.z > (1e-3f64).cos(), "{axis:?}");
}

#[test]
fn probe_matches_brute_force() {
    use common::{brute_distance, direction, surface_point, winding_number, SplitMix64};
    use hopswarm_terrain::{MeshTerrain, Terrain};
    let m = two_lobed_mesh();
    let t = MeshTerrain::new(m.clone(), exact_gravity(&m), 0.0).unwrap();
    let mut rng = SplitMix64(21);
    for i in 0..200 {
        let (s, _) = surface_point(&m, &mut rng);
        let p = s + direction(&mut rng) * rng.range(-3.0, 3.0);
        let want = brute_distance(&m, &p) * if winding_number(&m, &p) > 0.5 { -1.0 } else { 1.0 };
        for max_dist in [1.0, f64::INFINITY] {
            match t.probe(&p, max_dist) {
                Some(s) => assert!((s.distance_m - want).abs() < 1e-9, "point {i}: {} vs {want}", s.distance_m),
                None => assert!(want > max_dist, "point {i}"),
            }
        }
    }
}
