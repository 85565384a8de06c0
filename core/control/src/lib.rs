//! Lander control (a pure core crate: no I/O, no clock): PD attitude control over three
//! reaction wheels, hop and tumble manoeuvre planning, landing and settling detection.
//!
//! This code runs inside each lander's process (its onboard computer) and is called once per
//! control tick with the lander's own sensor data. Every function is deterministic: the same
//! inputs give the same bits.
//!
//! - [`attitude`]: eq (1) of the paper with the corrected sign (READING-NOTES section 2), a
//!   quaternion error valid for any angle, torque saturation and a wheel speed guard; a
//!   rate-damping (detumble) mode.
//! - [`hop`]: thruster hops in the local uniform field (direction, burn, attitude to hold),
//!   capped below the local escape speed and by the propellant left.
//! - [`wheel_hop`]: reaction-wheel hops (eqs (5)-(7)) and tumbles (eqs (3)-(4)).
//! - [`manoeuvre`]: the per-tick state machine that flies a plan (orient, burn, coast, settle;
//!   spin up, brake, coast, settle).
//!
//! # Frames and units
//! SI units throughout (m, s, kg, rad, N, N m). The *terrain frame* is the frame the dynamics
//! integrates in (body-fixed for an asteroid, the plate's frame for `flat`). The *body frame*
//! is the lander's: wheel `i` spins about body axis `i` (x, y, z), the thruster pushes along body
//! `+z`. Attitudes are `terrain_from_body` unit quaternions (they map body vectors to terrain
//! vectors). Body rates are body-frame angular velocity relative to the terrain frame (the gyro
//! after the known terrain spin is removed; the spin of an asteroid, 4.3e-4 rad/s for Castalia,
//! is far below the controller's tolerance). Wheel speeds are relative to the body.
//!
//! # Sign conventions
//! A *motor torque* `tau_i` is the torque wheel `i`'s motor applies to the wheel about body axis
//! `i`; the body feels `-tau_i`. Brakes are flags: the brake torque is the hardware's
//! ([`WheelParams::brake_torque_n_m`]).

pub mod attitude;
pub mod hop;
pub mod manoeuvre;
pub mod wheel_hop;

mod error;
mod params;

pub use attitude::{attitude_error, AttitudeController, AttitudeMode, PdGains, WheelCommand};
pub use error::ControlError;
pub use hop::{plan_thruster_hop, point_body_z, HopLimit, HopSite, LaunchAngle, ThrusterHopPlan, ThrusterHopRequest};
pub use manoeuvre::{Actuation, Busy, Event, Phase, Plan, Sequencer, SequencerParams, TickInput, TickOutput};
pub use params::{BodyParams, ThrusterParams, WheelParams, RAD_S_PER_RPM, STANDARD_GRAVITY_M_S2};
pub use wheel_hop::{plan_tumble, plan_wheel_hop, TumblePlan, WheelHopPlan, WheelHopRequest, WheelSpin};
