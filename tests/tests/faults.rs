//! Real faults in the distributed run: lander processes killed with SIGKILL mid-run, the world
//! killed mid-run, and an impostor answering for another lander. The swarm carries on, the
//! recording keeps what was written, and no process outlives the run.

use hopswarm_msgs::lander_msgs::LanderAction;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_tests::{
    assert_matches_twin, bin, domain_for, launch, messages, root, spawn_launcher, summary, topic_counts, venv_python,
    wait_for_event,
};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn pids_matching(pattern: &str) -> Vec<u32> {
    let out = Command::new("pgrep").args(["-f", pattern]).output().unwrap();
    String::from_utf8_lossy(&out.stdout).lines().filter_map(|l| l.trim().parse().ok()).collect()
}

fn kill9(pid: u32) {
    assert!(Command::new("kill").args(["-KILL", &pid.to_string()]).status().unwrap().success(), "kill -9 {pid}");
}

/// The coverage scenario with `extra` TOML appended, written to `dir/name`.
fn coverage_with(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/coverage.toml")).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, format!("{text}\n{extra}\n")).unwrap();
    p
}

/// The step of the last answer the world accepted from lander `id`, from the recording.
fn last_answered_step(mcap: &Path, id: u16) -> u64 {
    let answers = messages(mcap, &format!("/lander_{id:03}/action"));
    let last: LanderAction = hopswarm_msgs::decode(&answers.last().expect("some answers").1).unwrap();
    last.step
}

#[test]
fn four_of_forty_lander_processes_killed_mid_run_are_lost_at_the_right_steps_and_the_swarm_carries_on() {
    let tmp = tempfile::tempdir().unwrap();
    let steps = 2000u64;
    // a shorter step timeout than the default 2 s keeps the test quick; still 100x a step's time
    let scenario = coverage_with(tmp.path(), "s.toml", "[lockstep]\ntimeout_ms = 1000\n");
    let domain = domain_for("faults_sigkill_4_of_40");
    let mut launcher = spawn_launcher(&scenario, domain, tmp.path(), &["--landers", "40", "--steps", "2000"]);
    let run = tmp.path().join("run");
    let resolved = run.join("scenario.toml").display().to_string();
    let victims = [(400u64, [3u16, 17]), (1000, [22, 35])];
    for (at, ids) in victims {
        wait_for_event(&run, "step", &[("step", at)], Duration::from_secs(180));
        for id in ids {
            let pids = pids_matching(&format!("lander_node --scenario {resolved} --id {id} --domain"));
            assert_eq!(pids.len(), 1, "lander {id}'s process: {pids:?}");
            kill9(pids[0]);
        }
    }
    let status = launcher.wait().unwrap();
    let log = std::fs::read_to_string(tmp.path().join("launcher.log")).unwrap();
    assert!(status.success(), "{log}");
    let s = summary(&run);
    assert_eq!(s["steps"], steps);
    assert_eq!(s["lost"], serde_json::json!([3, 17, 22, 35]), "{s}");
    let mcap = run.join("run.mcap");
    // lost at the right steps: `lockstep.lost_after_missed` (3) steps after the last answer
    for entry in s["lost_at"].as_array().unwrap() {
        let id = entry["id"].as_u64().unwrap() as u16;
        let last = last_answered_step(&mcap, id);
        assert_eq!(entry["step"].as_u64().unwrap(), last + 3, "lander {id}, last answer at step {last}");
        let killed_after = if [3, 17].contains(&id) { 400 } else { 1000 };
        assert!(last >= killed_after - 1 && last < steps, "lander {id} answered until step {last}");
        assert!(log.contains(&format!("lander {id} lost at step {} (no answer for 3 steps)", last + 3)), "{log}");
        assert!(log.contains(&format!("swarm.sh: lander {id} (pid")), "the launcher reports the death: {log}");
    }
    // the mothership reports each loss
    let ms = std::fs::read_to_string(run.join("logs/mothership.log")).unwrap();
    for id in [3, 17, 22, 35] {
        assert!(ms.contains(&format!("lander {id} reported lost by the world")), "{ms}");
    }
    // every survivor ends with at least one neighbour (the min degree is over the active landers)
    assert!(s["final_min_degree"].as_u64().unwrap() >= 1, "{s}");
    // the recording is complete and valid: finished, every step, and it re-simulates bit for bit
    let bytes = std::fs::read(&mcap).unwrap();
    assert!(mcap::Summary::read(&bytes).unwrap().is_some(), "a finished recording");
    let counts = topic_counts(&mcap);
    assert_eq!(counts["/clock"], steps + 1, "one at the start and one after each step");
    assert_eq!(counts["/tf"], steps);
    let resim = Command::new(bin("hopswarm")).arg("resim").arg(&mcap).output().unwrap();
    assert!(resim.status.success(), "{}", String::from_utf8_lossy(&resim.stderr));
}

#[test]
fn a_killed_world_leaves_a_readable_partial_recording_and_no_process_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let steps = 20000u64;
    // the nodes give up 5 s after the last tick (default 30 s)
    let scenario = coverage_with(tmp.path(), "s.toml", "[lockstep]\nidle_timeout_s = 5\n");
    let domain = domain_for("faults_world_killed");
    let mut launcher = spawn_launcher(&scenario, domain, tmp.path(), &["--landers", "6", "--steps", "20000"]);
    let run = tmp.path().join("run");
    let marker = run.display().to_string();
    let kill_after = 2000u64; // the "step" events come at each tenth of the run
    wait_for_event(&run, "step", &[("step", kill_after)], Duration::from_secs(180));
    // No supervisor: the launcher goes first, so the nodes must notice the world's death alone.
    kill9(launcher.id());
    let _ = launcher.wait();
    let world = pids_matching(&format!("world_node --scenario {marker}"));
    assert_eq!(world.len(), 1, "the world's process: {world:?}");
    kill9(world[0]);
    let killed = Instant::now();
    while !pids_matching(&marker).is_empty() {
        assert!(killed.elapsed() < Duration::from_secs(30), "processes left 30 s later: {:?}", pids_matching(&marker));
        std::thread::sleep(Duration::from_millis(200));
    }
    // The lander logs say why they left.
    let lander_log = std::fs::read_to_string(run.join("logs/lander_000.log")).unwrap();
    assert!(lander_log.contains("no tick from the world for 5 s"), "{lander_log}");
    // The standard Python reader recovers the recording up to a recent step: the world closes
    // a chunk every 50 steps.
    let out = Command::new(venv_python())
        .arg(root().join("tests/python/check_partial_recording.py"))
        .arg(run.join("run.mcap"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // the /clock after step k says 1 s (the epoch) + (k + 1) dt, dt = 1 s here: steps 0..last_step done
    let last_clock = r["last_clock_ns"].as_u64().expect("some /clock recovered");
    let last_step = (last_clock - hopswarm_world::SIM_EPOCH_NS) / 1_000_000_000;
    assert!(last_step + 50 >= kill_after && last_step < steps, "recovered up to step {last_step}: {r}");
    assert_eq!(r["topics"]["/clock"].as_u64().unwrap(), last_step + 1, "the start and every step up to there: {r}");
    assert!(r["stopped"].is_string(), "the file was unfinished: {r}");
}

#[test]
fn an_impostor_answering_for_lander_5_is_rejected_counted_and_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let steps = 4000u64;
    let domain = domain_for("faults_impostor");
    let scenario = root().join("scenarios/coverage.toml");
    let mut launcher = spawn_launcher(&scenario, domain, tmp.path(), &["--landers", "8", "--steps", "4000"]);
    let run = tmp.path().join("run");
    // the impostor joins once lander 5's real process has answered (and so owns the topic)
    wait_for_event(&run, "stepping", &[], Duration::from_secs(120));
    let mut impostor = Command::new(bin("hopswarm_impostor"))
        .args(["--lander", "5", "--domain", &domain.to_string()])
        .stderr(std::fs::File::create(tmp.path().join("impostor.log")).unwrap())
        .spawn()
        .unwrap();
    let status = launcher.wait().unwrap();
    let _ = impostor.kill();
    let _ = impostor.wait();
    let log = std::fs::read_to_string(tmp.path().join("launcher.log")).unwrap();
    assert!(status.success(), "{log}");
    let imp_log = std::fs::read_to_string(tmp.path().join("impostor.log")).unwrap();
    assert!(imp_log.contains("answering as lander 5"), "the impostor took part: {imp_log}");
    let s = summary(&run);
    assert!(s["rejected_impostor"].as_u64().unwrap() > 0, "{s}");
    assert_eq!(s["lost"], serde_json::json!([]));
    assert_eq!(s["unresponsive_answers"], 0);
    assert!(log.contains("lander 5: a second process publishes /lander_005/action"), "{log}");
    // said in /diagnostics
    let diags = messages(&run.join("run.mcap"), "/diagnostics");
    let last: hopswarm_msgs::diagnostic_msgs::DiagnosticArray =
        hopswarm_msgs::decode(&diags.last().unwrap().1).unwrap();
    let v =
        last.status[0].values.iter().find(|v| v.key == "rejected_impostor").expect("rejected_impostor in /diagnostics");
    assert_eq!(v.value, s["rejected_impostor"].to_string());
    // lander 5 answered every step itself, and the run equals the run without the impostor
    // (the in-process twin of the same scenario), bit for bit
    assert_eq!(messages(&run.join("run.mcap"), "/lander_005/action").len() as u64, steps);
    assert_matches_twin(&run);
}

#[test]
fn a_second_swarm_on_another_domain_is_not_seen() {
    // Two swarms of the same scenario at once, on two domains: neither sees the other's
    // landers (each world would reject or count a stranger's answers), both give the twin's
    // result.
    let tmp = tempfile::tempdir().unwrap();
    let scenario = root().join("scenarios/coverage.toml");
    let a = spawn_launcher(&scenario, domain_for("faults_domain_a"), &tmp.path().join("a"), &["--landers", "6"]);
    let out_b = launch(&scenario, domain_for("faults_domain_b"), &tmp.path().join("b/run"), &["--landers", "6"]);
    let mut a = a;
    assert!(a.wait().unwrap().success());
    assert!(out_b.status.success(), "{}", String::from_utf8_lossy(&out_b.stderr));
    for dir in [tmp.path().join("a/run"), tmp.path().join("b/run")] {
        let s = summary(&dir);
        assert_eq!(s["rejected_total"], 0, "{s}");
        assert_eq!(s["rejected_impostor"], 0, "{s}");
        assert_eq!(s["lost"], serde_json::json!([]));
    }
    assert_eq!(
        std::fs::read(tmp.path().join("a/run/run.mcap")).unwrap(),
        std::fs::read(tmp.path().join("b/run/run.mcap")).unwrap(),
        "same scenario, same recording"
    );
}

#[test]
fn scenario_faults_do_the_same_in_the_distributed_run_as_in_the_twin() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = coverage_with(
        tmp.path(),
        "s.toml",
        "[[faults.events]]\nkind = \"radio\"\nlander = 2\nstep = 10\nsteps = 20\n\
         [[faults.events]]\nkind = \"thruster\"\nlander = 4\nstep = 5\n\
         [[faults.events]]\nkind = \"kill\"\nlander = 6\nstep = 30\n",
    );
    let dir = tmp.path().join("run");
    let out = launch(&scenario, domain_for("faults_events"), &dir, &["--landers", "10", "--steps", "80"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("lander 6 lost at step 32"), "{err}");
    let s = summary(&dir);
    assert_eq!(s["lost_at"], serde_json::json!([{"id": 6, "step": 32}]));
    let lander6 = std::fs::read_to_string(dir.join("logs/lander_006.log")).unwrap();
    assert!(lander6.contains("failing at step 30 as the scenario's [faults] say"), "{lander6}");
    // /diagnostics says which hardware fault acts (the last one: the stuck thruster, for good)
    let diags = messages(&dir.join("run.mcap"), "/diagnostics");
    let last: hopswarm_msgs::diagnostic_msgs::DiagnosticArray =
        hopswarm_msgs::decode(&diags.last().unwrap().1).unwrap();
    assert!(
        last.status.iter().any(|st| st.name.ends_with("lander_004")
            && st.message == "thruster failed (scenario fault from step 5, for good)"),
        "{:?}",
        last.status.iter().map(|s| &s.message).collect::<Vec<_>>()
    );
    let sc = assert_matches_twin(&dir);
    assert_eq!(sc.faults.events.len(), 3, "the resolved scenario keeps the events");
}

#[test]
fn a_killed_lander_restarted_mid_run_rejoins_with_its_state_from_the_world() {
    let tmp = tempfile::tempdir().unwrap();
    let steps = 6000u64;
    let domain = domain_for("faults_rejoin");
    let scenario = coverage_with(tmp.path(), "s.toml", "[lockstep]\ntimeout_ms = 1000\n");
    let mut launcher = spawn_launcher(&scenario, domain, tmp.path(), &["--landers", "8", "--steps", "6000"]);
    let run = tmp.path().join("run");
    let resolved = run.join("scenario.toml");
    wait_for_event(&run, "step", &[("step", 600)], Duration::from_secs(120));
    let pids = pids_matching(&format!("lander_node --scenario {} --id 3 --domain", resolved.display()));
    assert_eq!(pids.len(), 1, "{pids:?}");
    kill9(pids[0]);
    wait_for_event(&run, "lost", &[("lander", 3)], Duration::from_secs(60));
    // a new process for lander 3
    let restarted = Command::new(bin("lander_node"))
        .arg("--scenario")
        .arg(&resolved)
        .args(["--id", "3", "--rejoin", "--domain", &domain.to_string()])
        .env("HOPSWARM_LOG", "error")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let status = launcher.wait().unwrap();
    let restarted = restarted.wait_with_output().unwrap();
    let log = std::fs::read_to_string(tmp.path().join("launcher.log")).unwrap();
    let rlog = String::from_utf8_lossy(&restarted.stderr);
    assert!(status.success(), "{log}");
    assert!(restarted.status.success(), "the restarted lander ends with the run: {rlog}");
    assert!(rlog.contains("asking the world to rejoin") && rlog.contains("rejoined, ticked again from step"), "{rlog}");
    let s = summary(&run);
    assert_eq!(s["lost"], serde_json::json!([]), "back in the swarm at the end: {s}");
    let rejoined = s["rejoined"].as_array().unwrap();
    assert_eq!(rejoined.len(), 1, "{s}");
    let back_at = rejoined[0]["step"].as_u64().unwrap();
    assert!(back_at > 603 && back_at < steps, "{s}");
    assert!(log.contains(&format!("lander 3 rejoined at step {back_at}")), "{log}");
    let ms = std::fs::read_to_string(run.join("logs/mothership.log")).unwrap();
    assert!(ms.contains("lander 3 reported lost") && ms.contains("lander 3 is back (rejoined)"), "{ms}");
    // it answered from the step it rejoined to the end
    let mcap = run.join("run.mcap");
    let answers: Vec<u64> = messages(&mcap, "/lander_003/action")
        .iter()
        .map(|(_, p)| hopswarm_msgs::decode::<LanderAction>(p).unwrap().step)
        .collect();
    let after: Vec<u64> = answers.iter().copied().filter(|&k| k >= back_at).collect();
    assert_eq!(after, (back_at..steps).collect::<Vec<_>>());
    // its first tick after the restart carried the body the world kept for it
    let ticks = messages(&mcap, "/lander_003/tick");
    let tf = messages(&mcap, "/tf");
    let first_back: hopswarm_msgs::lander_msgs::LanderTick = ticks
        .iter()
        .map(|(_, p)| hopswarm_msgs::decode::<hopswarm_msgs::lander_msgs::LanderTick>(p).unwrap())
        .find(|t| t.step == back_at)
        .expect("ticked again");
    let before: TFMessage = hopswarm_msgs::decode(&tf[back_at as usize - 1].1).unwrap();
    assert_eq!(first_back.position.x.to_bits(), before.transforms[3].transform.translation.x.to_bits());
    // and the recording re-simulates bit for bit, the rejoin included
    let resim = Command::new(bin("hopswarm")).arg("resim").arg(&mcap).output().unwrap();
    assert!(resim.status.success(), "{}", String::from_utf8_lossy(&resim.stderr));
}

#[test]
fn a_killed_mothership_is_waited_for_three_steps_then_the_run_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let steps = 3000u64;
    let domain = domain_for("faults_mothership_killed");
    let scenario = coverage_with(tmp.path(), "s.toml", "[lockstep]\ntimeout_ms = 1000\n");
    let mut launcher = spawn_launcher(&scenario, domain, tmp.path(), &["--landers", "6", "--steps", "3000"]);
    let run = tmp.path().join("run");
    wait_for_event(&run, "step", &[("step", 600)], Duration::from_secs(120));
    let ms = pids_matching(&format!("mothership_node --scenario {}", run.join("scenario.toml").display()));
    assert_eq!(ms.len(), 1, "{ms:?}");
    kill9(ms[0]);
    let status = launcher.wait().unwrap();
    let log = std::fs::read_to_string(tmp.path().join("launcher.log")).unwrap();
    // the run completes; the launcher still says the mothership failed
    assert_eq!(status.code(), Some(1), "{log}");
    assert!(log.contains("mothership exited with code 137"), "{log}");
    assert!(log.contains("no longer waited for, the run goes on with its last mission"), "{log}");
    let s = summary(&run);
    assert_eq!(s["steps"], steps);
    assert_eq!(s["lost"], serde_json::json!([]));
    // three 1 s timeouts, not one per remaining step
    assert!(s["loop_s"].as_f64().unwrap() < 60.0, "{s}");
}
