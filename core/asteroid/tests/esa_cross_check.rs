//! Cross-check against ESA's polyhedral-gravity 3.3.1 (PyPI; Schuhmacher et al., "Efficient
//! polyhedral gravity modeling in modern C++ and Python", JOSS 2024), an independent
//! implementation (Tsoulis' line-integral formulation), run through
//! `tests/python/check_gravity_esa.py` in the repository's venv.
//!
//! 200 seeded points: 65 inside (0-150 m below the surface along the face normal), 70 near (0-100
//! m above) and 65 far (2-10 km from the centre, random directions); none on a vertex (where ESA
//! returns NaN). Tolerance 1e-9 relative in the potential and in each acceleration component,
//! relative to `max(|a_esa,k|, 1e-6 |a_esa|)` inside and near; far, components are relative to
//! `|a_esa|`, because ESA's own float64 rounding there reaches 6.5e-11 of `|a|` at 10 km
//! (measured against 40-digit arithmetic, see castalia_reference.rs), far more than 1e-9 of a
//! component that happens to be 1e-3 of the vector.

mod common;
use common::*;
use std::path::PathBuf;
use std::process::Command;

const FAR_M: f64 = 2000.0;

fn repo_root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn points() -> Vec<[f64; 3]> {
    let mesh = castalia_mesh();
    let mut rng = SplitMix64(0xe5a_2024);
    let mut pts = Vec::with_capacity(200);
    for i in 0..200 {
        let p = if i < 65 {
            let (q, n) = surface_point(&mesh, &mut rng);
            offset(q, n, -rng.range(0.0, 150.0))
        } else if i < 135 {
            let (q, n) = surface_point(&mesh, &mut rng);
            offset(q, n, rng.range(0.0, 100.0))
        } else {
            let r = rng.range(FAR_M, 10_000.0);
            rng.direction().map(|d| d * r)
        };
        assert!(!mesh.vertices().contains(&p), "point {i} is on a vertex");
        pts.push(p);
    }
    pts
}

/// Runs ESA on `pts`; rows of (potential, ax, ay, az).
fn esa(pts: &[[f64; 3]]) -> Vec<[f64; 4]> {
    let root = repo_root();
    let python = root.join(".venv/bin/python");
    let script = root.join("tests/python/check_gravity_esa.py");
    assert!(
        python.exists(),
        "{} is missing: run tests/python/setup_venv.sh to create the venv with polyhedral-gravity",
        python.display()
    );
    let dir = std::env::temp_dir().join(format!("hopswarm-esa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    let mut text = String::from("x_m,y_m,z_m\n");
    for p in pts {
        text.push_str(&format!("{:?},{:?},{:?}\n", p[0], p[1], p[2]));
    }
    std::fs::write(&input, text).unwrap();
    let out = Command::new(&python).arg(&script).arg(&input).arg(&output).current_dir(&root).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.code() != Some(2),
        "polyhedral_gravity is not installed in {}: run tests/python/setup_venv.sh ({stderr})",
        python.display()
    );
    assert!(out.status.success(), "check_gravity_esa.py failed: {stderr}");
    let result = std::fs::read_to_string(&output).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let rows = csv_rows(&result);
    assert_eq!(rows[0], ["x_m", "y_m", "z_m", "potential", "ax", "ay", "az"]);
    assert_eq!(rows.len(), pts.len() + 1);
    rows[1..]
        .iter()
        .zip(pts)
        .map(|(r, p)| {
            let x: Vec<f64> = r.iter().map(|s| s.parse().unwrap()).collect();
            assert_eq!([x[0], x[1], x[2]], *p, "ESA output rows out of order");
            [x[3], x[4], x[5], x[6]]
        })
        .collect()
}

#[test]
fn matches_esa_polyhedral_gravity_at_200_points_to_1e9() {
    let pts = points();
    let esa = esa(&pts);
    let body = castalia();
    let (mut wu, mut wnear, mut wfar, mut wfar_strict) =
        (Worst::default(), Worst::default(), Worst::default(), Worst::default());
    for (i, (p, e)) in pts.iter().zip(&esa).enumerate() {
        let s = body.eval(*p);
        assert!(e.iter().all(|x| x.is_finite()), "ESA returned non-finite values at point {i} {p:?}");
        wu.see(rel(s.potential, e[0]), || format!("point {i} {p:?}"));
        let a = [e[1], e[2], e[3]];
        let an = norm(a);
        for k in 0..3 {
            let at = || format!("point {i} {p:?} a[{k}]: ours {:e} ESA {:e}", s.accel[k], a[k]);
            if norm(*p) >= FAR_M {
                wfar.see((s.accel[k] - a[k]).abs() / an, at);
                wfar_strict.see(component_rel(s.accel[k], a[k], an, 0.0), at);
            } else {
                wnear.see(component_rel(s.accel[k], a[k], an, 0.0), at);
            }
        }
    }
    eprintln!("ESA: worst potential {:.1e} ({})", wu.err, wu.at);
    eprintln!("ESA: worst component inside/near {:.1e} ({})", wnear.err, wnear.at);
    eprintln!("ESA: worst component far / |a| {:.1e} ({})", wfar.err, wfar.at);
    eprintln!("ESA: (far, per component, not asserted {:.1e} ({}))", wfar_strict.err, wfar_strict.at);
    assert!(wu.err <= 1e-9, "potential {wu:?}");
    assert!(wnear.err <= 1e-9, "component {wnear:?}");
    assert!(wfar.err <= 1e-9, "far component {wfar:?}");
}
