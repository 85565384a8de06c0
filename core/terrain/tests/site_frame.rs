//! The site frame (local tangent-plane chart): round trips, right-handedness, the identity on
//! `flat`, and that its up is the local vertical and nearly the surface normal.

mod common;

use std::sync::Arc;

use common::*;
use hopswarm_terrain::{two_lobed_mesh, FlatTerrain, MeshTerrain, SiteFrame, Terrain, CASTALIA_SPIN_PERIOD_S};
use nalgebra::{Point3, Vector3};

/// Area-weighted mean outward normal of the faces with a corner within `radius_m` of `p`.
fn mean_normal(mesh: &hopswarm_asteroid::Mesh, p: &Point3<f64>, radius_m: f64) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    for f in 0..mesh.faces().len() {
        let [a, b, c] = triangle(mesh, f);
        if [a, b, c].iter().any(|v| (v - p).norm() < radius_m) {
            n += (b - a).cross(&(c - a));
        }
    }
    n.normalize()
}

fn check_chart(t: &dyn Terrain, frame: &SiteFrame) {
    let r = frame.terrain_from_map();
    assert!((r.matrix().transpose() * r.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-14);
    assert!((frame.east().cross(&frame.north()) - frame.up().into_inner()).norm() < 1e-14);
    // up is the local vertical at the origin.
    let g = t.effective_gravity(&frame.origin());
    assert!((g.normalize() + frame.up().into_inner()).norm() < 1e-14);
    // The origin is on the surface.
    assert!(t.probe(&frame.origin(), 1.0).unwrap().distance_m.abs() < 1e-6);
    let mut rng = SplitMix64(3);
    for _ in 0..50 {
        let xy = [rng.range(-200.0, 200.0), rng.range(-200.0, 200.0)];
        let h = rng.range(-10.0, 50.0);
        let p = frame.from_map(xy, h);
        let (xy2, h2) = frame.to_map(&p);
        assert!((xy2[0] - xy[0]).abs() < 1e-9 && (xy2[1] - xy[1]).abs() < 1e-9 && (h2 - h).abs() < 1e-9);
        assert!((r * Vector3::new(xy[0], xy[1], h) + frame.origin().coords - p.coords).norm() < 1e-9);
    }
}

#[test]
fn castalia_site_frames_are_local_verticals_near_the_surface_normal() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(CASTALIA_SPIN_PERIOD_S);
    let mut worst: f64 = 0.0;
    for dir in [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()] {
        let frame = SiteFrame::new(&t, &dir).unwrap();
        check_chart(&t, &frame);
        // The origin is the outermost surface point along the direction from the centroid.
        let along = (frame.origin() - t.centroid()).normalize();
        assert!((along - dir).norm() < 1e-9, "{along:?}");
        let n = mean_normal(&mesh, &frame.origin(), 100.0);
        let angle = n.dot(&frame.up()).clamp(-1.0, 1.0).acos().to_degrees();
        let local = t.probe(&frame.origin(), 1.0).unwrap().normal;
        let facet = local.dot(&frame.up()).clamp(-1.0, 1.0).acos().to_degrees();
        eprintln!("Castalia site {dir:?}: up vs mean normal within 100 m {angle:.1} deg, vs the facet {facet:.1} deg");
        worst = worst.max(angle);
        // The map point straight below each nearby chart point is on the surface.
        for xy in [[0.0, 0.0], [30.0, -20.0], [-50.0, 40.0]] {
            let (p, normal) = frame.surface_below(&t, xy).unwrap();
            assert!(t.probe(&p, 1.0).unwrap().distance_m.abs() < 1e-6);
            assert!(normal.dot(&frame.up()) > 0.0);
            let (xy2, _) = frame.to_map(&p);
            assert!((xy2[0] - xy[0]).abs() < 1e-6 && (xy2[1] - xy[1]).abs() < 1e-6);
        }
    }
    // Castalia's slopes are real: the mean surface within 100 m of these six sites stays within
    // 25 deg of the local vertical (the largest is printed above).
    assert!(worst < 25.0, "{worst}");
}

#[test]
fn two_lobed_tip_chart_is_the_surface_tangent_plane() {
    let mesh = two_lobed_mesh();
    let g = exact_gravity(&mesh);
    let t = MeshTerrain::new(mesh.clone(), g, CASTALIA_SPIN_PERIOD_S).unwrap();
    for (dir, limit_deg) in [(-Vector3::x(), 0.1), (Vector3::x(), 0.1), (Vector3::z(), 30.0), (-Vector3::y(), 30.0)] {
        let frame = SiteFrame::new(&t, &dir).unwrap();
        check_chart(&t, &frame);
        let n = mean_normal(&mesh, &frame.origin(), 60.0);
        let angle = n.dot(&frame.up()).clamp(-1.0, 1.0).acos().to_degrees();
        eprintln!("two-lobed site {dir:?}: up vs surface normal {angle:.2} deg");
        // At the lobe tips (on the symmetry axis) the vertical is the normal; above the waist, from
        // the centroid, the surface slopes towards the neck (about 20 deg).
        assert!(angle < limit_deg, "{dir:?}: {angle}");
    }
}

#[test]
fn flat_chart_is_the_identity() {
    let t = FlatTerrain::new(1e-3);
    let frame = SiteFrame::new(&t, &Vector3::z()).unwrap();
    assert_eq!(frame.origin(), Point3::origin());
    assert_eq!(frame.terrain_from_map(), nalgebra::Rotation3::identity());
    let p = Point3::new(1.5, -2.25, 0.75);
    assert_eq!(frame.to_map(&p), ([1.5, -2.25], 0.75));
    assert_eq!(frame.from_map([1.5, -2.25], 0.75), p);
    let (q, n) = frame.surface_below(&t, [3.0, 4.0]).unwrap();
    assert_eq!((q, *n), (Point3::new(3.0, 4.0, 0.0), Vector3::z()));
    // Even without gravity (up from the surface normal).
    let frame = SiteFrame::new(&FlatTerrain::new(0.0), &Vector3::z()).unwrap();
    assert_eq!(frame.terrain_from_map(), nalgebra::Rotation3::identity());
    // Shared terrains work behind a trait object too.
    let shared: Arc<dyn Terrain> = Arc::new(t);
    assert_eq!(SiteFrame::new(shared.as_ref(), &Vector3::z()).unwrap().up(), Vector3::z_axis());
}

#[test]
fn bad_directions_fail() {
    let t = castalia_terrain(0.0);
    assert!(SiteFrame::new(&t, &Vector3::zeros()).is_err());
    assert!(SiteFrame::new(&t, &Vector3::new(f64::NAN, 0.0, 1.0)).is_err());
}
