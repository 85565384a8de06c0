//! The in-process twin: the same lockstep as the distributed run, in one thread.
//!
//! [`Sim`] owns a [`World`], one [`Onboard`] per id and the [`Mothership`], and performs exactly
//! the protocol the nodes perform over ROS 2, through the same [`Barrier`]: ticks for the
//! expected landers, answers admitted by the world's checks and applied in lander-id order,
//! rejoins taken after a step, mission relayed through the world. Because the cores are the same code and
//! every value crosses the wire as an exact `f64`, a distributed run whose answers all arrive in
//! time gives the same bits as this twin.

use hopswarm_lockstep::{Barrier, Rejoin};
use hopswarm_mission::Mothership;
use std::sync::Arc;

use hopswarm_onboard::{BodyModel, Onboard};
use hopswarm_proto::{LanderAction, LanderId, LanderTick, MothershipAction, MothershipTick};
use hopswarm_scenario::{Scenario, ScenarioError};
use hopswarm_world::{scenario_goal, Standing, StepOutcome, SwarmMetrics, World, WorldError};

/// The mothership of `s`: its mission, and the observation around an announced impact.
pub fn mothership_of(s: &Scenario) -> Mothership {
    let (lead, observe) = hopswarm_world::observation_steps(s);
    Mothership::new(scenario_goal(s), s.mission.issue_step).with_observation(lead, observe)
}

/// The landers' onboard model of the body of `world`'s rigid-body run (built from the world's
/// copy of the shape file), as each lander process builds it from the file.
pub fn onboard_body(world: &World) -> Option<Arc<BodyModel>> {
    if world.scenario().control.hop_aim == hopswarm_scenario::HopAim::Uniform {
        return None;
    }
    let rigid = world.rigid()?;
    BodyModel::new(world.scenario(), rigid.setup.shape.as_ref()).map(Arc::new)
}

/// The in-process twin of a run.
#[derive(Clone, Debug)]
pub struct Sim {
    world: World,
    landers: Vec<Onboard>,
    /// The landers' onboard model of the body (rigid-body runs), shared by all of them.
    body: Option<Arc<BodyModel>>,
    mothership: Mothership,
    /// `silenced[i]`: lander i no longer answers (a failed lander, for fault studies).
    silenced: Vec<bool>,
    /// `dropped[i]`: lander i's answer to the next step is computed but does not arrive.
    dropped: Vec<bool>,
    /// The mothership's answer to the next step is computed but does not arrive.
    ms_dropped: bool,
    /// The mothership's answer the last step took.
    ms_taken: Option<MothershipAction>,
    /// The landers the scenario's `[faults]` kill at `faults.kill_step`, ascending.
    killed: Vec<LanderId>,
    /// The lockstep's barrier: the step's admitted answers, by id (one writer per lander).
    barrier: Barrier<(), LanderAction>,
    /// Buffers reused by every step (no state: rewritten in full before each use).
    expected: Vec<LanderId>,
    tick: Option<LanderTick>,
    ms_tick: Option<MothershipTick>,
}

impl Sim {
    /// Build the twin of `scenario`; `file` names it in errors.
    ///
    /// A rigid-body scenario on a mesh terrain then uses the exact gravity field; to share the
    /// fast field (and its disk cache) with the world node, build the world with its terrain
    /// and use [`Sim::with_world`].
    pub fn new(scenario: &Scenario, file: &str) -> Result<Sim, ScenarioError> {
        Ok(Sim::with_world(World::new(scenario, file)?))
    }

    /// The twin around a freshly built `world` (its scenario configures landers and mothership).
    pub fn with_world(world: World) -> Sim {
        let scenario = world.scenario().clone();
        let body = onboard_body(&world);
        let landers = (0..scenario.landers).map(|id| Onboard::new(id, &scenario, body.as_ref())).collect();
        let mothership = mothership_of(&scenario);
        let killed = hopswarm_scenario::faults::killed_landers(&scenario);
        Sim {
            world,
            landers,
            body,
            mothership,
            silenced: vec![false; usize::from(scenario.landers)],
            dropped: vec![false; usize::from(scenario.landers)],
            ms_dropped: false,
            ms_taken: None,
            killed,
            barrier: Barrier::new(usize::from(scenario.landers), scenario.lockstep.lost_after_missed),
            expected: Vec::new(),
            tick: None,
            ms_tick: None,
        }
    }

    /// Lander `id`'s onboard software.
    pub fn onboard(&self, id: LanderId) -> &Onboard {
        &self.landers[usize::from(id)]
    }

    pub fn world(&self) -> &World {
        &self.world
    }
    /// The world, to change between steps what the world node's services change there (a
    /// `SetEntityState` that resim applies again).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }
    /// Ground-truth metrics of the current state.
    pub fn metrics(&mut self) -> SwarmMetrics {
        self.world.metrics()
    }
    pub fn mothership(&self) -> &Mothership {
        &self.mothership
    }
    pub fn is_done(&self) -> bool {
        self.world.is_done()
    }

    /// Stop lander `id` from answering from now on (it is then handled as unresponsive, and
    /// lost after the scenario's `lost_after_missed` steps).
    pub fn silence(&mut self, id: LanderId) {
        self.silenced[usize::from(id)] = true;
    }

    /// Lander `id`, counted lost, rejoins from the next step with fresh onboard software (a
    /// restarted process: all it knows is what the world's ticks tell it), as
    /// [`World::rejoin`].
    pub fn rejoin(&mut self, id: LanderId) -> Result<(), hopswarm_lockstep::RejoinRefused> {
        if !matches!(self.world.standing().get(usize::from(id)), Some(Standing::Lost { .. })) {
            return self.world.rejoin(id); // the world's refusal: no such lander, or it is not lost
        }
        // as the world node does: the request queued, then taken after the step
        self.barrier.join(id, (), true);
        let world = &mut self.world;
        if let Some(Rejoin::Refused { why, .. }) = self.barrier.take_rejoins(|id| world.rejoin(id)).pop() {
            return Err(why);
        }
        let i = usize::from(id);
        self.landers[i] = Onboard::new(id, self.world.scenario(), self.body.as_ref());
        self.silenced[i] = false;
        Ok(())
    }

    /// Lander `id`'s answer to the next step does not reach the world, though the lander got
    /// its tick and its software ran (a late answer, a cut link): what the world's log shows as
    /// a missed step of a live process.
    pub fn drop_answer(&mut self, id: LanderId) {
        self.dropped[usize::from(id)] = true;
    }

    /// The mothership's answer to the next step does not reach the world (its software still
    /// runs on the tick).
    pub fn drop_mothership_answer(&mut self) {
        self.ms_dropped = true;
    }

    /// Perform one lockstep step, with the step's ground-truth metrics.
    pub fn step(&mut self) -> Result<StepOutcome, WorldError> {
        self.answers();
        let outcome = self.world.advance(self.barrier.answers(), self.ms_taken.as_ref())?;
        self.barrier.end_step(outcome.unresponsive.len());
        Ok(outcome)
    }

    /// One step without computing metrics (the fast path for optimisers); returns the
    /// landers that did not answer.
    pub fn step_fast(&mut self) -> Result<Vec<LanderId>, WorldError> {
        self.answers();
        let unresponsive = self.world.advance_physics(self.barrier.answers(), self.ms_taken.as_ref())?.0;
        self.barrier.end_step(unresponsive.len());
        Ok(unresponsive)
    }

    /// The answers the last step took: the landers' by id, and the mothership's.
    pub fn taken(&self) -> (&[Option<LanderAction>], Option<&MothershipAction>) {
        (self.barrier.answers(), self.ms_taken.as_ref())
    }

    /// The lockstep's counters, as the world node's `/diagnostics` and `summary.json` report
    /// them (the twin refuses no message: its refusal counters stay zero).
    pub fn counters(&self) -> &hopswarm_lockstep::Counters {
        self.barrier.counters()
    }

    /// Run to the end on the fast path; the metrics of the final state.
    pub fn run_fast(&mut self) -> Result<SwarmMetrics, WorldError> {
        while !self.world.is_done() {
            self.step_fast()?;
        }
        Ok(self.world.metrics())
    }

    /// The step's answers through the barrier (by lander index), and the mothership's.
    fn answers(&mut self) {
        let n = self.world.lander_count();
        let k = self.world.step();
        self.world.expected_landers_into(&mut self.expected);
        self.barrier.begin_step(k, &self.expected);
        for i in 0..n {
            let id = i as LanderId;
            let dropped = std::mem::take(&mut self.dropped[i]);
            if self.world.standing()[i] != Standing::Active
                || self.silenced[i]
                || hopswarm_scenario::faults::is_killed(self.world.scenario(), &self.killed, id, k)
            {
                continue;
            }
            let tick = match &mut self.tick {
                Some(tick) => {
                    self.world.lander_tick_into(id, tick);
                    tick
                }
                None => self.tick.insert(self.world.lander_tick(id)),
            };
            let answer = self.landers[i].step(tick);
            if !dropped {
                let checked = self.world.check_action(id, &answer).map(|()| answer);
                self.barrier.answer(id, (), answer.step, answer.lander_id, checked);
            }
        }
        let ms_tick = match &mut self.ms_tick {
            Some(tick) => {
                self.world.mothership_tick_into(tick);
                tick
            }
            None => self.ms_tick.insert(self.world.mothership_tick()),
        };
        let ms_action = self.mothership.step(ms_tick);
        if std::mem::take(&mut self.ms_dropped) {
            self.ms_taken = None;
        } else {
            self.barrier.mothership_answer();
            self.ms_taken = Some(ms_action);
        }
    }

    /// Run to the end, calling `observe` after every step with the world and the outcome.
    pub fn run(&mut self, mut observe: impl FnMut(&World, &StepOutcome)) -> Result<Option<SwarmMetrics>, WorldError> {
        let mut last = None;
        while !self.world.is_done() {
            let out = self.step()?;
            observe(&self.world, &out);
            last = Some(out.metrics);
        }
        Ok(last)
    }

    /// Current positions of every lander, by id.
    pub fn positions(&self) -> Vec<[f64; 2]> {
        self.world.bodies().iter().map(|b| b.position_m).collect()
    }
}
