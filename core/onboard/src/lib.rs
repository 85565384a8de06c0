//! A lander's onboard software: `tick -> action`, nothing else in or out.
//!
//! [`Onboard`] is what runs in each lander process (and, identically, in the in-process twin):
//!
//! - **planar model**: the virtual-force planner ([`hopswarm_planner::Lander`]); its force is the
//!   actuation (eq 12).
//! - **rigid-body model** ([`RigidLander`]): the same planner decides where to go, and the
//!   attitude controller and manoeuvre sequencer of [`hopswarm_control`] fly it as a thruster
//!   hop. While the lander rests on the ground and no manoeuvre runs, each tick it plans: the
//!   planner's force `F` (from the beacons it actually heard, its rangefinder and the mission)
//!   asks for a displacement `F * control.hop_m_per_n` in the local tangent plane (the
//!   overdamped limit of eq (12): the planner's link guard then works on hop lengths). A request
//!   below the planner's deadband is no hop. The hop planner picks the burn direction and time
//!   for the onboard gravity model's local field, capped at `control.escape_fraction` of the
//!   local escape speed; the sequencer orients, burns, coasts and waits for the lander to settle
//!   before the next decision.
//!
//! Frames: everything in the `map` frame (the site's tangent-plane chart), which the controller
//! treats as its reference frame. The lander's navigation state (position, velocity, attitude,
//! gyro, wheel speeds, contacts) comes in the tick's body state.

mod body;
mod science;

pub use body::{BodyModel, LocalField, EXPANSION_SPACING_M, HEIGHT_CAP_M};
pub use science::{Payload, QUIET_STEPS};

use std::sync::Arc;

use hopswarm_control::{
    aim_thruster_hop, plan_thruster_hop, plan_tumble, plan_wheel_hop, trim_burn, AimWarmStart, AttitudeController,
    BodyParams, Event, HopSite, Launch, LaunchAngle, PdGains, Phase, Plan, Sequencer, SequencerParams, ThrusterHopPlan,
    ThrusterHopRequest, ThrusterParams, TickInput, WheelHopRequest, WheelParams,
};
use hopswarm_planner::{keeps_links, plan, Lander, PlanScratch, PlannerParams};
use hopswarm_proto::{Actuation, Beacon, BodyState, LanderAction, LanderId, LanderReport, LanderTick, V2};
use hopswarm_scenario::{HopAim, Mobility, Model, Scenario, ScriptedHop};
use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

/// One lander's onboard software for the scenario's dynamics model.
#[derive(Clone, Debug)]
pub enum Onboard {
    Planar(Lander),
    Rigid(Box<RigidLander>),
}

impl Onboard {
    /// The onboard software of lander `id` in `scenario`; `body` is the onboard model of the body
    /// a rigid-body lander hops on ([`BodyModel::new`]; unused by the planar model). Without it
    /// a rigid-body lander aims its hops in the uniform local field.
    pub fn new(id: LanderId, scenario: &Scenario, body: Option<&Arc<BodyModel>>) -> Onboard {
        match scenario.dynamics.model {
            Model::Planar => Onboard::Planar(Lander::new(id, PlannerParams::from_scenario(scenario))),
            Model::RigidBody => Onboard::Rigid(Box::new(RigidLander::new(id, scenario, body.cloned()))),
        }
    }

    /// Answer the tick for step k.
    pub fn step(&mut self, tick: &LanderTick) -> LanderAction {
        match self {
            Onboard::Planar(l) => l.step(tick),
            Onboard::Rigid(l) => l.step(tick),
        }
    }

    pub fn id(&self) -> LanderId {
        match self {
            Onboard::Planar(l) => l.id,
            Onboard::Rigid(l) => l.id,
        }
    }
}

/// The planner's parameters for a hopping lander: eq (12)'s overdamped limit (no mass, unit
/// damping, a "step" of `hop_m_per_n`), so the predicted displacement is the hop length
/// `F * hop_m_per_n` and the link guard keeps links over hops of at most
/// `max_force_n * hop_m_per_n`.
pub fn hop_planner_params(s: &Scenario) -> PlannerParams {
    PlannerParams {
        // the paper's all-or-nothing law: a hopping lander decides at rest, between hops, and
        // the fade's weaker far repulsion shortens its hops (Castalia: coverage 0.370 instead of
        // 0.406 after 20 minutes, docs/model.md Sec. 1.3)
        fade_m: 0.0,
        mass_kg: 0.0,
        damping_n_s_per_m: 1.0,
        dt_s: s.control.hop_m_per_n,
        ..PlannerParams::from_scenario(s)
    }
}

/// A rigid-body lander's onboard software (see the crate docs).
#[derive(Clone, Debug)]
pub struct RigidLander {
    pub id: LanderId,
    planner: PlannerParams,
    sequencer: Sequencer,
    thruster: ThrusterParams,
    wheel: WheelParams,
    body: BodyParams,
    mobility: Mobility,
    tumble_below_m: f64,
    launch: LaunchAngle,
    escape_fraction: f64,
    dt_s: f64,
    /// Thruster time still to fire in the burn in progress, s.
    burn_left_s: f64,
    /// This lander's scripted hops (`control.script`), by step, and how many have been flown.
    script: Vec<ScriptedHop>,
    scripted_done: usize,
    /// Hops this lander started.
    pub hops_started: u32,
    /// Hop requests the hop planner refused (e.g. no propellant).
    pub hops_refused: u32,
    /// The science payload and data radio.
    pub payload: Payload,
    /// The onboard model of the body, when hops are aimed in the rotating frame.
    model: Option<Arc<BodyModel>>,
    /// The hop being flown, for the burn trim at ignition.
    aimed: Option<AimedTarget>,
    /// The link guard's buffers.
    scratch: PlanScratch,
    /// Ticks left before an aimed hop is planned again after a refusal.
    refused_wait: u32,
}

/// An aimed hop in progress, for the re-aim before the burn and the burn trim: the target and
/// the predicted landing point (map frame), the hop's direction in the tangent plane, its launch
/// rule, the re-aims made so far and the attitude it lands in.
#[derive(Clone, Debug)]
struct AimedTarget {
    target_m: Vector3<f64>,
    landing_m: Vector3<f64>,
    along: Unit<Vector3<f64>>,
    launch: LaunchAngle,
    reaims: u32,
    /// The onboard field along the hop (for the re-aims and the trim too).
    field: LocalField,
    /// Where the last aim ended, for the next re-aim to start from.
    warm: Option<AimWarmStart>,
}

/// Ticks a lander waits after the hop planner refused an aimed hop before it plans again (the
/// planner asks for the same hop while nothing changes; aiming costs a few flights).
const REFUSED_WAIT_TICKS: u32 = 10;

/// The most re-aims of one hop before its burn (each turns the lander to a new attitude; two
/// agree within the burn tolerance after one or two).
const MAX_REAIMS: u32 = 4;

impl RigidLander {
    /// Lander `id` of `s`; `body`: the onboard model its hops are aimed through (with
    /// `control.hop_aim = "rotating"`; without a model they are aimed in the uniform field).
    pub fn new(id: LanderId, s: &Scenario, body: Option<Arc<BodyModel>>) -> RigidLander {
        let l = &s.lander;
        let dt_s = s.dynamics.dt_s;
        let wheel = WheelParams {
            inertia_kg_m2: l.wheel_inertia_kg_m2(),
            max_torque_n_m: l.wheel_max_torque_n_m,
            max_speed_rad_s: l.wheel_max_speed_rad_s(),
            brake_torque_n_m: l.wheel_brake_torque_n_m,
        };
        let gains = PdGains {
            kp_n_m_per_rad: s.control.kp_n_m_per_rad,
            kd_n_m_s_per_rad: s.control.kd_n_m_s_per_rad,
            ..PdGains::default()
        };
        // burn within 0.5 deg of the planned attitude: a hop's range goes as sin(2 elevation), so
        // the sequencer's default 2 deg would cost up to 7 % of the range
        let seq_params = SequencerParams { orient_tolerance_rad: 0.5f64.to_radians(), ..SequencerParams::new(dt_s) };
        let sequencer = Sequencer::new(seq_params, AttitudeController::new(gains, wheel, dt_s));
        RigidLander {
            id,
            planner: hop_planner_params(s),
            sequencer,
            thruster: ThrusterParams { thrust_n: l.thrust_n, isp_s: l.isp_s },
            wheel,
            body: BodyParams {
                mass_kg: l.mass_kg,
                inertia_kg_m2: l.body_inertia_kg_m2(),
                pivot_m: l.pivot_m(),
                alpha_rad: std::f64::consts::FRAC_PI_4,
            },
            mobility: s.control.mobility,
            tumble_below_m: s.control.tumble_below_m,
            launch: LaunchAngle::ElevationRad(s.control.hop_elevation_deg.to_radians()),
            escape_fraction: s.control.escape_fraction,
            dt_s,
            burn_left_s: 0.0,
            script: {
                let mut v: Vec<ScriptedHop> = s.control.script.iter().filter(|h| h.lander == id).cloned().collect();
                v.sort_by_key(|h| h.step);
                v
            },
            scripted_done: 0,
            hops_started: 0,
            hops_refused: 0,
            payload: Payload::new(id, s.instruments.clone()),
            model: body.filter(|_| s.control.hop_aim == HopAim::Rotating),
            aimed: None,
            scratch: PlanScratch::default(),
            refused_wait: 0,
        }
    }

    /// The plan of the manoeuvre in progress, if it is a thruster hop.
    pub fn thruster_plan(&self) -> Option<&ThrusterHopPlan> {
        match self.sequencer.plan() {
            Some(Plan::Thruster(h)) => Some(h),
            _ => None,
        }
    }

    /// The manoeuvre phase (Idle between hops).
    pub fn phase(&self) -> Phase {
        self.sequencer.phase()
    }

    pub fn step(&mut self, tick: &LanderTick) -> LanderAction {
        let mut force_n: V2 = [0.0, 0.0];
        let mut degree = tick.neighbours.iter().filter(|b| b.lander_id != self.id).count() as u16;
        let mut actuation = Actuation::default();
        let mut settled = false;
        if let Some(body) = &tick.body {
            let q = attitude(body);
            let input = TickInput {
                terrain_from_body: q,
                body_rate_rad_s: Vector3::from(body.angular_velocity_rad_s),
                wheel_speed_rad_s: Vector3::from(body.wheel_speed_rad_s),
                contacts: body.contacts.count_ones() as u8,
                velocity_m_s: Some(Vector3::from(body.velocity_m_s)),
            };
            let scripted = self.script.get(self.scripted_done).filter(|h| h.step <= tick.step).cloned();
            if let (Some(h), Phase::Idle, true) = (scripted, self.sequencer.phase(), body.contacts != 0) {
                self.scripted_done += 1;
                match self.mobility {
                    Mobility::Thruster => {
                        let launch = LaunchAngle::ElevationRad(h.elevation_deg.to_radians());
                        self.start_hop(body, &q, h.displacement_m, launch, None);
                    }
                    Mobility::Wheels => self.start_wheel_move(body, &q, h.displacement_m),
                }
            } else if self.sequencer.phase() == Phase::Idle && !tick.mission.goal.holds() {
                let p = plan(
                    &self.planner,
                    self.id,
                    tick.position_m,
                    [0.0, 0.0],
                    &tick.neighbours,
                    &tick.ranges,
                    &tick.mission.goal,
                );
                force_n = p.force_n;
                degree = p.degree;
                self.consider_hop(body, &q, force_n, tick);
            }
            if self.sequencer.ready_to_burn(&input) {
                self.reaim(body, &input.terrain_from_body);
            }
            let out = self.sequencer.step(&input);
            if out.event == Some(Event::BurnStarted) {
                if let Some(Plan::Thruster(h)) = self.sequencer.plan() {
                    self.burn_left_s = h.burn_s;
                    self.trim(body, &q);
                }
            }
            let a = out.actuation;
            actuation.wheel_torque_nm = a.wheel_torque_n_m.into();
            actuation.brakes = (0..3).filter(|&k| a.brake[k]).fold(0u8, |m, k| m | (1 << k));
            // The sequencer burns whole ticks; the valve timer fires the planned time exactly:
            // each burn tick fires up to a tick, and what rounding left over fires at the start
            // of the tick that ends the burn.
            if a.thruster_on || (out.event == Some(Event::BurnEnded) && self.burn_left_s > 0.0) {
                actuation.thrust_s = self.burn_left_s.min(self.dt_s);
                self.burn_left_s -= actuation.thrust_s;
            }
            settled = out.phase == Phase::Idle && body.contacts != 0;
        }
        // observing, on the ground and not firing: what the IMU feels is the ground's doing
        let still = matches!(tick.mission.goal, hopswarm_proto::MissionGoal::Observe { .. })
            && tick.body.is_some_and(|b| b.contacts != 0)
            && actuation.thrust_s == 0.0;
        let (data, hops_to_mothership) = self.payload.step(tick, still);
        let beacon = Beacon {
            lander_id: self.id,
            position_m: tick.position_m,
            heading_rad: tick.heading_rad,
            degree,
            hops_to_mothership,
        };
        let report = LanderReport {
            lander_id: self.id,
            step: tick.step,
            position_m: tick.position_m,
            degree,
            settled,
            records_made: self.payload.made,
            records_stored: self.payload.stored(),
        };
        LanderAction { step: tick.step, lander_id: self.id, force_n, actuation, beacon, report, data }
    }

    /// Start a thruster hop for the planner's force, if it asks for one.
    fn consider_hop(&mut self, body: &BodyState, q: &UnitQuaternion<f64>, force_n: V2, tick: &LanderTick) {
        let hop = [force_n[0] * self.planner.dt_s, force_n[1] * self.planner.dt_s];
        let len = hop[0].hypot(hop[1]);
        if len < self.planner.min_force_n * self.planner.dt_s || len == 0.0 || body.contacts == 0 {
            return;
        }
        match self.mobility {
            Mobility::Thruster => self.start_hop(body, q, hop, self.launch, Some(tick)),
            Mobility::Wheels => self.start_wheel_move(body, q, hop),
        }
    }

    /// On the burn attitude: aim the hop again from where the lander is and how it moves now
    /// (the turn on its spikes threw it), and orient for that plan instead (the sequencer burns
    /// this tick only if the lander is on the new attitude too).
    fn reaim(&mut self, body: &BodyState, q: &UnitQuaternion<f64>) {
        let Some(aimed) = self.aimed.as_mut() else { return };
        if aimed.reaims >= MAX_REAIMS {
            return;
        }
        aimed.reaims += 1;
        let position = Vector3::from(body.position_m);
        let Some(site) = aimed.field.site(&position) else { return };
        let req = hop_request(aimed.target_m - position, body, aimed.launch, self.escape_fraction);
        let velocity = Vector3::from(body.velocity_m_s);
        let warm = aimed.warm;
        if let Ok(hop) = aim_thruster_hop(&aimed.field, &site, &velocity, &self.thruster, &req, q, warm.as_ref()) {
            if hop.plan.burn_s > 0.0 && self.sequencer.retarget(hop.plan).is_ok() {
                aimed.landing_m = hop.plan.landing_point_m;
                aimed.warm = hop.warm.or(warm);
            }
        }
    }

    /// At ignition of an aimed hop: the burn time that lands it at the predicted range from
    /// where the lander is now and how it moves (turning on its spikes threw it), with the
    /// thrust axis it actually holds.
    fn trim(&mut self, body: &BodyState, q: &UnitQuaternion<f64>) {
        let Some(aimed) = self.aimed.take() else { return };
        let position = Vector3::from(body.position_m);
        let launch = Launch {
            position_m: position,
            velocity_m_s: Vector3::from(body.velocity_m_s),
            mass_kg: body.mass_kg,
            thrust_dir: Unit::new_normalize(q * Vector3::z()),
            burn_s: self.burn_left_s,
        };
        // the valve fires at most one tick past the sequencer's burn ticks
        let ticks = self.sequencer.burn_ticks(self.burn_left_s) as f64;
        let max_burn_s = (body.propellant_kg / self.thruster.mass_flow_kg_s()).min((ticks + 1.0) * self.dt_s);
        self.burn_left_s = trim_burn(&aimed.field, &self.thruster, &launch, &aimed.landing_m, &aimed.along, max_burn_s);
    }

    /// Plan a reaction-wheel hop (or, for a short request, a tumble) of `hop` and start it.
    fn start_wheel_move(&mut self, body: &BodyState, q: &UnitQuaternion<f64>, hop: V2) {
        let g = Vector3::from(body.gravity_m_s2);
        let Some(up) = Unit::try_new(-g, 1e-12) else {
            return;
        };
        let req = WheelHopRequest::new(Vector3::new(hop[0], hop[1], 0.0), g, up, *q);
        let plan = if hop[0].hypot(hop[1]) < self.tumble_below_m {
            plan_tumble(&self.body, &self.wheel, &req, 2.0).map(Plan::Tumble)
        } else {
            plan_wheel_hop(&self.body, &self.wheel, &req).map(Plan::WheelHop)
        };
        match plan {
            Ok(plan) => {
                self.sequencer.set_landing_attitude(None);
                if self.sequencer.start(plan).is_ok() {
                    self.hops_started += 1;
                }
            }
            Err(_) => self.hops_refused += 1,
        }
    }

    /// Plan a thruster hop of `hop` (map plane) and hand it to the sequencer; with `guard` (the
    /// planner's tick), an aimed hop whose predicted landing would break a critical link is
    /// halved, up to three times, or not flown.
    fn start_hop(
        &mut self,
        body: &BodyState,
        q: &UnitQuaternion<f64>,
        hop: V2,
        launch: LaunchAngle,
        guard: Option<&LanderTick>,
    ) {
        if let Some(model) = self.model.clone() {
            return self.start_aimed_hop(&model, body, q, hop, launch, guard);
        }
        let g = Vector3::from(body.gravity_m_s2);
        let Some(up) = Unit::try_new(-g, 1e-12) else {
            return;
        };
        let site = HopSite {
            gravity_m_s2: g,
            up,
            position_m: Vector3::from(body.position_m),
            escape_speed_m_s: body.escape_speed_m_s,
        };
        let req = hop_request(Vector3::new(hop[0], hop[1], 0.0), body, launch, self.escape_fraction);
        match plan_thruster_hop(&site, &self.thruster, &req, q) {
            Ok(plan) if plan.burn_s > 0.0 => {
                // land the way it stands now: upright on its spikes
                self.sequencer.set_landing_attitude(Some(*q));
                if self.sequencer.start(Plan::Thruster(plan)).is_ok() {
                    self.hops_started += 1;
                }
            }
            _ => self.hops_refused += 1,
        }
    }
}

impl RigidLander {
    /// [`RigidLander::start_hop`] through the onboard model: the hop aimed in the rotating frame.
    fn start_aimed_hop(
        &mut self,
        model: &Arc<BodyModel>,
        body: &BodyState,
        q: &UnitQuaternion<f64>,
        hop: V2,
        launch: LaunchAngle,
        guard: Option<&LanderTick>,
    ) {
        if guard.is_some() && self.refused_wait > 0 {
            self.refused_wait -= 1;
            return;
        }
        let position = Vector3::from(body.position_m);
        let mut scale = 1.0;
        for _ in 0..4 {
            let d = Vector3::new(hop[0] * scale, hop[1] * scale, 0.0);
            let req = hop_request(d, body, launch, self.escape_fraction);
            let field = model.local_field(&position, &(position + d), q);
            let Some(site) = field.site(&position) else { break };
            let up = site.up;
            let still = Vector3::zeros();
            let Ok(aimed) = aim_thruster_hop(&field, &site, &still, &self.thruster, &req, q, None) else {
                break;
            };
            let plan = aimed.plan;
            if plan.burn_s <= 0.0 {
                break;
            }
            let landing = [plan.landing_point_m.x, plan.landing_point_m.y];
            let kept = guard.is_none_or(|t| {
                keeps_links(&mut self.scratch, &self.planner, self.id, t.position_m, &t.neighbours, landing)
            });
            if !kept {
                scale *= 0.5;
                continue;
            }
            let tangent = d - up.into_inner() * d.dot(&up);
            self.sequencer.set_landing_attitude(Some(*q));
            if self.sequencer.start(Plan::Thruster(plan)).is_ok() {
                self.hops_started += 1;
                self.aimed = Some(AimedTarget {
                    target_m: position + tangent,
                    landing_m: plan.landing_point_m,
                    along: Unit::new_normalize(tangent),
                    launch,
                    reaims: 0,
                    field,
                    warm: aimed.warm,
                });
            }
            return;
        }
        self.hops_refused += 1;
        self.refused_wait = REFUSED_WAIT_TICKS;
    }
}

/// A thruster hop request for displacement `d` (map frame) from `body`'s mass and propellant,
/// with `launch` and the scenario's `escape_fraction`.
fn hop_request(d: Vector3<f64>, body: &BodyState, launch: LaunchAngle, escape_fraction: f64) -> ThrusterHopRequest {
    ThrusterHopRequest { launch, escape_fraction, ..ThrusterHopRequest::new(d, body.mass_kg, body.propellant_kg) }
}

/// The attitude `map_from_body` of a body state (renormalised; the wire checks it is unit).
fn attitude(b: &BodyState) -> UnitQuaternion<f64> {
    let [x, y, z, w] = b.attitude_xyzw;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
}
