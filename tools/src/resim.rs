//! `hopswarm resim RUN.mcap`: re-run the recorded scenario in-process from the recording's
//! metadata and compare with the recording bit for bit, reporting the first step, lander and
//! field that differ.
//!
//! Compared per step: every lander's position on `/tf` (x, y), and the world's ground-truth
//! `/swarm/metrics` (every field). Landers the world counted unresponsive are replayed as
//! silent at each step the recording shows them missing (their software still ran on the
//! tick), and a lander counted lost that answers again is replayed as rejoining (with fresh
//! onboard software) at that step.

use hopswarm_msgs::lander_msgs::{LanderAction, SwarmMetrics};
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_sim::Sim;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The first difference found.
#[derive(Debug, PartialEq)]
pub struct Mismatch {
    pub step: u64,
    pub what: String,
    pub recorded: String,
    pub resimulated: String,
}

/// Outcome of a re-simulation.
pub struct Report {
    pub steps: u64,
    pub landers: usize,
    pub mismatch: Option<Mismatch>,
}

pub fn run(path: &Path) -> anyhow::Result<Report> {
    let rec = crate::info::Recording::open(path)?;
    let scenario = rec.scenario()?;
    let n = usize::from(scenario.landers);

    // The recorded per-step data, in file order.
    let mut tf: Vec<TFMessage> = Vec::new();
    let mut metrics: Vec<SwarmMetrics> = Vec::new();
    let mut answered: BTreeMap<u64, BTreeSet<u16>> = BTreeMap::new();
    // a cut recording: compare what is there
    rec.for_each(|topic, data| {
        if topic == "/tf" {
            tf.push(hopswarm_msgs::decode(data)?);
        } else if topic == "/swarm/metrics" {
            metrics.push(hopswarm_msgs::decode(data)?);
        } else if topic.starts_with("/lander_") && topic.ends_with("/action") {
            let a: LanderAction = hopswarm_msgs::decode(data)?;
            answered.entry(a.step).or_default().insert(a.lander_id);
        }
        Ok(())
    })?;
    let mut sim = Sim::with_world(hopswarm_terrain_io::load_world(&scenario, path)?);
    let steps = tf.len().min(metrics.len()) as u64;
    for k in 0..steps {
        // replay the recorded silences: a lander expected but absent from the step's answers
        // (its process ran on the tick, or was gone: the same to the world)
        let heard = answered.get(&k).cloned().unwrap_or_default();
        // and the rejoins: a lander counted lost that answers again was taken back for this step
        for &id in &heard {
            if sim.world().standing().get(usize::from(id)).is_some_and(|s| *s != hopswarm_world::Standing::Active) {
                sim.rejoin(id)
                    .map_err(|why| anyhow::anyhow!("step {k}: lander {id} answers, but cannot rejoin: {why}"))?;
            }
        }
        for id in sim.world().expected_landers() {
            if !heard.contains(&id) {
                sim.drop_answer(id);
            }
        }
        let out = sim.step();
        let rec_tf = &tf[k as usize];
        for (i, b) in sim.world().bodies().iter().enumerate() {
            let Some(t) = rec_tf.transforms.get(i) else {
                return Ok(report(steps, n, k, format!("lander {i}: /tf entry"), "missing".into(), "present".into()));
            };
            let rec = [t.transform.translation.x, t.transform.translation.y];
            for (axis, (r, s)) in ["x", "y"].iter().zip(rec.iter().zip(b.position_m.iter())) {
                if r.to_bits() != s.to_bits() {
                    return Ok(report(
                        steps,
                        n,
                        k,
                        format!("lander {i}: position.{axis}"),
                        format!("{r:?}"),
                        format!("{s:?}"),
                    ));
                }
            }
        }
        let want = out.metrics;
        let got = &metrics[k as usize];
        for (name, r, s) in [
            ("coverage", got.coverage, want.coverage),
            ("mean_degree", got.mean_degree, want.mean_degree),
            ("eq13_area_m2", got.eq13_area_m2, want.eq13_area_m2),
            ("cumulative_displacement_m", got.cumulative_displacement_m, want.cumulative_displacement_m),
            ("cumulative_energy_j", got.cumulative_energy_j, want.cumulative_energy_j),
        ] {
            if r.to_bits() != s.to_bits() {
                return Ok(report(steps, n, k, format!("/swarm/metrics.{name}"), format!("{r:?}"), format!("{s:?}")));
            }
        }
        for (name, r, s) in [
            ("min_degree", u64::from(got.min_degree), u64::from(want.min_degree)),
            ("components", u64::from(got.components), u64::from(want.components)),
            ("landers_live", u64::from(got.landers_live), u64::from(want.landers_live)),
            ("landers_settled", u64::from(got.landers_settled), u64::from(want.landers_settled)),
            ("hops", got.hops, want.hops),
        ] {
            if r != s {
                return Ok(report(steps, n, k, format!("/swarm/metrics.{name}"), r.to_string(), s.to_string()));
            }
        }
    }
    Ok(Report { steps, landers: n, mismatch: None })
}

fn report(steps: u64, landers: usize, step: u64, what: String, recorded: String, resimulated: String) -> Report {
    Report { steps, landers, mismatch: Some(Mismatch { step, what, recorded, resimulated }) }
}
