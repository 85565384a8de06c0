//! `hopswarm crater`: Hayabusa2's SCI (2 kg copper at 2 km/s into 1190 kg/m^3 regolith,
//! Arakawa et al. 2020; Housen & Holsapple 2011 Table 3 sand constants) gives D = 14.5-15.5 m for
//! g = 1.5e-4 .. 1.0e-4 (derived from their gravity-regime scaling; observed on Ryugu:
//! 14.5 +- 0.8 m, Arakawa et al. 2020), tolerance 0.2 m; a strength-regime material says so; bad
//! input is one line with exit 2.

use hopswarm_tests::bin;
use std::process::Command;

fn crater(extra: &[&str]) -> std::process::Output {
    let mut args =
        vec!["crater", "--mass", "2", "--speed", "2000", "--impactor-density", "8960", "--target-density", "1190"];
    args.extend(extra);
    Command::new(bin("hopswarm")).args(&args).output().unwrap()
}

fn diameter(out: &std::process::Output) -> (f64, String) {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let first = text.lines().next().unwrap();
    let d: f64 = first.strip_prefix("crater diameter ").unwrap().split(' ').next().unwrap().parse().unwrap();
    (d, first.to_string())
}

#[test]
fn sci_crater_diameters_and_regimes() {
    let (d_high_g, line) = diameter(&crater(&["--gravity", "1.5e-4"]));
    assert!((d_high_g - 14.5).abs() < 0.2 && line.contains("gravity regime"), "{line}");
    let (d_low_g, _) = diameter(&crater(&["--gravity", "1.0e-4"]));
    assert!((d_low_g - 15.5).abs() < 0.2, "{d_low_g}");
    let (d, line) = diameter(&crater(&["--gravity", "1.3e-4", "--material", "weakly-cemented-basalt"]));
    assert!(d < 10.0 && line.contains("strength regime"), "{line}");
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for (extra, want) in [
        (vec!["--gravity", "-1"], "gravity (m/s^2) = -1 is out of range"),
        (vec!["--gravity", "1e-4", "--material", "cheese"], "unknown material \"cheese\""),
    ] {
        let out = crater(&extra);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(want), "{err}");
    }
}
