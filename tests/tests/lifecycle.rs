//! The launcher's process lifecycle: a crashed lander is reported and the run carries on; a
//! SIGTERM stops every child and still leaves a finished recording; nodes that never appear
//! give a clear error.

use hopswarm_tests::{bin, domain_for, launch, root, summary, topic_counts};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn pids_with(pattern: &str) -> Vec<String> {
    let out = Command::new("pgrep").args(["-f", pattern]).output().unwrap();
    String::from_utf8_lossy(&out.stdout).lines().map(str::to_string).collect()
}

#[test]
fn a_crashed_lander_is_reported_and_the_world_carries_on_without_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let out = launch(
        &root().join("scenarios/coverage.toml"),
        domain_for("lifecycle_crash"),
        &dir,
        &["--landers", "5", "--steps", "40", "--lander-args", "1:--crash-at-step 15"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("swarm.sh: lander 1 (pid"), "{err}");
    assert!(err.contains("exited with code 3; the world carries on without it"), "{err}");
    assert!(err.contains("lander 1 lost at step 17"), "{err}");
    let s = summary(&dir);
    assert_eq!(s["steps"], 40);
    assert_eq!(s["lost"], serde_json::json!([1]));
}

#[test]
fn sigterm_stops_every_child_and_leaves_a_finished_recording() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let mut launcher = Command::new(root().join("launch_scripts/swarm.sh"))
        .arg(root().join("scenarios/coverage.toml"))
        .args(["--landers", "6", "--steps", "1000000", "--no-build", "--domain"])
        .arg(domain_for("lifecycle_sigterm").to_string())
        .arg("--run-dir")
        .arg(&dir)
        .env("HOPSWARM_LOG", "error")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // wait until the run is stepping
    let t0 = Instant::now();
    while !std::fs::read_to_string(dir.join("logs/world.log")).unwrap_or_default().contains("stepping") {
        assert!(t0.elapsed() < Duration::from_secs(60), "the run never started stepping");
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(500));
    let marker = dir.display().to_string();
    assert!(pids_with(&marker).len() >= 8, "world, mothership and 6 landers run");
    Command::new("kill").args(["-TERM", &launcher.id().to_string()]).status().unwrap();
    let status = launcher.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let t1 = Instant::now();
    while !pids_with(&marker).is_empty() {
        assert!(t1.elapsed() < Duration::from_secs(10), "orphans left: {:?}", pids_with(&marker));
        std::thread::sleep(Duration::from_millis(100));
    }
    // a finished, indexed recording (the summary section is read by topic_counts' reader)
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section: the recording was finished");
    assert!(summary.stats.unwrap().message_count > 0);
    assert!(topic_counts(&dir.join("run.mcap"))["/clock"] > 10);
}

#[test]
fn landers_that_never_appear_give_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("s.toml");
    std::fs::write(&f, "name = \"t\"\nlanders = 3\n[lockstep]\ndiscovery_timeout_s = 2\n").unwrap();
    let out = Command::new(bin("world_node"))
        .arg("--scenario")
        .arg(&f)
        .args(["--domain", &domain_for("lifecycle_never").to_string()])
        .env("HOPSWARM_LOG", "error")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("discovery 0/3 landers matched"), "{err}");
    assert!(
        err.contains("only 0/3 landers (and no mothership) appeared within lockstep.discovery_timeout_s = 2 s")
            && err.contains("missing: 0, 1, 2"),
        "{err}"
    );
}
