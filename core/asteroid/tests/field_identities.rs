//! Identities every exact gravity field obeys, checked on Castalia and the cube: Poisson's and
//! Laplace's equations, the symmetry of the tensor and its agreement with a finite-difference
//! Jacobian of the acceleration, the far field of a point mass, and finite values on every
//! vertex, edge and face.

mod common;
use common::*;
use hopswarm_asteroid::{GravitySample, Polyhedron, GRAVITATIONAL_CONSTANT};
use std::f64::consts::PI;

fn tensor_norm(t: &[[f64; 3]; 3]) -> f64 {
    t.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

fn trace(s: &GravitySample) -> f64 {
    s.gradient[0][0] + s.gradient[1][1] + s.gradient[2][2]
}

/// Poisson: trace = -4 pi G rho inside, Laplace: 0 outside (Werner & Scheeres 1997, eq. for
/// the Laplacian: `-G rho sum omega_f`), -2 pi G rho exactly on a face (the mean of the two
/// sides). Tolerance 1e-9 of |tensor|. 300 seeded points 1-50 m below and 1-100 m above
/// Castalia's surface along the face normal (the README's ray test shows the outward ray from a
/// face meets no other face) and 100 at 1-20 km; the cube's face centres.
#[test]
fn trace_is_minus_4_pi_g_rho_inside_and_zero_outside() {
    let mesh = castalia_mesh();
    let body = castalia();
    let inside_trace = -4.0 * PI * GRAVITATIONAL_CONSTANT * CASTALIA_DENSITY;
    let mut rng = SplitMix64(0x1ab1ace);
    let mut worst = Worst::default();
    for i in 0..400 {
        let (p, want) = if i < 300 {
            let (q, n) = surface_point(&mesh, &mut rng);
            if i % 2 == 0 {
                (offset(q, n, -rng.range(1.0, 50.0)), inside_trace)
            } else {
                (offset(q, n, rng.range(1.0, 100.0)), 0.0)
            }
        } else {
            (rng.direction().map(|d| d * rng.range(1e3, 2e4)), 0.0)
        };
        let s = body.eval(p);
        worst.see((trace(&s) - want).abs() / tensor_norm(&s.gradient), || format!("{p:?} want {want:e}"));
    }
    eprintln!("castalia trace: worst {:.1e} at {}", worst.err, worst.at);
    assert!(worst.err <= 1e-9, "{worst:?}");

    let cube = Polyhedron::new(&cube_mesh(), 1.0, GRAVITATIONAL_CONSTANT).unwrap();
    for p in [[1.0, 0.0, 0.0], [0.0, -1.0, 0.3], [0.2, 0.1, 1.0]] {
        let s = cube.eval(p);
        let want = -2.0 * PI * GRAVITATIONAL_CONSTANT;
        assert!((trace(&s) - want).abs() <= 1e-9 * tensor_norm(&s.gradient), "cube face {p:?}: {}", trace(&s));
    }
}

/// The tensor is symmetric (exactly, by construction) and equals the Jacobian of the
/// acceleration by central differences with Richardson extrapolation (step 0.2 m and 0.1 m,
/// error O(h^4)), at seeded points 10-100 m above and 10-50 m below Castalia's surface and 1-5 km
/// out. Tolerance 1e-8 of |tensor| (measured 1.6e-10), set by the finite differences.
#[test]
fn tensor_is_symmetric_and_the_jacobian_of_the_acceleration() {
    let mesh = castalia_mesh();
    let body = castalia();
    let mut rng = SplitMix64(0xd1ff);
    let mut worst = Worst::default();
    for i in 0..60 {
        let p = match i % 3 {
            0 => {
                let (q, n) = surface_point(&mesh, &mut rng);
                offset(q, n, rng.range(10.0, 100.0))
            }
            1 => {
                let (q, n) = surface_point(&mesh, &mut rng);
                offset(q, n, -rng.range(10.0, 50.0))
            }
            _ => rng.direction().map(|d| d * rng.range(1e3, 5e3)),
        };
        let s = body.eval(p);
        let t = s.gradient;
        for a in 0..3 {
            for b in 0..3 {
                assert_eq!(t[a][b], t[b][a], "tensor not symmetric at {p:?}");
            }
        }
        let diff = |h: f64, k: usize| {
            let (mut hi, mut lo) = (p, p);
            hi[k] += h;
            lo[k] -= h;
            let (a, b) = (body.accel_potential(hi).1, body.accel_potential(lo).1);
            [0, 1, 2].map(|c| (a[c] - b[c]) / (2.0 * h))
        };
        for k in 0..3 {
            let (d1, d2) = (diff(0.2, k), diff(0.1, k));
            for c in 0..3 {
                let fd = (4.0 * d2[c] - d1[c]) / 3.0;
                worst.see((fd - t[c][k]).abs() / tensor_norm(&t), || format!("{p:?} T[{c}][{k}]"));
            }
        }
    }
    eprintln!("tensor vs finite differences: worst {:.1e} at {}", worst.err, worst.at);
    assert!(worst.err <= 1e-8, "{worst:?}");
}

/// Far away the body is a point mass GM at its centroid: `U r / GM -> 1` and `a r^2 / GM -> -r`,
/// with the quadrupole correction bounded by `(R / r)^2` (R = Castalia's largest vertex distance,
/// 0.8-0.9 km) and the centroid offset by `R / r` times 1e-4 (the centroid is 0.14 m from the
/// origin). Up to 1000 km: beyond, float64 rounding (growing as `r^2`, 2.4e-10 of |a| at 1000 km
/// and 3e-8 at 10,000 km against 40-digit arithmetic) overtakes the quadrupole.
#[test]
fn far_field_is_gm_over_r() {
    let mesh = castalia_mesh();
    let body = castalia();
    let gm = body.gm_m3_s2();
    let big_r = mesh.vertices().iter().map(|v| norm(*v)).fold(0.0, f64::max);
    assert!((800.0..900.0).contains(&big_r), "largest vertex distance {big_r} m");
    let mut rng = SplitMix64(0xfa7);
    for r in [1e4, 3e4, 1e5, 3e5, 1e6] {
        let bound = (big_r / r).powi(2) + 1e-4 * big_r / r;
        for _ in 0..10 {
            let d = rng.direction();
            let (u, a) = body.accel_potential(d.map(|x| x * r));
            assert!((u * r / gm - 1.0).abs() <= bound, "U at {r} m along {d:?}: {}", u * r / gm);
            let radial: [f64; 3] = std::array::from_fn(|k| a[k] * r * r / gm + d[k]);
            assert!(norm(radial) <= 3.0 * bound, "a at {r} m along {d:?}: {radial:?}");
        }
    }
}

/// Exactly on every vertex, every edge midpoint and every face centroid of Castalia and the cube,
/// the potential, the acceleration and the tensor are finite, the potential is positive and
/// the acceleration points inward (`a . n < 0` at face centroids).
#[test]
fn finite_on_every_vertex_edge_and_face() {
    for (name, mesh, density) in [("castalia", castalia_mesh(), CASTALIA_DENSITY), ("cube", cube_mesh(), 1.0)] {
        let body = Polyhedron::new(&mesh, density, GRAVITATIONAL_CONSTANT).unwrap();
        let finite = |s: &GravitySample| {
            s.potential.is_finite()
                && s.potential > 0.0
                && s.accel.iter().chain(s.gradient.iter().flatten()).all(|x| x.is_finite())
        };
        for (i, v) in mesh.vertices().iter().enumerate() {
            let s = body.eval(*v);
            assert!(finite(&s), "{name} vertex {i}: {s:?}");
        }
        for (f, tri) in mesh.faces().iter().enumerate() {
            let t = mesh.triangle(f);
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let mid = std::array::from_fn(|c| 0.5 * (a[c] + b[c]));
                let s = body.eval(mid);
                assert!(finite(&s), "{name} edge {}-{} midpoint: {s:?}", tri[k], tri[(k + 1) % 3]);
            }
            let c = std::array::from_fn(|k| (t[0][k] + t[1][k] + t[2][k]) / 3.0);
            let s = body.eval(c);
            let n = cross_ab(t);
            assert!(finite(&s), "{name} face {f} centroid: {s:?}");
            assert!(s.accel.iter().zip(n).map(|(a, n)| a * n).sum::<f64>() < 0.0, "{name} face {f}: not inward");
        }
    }
}

/// The field is continuous through the surface: 1 nm above and below a vertex, an edge midpoint
/// and a face centroid of Castalia, the potential and acceleration equal the on-surface values
/// to 1e-9 relative.
#[test]
fn continuous_across_vertex_edge_and_face() {
    let mesh = castalia_mesh();
    let body = castalia();
    let t = mesh.triangle(333);
    let n = cross_ab(t).map(|x| x / norm(cross_ab(t)));
    let points = [
        t[0],
        std::array::from_fn(|k| 0.5 * (t[0][k] + t[1][k])),
        std::array::from_fn(|k| (t[0][k] + t[1][k] + t[2][k]) / 3.0),
    ];
    for p in points {
        let (u0, a0) = body.accel_potential(p);
        for h in [-1e-9, 1e-9] {
            let (u, a) = body.accel_potential(offset(p, n, h));
            assert!(rel(u, u0) < 1e-9, "potential jumps at {p:?} + {h} n: {u} vs {u0}");
            let d: [f64; 3] = std::array::from_fn(|k| a[k] - a0[k]);
            assert!(norm(d) < 1e-9 * norm(a0), "acceleration jumps at {p:?} + {h} n: {a:?} vs {a0:?}");
        }
    }
}

/// Same input, same bits; `accel_potential` gives exactly `eval`'s potential and acceleration.
#[test]
fn deterministic_and_accel_potential_matches_eval() {
    let body = castalia();
    let again = castalia();
    let mut rng = SplitMix64(7);
    for _ in 0..50 {
        let p = rng.direction().map(|d| d * rng.range(0.0, 3000.0));
        let (s, t) = (body.eval(p), again.eval(p));
        assert_eq!(format!("{s:?}"), format!("{t:?}"));
        assert_eq!(body.accel_potential(p), (s.potential, s.accel));
    }
}

mod properties {
    use super::*;
    use hopswarm_asteroid::Mesh;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Points snapped to a 0.25 m grid around the cube land on faces, edges and vertices
        /// often: every value is finite, the tensor symmetric, and its trace -4 pi G rho
        /// strictly inside, 0 strictly outside (1e-9 of |tensor|).
        #[test]
        fn cube_grid_points_are_finite(i in -12i32..=12, j in -12i32..=12, k in -12i32..=12) {
            let cube = Polyhedron::new(&cube_mesh(), 1.0, GRAVITATIONAL_CONSTANT).unwrap();
            let p = [i, j, k].map(|c| 0.25 * c as f64);
            let s = cube.eval(p);
            prop_assert!(s.potential.is_finite() && s.potential > 0.0);
            prop_assert!(s.accel.iter().chain(s.gradient.iter().flatten()).all(|x| x.is_finite()), "{:?}", s);
            let m = p.iter().fold(0.0f64, |m, c| m.max(c.abs()));
            let want = if m < 1.0 { -4.0 * PI * GRAVITATIONAL_CONSTANT } else if m > 1.0 { 0.0 } else { trace(&s) };
            prop_assert!((trace(&s) - want).abs() <= 1e-9 * tensor_norm(&s.gradient), "{:?}: {}", p, trace(&s));
        }

        /// Translating the body and the point together changes nothing but rounding (1e-12 relative).
        #[test]
        fn translation_invariant(t in prop::array::uniform3(-1e3f64..1e3), p in prop::array::uniform3(-4f64..4.0)) {
            let cube = cube_mesh();
            let moved = Mesh::new(cube.vertices().iter().map(|v| [v[0] + t[0], v[1] + t[1], v[2] + t[2]]).collect(), cube.faces().to_vec()).unwrap();
            let (a, b) = (Polyhedron::new(&cube, 1.0, 1.0).unwrap(), Polyhedron::new(&moved, 1.0, 1.0).unwrap());
            let (ua, aa) = a.accel_potential(p);
            let (ub, ab) = b.accel_potential([p[0] + t[0], p[1] + t[1], p[2] + t[2]]);
            prop_assert!(rel(ub, ua) < 1e-12, "{} vs {}", ub, ua);
            let d: [f64; 3] = std::array::from_fn(|k| ab[k] - aa[k]);
            prop_assert!(norm(d) < 1e-12 * norm(aa), "{:?} vs {:?}", ab, aa);
        }
    }
}
