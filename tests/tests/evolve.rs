//! `hopswarm evolve` and `hopswarm score` end to end:
//!
//! - the paper's protocol with the defaults (5 runs x population 50 x 40 generations, crossover
//!   0.8, mutation 0.2, 10 % killed per evaluation) writes its CSVs, the Pareto fronts and the
//!   best design as a scenario, and the best design's eq (18) fitness beats the human design's
//!   (40 landers, D 3) on the same held-out seeds;
//! - same seed, same files, with 1 thread and with 2;
//! - the best design's scenario runs as a real distributed swarm, with its 10 % kills, bit for
//!   bit like the in-process twin (`hopswarm resim`);
//! - the redundancy objectives score the survivors' minimum degree, 0 where they split;
//! - bad input exits 2 with one line.

use hopswarm_scenario::Scenario;
use hopswarm_tests::{bin, domain_for, launch, summary};
use std::path::Path;
use std::process::{Command, Output};

fn hopswarm(args: &[&str]) -> Output {
    Command::new(bin("hopswarm")).args(args).output().expect("hopswarm runs")
}

fn evolve(dir: &Path, extra: &[&str]) -> String {
    let mut args = vec!["evolve", "--out", dir.to_str().unwrap()];
    args.extend(extra);
    let out = hopswarm(&args);
    assert!(out.status.success(), "evolve failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// eq (18) of the `human` and `evolved` rows of a comparison table.
fn overall(table: &str, design: &str) -> f64 {
    let row = table.lines().find(|l| l.starts_with(&format!("| {design} |"))).expect("a row per design");
    let cell = row.split('|').nth(10).unwrap().trim().trim_matches('*');
    cell.parse().unwrap()
}

#[test]
fn the_paper_protocol_runs_with_the_defaults_and_beats_the_human_design() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("evo");
    let stdout = evolve(&dir, &[]);
    for f in ["generations.csv", "generations_by_run.csv", "pareto.csv", "finalists.csv", "best.toml", "summary.json"] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    // Figs 18-19: a PNG of the default size with lines on it
    hopswarm_tests::assert_png(&dir.join("evolution.png"), (1400, 600), 20_000);
    // the final fronts, in design and objective space
    hopswarm_tests::assert_png(&dir.join("pareto.png"), (1400, 1000), 20_000);
    // generation 0..=40, one row each, the run mean
    let gens = std::fs::read_to_string(dir.join("generations.csv")).unwrap();
    assert_eq!(gens.lines().count(), 1 + 41);
    assert!(gens.starts_with("generation,evaluations,best_area,best_degree,best_time,best_energy,best_overall"));
    let by_run = std::fs::read_to_string(dir.join("generations_by_run.csv")).unwrap();
    assert_eq!(by_run.lines().count(), 1 + 5 * 41);
    // the mean best eq (18) never falls (elitism keeps the fronts; eq 18's best can only move
    // within the front, so check the overall trend: last >= first)
    let col = |line: &str, k: usize| line.split(',').nth(k).unwrap().parse::<f64>().unwrap();
    let first = col(gens.lines().nth(1).unwrap(), 6);
    let last = col(gens.lines().last().unwrap(), 6);
    assert!(last >= first, "best eq (18) fell from {first} to {last}");
    // the final fronts: 19-bit genomes, objectives in [0, 1]
    let pareto = std::fs::read_to_string(dir.join("pareto.csv")).unwrap();
    for line in pareto.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[2].len(), 19, "{line}");
        for v in &f[7..12] {
            let v: f64 = v.parse().unwrap();
            assert!((0.0..=1.0).contains(&v), "{line}");
        }
    }
    // the best design is a valid scenario with the protocol's kills
    let best = std::fs::read_to_string(dir.join("best.toml")).unwrap();
    let s = Scenario::from_toml(&best, "best.toml").unwrap();
    assert_eq!((s.faults.kill_fraction, s.faults.kill_step), (0.1, 20));
    assert_eq!(s.planner.c_obs, s.planner.c_cov);
    // the human design loses on the same held-out seeds
    let table = std::fs::read_to_string(dir.join("comparison.md")).unwrap();
    let (human, evolved) = (overall(&table, "human"), overall(&table, "evolved"));
    assert!(evolved > human, "evolved {evolved} <= human {human}:\n{table}");
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sum["evaluations"], 5 * 50 * 41);
    eprintln!(
        "paper protocol: {} evaluations in {:.1} s ({:.0}/s); found N {} D {}; eq (18) evolved {evolved} vs human {human}",
        sum["evaluations"],
        sum["wall_s"].as_f64().unwrap(),
        sum["evaluations_per_s"].as_f64().unwrap(),
        s.landers,
        s.planner.degree
    );
    assert!(stdout.contains("best design: N "));
}

#[test]
fn same_seed_same_files_with_one_thread_and_with_two() {
    let tmp = tempfile::tempdir().unwrap();
    let small = ["--runs", "2", "--population", "12", "--generations", "5", "--seed", "7", "--compare-seeds", "2"];
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    evolve(&a, &[&small[..], &["--threads", "1"]].concat());
    evolve(&b, &[&small[..], &["--threads", "2"]].concat());
    for f in ["generations.csv", "generations_by_run.csv", "pareto.csv", "finalists.csv", "best.toml", "comparison.md"]
    {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f} differs between 1 and 2 threads");
    }
    // another seed searches differently
    let c = tmp.path().join("c");
    evolve(&c, &[&small[..6], &["--seed", "8", "--compare-seeds", "2"]].concat());
    assert_ne!(
        std::fs::read(a.join("generations_by_run.csv")).unwrap(),
        std::fs::read(c.join("generations_by_run.csv")).unwrap()
    );
}

#[test]
fn an_evolved_design_runs_distributed_with_its_kills_bit_for_bit() {
    // a best.toml as `evolve` writes it (10 % killed at step 20), on 20 landers and 60 steps to
    // keep the process count within the CI machine
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("evo");
    evolve(&dir, &["--runs", "1", "--population", "8", "--generations", "2", "--compare-seeds", "1"]);
    let run = tmp.path().join("run");
    let out = launch(&dir.join("best.toml"), domain_for("evolve_best"), &run, &["--landers", "20", "--steps", "60"]);
    assert!(out.status.success(), "swarm.sh failed: {}", String::from_utf8_lossy(&out.stderr));
    let resolved = Scenario::from_toml(&std::fs::read_to_string(run.join("scenario.toml")).unwrap(), "s").unwrap();
    let killed = hopswarm_scenario::faults::killed_landers(&resolved);
    assert_eq!(killed.len(), 2, "10 % of 20");
    // the killed landers are lost after lockstep.lost_after_missed missed steps
    let sum = summary(&run);
    let lost: Vec<u64> = sum["lost_at"].as_array().unwrap().iter().map(|v| v["id"].as_u64().unwrap()).collect();
    assert_eq!(lost, killed.iter().map(|&k| u64::from(k)).collect::<Vec<_>>(), "{sum}");
    for l in sum["lost_at"].as_array().unwrap() {
        assert_eq!(l["step"].as_u64().unwrap(), 20 + u64::from(resolved.lockstep.lost_after_missed) - 1, "{sum}");
    }
    let resim = hopswarm(&["resim", run.join("run.mcap").to_str().unwrap()]);
    assert!(resim.status.success(), "{}", String::from_utf8_lossy(&resim.stderr));
    assert!(String::from_utf8_lossy(&resim.stdout).contains("identical, bit for bit"));
}

#[test]
fn the_redundancy_objectives_score_the_weakest_survivor_of_a_connected_swarm() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("red");
    // a reduced protocol (2 runs x 16 x 8 generations, 5 held-out seeds; the full one is in
    // docs/evolution.md)
    let small = ["--runs", "2", "--population", "16", "--generations", "8", "--compare-seeds", "5"];
    let stdout = evolve(&dir, &[&small[..], &["--objectives", "redundancy"]].concat());
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sum["objectives"], "redundancy");
    assert!(stdout.contains("redundancy objectives"), "{stdout}");
    // per seed D_n is the survivors' minimum degree over D_req = 3 (0, 1/3, 2/3 or 1), and 0 on a
    // seed where they split: the mean over 5 seeds is a whole number of fifteenths, 0 if never
    // connected; the minimum degree column is what it counts. The chosen design's survivors stay
    // connected on every held-out seed.
    for design in ["human", "evolved"] {
        let row = stdout.lines().find(|l| l.starts_with(&format!("| {design} |"))).expect("a row per design");
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let d_n: f64 = cells[7].parse().unwrap();
        let fifteenths = d_n * 15.0;
        assert!((fifteenths - fifteenths.round()).abs() < 0.02, "{row}");
        let connected: usize = cells[17].split(' ').next().unwrap().parse().unwrap();
        assert_eq!(cells[17], format!("{connected} of 5"), "{row}");
        if design == "evolved" {
            assert_eq!(connected, 5, "{row}");
        }
        if connected == 0 {
            assert_eq!(d_n, 0.0, "{row}");
        }
        let min_degree: f64 = cells[16].parse().unwrap();
        assert!(d_n <= min_degree / 3.0 + 0.01, "{row}");
        // the human design is the reference: 1 / (1 + 1) on every seed
        if design == "human" {
            assert_eq!((cells[8], cells[9]), ("0.500", "0.500"), "{row}");
        }
    }
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let out_dir = tmp.path().join("x");
    let o = out_dir.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["evolve", "--out", o, "--crossover", "1.5"], "--crossover 1.5 is out of range (allowed: 0 <= x <= 1"),
        (&["evolve", "--out", o, "--mutation", "-0.2"], "--mutation -0.2 is out of range"),
        (&["evolve", "--out", o, "--population", "0"], "--population 0 is out of range (allowed: >= 2)"),
        (&["evolve", "--out", o, "--runs", "0"], "--runs 0 is out of range"),
        (
            &["evolve", "--out", o, "--model", "newtonian"],
            "--model \"newtonian\" is not a model (allowed: planar, rigid_body)",
        ),
        (&["evolve", "--out", o, "--kill-fraction", "2"], "--kill-fraction 2 is out of range"),
        (
            &["evolve", "--out", o, "--objectives", "mean"],
            "--objectives \"mean\" is not an objective set (allowed: paper, redundancy)",
        ),
        (&["evolve", "--out", o, "--kill-step", "500"], "--kill-step 500 is out of range (allowed: 0..200"),
        (&["evolve", "--out", o, "--workers", "mpi"], "--workers \"mpi\" is not an evaluator (allowed: local, ros)"),
        (&["evolve", "--out", o, "--workers", "ros", "--worker-wait", "0"], "--worker-wait 0 is out of range"),
        (&["score", "scenarios/coverage.toml", "--seeds", "9-3"], "--seeds 9-3: expected A-B with A <= B"),
        (&["score", "nowhere.toml"], "nowhere.toml: cannot read scenario"),
        (&["worker", "--threads", "0"], "--threads 0: at least one thread is needed"),
        (
            &["plot", "scenarios/coverage.toml", "--kind", "pareto", "--out", "x.png"],
            "no column `run` (expected the pareto.csv of hopswarm evolve)",
        ),
    ];
    for (args, want) in cases {
        let out = Command::new(bin("hopswarm")).args(*args).current_dir(hopswarm_tests::root()).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert!(!out_dir.exists(), "nothing written on bad input");
}

/// A search killed (SIGKILL) after a few generations and continued with `--resume DIR` writes
/// the files of a search never stopped, byte for byte; a checkpoint of other flags is refused,
/// naming what differs.
#[test]
fn a_killed_search_resumed_from_its_checkpoint_writes_the_files_of_one_never_stopped() {
    let tmp = tempfile::tempdir().unwrap();
    let flags = [
        "--runs",
        "2",
        "--population",
        "16",
        "--generations",
        "12",
        "--seed",
        "4",
        "--compare-seeds",
        "2",
        "--threads",
        "2",
    ];
    let cut = kill_and_resume(tmp.path(), &flags, 3);
    // other flags: refused, naming what differs
    let mut other = flags.to_vec();
    other[3] = "17";
    let out = hopswarm(&[&["evolve", "--resume", cut.to_str().unwrap()][..], &other].concat());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("checkpoint.json: a checkpoint of another search (different protocol settings)"), "{err}");
    let out = hopswarm(&["evolve", "--resume", tmp.path().join("nowhere").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read checkpoint.json"));
}

/// Run the search of `flags` whole, and again killed (SIGKILL) once every run has checkpointed
/// generation `kill_at`, then continued with `--resume`: the same files, byte for byte. The
/// folder of the resumed search.
fn kill_and_resume(tmp: &Path, flags: &[&str], kill_at: u64) -> std::path::PathBuf {
    let whole = tmp.join("whole");
    evolve(&whole, flags);
    let cut = tmp.join("cut");
    let mut child = Command::new(bin("hopswarm"))
        .args(["evolve", "--out", cut.to_str().unwrap()])
        .args(flags)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let generations = |text: &str| -> Vec<u64> {
        let v: serde_json::Value = serde_json::from_str(text).unwrap();
        v["runs"].as_array().unwrap().iter().map(|r| r["population"]["generation"].as_u64().unwrap_or(0)).collect()
    };
    let last: u64 = flags.iter().position(|f| *f == "--generations").map(|i| flags[i + 1].parse().unwrap()).unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let at_kill = loop {
        assert!(std::time::Instant::now() < deadline, "no checkpoint of generation {kill_at}");
        assert!(child.try_wait().unwrap().is_none(), "the search ended before it could be killed");
        if let Ok(text) = std::fs::read_to_string(cut.join("checkpoint.json")) {
            let g = generations(&text);
            if g.iter().all(|&g| g >= kill_at) {
                child.kill().unwrap();
                break g;
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    let _ = child.wait();
    let text = std::fs::read_to_string(cut.join("checkpoint.json")).unwrap();
    let left = generations(&text);
    assert!(
        left.iter().any(|&g| g < last),
        "killed at generations {at_kill:?}, checkpoint {left:?}: nothing left to resume"
    );
    assert!(!cut.join("best.toml").exists());
    let out = hopswarm(&[&["evolve", "--resume", cut.to_str().unwrap()][..], flags].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("resumed with "));
    for f in ["generations.csv", "generations_by_run.csv", "pareto.csv", "finalists.csv", "best.toml", "comparison.md"]
    {
        assert!(
            std::fs::read(whole.join(f)).unwrap() == std::fs::read(cut.join(f)).unwrap(),
            "{f} differs after the resume"
        );
    }
    eprintln!("killed with every run past generation {kill_at} (checkpoint at {left:?}); resumed to the same files");
    cut
}

/// The rigid-body search on Castalia (the base cut to 150 steps, so that an evaluation costs
/// tenths of a second) continues from its checkpoint to the files of a search never stopped.
#[test]
fn a_killed_rigid_body_search_resumes_to_the_files_of_one_never_stopped() {
    let tmp = tempfile::tempdir().unwrap();
    let root = hopswarm_tests::root();
    let text = std::fs::read_to_string(root.join("scenarios/castalia.toml")).unwrap();
    let shape = root.join("data/castalia/castalia.obj");
    let text = text
        .replace("steps = 12000", "steps = 150")
        .replace("shape_file = \"../data/castalia/castalia.obj\"", &format!("shape_file = \"{}\"", shape.display()));
    let base = tmp.path().join("castalia150.toml");
    std::fs::write(&base, text).unwrap();
    std::env::set_var("HOPSWARM_CACHE_DIR", hopswarm_tests::cache_dir());
    let flags = [
        "--model",
        "rigid_body",
        "--scenario",
        base.to_str().unwrap(),
        "--runs",
        "1",
        "--population",
        "4",
        "--generations",
        "3",
        "--compare-seeds",
        "1",
        "--threads",
        "2",
    ];
    let cut = kill_and_resume(tmp.path(), &flags, 1);
    let best = std::fs::read_to_string(cut.join("best.toml")).unwrap();
    assert!(best.contains(&format!("shape_file = \"{}\"", shape.canonicalize().unwrap().display())), "{best}");
}

/// `hopswarm plot --kind designs` draws coverage and minimum degree against the fraction
/// killed from the CSV `evolution_answer.sh` writes; a cell that is not a number is named.
#[test]
fn the_designs_plot_draws_the_csv_and_names_a_bad_cell() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("designs.csv");
    let mut text = String::from("objectives,killed_percent,design,coverage,min_degree\n");
    for (set, k, cov, deg) in
        [("paper", 0, 0.95, 1.5), ("paper", 10, 0.93, 1.2), ("redundancy", 0, 0.9, 2.0), ("redundancy", 10, 0.88, 1.8)]
    {
        text += &format!("{set},{k},human 40 / D 3,0.55,3.0\n{set},{k},chosen,{cov},{deg}\n");
    }
    std::fs::write(&csv, &text).unwrap();
    let png = tmp.path().join("d.png");
    let out = hopswarm(&[
        "plot",
        csv.to_str().unwrap(),
        "--kind",
        "designs",
        "--size",
        "1000x500",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    hopswarm_tests::assert_png(&png, (1000, 500), 10_000);
    std::fs::write(&csv, text.replace("0.93", "many")).unwrap();
    let out = hopswarm(&["plot", csv.to_str().unwrap(), "--kind", "designs", "--out", png.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("designs.csv: line 5: column `coverage` is not a number"), "{err}");
}

/// `--workers ros` fails with one line naming the domain when no worker answers within
/// `--worker-wait`, and refuses (naming it) a worker of another executable: a copy of this
/// one with a byte appended, which runs the same but cannot be trusted to give the same bits.
#[test]
fn ros_workers_absent_or_of_another_build_stop_the_search_naming_the_domain_and_the_worker() {
    let tmp = tempfile::tempdir().unwrap();
    let domain = domain_for("evolve_workers_bad").to_string();
    let small = ["--runs", "1", "--population", "4", "--generations", "1", "--compare-seeds", "1"];
    let search = |wait: &str| {
        let o = tmp.path().join(format!("evo{wait}"));
        let mut args = vec!["evolve", "--workers", "ros", "--domain", &domain, "--worker-wait", wait];
        args.extend(["--out", o.to_str().unwrap()]);
        args.extend(small);
        hopswarm(&args)
    };
    let out = search("1");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let want = format!("no hopswarm worker of this build and experiment answered on ROS domain {domain} within 1 s");
    assert!(err.contains(&want), "{err}");
    assert!(!err.contains("refused"), "{err}");

    let other = tmp.path().join("hopswarm-other");
    let mut exe = std::fs::read(bin("hopswarm")).unwrap();
    exe.push(0);
    std::fs::write(&other, exe).unwrap();
    std::fs::set_permissions(&other, std::os::unix::fs::PermissionsExt::from_mode(0o755)).unwrap();
    let mut worker = Command::new(&other)
        .args(["worker", "--threads", "1", "--name", "foreign", "--domain", &domain])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let out = search("4");
    let _ = worker.kill();
    let _ = worker.wait();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("WARN") && err.contains("worker foreign runs build "), "{err}");
    assert!(err.contains(&want.replace("1 s", "4 s")) && err.contains("refused: foreign runs build"), "{err}");
}
