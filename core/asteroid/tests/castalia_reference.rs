//! Castalia (Hudson & Ostro 1994 radar model, km scaled to m, density 2100 kg/m^3) against
//! reference values, and its mass properties.
//!
//! Error measure for acceleration components (see `common::component_rel`): each component
//! relative to `max(|ref_k|, 1e-6 |a_ref|)` at points inside the body or near its surface. At far
//! points (2 km and more from the centre) components are measured relative to `|a_ref|`: there
//! every double-precision polyhedron code loses the last digits of components that are 1e-5 of
//! the vector. Measured against 40-digit arithmetic (tests/data/castalia_40digit.csv), ESA's
//! values in reference_points.csv are off by 6.4e-6 of their own size in `az` at 10 km
//! (6.5e-11 of `|a|`, 5.4e-12 in the potential); this crate is off by 1.6e-9 of `az`
//! (1.7e-14 of `|a|`, 1.7e-14 in the potential).

mod common;
use common::*;

/// Points this far from the centre (m) count as far (Castalia reaches 860 m).
const FAR_M: f64 = 2000.0;

struct Row {
    label: String,
    p: [f64; 3],
    potential: f64,
    accel: [f64; 3],
}

fn rows(rel: &str, text: &str) -> Vec<Row> {
    let rows = csv_rows(text);
    assert_eq!(rows[0], ["label", "x_m", "y_m", "z_m", "potential", "ax", "ay", "az"], "{rel}: header");
    rows[1..]
        .iter()
        .map(|r| {
            let x: Vec<f64> =
                r[1..].iter().map(|s| s.parse().unwrap_or_else(|_| panic!("{rel}: bad number {s}"))).collect();
            Row { label: r[0].clone(), p: [x[0], x[1], x[2]], potential: x[3], accel: [x[4], x[5], x[6]] }
        })
        .collect()
}

/// Worst (potential, near component, far component) errors of this crate against `rows`.
fn compare(rows: &[Row]) -> (Worst, Worst, Worst) {
    let body = castalia();
    let (mut wu, mut wnear, mut wfar) = (Worst::default(), Worst::default(), Worst::default());
    for row in rows {
        let s = body.eval(row.p);
        let (u2, a2) = body.accel_potential(row.p);
        assert_eq!((u2, a2), (s.potential, s.accel), "accel_potential differs from eval at {}", row.label);
        wu.see(rel(s.potential, row.potential), || row.label.clone());
        let an = norm(row.accel);
        let far = norm(row.p) >= FAR_M;
        for k in 0..3 {
            let at = || format!("{} a[{k}]: got {:e} want {:e}", row.label, s.accel[k], row.accel[k]);
            if far {
                wfar.see((s.accel[k] - row.accel[k]).abs() / an, at);
            } else {
                wnear.see(component_rel(s.accel[k], row.accel[k], an, 0.0), at);
            }
        }
    }
    (wu, wnear, wfar)
}

/// `data/castalia/reference_points.csv` (ESA polyhedral-gravity 3.3.1; header: cross-checked
/// by an independent Werner-Scheeres code). Tolerance 1e-10 relative: potential; each component
/// inside and near the body; components relative to `|a|` at the two far rows (see module docs).
#[test]
fn matches_reference_points_to_1e10() {
    let rel_path = "castalia/reference_points.csv";
    let (wu, wnear, wfar) = compare(&rows(rel_path, &read_data(rel_path)));
    eprintln!("reference_points.csv: worst potential {:.1e} ({})", wu.err, wu.at);
    eprintln!("reference_points.csv: worst component near {:.1e} ({})", wnear.err, wnear.at);
    eprintln!("reference_points.csv: worst component far, / |a| {:.1e} ({})", wfar.err, wfar.at);
    assert!(wu.err <= 1e-10, "potential: {wu:?}");
    assert!(wnear.err <= 1e-10, "component: {wnear:?}");
    assert!(wfar.err <= 1e-10, "far component: {wfar:?}");
}

/// `tests/data/castalia_40digit.csv`: the same points and four more, Werner & Scheeres in
/// 40-digit arithmetic from the same float64 inputs (tests/data/castalia_40digit.py), i.e. the
/// exact answer for this mesh. Measures the float64 rounding of this crate. Tolerances: 1e-12
/// in the potential (measured 5.5e-14, at 20 km), 1e-10 for each component near the body
/// (measured 1.8e-14), 1e-12 of `|a|` far (measured 9.8e-14, at 20 km).
#[test]
fn matches_40_digit_reference() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/castalia_40digit.csv");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let (wu, wnear, wfar) = compare(&rows("castalia_40digit.csv", &text));
    eprintln!("40-digit: worst potential {:.1e} ({})", wu.err, wu.at);
    eprintln!("40-digit: worst component near {:.1e} ({})", wnear.err, wnear.at);
    eprintln!("40-digit: worst component far, / |a| {:.1e} ({})", wfar.err, wfar.at);
    assert!(wu.err <= 1e-12, "potential: {wu:?}");
    assert!(wnear.err <= 1e-10, "component: {wnear:?}");
    assert!(wfar.err <= 1e-12, "far component: {wfar:?}");
}

/// `data/castalia/README.md` ("Checks done here"): 2048 vertices, 4092 faces, 6138 edges,
/// volume 0.667817 km^3, area 4.2557 km^2, centroid (0.038, 0.021, -0.133) m, inertia diagonal to
/// 1.4e-4 with z the maximum and x the minimum moment; at 2100 kg/m^3 and G = 6.67430e-11 mass
/// 1.402415e12 kg and GM 93.601409 m^3/s^2 (reference_points.csv header). Tolerance: half a unit
/// in the last printed digit.
#[test]
fn castalia_mass_properties_match_readme() {
    let mesh = castalia_mesh();
    assert_eq!((mesh.vertices().len(), mesh.faces().len(), mesh.edge_count()), (2048, 4092, 6138));
    let close = |got: f64, want: f64, half_ulp: f64, what: &str| {
        assert!((got - want).abs() <= half_ulp, "{what}: got {got}, want {want} +- {half_ulp}");
    };
    close(mesh.volume_m3() / 1e9, 0.667817, 0.5e-6, "volume km^3");
    close(mesh.surface_area_m2() / 1e6, 4.2557, 0.5e-4, "area km^2");
    let c = mesh.centroid_m();
    close(c[0], 0.038, 0.5e-3, "centroid x m");
    close(c[1], 0.021, 0.5e-3, "centroid y m");
    close(c[2], -0.133, 0.5e-3, "centroid z m");
    let j = mesh.inertia_unit_density();
    let off = j[0][1].abs().max(j[0][2].abs()).max(j[1][2].abs());
    close(off / j[2][2], 1.4e-4, 0.5e-5, "largest off-diagonal / largest diagonal");
    assert!(j[2][2] > j[1][1] && j[1][1] > j[0][0], "z max, x min moment: {j:?}");
    for i in 0..3 {
        for k in 0..3 {
            assert_eq!(j[i][k], j[k][i], "inertia symmetric");
        }
    }
    let body = castalia();
    close(body.mass_kg() / 1e12, 1.402415, 0.5e-6, "mass 1e12 kg");
    close(body.gm_m3_s2(), 93.601409, 0.5e-6, "GM m^3/s^2");
    assert_eq!(body.mesh_hash(), mesh.content_hash());
}
