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

/// Lander participants ignore each other (they share no topic: the world is the radio
/// channel), which keeps discovery linear in the number of lander processes; the world, and
/// with `HOPSWARM_DISCOVERY=all` every participant, still matches them all.
#[test]
fn lander_participants_ignore_each_other_unless_discovery_is_all() {
    use hopswarm_ros::{participant, Discovery, Role};
    use ros2_client::dds::rustdds::RTPSEntity;
    let prefix = |c: &ros2_client::Context| c.domain_participant().guid().prefix;
    // the participants whose writers `c` has discovered
    let known = |c: &ros2_client::Context| {
        let writers = c.domain_participant().discovered_writers();
        writers.iter().map(|w| w.writer_proxy.remote_writer_guid.prefix).collect::<std::collections::BTreeSet<_>>()
    };
    let wait_for = |what: &str, ok: &dyn Fn() -> bool| {
        let t0 = std::time::Instant::now();
        while !ok() {
            assert!(t0.elapsed() < std::time::Duration::from_secs(30), "not within 30 s: {what}");
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
    };
    for (mode, test) in [(Discovery::Scoped, "scale_discovery_scoped"), (Discovery::All, "scale_discovery_all")] {
        let domain = domain_for(test);
        let world = participant(domain, None, Role::World, mode).unwrap();
        let a = participant(domain, None, Role::Landers, mode).unwrap();
        let b = participant(domain, None, Role::Landers, mode).unwrap();
        let (pw, pa, pb) = (prefix(&world), prefix(&a), prefix(&b));
        wait_for("the world and the landers know each other", &|| {
            let w = known(&world);
            w.contains(&pa) && w.contains(&pb) && known(&a).contains(&pw) && known(&b).contains(&pw)
        });
        match mode {
            Discovery::Scoped => {
                // the landers announced themselves to each other as they did to the world,
                // which took them up; give them time to have matched each other too
                std::thread::sleep(std::time::Duration::from_secs(3));
                assert!(!known(&a).contains(&pb) && !known(&b).contains(&pa), "lander participants matched");
            }
            Discovery::All => {
                wait_for("the landers know each other", &|| known(&a).contains(&pb) && known(&b).contains(&pa))
            }
        }
    }
}
