//! The layering check (tests/check_layering.sh) on a copy of the repository: it passes on the
//! tree as it is, and fails, naming the culprit, on a throw-away core crate that depends on an
//! adapter and on tokio, and when cargo cannot read the workspace.

use hopswarm_tests::copy_tracked;
use std::path::Path;
use std::process::{Command, Output};

fn check(repo: &Path) -> Output {
    Command::new("bash").arg(repo.join("tests/check_layering.sh")).arg("--offline").output().expect("bash runs")
}

#[test]
fn the_layering_check_fails_on_a_bad_dependency_and_when_cargo_fails() {
    let tmp = tempfile::tempdir().unwrap();
    let repo = copy_tracked(tmp.path());
    let ok = check(&repo);
    let out = String::from_utf8_lossy(&ok.stdout);
    assert!(ok.status.success(), "{out}{}", String::from_utf8_lossy(&ok.stderr));
    assert!(out.starts_with("layering: ok ("), "{out}");

    // a core crate that names an adapter and tokio
    let bad = repo.join("core/zz_bad");
    std::fs::create_dir_all(bad.join("src")).unwrap();
    std::fs::write(bad.join("src/lib.rs"), "").unwrap();
    std::fs::write(
        bad.join("Cargo.toml"),
        "[package]\nname = \"hopswarm-zz-bad\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
         [dependencies]\nhopswarm-ros = { path = \"../../adapters/ros\" }\ntokio = \"1\"\n",
    )
    .unwrap();
    let manifest = repo.join("Cargo.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    std::fs::write(&manifest, text.replacen("members = [\n", "members = [\n  \"core/zz_bad\",\n", 1)).unwrap();
    let out = check(&repo);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    for needle in [
        "layering: core crate hopswarm-zz-bad depends on adapters crate hopswarm-ros",
        "layering: core crate hopswarm-zz-bad depends on tokio, not on the core layer's allow-list",
        "layering: core crate hopswarm-zz-bad depends, through its dependencies, on rustdds (I/O or middleware)",
    ] {
        assert!(err.contains(needle), "{needle:?} not in:\n{err}");
    }
    assert!(!err.contains("hopswarm-world depends"), "only the bad crate is named:\n{err}");

    // cargo cannot read the workspace: the check fails, it does not pass by accident
    std::fs::write(bad.join("Cargo.toml"), "[package\nname = \n").unwrap();
    let out = check(&repo);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("layering: cargo metadata failed"), "{err}");
}
