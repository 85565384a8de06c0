//! `hopswarm resim RUN.mcap --lander K [--with OTHER.toml]`: re-run only lander K's planner on
//! the ticks the recording holds for it and compare with the actions it recorded, bit for bit
//! (force, beacon, report). With `--with`, the planner takes its parameters from another
//! scenario file (a what-if) and the differences are summarised instead.

use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use anyhow::Context as _;
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_proto::lander_namespace;
use hopswarm_ros::convert;
use std::collections::BTreeMap;
use std::path::Path;

/// The comparison of one lander's recorded and re-run actions.
pub struct LanderReport {
    pub ticks: u64,
    /// First step whose action differs, with the field and both values.
    pub first_difference: Option<(u64, String, String, String)>,
    pub steps_differing: u64,
    pub max_force_change_n: f64,
}

/// `hopswarm resim --lander K [--with OTHER.toml]`: without `--with`, an action that differs
/// is [`Failure::Differs`]; a recording that cannot be re-run is bad input.
pub fn command(file: &Path, k: u16, with: Option<&Path>) -> Result<(), Failure> {
    let r = run(file, k, with).or_input()?;
    let file = file.display();
    match (with, &r.first_difference) {
        (None, None) => out(&format!(
            "{file}: lander {k}: {} recorded actions re-computed from its ticks: identical, bit for bit\n",
            r.ticks
        )),
        (None, Some((step, field, rec, mine))) => Err(Failure::Differs(format!(
            "{file}: lander {k} differs at step {step}, {field}: recorded {rec}, re-computed {mine}"
        ))),
        (Some(w), first) => out(&format!(
            "{file}: lander {k} with the planner of {}: {} of {} actions differ; largest force change {:.6} N{}\n",
            w.display(),
            r.steps_differing,
            r.ticks,
            r.max_force_change_n,
            first.as_ref().map(|(s, f, _, _)| format!("; first at step {s} ({f})")).unwrap_or_default()
        )),
    }
}

pub fn run(path: &Path, lander: u16, with: Option<&Path>) -> anyhow::Result<LanderReport> {
    let rec = crate::info::Recording::open(path)?;
    let recorded = rec.scenario_with_lander(lander)?;
    let scenario = match with {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?;
            hopswarm_scenario::Scenario::from_toml(&text, &p.display().to_string())?
        }
        None => recorded,
    };
    let ns = lander_namespace(lander);
    let (tick_topic, action_topic) = (format!("/{ns}/tick"), format!("/{ns}/action"));
    let mut ticks = Vec::new();
    let mut actions: BTreeMap<u64, LanderAction> = BTreeMap::new();
    rec.for_each(|topic, data| {
        if topic == tick_topic {
            ticks.push(hopswarm_msgs::decode::<LanderTick>(data)?);
        } else if topic == action_topic {
            let a: LanderAction = hopswarm_msgs::decode(data)?;
            actions.insert(a.step, a);
        }
        Ok(())
    })?;
    let body = hopswarm_terrain_io::load_body_model(&scenario, path)?;
    let mut brain = hopswarm_onboard::Onboard::new(lander, &scenario, body.as_ref());
    let mut report = LanderReport { ticks: 0, first_difference: None, steps_differing: 0, max_force_change_n: 0.0 };
    for t in &ticks {
        let tick = convert::tick_from_wire(t).map_err(|e| anyhow::anyhow!("recorded tick {}: {e}", t.step))?;
        let Some(rec) = actions.get(&tick.step) else { continue }; // the lander did not answer
        report.ticks += 1;
        let mine = convert::action_to_wire(&brain.step(&tick), tick.time_ns);
        let fields: [(&str, f64, f64); 6] = [
            ("force.x", rec.force.x, mine.force.x),
            ("force.y", rec.force.y, mine.force.y),
            ("beacon.position.x", rec.beacon.position.x, mine.beacon.position.x),
            ("beacon.position.y", rec.beacon.position.y, mine.beacon.position.y),
            ("beacon.degree", f64::from(rec.beacon.degree), f64::from(mine.beacon.degree)),
            ("report.settled", f64::from(u8::from(rec.report.settled)), f64::from(u8::from(mine.report.settled))),
        ];
        let differing: Vec<_> = fields.iter().filter(|(_, r, m)| r.to_bits() != m.to_bits()).collect();
        if let Some((name, r, m)) = differing.first() {
            report.steps_differing += 1;
            if report.first_difference.is_none() {
                report.first_difference = Some((tick.step, name.to_string(), format!("{r:?}"), format!("{m:?}")));
            }
        }
        let df = ((rec.force.x - mine.force.x).powi(2) + (rec.force.y - mine.force.y).powi(2)).sqrt();
        report.max_force_change_n = report.max_force_change_n.max(df);
    }
    if report.ticks == 0 {
        anyhow::bail!("{}: no recorded ticks answered by lander {lander}", path.display());
    }
    Ok(report)
}
