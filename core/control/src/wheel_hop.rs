//! Reaction-wheel hops and tumbles (Kalita et al. 2017, Sec. 5.2, eqs (3)-(7)).
//!
//! # Model
//! The lander rests on a spike and pivots about it (the paper's 2D model, Fig. 11): `l` is the
//! pivot-to-centre distance, `alpha` the half-angle between adjacent spikes, `beta` the local
//! slope along the move (positive uphill). A wheel is spun up slowly (below the torque that would
//! tip the lander backwards), then braked: angular momentum about the pivot is conserved, so the
//! body takes the fraction `eta = I_r / (I_s + m l^2 + I_r)` of the wheel's `I_r w_r`.
//!
//! - eq (3), tumble threshold torque: `tau_min = m g l sin(alpha + beta)`;
//! - eq (4), tumble wheel speed: `w_r = sqrt(2 m g l (1 - cos(alpha + beta)) / (eta I_r))`;
//! - eq (5), hop wheel speed for distance `d` (impulsive brake): `w_r = sqrt(d g / (eta^2 l^2 sin 2(alpha + beta)))`;
//! - eq (7), hop distance with brake torque `tau`: `d = sin(2(alpha + beta) - eta I_r w_r^2 / tau) (eta l w_r)^2 / g`;
//! - its maximum over `w_r`, with `x = eta I_r w_r^2 / tau` solving `tan(2(alpha + beta) - x) = x`
//!   (`x = 0.8603`, `x cos x = 0.5611` on level ground): `tau_min(d) = d g I_r / (K eta l^2)`,
//!   `K = x sin(2(alpha + beta) - x)`. With `eta` expanded this is `d g (I_s + m l^2 + I_r) / (0.5611 l^2)`;
//!   dropping the small `I_r` gives `d g (I_s + m l^2) / (0.5611 l^2)`, 0.8 % less.
//!
//! `beta` enters both (5) and (7) as `2(alpha + beta)` (the paper prints it in (5) only; the launch
//! geometry is the same in both, see docs/model.md). On slopes and in a tilted field the planners
//! use the gravity component in the plane of the move; the formulas stay a flat-ground
//! approximation there.
//!
//! # Contract
//! [`plan_wheel_hop`] and [`plan_tumble`] take the local effective gravity, the local up, the
//! current attitude and a displacement in the tangent plane, and pick the body wheel whose axis
//! is closest to `up x d` (braking that wheel's momentum along `up x d`, or a body torque along
//! `up x d`, tips the lander towards `d`). The lander hops perpendicular to that wheel's axis: the plan reports the direction it will
//! actually move in and its angle to the request. The brake torque is the hardware's.

use nalgebra::{Unit, UnitQuaternion, Vector3};

use crate::error::{finite_vec, positive, ControlError};
use crate::params::{BodyParams, WheelParams};

/// Tumble threshold torque, eq (3), N m.
pub fn tumble_min_torque_n_m(body: &BodyParams, g_m_s2: f64, beta_rad: f64) -> f64 {
    body.mass_kg * g_m_s2 * body.pivot_m * (body.alpha_rad + beta_rad).sin()
}

/// Tumble wheel speed, eq (4), rad/s.
pub fn tumble_wheel_speed_rad_s(body: &BodyParams, wheel: &WheelParams, g_m_s2: f64, beta_rad: f64) -> f64 {
    let lift = 2.0 * body.mass_kg * g_m_s2 * body.pivot_m * (1.0 - (body.alpha_rad + beta_rad).cos());
    (lift / (body.eta(wheel) * wheel.inertia_kg_m2)).sqrt()
}

/// Hop wheel speed for `distance_m` with an impulsive brake, eq (5), rad/s.
pub fn hop_wheel_speed_rad_s(
    body: &BodyParams,
    wheel: &WheelParams,
    g_m_s2: f64,
    beta_rad: f64,
    distance_m: f64,
) -> f64 {
    let eta_l = body.eta(wheel) * body.pivot_m;
    (distance_m * g_m_s2 / (eta_l * eta_l * (2.0 * (body.alpha_rad + beta_rad)).sin())).sqrt()
}

/// Hop distance for wheel speed `w_r` and brake torque `tau`, eq (7), m (0 when the brake is too
/// weak for any lift-off angle).
pub fn hop_distance_m(
    body: &BodyParams,
    wheel: &WheelParams,
    g_m_s2: f64,
    beta_rad: f64,
    wheel_speed_rad_s: f64,
    brake_torque_n_m: f64,
) -> f64 {
    let eta = body.eta(wheel);
    let x = eta * wheel.inertia_kg_m2 * wheel_speed_rad_s * wheel_speed_rad_s / brake_torque_n_m;
    let eta_l_w = eta * body.pivot_m * wheel_speed_rad_s;
    ((2.0 * (body.alpha_rad + beta_rad) - x).sin() * eta_l_w * eta_l_w / g_m_s2).max(0.0)
}

/// The `x = eta I_r w_r^2 / tau` that maximises eq (7) at a fixed brake torque, and `K = x sin(phi - x)`.
fn best_x(beta_rad: f64, alpha_rad: f64) -> (f64, f64) {
    let phi = 2.0 * (alpha_rad + beta_rad);
    let (mut lo, mut hi) = ((phi - std::f64::consts::FRAC_PI_2).max(0.0), phi);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (phi - mid).sin() - mid * (phi - mid).cos() > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, lo * (phi - lo).sin())
}

/// The least brake torque that can hop `distance_m` (eq (7) maximised over wheel speed), N m.
pub fn min_brake_torque_n_m(
    body: &BodyParams,
    wheel: &WheelParams,
    g_m_s2: f64,
    beta_rad: f64,
    distance_m: f64,
) -> f64 {
    let (_, k) = best_x(beta_rad, body.alpha_rad);
    distance_m * g_m_s2 * wheel.inertia_kg_m2 / (k * body.eta(wheel) * body.pivot_m * body.pivot_m)
}

/// The longest hop a brake torque allows (eq (7) at the best wheel speed), m.
pub fn longest_hop_m(body: &BodyParams, wheel: &WheelParams, g_m_s2: f64, beta_rad: f64, brake_torque_n_m: f64) -> f64 {
    let (_, k) = best_x(beta_rad, body.alpha_rad);
    k * body.eta(wheel) * body.pivot_m * body.pivot_m * brake_torque_n_m / (wheel.inertia_kg_m2 * g_m_s2)
}

/// A wheel manoeuvre to plan, terrain frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelHopRequest {
    /// Requested displacement in the tangent plane, m (any component along `up` is dropped).
    pub displacement_m: Vector3<f64>,
    /// Effective gravity, m/s^2; must point into the surface.
    pub gravity_m_s2: Vector3<f64>,
    /// Local up (outward surface normal).
    pub up: Unit<Vector3<f64>>,
    /// Current attitude.
    pub terrain_from_body: UnitQuaternion<f64>,
    /// Spin-up motor torque as a fraction of the torque that would tip the lander backwards
    /// (eq (3) at slope `-beta`), in (0, 1); default 0.5.
    pub spin_up_fraction: f64,
}

impl WheelHopRequest {
    pub fn new(
        displacement_m: Vector3<f64>,
        gravity_m_s2: Vector3<f64>,
        up: Unit<Vector3<f64>>,
        terrain_from_body: UnitQuaternion<f64>,
    ) -> WheelHopRequest {
        WheelHopRequest { displacement_m, gravity_m_s2, up, terrain_from_body, spin_up_fraction: 0.5 }
    }
}

/// Which wheel a hop uses and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpin {
    /// Wheel index (body axis 0 = x, 1 = y, 2 = z).
    pub wheel: usize,
    /// Wheel speed to spin up to, relative to the body, rad/s (signed about the body axis).
    pub wheel_speed_rad_s: f64,
    /// Motor torque during spin-up, N m (signed like the speed).
    pub spin_up_torque_n_m: f64,
    /// Time the spin-up takes at that torque, s.
    pub spin_up_s: f64,
    /// Brake torque assumed (the hardware's), N m.
    pub brake_torque_n_m: f64,
    /// Direction the lander will move in (tangent plane, perpendicular to the wheel axis).
    pub move_dir: Unit<Vector3<f64>>,
    /// Angle between `move_dir` and the request, rad.
    pub direction_error_rad: f64,
    /// Slope along `move_dir`, rad (positive uphill).
    pub beta_rad: f64,
    /// Gravity in the plane of the move, m/s^2 (the `g` of the formulas).
    pub g_m_s2: f64,
}

/// A planned reaction-wheel hop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelHopPlan {
    pub spin: WheelSpin,
    /// Hop length eq (7) predicts with the chosen speed and the brake, m.
    pub predicted_distance_m: f64,
    /// Eq (5)'s wheel speed for the requested distance (impulsive brake), rad/s (unsigned).
    pub impulsive_wheel_speed_rad_s: f64,
    /// Least brake torque that could hop the requested distance, N m.
    pub min_brake_torque_n_m: f64,
    /// Whether the brake or the wheel speed limit shortened the hop.
    pub limited: bool,
}

/// A planned series of tumbles, flown by direct wheel torque (see [`plan_tumble`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TumblePlan {
    /// Wheel index (body axis 0 = x, 1 = y, 2 = z).
    pub wheel: usize,
    /// Motor torque on that wheel while tipping, N m (signed; the body feels the negative, which
    /// tips it towards `move_dir`).
    pub tip_torque_n_m: f64,
    /// Rotation from the resting attitude at which the centre of mass has passed over the pivot,
    /// `alpha + beta`, rad: the torque stops there and gravity finishes the tumble.
    pub tip_angle_rad: f64,
    /// `I_s + m l^2` and `m g l` of the pivot model, for the sequencer's energy cut-off.
    pub pivot_inertia_kg_m2: f64,
    pub weight_moment_n_m: f64,
    /// Time the tip should take at that torque (gravity's full restoring torque all the way, so an
    /// upper estimate), s.
    pub tip_time_s: f64,
    /// Direction the lander rolls in (tangent plane), its angle to the request, the slope along it
    /// (positive uphill) and the gravity in the plane of the move.
    pub move_dir: Unit<Vector3<f64>>,
    pub direction_error_rad: f64,
    pub beta_rad: f64,
    pub g_m_s2: f64,
    /// Eq (3) threshold torque, N m.
    pub min_torque_n_m: f64,
    /// Eq (4) wheel speed of the spin-and-brake tumble, rad/s (unsigned), and the factor on it above
    /// which the braked lander lifts off its pivot instead of tumbling (centripetal `w^2 l` above
    /// `g cos(alpha + beta)` at the start of the stride). For reference: the sequencer tips by torque.
    pub brake_mode_wheel_speed_rad_s: f64,
    pub brake_mode_lift_off_factor: f64,
    /// Number of tumbles.
    pub tumbles: u32,
    /// Ground covered by one tumble, `2 l sin(alpha)`, m.
    pub step_m: f64,
}

struct Geometry {
    wheel: usize,
    sign: f64,
    move_dir: Unit<Vector3<f64>>,
    direction_error_rad: f64,
    beta_rad: f64,
    g_m_s2: f64,
    distance_m: f64,
}

fn geometry(req: &WheelHopRequest) -> Result<Geometry, ControlError> {
    finite_vec("gravity_m_s2", &req.gravity_m_s2)?;
    finite_vec("displacement_m", &req.displacement_m)?;
    let up = req.up.into_inner();
    let g = req.gravity_m_s2;
    if g.dot(&up) >= 0.0 {
        return Err(ControlError::GravityNotIntoSurface { gravity_m_s2: g.into(), up: up.into() });
    }
    let p = req.displacement_m - up * req.displacement_m.dot(&up);
    let distance_m = p.norm();
    if distance_m < 1e-9 {
        return Err(ControlError::ZeroDisplacement { displacement_m: req.displacement_m.into() });
    }
    let want_axis = up.cross(&(p / distance_m));
    let axis_body = req.terrain_from_body.inverse() * want_axis;
    let wheel = axis_body.iamax();
    let sign = if axis_body[wheel] >= 0.0 { 1.0 } else { -1.0 };
    let mut axis = Vector3::zeros();
    axis[wheel] = sign;
    let axis_terrain = req.terrain_from_body * axis;
    let move_dir = Unit::new_normalize(axis_terrain.cross(&up));
    let direction_error_rad = move_dir.angle(&p);
    let g_along = g.dot(&move_dir);
    let g_n = -g.dot(&up);
    Ok(Geometry {
        wheel,
        sign,
        move_dir,
        direction_error_rad,
        beta_rad: (-g_along).atan2(g_n),
        g_m_s2: (g_n * g_n + g_along * g_along).sqrt(),
        distance_m,
    })
}

fn spin(
    geo: &Geometry,
    body: &BodyParams,
    wheel: &WheelParams,
    speed_rad_s: f64,
    spin_up_fraction: f64,
) -> Result<WheelSpin, ControlError> {
    if !(spin_up_fraction > 0.0 && spin_up_fraction < 1.0) {
        return Err(ControlError::BadInput {
            name: "spin_up_fraction",
            value: spin_up_fraction,
            reason: "must be in (0, 1)",
        });
    }
    let backward = tumble_min_torque_n_m(body, geo.g_m_s2, -geo.beta_rad);
    let torque = (spin_up_fraction * backward).min(wheel.max_torque_n_m);
    Ok(WheelSpin {
        wheel: geo.wheel,
        wheel_speed_rad_s: geo.sign * speed_rad_s,
        spin_up_torque_n_m: geo.sign * torque,
        spin_up_s: wheel.inertia_kg_m2 * speed_rad_s / torque,
        brake_torque_n_m: wheel.brake_torque_n_m,
        move_dir: geo.move_dir,
        direction_error_rad: geo.direction_error_rad,
        beta_rad: geo.beta_rad,
        g_m_s2: geo.g_m_s2,
    })
}

fn check_params(body: &BodyParams, wheel: &WheelParams) -> Result<(), ControlError> {
    positive("mass_kg", body.mass_kg)?;
    positive("inertia_kg_m2", body.inertia_kg_m2)?;
    positive("pivot_m", body.pivot_m)?;
    positive("alpha_rad", body.alpha_rad)?;
    positive("wheel inertia_kg_m2", wheel.inertia_kg_m2)?;
    positive("max_torque_n_m", wheel.max_torque_n_m)?;
    positive("max_speed_rad_s", wheel.max_speed_rad_s)?;
    positive("brake_torque_n_m", wheel.brake_torque_n_m)?;
    Ok(())
}

/// Plans a reaction-wheel hop: the wheel speed on the slow branch of eq (7) that hops the
/// requested distance with the hardware brake, or the longest hop the brake and the wheel speed
/// limit allow (`limited`).
pub fn plan_wheel_hop(
    body: &BodyParams,
    wheel: &WheelParams,
    req: &WheelHopRequest,
) -> Result<WheelHopPlan, ControlError> {
    check_params(body, wheel)?;
    let geo = geometry(req)?;
    let (g, beta, d) = (geo.g_m_s2, geo.beta_rad, geo.distance_m);
    let tau = wheel.brake_torque_n_m;
    let eta = body.eta(wheel);
    let speed_of_x = |x: f64| (x * tau / (eta * wheel.inertia_kg_m2)).sqrt();
    let (x_best, _) = best_x(beta, body.alpha_rad);
    let (mut lo, mut hi) = (0.0, x_best);
    let d_max = hop_distance_m(body, wheel, g, beta, speed_of_x(x_best), tau);
    let mut limited = d > d_max;
    if !limited {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if hop_distance_m(body, wheel, g, beta, speed_of_x(mid), tau) < d {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    let mut speed = speed_of_x(hi);
    if speed > wheel.max_speed_rad_s {
        speed = wheel.max_speed_rad_s;
        limited = true;
    }
    if hop_distance_m(body, wheel, g, beta, speed, tau) <= 0.0 {
        return Err(ControlError::BrakeTooWeak {
            brake_n_m: tau,
            needed_n_m: min_brake_torque_n_m(body, wheel, g, beta, d),
        });
    }
    Ok(WheelHopPlan {
        spin: spin(&geo, body, wheel, speed, req.spin_up_fraction)?,
        predicted_distance_m: hop_distance_m(body, wheel, g, beta, speed, tau),
        impulsive_wheel_speed_rad_s: hop_wheel_speed_rad_s(body, wheel, g, beta, d),
        min_brake_torque_n_m: min_brake_torque_n_m(body, wheel, g, beta, d),
        limited,
    })
}

/// Plans tumbles over `displacement_m`: `round(d / step)` tumbles (at least one), each a steady
/// motor torque of `torque_factor` (> 1, for example 2) times eq (3)'s threshold on the wheel whose
/// axis is closest to `up x d`, held until the lander's rotational energy about the pivot carries
/// it over the top (the sequencer's cut-off), at the latest when it has turned `alpha + beta`.
///
/// The paper's spin-and-brake tumble (eq (4)) is reported for reference but not flown: with the
/// 30 mN m brake the momentum arrives as a near impulse, the pivot spikes unload and in the full
/// contact model (`hopswarm-dynamics`) the lander skids and hops a few centimetres without turning,
/// even below the lift-off factor. A steady torque just above eq (3) turns it over its spikes.
pub fn plan_tumble(
    body: &BodyParams,
    wheel: &WheelParams,
    req: &WheelHopRequest,
    torque_factor: f64,
) -> Result<TumblePlan, ControlError> {
    check_params(body, wheel)?;
    if !(torque_factor.is_finite() && torque_factor > 1.0) {
        return Err(ControlError::BadInput {
            name: "torque_factor",
            value: torque_factor,
            reason: "must be finite and > 1",
        });
    }
    let geo = geometry(req)?;
    let min_torque = tumble_min_torque_n_m(body, geo.g_m_s2, geo.beta_rad);
    let torque = torque_factor * min_torque;
    if torque > wheel.max_torque_n_m {
        return Err(ControlError::BadInput {
            name: "tumble torque_n_m",
            value: torque,
            reason: "exceeds the wheel motor's torque limit",
        });
    }
    let tip_angle_rad = body.alpha_rad + geo.beta_rad;
    let tip_time_s = (2.0 * tip_angle_rad * body.pivot_inertia_kg_m2() / (torque - min_torque)).sqrt();
    if wheel.inertia_kg_m2 * wheel.max_speed_rad_s < torque * tip_time_s {
        return Err(ControlError::WheelSpeedLimit {
            needed_rad_s: torque * tip_time_s / wheel.inertia_kg_m2,
            limit_rad_s: wheel.max_speed_rad_s,
        });
    }
    let c = tip_angle_rad.cos();
    let lift_off_factor = (c * (body.pivot_inertia_kg_m2() + wheel.inertia_kg_m2)
        / (2.0 * body.mass_kg * body.pivot_m.powi(2) * (1.0 - c)))
        .sqrt();
    let step_m = 2.0 * body.pivot_m * body.alpha_rad.sin();
    Ok(TumblePlan {
        wheel: geo.wheel,
        // the body must feel +sign along the wheel axis (up x d): the motor pushes the wheel the other way
        tip_torque_n_m: -geo.sign * torque,
        tip_angle_rad,
        pivot_inertia_kg_m2: body.pivot_inertia_kg_m2(),
        weight_moment_n_m: body.mass_kg * geo.g_m_s2 * body.pivot_m,
        tip_time_s,
        move_dir: geo.move_dir,
        direction_error_rad: geo.direction_error_rad,
        beta_rad: geo.beta_rad,
        g_m_s2: geo.g_m_s2,
        min_torque_n_m: min_torque,
        brake_mode_wheel_speed_rad_s: tumble_wheel_speed_rad_s(body, wheel, geo.g_m_s2, geo.beta_rad),
        brake_mode_lift_off_factor: lift_off_factor,
        tumbles: ((geo.distance_m / step_m).round() as u32).max(1),
        step_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level(d: Vector3<f64>, g: f64) -> WheelHopRequest {
        WheelHopRequest::new(d, Vector3::new(0.0, 0.0, -g), Vector3::z_axis(), UnitQuaternion::identity())
    }

    #[test]
    fn the_wheel_axis_is_up_cross_the_move_and_its_momentum_tips_the_lander_forward() {
        let (body, wheel) = (BodyParams::default(), WheelParams::default());
        // +x move: up x x = +y, wheel 1 spun positive
        let p = plan_wheel_hop(&body, &wheel, &level(Vector3::new(2.0, 0.0, 0.0), 1e-3)).unwrap();
        assert_eq!(p.spin.wheel, 1);
        assert!(p.spin.wheel_speed_rad_s > 0.0 && p.spin.spin_up_torque_n_m > 0.0);
        assert!((p.spin.move_dir.into_inner() - Vector3::x()).norm() < 1e-12);
        // -y move: up x -y = +x
        let p = plan_wheel_hop(&body, &wheel, &level(Vector3::new(0.0, -2.0, 0.0), 1e-3)).unwrap();
        assert_eq!(p.spin.wheel, 0);
        assert!(p.spin.wheel_speed_rad_s > 0.0);
        // +y move: -x, wheel 0 spun negative
        let p = plan_wheel_hop(&body, &wheel, &level(Vector3::new(0.1, 2.0, 0.0), 1e-3)).unwrap();
        assert_eq!(p.spin.wheel, 0);
        assert!(p.spin.wheel_speed_rad_s < 0.0 && p.spin.spin_up_torque_n_m < 0.0);
        assert!((p.spin.direction_error_rad - (0.1f64).atan2(2.0)).abs() < 1e-12);
        // a yawed lander uses the wheel whose axis is now along the wanted one
        let yawed = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        let mut r = level(Vector3::new(2.0, 0.0, 0.0), 1e-3);
        r.terrain_from_body = yawed;
        let p = plan_wheel_hop(&body, &wheel, &r).unwrap();
        // the yaw maps body x to terrain y, the wanted axis
        assert_eq!(p.spin.wheel, 0);
        assert!(p.spin.wheel_speed_rad_s > 0.0);
        assert!((p.spin.move_dir.into_inner() - Vector3::x()).norm() < 1e-12);
    }

    #[test]
    fn spin_up_stays_below_the_backward_tipping_torque() {
        let (body, wheel) = (BodyParams::default(), WheelParams::default());
        let p = plan_wheel_hop(&body, &wheel, &level(Vector3::new(1.0, 0.0, 0.0), 1e-4)).unwrap();
        let tip = tumble_min_torque_n_m(&body, 1e-4, 0.0);
        assert!((p.spin.spin_up_torque_n_m - 0.5 * tip).abs() < 1e-18);
        assert!(
            (p.spin.spin_up_s * p.spin.spin_up_torque_n_m / wheel.inertia_kg_m2 - p.spin.wheel_speed_rad_s).abs()
                < 1e-9
        );
    }

    #[test]
    fn slopes_ask_for_more_uphill_and_less_downhill() {
        let (body, wheel) = (BodyParams::default(), WheelParams::default());
        // gravity tilted 10 deg: pulls towards -x, so +x is uphill
        let t = 10f64.to_radians();
        let g = Vector3::new(-t.sin(), 0.0, -t.cos()) * 1e-3;
        let mk = |d: Vector3<f64>| WheelHopRequest::new(d, g, Vector3::z_axis(), UnitQuaternion::identity());
        let up = plan_tumble(&body, &wheel, &mk(Vector3::new(0.1, 0.0, 0.0)), 2.0).unwrap();
        let down = plan_tumble(&body, &wheel, &mk(Vector3::new(-0.1, 0.0, 0.0)), 2.0).unwrap();
        assert!((up.beta_rad - t).abs() < 1e-12 && (down.beta_rad + t).abs() < 1e-12);
        assert!(up.min_torque_n_m > down.min_torque_n_m);
        assert!(up.brake_mode_wheel_speed_rad_s > down.brake_mode_wheel_speed_rad_s);
        assert!((up.tip_angle_rad - (45f64.to_radians() + t)).abs() < 1e-12);
    }
}
