//! `hopswarm sim FILE`: run a scenario with the in-process twin and print the final metrics
//! (and the impact's and the science's outcome when the scenario has them), or with
//! `--repeat N` time it.

use crate::cli::SimArgs;
use crate::common::{load, progress, twin};
use crate::fail::Failure;
use hopswarm_scenario::Scenario;
use std::path::Path;
use std::time::Instant;

/// `hopswarm sim`: a scenario that does not load is bad input; a `--metrics-csv` that cannot be
/// written a runtime failure.
pub fn command(a: SimArgs) -> Result<(), Failure> {
    let SimArgs { file, overrides, metrics_csv, repeat } = a;
    let s = load(&file, &overrides)?;
    if repeat > 1 {
        return benchmark(&s, &file, repeat);
    }
    let mut sim = twin(&s, &file)?;
    let mut bar = progress("sim", "steps", s.steps);
    let mut csv = String::from("step,coverage,mean_degree,min_degree,components,settled,hops\n");
    let t0 = Instant::now();
    let last = sim
        .run(|_, o| {
            let m = &o.metrics;
            if metrics_csv.is_some() {
                csv.push_str(&format!(
                    "{},{},{},{},{},{},{}\n",
                    m.step, m.coverage, m.mean_degree, m.min_degree, m.components, m.landers_settled, m.hops
                ));
            }
            bar.set(m.step + 1, "");
        })
        .map_err(Failure::runtime)?;
    let dt = t0.elapsed().as_secs_f64();
    bar.finish("");
    if let Some(p) = metrics_csv {
        std::fs::write(&p, csv).map_err(|e| Failure::Runtime(anyhow::anyhow!("cannot write {}: {e}", p.display())))?;
    }
    if let Some(m) = last {
        println!(
            "{}: {} steps in {:.3} s ({:.0} steps/s); coverage {:.4} mean degree {:.2} min degree {} components {}",
            s.name,
            s.steps,
            dt,
            s.steps as f64 / dt,
            m.coverage,
            m.mean_degree,
            m.min_degree,
            m.components
        );
    }
    if let Some(imp) = sim.world().impact() {
        println!("{}", impact_line(imp));
    }
    if let Some(line) = science_line(&s, &sim) {
        println!("{line}");
    }
    Ok(())
}

/// The benchmark: with per-step ground-truth metrics (as the world node computes them) and on
/// the fast path (metrics at the end only), best of `repeat` runs.
fn benchmark(s: &Scenario, file: &Path, repeat: u32) -> Result<(), Failure> {
    let (mut full, mut fast) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..repeat {
        let mut sim = twin(s, file)?;
        let t0 = Instant::now();
        sim.run(|_, _| {}).map_err(Failure::runtime)?;
        full = full.min(t0.elapsed().as_secs_f64());
        let mut sim = twin(s, file)?;
        let t0 = Instant::now();
        sim.run_fast().map_err(Failure::runtime)?;
        fast = fast.min(t0.elapsed().as_secs_f64());
    }
    let n = s.steps as f64;
    println!(
        "{}: {} landers, {} steps, {repeat} runs: best {:.0} steps/s with per-step metrics, {:.0} steps/s fast path",
        s.name,
        s.landers,
        s.steps,
        n / full,
        n / fast
    );
    Ok(())
}

/// One line on the impact: crater, ejecta by outcome, landers lost, lofted and damaged.
fn impact_line(imp: &hopswarm_world::Impact) -> String {
    let t = imp.tally();
    let (hit, lofted, escaped) = imp.fate_lists();
    let (camera, radio) = imp.damage_lists();
    format!(
        "impact at step {}: crater {:.2} m across, {:.2} m deep ({} regime, g {:.3e} m/s^2); momentum enhancement \
         beta {:.3} ({:.3} counting the ejecta above the {:.3} m/s escape speed); lofting radius {:.1} m, \
         safe radius {:.1} m; ejecta leave from the impact to {:.0} s (the crater reaches its radius at {:.0} s); \
         tracers {} pending, {} in flight, {} landed, {} escaped ({:.4e} kg launched); \
         landers lost {:?} (crater or destroyed), escaped {:?}, lofted {:?}; camera obscured {:?}, radio damaged \
         {:?}; most ejecta on a lander {:.3e} kg/m^2, {:.3e} N s/m^2",
        imp.step,
        2.0 * imp.crater.radius_m,
        imp.depth_m,
        imp.crater.regime.name(),
        imp.gravity_m_s2,
        imp.momentum.beta,
        imp.escaping.beta,
        imp.escape_speed_m_s,
        imp.lofting_radius_m,
        imp.safe_radius_m,
        imp.ejection_end_s,
        imp.formation_time_s,
        t.pending.count,
        t.in_flight.count,
        t.landed.count,
        t.escaped.count,
        t.total_mass_kg(),
        hit,
        escaped,
        lofted,
        camera,
        radio,
        imp.fates.iter().map(|f| f.deposit.fluence_kg_m2).fold(0.0, f64::max),
        imp.fates.iter().map(|f| f.deposit.momentum_n_s_m2).fold(0.0, f64::max),
    )
}

/// One line on the science (when the scenario has it): records made and delivered to the
/// mothership, and its phase.
fn science_line(s: &Scenario, sim: &hopswarm_sim::Sim) -> Option<String> {
    let d = &sim.world().science()?.delivered;
    let made: u32 = (0..s.landers)
        .map(|id| match sim.onboard(id) {
            hopswarm_onboard::Onboard::Rigid(l) => l.payload.made,
            hopswarm_onboard::Onboard::Planar(_) => 0,
        })
        .sum();
    Some(format!(
        "science: {made} records made; delivered to the mothership {} ({} camera, {} seismic, {} relayed), \
         {} bytes, {} ejecta detections, from {} landers, camera sectors {:?}; mothership phase {}",
        d.records,
        d.camera_records,
        d.seismic_records,
        d.relayed,
        d.bytes,
        d.detections,
        d.origins.iter().filter(|o| **o).count(),
        d.sectors(),
        sim.mothership().phase().as_str()
    ))
}
