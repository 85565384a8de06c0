//! `hopswarm evolve` and `hopswarm score`: the paper's design search (Sec. 7) and the human
//! versus evolved comparison, with their files.

use hopswarm_design::{
    evolve, score, Candidate, Design, EvolveConfig, EvolveOutcome, Fitness, GenerationStats, Measurement,
};
use hopswarm_scenario::Scenario;
use hopswarm_terrain_io::TerrainSource;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// The coverage scenario the search evaluates on when none is given (paper Sec. 6).
pub const BUILTIN_SCENARIO: &str = include_str!("../../scenarios/coverage.toml");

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

/// Write the search's files into `dir`; the best design's scenario text.
pub fn write_outputs(dir: &Path, base: &Scenario, cfg: &EvolveConfig, out: &EvolveOutcome) -> anyhow::Result<String> {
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
    let mut s = best.design.apply(&s, "best.toml")?;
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

/// A markdown table of designs scored on seeds: mean objectives and raw measurements.
pub fn comparison_table(names: &[String], designs: &[Design], scores: &[Vec<(Measurement, Fitness)>]) -> String {
    let mut t = String::from(
        "| design | N | D | C_cov | C_com | A_n | D_n | T_n | E_n | eq (18) | coverage | mean degree | settle steps | energy (J) | live |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for ((name, d), per_seed) in names.iter().zip(designs).zip(scores) {
        let n = per_seed.len() as f64;
        let fits: Vec<Fitness> = per_seed.iter().map(|(_, f)| *f).collect();
        let f = Fitness::mean(&fits);
        let mean = |g: fn(&Measurement) -> f64| per_seed.iter().map(|(m, _)| g(m)).sum::<f64>() / n;
        let _ = writeln!(
            t,
            "| {name} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | **{:.3}** | {:.3} | {:.2} | {:.1} | {:.1} | {:.1} |",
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
    terrain: &TerrainSource,
) -> anyhow::Result<String> {
    let designs: Vec<Design> = named.iter().map(|(_, d)| *d).collect();
    let factory = |s: &Scenario| terrain.world(s, "the evolution's base scenario");
    let scores = score(base, human, &designs, seeds, cfg, &factory)?;
    let names: Vec<String> = named.iter().map(|(n, _)| n.clone()).collect();
    Ok(comparison_table(&names, &designs, &scores))
}

/// Run the search with a progress bar on stderr.
pub fn run(
    base: &Scenario,
    human: &Design,
    cfg: &EvolveConfig,
    terrain: &TerrainSource,
    bar: Option<&std::sync::Mutex<hopswarm_ros::console::Progress>>,
) -> anyhow::Result<EvolveOutcome> {
    let factory = |s: &Scenario| terrain.world(s, "the evolution's base scenario");
    let done = std::sync::atomic::AtomicU64::new(0);
    let tick = || {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        // evaluations run on every worker thread: whoever gets the bar moves it
        if let Some(Ok(mut b)) = bar.map(|b| b.try_lock()) {
            b.set(n, "");
        }
    };
    Ok(evolve(base, human, cfg, &factory, &tick)?)
}
