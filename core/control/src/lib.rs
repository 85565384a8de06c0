//! Lander control (a pure core crate: no I/O, no clock): PD attitude control over three
//! reaction wheels, hop and tumble manoeuvre planning, landing and settling detection.
//!
//! This code runs inside each lander's process (its onboard computer) and is called once per
//! control tick with the lander's own sensor data. Every function is deterministic: the same
//! inputs give the same bits.
//!
//! - [`attitude`]: eq (1) of the paper read as the torque on the body (`+Kp`, `+Kd`), a
//!   quaternion error valid for any angle, torque saturation and a wheel speed guard; a
//!   rate-damping (detumble) mode.
//! - [`hop`]: thruster hops in the local uniform field (direction, burn, attitude to hold),
//!   capped below the local escape speed and by the propellant left.
//! - [`aim`]: the same hops aimed in the asteroid's rotating frame through an onboard model of
//!   the field (a shooting method over the uniform-field plan), and the burn trimmed at ignition.
//! - [`wheel_hop`]: reaction-wheel hops (spin up and brake, eqs (5)-(7)) and tumbles (a steady
//!   wheel torque above eq (3); eq (4)'s spin-and-brake speed is reported).
//! - [`manoeuvre`]: the per-tick state machine that flies a plan (orient, burn, coast, settle;
//!   spin up, brake, coast, settle; tip, coast, settle).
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
//! # Example
//! Plan the paper's 20 mg hop (3.8 m at g = 1e-3 m/s^2, the lofted angle) and fly it tick by tick:
//!
//! ```
//! use hopswarm_control::*;
//! use nalgebra::{UnitQuaternion, Vector3};
//!
//! let site = HopSite {
//!     gravity_m_s2: Vector3::new(0.0, 0.0, -1e-3),
//!     up: Vector3::z_axis(),
//!     position_m: Vector3::zeros(),
//!     escape_speed_m_s: 0.5,
//! };
//! let req = ThrusterHopRequest {
//!     launch: LaunchAngle::Propellant { propellant_kg: 20e-6, lofted: true },
//!     ..ThrusterHopRequest::new(Vector3::new(3.8, 0.0, 0.0), 1.0, 50e-6)
//! };
//! let now = UnitQuaternion::identity();
//! let plan = plan_thruster_hop(&site, &ThrusterParams::default(), &req, &now).unwrap();
//! let tilt_deg = 90.0 - plan.elevation_rad.to_degrees();
//! assert!((tilt_deg - 23.5).abs() < 0.05 && (plan.burn_s - 1.631).abs() < 5e-4);
//!
//! let dt_s = 0.05;
//! let pd = AttitudeController::new(PdGains::default(), WheelParams::default(), dt_s);
//! let mut seq = Sequencer::new(SequencerParams::new(dt_s), pd);
//! seq.start(Plan::Thruster(plan)).unwrap();
//! let tick = TickInput {
//!     terrain_from_body: now,
//!     body_rate_rad_s: Vector3::zeros(),
//!     wheel_speed_rad_s: Vector3::zeros(),
//!     contacts: 4,
//!     velocity_m_s: None,
//! };
//! let out = seq.step(&tick); // Orient: the PD turns body +z towards the thrust direction
//! assert!(matches!(out.phase, Phase::Orient { .. }) && !out.actuation.thruster_on);
//! ```
//!
//! # Sign conventions
//! A *motor torque* `tau_i` is the torque wheel `i`'s motor applies to the wheel about body axis
//! `i`; the body feels `-tau_i`. Brakes are flags: the brake torque is the hardware's
//! ([`WheelParams::brake_torque_n_m`]).

pub mod aim;
pub mod attitude;
pub mod hop;
pub mod manoeuvre;
pub mod wheel_hop;

mod error;
mod params;

pub use aim::{aim_thruster_hop, fly, trim_burn, AimWarmStart, AimedHop, FlightField, Landing, Launch};
pub use attitude::{attitude_error, AttitudeController, AttitudeMode, PdGains, WheelCommand};
pub use error::ControlError;
pub use hop::{plan_thruster_hop, point_body_z, HopLimit, HopSite, LaunchAngle, ThrusterHopPlan, ThrusterHopRequest};
pub use manoeuvre::{Actuation, Busy, Event, Phase, Plan, Sequencer, SequencerParams, TickInput, TickOutput};
pub use params::{BodyParams, ThrusterParams, WheelParams, STANDARD_GRAVITY_M_S2};
pub use wheel_hop::{plan_tumble, plan_wheel_hop, TumblePlan, WheelHopPlan, WheelHopRequest, WheelSpin};
