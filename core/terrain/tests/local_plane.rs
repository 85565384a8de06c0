//! `Terrain::local_plane` against `Terrain::probe` on Castalia (data/castalia): whenever a
//! plane is returned for a ball, the probe of every sampled point of the ball (inside and outside
//! the solid, several limits) agrees with the plane to 1e-12 m in distance and projected point
//! and 1e-12 in normal; and balls a few metres above typical faces mostly get a plane.

mod common;

use common::*;
use hopswarm_terrain::{Boulder, Boulders, LocalPlane, Terrain};
use nalgebra::{Point3, Vector3};

const TOL: f64 = 1e-12;

/// Checks `plane` against `t.probe` at `n` random points of the ball (four limits each).
fn check_ball(t: &dyn Terrain, plane: &LocalPlane, c: &Point3<f64>, r: f64, rng: &mut SplitMix64, n: usize) {
    for k in 0..n {
        // Uniform in the ball, plus points on its boundary.
        let rho = if k % 4 == 0 { r } else { r * rng.unit().cbrt() };
        let p = c + direction(rng) * rho;
        for max_dist in [0.01, 0.5, 2.0, f64::INFINITY] {
            let want = t.probe(&p, max_dist);
            let got = plane.probe(&p, max_dist);
            match (want, got) {
                (Some(w), Some(g)) => {
                    assert!((w.distance_m - g.distance_m).abs() <= TOL, "{p:?}: {} vs {}", w.distance_m, g.distance_m);
                    assert!((*w.normal - *g.normal).norm() <= TOL, "{p:?}: normal {:?} vs {:?}", w.normal, g.normal);
                    assert!((w.point - g.point).norm() <= TOL, "{p:?}: point {:?} vs {:?}", w.point, g.point);
                }
                (None, None) => {}
                // At the limit itself rounding may differ.
                (w, g) => {
                    let d = plane.distance_m(&p);
                    assert!((d - max_dist).abs() <= TOL, "{p:?} max {max_dist}: probe {w:?}, plane {g:?}");
                }
            }
        }
    }
}

#[test]
fn local_planes_agree_with_the_probe_near_castalia() {
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    let mut rng = SplitMix64(0x91a7e);
    println!("contact band {} m", t.contact_band_m());
    let (mut asked, mut given, mut above_asked, mut above_given) = (0, 0, 0, 0);
    for i in 0..4000 {
        let (s, f) = surface_point(&mesh, &mut rng);
        let n = face_normal(&mesh, f);
        // Mostly a few metres above the face (landers near the ground), some anywhere near it.
        let above = i % 2 == 0;
        let c = if above { s + n * rng.range(0.05, 1.0) } else { s + direction(&mut rng) * rng.range(0.0, 3.0) };
        let r = rng.range(0.05, 0.5);
        asked += 1;
        above_asked += usize::from(above);
        if let Some(plane) = t.local_plane(&c, r) {
            given += 1;
            above_given += usize::from(above);
            assert!((plane.normal.norm() - 1.0).abs() < 1e-12);
            check_ball(&t, &plane, &c, r, &mut rng, 8);
        }
    }
    let fraction = above_given as f64 / above_asked as f64;
    println!(
        "local_plane: {given}/{asked} balls got a plane; {above_given}/{above_asked} ({:.1} %) of those \
         0.05-1 m above a face (radius 0.05-0.5 m)",
        100.0 * fraction
    );
    assert!(fraction > 0.6, "only {:.1} % of balls above faces got a plane", 100.0 * fraction);
}

#[test]
fn lander_sized_balls_near_castalia_agree_with_the_probe() {
    // The dynamics' ball: reach 0.19 m + margin + travel, centre ~0.1-0.4 m above the ground.
    let mesh = castalia_mesh();
    let t = castalia_terrain(0.0);
    let mut rng = SplitMix64(0x1a4d);
    let (mut asked, mut given) = (0, 0);
    for _ in 0..3000 {
        let (s, f) = surface_point(&mesh, &mut rng);
        let c = s + face_normal(&mesh, f) * rng.range(0.05, 0.4) + direction(&mut rng) * 0.05;
        let r = 0.22;
        asked += 1;
        if let Some(plane) = t.local_plane(&c, r) {
            given += 1;
            check_ball(&t, &plane, &c, r, &mut rng, 6);
        }
    }
    println!("lander-sized balls: {given}/{asked} ({:.1} %) got a plane", 100.0 * given as f64 / asked as f64);
    assert!(given as f64 > 0.8 * asked as f64, "{given}/{asked}");
}

#[test]
fn no_plane_near_edges_boulders_or_far_away() {
    let mesh = castalia_mesh();
    let mut rng = SplitMix64(0xb0);
    let bare = castalia_terrain(0.0);
    // A boulder 0.9 m from a spot 0.2 m above a face centroid: the bare mesh gives a plane there,
    // the rocky one not for a 0.2 m ball, yes for a small one (agreeing with its probe).
    let mut checked = 0;
    for f in (0..mesh.faces().len()).step_by(97) {
        let n = face_normal(&mesh, f);
        let c = face_centroid(&mesh, f) + n * 0.2;
        if bare.local_plane(&c, 0.2).is_none() {
            continue;
        }
        let side = n.cross(&Vector3::x()).normalize();
        let b = Boulders::new(vec![Boulder { centre: c + side * 0.9, radius_m: 0.5 }]).unwrap();
        let rocky = castalia_terrain(0.0).with_boulders(b);
        assert!(rocky.local_plane(&c, 0.2).is_none(), "face {f}");
        let plane = rocky.local_plane(&c, 0.01).unwrap();
        check_ball(&rocky, &plane, &c, 0.01, &mut rng, 50);
        checked += 1;
        if checked == 5 {
            break;
        }
    }
    assert_eq!(checked, 5);
    let (s, f) = surface_point(&mesh, &mut rng);
    let n = face_normal(&mesh, f);
    // On a vertex or an edge: never a plane.
    for v in &mesh.faces()[f] {
        let p = p3(mesh.vertices()[*v as usize]) + n * 0.1;
        assert!(bare.local_plane(&p, 0.05).is_none());
    }
    let [a, b2, _] = triangle(&mesh, f);
    assert!(bare.local_plane(&(Point3::from((a.coords + b2.coords) * 0.5) + n * 0.1), 0.05).is_none());
    // Far from the surface (beyond the band) or with a ball reaching past it: none.
    assert!(bare.local_plane(&(s + n * 50.0), 0.1).is_none());
    assert!(bare.local_plane(&(s + n * 0.1), 10.0).is_none());
    assert!(bare.local_plane(&Point3::new(1e5, 0.0, 0.0), 0.1).is_none());
    assert!(bare.local_plane(&(s + n * 0.1), f64::NAN).is_none());
}
