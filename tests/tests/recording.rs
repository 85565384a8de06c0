//! The acceptance run, `swarm.sh scenarios/coverage.toml --record FILE.mcap` (40 landers as 40
//! processes, 200 steps): its recording opens with Python `mcap` + `mcap-ros2-support` and with
//! `rosbags`, every message decodes with both, and both count what the Rust reader counts.

use hopswarm_tests::{domain_for, launch, root, topic_counts, venv_python};
use std::collections::BTreeMap;
use std::process::Command;

#[test]
fn every_recorded_message_decodes_with_two_independent_python_readers() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let mcap = tmp.path().join("custom.mcap");
    let out = launch(
        &root().join("scenarios/coverage.toml"),
        domain_for("recording_python"),
        &dir,
        &["--record", mcap.to_str().unwrap()],
    );
    assert!(out.status.success(), "swarm.sh failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let json = tmp.path().join("decoded.json");
    let py = Command::new(venv_python())
        .arg(root().join("tests/python/check_recording.py"))
        .arg(&mcap)
        .arg(&json)
        .output()
        .unwrap();
    assert!(py.status.success(), "python readers failed:\n{}", String::from_utf8_lossy(&py.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["profile"], "ros2");
    let rust: BTreeMap<String, u64> = topic_counts(&mcap);
    for reader in ["mcap_ros2", "rosbags"] {
        let got: BTreeMap<String, u64> = serde_json::from_value(v[reader].clone()).unwrap();
        assert_eq!(got, rust, "{reader} counts differ from the Rust reader's");
    }
    for topic in [
        "/clock",
        "/tf",
        "/swarm/metrics",
        "/lander_039/tick",
        "/lander_039/action",
        "/lander_039/odom",
        "/mothership/tick",
        "/mothership/action",
        "/swarm/markers",
        "/diagnostics",
    ] {
        assert!(rust.contains_key(topic), "{topic} missing from the recording");
    }
    assert_eq!(rust["/clock"], 200);
    assert_eq!(rust.keys().filter(|t| t.ends_with("/action") && t.starts_with("/lander_")).count(), 40);
    assert_eq!(v["first"]["metrics"]["step"], 0);
}
