//! Castalia's spin and effective gravity: spin about the z (maximum-moment) axis of the Hudson &
//! Ostro 1994 model (data/castalia/README.md) with their period of about 4.07 h; surface gravity
//! of that shape at the paper's 2.1 g/cm^3 (Kalita et al. 2017, Sec. 3 and Fig. 2) from the
//! Werner & Scheeres 1997 polyhedron field: 2.6-3.1e-4 m/s^2, 1.0-3.05e-4 with spin, pointing into
//! the surface everywhere.

mod common;

use common::*;
use hopswarm_terrain::{max_moment_axis, MeshTerrain, Terrain, TerrainError, CASTALIA_SPIN_PERIOD_S};

#[test]
fn spin_axis_is_z() {
    let axis = max_moment_axis(&castalia_mesh());
    let tilt_deg = axis.z.acos().to_degrees();
    eprintln!("Castalia max-moment axis {:?}, {tilt_deg:.4} deg from z", axis.as_slice());
    // The README: inertia diagonal to 1.4e-4 in the model's axes.
    assert!(tilt_deg < 0.05, "{axis:?}");
    let t = castalia_terrain(CASTALIA_SPIN_PERIOD_S);
    let w = t.spin();
    assert!((w.norm() - std::f64::consts::TAU / (4.07 * 3600.0)).abs() < 1e-18);
    assert_eq!(w.normalize(), *t.spin_axis());
    assert_eq!(castalia_terrain(0.0).spin(), nalgebra::Vector3::zeros());
    assert_eq!(castalia_terrain(f64::INFINITY).spin(), nalgebra::Vector3::zeros());
}

#[test]
fn bad_periods_and_off_centre_spinning_bodies_fail() {
    let mesh = castalia_mesh();
    let g = exact_gravity(&mesh);
    for bad in [-1.0, f64::NAN] {
        let e = MeshTerrain::new(mesh.clone(), g.clone(), bad).unwrap_err();
        assert!(matches!(e, TerrainError::BadSpinPeriod(_)), "{e}");
    }
    let shifted: Vec<[f64; 3]> = mesh.vertices().iter().map(|v| [v[0] + 50.0, v[1], v[2]]).collect();
    let shifted = hopswarm_asteroid::Mesh::new(shifted, mesh.faces().to_vec()).unwrap();
    let e = MeshTerrain::new(shifted.clone(), g.clone(), 3600.0).unwrap_err();
    assert!(e.to_string().contains("centroid"), "{e}");
    // Without spin an off-centre mesh is fine.
    MeshTerrain::new(shifted, g, 0.0).unwrap();
}

#[test]
fn effective_gravity_points_into_the_surface_at_every_face_centroid() {
    let mesh = castalia_mesh();
    let spinning = castalia_terrain(CASTALIA_SPIN_PERIOD_S);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let (mut lo0, mut hi0) = (f64::INFINITY, 0.0f64);
    let mut worst_cos = -1.0f64;
    for f in 0..mesh.faces().len() {
        let c = face_centroid(&mesh, f);
        let g0 = spinning.gravity(&c).accel;
        let g = spinning.effective_gravity(&c);
        let cos = g.dot(&face_normal(&mesh, f)) / g.norm();
        assert!(cos < 0.0, "face {f}: effective gravity leaves the surface (cos {cos})");
        worst_cos = worst_cos.max(cos);
        (lo, hi) = (lo.min(g.norm()), hi.max(g.norm()));
        (lo0, hi0) = (lo0.min(g0.norm()), hi0.max(g0.norm()));
    }
    eprintln!(
        "Castalia at face centroids: |g| {lo0:.3e}..{hi0:.3e}, |g_eff| (4.07 h) {lo:.3e}..{hi:.3e} m/s^2, \
         largest cos(g_eff, normal) {worst_cos:.3}"
    );
    // Polyhedron field (Werner & Scheeres 1997) of the Hudson & Ostro 1994 shape at 2.1 g/cm^3:
    // 2.6-3.1e-4 without spin, 1.0-3.05e-4 with; within 10 % (face centroids are a sample of the
    // surface, not its extremes).
    assert!((lo0 / 2.6e-4 - 1.0).abs() < 0.1 && (hi0 / 3.1e-4 - 1.0).abs() < 0.1, "{lo0} {hi0}");
    assert!((lo / 1.0e-4 - 1.0).abs() < 0.1 && (hi / 3.05e-4 - 1.0).abs() < 0.1, "{lo} {hi}");
}
