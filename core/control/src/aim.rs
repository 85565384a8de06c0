//! Thruster hops aimed in the asteroid's rotating frame (issue 20, item 2).
//!
//! # Contract
//! Input: a [`FlightField`] (the lander's onboard model of the body: effective gravity that varies
//! along the path, the frame's spin for the Coriolis term, and the height above its shape
//! model), the uniform-field [`HopSite`] at the start, the thruster, a [`ThrusterHopRequest`] whose
//! displacement is the *target* in the tangent plane, and the lander's current attitude. Output:
//! an [`AimedHop`], the uniform-field plan of the aim point that lands on the target in the
//! field, with the landing point [`fly`] predicts for it.
//!
//! # Method
//! A shooting method. [`fly`] is the forward model: from the start point at rest, the burn (constant
//! thrust along the planned direction, the mass falling as propellant burns) and the coast, with
//! `a = g_eff(p) - 2 w x v + F/m` (`g_eff` gravity plus centrifugal), integrated by classical
//! Runge-Kutta (steps of at most 0.1 s in the burn, which ends on a step, and 2 s in the coast), to
//! the first time a contact point comes down to the surface ([`FlightField::clearance_m`]: the
//! spike tips in the attitude the lander lands in), located by regula falsi (Illinois) on the
//! step's cubic Hermite interpolant. The unknown is the aim point `A` in the tangent plane: the
//! uniform-field planner ([`plan_thruster_hop`]) turns `A` into a thrust direction and burn, and
//! [`fly`] into a landing point `L(A)`. Newton's method on `P (L(A) - T) = 0` (`P` the
//! projection on the tangent plane, `T` the target) starts at `A = T`, with the Jacobian by
//! forward differences at the first iterate and Broyden's update after; it stops when the miss
//! is below [`AIM_TOLERANCE_M`] (a millimetre: far below the 5 cm the aim is judged by) or after
//! [`AIM_ITERATIONS`]. A capped plan (escape speed or propellant) cannot reach further: it is
//! flown as capped and its predicted landing reported.
//!
//! The lander has usually moved by the time it can burn: turning to the burn attitude on its
//! spikes pivots it about the spikes that stay down, and the pivot throws it off the ground at a
//! few millimetres per second, in a direction set by how its box stands to the hop. So once it is
//! on the attitude, the onboard software aims again from where it is and how it moves (the same
//! shooting, from the measured position and velocity) and turns to the new attitude, free in the
//! air, until the two agree within the burn tolerance; and [`trim_burn`] re-solves the burn time
//! at ignition from the measured state and the thrust axis actually held (secant method), so that
//! the flight lands at the target's range along the hop.

use nalgebra::{Matrix2, Unit, UnitQuaternion, Vector2, Vector3};

use crate::error::ControlError;
use crate::hop::{plan_thruster_hop, HopSite, ThrusterHopPlan, ThrusterHopRequest};
use crate::params::ThrusterParams;

/// The miss below which the aim is converged, m.
pub const AIM_TOLERANCE_M: f64 = 1e-3;
/// The most Newton iterations of an aim.
pub const AIM_ITERATIONS: usize = 12;
/// Largest Runge-Kutta step during the burn, s.
const BURN_STEP_S: f64 = 0.1;
/// Runge-Kutta step during the coast, s.
const COAST_STEP_S: f64 = 2.0;
/// A flight that has not landed after this long is lost (escaped or in orbit), s.
const MAX_FLIGHT_S: f64 = 20_000.0;

/// The onboard model of the body a hop flies over, in the frame the hop is planned in (the
/// frame's origin anywhere: the model applies the centrifugal term about its own spin axis).
pub trait FlightField {
    /// Gravity plus the centrifugal acceleration of the frame's spin at `p`, m/s^2.
    fn effective_gravity(&self, p: &Vector3<f64>) -> Vector3<f64>;
    /// The frame's angular velocity relative to inertial space, rad/s (the Coriolis term).
    fn spin(&self) -> Vector3<f64>;
    /// Signed height of the centre of mass at `p` above the surface, m (negative inside), or a
    /// lower bound of it where it is more than [`FlightField::reach_m`] plus a centimetre.
    fn height_m(&self, p: &Vector3<f64>) -> f64;
    /// How far the lander's lowest contact point is above the surface with its centre of mass at
    /// `p`, m: the flight lands when it reaches 0.
    fn clearance_m(&self, p: &Vector3<f64>) -> f64;
    /// The farthest contact point from the centre of mass, m: the clearance is at least
    /// `height_m - reach_m` (so it need not be computed high above the ground).
    fn reach_m(&self) -> f64;
}

/// A lander about to fire: its centre of mass, velocity relative to the frame, mass, thrust axis
/// and the burn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Launch {
    pub position_m: Vector3<f64>,
    pub velocity_m_s: Vector3<f64>,
    pub mass_kg: f64,
    pub thrust_dir: Unit<Vector3<f64>>,
    pub burn_s: f64,
}

/// Where and when a flight comes down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    /// Centre of mass at touchdown, m.
    pub point_m: Vector3<f64>,
    /// Velocity at touchdown, m/s.
    pub velocity_m_s: Vector3<f64>,
    /// Time from ignition, s.
    pub time_s: f64,
    /// Highest point above the plane through the start normal to the effective gravity there, m.
    pub apex_m: f64,
}

/// The landing of `launch` in `field`: the first time after lift-off that a contact point comes
/// down to the surface ([`FlightField::clearance_m`] 0; `None`: no landing within 20,000 s).
pub fn fly(field: &dyn FlightField, thruster: &ThrusterParams, launch: &Launch) -> Option<Landing> {
    let w = field.spin();
    let mdot = thruster.mass_flow_kg_s();
    // burn steps end at burnout, so a step is all burn or all coast
    let burn_accel = |t: f64, p: &Vector3<f64>, v: &Vector3<f64>| {
        field.effective_gravity(p) - 2.0 * w.cross(v)
            + launch.thrust_dir.as_ref() * (thruster.thrust_n / (launch.mass_kg - mdot * t))
    };
    let coast_accel = |_: f64, p: &Vector3<f64>, v: &Vector3<f64>| field.effective_gravity(p) - 2.0 * w.cross(v);
    let (mut t, mut p, mut v) = (0.0, launch.position_m, launch.velocity_m_s);
    let reach = field.reach_m();
    // the clearance, or a lower bound of it above 1 cm
    let clearance = |p: &Vector3<f64>, h: f64| if h - reach > 0.01 { h - reach } else { field.clearance_m(p) };
    let h = field.height_m(&p);
    let up = -field.effective_gravity(&p).normalize();
    let mut apex = 0.0f64;
    // a touchdown counts once the lander has been clear of the ground (it starts on it)
    const CLEAR_M: f64 = 1e-3;
    let mut lifted = clearance(&p, h) > CLEAR_M;
    while t < MAX_FLIGHT_S {
        let burning = t < launch.burn_s;
        let (dt, (p1, v1)) = if burning {
            let dt = BURN_STEP_S.min(launch.burn_s - t);
            (dt, rk4(&burn_accel, t, &p, &v, dt))
        } else {
            (COAST_STEP_S, rk4(&coast_accel, t, &p, &v, COAST_STEP_S))
        };
        let h1 = field.height_m(&p1);
        apex = apex.max((p1 - launch.position_m).dot(&up));
        let c1 = clearance(&p1, h1);
        if lifted && c1 <= 0.0 {
            let s = touchdown(field, (&p, &v), (&p1, &v1), dt);
            let (pt, vt) = hermite(&p, &v, &p1, &v1, dt, s);
            return Some(Landing { point_m: pt, velocity_m_s: vt, time_s: t + s * dt, apex_m: apex });
        }
        lifted |= c1 > CLEAR_M;
        (t, p, v) = (t + dt, p1, v1);
    }
    None
}

/// One classical Runge-Kutta step of `x'' = a(t, x, x')`.
fn rk4(
    a: &impl Fn(f64, &Vector3<f64>, &Vector3<f64>) -> Vector3<f64>,
    t: f64,
    p: &Vector3<f64>,
    v: &Vector3<f64>,
    dt: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let half = 0.5 * dt;
    let (k1p, k1v) = (*v, a(t, p, v));
    let (k2p, k2v) = (v + k1v * half, a(t + half, &(p + k1p * half), &(v + k1v * half)));
    let (k3p, k3v) = (v + k2v * half, a(t + half, &(p + k2p * half), &(v + k2v * half)));
    let (k4p, k4v) = (v + k3v * dt, a(t + dt, &(p + k3p * dt), &(v + k3v * dt)));
    (p + (k1p + 2.0 * k2p + 2.0 * k3p + k4p) * (dt / 6.0), v + (k1v + 2.0 * k2v + 2.0 * k3v + k4v) * (dt / 6.0))
}

/// The cubic Hermite interpolant of a step (positions and velocities at both ends) at fraction
/// `s`, position and velocity.
fn hermite(
    p0: &Vector3<f64>,
    v0: &Vector3<f64>,
    p1: &Vector3<f64>,
    v1: &Vector3<f64>,
    dt: f64,
    s: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let (s2, s3) = (s * s, s * s * s);
    let p = p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + v0 * (dt * (s3 - 2.0 * s2 + s))
        + p1 * (-2.0 * s3 + 3.0 * s2)
        + v1 * (dt * (s3 - s2));
    let v = (p0 * (6.0 * s2 - 6.0 * s) + p1 * (6.0 * s - 6.0 * s2)) / dt
        + v0 * (3.0 * s2 - 4.0 * s + 1.0)
        + v1 * (3.0 * s2 - 2.0 * s);
    (p, v)
}

/// The fraction of the step at which the interpolated path's clearance comes down to 0: the
/// Illinois variant of regula falsi (the step's start is above, its end not), to 1e-9 m.
fn touchdown(
    field: &dyn FlightField,
    start: (&Vector3<f64>, &Vector3<f64>),
    end: (&Vector3<f64>, &Vector3<f64>),
    dt: f64,
) -> f64 {
    let (p0, v0) = start;
    let (p1, v1) = end;
    let f = |s: f64| field.clearance_m(&hermite(p0, v0, p1, v1, dt, s).0);
    let (mut lo, mut hi) = (0.0, 1.0);
    let (mut f_lo, mut f_hi) = (f(lo), f(hi));
    if f_lo <= 0.0 {
        return 0.0;
    }
    let mut side = 0i8;
    for _ in 0..60 {
        let s = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        let fs = f(s);
        if fs.abs() < 1e-9 || hi - lo < 1e-12 {
            return if fs <= 0.0 { s } else { hi.min(s + 1e-12) };
        }
        if fs > 0.0 {
            (lo, f_lo) = (s, fs);
            if side == 1 {
                f_hi *= 0.5;
            }
            side = 1;
        } else {
            (hi, f_hi) = (s, fs);
            if side == -1 {
                f_lo *= 0.5;
            }
            side = -1;
        }
    }
    hi
}

/// Where a previous aim of the same hop ended: the aim point's offset from the target and the
/// Jacobian of the landing point by the aim point (tangent plane: along the hop, then across
/// it), to start a re-aim from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AimWarmStart {
    pub aim_offset_m: Vector3<f64>,
    pub jacobian: Matrix2<f64>,
}

/// A hop aimed in the field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AimedHop {
    /// The uniform-field plan of the aim point; its `landing_point_m` and
    /// `predicted_displacement_m` are the landing [`fly`] predicts, its `flight_time_s` and
    /// `apex_m` those of that flight.
    pub plan: ThrusterHopPlan,
    /// Where the uniform-field planner would have landed the same request (its own prediction).
    pub uniform_landing_m: Vector3<f64>,
    /// The aim point relative to the start, tangent plane, m.
    pub aim_m: Vector3<f64>,
    /// Distance from the predicted landing to the target in the tangent plane, m.
    pub miss_m: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// What a re-aim of this hop starts from (`None` when the aim did not iterate).
    pub warm: Option<AimWarmStart>,
}

/// Aims the thruster hop of `req` (its displacement is the target) in `field`: see the module
/// docs. `velocity_m_s` is the lander's velocity now (zero at rest; a lander re-aiming after its
/// turn threw it off the ground moves); `warm`, a previous aim of the same hop to start from (its
/// aim offset and Jacobian instead of the target and a finite-difference Jacobian).
#[allow(clippy::too_many_arguments)]
pub fn aim_thruster_hop(
    field: &dyn FlightField,
    site: &HopSite,
    velocity_m_s: &Vector3<f64>,
    thruster: &ThrusterParams,
    req: &ThrusterHopRequest,
    terrain_from_body: &UnitQuaternion<f64>,
    warm: Option<&AimWarmStart>,
) -> Result<AimedHop, ControlError> {
    let up = site.up.into_inner();
    let target = req.displacement_m - up * req.displacement_m.dot(&up);
    let e1 = Unit::new_normalize(target);
    let e2 = up.cross(&e1);
    let to2 = |d: &Vector3<f64>| Vector2::new(d.dot(&e1), d.dot(&e2));
    let to3 = |a: &Vector2<f64>| e1.as_ref() * a.x + e2 * a.y;
    // the landing of aim `a` (tangent-plane coordinates) relative to the start, and its plan
    let shoot = |a: &Vector2<f64>| -> Result<(Vector2<f64>, ThrusterHopPlan, Landing), ControlError> {
        let plan = plan_thruster_hop(
            site,
            thruster,
            &ThrusterHopRequest { displacement_m: to3(a), ..*req },
            terrain_from_body,
        )?;
        let launch = Launch {
            position_m: site.position_m,
            velocity_m_s: *velocity_m_s,
            mass_kg: req.mass_kg,
            thrust_dir: plan.thrust_dir,
            burn_s: plan.burn_s,
        };
        let landing = fly(field, thruster, &launch).ok_or(ControlError::NoLanding { burn_s: plan.burn_s })?;
        Ok((to2(&(landing.point_m - site.position_m)), plan, landing))
    };
    let t2 = to2(&target);
    // the uniform planner's own prediction of the request, for the record
    let uniform_landing_m = plan_thruster_hop(site, thruster, req, terrain_from_body)?.landing_point_m;
    let start = t2 + warm.map_or(Vector2::zeros(), |w| to2(&w.aim_offset_m));
    let (first_l, first_plan, first_landing) = shoot(&start)?;
    let mut best = (start, first_l, first_plan, first_landing);
    let mut iterations = 0;
    let mut jac = warm.map(|w| w.jacobian);
    if first_plan.limited_by.is_none() {
        let (mut a, mut l) = (start, first_l);
        while (l - t2).norm() > AIM_TOLERANCE_M && iterations < AIM_ITERATIONS {
            iterations += 1;
            let j = match jac {
                Some(j) => j,
                None => {
                    let d = 1e-3 * t2.norm().max(1.0);
                    let mut j = Matrix2::zeros();
                    for k in 0..2 {
                        let mut step = Vector2::zeros();
                        step[k] = d;
                        // a shot that does not come down ends the search with the best so far
                        let Ok((lp, ..)) = shoot(&(a + step)) else { break };
                        j.set_column(k, &((lp - l) / d));
                    }
                    j
                }
            };
            let Some(inv) = j.try_inverse() else { break };
            let da = -(inv * (l - t2));
            let Ok((l_new, plan, landing)) = shoot(&(a + da)) else { break };
            // Broyden's update of the Jacobian with the step just taken
            let dl = l_new - l;
            let n2 = da.norm_squared();
            jac = Some(if n2 > 0.0 { j + (dl - j * da) * da.transpose() / n2 } else { j });
            (a, l) = (a + da, l_new);
            if (l - t2).norm() < (best.1 - t2).norm() {
                best = (a, l, plan, landing);
            }
            if plan.limited_by.is_some() {
                break;
            }
        }
    }
    let (a, l, mut plan, landing) = best;
    plan.predicted_displacement_m = landing.point_m - site.position_m;
    plan.landing_point_m = landing.point_m;
    plan.flight_time_s = landing.time_s;
    plan.apex_m = landing.apex_m;
    let warm = jac.map(|jacobian| AimWarmStart { aim_offset_m: to3(&(a - t2)), jacobian });
    Ok(AimedHop { plan, uniform_landing_m, aim_m: to3(&a), miss_m: (l - t2).norm(), iterations, warm })
}

/// The burn time that lands a burn fired now (`launch`, with the planned burn in `burn_s`) at the
/// target's range along `along` (a unit vector of the tangent plane, the hop's direction), by the
/// secant method from the planned time; the planned time when no better one is found. At most
/// `max_burn_s` (the propellant left).
pub fn trim_burn(
    field: &dyn FlightField,
    thruster: &ThrusterParams,
    launch: &Launch,
    target_m: &Vector3<f64>,
    along: &Unit<Vector3<f64>>,
    max_burn_s: f64,
) -> f64 {
    let miss =
        |burn_s: f64| fly(field, thruster, &Launch { burn_s, ..*launch }).map(|l| (l.point_m - target_m).dot(along));
    let planned = launch.burn_s;
    let Some(m0) = miss(planned) else { return planned };
    let (mut t0, mut f0) = (planned, m0);
    let mut t1 = (planned * if m0 > 0.0 { 0.99 } else { 1.01 }).min(max_burn_s);
    let Some(mut f1) = miss(t1) else { return planned };
    let mut best = if f1.abs() < f0.abs() { (t1, f1) } else { (t0, f0) };
    for _ in 0..8 {
        if best.1.abs() < 0.1 * AIM_TOLERANCE_M || f1 == f0 {
            break;
        }
        let lo = (0.5 * planned).min(max_burn_s);
        let t2 = (t1 - f1 * (t1 - t0) / (f1 - f0)).clamp(lo, (1.5 * planned).min(max_burn_s).max(lo));
        if !t2.is_finite() {
            break;
        }
        let Some(f2) = miss(t2) else { break };
        (t0, f0, t1, f1) = (t1, f1, t2, f2);
        if f2.abs() < best.1.abs() {
            best = (t2, f2);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plate `z = 0` with uniform gravity, optionally spinning about `z` through the origin.
    struct Plate {
        g: f64,
        w: f64,
    }

    impl FlightField for Plate {
        fn effective_gravity(&self, p: &Vector3<f64>) -> Vector3<f64> {
            // centrifugal about the z axis through the origin
            Vector3::new(self.w * self.w * p.x, self.w * self.w * p.y, -self.g)
        }
        fn spin(&self) -> Vector3<f64> {
            Vector3::new(0.0, 0.0, self.w)
        }
        fn height_m(&self, p: &Vector3<f64>) -> f64 {
            p.z
        }
        /// a lander whose centre of mass stands 5 cm above its lowest point
        fn clearance_m(&self, p: &Vector3<f64>) -> f64 {
            p.z - 0.05
        }
        fn reach_m(&self) -> f64 {
            0.05
        }
    }

    fn site(g: f64) -> HopSite {
        HopSite {
            gravity_m_s2: Vector3::new(0.0, 0.0, -g),
            up: Vector3::z_axis(),
            position_m: Vector3::new(0.0, 0.0, 0.05),
            escape_speed_m_s: 1.0,
        }
    }

    #[test]
    fn in_a_uniform_field_the_flight_lands_where_the_uniform_planner_says() {
        let (s, thr) = (site(1e-3), ThrusterParams::default());
        let req = ThrusterHopRequest::new(Vector3::new(3.8, 0.0, 0.0), 1.0, 50e-6);
        let plan = plan_thruster_hop(&s, &thr, &req, &UnitQuaternion::identity()).unwrap();
        let launch = Launch {
            position_m: s.position_m,
            velocity_m_s: Vector3::zeros(),
            mass_kg: 1.0,
            thrust_dir: plan.thrust_dir,
            burn_s: plan.burn_s,
        };
        let l = fly(&Plate { g: 1e-3, w: 0.0 }, &thr, &launch).unwrap();
        // the uniform planner's finite burn is exact in a uniform field: RK4 agrees to 1e-9 m
        assert!((l.point_m - plan.landing_point_m).norm() < 1e-9, "{:?} vs {:?}", l.point_m, plan.landing_point_m);
        assert!((l.time_s - plan.flight_time_s).abs() < 1e-6);
        assert!((l.apex_m - plan.apex_m).abs() < 1e-3, "apex {} vs {}", l.apex_m, plan.apex_m);
    }

    #[test]
    fn the_aim_corrects_coriolis_and_centrifugal_drift() {
        // a fast spin: Coriolis 2 w v of the hop's order of g
        let field = Plate { g: 1e-4, w: 3e-3 };
        let (s, thr) = (site(1e-4), ThrusterParams::default());
        let req = ThrusterHopRequest::new(Vector3::new(4.0, 0.0, 0.0), 1.0, 50e-6);
        let q = UnitQuaternion::identity();
        let aimed = aim_thruster_hop(&field, &s, &Vector3::zeros(), &thr, &req, &q, None).unwrap();
        let target = s.position_m + Vector3::new(4.0, 0.0, 0.0);
        // the uniform plan misses by metres, the aimed one lands within the tolerance
        let launch = |p: &ThrusterHopPlan| Launch {
            position_m: s.position_m,
            velocity_m_s: Vector3::zeros(),
            mass_kg: 1.0,
            thrust_dir: p.thrust_dir,
            burn_s: p.burn_s,
        };
        let uniform = plan_thruster_hop(&s, &thr, &req, &q).unwrap();
        let naive = fly(&field, &thr, &launch(&uniform)).unwrap();
        let flown = fly(&field, &thr, &launch(&aimed.plan)).unwrap();
        let miss = |p: Vector3<f64>| (p - target).xy().norm();
        assert!(miss(naive.point_m) > 0.5, "the uniform plan misses by {} m", miss(naive.point_m));
        assert!(miss(flown.point_m) < AIM_TOLERANCE_M, "aimed miss {} m", miss(flown.point_m));
        assert_eq!(flown.point_m, aimed.plan.landing_point_m);
        assert!(aimed.iterations <= 6, "{} iterations", aimed.iterations);
    }

    #[test]
    fn the_burn_trim_cancels_a_throw_along_the_hop() {
        let field = Plate { g: 1e-3, w: 0.0 };
        let (s, thr) = (site(1e-3), ThrusterParams::default());
        let req = ThrusterHopRequest::new(Vector3::new(3.8, 0.0, 0.0), 1.0, 50e-6);
        let plan = plan_thruster_hop(&s, &thr, &req, &UnitQuaternion::identity()).unwrap();
        // thrown 2 mm/s along the hop before the burn starts
        let launch = Launch {
            position_m: s.position_m + Vector3::new(0.05, 0.0, 0.03),
            velocity_m_s: Vector3::new(2e-3, 0.0, 5e-4),
            mass_kg: 1.0,
            thrust_dir: plan.thrust_dir,
            burn_s: plan.burn_s,
        };
        let target = s.position_m + Vector3::new(3.8, 0.0, 0.0);
        let untrimmed = fly(&field, &thr, &launch).unwrap();
        assert!((untrimmed.point_m.x - target.x).abs() > 0.2, "{}", untrimmed.point_m.x);
        let burn_s = trim_burn(&field, &thr, &launch, &target, &Vector3::x_axis(), 10.0);
        let trimmed = fly(&field, &thr, &Launch { burn_s, ..launch }).unwrap();
        assert!((trimmed.point_m.x - target.x).abs() < 1e-4, "{}", trimmed.point_m.x);
        assert!(burn_s < plan.burn_s);
    }
}
