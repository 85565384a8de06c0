//! The lander's state and the actuation it receives each step.
//!
//! Frames: the terrain frame `T` (body-fixed for an asteroid, rotating at [`Terrain::spin`]
//! relative to inertial space; the plate's frame for `flat`) and the body frame `B` (see
//! `params.rs`). `terrain_from_body` maps body vectors into the terrain frame.
//!
//! [`Terrain::spin`]: hopswarm_terrain::Terrain::spin

use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::integrate::StepReport;
use crate::params::{LanderParams, CONTACT_POINT_COUNT};

/// Friction memory of one contact point.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactMemory {
    /// Where the point stuck on the surface (terrain frame, m): the tangential spring pulls the
    /// point back towards it. `None` while the point is not touching. Moved when the point slips
    /// so that the spring force equals the Coulomb limit.
    pub anchor_m: Option<Point3<f64>>,
    /// The ground's permanent set under the point, m: how deep the dent its regolith kept is
    /// (the [`crate::NormalLaw::Regolith`] law; always 0 with the spring-damper). The normal spring
    /// pushes only beyond it. Forgotten with the anchor when the point leaves the surface.
    pub set_m: f64,
}

impl ContactMemory {
    /// Forgets the anchor and the dent (the point is off the ground).
    #[inline]
    pub fn forget(&mut self) {
        *self = ContactMemory::default();
    }
}

/// Settling bookkeeping.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SleepState {
    /// How long the lander has been still, idle and sticking, s.
    pub still_s: f64,
    /// Asleep: [`crate::step`] leaves the state unchanged until an actuation wakes it.
    pub asleep: bool,
    /// The report [`crate::step`] returns while asleep (set when the lander fell asleep).
    pub cached: StepReport,
}

/// Everything about one lander that changes during a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LanderState {
    /// Centre of mass in the terrain frame, m.
    pub pos_m: Point3<f64>,
    /// Velocity of the centre of mass relative to the terrain frame, in the terrain frame, m/s.
    pub vel_m_s: Vector3<f64>,
    /// Attitude: maps body-frame vectors into the terrain frame.
    pub terrain_from_body: UnitQuaternion<f64>,
    /// Angular velocity of the body relative to the terrain frame, in the body frame, rad/s.
    /// (The inertial rate, what a gyro reads, is this plus the terrain spin in the body frame.)
    pub omega_body_rad_s: Vector3<f64>,
    /// Speed of each wheel relative to the body about body axis x, y, z, rad/s.
    pub wheel_speed_rad_s: [f64; 3],
    /// Propellant left, kg.
    pub propellant_kg: f64,
    /// Friction memory: spike tips 0..8, then hull points (see [`crate::params`]).
    pub contacts: [ContactMemory; CONTACT_POINT_COUNT],
    /// Settling and sleeping.
    pub sleep: SleepState,
    /// The gravity the integrator last evaluated (see [`crate::GRAVITY_REUSE_M`]).
    pub gravity: GravityMemo,
}

/// Gravity as the integrator last evaluated it, reused while the centre of mass stays within
/// [`crate::GRAVITY_REUSE_M`] of where it was evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GravityMemo {
    /// Where it was evaluated, terrain frame, m.
    pub at_m: Point3<f64>,
    /// The gravitational acceleration there, terrain frame, m/s^2.
    pub accel_m_s2: Vector3<f64>,
    /// How long it has been applied since, s.
    pub applied_s: f64,
    /// False until the first evaluation.
    pub valid: bool,
}

impl LanderState {
    /// A lander at `pos_m` with attitude `terrain_from_body`, still relative to the terrain, wheels
    /// stopped, a full propellant budget, no contact memory, awake.
    pub fn new(params: &LanderParams, pos_m: Point3<f64>, terrain_from_body: UnitQuaternion<f64>) -> LanderState {
        LanderState {
            pos_m,
            vel_m_s: Vector3::zeros(),
            terrain_from_body,
            omega_body_rad_s: Vector3::zeros(),
            wheel_speed_rad_s: [0.0; 3],
            propellant_kg: params.propellant_capacity_kg,
            contacts: [ContactMemory::default(); CONTACT_POINT_COUNT],
            sleep: SleepState::default(),
            gravity: GravityMemo::default(),
        }
    }

    /// Total mass now, kg.
    pub fn mass_kg(&self, params: &LanderParams) -> f64 {
        params.dry_mass_kg + self.propellant_kg
    }

    /// Wakes the lander (after the caller moved it or changed its velocity by hand).
    pub fn wake(&mut self) {
        self.sleep = SleepState::default();
    }
}

/// What the lander's computer commands for one step (held constant over the step's substeps).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Actuation {
    /// Motor torque on each wheel about body x, y, z, N m (the body gets the opposite). Clamped to
    /// `wheel.max_torque_n_m`; a non-finite value counts as 0. The wheel speed limit always holds.
    pub wheel_torque_nm: [f64; 3],
    /// Brake each wheel: a torque of `wheel.brake_torque_n_m` against the wheel's speed relative to
    /// the body that never reverses it (then holds the wheel locked). A braked wheel ignores its
    /// motor command.
    pub brake: [bool; 3],
    /// Fire the thruster (nothing happens without propellant).
    pub thruster_on: bool,
    /// Acceleration of the ground (the terrain frame) relative to the unshaken asteroid frame,
    /// terrain axes, m/s^2: seismic shaking, applied by the world. The lander, integrated in the
    /// accelerating ground frame, feels the pseudo-acceleration `-ground_accel_m_s2`; it is not a
    /// force, so the accelerometer sees only what the contacts do about it (a lander lofted off
    /// the shaking ground reads zero). A non-finite component counts as 0. Zero leaves every
    /// result as without it, bit for bit; non-zero wakes a sleeping lander and keeps it awake.
    pub ground_accel_m_s2: [f64; 3],
    /// A force on the body from outside the lander's own contact with the terrain (another
    /// lander's body pressing on it, applied by the world), terrain frame, N, through the centre
    /// of mass, and its torque about the centre of mass, N m. Both felt by the accelerometer and
    /// the gyro like contact. Zero leaves every result as without it, bit for bit; non-zero wakes a
    /// sleeping lander.
    pub external_force_n: [f64; 3],
    pub external_torque_n_m: [f64; 3],
}

impl Actuation {
    /// Nothing commanded, still ground.
    pub const IDLE: Actuation = Actuation {
        wheel_torque_nm: [0.0; 3],
        brake: [false; 3],
        thruster_on: false,
        ground_accel_m_s2: [0.0; 3],
        external_force_n: [0.0; 3],
        external_torque_n_m: [0.0; 3],
    };

    /// Whether this actuation does nothing to a lander in `state`: no motor torque, no thrust
    /// (or no propellant), no brake on a turning wheel, still ground, no external force. Idle
    /// actuation leaves a sleeping lander asleep (the rest timer ignores an external force: a
    /// lander leaning on another rests as on the ground).
    pub fn is_idle(&self, state: &LanderState) -> bool {
        let torque = self.wheel_torque_nm.iter().zip(&self.brake).any(|(t, b)| !b && t.is_finite() && *t != 0.0);
        let brake = self.brake.iter().zip(&state.wheel_speed_rad_s).any(|(b, w)| *b && *w != 0.0);
        let thrust = self.thruster_on && state.propellant_kg > 0.0;
        !(torque || brake || thrust || self.ground_accel().is_some() || self.external().is_some())
    }

    /// The external force and torque ([`Actuation::external_force_n`]) with non-finite components
    /// as 0, or `None` when both are zero.
    pub fn external(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let finite = |v: [f64; 3]| Vector3::from(v).map(|x| if x.is_finite() { x } else { 0.0 });
        let (f, t) = (finite(self.external_force_n), finite(self.external_torque_n_m));
        (f != Vector3::zeros() || t != Vector3::zeros()).then_some((f, t))
    }

    /// The ground's acceleration with non-finite components as 0, or `None` when it is zero.
    pub fn ground_accel(&self) -> Option<Vector3<f64>> {
        let a = Vector3::from(self.ground_accel_m_s2).map(|x| if x.is_finite() { x } else { 0.0 });
        (a != Vector3::zeros()).then_some(a)
    }
}
