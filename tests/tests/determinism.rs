//! Determinism, bitwise, with the real binaries: the distributed run (one process per lander)
//! matches the in-process twin at every step, and two runs of one scenario record the same file
//! content.

use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_scenario::Scenario;
use hopswarm_sim::Sim;
use hopswarm_tests::{bin, by_topic, domain_for, launch, messages, rewrite_mcap, root, run_metadata, topic_counts};
use std::path::Path;
use std::process::Command;

fn run(dir: &Path, domain: u16) {
    let out = launch(&root().join("scenarios/coverage.toml"), domain, dir, &["--landers", "10", "--steps", "60"]);
    assert!(out.status.success(), "swarm.sh failed ({}):\n{}", out.status, String::from_utf8_lossy(&out.stderr));
}

#[test]
fn distributed_run_matches_the_in_process_twin_bit_for_bit_and_recordings_repeat() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    run(&a, domain_for("determinism_a"));
    run(&b, domain_for("determinism_b"));

    // The world's events (RUN_DIR/events.jsonl): stepping, each tenth of the steps, the end
    let events: Vec<serde_json::Value> = std::fs::read_to_string(a.join("events.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let kinds: Vec<&str> = events.iter().map(|e| e["event"].as_str().unwrap()).collect();
    assert_eq!(kinds.first(), Some(&"stepping"), "{events:?}");
    assert_eq!(events[0]["landers"], 10);
    let steps: Vec<u64> = events.iter().filter(|e| e["event"] == "step").map(|e| e["step"].as_u64().unwrap()).collect();
    assert_eq!(steps, (1..=10).map(|t| t * 6).collect::<Vec<_>>(), "a step event at each tenth of 60 steps");
    let end = serde_json::json!({"event": "end", "steps": 60, "signalled": false, "quit": false});
    assert_eq!(events.last().unwrap(), &end);

    // The in-process twin of the resolved scenario the processes read.
    let resolved = std::fs::read_to_string(a.join("scenario.toml")).unwrap();
    let s = Scenario::from_toml(&resolved, "scenario.toml").unwrap();
    let mut sim = Sim::new(&s, "scenario.toml").unwrap();
    let tf = messages(&a.join("run.mcap"), "/tf");
    assert_eq!(tf.len() as u64, s.steps, "one /tf per step");
    for (k, (_, payload)) in tf.iter().enumerate() {
        sim.step().expect("the twin steps");
        let msg: TFMessage = hopswarm_msgs::decode(payload).unwrap();
        for (i, (t, p)) in msg.transforms.iter().zip(sim.positions()).enumerate() {
            let got = [t.transform.translation.x, t.transform.translation.y];
            assert!(
                got[0].to_bits() == p[0].to_bits() && got[1].to_bits() == p[1].to_bits(),
                "step {k}, lander {i}: distributed {got:?} != in-process {p:?}"
            );
        }
    }

    // Two runs: every topic, every message, same bytes at the same sim times.
    let (ca, cb) = (topic_counts(&a.join("run.mcap")), topic_counts(&b.join("run.mcap")));
    assert_eq!(ca, cb);
    let (all_a, all_b) = (by_topic(&a.join("run.mcap")), by_topic(&b.join("run.mcap")));
    for topic in ca.keys() {
        let (ma, mb) = (&all_a[topic], &all_b[topic]);
        for (j, (x, y)) in ma.iter().zip(mb).enumerate() {
            assert!(x == y, "{topic}: message {j} differs between two runs (log times {} / {})", x.0, y.0);
        }
    }
    let meta = run_metadata(&a.join("run.mcap"));
    assert_eq!(meta["seed"], s.seed.to_string());
    assert_eq!(meta["scenario_toml"], s.to_toml());
    assert_eq!(meta, run_metadata(&b.join("run.mcap")));

    // `hopswarm resim` re-runs the recording in-process: identical; and a recording with one
    // value flipped (lander 3's x on /tf at step 20, one ulp) fails naming step, lander, field
    let ok = Command::new(bin("hopswarm")).arg("resim").arg(a.join("run.mcap")).output().unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(String::from_utf8_lossy(&ok.stdout).contains("60 steps of 10 landers re-simulated in-process: all "));
    let altered = tmp.path().join("altered.mcap");
    rewrite_mcap(&a.join("run.mcap"), &altered, |topic, idx, data| {
        if topic == "/tf" && idx == 20 {
            let mut m: TFMessage = hopswarm_msgs::decode(data).unwrap();
            let x = &mut m.transforms[3].transform.translation.x;
            *x = f64::from_bits(x.to_bits() + 1);
            *data = hopswarm_msgs::encode(&m);
        }
    });
    let bad = Command::new(bin("hopswarm")).arg("resim").arg(&altered).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("differs at step 20, /tf: transforms[3].transform.translation.x: recorded"), "{err}");

    // `resim --lander K` re-runs only lander 3's planner on its recorded ticks
    let one = Command::new(bin("hopswarm")).args(["resim", "--lander", "3"]).arg(a.join("run.mcap")).output().unwrap();
    assert!(one.status.success(), "{}", String::from_utf8_lossy(&one.stderr));
    assert!(String::from_utf8_lossy(&one.stdout).contains("lander 3: 60 recorded actions re-computed"));
    let tampered = tmp.path().join("tampered.mcap");
    rewrite_mcap(&a.join("run.mcap"), &tampered, |topic, idx, data| {
        if topic == "/lander_003/action" && idx == 20 {
            let mut m: hopswarm_msgs::lander_msgs::LanderAction = hopswarm_msgs::decode(data).unwrap();
            m.force.x += 1e-3;
            *data = hopswarm_msgs::encode(&m);
        }
    });
    let bad = Command::new(bin("hopswarm")).args(["resim", "--lander", "3"]).arg(&tampered).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("lander 3 differs at step 20, force.x"));
    let out_of_range =
        Command::new(bin("hopswarm")).args(["resim", "--lander", "10"]).arg(a.join("run.mcap")).output().unwrap();
    assert_eq!(out_of_range.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out_of_range.stderr).contains("--lander 10 is out of range"));
}
