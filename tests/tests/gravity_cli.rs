//! `hopswarm gravity` on Castalia reproduces `data/castalia/reference_points.csv`
//! (ESA polyhedral-gravity 3.3.1, cross-checked to 1.3e-12; see its header) to 1e-10 relative
//! in the potential and 1e-10 of |a| in each acceleration component, and refuses bad input.

use hopswarm_tests::{bin, root};
use std::io::Write;
use std::process::{Command, Stdio};

fn data(rel: &str) -> std::path::PathBuf {
    let p = root().join("data").join(rel);
    assert!(p.exists(), "{} is missing (see data/README.md)", p.display());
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
    let reference = std::fs::read_to_string(data("castalia/reference_points.csv")).unwrap();
    let rows: Vec<Vec<f64>> = reference
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("label"))
        .map(|l| l.split(',').skip(1).map(|f| f.parse().unwrap()).collect())
        .collect();
    let input: String = std::iter::once("x_m,y_m,z_m".to_string())
        .chain(rows.iter().map(|r| format!("{:?},{:?},{:?}", r[0], r[1], r[2])))
        .collect::<Vec<_>>()
        .join("\n");
    let shape = data("castalia/castalia.obj");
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
    let shape = data("castalia/castalia.obj");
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

/// Points above Castalia's faces: each `step`-th face's centroid moved `h` m along its outward
/// normal, with `h` spread over 0-100 m (0 for every 4th point: on the surface).
fn castalia_band_points(step: usize) -> Vec<[f64; 3]> {
    let obj = std::fs::read_to_string(data("castalia/castalia.obj")).unwrap();
    let mut v: Vec<[f64; 3]> = Vec::new();
    let mut points = Vec::new();
    let mut face = 0;
    for line in obj.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.map(|x| x.parse::<f64>().unwrap() * 1000.0).collect();
                v.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                face += 1;
                if face % step != 0 {
                    continue;
                }
                let idx: Vec<usize> = it.map(|x| x.split('/').next().unwrap().parse::<usize>().unwrap() - 1).collect();
                let [a, b, c] = [v[idx[0]], v[idx[1]], v[idx[2]]];
                let u: Vec<f64> = (0..3).map(|k| b[k] - a[k]).collect();
                let w: Vec<f64> = (0..3).map(|k| c[k] - a[k]).collect();
                let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                let i = points.len();
                let h = if i % 4 == 0 { 0.0 } else { (i * 37 % 100) as f64 + 0.25 };
                points.push(std::array::from_fn(|k| (a[k] + b[k] + c[k]) / 3.0 + h * n[k] / len));
            }
            _ => {}
        }
    }
    points
}

fn parse_rows(out: &std::process::Output) -> Vec<Vec<f64>> {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_m,y_m,z_m,potential,ax,ay,az"));
    lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect()
}

/// `--fast` against the exact output on 400 points 0-100 m above Castalia (one in four on the
/// surface): acceleration within 1e-4 relative (the fast field's documented bound, measured on
/// 14,000 points in core/asteroid/tests/fast_field.rs), potential within 1e-5 relative (measured
/// there: 2.4e-6); the second run loads the cache file the first one wrote.
#[test]
fn fast_field_matches_exact_within_1e_4_and_is_cached() {
    let points = castalia_band_points(10);
    assert!(points.len() >= 400, "{}", points.len());
    let input: String = std::iter::once("x_m,y_m,z_m".to_string())
        .chain(points.iter().map(|p| format!("{:?},{:?},{:?}", p[0], p[1], p[2])))
        .collect::<Vec<_>>()
        .join("\n");
    let shape = data("castalia/castalia.obj");
    let args = ["--shape", shape.to_str().unwrap(), "--units", "km", "--density", "2100"];
    let exact = parse_rows(&gravity(&args, &input));
    let cache = tempfile::tempdir().unwrap();
    let fast_run = || {
        let mut child = Command::new(bin("hopswarm"))
            .arg("gravity")
            .args(args)
            .arg("--fast")
            .env("HOPSWARM_CACHE_DIR", cache.path())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
        child.wait_with_output().unwrap()
    };
    let first = fast_run();
    let built = String::from_utf8_lossy(&first.stderr).into_owned();
    assert!(built.contains("fast field: built"), "{built}");
    let fast = parse_rows(&first);
    assert_eq!(fast.len(), exact.len());
    let mut worst = (0.0f64, 0.0f64);
    for (f, e) in fast.iter().zip(&exact) {
        assert_eq!(f[..3], e[..3], "points are echoed unchanged");
        let norm = (e[4] * e[4] + e[5] * e[5] + e[6] * e[6]).sqrt();
        let diff = ((f[4] - e[4]).powi(2) + (f[5] - e[5]).powi(2) + (f[6] - e[6]).powi(2)).sqrt();
        worst.0 = worst.0.max(diff / norm);
        worst.1 = worst.1.max(((f[3] - e[3]) / e[3]).abs());
        assert!(diff / norm <= 1e-4, "acceleration at {:?}: fast {:?} exact {:?}", &e[..3], &f[4..], &e[4..]);
        assert!(((f[3] - e[3]) / e[3]).abs() <= 1e-5, "potential at {:?}: {} vs {}", &e[..3], f[3], e[3]);
    }
    eprintln!("--fast vs exact on {} points: acceleration {:.2e}, potential {:.2e}", fast.len(), worst.0, worst.1);
    assert_eq!(std::fs::read_dir(cache.path()).unwrap().count(), 1, "one cache file");
    let second = fast_run();
    let loaded = String::from_utf8_lossy(&second.stderr).into_owned();
    assert!(loaded.contains("fast field: loaded"), "{loaded}");
    assert_eq!(second.stdout, first.stdout, "the cached field gives the same bits");
}
