//! Scale: several lander nodes in one process (the shared-process mode, one DDS participant,
//! one ROS 2 node per lander) gives the same run as one process per lander, and the genotype's
//! largest swarm, 127 landers, runs to completion on one host.

use hopswarm_tests::{assert_matches_twin, domain_for, launch, root, summary, topic_counts};

#[test]
fn landers_sharing_processes_give_the_same_recording_as_one_process_each() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = root().join("scenarios/coverage.toml");
    let (one, shared) = (tmp.path().join("one"), tmp.path().join("shared"));
    let a = launch(&scenario, domain_for("scale_one_each"), &one, &["--landers", "12", "--steps", "80"]);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let b = launch(
        &scenario,
        domain_for("scale_shared"),
        &shared,
        &["--landers", "12", "--steps", "80", "--per-process", "5"],
    );
    let err = String::from_utf8_lossy(&b.stderr);
    assert!(b.status.success(), "{err}");
    assert!(err.contains("12 landers in 3 lander processes"), "{err}");
    for log in ["landers_000-004.log", "landers_005-009.log", "landers_010-011.log"] {
        assert!(shared.join("logs").join(log).exists(), "{log}");
    }
    assert_eq!(
        std::fs::read(one.join("run.mcap")).unwrap(),
        std::fs::read(shared.join("run.mcap")).unwrap(),
        "one process per lander and five landers per process record the same bytes"
    );
}

#[test]
fn the_genotypes_largest_swarm_of_127_landers_runs_to_completion_on_one_host() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let out = launch(
        &root().join("scenarios/coverage.toml"),
        domain_for("scale_127"),
        &dir,
        &["--landers", "127", "--steps", "150"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // beyond 64 landers the launcher shares processes by itself: 4 participants, not 127
    assert!(err.contains("127 landers in 4 lander processes"), "{err}");
    let s = summary(&dir);
    assert_eq!(s["landers"], 127);
    assert_eq!(s["steps"], 150);
    assert_eq!(s["lost"], serde_json::json!([]));
    assert_eq!(s["unresponsive_answers"], 0);
    let counts = topic_counts(&dir.join("run.mcap"));
    assert_eq!(counts["/lander_126/action"], 150);
    assert_matches_twin(&dir);
}
