//! What a follower answers, as plain data: the lander's and the mothership's side of the
//! lockstep over wire messages, with no I/O. `hopswarm_ros::follower::follow` reads the ticks,
//! feeds the `Follower` state machine and these roles, says the lines they return and publishes
//! their answers.

use crate::convert;
use hopswarm_lockstep::{Follower, Idle};
use hopswarm_mission::Mothership;
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick, MothershipAction, MothershipTick};
use hopswarm_msgs::RosMessage;
use std::sync::Arc;

use hopswarm_onboard::{BodyModel, Onboard};
use hopswarm_proto::{LanderId, JOIN_STEP};
use hopswarm_scenario::Scenario;

/// What a role does with a tick it is to answer.
#[derive(Debug, PartialEq)]
pub enum Reply<A> {
    /// Publish this answer.
    Answer(A),
    /// Stop answering: this follower is done (a scenario fault killed it).
    Stop,
    /// Stop at once, with no goodbye (the crash test hook).
    Crash,
}

/// A follower's side of the lockstep. Each method may push lines to say on `say`.
pub trait Role {
    /// The tick on the wire.
    type Wire: RosMessage;
    /// The tick as the role reads it.
    type Tick;
    /// The answer on the wire.
    type Action: RosMessage;

    /// Who this is in what the follower says (`lander 3`, `mothership`).
    fn who(&self) -> &str;
    /// The tick read from the wire, or why it is refused (malformed, addressed to another).
    fn read(&self, wire: &Self::Wire) -> Result<Self::Tick, String>;
    /// The tick's step, and whether the world says the run is over.
    fn step(tick: &Self::Tick) -> (u64, bool);
    /// The request to join (or rejoin) the run.
    fn join(&self) -> Self::Action;
    /// A poll passed without a tick (before the request it may bring goes out).
    fn idle(&mut self, _idle: &Idle, _follower: &Follower, _say: &mut Vec<String>) {}
    /// The tick is to be answered: `first` tick of this process, or taken back by the world
    /// after the step `restart_after`.
    fn ticked(&mut self, _tick: &Self::Tick, _first: bool, _restart_after: Option<u64>, _say: &mut Vec<String>) {}
    /// The world says the run is over.
    fn over(&mut self, _tick: &Self::Tick, _say: &mut Vec<String>) {}
    /// What to do with a tick to answer.
    fn answer(&mut self, tick: &Self::Tick, say: &mut Vec<String>) -> Reply<Self::Action>;
}

/// A lander's test hooks (`lander_node`'s hidden flags), the same for every lander of a process.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hooks {
    /// From this step on, answer with a non-finite force (a broken lander).
    pub nan_from_step: Option<u64>,
    /// Crash at the tick of this step.
    pub crash_at_step: Option<u64>,
    /// The process was started to rejoin a run in progress.
    pub rejoin: bool,
}

/// One lander's side of the lockstep: the onboard software on each tick.
pub struct LanderRole<'a> {
    id: LanderId,
    who: String,
    onboard: Onboard,
    killed: Vec<LanderId>,
    scenario: &'a Scenario,
    /// The onboard model of the body (rigid-body runs), kept for a restart.
    body: Option<Arc<BodyModel>>,
    hooks: Hooks,
}

impl<'a> LanderRole<'a> {
    pub fn new(id: LanderId, scenario: &'a Scenario, body: Option<Arc<BodyModel>>, hooks: Hooks) -> LanderRole<'a> {
        LanderRole {
            id,
            who: format!("lander {id}"),
            onboard: Onboard::new(id, scenario, body.as_ref()),
            killed: hopswarm_scenario::faults::killed_landers(scenario),
            scenario,
            body,
            hooks,
        }
    }
}

impl Role for LanderRole<'_> {
    type Wire = LanderTick;
    type Tick = hopswarm_proto::LanderTick;
    type Action = LanderAction;

    fn who(&self) -> &str {
        &self.who
    }

    fn read(&self, wire: &LanderTick) -> Result<Self::Tick, String> {
        match convert::tick_from_wire(wire) {
            Ok(t) if t.lander_id == self.id => Ok(t),
            Ok(t) => Err(format!("tick addressed to lander {} rejected", t.lander_id)),
            Err(e) => Err(format!("malformed tick rejected: {e}")),
        }
    }

    fn step(tick: &Self::Tick) -> (u64, bool) {
        (tick.step, tick.shutdown)
    }

    fn join(&self) -> LanderAction {
        LanderAction { step: JOIN_STEP, lander_id: self.id, ..LanderAction::default() }
    }

    fn idle(&mut self, idle: &Idle, follower: &Follower, say: &mut Vec<String>) {
        match idle {
            Idle::Wait | Idle::AskToJoin
                if self.hooks.rejoin
                    && follower.last_step().is_none()
                    && follower.first_wait_so_far() == Follower::POLL =>
            {
                say.push(format!("{}: asking the world to rejoin the run", self.who));
            }
            Idle::AskToRejoin { first: true, silent, last_step } => say.push(format!(
                "{}: no tick for {:.1} s after step {last_step}; asking the world to rejoin",
                self.who,
                silent.as_secs_f64(),
            )),
            _ => {}
        }
    }

    fn ticked(&mut self, tick: &Self::Tick, first: bool, restart_after: Option<u64>, say: &mut Vec<String>) {
        if first && self.hooks.rejoin {
            say.push(format!("{}: rejoined, ticked again from step {}", self.who, tick.step));
        }
        // The world counted this lander lost and took it back: it starts afresh from what the
        // tick says, as a restarted process does (and as the twin and `hopswarm resim` replay a
        // rejoin).
        if let Some(last) = restart_after {
            say.push(format!(
                "{}: rejoined at step {} (last tick {last}); onboard software restarted",
                self.who, tick.step
            ));
            self.onboard = Onboard::new(self.id, self.scenario, self.body.as_ref());
        }
    }

    fn answer(&mut self, tick: &Self::Tick, say: &mut Vec<String>) -> Reply<LanderAction> {
        if self.hooks.crash_at_step.is_some_and(|s| tick.step >= s) {
            return Reply::Crash;
        }
        if hopswarm_scenario::faults::is_killed(self.scenario, &self.killed, self.id, tick.step) {
            say.push(format!("{}: failing at step {} as the scenario's [faults] say; stopping", self.who, tick.step));
            return Reply::Stop;
        }
        let mut action = self.onboard.step(tick);
        if self.hooks.nan_from_step.is_some_and(|s| tick.step >= s) {
            action.force_n = [f64::NAN, f64::INFINITY];
        }
        Reply::Answer(convert::action_to_wire(&action, tick.time_ns))
    }
}

/// The mothership's side of the lockstep: the mission core on each tick.
pub struct MothershipRole {
    ms: Mothership,
    /// the landers said lost (to say each loss and return once)
    known_lost: Vec<LanderId>,
}

impl MothershipRole {
    /// The mothership of `scenario`, as the in-process twin builds it.
    pub fn new(scenario: &Scenario) -> MothershipRole {
        MothershipRole { ms: hopswarm_sim::mothership_of(scenario), known_lost: Vec::new() }
    }
}

impl Role for MothershipRole {
    type Wire = MothershipTick;
    type Tick = hopswarm_proto::MothershipTick;
    type Action = MothershipAction;

    fn who(&self) -> &str {
        "mothership"
    }

    fn read(&self, wire: &MothershipTick) -> Result<Self::Tick, String> {
        convert::ms_tick_from_wire(wire).map_err(|e| format!("malformed tick rejected: {e}"))
    }

    fn step(tick: &Self::Tick) -> (u64, bool) {
        (tick.step, tick.shutdown)
    }

    fn join(&self) -> MothershipAction {
        MothershipAction { step: JOIN_STEP, ..MothershipAction::default() }
    }

    fn over(&mut self, tick: &Self::Tick, say: &mut Vec<String>) {
        let ms = &self.ms;
        say.push(format!(
            "run over at step {}: {} reports received from {} landers, {} lost",
            tick.step,
            ms.reports_received(),
            ms.latest_reports().len(),
            tick.lost_landers.len()
        ));
        let r = ms.received();
        if r.records > 0 || tick.impact.is_some() {
            say.push(format!(
                "science received: {} records ({} camera, {} seismic), {} bytes, {} ejecta detections, from {} \
                 landers in sectors {:?}",
                r.records,
                r.camera_records,
                r.seismic_records,
                r.bytes,
                r.detections,
                r.origins.len(),
                r.sectors
            ));
        }
    }

    fn answer(&mut self, tick: &Self::Tick, say: &mut Vec<String>) -> Reply<MothershipAction> {
        let action = self.ms.step(tick);
        for id in self.ms.lost() {
            if !self.known_lost.contains(id) {
                say.push(format!("lander {id} reported lost by the world at step {}", tick.step));
                self.known_lost.push(*id);
            }
        }
        let ms = &self.ms;
        self.known_lost.retain(|id| {
            let back = !ms.lost().contains(id);
            if back {
                say.push(format!("lander {id} is back (rejoined) at step {}", tick.step));
            }
            !back
        });
        if let Some(m) = &action.issue {
            say.push(format!("{} phase: issuing mission {:?} at step {}", ms.phase().as_str(), m.goal, tick.step));
        }
        Reply::Answer(convert::ms_action_to_wire(&action, tick.time_ns))
    }
}
