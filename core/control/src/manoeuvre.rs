//! The manoeuvre sequencer: a small deterministic state machine the lander steps once per control
//! tick.
//!
//! # Phases
//! ```text
//! thruster hop:  Idle -> Orient -> Burn -> Coast -> Settling -> Idle
//! wheel hop:     Idle -> SpinUp -> Brake -> Coast -> Settling -> Idle
//! tumbles:       Idle -> (Tip -> Coast -> Settling) x n -> Idle
//! ```
//! - **Idle**: nothing, except that a lander touching the ground unloads its wheels: motor torques
//!   against the wheel speeds whose reaction on the body stays below `unload_torque_n_m` in all
//!   (default 5e-6 N m, half the torque that tips a lander over a spike at g = 1e-4 m/s^2, eq (3)),
//!   so the momentum a hop left in the wheels (the turn on the spikes, the in-flight damping) goes
//!   into the ground instead of building up hop after hop. 0 disables it.
//! - **Orient**: the PD turns body `+z` to the planned thrust direction. While a spike touches the
//!   ground the slew rate is limited to `ground_slew_rate_rad_s` (default 0.02 rad/s): the lander
//!   then turns about its spikes, and a fast turn would throw it off the ground (a reaction-wheel
//!   hop: the centripetal acceleration `w^2 l` must stay below `g`; 0.02 rad/s is safe for
//!   g >= 1e-4 m/s^2 with l <= 0.17 m). It ends when the
//!   attitude error is below `orient_tolerance_rad` and the body rate below
//!   `orient_rate_tolerance_rad_s` (the burn starts on that tick), or after `orient_timeout_s`
//!   (back to Idle with [`Event::TimedOut`], no burn).
//! - **Burn**: thruster on for `round(burn_s / dt)` ticks (at least one), the PD holding the burn
//!   attitude. Rounding changes the delta-v by at most `F dt / (2 m)` (1.1 mm/s at 10 Hz, 1.5 % of a
//!   0.07 m/s hop): run the sequencer at 20 Hz or more where that matters.
//! - **SpinUp**: the planned wheel's motor at the plan's spin-up torque (the last tick trimmed so
//!   the speed lands on the target), the other wheels idle; ends when the wheel reaches the planned
//!   speed, or times out after twice the planned time plus `spin_up_slack_s`.
//! - **Brake**: that wheel's brake on, no motor torque, until its speed is below `brake_done_rad_s`
//!   (or a timeout of twice the ideal braking time plus one second).
//! - **Tip** (tumbles): the plan's wheel at the plan's steady motor torque (eq (3) times a
//!   factor) until the body's rotational energy about the pivot, `(I_s + m l^2) w^2 / 2`, is
//!   `tip_energy_margin` (default 1.2) times the potential energy still to climb to the balance
//!   point, `m g l (1 - cos(tip_angle - turned))`, or the attitude has turned `tip_angle_rad` from
//!   where the tumble started; then Coast with the wheels idle while the lander coasts over the top
//!   and gravity finishes the roll. Holding the torque to the balance point instead gives the
//!   lander enough energy to roll over two or three faces. Times out after three times the planned
//!   tip time plus 10 s.
//! - **Coast**: no thrust, brakes off; rate damping (the detumble mode) when `coast_detumble`
//!   (not after a tumble's tip, where it would fight the roll), else wheels idle. After
//!   `min_coast_s` (so the launch itself is not taken for a landing) a reported contact moves to
//!   Settling ([`Event::Touchdown`]).
//! - **Settling**: wheels idle. `min_coast_s` without any contact is a bounce: back to Coast
//!   (rate damping), whose next contact is another [`Event::Touchdown`]; shorter gaps (spikes
//!   chattering in a slide) only restart the quiet count. A tick is *quiet* when at least
//!   `settle_min_contacts` spikes touch (default 3: on one or two spikes the lander is balanced,
//!   not resting, and may still topple slowly), the body rate is below `settle_rate_rad_s` and the
//!   velocity estimate (when the caller has one) is below `settle_speed_m_s`; any other tick
//!   restarts the count. `settle_ticks` quiet ticks in a row (default 5 s worth) end
//!   the manoeuvre ([`Event::Settled`]) or start the next tumble.
//!
//! # Contract
//! [`Sequencer::step`] takes the tick's sensor data ([`TickInput`]) and returns the actuation for
//! that tick ([`Actuation`]: wheel motor torques, brake flags, thruster on/off) with the phase and
//! at most one event. The phase transition for a tick is decided on that tick's input and the new
//! phase acts on the same tick. No clock: time is the tick count times `dt_s`.

use nalgebra::{UnitQuaternion, Vector3};

use crate::attitude::{attitude_error, AttitudeController, AttitudeMode};
use crate::hop::ThrusterHopPlan;
use crate::wheel_hop::{TumblePlan, WheelHopPlan, WheelSpin};

/// Tuning of the sequencer. Times in seconds, converted to ticks by `dt_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SequencerParams {
    /// Control period, s (the lander's tick).
    pub dt_s: f64,
    /// Attitude error below which a burn may start, rad (default 2 deg).
    pub orient_tolerance_rad: f64,
    /// Body rate below which a burn may start, rad/s (default 0.5 deg/s).
    pub orient_rate_tolerance_rad_s: f64,
    /// Longest Orient phase, s (default 300: a 90 deg turn on the ground takes 80 s).
    pub orient_timeout_s: f64,
    /// Slew rate limit of Orient and Burn while a spike touches the ground, rad/s (default 0.02).
    pub ground_slew_rate_rad_s: f64,
    /// Rate damping during Coast (default true).
    pub coast_detumble: bool,
    /// Shortest Coast before a contact counts as a touchdown, s (default 2).
    pub min_coast_s: f64,
    /// Settling: body rate below this is quiet, rad/s (default 0.5 deg/s).
    pub settle_rate_rad_s: f64,
    /// Settling: speed below this is quiet, m/s (default 2 mm/s).
    pub settle_speed_m_s: f64,
    /// Settling: quiet ticks in a row that end it (default: 5 s worth).
    pub settle_ticks: u32,
    /// Settling: fewest spikes touching for a quiet tick (default 3).
    pub settle_min_contacts: u8,
    /// Brake: a wheel slower than this is stopped, rad/s (default 0.5).
    pub brake_done_rad_s: f64,
    /// SpinUp: slack added to twice the planned spin-up time before it times out, s (default 10).
    pub spin_up_slack_s: f64,
    /// Tip: energy margin of the cut-off (default 1.2).
    pub tip_energy_margin: f64,
    /// Idle on the ground: largest total torque that unloads the wheels, N m (default 5e-6; 0: off).
    pub unload_torque_n_m: f64,
}

impl SequencerParams {
    /// Defaults for a control period `dt_s`.
    pub fn new(dt_s: f64) -> SequencerParams {
        SequencerParams {
            dt_s,
            orient_tolerance_rad: 2f64.to_radians(),
            orient_rate_tolerance_rad_s: 0.5f64.to_radians(),
            orient_timeout_s: 300.0,
            ground_slew_rate_rad_s: 0.02,
            coast_detumble: true,
            min_coast_s: 2.0,
            settle_rate_rad_s: 0.5f64.to_radians(),
            settle_speed_m_s: 2e-3,
            settle_ticks: (5.0 / dt_s).ceil() as u32,
            settle_min_contacts: 3,
            brake_done_rad_s: 0.5,
            spin_up_slack_s: 10.0,
            unload_torque_n_m: 5e-6,
            tip_energy_margin: 1.2,
        }
    }

    fn ticks(&self, s: f64) -> u64 {
        (s / self.dt_s).ceil().max(0.0) as u64
    }
}

/// A manoeuvre for the sequencer to fly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Plan {
    Thruster(ThrusterHopPlan),
    WheelHop(WheelHopPlan),
    Tumble(TumblePlan),
}

/// Where the sequencer is; tick counters count ticks spent in the phase so far.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Idle,
    Orient {
        ticks: u64,
    },
    /// Thruster on this tick; `ticks_left` more burn ticks follow.
    Burn {
        ticks_left: u64,
    },
    SpinUp {
        ticks: u64,
    },
    Tip {
        ticks: u64,
    },
    Brake {
        ticks: u64,
    },
    Coast {
        ticks: u64,
    },
    /// `airborne_ticks`: ticks in a row without contact (a bounce when it reaches `min_coast_s`).
    Settling {
        quiet_ticks: u32,
        airborne_ticks: u32,
    },
}

/// Something that happened on a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    /// The burn started (this tick has the thruster on).
    BurnStarted,
    /// The burn is over (this tick has the thruster off again).
    BurnEnded,
    /// The spin-up reached its speed; braking starts this tick.
    SpunUp,
    /// The braked wheel stopped.
    Braked,
    /// A tumble's torque turned the lander over its pivot; gravity finishes the roll.
    Tipped,
    /// A contact after the coast's minimum time.
    Touchdown,
    /// One tumble of several settled; the next starts this tick.
    TumbleDone { left: u32 },
    /// The manoeuvre is over; the sequencer is Idle.
    Settled,
    /// A phase ran out of time; the sequencer is Idle (no burn was fired from a failed Orient).
    TimedOut { phase: Phase },
}

/// The lander's sensor data for one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickInput {
    pub terrain_from_body: UnitQuaternion<f64>,
    /// Body rates, body frame, rad/s.
    pub body_rate_rad_s: Vector3<f64>,
    /// Wheel speeds relative to the body, rad/s.
    pub wheel_speed_rad_s: Vector3<f64>,
    /// Number of spikes (or faces) touching the ground.
    pub contacts: u8,
    /// Velocity estimate, terrain frame, m/s, when the lander has one.
    pub velocity_m_s: Option<Vector3<f64>>,
}

/// What the lander does this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuation {
    /// Motor torque per wheel, N m (the body feels the negative).
    pub wheel_torque_n_m: Vector3<f64>,
    /// Brake engaged per wheel.
    pub brake: [bool; 3],
    pub thruster_on: bool,
}

impl Actuation {
    /// Nothing on.
    pub fn idle() -> Actuation {
        Actuation { wheel_torque_n_m: Vector3::zeros(), brake: [false; 3], thruster_on: false }
    }
}

/// One tick's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutput {
    pub actuation: Actuation,
    /// The phase after this tick's transition (the one that produced `actuation`).
    pub phase: Phase,
    pub event: Option<Event>,
}

/// Why [`Sequencer::start`] refused a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the sequencer is busy ({phase:?}); abort it first")]
pub struct Busy {
    pub phase: Phase,
}

/// The per-lander manoeuvre state machine.
#[derive(Clone, Debug, PartialEq)]
pub struct Sequencer {
    params: SequencerParams,
    controller: AttitudeController,
    phase: Phase,
    plan: Option<Plan>,
    tumbles_left: u32,
    /// The attitude to fly in Coast so the lander lands on its spikes (e.g. the upright attitude
    /// it had before the hop); rate damping only when `None`. Set with
    /// [`Sequencer::set_landing_attitude`].
    landing_attitude: Option<UnitQuaternion<f64>>,
    /// Attitude at the start of the current tumble.
    tip_start: Option<UnitQuaternion<f64>>,
}

impl Sequencer {
    pub fn new(params: SequencerParams, controller: AttitudeController) -> Sequencer {
        assert!(params.dt_s.is_finite() && params.dt_s > 0.0, "tick must be finite and > 0, got {}", params.dt_s);
        Sequencer {
            params,
            controller,
            phase: Phase::Idle,
            plan: None,
            tumbles_left: 0,
            landing_attitude: None,
            tip_start: None,
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Fly `q` (terrain-from-body) during Coast instead of rate damping, so a thruster hop lands
    /// upright on its spikes rather than tilted on two of them (`None`: rate damping).
    pub fn set_landing_attitude(&mut self, q: Option<UnitQuaternion<f64>>) {
        self.landing_attitude = q;
    }

    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref()
    }

    pub fn params(&self) -> &SequencerParams {
        &self.params
    }

    /// Burn ticks for a planned burn: `round(burn_s / dt)`, at least one.
    pub fn burn_ticks(&self, burn_s: f64) -> u64 {
        ((burn_s / self.params.dt_s).round() as u64).max(1)
    }

    /// Starts a manoeuvre (only from Idle). The first phase acts on the next [`Sequencer::step`].
    pub fn start(&mut self, plan: Plan) -> Result<(), Busy> {
        if self.phase != Phase::Idle {
            return Err(Busy { phase: self.phase });
        }
        self.phase = match plan {
            Plan::Thruster(_) => Phase::Orient { ticks: 0 },
            Plan::WheelHop(_) => Phase::SpinUp { ticks: 0 },
            Plan::Tumble(t) => {
                self.tumbles_left = t.tumbles;
                self.tip_start = None;
                Phase::Tip { ticks: 0 }
            }
        };
        self.plan = Some(plan);
        Ok(())
    }

    /// Whether an Orient phase would fire the burn on this tick's `input` (on target and still).
    pub fn ready_to_burn(&self, input: &TickInput) -> bool {
        match (self.phase, &self.plan) {
            (Phase::Orient { .. }, Some(Plan::Thruster(plan))) => {
                attitude_error(&input.terrain_from_body, &plan.terrain_from_body).norm()
                    < self.params.orient_tolerance_rad
                    && input.body_rate_rad_s.norm() < self.params.orient_rate_tolerance_rad_s
            }
            _ => false,
        }
    }

    /// Replaces the thruster plan being oriented for (a hop re-aimed from where the lander is
    /// now): the Orient phase goes on towards the new attitude, its tick count and timeout
    /// unchanged. Refused outside Orient.
    pub fn retarget(&mut self, plan: ThrusterHopPlan) -> Result<(), Busy> {
        match (self.phase, &self.plan) {
            (Phase::Orient { .. }, Some(Plan::Thruster(_))) => {
                self.plan = Some(Plan::Thruster(plan));
                Ok(())
            }
            _ => Err(Busy { phase: self.phase }),
        }
    }

    /// Stops whatever runs: Idle, thruster off on the next tick.
    pub fn abort(&mut self) {
        self.phase = Phase::Idle;
        self.plan = None;
        self.tumbles_left = 0;
        self.tip_start = None;
    }

    fn spin(&self) -> Option<&WheelSpin> {
        match &self.plan {
            Some(Plan::WheelHop(h)) => Some(&h.spin),
            _ => None,
        }
    }

    fn finish(&mut self, event: Event) -> Option<Event> {
        self.abort();
        Some(event)
    }

    /// One control tick.
    pub fn step(&mut self, input: &TickInput) -> TickOutput {
        let event = self.transition(input);
        TickOutput { actuation: self.act(input), phase: self.phase, event }
    }

    fn transition(&mut self, input: &TickInput) -> Option<Event> {
        let p = self.params;
        match self.phase {
            Phase::Idle => None,
            Phase::Orient { ticks } => self.orient(input, ticks),
            Phase::Burn { ticks_left: 0 } => {
                self.phase = Phase::Coast { ticks: 0 };
                Some(Event::BurnEnded)
            }
            Phase::Burn { ticks_left } => {
                self.phase = Phase::Burn { ticks_left: ticks_left - 1 };
                None
            }
            Phase::SpinUp { ticks } => self.spin_up(input, ticks),
            Phase::Tip { ticks } => self.tip(input, ticks),
            Phase::Brake { ticks } => self.brake(input, ticks),
            Phase::Coast { ticks } => {
                if ticks >= p.ticks(p.min_coast_s) && input.contacts > 0 {
                    self.phase = Phase::Settling { quiet_ticks: 0, airborne_ticks: 0 };
                    Some(Event::Touchdown)
                } else {
                    self.phase = Phase::Coast { ticks: ticks + 1 };
                    None
                }
            }
            Phase::Settling { airborne_ticks, .. } if input.contacts == 0 => {
                let airborne_ticks = airborne_ticks + 1;
                self.phase = if u64::from(airborne_ticks) >= p.ticks(p.min_coast_s) {
                    Phase::Coast { ticks: p.ticks(p.min_coast_s) }
                } else {
                    Phase::Settling { quiet_ticks: 0, airborne_ticks }
                };
                None
            }
            Phase::Settling { quiet_ticks, .. } => self.settle(input, quiet_ticks),
        }
    }

    /// Orienting for a burn: burn once on target and still, give up after the timeout.
    fn orient(&mut self, input: &TickInput, ticks: u64) -> Option<Event> {
        let p = self.params;
        let Some(Plan::Thruster(plan)) = self.plan else {
            return self.finish(Event::TimedOut { phase: self.phase });
        };
        let err = attitude_error(&input.terrain_from_body, &plan.terrain_from_body).norm();
        if err < p.orient_tolerance_rad && input.body_rate_rad_s.norm() < p.orient_rate_tolerance_rad_s {
            self.phase = Phase::Burn { ticks_left: self.burn_ticks(plan.burn_s) - 1 };
            Some(Event::BurnStarted)
        } else if ticks >= p.ticks(p.orient_timeout_s) {
            self.finish(Event::TimedOut { phase: self.phase })
        } else {
            self.phase = Phase::Orient { ticks: ticks + 1 };
            None
        }
    }

    /// Spinning a wheel up for a hop: brake once at speed, give up after twice the spin-up time.
    fn spin_up(&mut self, input: &TickInput, ticks: u64) -> Option<Event> {
        let p = self.params;
        let spin = *self.spin()?;
        let speed = input.wheel_speed_rad_s[spin.wheel];
        if speed * spin.wheel_speed_rad_s.signum() >= spin.wheel_speed_rad_s.abs() * (1.0 - 1e-9) {
            self.phase = Phase::Brake { ticks: 0 };
            Some(Event::SpunUp)
        } else if ticks >= p.ticks(2.0 * spin.spin_up_s + p.spin_up_slack_s) {
            self.finish(Event::TimedOut { phase: self.phase })
        } else {
            self.phase = Phase::SpinUp { ticks: ticks + 1 };
            None
        }
    }

    /// Tipping over an edge: coast once turned far enough or with the energy to climb it.
    fn tip(&mut self, input: &TickInput, ticks: u64) -> Option<Event> {
        let p = self.params;
        let Some(Plan::Tumble(plan)) = self.plan else {
            return self.finish(Event::TimedOut { phase: self.phase });
        };
        let start = *self.tip_start.get_or_insert(input.terrain_from_body);
        let turned = (start.inverse() * input.terrain_from_body).angle();
        let kinetic = 0.5 * plan.pivot_inertia_kg_m2 * input.body_rate_rad_s.norm_squared();
        let to_climb = plan.weight_moment_n_m * (1.0 - (plan.tip_angle_rad - turned).max(0.0).cos());
        if turned >= plan.tip_angle_rad || kinetic >= p.tip_energy_margin * to_climb {
            self.phase = Phase::Coast { ticks: 0 };
            Some(Event::Tipped)
        } else if ticks >= p.ticks(3.0 * plan.tip_time_s + 10.0) {
            self.finish(Event::TimedOut { phase: self.phase })
        } else {
            self.phase = Phase::Tip { ticks: ticks + 1 };
            None
        }
    }

    /// Braking the spun-up wheel: coast once it is stopped.
    fn brake(&mut self, input: &TickInput, ticks: u64) -> Option<Event> {
        let p = self.params;
        let spin = *self.spin()?;
        let ideal_s = self.controller.wheel.inertia_kg_m2 * spin.wheel_speed_rad_s.abs() / spin.brake_torque_n_m;
        if input.wheel_speed_rad_s[spin.wheel].abs() < p.brake_done_rad_s {
            self.phase = Phase::Coast { ticks: 0 };
            Some(Event::Braked)
        } else if ticks >= p.ticks(2.0 * ideal_s + 1.0) {
            self.finish(Event::TimedOut { phase: self.phase })
        } else {
            self.phase = Phase::Brake { ticks: ticks + 1 };
            None
        }
    }

    /// Settling on the ground: settled (or the next tumble) after `settle_ticks` quiet ticks.
    fn settle(&mut self, input: &TickInput, quiet_ticks: u32) -> Option<Event> {
        let p = self.params;
        let quiet = input.contacts >= p.settle_min_contacts
            && input.body_rate_rad_s.norm() < p.settle_rate_rad_s
            && input.velocity_m_s.is_none_or(|v| v.norm() < p.settle_speed_m_s);
        let quiet_ticks = if quiet { quiet_ticks + 1 } else { 0 };
        if quiet_ticks < p.settle_ticks {
            self.phase = Phase::Settling { quiet_ticks, airborne_ticks: 0 };
            None
        } else if self.tumbles_left > 1 {
            self.tumbles_left -= 1;
            self.tip_start = None;
            self.phase = Phase::Tip { ticks: 0 };
            Some(Event::TumbleDone { left: self.tumbles_left })
        } else {
            self.finish(Event::Settled)
        }
    }

    fn act(&self, input: &TickInput) -> Actuation {
        let mut out = Actuation::idle();
        let mut ctl = self.controller;
        if input.contacts > 0 && matches!(self.phase, Phase::Orient { .. } | Phase::Burn { .. }) {
            let rate = &mut ctl.gains.max_slew_rate_rad_s;
            *rate = rate.min(self.params.ground_slew_rate_rad_s);
        }
        let track = |mode: AttitudeMode| {
            ctl.command(&mode, &input.terrain_from_body, &input.body_rate_rad_s, &input.wheel_speed_rad_s)
                .motor_torque_n_m
        };
        match self.phase {
            Phase::Idle => {
                if input.contacts > 0 && self.params.unload_torque_n_m > 0.0 {
                    // stop the wheels in one tick, scaled down to the unload torque
                    let mut tau = -input.wheel_speed_rad_s * (ctl.wheel.inertia_kg_m2 / self.params.dt_s);
                    let norm = tau.norm();
                    if norm > self.params.unload_torque_n_m {
                        tau *= self.params.unload_torque_n_m / norm;
                    }
                    out.wheel_torque_n_m = tau;
                }
            }
            Phase::Settling { .. } => {}
            Phase::Orient { .. } | Phase::Burn { .. } => {
                if let Some(Plan::Thruster(plan)) = &self.plan {
                    out.wheel_torque_n_m = track(AttitudeMode::hold(plan.terrain_from_body));
                }
                out.thruster_on = matches!(self.phase, Phase::Burn { .. });
            }
            Phase::SpinUp { .. } => {
                if let Some(spin) = self.spin() {
                    let need = spin.wheel_speed_rad_s - input.wheel_speed_rad_s[spin.wheel];
                    let trim = (ctl.wheel.inertia_kg_m2 * need / self.params.dt_s).abs();
                    out.wheel_torque_n_m[spin.wheel] = spin.spin_up_torque_n_m.abs().min(trim).copysign(need);
                }
            }
            Phase::Brake { .. } => {
                if let Some(spin) = self.spin() {
                    out.brake[spin.wheel] = true;
                }
            }
            Phase::Tip { .. } => {
                if let Some(Plan::Tumble(t)) = &self.plan {
                    out.wheel_torque_n_m[t.wheel] = t.tip_torque_n_m;
                }
            }
            Phase::Coast { .. } => {
                // rate damping would fight a tumble's roll onto its next face
                // (in the air only: wheel torque against a spike in the ground kicks the lander off)
                if let (Some(q), Some(Plan::Thruster(_))) = (self.landing_attitude, &self.plan) {
                    if input.contacts == 0 {
                        out.wheel_torque_n_m = track(AttitudeMode::hold(q));
                    }
                } else if self.params.coast_detumble && !matches!(self.plan, Some(Plan::Tumble(_))) {
                    out.wheel_torque_n_m = track(AttitudeMode::Detumble);
                }
            }
        }
        out
    }
}
