//! `hopswarm evolve` and `hopswarm score`: the paper's design search (Sec. 7) and the human
//! versus evolved comparison, with their files.

use crate::cli::{CrossoverKind, EvolveArgs, OverrideArgs, PoolArgs, ScoreArgs};
use crate::common::{load, out, parse_seeds, progress, search_base, search_config, utc_stamp, with_threads};
use crate::fail::{Failure, OrInput as _};
use hopswarm_design::{
    evolve_from, score, Candidate, Design, Evaluator, EvolveConfig, EvolveOutcome, Fitness, GenerationStats, Job,
    Kills, Local, Measurement, RunState,
};
use hopswarm_scenario::Scenario;
use hopswarm_terrain_io::TerrainSource;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// The coverage scenario the search evaluates on when none is given (paper Sec. 6).
pub const BUILTIN_SCENARIO: &str = include_str!("../../scenarios/coverage.toml");

/// `hopswarm evolve`: runs the search into `--out` (its files, the comparison on held-out
/// seeds, `summary.json`) and prints the outcome; bad parameters are bad input.
pub fn command(a: EvolveArgs) -> Result<(), Failure> {
    check(&a)?;
    // the checkpoints name this executable: hash it while the base loads
    std::thread::spawn(crate::workers::build_id);
    let (base, base_path, terrain) = search_base(&a.search)?;
    let cfg = config(&a);
    let dir = match (&a.resume, &a.out) {
        (Some(r), Some(o)) if r != o => {
            return Err(Failure::input(format!(
                "--resume {} writes into that folder: leave --out {} out",
                r.display(),
                o.display()
            )))
        }
        (Some(r), _) => r.clone(),
        (None, Some(o)) => o.clone(),
        (None, None) => PathBuf::from(format!("runs/evolve-{}", utc_stamp())),
    };
    let human = Design::of(&base);
    let experiment = crate::workers::experiment_id(&base, cfg.kills(), terrain.mesh_hash());
    let search_id = crate::checkpoint::Search { experiment, cfg, human };
    let from = match &a.resume {
        Some(r) => crate::checkpoint::read(r, &search_id)?,
        None => Vec::new(),
    };
    std::fs::create_dir_all(&dir)
        .map_err(|e| Failure::input(format!("{}: cannot create the output folder: {e}", dir.display())))?;
    let saver = crate::checkpoint::Writer::new(&dir, search_id, &from);
    let tally = Tally::default();
    let ((outcome, wall, md), pool) = with_evaluator(&a.pool, &base, &cfg, &terrain, &tally, |ev| {
        let (outcome, wall) = search(&a, &dir, &base, &human, &cfg, ev, (&from, &saver))?;
        if let Some(e) = saver.failure() {
            tracing::warn!("the search ran, but its checkpoint could not be written (no --resume from it): {e}");
        }
        write_outputs(&dir, (&base, &base_path), &cfg, &outcome)?;
        crate::plot::evolution(&dir.join("generations.csv"), &dir.join("evolution.png"), (1400, 600))?;
        crate::plot_evolve::pareto(&dir.join("pareto.csv"), &dir.join("pareto.png"), (1400, 1000))?;
        let md = held_out(&a, &base, &human, outcome.best().design, &cfg, ev)?;
        Ok((outcome, wall, md))
    })?;
    let best = outcome.best().clone();
    std::fs::write(dir.join("comparison.md"), &md).map_err(Failure::runtime)?;
    let evaluations: u64 = outcome.runs.iter().map(|r| r.history.last().map_or(0, |g| g.evaluations)).sum();
    let summary = summary(&a, &best, evaluations, wall, &tally);
    let summary = serde_json::to_string_pretty(&summary).map_err(Failure::runtime)? + "\n";
    std::fs::write(dir.join("summary.json"), summary).map_err(Failure::runtime)?;
    let workers = pool.map_or(String::new(), |p| format!("workers: {p}\n"));
    let cut = tally.line(&base).unwrap_or_default();
    let rate = match evaluations as f64 / wall {
        r if r >= 10.0 => format!("{r:.0}"),
        r => format!("{r:.3}"),
    };
    out(&format!(
        "evolve: {evaluations} evaluations in {wall:.1} s ({rate} evaluations/s)\n{workers}{cut}\
         best design: {} (genome {}), eq (18) {:.4} mean over seeds {}..={}\n\n{md}\n\
         files: {}/{{generations.csv,generations_by_run.csv,pareto.csv,finalists.csv,best.toml,comparison.md,summary.json,evolution.png,pareto.png,checkpoint.json}}\n",
        best.design,
        best.genome,
        best.overall,
        a.seed,
        a.seed + a.runs as u64 - 1,
        dir.display()
    ))
}

/// What the evaluations of this process measured: how many, how many were cut short as failed
/// ([`hopswarm_design::FRAGMENTED_S_TO_CUT`]) and the steps they integrated against the
/// scenario's.
#[derive(Default)]
struct Tally {
    evaluations: AtomicU64,
    cut_short: AtomicU64,
    steps_run: AtomicU64,
    steps_full: AtomicU64,
}

impl Tally {
    fn add(&self, ms: &[Result<Measurement, hopswarm_design::DesignError>], steps: u64) {
        for m in ms.iter().flatten() {
            self.evaluations.fetch_add(1, Ordering::Relaxed);
            self.cut_short.fetch_add(u64::from(m.cut_short), Ordering::Relaxed);
            self.steps_run.fetch_add(m.steps_run, Ordering::Relaxed);
            self.steps_full.fetch_add(steps, Ordering::Relaxed);
        }
    }

    /// (evaluations, cut short as failed, fraction of the scenario's steps integrated).
    fn figures(&self) -> (u64, u64, f64) {
        let full = self.steps_full.load(Ordering::Relaxed).max(1) as f64;
        (
            self.evaluations.load(Ordering::Relaxed),
            self.cut_short.load(Ordering::Relaxed),
            self.steps_run.load(Ordering::Relaxed) as f64 / full,
        )
    }

    /// One line on the cut evaluations, for rigid-body searches (planar ones are never cut).
    fn line(&self, base: &Scenario) -> Option<String> {
        let (n, cut, fraction) = self.figures();
        hopswarm_design::cut_steps(base).map(|_| {
            format!(
                "cut short as failed (survivors split for {} s): {cut} of {n} evaluations measured here \
                 (references and held-out ones included); {:.1} % of their scenario steps integrated\n",
                hopswarm_design::FRAGMENTED_S_TO_CUT,
                fraction * 100.0
            )
        })
    }
}

/// An evaluator that counts what another measures ([`Tally`]).
struct Counted<'a> {
    inner: &'a dyn Evaluator,
    tally: &'a Tally,
}

impl Evaluator for Counted<'_> {
    fn measure(
        &self,
        base: &Scenario,
        kills: Kills,
        jobs: &[Job],
    ) -> Result<Vec<Result<Measurement, hopswarm_design::DesignError>>, hopswarm_design::DesignError> {
        let ms = self.inner.measure(base, kills, jobs)?;
        self.tally.add(&ms, base.steps);
        Ok(ms)
    }
}

/// Run `f` with the evaluator `--workers` names: this process's threads, or the workers on the
/// ROS domain (then also the line on who answered), counting what it measures in `tally`.
fn with_evaluator<T>(
    pool: &PoolArgs,
    base: &Scenario,
    cfg: &EvolveConfig,
    terrain: &TerrainSource,
    tally: &Tally,
    f: impl FnOnce(&dyn Evaluator) -> Result<T, Failure>,
) -> Result<(T, Option<String>), Failure> {
    if check_pool(pool)? {
        let domain = hopswarm_ros::domain_id(pool.domain).map_err(Failure::input)?;
        let wait = std::time::Duration::try_from_secs_f64(pool.worker_wait).map_err(|_| {
            Failure::input(format!("--worker-wait {} is out of range (allowed: 0 < x <= 1e9 s)", pool.worker_wait))
        })?;
        let ros = crate::workers::RosPool::start(domain, base, cfg.kills(), terrain.mesh_hash(), wait)?;
        let value = f(&Counted { inner: &ros, tally })?;
        return Ok((value, Some(ros.report())));
    }
    let factory = |s: &Scenario| terrain.world(s, "the evolution's base scenario");
    Ok((f(&Counted { inner: &Local { world: &factory }, tally })?, None))
}

/// `--workers` and `--worker-wait` are valid; whether the evaluations go to ROS workers.
fn check_pool(pool: &PoolArgs) -> Result<bool, Failure> {
    match pool.workers.as_str() {
        "local" => Ok(false),
        "ros" if !(pool.worker_wait.is_finite() && pool.worker_wait > 0.0) => Err(Failure::input(format!(
            "--worker-wait {} is out of range (allowed: a number of seconds > 0)",
            pool.worker_wait
        ))),
        "ros" => Ok(true),
        other => Err(Failure::input(format!("--workers {other:?} is not an evaluator (allowed: local, ros)"))),
    }
}

/// The search's probabilities, population and runs are in range.
fn check(a: &EvolveArgs) -> Result<(), Failure> {
    for (flag, v) in [("--crossover", a.crossover), ("--mutation", a.mutation)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(Failure::input(format!("{flag} {v} is out of range (allowed: 0 <= x <= 1, a probability)")));
        }
    }
    if a.population < 2 {
        return Err(Failure::input(format!("--population {} is out of range (allowed: >= 2)", a.population)));
    }
    if a.runs == 0 {
        return Err(Failure::input("--runs 0 is out of range (allowed: >= 1)"));
    }
    check_pool(&a.pool).map(|_| ())
}

/// The search's configuration from its flags.
fn config(a: &EvolveArgs) -> EvolveConfig {
    let mut cfg = search_config(&a.search);
    cfg.population = a.population;
    cfg.generations = a.generations;
    cfg.crossover_prob = a.crossover;
    cfg.mutation_prob = a.mutation;
    cfg.crossover = match a.crossover_kind {
        CrossoverKind::SinglePoint => hopswarm_evolve::BinaryCrossover::SinglePoint,
        CrossoverKind::Uniform => hopswarm_evolve::BinaryCrossover::Uniform,
    };
    cfg.runs = a.runs;
    cfg.seed = a.seed;
    cfg
}

/// Announce the search on stderr and run it with a progress bar; the outcome and its wall
/// time, s.
fn search(
    a: &EvolveArgs,
    dir: &Path,
    base: &Scenario,
    human: &Design,
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
    (from, saver): (&[Option<RunState>], &crate::checkpoint::Writer),
) -> Result<(EvolveOutcome, f64), Failure> {
    let (runs, population, generations) = (a.runs, a.population, a.generations);
    let total = (runs * population * (generations + 1)) as u64;
    let done: u64 = from.iter().flatten().map(|s| s.population.evaluations).sum();
    let resumed = if from.is_empty() { String::new() } else { format!(", resumed with {done} done") };
    hopswarm_ros::console::say(format_args!(
        "evolve: {runs} runs x population {population} x {generations} generations \
         ({total} evaluations{resumed}, {} model, {} threads) into {}",
        a.search.model,
        a.search.threads.unwrap_or_else(rayon::current_num_threads),
        dir.display()
    ));
    let bar = std::sync::Mutex::new(progress("evolve", "evaluations", total));
    let t0 = Instant::now();
    let save = |r: usize, s: &RunState| saver.save(r, s);
    // with the evaluations elsewhere, every run waits on its own thread, so that all runs keep
    // work queued for the workers (the runs' results do not depend on it)
    let threads = match a.pool.workers.as_str() {
        "ros" => Some(a.search.threads.unwrap_or_else(rayon::current_num_threads).max(a.runs)),
        _ => a.search.threads,
    };
    let outcome = with_threads(threads, || {
        let resume = Resume { from, done, checkpoint: &save };
        run(base, human, cfg, evaluator, Some(&bar), resume)
    })?
    .or_input()?;
    let wall = t0.elapsed().as_secs_f64();
    bar.into_inner().unwrap_or_else(|p| p.into_inner()).finish("");
    Ok((outcome, wall))
}

/// The human and the evolved design compared on the held-out seeds, as markdown.
fn held_out(
    a: &EvolveArgs,
    base: &Scenario,
    human: &Design,
    evolved: Design,
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
) -> Result<String, Failure> {
    let (seed, compare_seeds) = (a.seed, a.compare_seeds);
    let seeds: Vec<u64> = (0..compare_seeds).map(|k| seed + 1000 + k).collect();
    let named = vec![("human".to_string(), *human), ("evolved".to_string(), evolved)];
    let table = with_threads(a.search.threads, || compare(base, human, &named, &seeds, cfg, evaluator))?.or_input()?;
    Ok(format!(
        "Human versus evolved design on held-out seeds {}..={} ({} % killed at step {}, D_req {}, {} objectives):\n\n{table}",
        seed + 1000,
        seed + 999 + compare_seeds,
        cfg.kill_fraction * 100.0,
        cfg.kill_step,
        cfg.degree_required,
        cfg.objectives.as_str()
    ))
}

/// `summary.json` of a search: its parameters, speed and best design.
fn summary(a: &EvolveArgs, best: &Candidate, evaluations: u64, wall: f64, tally: &Tally) -> serde_json::Value {
    let (measured, cut_short, steps_fraction) = tally.figures();
    serde_json::json!({
        "runs": a.runs, "population": a.population, "generations": a.generations,
        "crossover": a.crossover, "mutation": a.mutation, "seed": a.seed,
        "model": a.search.model, "objectives": search_config(&a.search).objectives.as_str(),
        "threads": a.search.threads.unwrap_or_else(rayon::current_num_threads),
        "evaluations": evaluations, "wall_s": wall, "evaluations_per_s": evaluations as f64 / wall,
        "this_process": {"measured": measured, "cut_short": cut_short, "steps_integrated_fraction": steps_fraction},
        "best": {"genome": best.genome.to_string(), "landers": best.design.landers,
                 "required_degree": best.design.degree, "c_cov": best.design.c_cov, "c_com": best.design.c_com,
                 "area": best.fitness.area, "degree": best.fitness.degree, "time": best.fitness.time,
                 "energy": best.fitness.energy, "overall": best.overall},
    })
}

/// `hopswarm score`: the designs against the human one on `--seeds`, as a markdown table; bad
/// seeds, scenarios or parameters are bad input.
pub fn score_command(a: ScoreArgs) -> Result<(), Failure> {
    let seeds = parse_seeds(&a.seeds).map_err(|e| Failure::input(format!("--seeds {}: {e}", a.seeds)))?;
    check_pool(&a.pool)?;
    let (base, _, terrain) = search_base(&a.search)?;
    let cfg = search_config(&a.search);
    let human = Design::of(&base);
    let mut named = vec![("human".to_string(), human)];
    for f in &a.designs {
        let s = load(f, &OverrideArgs::default())?;
        named.push((f.display().to_string(), Design::of(&s)));
    }
    let tally = Tally::default();
    let (table, pool) = with_evaluator(&a.pool, &base, &cfg, &terrain, &tally, |ev| {
        with_threads(a.search.threads, || compare(&base, &human, &named, &seeds, &cfg, ev))?.or_input()
    })?;
    if let Some(p) = pool {
        hopswarm_ros::console::say(format_args!("score: workers: {p}"));
    }
    if let Some(line) = tally.line(&base) {
        hopswarm_ros::console::say(format_args!("score: {}", line.trim_end()));
    }
    out(&table)
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    let mut f = std::fs::File::create(path).map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?;
    f.write_all(text.as_bytes())?;
    Ok(())
}

const FIT_COLS: &str = "area,degree,time,energy,overall";

fn fit_cols(f: &Fitness) -> String {
    format!("{:.6},{:.6},{:.6},{:.6},{:.6}", f.area, f.degree, f.time, f.energy, f.overall())
}

fn stats_row(g: &GenerationStats) -> Vec<f64> {
    let b = &g.best;
    let d = &b.design;
    let mut v = vec![g.evaluations as f64];
    v.extend(b.fitness.as_array());
    v.push(b.overall);
    v.extend([f64::from(d.landers), f64::from(d.degree), d.c_cov, d.c_com]);
    v.extend(g.mean.as_array());
    v.push(g.mean.overall());
    v.push(g.front_size as f64);
    v
}

const STATS_HEADER: &str = "evaluations,best_area,best_degree,best_time,best_energy,best_overall,\
best_landers,best_required_degree,best_c_cov,best_c_com,mean_area,mean_degree,mean_time,mean_energy,mean_overall,front_size";

/// Write the search's files into `dir` for the base scenario read from `base_path`; the best
/// design's scenario text.
pub fn write_outputs(
    dir: &Path,
    (base, base_path): (&Scenario, &Path),
    cfg: &EvolveConfig,
    out: &EvolveOutcome,
) -> anyhow::Result<String> {
    // per generation, mean over runs (Figs 18-19)
    let gens = out.runs[0].history.len();
    let mut csv = format!("generation,{STATS_HEADER}\n");
    for g in 0..gens {
        let rows: Vec<Vec<f64>> = out.runs.iter().map(|r| stats_row(&r.history[g])).collect();
        let mean: Vec<String> = (0..rows[0].len())
            .map(|k| format!("{:.6}", rows.iter().map(|r| r[k]).sum::<f64>() / rows.len() as f64))
            .collect();
        writeln!(csv, "{g},{}", mean.join(","))?;
    }
    write(&dir.join("generations.csv"), &csv)?;
    let mut csv = format!("run,seed,generation,{STATS_HEADER}\n");
    for (r, run) in out.runs.iter().enumerate() {
        for g in &run.history {
            let row: Vec<String> = stats_row(g).iter().map(|v| format!("{v:.6}")).collect();
            writeln!(csv, "{r},{},{},{}", run.seed, g.generation, row.join(","))?;
        }
    }
    write(&dir.join("generations_by_run.csv"), &csv)?;
    // the final fronts
    let design_cols = "genome,landers,required_degree,c_cov,c_com";
    let cand = |c: &Candidate| {
        let d = &c.design;
        format!("{},{},{},{},{},{}", c.genome, d.landers, d.degree, d.c_cov, d.c_com, fit_cols(&c.fitness))
    };
    let mut csv = format!("run,seed,{design_cols},{FIT_COLS}\n");
    for (r, run) in out.runs.iter().enumerate() {
        for c in &run.front {
            writeln!(csv, "{r},{},{}", run.seed, cand(c))?;
        }
    }
    write(&dir.join("pareto.csv"), &csv)?;
    let mut csv = format!("rank,{design_cols},{FIT_COLS}\n");
    for (k, (c, _)) in out.finalists.iter().enumerate() {
        writeln!(csv, "{},{}", k + 1, cand(c))?;
    }
    write(&dir.join("finalists.csv"), &csv)?;
    // the best design as a scenario the launcher runs
    let best = out.best();
    let s = cfg.scenario(base, cfg.seed)?;
    // best.toml lives elsewhere than the base: its shape file absolute
    let mut s = hopswarm_terrain_io::with_absolute_shape(best.design.apply(&s, "best.toml")?, base_path);
    s.name = "evolved".into();
    s.description = format!(
        "Evolved by hopswarm evolve (seed {}, {} runs x {} x {} generations): {}",
        cfg.seed, cfg.runs, cfg.population, cfg.generations, best.design
    );
    let f = &best.fitness;
    let text = format!(
        "# The best design of `hopswarm evolve` by eq (18), mean over the runs' seeds {}..={}:\n\
         # genome {} = {}\n# A_n {:.4}, D_n {:.4}, T_n {:.4}, E_n {:.4}, eq (18) {:.4}\n\
         # Run it as a distributed swarm: launch_scripts/swarm.sh best.toml\n{}",
        cfg.seed,
        cfg.seed + cfg.runs as u64 - 1,
        best.genome,
        best.design,
        f.area,
        f.degree,
        f.time,
        f.energy,
        best.overall,
        s.to_toml()
    );
    write(&dir.join("best.toml"), &text)?;
    Ok(text)
}

/// A markdown table of designs scored on seeds: mean objectives and raw measurements (the
/// survivors' minimum degree, and on how many seeds they stayed one connected graph).
/// With `cuts` (a rigid-body base, whose evaluations may be cut short) a last column says on how
/// many seeds each design was cut short; the measurement columns average those at the cut.
pub fn comparison_table(
    names: &[String],
    designs: &[Design],
    scores: &[Vec<(Measurement, Fitness)>],
    cuts: bool,
) -> String {
    let (head, rule) = if cuts { (" cut short |", "---|") } else { ("", "") };
    let mut t = format!(
        "| design | N | D | C_cov | C_com | A_n | D_n | T_n | E_n | eq (18) | coverage | mean degree | settle steps | energy (J) | live | min degree | connected |{head}\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|{rule}\n",
    );
    for ((name, d), per_seed) in names.iter().zip(designs).zip(scores) {
        let n = per_seed.len() as f64;
        let fits: Vec<Fitness> = per_seed.iter().map(|(_, f)| *f).collect();
        let f = Fitness::mean(&fits);
        let mean = |g: fn(&Measurement) -> f64| per_seed.iter().map(|(m, _)| g(m)).sum::<f64>() / n;
        let _ = writeln!(
            t,
            "| {name} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | **{:.3}** | {:.3} | {:.2} | {:.1} | {:.1} | {:.1} | {:.2} | {} of {} |{}",
            d.landers,
            d.degree,
            d.c_cov,
            d.c_com,
            f.area,
            f.degree,
            f.time,
            f.energy,
            f.overall(),
            mean(|m| m.coverage),
            mean(|m| m.mean_degree),
            mean(|m| m.settle_steps as f64),
            mean(|m| m.energy_j),
            mean(|m| f64::from(m.live)),
            mean(|m| f64::from(m.min_degree)),
            per_seed.iter().filter(|(m, _)| m.live > 0 && m.components == 1).count(),
            per_seed.len(),
            if cuts {
                format!(" {} of {} |", per_seed.iter().filter(|(m, _)| m.cut_short).count(), per_seed.len())
            } else {
                String::new()
            },
        );
    }
    t
}

/// Score `designs` against `human` on `seeds`; the table.
pub fn compare(
    base: &Scenario,
    human: &Design,
    named: &[(String, Design)],
    seeds: &[u64],
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
) -> anyhow::Result<String> {
    let designs: Vec<Design> = named.iter().map(|(_, d)| *d).collect();
    let scores = score(base, human, &designs, seeds, cfg, evaluator)?;
    let names: Vec<String> = named.iter().map(|(n, _)| n.clone()).collect();
    Ok(comparison_table(&names, &designs, &scores, hopswarm_design::cut_steps(base).is_some()))
}

/// Run the search with a progress bar on stderr.
pub fn run(
    base: &Scenario,
    human: &Design,
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
    bar: Option<&std::sync::Mutex<hopswarm_ros::console::Progress>>,
    resume: Resume,
) -> anyhow::Result<EvolveOutcome> {
    let done = std::sync::atomic::AtomicU64::new(resume.done);
    let tick = || {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        // evaluations run on every worker thread: whoever gets the bar moves it
        if let Some(Ok(mut b)) = bar.map(|b| b.try_lock()) {
            b.set(n, "");
        }
    };
    Ok(evolve_from(base, human, cfg, evaluator, &tick, resume.from, resume.checkpoint)?)
}

/// Where a search starts: its runs' states (none: from the start), the evaluations they hold,
/// and what is called after each generation.
pub struct Resume<'a> {
    pub from: &'a [Option<RunState>],
    pub done: u64,
    pub checkpoint: &'a hopswarm_design::Checkpoint<'a>,
}
