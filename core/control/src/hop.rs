//! Thruster hops in the local uniform field (paper Sec. 5.1).
//!
//! # Contract
//! Input ([`HopSite`], [`ThrusterHopRequest`]): the local effective gravity (terrain frame,
//! gravity plus the centrifugal term of the spin), the local up (the surface normal), the
//! lander's position, the local escape speed, the lander's mass and propellant left, and a
//! requested displacement in the local tangent plane. Output ([`ThrusterHopPlan`]): the thrust
//! direction (terrain frame), the burn duration, the propellant it uses, the attitude to hold
//! during the burn (body `+z` along the thrust, the shortest turn from the current attitude) and
//! the predicted flight.
//!
//! # Model
//! The field is uniform over the hop and the ground is the tangent plane through the start point
//! (`up . x = 0`). The thruster burns at constant thrust `F` for `T` seconds along a fixed unit
//! direction `u` while the mass falls as `m(t) = m0 - mdot t`, `mdot = F / (Isp g0)`; gravity acts
//! throughout. In a uniform field this is exactly equivalent, after burnout, to an impulsive
//! launch with `dv = c ln(m0 / (m0 - mdot T))` along `u` at ignition time from the shifted point
//! `o = (S - dv T) u`, `S = int_0^T dv(t) dt` (the burn's lag, about -dv T / 2 along `u`): gravity
//! during the burn is therefore included exactly, not just to first order. The planner solves the
//! impulsive problem for the target seen from `o`, updates `o`, and repeats until `o` moves less
//! than 1e-13 m (a few iterations; `o` is centimetres for metre hops).
//!
//! The launch angle ([`LaunchAngle`]):
//! - `ElevationRad(e)` (default 45 deg, the paper's best-range angle on level ground): the launch
//!   velocity makes angle `e` with the tangent plane.
//! - `MinimumSpeed`: the least delta-v for the target (45 deg on level ground; it leans into a
//!   tilted field).
//! - `Propellant { propellant_kg, lofted }`: a fixed burn; of the two angles that reach the target
//!   the lofted (steep) or the flat one. The paper's 20 mg and 3.8 m at g = 1e-3 (Sec. 5.1, which
//!   gives no angle) need 23.5 deg or 66.0 deg from vertical, derived here from the burn above.
//!
//! Caps: the delta-v never exceeds `escape_fraction` (default 0.3) times the local escape speed,
//! nor what the propellant left can give. A capped plan keeps its direction, burns less, says
//! which cap bit ([`HopLimit`]) and predicts the shorter landing point.

use nalgebra::{Unit, UnitQuaternion, Vector3};

use crate::error::{finite_vec, non_negative, positive, ControlError};
use crate::params::ThrusterParams;

/// The local situation of the lander, terrain frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HopSite {
    /// Effective gravity (gravity plus centrifugal), m/s^2; must point into the surface.
    pub gravity_m_s2: Vector3<f64>,
    /// Local up: the outward surface normal.
    pub up: Unit<Vector3<f64>>,
    /// The lander's position, m (the plan's landing point is reported relative to it and absolute).
    pub position_m: Vector3<f64>,
    /// Local escape speed, m/s (for example `sqrt(2 U)` from the potential, less where the spin helps).
    pub escape_speed_m_s: f64,
}

/// How the launch angle is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LaunchAngle {
    /// Launch at this elevation above the tangent plane, rad, in `(0, pi/2)`.
    ElevationRad(f64),
    /// The least delta-v that reaches the target.
    MinimumSpeed,
    /// Burn exactly this much propellant (less if capped) and pick the angle that reaches the
    /// target: the steeper one when `lofted`, else the flatter one.
    Propellant { propellant_kg: f64, lofted: bool },
}

impl Default for LaunchAngle {
    fn default() -> Self {
        LaunchAngle::ElevationRad(std::f64::consts::FRAC_PI_4)
    }
}

/// A thruster hop to plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrusterHopRequest {
    /// Requested displacement in the tangent plane, m (any component along `up` is dropped).
    pub displacement_m: Vector3<f64>,
    pub launch: LaunchAngle,
    /// Current mass including propellant, kg.
    pub mass_kg: f64,
    /// Propellant left, kg.
    pub propellant_left_kg: f64,
    /// Largest launch speed as a fraction of the local escape speed (default 0.3).
    pub escape_fraction: f64,
}

impl ThrusterHopRequest {
    /// A request with the default launch angle (45 deg) and escape fraction (0.3).
    pub fn new(displacement_m: Vector3<f64>, mass_kg: f64, propellant_left_kg: f64) -> ThrusterHopRequest {
        ThrusterHopRequest {
            displacement_m,
            launch: LaunchAngle::default(),
            mass_kg,
            propellant_left_kg,
            escape_fraction: 0.3,
        }
    }
}

/// Which cap shortened a hop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HopLimit {
    /// `escape_fraction` times the escape speed.
    EscapeSpeed,
    /// The propellant left.
    Propellant,
}

/// A planned thruster hop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrusterHopPlan {
    /// Thrust direction, terrain frame (body `+z` during the burn).
    pub thrust_dir: Unit<Vector3<f64>>,
    /// Elevation of the thrust direction above the tangent plane, rad.
    pub elevation_rad: f64,
    /// Burn duration, s.
    pub burn_s: f64,
    /// Propellant the burn uses, kg.
    pub propellant_kg: f64,
    /// Delta-v of the burn, m/s (the rocket equation).
    pub delta_v_m_s: f64,
    /// Time from ignition to touchdown on the tangent plane, s.
    pub flight_time_s: f64,
    /// Highest point above the tangent plane, m.
    pub apex_m: f64,
    /// Where the hop lands relative to the start, m (the request unless capped).
    pub predicted_displacement_m: Vector3<f64>,
    /// Where the hop lands, terrain frame, m.
    pub landing_point_m: Vector3<f64>,
    /// The cap that shortened the hop, if any.
    pub limited_by: Option<HopLimit>,
    /// Attitude to hold during the burn: body `+z` along `thrust_dir`, reached from the current
    /// attitude by the shortest rotation.
    pub terrain_from_body: UnitQuaternion<f64>,
}

/// Plans a thruster hop. `terrain_from_body` is the current attitude (the burn attitude is the
/// shortest turn from it).
pub fn plan_thruster_hop(
    site: &HopSite,
    thruster: &ThrusterParams,
    req: &ThrusterHopRequest,
    terrain_from_body: &UnitQuaternion<f64>,
) -> Result<ThrusterHopPlan, ControlError> {
    let m0 = check_thruster_hop(site, thruster, req)?;
    let up = site.up;
    let g = site.gravity_m_s2;
    if g.dot(&up) >= 0.0 {
        return Err(ControlError::GravityNotIntoSurface { gravity_m_s2: g.into(), up: up.into_inner().into() });
    }
    let p = req.displacement_m - up.into_inner() * req.displacement_m.dot(&up);
    if p.norm() < 1e-9 {
        return Err(ControlError::ZeroDisplacement { displacement_m: req.displacement_m.into() });
    }
    let burn = Burn { c: thruster.exhaust_speed_m_s(), mdot: thruster.mass_flow_kg_s(), m0 };
    let dv_propellant = burn.delta_v(burn.time_for_propellant(req.propellant_left_kg));
    let dv_escape = req.escape_fraction * site.escape_speed_m_s;
    let cap = |dv: f64| cap_delta_v(dv, dv_escape, dv_propellant);
    let fixed_dv = match req.launch {
        LaunchAngle::ElevationRad(e) => {
            if !(e.is_finite() && e > 0.0 && e < std::f64::consts::FRAC_PI_2) {
                return Err(ControlError::BadInput { name: "elevation_rad", value: e, reason: "must be in (0, pi/2)" });
            }
            None
        }
        LaunchAngle::MinimumSpeed => None,
        LaunchAngle::Propellant { propellant_kg, .. } => {
            positive("propellant_kg", propellant_kg)?;
            Some(cap(burn.delta_v(burn.time_for_propellant(propellant_kg.min(req.propellant_left_kg)))))
        }
    };

    let BurnStart { o, u, dv, limited_by } = burn_start(&p, &g, &up, &req.launch, &burn, fixed_dv, cap)?;
    let burn_s = burn.time_for_delta_v(dv);
    let v = u * dv;
    let g_n = -g.dot(&up);
    let (o_n, v_n) = (o.dot(&up), v.dot(&up));
    let flight_time_s = (v_n + (v_n * v_n + 2.0 * g_n * o_n).max(0.0).sqrt()) / g_n;
    let landing = o + v * flight_time_s + g * (0.5 * flight_time_s * flight_time_s);
    let predicted = landing - up.into_inner() * landing.dot(&up);
    let thrust_dir = Unit::new_unchecked(u);
    Ok(ThrusterHopPlan {
        thrust_dir,
        elevation_rad: u.dot(&up).clamp(-1.0, 1.0).asin(),
        burn_s,
        propellant_kg: burn.mdot * burn_s,
        delta_v_m_s: dv,
        flight_time_s,
        apex_m: o_n + v_n * v_n / (2.0 * g_n),
        predicted_displacement_m: predicted,
        landing_point_m: site.position_m + predicted,
        limited_by,
        terrain_from_body: point_body_z(terrain_from_body, &thrust_dir),
    })
}

/// The inputs of a thruster hop checked; the lander's mass.
fn check_thruster_hop(
    site: &HopSite,
    thruster: &ThrusterParams,
    req: &ThrusterHopRequest,
) -> Result<f64, ControlError> {
    finite_vec("gravity_m_s2", &site.gravity_m_s2)?;
    finite_vec("position_m", &site.position_m)?;
    finite_vec("displacement_m", &req.displacement_m)?;
    positive("escape_speed_m_s", site.escape_speed_m_s)?;
    positive("thrust_n", thruster.thrust_n)?;
    positive("isp_s", thruster.isp_s)?;
    let m0 = positive("mass_kg", req.mass_kg)?;
    non_negative("propellant_left_kg", req.propellant_left_kg)?;
    if req.propellant_left_kg >= m0 {
        return Err(ControlError::BadInput {
            name: "propellant_left_kg",
            value: req.propellant_left_kg,
            reason: "must be less than the mass",
        });
    }
    positive("escape_fraction", req.escape_fraction)?;
    Ok(m0)
}

/// A delta-v capped by the escape speed's fraction and by the propellant left, with the limit
/// that capped it.
fn cap_delta_v(dv: f64, dv_escape: f64, dv_propellant: f64) -> (f64, Option<HopLimit>) {
    if dv > dv_escape && dv_escape <= dv_propellant {
        (dv_escape, Some(HopLimit::EscapeSpeed))
    } else if dv > dv_propellant {
        (dv_propellant, Some(HopLimit::Propellant))
    } else {
        (dv, None)
    }
}

/// The fixed point on the burn's equivalent start point `o` (a finite burn flies as an
/// impulsive launch from `o`).
fn burn_start(
    p: &Vector3<f64>,
    g: &Vector3<f64>,
    up: &Unit<Vector3<f64>>,
    launch: &LaunchAngle,
    burn: &Burn,
    fixed_dv: Option<(f64, Option<HopLimit>)>,
    cap: impl Fn(f64) -> (f64, Option<HopLimit>),
) -> Result<BurnStart, ControlError> {
    let mut o = Vector3::zeros();
    let mut u = Vector3::zeros();
    let mut dv = 0.0;
    let mut limited_by = None;
    for _ in 0..100 {
        let v0 = impulsive_launch(&(p - o), g, up, launch, fixed_dv.map(|(v, _)| v))?;
        u = v0.normalize();
        (dv, limited_by) = match fixed_dv {
            Some(fixed) => fixed,
            None => cap(v0.norm()),
        };
        let t = burn.time_for_delta_v(dv);
        let o_new = u * (burn.distance(t) - dv * t);
        let moved = (o_new - o).norm();
        o = o_new;
        if moved < 1e-13 {
            break;
        }
    }
    Ok(BurnStart { o, u, dv, limited_by })
}

/// A burn's equivalent start point `o`, thrust direction `u`, delta-v and what limited it.
struct BurnStart {
    o: Vector3<f64>,
    u: Vector3<f64>,
    dv: f64,
    limited_by: Option<HopLimit>,
}

/// The attitude nearest `current` whose body `+z` points along `dir` (terrain frame).
pub fn point_body_z(current: &UnitQuaternion<f64>, dir: &Unit<Vector3<f64>>) -> UnitQuaternion<f64> {
    let z = current * Vector3::z();
    let turn = UnitQuaternion::rotation_between(&z, dir).unwrap_or_else(|| {
        // antiparallel: half a turn about the body x axis
        UnitQuaternion::from_axis_angle(&Unit::new_normalize(current * Vector3::x()), std::f64::consts::PI)
    });
    turn * current
}

/// The impulsive launch velocity from the origin to `target` in the uniform field `g`.
///
/// Every trajectory that reaches `target` after time `t` launches with `v0 = target / t - g t / 2`;
/// the launch rule picks `t`.
fn impulsive_launch(
    target: &Vector3<f64>,
    g: &Vector3<f64>,
    up: &Unit<Vector3<f64>>,
    launch: &LaunchAngle,
    fixed_dv: Option<f64>,
) -> Result<Vector3<f64>, ControlError> {
    let v_of_t = |t: f64| target / t - g * (0.5 * t);
    let gg = g.norm_squared();
    let t = match *launch {
        LaunchAngle::MinimumSpeed => (4.0 * target.norm_squared() / gg).sqrt().sqrt(),
        LaunchAngle::Propellant { lofted, .. } => {
            // |target - g t^2/2|^2 = V^2 t^2: a quadratic in t^2
            let speed = fixed_dv.unwrap_or(0.0);
            let b = target.dot(g) + speed * speed;
            let disc = b * b - gg * target.norm_squared();
            if disc < 0.0 || b <= 0.0 {
                return Err(ControlError::OutOfRange {
                    propellant_kg: match *launch {
                        LaunchAngle::Propellant { propellant_kg, .. } => propellant_kg,
                        _ => 0.0,
                    },
                    delta_v_m_s: speed,
                    distance_m: target.norm(),
                });
            }
            let t2 =
                if lofted { (b + disc.sqrt()) * 2.0 / gg } else { 2.0 * target.norm_squared() / (b + disc.sqrt()) };
            t2.sqrt()
        }
        LaunchAngle::ElevationRad(e) => {
            // Elevation of v0 as a function of s = t^2 / 2: tan = (P_n + g_n s) / |P_t - g_t s|.
            let upv = up.into_inner();
            let (p_n, g_n) = (target.dot(&upv), -g.dot(&upv));
            let p_t = target - upv * p_n;
            let g_t = g + upv * g_n;
            let (sin_e, cos_e) = e.sin_cos();
            let f = |s: f64| (p_n + g_n * s) * cos_e - (p_t - g_t * s).norm() * sin_e;
            // past s_peak the elevation falls again (the target is downhill of a steep launch)
            let pg = p_t.dot(&g_t);
            let mut hi = if pg > 0.0 { p_t.norm_squared() / pg } else { (p_t.norm() + p_n.abs()) / g_n };
            if pg <= 0.0 {
                let mut grow = 0;
                while f(hi) < 0.0 && grow < 200 {
                    hi *= 2.0;
                    grow += 1;
                }
            }
            if f(hi) < 0.0 {
                let v = v_of_t((2.0 * hi).sqrt());
                return Err(ControlError::ElevationUnreachable {
                    elevation_deg: e.to_degrees(),
                    max_elevation_deg: (v.dot(&upv) / v.norm()).asin().to_degrees(),
                });
            }
            let mut lo = 0.0;
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if f(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            (2.0 * hi).sqrt()
        }
    };
    Ok(v_of_t(t))
}

/// A constant-thrust burn with a falling mass.
#[derive(Clone, Copy, Debug)]
struct Burn {
    /// Exhaust speed, m/s.
    c: f64,
    /// Mass flow, kg/s.
    mdot: f64,
    /// Mass at ignition, kg.
    m0: f64,
}

impl Burn {
    fn time_for_propellant(&self, propellant_kg: f64) -> f64 {
        propellant_kg / self.mdot
    }

    /// `c ln(m0 / (m0 - mdot t))`.
    fn delta_v(&self, t: f64) -> f64 {
        -self.c * (-self.mdot * t / self.m0).ln_1p()
    }

    fn time_for_delta_v(&self, dv: f64) -> f64 {
        -(self.m0 / self.mdot) * (-dv / self.c).exp_m1()
    }

    /// Distance flown along the thrust by thrust alone in `t`: `int_0^t dv(t') dt'`
    /// `= c tau ((1 - x) ln(1 - x) + x)`, `tau = m0 / mdot`, `x = t / tau`.
    fn distance(&self, t: f64) -> f64 {
        let tau = self.m0 / self.mdot;
        let x = t / tau;
        let f = if x < 1e-3 {
            // sum x^n / (n (n - 1)), n >= 2: the closed form cancels badly for small x
            let mut sum = 0.0;
            let mut xn = x;
            for n in 2..9 {
                xn *= x;
                sum += xn / (n * (n - 1)) as f64;
            }
            sum
        } else {
            (1.0 - x) * (-x).ln_1p() + x
        };
        self.c * tau * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn burn_distance_series_and_closed_form_agree() {
        let b = Burn { c: 3628.0, mdot: 1.2e-5, m0: 1.0 };
        let tau = b.m0 / b.mdot;
        for x in [0.999e-3, 1.001e-3] {
            let t = x * tau;
            // a fine trapezoid of dv(t)
            let n = 20_000;
            let h = t / n as f64;
            let mut s = 0.5 * (b.delta_v(0.0) + b.delta_v(t));
            for k in 1..n {
                s += b.delta_v(k as f64 * h);
            }
            s *= h;
            assert!((b.distance(t) - s).abs() < 1e-9 * s, "{} vs {s}", b.distance(t));
        }
        let t = b.time_for_delta_v(0.07);
        assert!((b.delta_v(t) - 0.07).abs() < 1e-15);
    }

    #[test]
    fn the_burn_attitude_points_body_z_along_the_thrust_by_the_shortest_turn() {
        let cur = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let dir = Unit::new_normalize(Vector3::new(1.0, 0.0, 1.0));
        let q = point_body_z(&cur, &dir);
        assert!((q * Vector3::z() - dir.into_inner()).norm() < 1e-12);
        let turned = (cur.inverse() * q).angle();
        let needed = (cur * Vector3::z()).angle(&dir);
        assert!((turned - needed).abs() < 1e-12);
        let flip = point_body_z(&cur, &Unit::new_normalize(-(cur * Vector3::z())));
        assert!((flip * Vector3::z() + cur * Vector3::z()).norm() < 1e-12);
    }
}
