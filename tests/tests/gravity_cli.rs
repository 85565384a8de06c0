//! `hopswarm gravity` on Castalia reproduces `shared/data/castalia/reference_points.csv`
//! (ESA polyhedral-gravity 3.3.1, cross-checked to 1.3e-12; see its header) to 1e-10 relative
//! in the potential and 1e-10 of |a| in each acceleration component, and refuses bad input.

use hopswarm_tests::{bin, root};
use std::io::Write;
use std::process::{Command, Stdio};

fn shared(rel: &str) -> std::path::PathBuf {
    let p = root().join("../shared/data").join(rel);
    assert!(p.exists(), "{} is missing (shared/ must sit beside the repository)", p.display());
    p
}

fn gravity(args: &[&str], stdin: &str) -> std::process::Output {
    let mut child = Command::new(bin("hopswarm"))
        .arg("gravity")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // the program may refuse its arguments before reading stdin
    let _ = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    child.wait_with_output().unwrap()
}

#[test]
fn castalia_reference_points_from_stdin() {
    let reference = std::fs::read_to_string(shared("castalia/reference_points.csv")).unwrap();
    let rows: Vec<Vec<f64>> = reference
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("label"))
        .map(|l| l.split(',').skip(1).map(|f| f.parse().unwrap()).collect())
        .collect();
    let input: String = std::iter::once("x_m,y_m,z_m".to_string())
        .chain(rows.iter().map(|r| format!("{:?},{:?},{:?}", r[0], r[1], r[2])))
        .collect::<Vec<_>>()
        .join("\n");
    let shape = shared("castalia/castalia.obj");
    let out = gravity(&["--shape", shape.to_str().unwrap(), "--units", "km", "--density", "2100"], &input);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_m,y_m,z_m,potential,ax,ay,az"));
    let got: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect();
    assert_eq!(got.len(), rows.len());
    for (g, r) in got.iter().zip(&rows) {
        assert!(((g[3] - r[3]) / r[3]).abs() < 1e-10, "potential at {:?}: {} vs {}", &r[..3], g[3], r[3]);
        let norm = (r[4] * r[4] + r[5] * r[5] + r[6] * r[6]).sqrt();
        for c in 4..7 {
            assert!(((g[c] - r[c]) / norm).abs() < 1e-10, "component {c} at {:?}: {} vs {}", &r[..3], g[c], r[c]);
        }
    }
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let shape = shared("castalia/castalia.obj");
    let cases: Vec<(Vec<String>, &str, &str)> = vec![
        (vec!["--density".into(), "-5".into()], "x_m,y_m,z_m\n1,2,3\n", "--density -5 is out of range"),
        (vec!["--density".into(), "2100".into()], "x,y,z\n1,2,3\n", "expected the header `x_m,y_m,z_m`"),
        (vec!["--density".into(), "2100".into()], "x_m,y_m,z_m\n1,nan,3\n", "line 2: expected three finite numbers"),
    ];
    for (extra, input, want) in cases {
        let mut args = vec!["--shape".to_string(), shape.display().to_string(), "--units".into(), "km".into()];
        args.extend(extra);
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = gravity(&argv, input);
        assert_eq!(out.status.code(), Some(2), "{want}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(want), "{err}");
    }
    // a broken mesh (one face flipped) names the face
    let obj = std::fs::read_to_string(&shape).unwrap();
    let mut flipped = false;
    let broken: String = obj
        .lines()
        .map(|l| {
            if !flipped && l.starts_with("f ") {
                flipped = true;
                let v: Vec<&str> = l.split_whitespace().collect();
                format!("f {} {} {}", v[1], v[3], v[2])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let bad = tmp.path().join("broken.obj");
    std::fs::write(&bad, broken).unwrap();
    let out =
        gravity(&["--shape", bad.to_str().unwrap(), "--units", "km", "--density", "2100"], "x_m,y_m,z_m\n0,0,0\n");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("broken.obj") && err.contains("face 0 (line 2053): flipped"), "{err}");
}
