//! The world's `simulation_interfaces` services, driven by an independent client: Cyclone DDS
//! from PyPI (`tests/python/sim_client.py`), with the request/reply convention of
//! `rmw_cyclonedds_cpp` and IDL types of its own. A 40-lander distributed run starts paused
//! (`--start-paused`); the client asks for the features, steps it 10 steps, reads a lander's
//! state, teleports it, plays it, pauses it again wherever it is, reads the state again, steps it
//! one step at a time, tries what the standard refuses, and plays it to the end. The states it
//! read must be the recording's, bit for bit; the teleport is recorded; and `hopswarm resim`
//! re-simulates the whole recording in-process, bit for bit: up to the teleport it is the
//! straight run's, and from it the teleported run's.

use hopswarm_msgs::lander_msgs::LanderTick;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_tests::{bin, domain_for, messages, root, spawn_launcher, summary, venv_python};
use serde_json::Value;
use std::process::Command;
use std::time::Instant;

const LANDERS: &str = "40";
/// The lander whose state the client reads.
const WHO: &str = "lander_007";
/// simulation_interfaces/msg/Result.msg
const OK: u64 = 1;
const NOT_FOUND: u64 = 2;
const FEATURE_UNSUPPORTED: u64 = 0;
const OPERATION_FAILED: u64 = 4;
/// simulation_interfaces/srv/SetEntityState.srv
const INVALID_POSE: u64 = 101;

fn f64_of(v: &Value) -> f64 {
    f64::from_bits(v["bits"].as_u64().unwrap_or_else(|| panic!("not a float with bits: {v}")))
}

/// Lander 7's recorded position and velocity at sim time `t_ns`, from its tick of that time,
/// and its `/tf` position (none before the first step).
fn recorded_at(mcap: &std::path::Path, t_ns: u64) -> ([f64; 3], [f64; 2], Option<[f64; 3]>) {
    let tick = messages(mcap, "/lander_007/tick")
        .into_iter()
        .map(|(_, d)| hopswarm_msgs::decode::<LanderTick>(&d).unwrap())
        .find(|m| m.header.stamp.to_nanos() == t_ns)
        .unwrap_or_else(|| panic!("no /lander_007/tick stamped {t_ns} ns"));
    let tf = messages(mcap, "/tf")
        .into_iter()
        .map(|(_, d)| hopswarm_msgs::decode::<TFMessage>(&d).unwrap())
        .find(|m| m.transforms[7].header.stamp.to_nanos() == t_ns)
        .map(|m| m.transforms[7].transform.translation)
        .map(|p| [p.x, p.y, p.z]);
    let (p, v) = (tick.position, tick.velocity);
    ([p.x, p.y, p.z], [v.x, v.y], tf)
}

#[test]
// one paused and stepped run, then each check on it: one story
#[allow(clippy::too_many_lines)]
fn a_cyclone_dds_client_pauses_steps_and_reads_a_40_lander_run_which_resimulates_bit_for_bit() {
    let started = Instant::now();
    let tmp = tempfile::tempdir().unwrap();
    let domain = domain_for("sim_services");
    let scenario = root().join("scenarios/coverage.toml");
    let mut launcher = spawn_launcher(&scenario, domain, tmp.path(), &["--landers", LANDERS, "--start-paused"]);
    // where the twin (the distributed run's equal, tests/tests/determinism.rs) has lander 7
    // after 10 steps; the client moves it from there by (0.3, 0.3) m
    let twin_scenario = hopswarm_scenario::Scenario::from_toml(
        &std::fs::read_to_string(&scenario).unwrap(),
        scenario.to_str().unwrap(),
    )
    .unwrap();
    let mut twin = hopswarm_sim::Sim::new(&twin_scenario, scenario.to_str().unwrap()).unwrap();
    for _ in 0..10 {
        twin.step().unwrap();
    }
    let at10 = twin.world().bodies()[7].position_m;
    let target = [at10[0] + 0.3, at10[1] + 0.3];
    let out = tmp.path().join("client.json");
    let calls = [
        "features".to_string(),
        "state".into(),
        format!("entity:{WHO}"),
        "step:10".into(),
        "state".into(),
        format!("entity:{WHO}"),
        "entities:^lander_00[0-4]$".into(),
        "entities::5".into(), // the static objects: none in the planar model
        "step:1000".into(),
        "entity:lander_999".into(),
        "set:stopped".into(),
        format!("pose:{WHO}:{},{},0,0,0,0,2", target[0], target[1]), // not a unit quaternion
        format!("pose:{WHO}:{},{},0,0,0,0,1", target[0], target[1]),
        format!("entity:{WHO}"),
        "set:playing".into(),
        "step:5".into(),
        "set:paused".into(),
        format!("entity:{WHO}"),
        "latency:20".into(),
        "states:".into(), // every entity: an answer of about 7 kB, sent in fragments
        "set:playing".into(),
    ];
    let client = Command::new(venv_python())
        .arg(root().join("tests/python/sim_client.py"))
        .args([&domain.to_string(), out.to_str().unwrap(), "--timeout", "120"])
        .args(&calls)
        .output()
        .unwrap();
    let client_log = String::from_utf8_lossy(&client.stderr).to_string();
    let status = launcher.wait().unwrap();
    let launcher_log = std::fs::read_to_string(tmp.path().join("launcher.log")).unwrap_or_default();
    assert!(client.status.success(), "sim_client.py failed ({}):\n{client_log}\n{launcher_log}", client.status);
    assert!(status.success(), "swarm.sh failed:\n{launcher_log}\n{client_log}");
    let report: Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let answers = report["calls"].as_array().unwrap();
    assert_eq!(answers.len(), calls.len(), "{client_log}");
    let response = |i: usize| &answers[i]["response"];
    let result = |i: usize| response(i)["result"]["result"].as_u64().unwrap();

    // GetSimulatorFeatures, then the state: paused at step 0
    let features: Vec<u64> = serde_json::from_value(response(0)["features"]["features"].clone()).unwrap();
    assert_eq!(
        features,
        [8, 10, 11, 24, 25, 26, 31, 32],
        "ENTITY_CATEGORIES, ENTITY_STATE_*, SIMULATION_STATE_*, STEP_*"
    );
    assert_eq!(response(1)["state"]["state"], 2, "STATE_PAUSED (--start-paused)");

    // the states read: at step 0, after 10 steps, after the teleport, where the second pause stopped it
    let run = tmp.path().join("run");
    let mcap = run.join("run.mcap");
    let (epoch, dt) = (hopswarm_world::SIM_EPOCH_NS, twin_scenario.dt_ns());
    let read = |i: usize| {
        assert_eq!(result(i), OK, "{}", answers[i]);
        let s = &response(i)["state"];
        let t = s["header"]["stamp"]["sec"].as_u64().unwrap() * 1_000_000_000
            + s["header"]["stamp"]["nanosec"].as_u64().unwrap();
        assert_eq!(s["header"]["frame_id"], "map");
        let position =
            [&s["pose"]["position"]["x"], &s["pose"]["position"]["y"], &s["pose"]["position"]["z"]].map(f64_of);
        let velocity = [&s["twist"]["linear"]["x"], &s["twist"]["linear"]["y"]].map(f64_of);
        ((t - epoch) / dt, t, position.map(f64::to_bits), velocity.map(f64::to_bits))
    };
    let bits = |p: [f64; 3]| p.map(f64::to_bits);
    // step 0: the tick of step 0
    let (k, t, p, v) = read(2);
    let (tick_p, tick_v, _) = recorded_at(&mcap, t);
    assert_eq!((k, p, v), (0, bits(tick_p), tick_v.map(f64::to_bits)), "state at step 0 vs the recorded tick");
    // after StepSimulation(10): the /tf after step 9 (the tick of step 10 already has the teleport)
    let (k, t, p, v) = read(5);
    let (tick_p, tick_v, tf) = recorded_at(&mcap, t);
    assert_eq!((k, Some(p), v), (10, tf.map(bits), tick_v.map(f64::to_bits)), "state after 10 steps vs /tf and tick");
    assert_eq!(p, bits([at10[0], at10[1], 0.0]), "the distributed run is the twin's");
    // SetEntityState: a quaternion of norm 2 is INVALID_POSE; the teleport is applied at step 10,
    // recorded, and the tick of step 10 already carries it
    assert_eq!(result(11), INVALID_POSE, "{}", answers[11]);
    assert!(response(11)["result"]["error_message"].as_str().unwrap().contains("unit quaternion"), "{}", answers[11]);
    assert_eq!(result(12), OK, "{}", answers[12]);
    let (k, _, p, _) = read(13);
    assert_eq!((k, p), (10, bits([target[0], target[1], 0.0])), "the teleported pose");
    assert_eq!(bits(tick_p), p, "the tick of step 10 after the teleport");
    let sets = messages(&mcap, "/world/set_entity_state");
    assert_eq!(sets.len(), 1, "one SetEntityState recorded");
    assert_eq!(sets[0].0, epoch + 10 * dt, "recorded at the time it took effect");
    let set: hopswarm_msgs::lander_msgs::EntityStateSet = hopswarm_msgs::decode(&sets[0].1).unwrap();
    assert_eq!((set.entity.as_str(), set.set_pose, set.state.pose.position.x), (WHO, true, target[0]));
    // the second pause, wherever it came: the tick and /tf of that time
    let (k, t, p, v) = read(17);
    let (tick_p, tick_v, tf) = recorded_at(&mcap, t);
    assert!(k >= 10, "the second pause at step {k}");
    assert_eq!((Some(p), v), (tf.map(bits), tick_v.map(f64::to_bits)), "state at step {k} vs /tf and tick");
    assert_eq!(bits(tick_p), p, "state at step {k} vs the tick");
    assert_eq!(result(3), OK);
    assert_eq!(response(4)["state"]["state"], 2, "paused again after the steps");
    assert_eq!(
        response(6)["entities"],
        serde_json::json!(["lander_000", "lander_001", "lander_002", "lander_003", "lander_004"])
    );
    assert_eq!(response(7)["entities"], serde_json::json!([]));

    // what the standard refuses, with its result codes and a reason
    for (i, want) in [(8, OPERATION_FAILED), (9, NOT_FOUND), (10, FEATURE_UNSUPPORTED), (15, OPERATION_FAILED)] {
        assert_eq!(result(i), want, "{}", answers[i]);
        assert!(!response(i)["result"]["error_message"].as_str().unwrap().is_empty(), "{}", answers[i]);
    }
    assert!(response(8)["result"]["error_message"].as_str().unwrap().contains("190 left"), "{}", answers[8]);
    assert!(response(15)["result"]["error_message"].as_str().unwrap().contains("playing"), "{}", answers[15]);
    assert_eq!(result(19), OK, "{}", answers[19]);
    assert_eq!(response(19)["states"].as_array().map(Vec::len), Some(40), "every lander's state");
    for i in [14, 16, 20] {
        assert_eq!(result(i), OK, "{}", answers[i]);
    }
    // 20 single steps, each answered once its step is done
    let latency = &answers[18];
    assert_eq!(latency["results"], serde_json::to_value(vec![OK; 20]).unwrap(), "{latency}");
    let mut ms: Vec<f64> = serde_json::from_value(latency["ms"].clone()).unwrap();
    ms.sort_by(f64::total_cmp);
    eprintln!(
        "sim_services: StepSimulation(1) round trip over 20 calls, 40 landers: median {:.1} ms, max {:.1} ms",
        ms[10], ms[19]
    );

    // the run went to its end, and says it was paused
    let s = summary(&run);
    assert_eq!(s["steps"], 200, "{s}");
    assert!(s["paused_s"].as_f64().unwrap() > 0.0, "{s}");
    assert_eq!(s["service_requests_refused"], 0, "{s}");
    let world_log = std::fs::read_to_string(run.join("logs/world.log")).unwrap();
    for line in [
        "paused at step 0 (--start-paused)",
        "lander_007 set at step 10 (SetEntityState)",
        "playing from step 10 (SetSimulationState)",
        "paused at step",
    ] {
        assert!(world_log.contains(line), "{line:?} not in the world's log:\n{world_log}");
    }

    // the recording is the straight run's: the in-process twin makes every message again
    let resim = Command::new(bin("hopswarm")).arg("resim").arg(&mcap).output().unwrap();
    let said = String::from_utf8_lossy(&resim.stdout).to_string() + &String::from_utf8_lossy(&resim.stderr);
    assert!(resim.status.success(), "hopswarm resim:\n{said}");
    assert!(said.contains("identical, bit for bit"), "{said}");
    eprintln!("sim_services: {} calls answered; {:.1} s", answers.len(), started.elapsed().as_secs_f64());
}
