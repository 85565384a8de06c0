//! Helpers of several subcommands: stdout, scenarios and their twin, the design search's base,
//! progress and worker threads.

use crate::cli::{EnergyArg, OverrideArgs, SearchArgs};
use crate::fail::{Failure, OrInput as _};
use hopswarm_scenario::Scenario;
use std::path::{Path, PathBuf};

/// Write results to stdout; a closed pipe (`| head`) is [`Failure::Quiet`], any other write
/// error a runtime failure.
pub fn out(text: &str) -> Result<(), Failure> {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()).map_err(|e| {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Failure::Quiet
        } else {
            Failure::Runtime(anyhow::anyhow!("cannot write to stdout: {e}"))
        }
    })
}

/// The scenario at `path` with overrides `o`, checked as the launcher checks it (its layout
/// generates; a rigid-body scenario's shape file is a valid closed mesh); any fault is bad input.
pub fn load(path: &Path, o: &OverrideArgs) -> Result<Scenario, Failure> {
    let file = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| Failure::input(format!("{file}: cannot read scenario: {e}")))?;
    let s = Scenario::from_toml(&text, &file).map_err(Failure::input)?;
    let s = s.with_overrides(&o.get(), &file).map_err(Failure::input)?;
    hopswarm_scenario::layout::Layout::generate(&s, &file).map_err(Failure::input)?;
    if s.dynamics.model == hopswarm_scenario::Model::RigidBody {
        hopswarm_terrain_io::load_mesh(&s, path).or_input()?;
    }
    Ok(s)
}

/// The in-process twin of scenario `s` read from `path`, on the same terrain (and fast-field
/// cache) as the world node.
pub fn twin(s: &Scenario, path: &Path) -> Result<hopswarm_sim::Sim, Failure> {
    Ok(hopswarm_sim::Sim::with_world(hopswarm_terrain_io::load_world(s, path).or_input()?))
}

/// The base scenario of a design search, the path it is read from (its shape file's is relative
/// to it) and its terrain (loaded once for all evaluations); a bad scenario, model or search
/// parameter is bad input.
pub fn search_base(a: &SearchArgs) -> Result<(Scenario, PathBuf, hopswarm_terrain_io::TerrainSource), Failure> {
    let (mut s, path) = match &a.scenario {
        Some(p) => (load(p, &OverrideArgs::default())?, p.clone()),
        None => (
            Scenario::from_toml(crate::evolve::BUILTIN_SCENARIO, "scenarios/coverage.toml (built in)")
                .map_err(Failure::input)?,
            PathBuf::from("scenarios/coverage.toml"),
        ),
    };
    s.dynamics.model = match a.model.as_str() {
        "planar" => hopswarm_scenario::Model::Planar,
        "rigid_body" => hopswarm_scenario::Model::RigidBody,
        other => return Err(Failure::input(format!("--model {other:?} is not a model (allowed: planar, rigid_body)"))),
    };
    if !(0.0..=1.0).contains(&a.kill_fraction) {
        return Err(Failure::input(format!(
            "--kill-fraction {} is out of range (allowed: 0 <= x <= 1)",
            a.kill_fraction
        )));
    }
    if a.kill_step >= s.steps {
        return Err(Failure::input(format!(
            "--kill-step {} is out of range (allowed: 0..{}, before the last step)",
            a.kill_step, s.steps
        )));
    }
    if !(a.degree_required.is_finite() && a.degree_required > 0.0 && a.degree_required <= 127.0) {
        return Err(Failure::input(format!(
            "--degree-required {} is out of range (allowed: 0 < x <= 127)",
            a.degree_required
        )));
    }
    if hopswarm_design::ObjectiveSet::named(&a.objectives).is_none() {
        let names: Vec<&str> = hopswarm_design::ObjectiveSet::ALL.iter().map(|o| o.as_str()).collect();
        return Err(Failure::input(format!(
            "--objectives {:?} is not an objective set (allowed: {})",
            a.objectives,
            names.join(", ")
        )));
    }
    let terrain = hopswarm_terrain_io::TerrainSource::load(&s, &path).or_input()?;
    Ok((s, path, terrain))
}

/// The design search's configuration from its flags (the paper's otherwise).
pub fn search_config(a: &SearchArgs) -> hopswarm_design::EvolveConfig {
    hopswarm_design::EvolveConfig {
        kill_fraction: a.kill_fraction,
        kill_step: a.kill_step,
        degree_required: a.degree_required,
        energy: match a.energy {
            EnergyArg::Swarm => hopswarm_design::EnergyMeasure::Swarm,
            EnergyArg::PerLander => hopswarm_design::EnergyMeasure::PerLander,
        },
        objectives: hopswarm_design::ObjectiveSet::named(&a.objectives).unwrap_or_default(),
        ..hopswarm_design::EvolveConfig::paper()
    }
}

/// `A-B` (inclusive) or `a,b,c`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, String> {
    let seeds: Vec<u64> = if let Some((a, b)) = text.split_once('-') {
        let (a, b) =
            (a.trim().parse::<u64>().map_err(|e| e.to_string())?, b.trim().parse::<u64>().map_err(|e| e.to_string())?);
        if b < a || b - a >= 100_000 {
            return Err("expected A-B with A <= B and at most 100000 seeds".into());
        }
        (a..=b).collect()
    } else {
        text.split(',').map(|t| t.trim().parse::<u64>().map_err(|e| e.to_string())).collect::<Result<_, _>>()?
    };
    if seeds.is_empty() {
        return Err("no seeds".into());
    }
    Ok(seeds)
}

/// The current UTC time as YYYYmmdd-HHMMSS.
pub fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    // civil from days (Howard Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}{m:02}{d:02}-{:02}{:02}{:02}", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// Progress of a long task: a bar on a terminal, otherwise a line per tenth once it ran a second.
pub fn progress(label: &str, unit: &str, total: u64) -> hopswarm_ros::console::Progress {
    hopswarm_ros::console::Progress::new(label, unit, total, hopswarm_ros::console::Cadence::LongTenths, true)
}

/// Run `f` on a rayon pool of `threads` workers (default: the global pool, one per core);
/// `--threads 0` or a pool that cannot be built is bad input.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, Failure> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(Failure::input("--threads 0: at least one thread is needed")),
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| Failure::input(format!("--threads {n}: {e}")))?
            .install(f)),
    }
}
