//! `hopswarm scenario check | resolve | hosting | renamed`: validate a scenario, write it
//! canonical with the overrides applied (what the launcher hands to every process), list the
//! lander processes a host starts, or list the renamed keys.

use crate::cli::{OverrideArgs, ScenarioCmd};
use crate::common::load;
use crate::fail::Failure;
use hopswarm_ros::names;
use hopswarm_ros::security::Enclave;
use std::path::Path;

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
            // the resolved copy lives elsewhere (a run folder): its shape file absolute
            let s = hopswarm_terrain_io::with_absolute_shape(load(&file, &overrides)?, &file);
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
        ScenarioCmd::Hosting { file, role, ids, per_process, secure } => {
            hosting(&file, &role, ids.as_deref(), per_process, secure)?;
        }
        ScenarioCmd::Renamed => {
            let lines: String =
                hopswarm_scenario::RENAMED_KEYS.iter().map(|(old, new)| format!("{old} {new}\n")).collect();
            crate::common::out(&lines)?;
        }
    }
    Ok(())
}

/// `hopswarm scenario hosting`: the rule of `hopswarm_views::names::hosting`, one line a process.
fn hosting(file: &Path, role: &str, ids: Option<&str>, per_process: Option<u16>, secure: bool) -> Result<(), Failure> {
    let s = load(file, &OverrideArgs::default())?;
    let last_id = s.landers - 1;
    let (first, last) = match (role, ids) {
        ("world" | "mothership", _) => return Ok(()),
        ("all" | "landers", None) => (0, last_id),
        ("all" | "landers", Some(spec)) => {
            let ids = names::parse_ids(spec, s.landers).map_err(Failure::input)?;
            let (a, b) = (ids[0], ids[ids.len() - 1]);
            if usize::from(b - a) + 1 != ids.len() {
                return Err(Failure::input(format!("--ids {spec}: the landers of one host are one range A-B")));
            }
            (a, b)
        }
        (other, _) => {
            return Err(Failure::input(format!("--role {other}: allowed: all, world, mothership, landers")));
        }
    };
    if per_process == Some(0) {
        return Err(Failure::input("--per-process 0 is out of range (allowed: >= 1)"));
    }
    let procs = names::hosting(s.landers, first, last, per_process, secure);
    if procs.len() > names::LANDER_PROCESSES_WARN {
        tracing::warn!(
            "{} lander processes plus world and mothership is more DDS participants than one host allows per \
             domain (about {}); expect 'Could not find free ParticipantId' (use --per-process)",
            procs.len(),
            names::PARTICIPANTS_PER_HOST
        );
    }
    let lines: String = procs.iter().map(|&(a, b)| format!("{} {a} {b}\n", Enclave::Landers(a..=b).name())).collect();
    crate::common::out(&lines)
}
