//! `hopswarm nsga2` side by side with pymoo 0.6's NSGA-II (Blank & Deb's framework), both scored
//! by one independent indicator.
//!
//! Criterion: on ZDT1, ZDT2, ZDT3 (population 100, real-coded, 30
//! variables) and DTLZ2 (3 objectives, 12 variables) the median hypervolume that hopswarm's
//! NSGA-II reaches is at least 98 % of pymoo 0.6 NSGA-II's at equal evaluations (reference
//! point 1.1 in each objective, median of seeds 1-5). Tolerance: `ours >= 0.98 * pymoo`, on the
//! medians, nothing else.
//!
//! Both sides run pymoo's default real-coded configuration (SBX eta 15 prob 0.9, polynomial
//! mutation eta 20 with per-variable probability 1/n_var, duplicates eliminated) for 20,000
//! evaluations: pymoo's `("n_gen", 200)` counts the initial population as generation 1, while
//! `hopswarm nsga2 --generations` counts the offspring generations after it, so ours runs
//! `--generations 199`; the test asserts that both report 20,000 evaluations.
//! `tests/python/nsga2_pymoo.py` runs pymoo and computes the hypervolume of pymoo's final
//! populations and of our final first fronts (the CSVs) with `pymoo.indicators.hv.HV` (moocore's
//! exact hypervolume), so neither side is scored by hopswarm's own code; the hypervolume that
//! `hopswarm nsga2` prints must agree with it to its 6 printed decimals.
//!
//! Harness check: on ZDT1 the true front's hypervolume (reference 1.1) is 1.21 - 1/3 = 0.8767;
//! pymoo's median must reach 98 % of it (it reaches about 99 %).
//!
//! Benchmark (not gated, STYLE habit 14): the summary line per problem gives the time ratio,
//! pymoo's median wall time per run over ours, both on one thread (`--threads 1`; pymoo's time
//! is `time.perf_counter` around `minimize`, ours the time the CLI prints), measured in this run.
//!
//! About 21 s on 2 cores, nearly all of it pymoo (about 0.9 s per run, 20 runs, a warm-up run and
//! one interpreter start per problem); ours takes about 0.05 s per run.

use hopswarm_tests::{bin, root, venv_python};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const POPULATION: u64 = 100;
const EVALUATIONS: u64 = 20_000;
const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];
/// Issue 4: our median hypervolume >= 98 % of pymoo's.
const TOLERANCE: f64 = 0.98;
const REFERENCE_POINT: f64 = 1.1;
const PROBLEMS: [&str; 4] = ["zdt1", "zdt2", "zdt3", "dtlz2"];

/// What `hopswarm nsga2` printed about one run.
struct OurRun {
    evaluations: u64,
    seconds: f64,
    hypervolume: f64,
}

/// The leading number (digits and dots) of `text`.
fn leading_number(text: &str) -> Option<f64> {
    let end = text.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(text.len());
    text[..end].parse().ok()
}

/// Parse `... N evaluations in T s; hypervolume H (reference point 1.1)`.
fn parse_line(line: &str) -> Option<OurRun> {
    let before = &line[..line.find(" evaluations in ")?];
    let evaluations = before.rsplit(|c: char| !c.is_ascii_digit()).next()?.parse().ok()?;
    let seconds = leading_number(&line[line.find("evaluations in ")? + "evaluations in ".len()..])?;
    let hypervolume = leading_number(&line[line.find("hypervolume ")? + "hypervolume ".len()..])?;
    Some(OurRun { evaluations, seconds, hypervolume })
}

fn run_ours(problem: &str, seed: u64, front: &Path) -> OurRun {
    let generations = EVALUATIONS / POPULATION - 1;
    let out = Command::new(bin("hopswarm"))
        .args(["nsga2", "--problem", problem, "--population", &POPULATION.to_string()])
        .args(["--generations", &generations.to_string(), "--seed", &seed.to_string(), "--threads", "1"])
        .arg("--out")
        .arg(front)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "hopswarm nsga2 {problem} seed {seed}: {}", String::from_utf8_lossy(&out.stderr));
    parse_line(stdout.trim())
        .unwrap_or_else(|| panic!("hopswarm nsga2 {problem} seed {seed}: cannot parse its line `{}`", stdout.trim()))
}

fn run_pymoo(problem: &str, fronts: &[PathBuf]) -> Value {
    let seeds: Vec<String> = SEEDS.iter().map(u64::to_string).collect();
    let out = Command::new(venv_python())
        .arg(root().join("tests/python/nsga2_pymoo.py"))
        .args(["--problem", problem, "--population", &POPULATION.to_string()])
        .args(["--generations", &(EVALUATIONS / POPULATION).to_string(), "--seeds", &seeds.join(",")])
        .arg("--ours")
        .args(fronts)
        .output()
        .unwrap();
    assert!(out.status.success(), "nsga2_pymoo.py {problem} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("nsga2_pymoo.py prints JSON")
}

fn floats(v: &Value, key: &str) -> Vec<f64> {
    v[key].as_array().unwrap_or_else(|| panic!("no `{key}` in {v}")).iter().map(|x| x.as_f64().unwrap()).collect()
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn list(values: &[f64]) -> String {
    values.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(" ")
}

#[test]
fn median_hypervolume_is_at_least_98_percent_of_pymoo_on_zdt1_zdt2_zdt3_dtlz2() {
    let tmp = tempfile::tempdir().unwrap();
    let mut short = Vec::new();
    for problem in PROBLEMS {
        let fronts: Vec<PathBuf> = SEEDS.iter().map(|s| tmp.path().join(format!("{problem}_seed{s}.csv"))).collect();
        let ours: Vec<OurRun> = SEEDS.iter().zip(&fronts).map(|(&s, f)| run_ours(problem, s, f)).collect();
        let py = run_pymoo(problem, &fronts);

        assert_eq!(py["evaluations"].as_u64(), Some(EVALUATIONS), "pymoo {problem}: {py}");
        for (run, seed) in ours.iter().zip(SEEDS) {
            assert_eq!(run.evaluations, EVALUATIONS, "ours {problem} seed {seed}: evaluations");
        }
        let ours_hv = floats(&py, "ours_hv");
        let pymoo_hv = floats(&py, "pymoo_hv");
        assert_eq!(ours_hv.len(), SEEDS.len(), "{py}");
        assert_eq!(pymoo_hv.len(), SEEDS.len(), "{py}");
        // our printed hypervolume (hopswarm_evolve::hypervolume) against moocore's on the same front
        for ((run, hv), seed) in ours.iter().zip(&ours_hv).zip(SEEDS) {
            assert!(
                (run.hypervolume - hv).abs() <= 1e-6,
                "{problem} seed {seed}: hopswarm prints hypervolume {} but moocore gives {hv} for its front",
                run.hypervolume
            );
        }
        let front_hv = py["front_hv"].as_f64().unwrap();
        let (ours_med, pymoo_med) = (median(&ours_hv), median(&pymoo_hv));
        if problem == "zdt1" {
            let exact = REFERENCE_POINT * REFERENCE_POINT - 1.0 / 3.0;
            assert!((front_hv - exact).abs() < 1e-3, "ZDT1's true front: hypervolume {front_hv}, expected {exact}");
            assert!(pymoo_med >= TOLERANCE * exact, "harness: pymoo's ZDT1 median {pymoo_med} is far below {exact}");
        }
        let ours_s: Vec<f64> = ours.iter().map(|r| r.seconds).collect();
        let pymoo_s = floats(&py, "pymoo_time_s");
        let (ours_t, pymoo_t) = (median(&ours_s), median(&pymoo_s));
        eprintln!(
            "{problem}: hypervolume median ours {ours_med:.6} pymoo {pymoo_med:.6} ratio {:.4} (need >= {TOLERANCE}; \
             true front {front_hv:.4}); per seed ours [{}] pymoo [{}]; time median ours {ours_t:.3} s pymoo \
             {pymoo_t:.3} s, pymoo/ours {:.1}x (one thread each, {EVALUATIONS} evaluations, pymoo {})",
            ours_med / pymoo_med,
            list(&ours_hv),
            list(&pymoo_hv),
            pymoo_t / ours_t.max(1e-9),
            py["pymoo_version"].as_str().unwrap_or("?"),
        );
        if ours_med < TOLERANCE * pymoo_med {
            short.push(format!(
                "{problem}: median hypervolume {ours_med:.6} < {TOLERANCE} x pymoo's {pymoo_med:.6} (ratio {:.4}; \
                 per seed ours [{}] pymoo [{}])",
                ours_med / pymoo_med,
                list(&ours_hv),
                list(&pymoo_hv)
            ));
        }
    }
    assert!(short.is_empty(), "below 98 % of pymoo 0.6 NSGA-II:\n{}", short.join("\n"));
}

#[test]
fn the_summary_line_parses() {
    let r = parse_line(
        "zdt1: population 100, 199 generations, 20000 evaluations in 0.041 s; hypervolume 0.870123 (reference point 1.1)",
    )
    .unwrap();
    assert_eq!(r.evaluations, 20000);
    assert_eq!(r.seconds, 0.041);
    assert_eq!(r.hypervolume, 0.870123);
    assert!(parse_line("zdt1: something else").is_none());
}
