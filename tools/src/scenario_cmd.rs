//! `hopswarm scenario check | resolve | renamed`: validate a scenario, write it canonical with
//! the overrides applied (what the launcher hands to every process), or list the renamed keys.

use crate::cli::{OverrideArgs, ScenarioCmd};
use crate::common::load;
use crate::fail::Failure;

/// `hopswarm scenario`: a scenario that does not load is bad input; an output file that cannot
/// be written a runtime failure.
pub fn command(cmd: ScenarioCmd) -> Result<(), Failure> {
    match cmd {
        ScenarioCmd::Check { file } => {
            let s = load(&file, &OverrideArgs::default())?;
            println!(
                "{}: ok (`{}`, {} landers, {} steps, seed {})",
                file.display(),
                s.name,
                s.landers,
                s.steps,
                s.seed
            );
        }
        ScenarioCmd::Resolve { file, overrides, out } => {
            let mut s = load(&file, &overrides)?;
            if !s.terrain.shape_file.is_empty() {
                // the resolved copy lives elsewhere (a run folder): make the shape file absolute
                let p = hopswarm_terrain_io::shape_path(&s, &file);
                let abs = std::fs::canonicalize(&p).or_else(|_| std::path::absolute(&p)).unwrap_or(p);
                s.terrain.shape_file = abs.display().to_string();
            }
            let text = format!(
                "# Resolved from {} by `hopswarm scenario resolve`: every key spelled out.\n{}",
                file.display(),
                s.to_toml()
            );
            match out {
                Some(p) => std::fs::write(&p, text)
                    .map_err(|e| Failure::Runtime(anyhow::anyhow!("cannot write {}: {e}", p.display())))?,
                None => print!("{text}"),
            }
        }
        ScenarioCmd::Renamed => {
            let lines: String =
                hopswarm_scenario::RENAMED_KEYS.iter().map(|(old, new)| format!("{old} {new}\n")).collect();
            crate::common::out(&lines)?;
        }
    }
    Ok(())
}
