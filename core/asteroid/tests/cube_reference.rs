//! The cube [-1, 1]^3 m at density 1 kg/m^3 against its closed-form solution: inside, exactly
//! on faces, edges and vertices, and outside.

mod common;
use common::*;
use hopswarm_asteroid::{Polyhedron, GRAVITATIONAL_CONSTANT};

/// Where the reference vector vanishes (the centre), components are measured against
/// `1e-4 G rho (1 m)`: with the 1e-10 tolerance, an absolute 1e-14 of the cube's field scale.
const ZERO_FLOOR: f64 = 1e-4 * GRAVITATIONAL_CONSTANT;

fn cube() -> Polyhedron {
    Polyhedron::new(&cube_mesh(), 1.0, GRAVITATIONAL_CONSTANT).unwrap()
}

/// `data/reference/cube_reference.csv`: the analytic cube solution (ESA polyhedral-gravity
/// v3.3.1 test resources), rows labelled by where the point is. Tolerance 1e-10 relative in the
/// potential and each component (`max(|ref|, 1e-6 |a|, ZERO_FLOOR)`). Points on a face, edge or vertex must give finite
/// values, tensor included.
#[test]
fn matches_cube_reference_to_1e10() {
    let body = cube();
    let rows = csv_rows(&read_data("reference/cube_reference.csv"));
    assert_eq!(rows[0], ["x_m", "y_m", "z_m", "potential", "ax", "ay", "az", "kind"]);
    let (mut wu, mut wa) = (Worst::default(), Worst::default());
    let mut kinds = std::collections::BTreeSet::new();
    for row in &rows[1..] {
        let x: Vec<f64> = row[..7].iter().map(|s| s.parse().unwrap()).collect();
        let kind = row[7].as_str();
        kinds.insert(kind.split(' ').next().unwrap_or("").to_owned());
        let s = body.eval([x[0], x[1], x[2]]);
        let finite = s.potential.is_finite()
            && s.accel.iter().all(|a| a.is_finite())
            && s.gradient.iter().flatten().all(|t| t.is_finite());
        assert!(finite, "{kind} ({}, {}, {}): not finite: {s:?}", x[0], x[1], x[2]);
        let want = [x[4], x[5], x[6]];
        wu.see(rel(s.potential, x[3]), || kind.to_owned());
        for k in 0..3 {
            wa.see(component_rel(s.accel[k], want[k], norm(want), ZERO_FLOOR), || format!("{kind} a[{k}]"));
        }
    }
    for k in ["inside", "on", "outside"] {
        assert!(kinds.contains(k), "cube_reference.csv has no '{k}' rows: {kinds:?}");
    }
    eprintln!(
        "cube_reference.csv ({} rows): worst potential {:.1e} ({}), component {:.1e} ({})",
        rows.len() - 1,
        wu.err,
        wu.at,
        wa.err,
        wa.at
    );
    assert!(wu.err <= 1e-10 && wa.err <= 1e-10, "potential {wu:?}, acceleration {wa:?}");
}

/// Closed form of a rectangular prism (MacMillan 1930; Nagy, Papp & Benedek 2000, J. Geodesy 74,
/// eqs 6 and 8 with the sign of `U > 0`) at `p`: potential and `+grad U`, for the prism
/// `[lo, hi]^3` at `G rho = gr`. Singular terms (a log or an atan multiplied by a zero
/// coordinate) are zero, their limit.
fn prism(p: [f64; 3], lo: f64, hi: f64, gr: f64) -> (f64, [f64; 3]) {
    // ln(z + r), rewritten as ln((x^2 + y^2) / (r - z)) for z < 0 to avoid cancellation.
    let ln_plus =
        |x: f64, y: f64, z: f64, r: f64| if z >= 0.0 { (z + r).ln() } else { ((x * x + y * y) / (r - z)).ln() };
    let xlog = |c: f64, x: f64, y: f64, z: f64, r: f64| if c == 0.0 { 0.0 } else { c * ln_plus(x, y, z, r) };
    let xatan = |c: f64, a: f64, b: f64, r: f64| if c == 0.0 { 0.0 } else { c * (a * b / (c * r)).atan() };
    let (mut u, mut a) = (0.0, [0.0; 3]);
    for corner in 0..8 {
        let b = [corner & 1, corner >> 1 & 1, corner >> 2 & 1];
        let sign = if (b[0] + b[1] + b[2]) % 2 == 1 { 1.0 } else { -1.0 };
        let [x, y, z]: [f64; 3] = std::array::from_fn(|k| if b[k] == 1 { hi } else { lo } - p[k]);
        let r = (x * x + y * y + z * z).sqrt();
        u += sign
            * (xlog(x * y, x, y, z, r) + xlog(y * z, y, z, x, r) + xlog(z * x, z, x, y, r)
                - 0.5 * (xatan(x, y, z, r) * x + xatan(y, z, x, r) * y + xatan(z, x, y, r) * z));
        a[0] -= sign * (xlog(y, x, y, z, r) + xlog(z, z, x, y, r) - xatan(x, y, z, r));
        a[1] -= sign * (xlog(z, y, z, x, r) + xlog(x, x, y, z, r) - xatan(y, z, x, r));
        a[2] -= sign * (xlog(x, z, x, y, r) + xlog(y, y, z, x, r) - xatan(z, x, y, r));
    }
    (gr * u, a.map(|c| gr * c))
}

/// The full 9261-point grid of ESA's `analytic_cube_solution_density1.txt` ([-5, 5]^3 m, step
/// 0.5 m: 125 points inside or on the cube, of them 98 on faces, edges or vertices), which the
/// reference file samples, against the closed form above, evaluated here independently.
/// Tolerance 1e-10 as above. The closed form is first checked against the reference rows.
#[test]
fn matches_closed_form_on_9261_point_grid() {
    let body = cube();
    let gr = GRAVITATIONAL_CONSTANT;
    for row in &csv_rows(&read_data("reference/cube_reference.csv"))[1..] {
        let x: Vec<f64> = row[..7].iter().map(|s| s.parse().unwrap()).collect();
        let (u, a) = prism([x[0], x[1], x[2]], -1.0, 1.0, gr);
        let want = [x[4], x[5], x[6]];
        assert!(rel(u, x[3]) < 1e-11, "closed form potential at {row:?}: {u:e}");
        for k in 0..3 {
            assert!(
                component_rel(a[k], want[k], norm(want), ZERO_FLOOR) < 1e-11,
                "closed form a[{k}] at {row:?}: {a:?}"
            );
        }
    }
    let (mut wu, mut wa) = (Worst::default(), Worst::default());
    let mut boundary = 0;
    for i in 0..21 * 21 * 21 {
        let p = [i / 441, i / 21 % 21, i % 21].map(|k| -5.0 + 0.5 * k as f64);
        let on = p.iter().filter(|c| c.abs() == 1.0).count() > 0 && p.iter().all(|c| c.abs() <= 1.0);
        boundary += usize::from(on);
        let s = body.eval(p);
        assert!(
            s.potential.is_finite() && s.accel.iter().chain(s.gradient.iter().flatten()).all(|v| v.is_finite()),
            "not finite at {p:?}: {s:?}"
        );
        let (u, a) = prism(p, -1.0, 1.0, gr);
        wu.see(rel(s.potential, u), || format!("{p:?}"));
        for k in 0..3 {
            wa.see(component_rel(s.accel[k], a[k], norm(a), ZERO_FLOOR), || {
                format!("{p:?} a[{k}]: {:e} vs {:e}", s.accel[k], a[k])
            });
        }
    }
    assert_eq!(boundary, 98);
    eprintln!(
        "9261-point cube grid: worst potential {:.1e} at {}, component {:.1e} at {}",
        wu.err, wu.at, wa.err, wa.at
    );
    assert!(wu.err <= 1e-10 && wa.err <= 1e-10, "potential {wu:?}, acceleration {wa:?}");
}
