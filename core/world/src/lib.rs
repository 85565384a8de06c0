//! The world core: the physics authority and the radio channel of a run, with no I/O.
//!
//! One [`World`] holds every lander's body, the obstacle field, the messages in flight and the
//! metrics accumulators. The lockstep protocol around it is, for each step k:
//!
//! 1. [`World::lander_tick`] for every id in [`World::expected_landers`] and
//!    [`World::mothership_tick`]: the state at the start of step k, the beacons sent in step k-1
//!    that reached each lander, its rangefinder returns, and the latest relayed mission;
//! 2. the landers and the mothership answer; [`World::check_action`] rejects malformed answers;
//! 3. [`World::advance`] applies the answers in lander-id order (a missing answer is zero
//!    actuation), integrates eq (12) for one step, resolves contacts, routes the new beacons and
//!    reports through the channel model, and returns the step's metrics.
//!
//! Everything here is deterministic: no hash maps, no clocks, answers indexed by lander id.

pub mod collide;
mod dynamics;
mod error;
mod grid;
pub mod impact;
mod radio;
pub mod rigid;
pub mod science;

pub use dynamics::{integrate_planar, resolve_contacts, resolve_contacts_with, Body, ContactScratch, PlanarStep};
pub use error::{SetStateError, WorldError};
pub use impact::{Damage, Impact, LanderFate, LossCause, StepFates};
pub use rigid::{build_terrain, RigidSetup, RigidWorld};
pub use science::{Delivered, ScienceWorld};

use hopswarm_metrics::{components, convex_hull_area, degrees, CoverageGrid, CoverageScratch, Disc, Rect};
use hopswarm_proto::{
    action_is_finite, Actuation, Area, Beacon, LanderAction, LanderId, LanderReport, LanderTick, Mission, MissionGoal,
    MothershipAction, MothershipTick, NO_ROUTE, V2,
};
use hopswarm_scenario::layout::{Layout, ObstacleDisc};
use hopswarm_scenario::{FaultEvent, FaultKind, MissionKind, Model, Scenario, ScenarioError};

/// Why an answer was refused (the lockstep's reasons).
pub use hopswarm_lockstep::{Reject, RejoinRefused};

/// Ground-truth metrics after a step (the content of `/swarm/metrics`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwarmMetrics {
    /// The step that was just integrated.
    pub step: u64,
    pub coverage: f64,
    pub coverage_error: f64,
    pub eq13_area_m2: f64,
    pub mean_degree: f64,
    pub min_degree: u16,
    pub components: u16,
    pub landers_live: u16,
    /// Live landers whose path over the last `metrics.settle_window_steps` steps is shorter than
    /// `metrics.settle_displacement_m`.
    pub landers_settled: u16,
    pub landers_unresponsive: u16,
    pub cumulative_displacement_m: f64,
    pub cumulative_energy_j: f64,
    pub hops: u64,
}

/// What happened in one step besides the new state.
#[derive(Clone, Debug, PartialEq)]
pub struct StepOutcome {
    pub metrics: SwarmMetrics,
    /// Landers that did not answer (or were rejected) this step, sorted.
    pub unresponsive: Vec<LanderId>,
    /// Landers that became lost this step, sorted.
    pub newly_lost: Vec<LanderId>,
}

/// A lander's standing in the lockstep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standing {
    Active,
    /// Counted lost at this step (missed too many steps): no longer ticked or waited for.
    Lost {
        at_step: u64,
    },
}

/// Sim time at step 0: 1 s. ROS 2 takes a zero time as a clock that has not started (rclcpp's
/// `TimeSource` and `Clock::started`, `rcl_clock_time_started`: a ROS-time clock counts as
/// started once its time is non-zero), so a `/clock` of 0 would leave `use_sim_time` nodes
/// waiting; one second is the smallest round epoch that is not, and keeps times readable
/// (step k is at 1 s + k dt).
pub const SIM_EPOCH_NS: u64 = 1_000_000_000;

/// The whole simulated world of one run.
#[derive(Clone, Debug)]
pub struct World {
    scenario: Scenario,
    obstacles: Vec<ObstacleDisc>,
    area: Area,
    dt_ns: u64,
    /// Sim time at step 0, ns ([`SIM_EPOCH_NS`]; 0 when re-simulating a recording of format 1).
    epoch_ns: u64,
    step: u64,
    bodies: Vec<Body>,
    standing: Vec<Standing>,
    missed: Vec<u32>,
    /// The senders heard by each lander (index = receiver; sender indices, ascending), whose
    /// beacons (in `on_air`) its next tick delivers.
    inbox: Vec<Vec<u32>>,
    /// The beacon each lander sent in the last step (by index; read through `inbox` only).
    on_air: Vec<Beacon>,
    /// Reports for the mothership's next tick, sorted by lander id.
    ms_inbox: Vec<LanderReport>,
    mission: Mission,
    coverage: CoverageGrid,
    scratch: CoverageScratch,
    totals: Totals,
    last_settled: u16,
    last_unresponsive: u16,
    /// Each lander's path length in each of the last `metrics.settle_window_steps` steps, m
    /// (lander `i`'s steps at `i * window ..`, step `k` at `k % window`).
    moved: Vec<f64>,
    /// The rigid-body model's bodies (`bodies` then holds their projection on the map plane).
    rigid: Option<RigidWorld>,
    /// The scenario's impact (rigid-body model).
    impact: Option<Impact>,
    /// Instruments, mothership visibility and the data radio (runs with an impact).
    science: Option<ScienceWorld>,
    /// The hardware faults the impact's ejecta caused, in the order they happened (each for the
    /// rest of the run; applied as the scenario's `[[faults.events]]` are).
    damage_faults: Vec<FaultEvent>,
    /// Buffers reused by every step (no state: their contents never outlive a step).
    scratch_step: StepScratch,
}

/// Per-step buffers of [`World::advance_physics`], kept to avoid allocating every step.
#[derive(Clone, Debug, Default)]
struct StepScratch {
    forces: Vec<V2>,
    acts: Vec<Actuation>,
    sent: Vec<(usize, Beacon)>,
    reports: Vec<LanderReport>,
    start: Vec<V2>,
    receivers: Vec<usize>,
    radio: grid::CellGrid,
    contacts: ContactScratch,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Totals {
    displacement_m: f64,
    energy_j: f64,
    hops: u64,
}

impl World {
    /// Build the world of `scenario` (layout from its seed); `file` names it in errors.
    ///
    /// The rigid-body model needs its terrain: use [`World::with_terrain`], or this for a
    /// `flat` terrain (which needs no file and no gravity field).
    pub fn new(scenario: &Scenario, file: &str) -> Result<World, ScenarioError> {
        if scenario.dynamics.model == Model::RigidBody {
            let layout = Layout::generate(scenario, file)?;
            let setup = build_terrain(scenario, file, &layout.obstacles, None, None)?;
            return World::with_terrain(scenario, file, setup);
        }
        World::build(scenario, file, None)
    }

    /// The world of a rigid-body `scenario` on the terrain `setup` (see [`build_terrain`]).
    pub fn with_terrain(scenario: &Scenario, file: &str, setup: RigidSetup) -> Result<World, ScenarioError> {
        World::build(scenario, file, Some(setup))
    }

    fn build(scenario: &Scenario, file: &str, setup: Option<RigidSetup>) -> Result<World, ScenarioError> {
        let layout = Layout::generate(scenario, file)?;
        let n = usize::from(scenario.landers);
        let area = Area { min_m: scenario.area.min_m, max_m: scenario.area.max_m };
        let discs: Vec<Disc> =
            layout.obstacles.iter().map(|o| Disc { center: o.center_m, radius: o.radius_m }).collect();
        let coverage = CoverageGrid::new(
            Rect { min: area.min_m, max: area.max_m },
            &discs,
            scenario.metrics.coverage_rows as usize,
        );
        let rigid = match setup {
            Some(setup) => Some(RigidWorld::new(scenario, file, setup, &layout.positions_m)?),
            None => None,
        };
        let impact = match (&rigid, &scenario.impact) {
            (Some(r), Some(_)) => Some(Impact::new(scenario, file, r)?),
            _ => None,
        };
        let science = match (&rigid, &impact) {
            (Some(r), Some(imp)) => Some(ScienceWorld::new(scenario, &imp.site, r.setup.terrain.as_ref(), n)),
            _ => None,
        };
        let bodies = match &rigid {
            Some(r) => (0..n).map(|i| r.planar_view(i)).collect(),
            None => layout.positions_m.iter().map(|&p| Body::at_rest(p)).collect(),
        };
        let mut world = World {
            scenario: scenario.clone(),
            obstacles: layout.obstacles,
            area,
            dt_ns: scenario.dt_ns(),
            epoch_ns: SIM_EPOCH_NS,
            step: 0,
            bodies,
            standing: vec![Standing::Active; n],
            missed: vec![0; n],
            inbox: vec![Vec::new(); n],
            on_air: Vec::new(),
            ms_inbox: Vec::new(),
            mission: Mission::NONE,
            coverage,
            scratch: CoverageScratch::default(),
            totals: Totals::default(),
            last_settled: n as u16,
            last_unresponsive: 0,
            moved: vec![0.0; n * scenario.metrics.settle_window_steps as usize],
            rigid,
            impact,
            science,
            damage_faults: Vec::new(),
            scratch_step: StepScratch::default(),
        };
        // the first tick's visibility, with the radios as step 0 has them
        let radio_up: Vec<bool> = (0..n).map(|i| world.radio_up(i, 0)).collect();
        if let (Some(sci), Some(r)) = (&mut world.science, &world.rigid) {
            sci.prime(r, &radio_up);
        }
        Ok(world)
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// The step in progress (the next one to be integrated).
    pub fn step(&self) -> u64 {
        self.step
    }
    /// Sim time at the start of the step in progress, ns: the epoch plus `step` steps. It only
    /// stamps what the world says (ticks, telemetry, `/clock`); no model reads it.
    pub fn time_ns(&self) -> u64 {
        self.epoch_ns + self.step * self.dt_ns
    }
    /// Start sim time at `epoch_ns` instead of [`SIM_EPOCH_NS`] (re-simulating a recording
    /// made before the epoch existed, which started at 0).
    pub fn set_epoch_ns(&mut self, epoch_ns: u64) {
        self.epoch_ns = epoch_ns;
    }
    pub fn dt_ns(&self) -> u64 {
        self.dt_ns
    }
    /// Whether every step of the scenario has been integrated.
    pub fn is_done(&self) -> bool {
        self.step >= self.scenario.steps
    }
    /// Landers still active (not lost).
    pub fn active_count(&self) -> usize {
        self.standing.iter().filter(|s| **s == Standing::Active).count()
    }
    /// Active landers settled after the last step: their path over the last
    /// `metrics.settle_window_steps` steps is shorter than `metrics.settle_displacement_m`.
    pub fn settled_count(&self) -> usize {
        usize::from(self.last_settled)
    }
    pub fn lander_count(&self) -> usize {
        self.bodies.len()
    }
    /// The rigid-body model's bodies, when the scenario uses it.
    pub fn rigid(&self) -> Option<&RigidWorld> {
        self.rigid.as_ref()
    }
    /// The scenario's impact, before and after it strikes.
    pub fn impact(&self) -> Option<&Impact> {
        self.impact.as_ref()
    }
    /// The instruments, the mothership's visibility and the data radio (runs with an impact).
    pub fn science(&self) -> Option<&ScienceWorld> {
        self.science.as_ref()
    }

    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    pub fn standing(&self) -> &[Standing] {
        &self.standing
    }
    pub fn obstacles(&self) -> &[ObstacleDisc] {
        &self.obstacles
    }
    pub fn area(&self) -> Area {
        self.area
    }
    pub fn mission(&self) -> Mission {
        self.mission
    }

    /// Landers expected to answer the step in progress, ascending.
    pub fn expected_landers(&self) -> Vec<LanderId> {
        let mut ids = Vec::new();
        self.expected_landers_into(&mut ids);
        ids
    }

    /// [`World::expected_landers`] into a reused buffer (the twin's per-step path).
    pub fn expected_landers_into(&self, ids: &mut Vec<LanderId>) {
        ids.clear();
        ids.extend((0..self.bodies.len()).filter(|&i| self.standing[i] == Standing::Active).map(|i| i as LanderId));
    }

    /// Take lander `id` back into the lockstep from the next step on (a restarted process asked
    /// to rejoin): it is ticked and waited for again, with its body as the world kept it. Only a
    /// lander counted lost for its silence can rejoin; one the impact destroyed cannot.
    pub fn rejoin(&mut self, id: LanderId) -> Result<(), RejoinRefused> {
        let i = usize::from(id);
        match self.standing.get(i) {
            None => return Err(RejoinRefused::NoSuchLander),
            Some(Standing::Active) => return Err(RejoinRefused::NotLost),
            Some(Standing::Lost { .. }) => {}
        }
        if self.destroyed(id) {
            return Err(RejoinRefused::Destroyed);
        }
        self.standing[i] = Standing::Active;
        self.missed[i] = 0;
        Ok(())
    }

    /// Set lander `id`'s pose (`map`: position, m, and attitude `map_from_body` as x, y, z, w)
    /// and its twist (velocity relative to the terrain and body rates, `map` axes), each when
    /// given, between two steps (a teleport: the next tick and step start from it). The planar
    /// model takes the position in the plane (z = 0), a heading (a rotation about z) and a
    /// velocity in the plane. Refused, changing nothing, for a lost lander, a value that is not
    /// finite, an orientation that is not a unit quaternion, and a pose inside the terrain or
    /// an obstacle.
    pub fn set_lander_state(
        &mut self,
        id: LanderId,
        pose: Option<([f64; 3], [f64; 4])>,
        twist: Option<([f64; 3], [f64; 3])>,
    ) -> Result<(), SetStateError> {
        use nalgebra::{Quaternion, UnitQuaternion, Vector3};
        let i = usize::from(id);
        match self.standing.get(i) {
            None => return Err(SetStateError::NoSuchLander(id)),
            Some(Standing::Lost { at_step }) => return Err(SetStateError::Lost { id, since: *at_step }),
            Some(Standing::Active) => {}
        }
        let values =
            pose.iter().flat_map(|(p, q)| p.iter().chain(q)).chain(twist.iter().flat_map(|(v, w)| v.iter().chain(w)));
        if !values.into_iter().all(|v| v.is_finite()) {
            return Err(SetStateError::NotFinite);
        }
        let attitude = match pose {
            Some((_, [x, y, z, w])) => {
                let q = Quaternion::new(w, x, y, z);
                if (q.norm() - 1.0).abs() > 1e-6 {
                    return Err(SetStateError::NotUnit { norm: q.norm() });
                }
                Some(UnitQuaternion::new_normalize(q))
            }
            None => None,
        };
        if let Some(rigid) = &mut self.rigid {
            let twist = twist.map(|(v, w)| (Vector3::from(v), Vector3::from(w)));
            match (pose, attitude) {
                (Some((p, _)), Some(q)) => rigid.teleport(i, p, q, twist)?,
                _ => {
                    if let Some((v, w)) = twist {
                        rigid.set_twist(i, v, w);
                    }
                }
            }
            self.bodies[i] = rigid.planar_view(i);
            return Ok(());
        }
        let mut body = self.bodies[i];
        if let (Some((p, _)), Some(q)) = (pose, attitude) {
            let (roll, pitch, yaw) = q.euler_angles();
            if p[2] != 0.0 || roll.abs() > 1e-9 || pitch.abs() > 1e-9 {
                return Err(SetStateError::Planar("no height and no roll or pitch: z = 0 and a rotation about z only"));
            }
            self.planar_room(i, [p[0], p[1]])?;
            body.position_m = [p[0], p[1]];
            body.heading_rad = yaw;
        }
        if let Some((v, w)) = twist {
            if v[2] != 0.0 || w != [0.0; 3] {
                return Err(SetStateError::PlanarMotion(
                    "no vertical velocity and no rotation: linear z and angular 0",
                ));
            }
            body.velocity_m_s = [v[0], v[1]];
        }
        self.bodies[i] = body;
        Ok(())
    }

    /// Whether lander `i` fits at `p` in the planar model: inside the area and clear of every
    /// obstacle and every other lander by the lander's radius (as the contacts resolve them).
    fn planar_room(&self, i: usize, p: [f64; 2]) -> Result<(), SetStateError> {
        let r = self.scenario.dynamics.lander_radius_m;
        let a = &self.area;
        if (0..2).any(|k| p[k] < a.min_m[k] + r || p[k] > a.max_m[k] - r) {
            return Err(SetStateError::OutsideArea { min: a.min_m, max: a.max_m, radius_m: r });
        }
        let d2 = |c: [f64; 2]| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2);
        if let Some((index, o)) =
            self.obstacles.iter().enumerate().find(|(_, o)| d2(o.center_m) < (o.radius_m + r).powi(2))
        {
            let [x, y] = o.center_m;
            return Err(SetStateError::InObstacle { index, x, y, radius_m: o.radius_m });
        }
        if let Some(j) = (0..self.bodies.len()).find(|&j| j != i && d2(self.bodies[j].position_m) < (2.0 * r).powi(2)) {
            return Err(SetStateError::OnLander { other: j as LanderId });
        }
        Ok(())
    }

    /// Whether the impact destroyed lander `id` (it never comes back).
    pub fn destroyed(&self, id: LanderId) -> bool {
        self.impact.as_ref().is_some_and(|imp| imp.fates.get(usize::from(id)).is_some_and(|f| f.lost.is_some()))
    }

    /// Landers counted lost, ascending.
    pub fn lost_landers(&self) -> Vec<LanderId> {
        self.lost_ids().collect()
    }

    fn lost_ids(&self) -> impl Iterator<Item = LanderId> + '_ {
        self.standing.iter().enumerate().filter(|(_, s)| matches!(s, Standing::Lost { .. })).map(|(i, _)| i as LanderId)
    }

    /// The tick for lander `id` for the step in progress (`shutdown` once the run is done).
    pub fn lander_tick(&self, id: LanderId) -> LanderTick {
        let mut tick = LanderTick {
            step: 0,
            time_ns: 0,
            dt_ns: 0,
            lander_id: id,
            shutdown: false,
            position_m: [0.0; 2],
            velocity_m_s: [0.0; 2],
            heading_rad: 0.0,
            neighbours: Vec::new(),
            ranges: Vec::new(),
            mission: Mission::NONE,
            body: None,
            science: Default::default(),
        };
        self.lander_tick_into(id, &mut tick);
        tick
    }

    /// [`World::lander_tick`] written over `tick` (every field is set; its lists' capacity is
    /// reused).
    pub fn lander_tick_into(&self, id: LanderId, tick: &mut LanderTick) {
        let i = usize::from(id);
        let b = &self.bodies[i];
        tick.step = self.step;
        tick.time_ns = self.time_ns();
        tick.dt_ns = self.dt_ns;
        tick.lander_id = id;
        tick.shutdown = self.is_done();
        tick.position_m = b.position_m;
        tick.velocity_m_s = b.velocity_m_s;
        tick.heading_rad = b.heading_rad;
        tick.neighbours.clear();
        tick.neighbours.extend(self.inbox[i].iter().map(|&k| self.on_air[k as usize]));
        radio::rangefinder(
            b.position_m,
            self.scenario.sensing.sensing_range_m,
            &self.obstacles,
            &self.area,
            &mut tick.ranges,
        );
        tick.mission = self.mission;
        tick.body = self.rigid.as_ref().map(|r| r.body_state(i));
        match &self.science {
            Some(sci) => tick.science.clone_from(&sci.next[i]),
            None => tick.science = Default::default(),
        }
    }

    /// The tick for the mothership for the step in progress.
    pub fn mothership_tick(&self) -> MothershipTick {
        let mut tick = MothershipTick {
            step: 0,
            time_ns: 0,
            dt_ns: 0,
            shutdown: false,
            reports: Vec::new(),
            lost_landers: Vec::new(),
            impact: None,
            data: Vec::new(),
        };
        self.mothership_tick_into(&mut tick);
        tick
    }

    /// [`World::mothership_tick`] written over `tick` (every field is set; its lists' capacity
    /// is reused).
    pub fn mothership_tick_into(&self, tick: &mut MothershipTick) {
        tick.step = self.step;
        tick.time_ns = self.time_ns();
        tick.dt_ns = self.dt_ns;
        tick.shutdown = self.is_done();
        tick.reports.clone_from(&self.ms_inbox);
        tick.lost_landers.clear();
        tick.lost_landers.extend(self.lost_ids());
        tick.impact = self.impact.as_ref().map(|imp| hopswarm_proto::ImpactAnnouncement {
            site_m: imp.spec.site_m,
            step: imp.step,
            safe_radius_m: imp.safe_radius_m,
        });
        tick.data.clear();
        if let Some(sci) = &self.science {
            tick.data.extend_from_slice(&sci.ms_inbox);
        }
    }

    /// Whether `action`, received on lander `from`'s action topic, may be applied this step.
    pub fn check_action(&self, from: LanderId, action: &LanderAction) -> Result<(), Reject> {
        let i = usize::from(from);
        if i >= self.bodies.len() || self.standing[i] != Standing::Active {
            return Err(Reject::NotExpected);
        }
        if action.lander_id != from || action.beacon.lander_id != from || action.report.lander_id != from {
            return Err(Reject::WrongLander);
        }
        if action.step != self.step {
            return Err(Reject::WrongStep);
        }
        if !action_is_finite(action) {
            return Err(Reject::NonFinite);
        }
        let f = action.force_n;
        if (f[0] * f[0] + f[1] * f[1]).sqrt() > self.scenario.planner.max_force_n * (1.0 + 1e-9) {
            return Err(Reject::OutOfRange);
        }
        let a = &action.actuation;
        let max_torque = self.scenario.lander.wheel_max_torque_n_m * (1.0 + 1e-9);
        let dt_s = hopswarm_units::seconds_of_ns(self.dt_ns);
        if a.wheel_torque_nm.iter().any(|t| t.abs() > max_torque)
            || a.brakes > 0b111
            || a.thrust_s < 0.0
            || a.thrust_s > dt_s * (1.0 + 1e-9)
        {
            return Err(Reject::OutOfRange);
        }
        Ok(())
    }

    /// Apply the step's answers and integrate it.
    ///
    /// `answers[i]` is lander i's accepted answer (None: no answer, zero actuation). Answers
    /// must already have passed [`World::check_action`]; one that does not is treated as None.
    pub fn advance(
        &mut self,
        answers: &[Option<LanderAction>],
        ms: Option<&MothershipAction>,
    ) -> Result<StepOutcome, WorldError> {
        let (unresponsive, newly_lost) = self.advance_physics(answers, ms)?;
        Ok(StepOutcome { metrics: self.metrics(), unresponsive, newly_lost })
    }

    /// [`World::advance`] without computing the step's metrics (the fast path of the
    /// in-process twin); returns the unresponsive and the newly lost landers.
    /// [`World::metrics`] gives the metrics of the current state at any time.
    pub fn advance_physics(
        &mut self,
        answers: &[Option<LanderAction>],
        ms: Option<&MothershipAction>,
    ) -> Result<(Vec<LanderId>, Vec<LanderId>), WorldError> {
        let n = self.bodies.len();
        let mut lost = Vec::new();
        // the records sent this step, by index (impact runs only)
        let mut data_out: Vec<Option<hopswarm_proto::DataTx>> =
            if self.science.is_some() { vec![None; n] } else { Vec::new() };
        let mut scratch = std::mem::take(&mut self.scratch_step);
        let unresponsive = self.take_answers(answers, &mut scratch, &mut data_out, &mut lost);
        self.route_radio(&mut scratch);
        self.integrate(&mut scratch, &mut lost)?;
        let settled = self.account(&scratch);
        if let Some(m) = ms.and_then(|m| if m.step == self.step { m.issue } else { None }) {
            self.mission = m;
        }
        self.deliver_science(&data_out, &scratch.start);
        self.last_settled = settled;
        self.last_unresponsive = unresponsive.len() as u16;
        self.step += 1;
        self.scratch_step = scratch;
        Ok((unresponsive, lost))
    }

    /// The step's answers applied: each active lander's commanded force and actuation (less
    /// what its failed hardware does not do), the beacons, records and reports its radio sends;
    /// a lander without an answer is unresponsive, and lost after `lost_after_missed` in a row
    /// (pushed on `lost`). Returns the unresponsive landers.
    fn take_answers(
        &mut self,
        answers: &[Option<LanderAction>],
        scratch: &mut StepScratch,
        data_out: &mut [Option<hopswarm_proto::DataTx>],
        lost: &mut Vec<LanderId>,
    ) -> Vec<LanderId> {
        let n = self.bodies.len();
        let StepScratch { forces, acts, sent, reports, .. } = scratch;
        forces.clear();
        forces.resize(n, [0.0; 2]);
        acts.clear();
        acts.resize(n, Actuation::default());
        sent.clear();
        reports.clear();
        let mut unresponsive = Vec::new();
        for i in 0..n {
            if self.standing[i] != Standing::Active {
                continue;
            }
            let accepted =
                answers.get(i).and_then(|a| a.as_ref()).filter(|a| self.check_action(i as LanderId, a).is_ok());
            let Some(a) = accepted else {
                unresponsive.push(i as LanderId);
                self.missed[i] += 1;
                if self.missed[i] >= self.scenario.lockstep.lost_after_missed {
                    self.standing[i] = Standing::Lost { at_step: self.step };
                    lost.push(i as LanderId);
                }
                continue;
            };
            self.missed[i] = 0;
            forces[i] = a.force_n;
            acts[i] = a.actuation;
            let mut radio_up = true;
            // the scenario's hardware faults: what the lander commands, its hardware does not do
            for f in self.hardware_faults(i as LanderId, self.step) {
                match f.kind {
                    FaultKind::Radio => radio_up = false,
                    FaultKind::Thruster => {
                        forces[i] = [0.0; 2];
                        acts[i].thrust_s = 0.0;
                    }
                    FaultKind::Wheel => acts[i].wheel_torque_nm[usize::from(f.axis)] = 0.0,
                    // the science instruments: in `deliver_science`
                    FaultKind::Camera | FaultKind::Kill => {}
                }
            }
            if radio_up {
                sent.push((i, a.beacon));
                if let Some(d) = data_out.get_mut(i) {
                    *d = a.data;
                }
                reports.push(a.report);
            }
        }
        unresponsive
    }

    /// Radio: beacons sent this step reach landers within R_c of the sender, judged on the
    /// positions at transmission time (the start of the step, kept in `scratch.start`);
    /// delivered next tick. The reports go to the mothership's inbox.
    fn route_radio(&mut self, scratch: &mut StepScratch) {
        let n = self.bodies.len();
        let StepScratch { sent, reports, start, receivers, radio: radio_grid, .. } = scratch;
        start.clear();
        start.extend(self.bodies.iter().map(|b| b.position_m));
        receivers.clear();
        receivers.extend((0..n).filter(|&i| self.standing[i] == Standing::Active && self.radio_up(i, self.step)));
        let comm_range_m = self.scenario.radio.comm_range_m;
        radio::route_beacons(&mut self.inbox, radio_grid, start, sent, receivers, comm_range_m, n);
        self.on_air.resize(
            n,
            Beacon { lander_id: 0, position_m: [0.0; 2], heading_rad: 0.0, degree: 0, hops_to_mothership: NO_ROUTE },
        );
        for &(tx, beacon) in sent.iter() {
            self.on_air[tx] = beacon;
        }
        std::mem::swap(&mut self.ms_inbox, reports);
    }

    /// Integrate the step: rigid bodies under their actuation (and the impact, its wave and
    /// its ejecta, when there is one), the rest of the world seeing their projection; or the
    /// planar model's eq (12) with the commanded forces, then contacts. Landers the impact
    /// takes are pushed on `lost`.
    fn integrate(&mut self, scratch: &mut StepScratch, lost: &mut Vec<LanderId>) -> Result<(), WorldError> {
        let d = &self.scenario.dynamics;
        let dt_s = hopswarm_units::seconds_of_ns(self.dt_ns);
        let StepScratch { forces, acts, contacts, .. } = scratch;
        let Some(rigid) = &mut self.rigid else {
            let eq12 = PlanarStep::new(d.mass_kg, d.damping_n_s_per_m, dt_s);
            for (b, f) in self.bodies.iter_mut().zip(forces.iter()) {
                eq12.integrate(b, *f);
            }
            resolve_contacts_with(contacts, &mut self.bodies, &self.obstacles, &self.area, d.lander_radius_m);
            return Ok(());
        };
        match &mut self.impact {
            None => rigid.advance(acts, dt_s),
            Some(imp) => {
                let damaged = impact_step(imp, rigid, &mut self.standing, acts, (self.step, dt_s), lost)
                    .map_err(|source| WorldError::Ejecta { step: self.step, source })?;
                let from = self.step + 1;
                self.damage_faults.extend(damaged.into_iter().map(|(lander, d)| damage_fault(lander, d, from)));
            }
        }
        for (i, b) in self.bodies.iter_mut().enumerate() {
            *b = rigid.planar_view(i);
        }
        Ok(())
    }

    /// The step's bookkeeping: displacement, energy and hops of the active landers. Returns
    /// how many are settled (their path over the last `metrics.settle_window_steps` steps is
    /// shorter than `metrics.settle_displacement_m`).
    fn account(&mut self, scratch: &StepScratch) -> u16 {
        let StepScratch { forces, start, .. } = scratch;
        let settle = self.scenario.metrics.settle_displacement_m;
        let window = self.scenario.metrics.settle_window_steps as usize;
        let slot = (self.step % window.max(1) as u64) as usize;
        let mut settled = 0u16;
        for (i, b) in self.bodies.iter().enumerate() {
            if self.standing[i] != Standing::Active {
                continue;
            }
            let dx = [b.position_m[0] - start[i][0], b.position_m[1] - start[i][1]];
            let dist = (dx[0] * dx[0] + dx[1] * dx[1]).sqrt();
            self.totals.displacement_m += dist;
            let still = if window == 0 {
                // recordings from before the window: one step's displacement, or at rest
                self.rigid.as_ref().map_or(dist <= settle, |r| r.at_rest(i))
            } else {
                let moved = &mut self.moved[i * window..(i + 1) * window];
                moved[slot] = dist;
                moved.iter().sum::<f64>() < settle
            };
            settled += u16::from(still);
            if self.rigid.is_none() {
                self.totals.energy_j += (forces[i][0] * dx[0] + forces[i][1] * dx[1]).abs();
                if dist > settle {
                    self.totals.hops += 1;
                }
            }
        }
        if let Some(rigid) = &self.rigid {
            self.totals.energy_j += rigid.step_energy_j();
            self.totals.hops = rigid.logs.iter().map(|l| u64::from(l.hops)).sum();
        }
        settled
    }

    /// The science of the step (impact runs): the records sent, relayed and delivered.
    fn deliver_science(&mut self, data_out: &[Option<hopswarm_proto::DataTx>], start: &[[f64; 2]]) {
        if self.science.is_none() || self.rigid.is_none() {
            return;
        }
        let n = self.bodies.len();
        let dt_s = hopswarm_units::seconds_of_ns(self.dt_ns);
        let active: Vec<bool> = self.standing.iter().map(|s| *s == Standing::Active).collect();
        let radio_up: Vec<bool> = (0..n).map(|i| self.radio_up(i, self.step)).collect();
        // the next tick's radio, and its camera: out with a camera fault, else dimmed by the dust
        // on its lens
        let next_up: Vec<(bool, Option<f64>)> = (0..n)
            .map(|i| {
                let out = self.hardware_faults(i as LanderId, self.step + 1).any(|f| f.kind == FaultKind::Camera);
                let clear = self.impact.as_ref().map_or(1.0, |imp| imp.camera_transmission(i));
                (self.radio_up(i, self.step + 1), (!out).then_some(clear))
            })
            .collect();
        let (Some(sci), Some(rigid)) = (&mut self.science, &self.rigid) else { return };
        let cloud = self.impact.as_ref().and_then(|imp| imp.cloud.as_ref());
        let t_next_s = (self.step + 1) as f64 * dt_s;
        sci.after_step(
            rigid,
            data_out,
            &active,
            &radio_up,
            &next_up,
            start,
            self.scenario.radio.comm_range_m,
            self.mission.goal.site(),
            cloud,
            self.step,
            t_next_s,
        );
    }

    /// Whether lander `i`'s radio works at `step` (no hardware fault of kind `radio`).
    pub fn radio_up(&self, i: usize, step: u64) -> bool {
        !self.hardware_faults(i as LanderId, step).any(|f| f.kind == FaultKind::Radio)
    }

    /// The hardware faults acting on lander `id` at `step`: the scenario's `[[faults.events]]`,
    /// then the impact's damage ([`World::damage_faults`]).
    pub fn hardware_faults(&self, id: LanderId, step: u64) -> impl Iterator<Item = &FaultEvent> {
        use hopswarm_scenario::faults::hardware_faults;
        hardware_faults(&self.scenario.faults.events, id, step).chain(hardware_faults(&self.damage_faults, id, step))
    }

    /// The hardware faults the impact's ejecta caused so far, in the order they happened.
    pub fn damage_faults(&self) -> &[FaultEvent] {
        &self.damage_faults
    }

    /// Ground-truth metrics of the current state (after the last integrated step).
    pub fn metrics(&mut self) -> SwarmMetrics {
        let (settled, unresponsive) = (self.last_settled, self.last_unresponsive);
        let live: Vec<[f64; 2]> = self
            .bodies
            .iter()
            .zip(&self.standing)
            .filter(|(_, s)| **s == Standing::Active)
            .map(|(b, _)| b.position_m)
            .collect();
        let cov = self.coverage.coverage_with(&mut self.scratch, &live, self.scenario.sensing.sensing_range_m);
        let deg = degrees(&live, self.scenario.radio.comm_range_m);
        let mean_degree =
            if deg.is_empty() { 0.0 } else { deg.iter().map(|&d| f64::from(d)).sum::<f64>() / deg.len() as f64 };
        SwarmMetrics {
            step: self.step.saturating_sub(1),
            coverage: cov.fraction,
            coverage_error: cov.error_bound,
            eq13_area_m2: convex_hull_area(&live),
            mean_degree,
            min_degree: deg.iter().copied().min().unwrap_or(0),
            components: components(&live, self.scenario.radio.comm_range_m) as u16,
            landers_live: live.len() as u16,
            landers_settled: settled,
            landers_unresponsive: unresponsive,
            cumulative_displacement_m: self.totals.displacement_m,
            cumulative_energy_j: self.totals.energy_j,
            hops: self.totals.hops,
        }
    }
}

/// The mothership's observation around an announced impact, in steps: from this long before it,
/// for this long after it (`[mothership]` observe_lead_s, observe_s).
pub fn observation_steps(s: &Scenario) -> (u64, u64) {
    let steps = |t_s: f64| (t_s / s.dynamics.dt_s).round() as u64;
    (steps(s.mothership.observe_lead_s), steps(s.mothership.observe_s))
}

/// The mission the scenario asks the mothership to issue.
pub fn scenario_goal(s: &Scenario) -> MissionGoal {
    let area = Area { min_m: s.area.min_m, max_m: s.area.max_m };
    match s.mission.kind {
        MissionKind::Coverage => MissionGoal::Coverage { area },
        MissionKind::Ring => {
            MissionGoal::Ring { area, site_m: s.mission.site_m, safe_radius_m: s.mission.safe_radius_m }
        }
    }
}

/// One rigid-body step with the impact: the strike at its step (the landers it takes are lost),
/// the seismic shaking of the active landers, then the ejecta and the landers they destroy
/// (lost too) or damage (returned). `lost` ends sorted.
fn impact_step(
    imp: &mut Impact,
    rigid: &mut RigidWorld,
    standing: &mut [Standing],
    acts: &[Actuation],
    (step, dt_s): (u64, f64),
    lost: &mut Vec<LanderId>,
) -> Result<Vec<(LanderId, impact::Damage)>, hopswarm_impact::ImpactError> {
    if step == imp.step && !imp.happened() {
        let taken = imp.strike(rigid, step);
        for id in taken {
            let i = usize::from(id);
            if standing[i] == Standing::Active {
                standing[i] = Standing::Lost { at_step: step };
                lost.push(id);
            }
        }
    }
    let since = imp.since_s(step, dt_s);
    let shakes: Vec<_> = (0..standing.len())
        .map(|i| {
            let live = standing[i] == Standing::Active;
            live.then(|| imp.shake(&rigid.states[i].pos_m, since, dt_s)).flatten()
        })
        .collect();
    // resting: on the ground and still (slower than RESTING_SPEED_M_S) at the start of the step,
    // starting no manoeuvre (no thrust, no brake newly engaged): a lander that takes off on its
    // own, or is still bouncing from a hop, is not lofted by the wave
    let resting: Vec<Option<bool>> = shakes
        .iter()
        .enumerate()
        .map(|(i, sh)| {
            let starts = acts[i].thrust_s > 0.0 || (acts[i].brakes & !rigid.logs[i].actuation.brakes) != 0;
            let still = !rigid.logs[i].airborne && rigid.states[i].vel_m_s.norm() < impact::RESTING_SPEED_M_S;
            sh.map(|_| still && !starts)
        })
        .collect();
    rigid.advance_shaken(acts, dt_s, &shakes);
    let judged: Vec<Option<(bool, bool)>> =
        resting.iter().enumerate().map(|(i, r)| r.map(|b| (b, rigid.logs[i].left_ground))).collect();
    let fates = imp.after_step(rigid, step, dt_s, &judged)?;
    for (id, _) in fates.lost {
        // (one already counted lost for its silence stays so, and cannot rejoin)
        let i = usize::from(id);
        if standing[i] == Standing::Active {
            standing[i] = Standing::Lost { at_step: step };
            lost.push(id);
        }
    }
    lost.sort_unstable();
    Ok(fates.damaged)
}

/// The hardware fault a damage is, for the rest of the run from step `from`.
fn damage_fault(lander: LanderId, damage: impact::Damage, from: u64) -> FaultEvent {
    let kind = match damage {
        impact::Damage::CameraObscured => FaultKind::Camera,
        impact::Damage::RadioDamaged => FaultKind::Radio,
    };
    FaultEvent { kind, lander, step: from, steps: 0, axis: 0 }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod test_rng {
    /// A seeded xorshift64 stream of uniform values in [0, 1) for the equivalence tests
    /// (a fixed, dependency-free generator so the test inputs never change).
    pub(crate) fn uniform(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}
