//! `hopswarm replay`: a recording republished on ROS 2 and received by an independent
//! Cyclone DDS (PyPI) subscriber (`tests/python/replay_peer.py`) arrives complete, in order, with
//! the recorded stamps and values, at the requested rate within 10 % (the tolerance);
//! bad input gives one line and exit 2.

use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_tests::{bin, domain_for, launch, messages, root, venv_python};
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const RATE: f64 = 20.0;

fn record(dir: &Path, test: &str) {
    let out =
        launch(&root().join("scenarios/coverage.toml"), domain_for(test), dir, &["--landers", "6", "--steps", "100"]);
    assert!(out.status.success(), "swarm.sh failed: {}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_cyclone_subscriber_receives_the_replay_in_order_with_recorded_stamps_at_the_rate() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    record(&run, "replay_record");
    let mcap = run.join("run.mcap");
    let recorded: Vec<Odometry> =
        messages(&mcap, "/lander_000/odom").iter().map(|(_, d)| hopswarm_msgs::decode(d).unwrap()).collect();
    assert_eq!(recorded.len(), 100);

    let domain = domain_for("replay_play");
    let peer_json = tmp.path().join("peer.json");
    let peer_out = tmp.path().join("peer.stdout");
    let mut peer = Command::new(venv_python())
        .arg(root().join("tests/python/replay_peer.py"))
        .arg(domain.to_string())
        .arg(&peer_json)
        .args(["--timeout", "60", "--idle", "3"])
        .stdout(std::fs::File::create(&peer_out).unwrap())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the venv python starts");
    let ready_by = Instant::now() + Duration::from_secs(30);
    while !std::fs::read_to_string(&peer_out).unwrap_or_default().contains("ready") {
        assert!(peer.try_wait().unwrap().is_none(), "replay_peer.py exited before it was ready");
        assert!(Instant::now() < ready_by, "replay_peer.py not ready within 30 s");
        std::thread::sleep(Duration::from_millis(50));
    }
    let play = Command::new(bin("hopswarm"))
        .arg("replay")
        .arg(&mcap)
        .args(["--rate", &RATE.to_string(), "--domain", &domain.to_string(), "--delay", "2"])
        .env("HOPSWARM_LOG", "error")
        .output()
        .unwrap();
    assert!(play.status.success(), "replay failed: {}", String::from_utf8_lossy(&play.stderr));
    let status = peer.wait().unwrap();
    assert!(status.success(), "replay_peer.py: {status}");
    let got: Value = serde_json::from_str(&std::fs::read_to_string(&peer_json).unwrap()).unwrap();

    // every odometry message, in order, with the recorded stamp and position bits (reliable)
    let odom = got["odom"].as_array().unwrap();
    assert_eq!(odom.len(), recorded.len(), "reliable odometry: every recorded message arrives");
    for (k, (o, r)) in odom.iter().zip(&recorded).enumerate() {
        let stamp = u64::from(r.header.stamp.sec as u32) * 1_000_000_000 + u64::from(r.header.stamp.nanosec);
        assert_eq!(o[0].as_u64().unwrap(), stamp, "message {k}: stamp");
        assert_eq!(o[1].as_u64().unwrap(), r.pose.pose.position.x.to_bits(), "message {k}: x");
        assert_eq!(o[2].as_u64().unwrap(), r.pose.pose.position.y.to_bits(), "message {k}: y");
    }
    // /clock (best effort): in order, and sim time runs RATE times faster than the wall clock
    let clock: Vec<(f64, f64)> = got["clock"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c[0].as_u64().unwrap() as f64 * 1e-9, c[1].as_f64().unwrap()))
        .collect();
    assert!(clock.len() >= 90, "{} of 101 clock messages", clock.len());
    assert!(clock.windows(2).all(|w| w[1].0 > w[0].0), "clock stamps increase");
    let (first, last) = (clock[0], clock[clock.len() - 1]);
    let rate = (last.0 - first.0) / (last.1 - first.1);
    eprintln!(
        "replay: {} clock and {} odom messages received, {rate:.2}x sim time (asked {RATE}x)",
        clock.len(),
        odom.len()
    );
    assert!((rate / RATE - 1.0).abs() < 0.10, "achieved {rate:.2}x, asked {RATE}x");
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let junk = tmp.path().join("junk.mcap");
    std::fs::write(&junk, b"this is not an mcap file").unwrap();
    let run = tmp.path().join("run");
    // its own domain: the two tests run at once
    record(&run, "replay_record_bad_input");
    let mcap = run.join("run.mcap");
    let bytes = std::fs::read(&mcap).unwrap();
    let cut = tmp.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..40]).unwrap();
    let m = mcap.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["replay", junk.to_str().unwrap()], "not an MCAP file"),
        (vec!["replay", cut.to_str().unwrap()], "truncated MCAP file"),
        (vec!["replay", m, "--topics", "/nowhere"], "topic /nowhere is not in the recording"),
        (vec!["replay", m, "--rate", "0"], "--rate 0 is out of range"),
        (vec!["replay", m, "--from", "500"], "--from 500 is out of range"),
        (vec!["replay", m, "--from", "50", "--to", "20"], "--from 50 must be before --to 20"),
    ];
    for (args, want) in cases {
        let out = Command::new(bin("hopswarm")).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}
