//! `hopswarm resim RUN.mcap`: re-run the recorded scenario in-process from the recording's
//! metadata, regenerate every message the world recorded, and compare them with the recording
//! byte for byte and in order, reporting the first topic, step, lander and field that differ.
//!
//! The twin (`core/sim`) runs the same lockstep rules and the same world as the world node, and
//! [`hopswarm_views::outbox`] builds the same messages the world node writes: the static scene,
//! then for each step `/clock` and the ticks, the answers taken, and the telemetry (`/tf`,
//! odometry, IMU, status, metrics, markers, the impact's topics, `/diagnostics`).
//!
//! What the network did is taken from the recording, not simulated: a lander expected but absent
//! from a step's answers is replayed as silent at that step (its software still ran on the
//! tick); a lander counted lost that the world ticks again is replayed as rejoining (with fresh
//! onboard software) from that step; a step without the mothership's answer is replayed without it; and
//! the counts of refused messages (non-finite, impostor, duplicate, ...) in each `/diagnostics`
//! are the recorded ones. A state set by `SetEntityState` (`/world/set_entity_state`) is set
//! again at the recorded time, before that step's ticks. Everything else is re-computed and
//! must match.

use crate::cli::ResimArgs;
use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use hopswarm_msgs::diagnostic_msgs::DiagnosticArray;
use hopswarm_msgs::lander_msgs::{EntityStateSet, LanderAction, LanderTick, MothershipAction};
use hopswarm_proto::LanderId;
use hopswarm_sim::Sim;
use hopswarm_views::outbox::{self, Layout, Msg, Stamped, Telemetry};
use hopswarm_views::{convert, world as views};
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
    /// Recorded messages compared (all of them when there is no mismatch).
    pub messages: u64,
    pub mismatch: Option<Mismatch>,
}

/// One recorded message.
struct Recorded {
    topic: String,
    log_time: u64,
    data: Vec<u8>,
}

/// What the network did, as the recording shows it.
#[derive(Default)]
struct Network {
    /// the landers whose answer each step took
    answered: BTreeMap<u64, BTreeSet<LanderId>>,
    /// the landers each step ticked
    ticked: BTreeMap<u64, BTreeSet<LanderId>>,
    /// the steps the mothership's answer was taken
    ms_answered: BTreeSet<u64>,
    /// each recorded `/diagnostics`, in order
    diagnostics: Vec<DiagnosticArray>,
    /// the `SetEntityState` calls the world applied, by the sim time they took effect, in order
    sets: BTreeMap<u64, Vec<EntityStateSet>>,
}

fn read(path: &Path) -> anyhow::Result<(hopswarm_scenario::Scenario, Vec<Recorded>, Network, Layout)> {
    let rec = crate::info::Recording::open(path)?;
    let scenario = rec.scenario()?;
    let layout = rec.layout();
    let mut all = Vec::new();
    let mut net = Network::default();
    // a cut recording: compare what is there
    rec.for_each_full(|m| {
        let topic = m.channel.topic.as_str();
        if topic.starts_with("/lander_") && topic.ends_with("/action") {
            let a: LanderAction = hopswarm_msgs::decode(&m.data)?;
            net.answered.entry(a.step).or_default().insert(a.lander_id);
        } else if topic.starts_with("/lander_") && topic.ends_with("/tick") {
            let t: LanderTick = hopswarm_msgs::decode(&m.data)?;
            net.ticked.entry(t.step).or_default().insert(t.lander_id);
        } else if topic == hopswarm_views::names::MOTHERSHIP_ACTION {
            net.ms_answered.insert(hopswarm_msgs::decode::<MothershipAction>(&m.data)?.step);
        } else if topic == hopswarm_views::names::DIAGNOSTICS {
            net.diagnostics.push(hopswarm_msgs::decode(&m.data)?);
        } else if topic == hopswarm_views::names::SET_ENTITY_STATE {
            net.sets.entry(m.log_time).or_default().push(hopswarm_msgs::decode(&m.data)?);
        }
        all.push(Recorded { topic: topic.to_string(), log_time: m.log_time, data: m.data.to_vec() });
        Ok(())
    })?;
    Ok((scenario, all, net, layout))
}

/// `hopswarm resim`: the whole run, or with `--lander` one lander's planner
/// ([`crate::resim_lander`]); a recording that cannot be re-run is bad input, and one that
/// differs from its re-run is [`Failure::Differs`].
pub fn command(a: ResimArgs) -> Result<(), Failure> {
    if let Some(k) = a.lander {
        return crate::resim_lander::command(&a.file, k, a.with.as_deref());
    }
    let file = a.file.display();
    let r = run(&a.file).or_input()?;
    match r.mismatch {
        None => out(&format!(
            "{file}: {} steps of {} landers re-simulated in-process: all {} recorded messages identical, bit for \
             bit\n",
            r.steps, r.landers, r.messages
        )),
        Some(m) => Err(Failure::Differs(format!(
            "{file}: differs at step {}, {}: recorded {}, re-simulated {}",
            m.step, m.what, m.recorded, m.resimulated
        ))),
    }
}

pub fn run(path: &Path) -> anyhow::Result<Report> {
    let (scenario, recorded, net, layout) = read(path)?;
    let landers = usize::from(scenario.landers);
    let mesh = hopswarm_terrain_io::load_mesh(&scenario, path)?;
    let mut world = hopswarm_terrain_io::load_world(&scenario, path)?;
    world.set_epoch_ns(layout.epoch_ns); // sim time as the recording's format has it
    let mut sim = Sim::with_world(world);
    let mut cmp = Compare { recorded: &recorded, next: 0, step: 0 };
    let mesh = mesh.map(|m| views::asteroid_mesh(m.vertices(), m.faces(), sim.world().time_ns()));
    let mesh = mesh.or_else(|| sim.world().rigid().map(|_| views::flat_plate(sim.world(), sim.world().time_ns())));
    let mut steps = 0;
    let mismatch = 'run: {
        if let Some(m) = cmp.all(outbox::scene(sim.world(), mesh, layout)) {
            break 'run Some(m);
        }
        // rejoins before the first step (none in a recording of a whole run)
        if let Err(m) = rejoin(&mut sim, &net, 0) {
            break 'run Some(m);
        }
        let mut telemetry = Telemetry::new(layout);
        let mut diagnostics = net.diagnostics.iter();
        while !sim.is_done() && !cmp.exhausted() {
            let k = sim.world().step();
            cmp.step = k;
            // what the services set between the last step and this one, as the world did
            match set_states(&mut sim, &net, k) {
                Ok(sets) => {
                    if let Some(m) = cmp.all(sets) {
                        break 'run Some(m);
                    }
                }
                Err(m) => break 'run Some(m),
            }
            if cmp.exhausted() {
                break 'run None; // the recording ended there (a quit right after a teleport)
            }
            let expected = sim.world().expected_landers();
            if let Some(m) = cmp.all(outbox::ticks(sim.world(), &expected, layout)) {
                break 'run Some(m);
            }
            let heard = net.answered.get(&k).cloned().unwrap_or_default();
            for &id in expected.iter().filter(|id| !heard.contains(id)) {
                sim.drop_answer(id);
            }
            if !net.ms_answered.contains(&k) {
                sim.drop_mothership_answer();
            }
            let t = sim.world().time_ns();
            let out = sim.step()?;
            let taken = taken_wire(&sim, t);
            if let Some(m) = cmp.all(outbox::answers(t, taken.0.iter().map(|(id, a)| (*id, a)), taken.1.as_ref())) {
                break 'run Some(m);
            }
            // the world takes a rejoin at the end of the step before the lander's next tick
            if let Err(m) = rejoin(&mut sim, &net, k + 1) {
                break 'run Some(m);
            }
            let mut counters = sim.counters().clone();
            if outbox::diagnostics_due(sim.world(), k) {
                // the refusals the network caused, as the world counted them
                if let Some(d) = diagnostics.next() {
                    network_refusals(d, &mut counters);
                }
            }
            if let Some(m) = cmp.all(telemetry.after_step(sim.world(), k, &out.metrics, &counters)) {
                break 'run Some(m);
            }
            steps = k + 1;
        }
        cmp.extra()
    };
    Ok(Report { steps, landers, messages: cmp.next as u64, mismatch })
}

/// The answers the twin's last step took, as the landers and the mothership sent them.
fn taken_wire(sim: &Sim, t: u64) -> (Vec<(LanderId, LanderAction)>, Option<MothershipAction>) {
    let (landers, ms) = sim.taken();
    let landers =
        landers.iter().enumerate().filter_map(|(i, a)| a.map(|a| (i as LanderId, convert::action_to_wire(&a, t))));
    (landers.collect(), ms.map(|m| convert::ms_action_to_wire(m, t)))
}

/// Apply the `SetEntityState` calls recorded at the start of `step` again; the messages they
/// were recorded as.
fn set_states(sim: &mut Sim, net: &Network, step: u64) -> Result<Vec<Stamped>, Mismatch> {
    let t = sim.world().time_ns();
    let mut out = Vec::new();
    for q in net.sets.get(&t).into_iter().flatten() {
        let r = hopswarm_views::sim_control::set_entity_state(sim.world_mut(), &q.clone().into());
        if r.result.result != hopswarm_msgs::simulation_interfaces::Result::RESULT_OK {
            return Err(Mismatch {
                step,
                what: format!("{}: SetEntityState", hopswarm_views::names::SET_ENTITY_STATE),
                recorded: format!("applied to {}", q.entity),
                resimulated: format!("refused: {}", r.result.error_message),
            });
        }
        out.push((t, Msg::SetEntityState(q.clone())));
    }
    Ok(out)
}

/// Take back the landers counted lost that the world ticks at `step`.
fn rejoin(sim: &mut Sim, net: &Network, step: u64) -> Result<(), Mismatch> {
    for &id in net.ticked.get(&step).into_iter().flatten() {
        if sim.world().standing().get(usize::from(id)).is_some_and(|s| *s != hopswarm_world::Standing::Active) {
            sim.rejoin(id).map_err(|why| Mismatch {
                step,
                what: format!("lander {id}: rejoin"),
                recorded: "ticked again".into(),
                resimulated: format!("cannot rejoin: {why}"),
            })?;
        }
    }
    Ok(())
}

/// Copy the counts of refused messages from a recorded `/diagnostics` into `c`.
fn network_refusals(d: &DiagnosticArray, c: &mut hopswarm_lockstep::Counters) {
    let Some(lockstep) = d.status.first() else { return };
    for kv in &lockstep.values {
        let Ok(v) = kv.value.parse::<u64>() else { continue };
        match kv.key.as_str() {
            "rejected_non_finite" => c.rejected_non_finite = v,
            "rejected_wrong_step" => c.rejected_wrong_step = v,
            "rejected_wrong_lander" => c.rejected_wrong_lander = v,
            "rejected_out_of_range" => c.rejected_out_of_range = v,
            "rejected_not_expected" => c.rejected_not_expected = v,
            "rejected_impostor" => c.rejected_impostor = v,
            "rejected_malformed" => c.rejected_malformed = v,
            "duplicate_answers" => c.duplicate_answers = v,
            _ => {}
        }
    }
}

/// The recorded messages, compared one by one in file order with the regenerated ones.
struct Compare<'a> {
    recorded: &'a [Recorded],
    next: usize,
    step: u64,
}

impl Compare<'_> {
    fn exhausted(&self) -> bool {
        self.next >= self.recorded.len()
    }

    /// Compare `msgs` with the next recorded messages; a cut recording may end among them.
    fn all(&mut self, msgs: Vec<Stamped>) -> Option<Mismatch> {
        for (t, msg) in msgs {
            let r = self.recorded.get(self.next)?;
            self.next += 1;
            if let Some(m) = self.one(r, t, &msg) {
                return Some(m);
            }
        }
        None
    }

    fn one(&self, r: &Recorded, t: u64, msg: &Msg) -> Option<Mismatch> {
        let topic = msg.topic();
        let who = msg.lander().map(|id| format!(" (lander {id})")).unwrap_or_default();
        let mismatch = |what: String, recorded: String, resimulated: String| {
            Some(Mismatch { step: self.step, what, recorded, resimulated })
        };
        if r.topic != topic {
            return mismatch(format!("message {} of the recording", self.next), r.topic.clone(), topic);
        }
        if r.log_time != t {
            return mismatch(format!("{topic}{who}: log time"), r.log_time.to_string(), t.to_string());
        }
        let bytes = msg.encode();
        if r.data == bytes {
            return None;
        }
        let field = match msg.decode_like(&r.data) {
            Err(e) => {
                return mismatch(format!("{topic}{who}: payload"), format!("unreadable ({e})"), "readable".into())
            }
            Ok(rec) => first_difference(&rec.to_json(), &msg.to_json(), String::new()),
        };
        match field {
            Some((path, a, b)) => mismatch(format!("{topic}{who}: {path}"), a, b),
            None => {
                let at = r.data.iter().zip(&bytes).position(|(a, b)| a != b).unwrap_or(r.data.len().min(bytes.len()));
                mismatch(
                    format!("{topic}{who}: byte {at} of {}", bytes.len()),
                    format!("{} bytes", r.data.len()),
                    format!("{} bytes", bytes.len()),
                )
            }
        }
    }

    /// Recorded messages left after the re-simulation ended.
    fn extra(&self) -> Option<Mismatch> {
        let r = self.recorded.get(self.next)?;
        Some(Mismatch {
            step: self.step,
            what: format!("message {} of the recording", self.next + 1),
            recorded: r.topic.clone(),
            resimulated: "the run is over".into(),
        })
    }
}

/// The first field (`a.b[3].c`) where `a` and `b` differ, with both values.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, at: String) -> Option<(String, String, String)> {
    use serde_json::Value;
    let join = |key: &str| if at.is_empty() { key.to_string() } else { format!("{at}.{key}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            x.iter().find_map(|(k, va)| first_difference(va, y.get(k).unwrap_or(&Value::Null), join(k)))
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().find_map(|(i, (va, vb))| first_difference(va, vb, format!("{at}[{i}]")))
        }
        (Value::Array(x), Value::Array(y)) => {
            Some((format!("{at} (length)"), x.len().to_string(), y.len().to_string()))
        }
        _ if a == b => None,
        _ => Some((if at.is_empty() { "message".into() } else { at }, a.to_string(), b.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::first_difference;
    use serde_json::json;

    #[test]
    fn the_first_differing_field_is_named_by_its_path() {
        let a = json!({"pose": {"position": {"x": 1.0, "z": 2.0}}, "points": [1, 2, 3]});
        let b = json!({"pose": {"position": {"x": 1.0, "z": 2.5}}, "points": [1, 2, 3]});
        assert_eq!(
            first_difference(&a, &b, String::new()),
            Some(("pose.position.z".into(), "2.0".into(), "2.5".into()))
        );
        let c = json!({"pose": {"position": {"x": 1.0, "z": 2.0}}, "points": [1, 9, 3]});
        assert_eq!(first_difference(&a, &c, String::new()), Some(("points[1]".into(), "2".into(), "9".into())));
        let d = json!({"pose": {"position": {"x": 1.0, "z": 2.0}}, "points": [1]});
        assert_eq!(first_difference(&a, &d, String::new()), Some(("points (length)".into(), "3".into(), "1".into())));
        assert_eq!(first_difference(&a, &a, String::new()), None);
    }
}
