//! PD attitude control over three reaction wheels: eq (1) of the paper (Kalita et al. 2017,
//! Sec. 5.1) read as the torque on the body with `+Kp` and `+Kd`, since the printed minus signs
//! would be positive feedback.
//!
//! # Contract
//! Inputs, once per control tick: the attitude `terrain_from_body`, the body rates (body frame,
//! rad/s) and the wheel speeds (relative to the body, rad/s). Output: one motor torque per wheel
//! (N m, the torque on wheel `i` about body axis `i`; the body feels the negative).
//!
//! The torque the controller wants on the body is
//!
//! ```text
//! tau_body = Kp e + Kd (w_des - w_act),        tau_motor = -tau_body
//! ```
//!
//! where `e` is the rotation vector (axis times angle, body frame) that turns the actual attitude
//! into the desired one along the shortest way: `q_err = q_act^-1 q_des`, negated when its scalar
//! part is negative (a quaternion and its negative are the same attitude), so `|e| <= pi` and the
//! law is valid for any angle. A positive error gives a torque that reduces it.
//!
//! Limits, applied in this order:
//! 1. *Slew rate*: `Kp |e|` is clamped to `Kd * max_slew_rate`, so a large error asks for at most
//!    that rate (a rate-limited approach instead of a long saturated acceleration).
//! 2. *Motor torque*: when any `|tau_i|` exceeds the motor limit the whole vector is scaled down
//!    (direction preserved; the three wheels are identical, so this is the largest torque along
//!    the wanted direction).
//! 3. *Wheel speed guard*, per axis: a torque that spins wheel `i` up is limited to
//!    `I_r (w_max - |w_i|) / dt`, so one tick at that torque lands the wheel at the limit at most;
//!    a wheel at or beyond the limit gets no torque that speeds it up (braking torque is allowed).
//!    This breaks the direction of the vector, but only at the limit.
//!
//! For a body with scalar inertia and no angular momentum (the free-flying slew) the gyroscopic
//! term `w x (I w + h_wheels)` is zero, so none is fed forward.
//!
//! # Gains
//! Defaults `Kp = 0.02 N m/rad`, `Kd = 0.01 N m s/rad`, slew rate limit 1 rad/s. With the body and
//! wheels, `I = I_s + I_r = 1.76e-3 kg m^2` about each axis: natural frequency 3.37 rad/s, damping
//! ratio 0.84; `w_n dt = 0.34` at 10 Hz, well inside the sampled loop's stability. The slew rate
//! limit makes the opening command exactly the 10 mN m motor limit (`Kd * 1 rad/s`) and keeps the
//! wheels below 20 rad/s in a 90 deg slew. Resting on its spikes the lander turns about a spike
//! (inertia `I_s + m l^2`, 6.6 times more): the same gains are then slower and less damped
//! (ratio 0.33) but stable. A free 90 deg slew from rest settles to 1 deg and 0.1 deg/s within
//! [`SLEW_90_DEG_SETTLING_S`] at 10 and 20 Hz (pinned by `tests/slew.rs` on the rigid-body dynamics).

use nalgebra::{UnitQuaternion, Vector3};

use crate::params::WheelParams;

/// Time within which the default controller, run at 10 Hz, brings a 90 deg slew (about any axis,
/// from rest, free flying) to an error below 1 deg and rates below 0.1 deg/s, s. Measured 2.9 s;
/// pinned by `tests/slew.rs`.
pub const SLEW_90_DEG_SETTLING_S: f64 = 3.0;

/// PD gains and the slew rate limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGains {
    /// Proportional gain, N m / rad.
    pub kp_n_m_per_rad: f64,
    /// Derivative gain, N m s / rad.
    pub kd_n_m_s_per_rad: f64,
    /// Largest slew rate the proportional term asks for, rad/s (`Kp |e| <= Kd * this`).
    pub max_slew_rate_rad_s: f64,
    /// Rate-damping gain of the detumble mode, N m s / rad.
    pub detumble_kd_n_m_s_per_rad: f64,
}

impl Default for PdGains {
    fn default() -> Self {
        PdGains {
            kp_n_m_per_rad: 0.02,
            kd_n_m_s_per_rad: 0.01,
            max_slew_rate_rad_s: 1.0,
            detumble_kd_n_m_s_per_rad: 0.01,
        }
    }
}

/// What the controller does this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AttitudeMode {
    /// No torque (wheels coast).
    Off,
    /// Rate damping: `tau_body = -Kd_detumble w_act`.
    Detumble,
    /// Track an attitude and a body rate (body frame, rad/s; zero to hold).
    Track { terrain_from_body: UnitQuaternion<f64>, body_rate_rad_s: Vector3<f64> },
}

impl AttitudeMode {
    /// Hold `terrain_from_body` at rest.
    pub fn hold(terrain_from_body: UnitQuaternion<f64>) -> AttitudeMode {
        AttitudeMode::Track { terrain_from_body, body_rate_rad_s: Vector3::zeros() }
    }
}

/// The controller's output for one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelCommand {
    /// Motor torque per wheel after every limit, N m (the body feels the negative).
    pub motor_torque_n_m: Vector3<f64>,
    /// Torque the law wanted on the body before the motor and speed limits, N m.
    pub body_torque_wanted_n_m: Vector3<f64>,
    /// Whether the motor torque limit scaled the command down.
    pub torque_saturated: bool,
    /// Per wheel: whether the speed guard cut its torque.
    pub speed_limited: [bool; 3],
}

/// The rotation vector (axis times angle, body frame, `|e| <= pi`) that turns `actual` into
/// `desired` the short way round; both are `terrain_from_body`. `q` and `-q` give the same error.
pub fn attitude_error(actual: &UnitQuaternion<f64>, desired: &UnitQuaternion<f64>) -> Vector3<f64> {
    let q = (actual.inverse() * desired).into_inner();
    let (w, v) = if q.w < 0.0 { (-q.w, -q.imag()) } else { (q.w, q.imag()) };
    let s = v.norm();
    if s < 1e-12 {
        // angle = 2 asin(s) ~ 2 s: the vector part is half the rotation vector
        return v * 2.0;
    }
    v * (2.0 * s.atan2(w) / s)
}

/// The PD attitude controller of one lander (stateless: a pure function of its inputs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeController {
    pub gains: PdGains,
    pub wheel: WheelParams,
    /// Control period, s (the speed guard's look-ahead).
    pub dt_s: f64,
}

impl AttitudeController {
    pub fn new(gains: PdGains, wheel: WheelParams, dt_s: f64) -> AttitudeController {
        assert!(dt_s.is_finite() && dt_s > 0.0, "control period must be finite and > 0, got {dt_s}");
        AttitudeController { gains, wheel, dt_s }
    }

    /// The wheel motor torques for this tick.
    pub fn command(
        &self,
        mode: &AttitudeMode,
        terrain_from_body: &UnitQuaternion<f64>,
        body_rate_rad_s: &Vector3<f64>,
        wheel_speed_rad_s: &Vector3<f64>,
    ) -> WheelCommand {
        let g = &self.gains;
        let body = match mode {
            AttitudeMode::Off => Vector3::zeros(),
            AttitudeMode::Detumble => -g.detumble_kd_n_m_s_per_rad * body_rate_rad_s,
            AttitudeMode::Track { terrain_from_body: desired, body_rate_rad_s: rate_des } => {
                let mut p = g.kp_n_m_per_rad * attitude_error(terrain_from_body, desired);
                let p_max = g.kd_n_m_s_per_rad * g.max_slew_rate_rad_s;
                let p_norm = p.norm();
                if p_norm > p_max {
                    p *= p_max / p_norm;
                }
                p + g.kd_n_m_s_per_rad * (rate_des - body_rate_rad_s)
            }
        };
        self.limit(body, wheel_speed_rad_s)
    }

    /// Applies the motor torque limit and the speed guard to a wanted body torque.
    pub fn limit(&self, body_torque_n_m: Vector3<f64>, wheel_speed_rad_s: &Vector3<f64>) -> WheelCommand {
        let w = &self.wheel;
        let mut tau = -body_torque_n_m;
        let peak = tau.amax();
        let torque_saturated = peak > w.max_torque_n_m;
        if torque_saturated {
            tau *= w.max_torque_n_m / peak;
        }
        let mut speed_limited = [false; 3];
        for i in 0..3 {
            let speed = wheel_speed_rad_s[i];
            if tau[i] * speed > 0.0 {
                let allowed = (w.inertia_kg_m2 * (w.max_speed_rad_s - speed.abs()) / self.dt_s).max(0.0);
                if tau[i].abs() > allowed {
                    tau[i] = allowed.copysign(tau[i]);
                    speed_limited[i] = true;
                }
            }
        }
        WheelCommand { motor_torque_n_m: tau, body_torque_wanted_n_m: body_torque_n_m, torque_saturated, speed_limited }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Unit;
    use std::f64::consts::PI;

    fn ctl() -> AttitudeController {
        AttitudeController::new(PdGains::default(), WheelParams::default(), 0.1)
    }

    #[test]
    fn error_is_the_short_rotation_and_ignores_the_double_cover() {
        let act = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let step = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.7);
        let des = act * step;
        let e = attitude_error(&act, &des);
        assert!((e - Vector3::new(0.0, 0.7, 0.0)).norm() < 1e-12, "{e}");
        // the negated quaternion is the same attitude
        let des_neg = UnitQuaternion::new_unchecked(-des.into_inner());
        assert!((attitude_error(&act, &des_neg) - e).norm() < 1e-12);
        let act_neg = UnitQuaternion::new_unchecked(-act.into_inner());
        assert!((attitude_error(&act_neg, &des) - e).norm() < 1e-12);
        // 270 deg one way is 90 deg the other way
        let big = act * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.5 * PI);
        assert!((attitude_error(&act, &big) - Vector3::new(0.0, 0.0, -0.5 * PI)).norm() < 1e-12);
        // large angles keep the full angle (not sin of it)
        let near_pi = act * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 3.1);
        assert!((attitude_error(&act, &near_pi).norm() - 3.1).abs() < 1e-12);
        assert_eq!(attitude_error(&act, &act), Vector3::zeros());
    }

    #[test]
    fn a_positive_error_gives_a_body_torque_that_reduces_it() {
        let c = ctl();
        let des = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.2);
        let cmd =
            c.command(&AttitudeMode::hold(des), &UnitQuaternion::identity(), &Vector3::zeros(), &Vector3::zeros());
        // the body feels -motor torque: +x, towards the desired attitude; the wheel gets the opposite
        let body = -cmd.motor_torque_n_m;
        assert!((body - Vector3::new(c.gains.kp_n_m_per_rad * 0.2, 0.0, 0.0)).norm() < 1e-15, "{body}");
        assert_eq!(cmd.body_torque_wanted_n_m, body);
        // a rate towards the target is damped
        let cmd = c.command(
            &AttitudeMode::hold(UnitQuaternion::identity()),
            &UnitQuaternion::identity(),
            &Vector3::new(0.0, 0.0, 0.1),
            &Vector3::zeros(),
        );
        assert!((cmd.motor_torque_n_m - Vector3::new(0.0, 0.0, 0.001)).norm() < 1e-15);
    }

    #[test]
    fn small_angle_error_drives_the_attitude_home_in_a_toy_integration() {
        // Rigid body with scalar inertia, wheels absorbing the opposite torque: the error shrinks.
        let c = ctl();
        let inertia = 1.76e-3;
        let axis = Unit::new_normalize(Vector3::new(1.0, -2.0, 0.5));
        let mut q = UnitQuaternion::from_axis_angle(&axis, 0.4);
        let mut w = Vector3::zeros();
        let des = UnitQuaternion::identity();
        let dt = 0.001;
        let mut tau_body = Vector3::zeros();
        for k in 0..20_000 {
            if k % 100 == 0 {
                tau_body = -c.command(&AttitudeMode::hold(des), &q, &w, &Vector3::zeros()).motor_torque_n_m;
            }
            w += tau_body / inertia * dt;
            q *= UnitQuaternion::from_scaled_axis(w * dt);
        }
        assert!(attitude_error(&q, &des).norm() < 0.01, "the error did not shrink: {}", attitude_error(&q, &des));
    }

    #[test]
    fn saturation_scales_the_vector_and_keeps_its_direction() {
        let c = ctl();
        let body = Vector3::new(0.03, -0.01, 0.02);
        let cmd = c.limit(body, &Vector3::zeros());
        assert!(cmd.torque_saturated);
        assert!((cmd.motor_torque_n_m.amax() - 0.01).abs() < 1e-15);
        let dir = -body.normalize();
        assert!((cmd.motor_torque_n_m.normalize() - dir).norm() < 1e-12);
        let small = c.limit(Vector3::new(0.001, 0.0, -0.002), &Vector3::zeros());
        assert!(!small.torque_saturated);
        assert_eq!(small.motor_torque_n_m, Vector3::new(-0.001, 0.0, 0.002));
    }

    #[test]
    fn the_slew_rate_limit_caps_the_proportional_term() {
        let c = ctl();
        let des = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5 * PI);
        let cmd =
            c.command(&AttitudeMode::hold(des), &UnitQuaternion::identity(), &Vector3::zeros(), &Vector3::zeros());
        let p_max = c.gains.kd_n_m_s_per_rad * c.gains.max_slew_rate_rad_s;
        assert!((cmd.body_torque_wanted_n_m - Vector3::new(0.0, 0.0, p_max)).norm() < 1e-15);
        // at the limited rate the PD asks for nothing more
        let cmd = c.command(
            &AttitudeMode::hold(des),
            &UnitQuaternion::identity(),
            &Vector3::new(0.0, 0.0, c.gains.max_slew_rate_rad_s),
            &Vector3::zeros(),
        );
        assert!(cmd.body_torque_wanted_n_m.norm() < 1e-15);
    }

    #[test]
    fn the_speed_guard_never_pushes_a_wheel_past_its_limit() {
        let c = ctl();
        let w = c.wheel;
        let max = w.max_speed_rad_s;
        // body torque -x means motor torque +x: spins a wheel at +speed further up
        let body = Vector3::new(-0.01, 0.01, -0.01);
        let speeds = Vector3::new(max - 1.0, max - 1.0, max + 5.0);
        let cmd = c.limit(body, &speeds);
        // x: spinning up near the limit: at most I_r * 1 rad/s / dt
        let allowed = w.inertia_kg_m2 * 1.0 / c.dt_s;
        assert!(cmd.speed_limited[0]);
        assert!((cmd.motor_torque_n_m[0] - allowed).abs() < 1e-15);
        assert!(speeds[0] + cmd.motor_torque_n_m[0] / w.inertia_kg_m2 * c.dt_s <= max + 1e-9);
        // y: the motor torque -y slows the wheel: allowed at full strength
        assert!(!cmd.speed_limited[1]);
        assert!((cmd.motor_torque_n_m[1] + 0.01).abs() < 1e-15);
        // z: already beyond the limit: nothing that speeds it up
        assert!(cmd.speed_limited[2]);
        assert_eq!(cmd.motor_torque_n_m[2], 0.0);
        // negative speeds mirror
        let cmd = c.limit(-body, &-speeds);
        assert!(cmd.speed_limited[0] && cmd.speed_limited[2] && !cmd.speed_limited[1]);
    }

    #[test]
    fn detumble_opposes_the_rate_and_off_is_zero() {
        let c = ctl();
        let w = Vector3::new(0.2, -0.1, 0.05);
        let cmd = c.command(&AttitudeMode::Detumble, &UnitQuaternion::identity(), &w, &Vector3::zeros());
        let body = -cmd.motor_torque_n_m;
        assert!(body.dot(&w) < 0.0);
        assert!((body + c.gains.detumble_kd_n_m_s_per_rad * w).norm() < 1e-15);
        let off = c.command(&AttitudeMode::Off, &UnitQuaternion::identity(), &w, &Vector3::zeros());
        assert_eq!(off.motor_torque_n_m, Vector3::zeros());
    }
}
