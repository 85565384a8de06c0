//! The acceptance run, `swarm.sh scenarios/coverage.toml --record FILE.mcap` (40 landers as 40
//! processes, 200 steps): its recording opens with Python `mcap` + `mcap-ros2-support` and with
//! `rosbags`, every message decodes with both, and both count what the Rust reader counts.

use hopswarm_tests::{bin, domain_for, launch, root, topic_counts, venv_python};
use std::collections::BTreeMap;
use std::process::Command;

#[test]
// one run, then each reader in turn: one story
#[allow(clippy::too_many_lines)]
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
    // what rosbag2 on Jazzy writes, as rosbags reads it: string QoS policies, the type hashes
    assert_eq!(v["type_hash_mismatches"], serde_json::json!([]), "topic_type_hash as rosbags computes it");
    assert_eq!(v["qos"]["/clock"], serde_json::json!(["KEEP_LAST", 1, "BEST_EFFORT", "VOLATILE"]));
    assert_eq!(v["qos"]["/lander_007/tick"], serde_json::json!(["KEEP_LAST", 16, "RELIABLE", "VOLATILE"]));
    assert_eq!(hopswarm_tests::assert_clock_leads(&mcap), 201, "rclcpp's clock rule, a /clock per step and one first");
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
    assert_eq!(rust["/clock"], 201, "one at the start and one after each of the 200 steps");

    // `hopswarm info` lists the same topics and counts as the Python mcap reader, with types
    let info = Command::new(bin("hopswarm")).args(["info", "--json"]).arg(&mcap).output().unwrap();
    assert!(info.status.success(), "{}", String::from_utf8_lossy(&info.stderr));
    let info: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    let python: BTreeMap<String, u64> = serde_json::from_value(v["mcap_ros2"].clone()).unwrap();
    let mut listed: BTreeMap<String, u64> =
        info["topics"].as_object().unwrap().iter().map(|(k, t)| (k.clone(), t["count"].as_u64().unwrap())).collect();
    // the channel of the teleports a run's services applied: there, and empty in a run without
    assert_eq!(listed.remove("/world/set_entity_state"), Some(0));
    assert_eq!(listed, python);
    assert_eq!(info["topics"]["/lander_012/tick"]["type"], "lander_msgs/msg/LanderTick");
    assert_eq!(info["steps"], 200);
    assert_eq!(info["metadata"]["scenario_name"], "coverage");
    assert_eq!(info["complete"], true);

    // the launcher left an HTML report beside the run whose pictures exist
    let page = std::fs::read_to_string(dir.join("report.html")).expect("swarm.sh writes report.html");
    let srcs: Vec<&str> = page.split("src=\"").skip(1).map(|s| s.split('"').next().unwrap()).collect();
    assert!(srcs.len() >= 2, "{srcs:?}");
    for src in srcs {
        assert!(dir.join(src).exists(), "report.html references {src}, which is missing");
    }
    assert!(page.contains("final coverage") && page.contains("[planner]"));

    // pictures: Fig 15 style panels and a Fig 16 style coverage curve, as PNG of the asked size
    for (kind, extra, size) in
        [("positions", vec!["--at", "0,15,30,60,100,200"], (1200u32, 800u32)), ("coverage", vec![], (900, 600))]
    {
        let png = tmp.path().join(format!("{kind}.png"));
        let o = Command::new(bin("hopswarm"))
            .args(["plot", "--kind", kind, "--size", &format!("{}x{}", size.0, size.1), "--out"])
            .arg(&png)
            .args(extra)
            .arg(&mcap)
            .output()
            .unwrap();
        assert!(o.status.success(), "{kind}: {}", String::from_utf8_lossy(&o.stderr));
        hopswarm_tests::assert_png(&png, size, 20_000);
    }
    let o = Command::new(bin("hopswarm"))
        .args(["plot", "--kind", "positions", "--at", "999", "--out"])
        .arg(tmp.path().join("x.png"))
        .arg(&mcap)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--at 999: the recording holds steps 0..=200"));

    // a recording cut short (a crash) still reads up to its last complete chunk; a file cut
    // before any chunk, or not MCAP at all, is a one-line error with exit code 2
    let bytes = std::fs::read(&mcap).unwrap();
    let half = tmp.path().join("half.mcap");
    std::fs::write(&half, &bytes[..bytes.len() / 2]).unwrap();
    let partial = Command::new(bin("hopswarm")).args(["info", "--json"]).arg(&half).output().unwrap();
    assert!(partial.status.success());
    let partial: serde_json::Value = serde_json::from_slice(&partial.stdout).unwrap();
    assert_eq!(partial["complete"], false);
    assert!(partial["steps"].as_u64().unwrap() >= 50, "{partial}");
    for (name, content) in [("cut.mcap", &bytes[..1000]), ("notes.mcap", &b"not a recording"[..])] {
        let f = tmp.path().join(name);
        std::fs::write(&f, content).unwrap();
        let o = Command::new(bin("hopswarm")).arg("info").arg(&f).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(name), "{err}");
    }
    assert_eq!(rust.keys().filter(|t| t.ends_with("/action") && t.starts_with("/lander_")).count(), 40);
    assert_eq!(v["first"]["metrics"]["step"], 0);
}
