//! Settling, sleeping, placement and energy bookkeeping.
//!
//! At rest: for `sleep.rest_time_s` the actuation was idle ([`Actuation::is_idle`]), at least 3
//! contact points touched and none slid, the centre of mass moved slower than
//! `sleep.linear_speed_m_s` and the body turned (relative to the terrain) slower than
//! `sleep.angular_speed_rad_s`. With `sleep.enabled` a lander at rest falls asleep: its velocity
//! and relative rate are zeroed (it co-rotates with the terrain), the report of its last step
//! (with the accelerometer reading of a body at rest, `-effective gravity`) is cached, and
//! [`crate::step`] returns that report without integrating until a non-idle actuation (ground
//! shaking included) or [`LanderState::wake`] wakes it. Wheels may keep turning while asleep (a
//! coasting wheel applies no torque; the gyroscopic torque from the terrain's slow spin is carried
//! by the contacts).
//!
//! [`rest_on`] places a lander upright on the surface below a point and lets it settle.

use hopswarm_terrain::Terrain;
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};

use crate::integrate::{step, StepReport};
use crate::params::{LanderParams, CONTACT_POINT_COUNT, SPIKE_COUNT};
use crate::state::{Actuation, LanderState};

/// A braked wheel slower than this (rad/s) counts as held, not as actuation.
pub const HELD_WHEEL_RAD_S: f64 = 1e-6;

/// Whether the lander has been at rest for `sleep.rest_time_s` (see the module docs).
pub fn is_at_rest(state: &LanderState, params: &LanderParams) -> bool {
    state.sleep.asleep || state.sleep.still_s >= params.sleep.rest_time_s
}

fn idle_for_rest(act: &Actuation, state: &LanderState) -> bool {
    let mut a = *act;
    // another lander leaning on this one holds it like the ground does
    a.external_force_n = [0.0; 3];
    a.external_torque_n_m = [0.0; 3];
    for k in 0..3 {
        if a.brake[k] && state.wheel_speed_rad_s[k].abs() <= HELD_WHEEL_RAD_S {
            a.brake[k] = false;
            a.wheel_torque_nm[k] = 0.0;
        }
    }
    a.is_idle(state)
}

/// Settling bookkeeping after an integrated step (called by [`crate::step`]).
pub(crate) fn update_rest(
    state: &mut LanderState,
    params: &LanderParams,
    act: &Actuation,
    terrain: &dyn Terrain,
    dt_s: f64,
    report: &mut StepReport,
) {
    let s = &params.sleep;
    let still = idle_for_rest(act, state)
        && report.contacts_touching >= 3
        && report.contacts_sliding == 0
        && state.vel_m_s.norm() < s.linear_speed_m_s
        && state.omega_body_rad_s.norm() < s.angular_speed_rad_s;
    state.sleep.still_s = if still { state.sleep.still_s + dt_s } else { 0.0 };
    report.at_rest = state.sleep.still_s >= s.rest_time_s;
    if report.at_rest && s.enabled {
        state.sleep.asleep = true;
        state.vel_m_s = Vector3::zeros();
        state.omega_body_rad_s = Vector3::zeros();
        for k in 0..3 {
            if act.brake[k] {
                state.wheel_speed_rad_s[k] = 0.0;
            }
        }
        let mut cached = *report;
        cached.asleep = true;
        cached.substeps_run = 0;
        cached.propellant_used_kg = 0.0;
        cached.wheel_energy_j = 0.0;
        cached.specific_force_body_m_s2 =
            -state.terrain_from_body.inverse_transform_vector(&terrain.effective_gravity(&state.pos_m));
        cached.gyro_body_rad_s = state.terrain_from_body.inverse_transform_vector(&terrain.spin());
        cached.touched_during_step = report.contacts_touching > 0;
        state.sleep.cached = cached;
    }
}

/// The report of a step spent asleep.
pub(crate) fn sleeping_report(state: &LanderState, _params: &LanderParams, _terrain: &dyn Terrain) -> StepReport {
    state.sleep.cached
}

/// Places a lander upright on the surface nearest to `above_m` and lets it settle.
///
/// Probes the surface nearest `above_m` (any point above the intended site; for `flat`,
/// `(x, y, anything)`), aligns body +z with the outward normal there, turns the lander by
/// `heading_rad` about that normal, puts the centre of mass so that the four bottom spike tips
/// sit at the static spring compression for the local effective gravity, then integrates with
/// idle actuation (10 ms steps of 1 ms substeps) until the lander is at rest or 120 s have passed.
/// Where the surface under the spikes curves up (a crater bowl, a valley between faces), the
/// lander is first lifted along the normal until no contact point is deeper than that static
/// compression. On a flat plate the lander is at rest after `sleep.rest_time_s`. Returns `None`
/// when the terrain reports no surface within 1e6 m of `above_m`.
pub fn rest_on(
    terrain: &dyn Terrain,
    above_m: &Point3<f64>,
    heading_rad: f64,
    params: &LanderParams,
) -> Option<LanderState> {
    let probe = terrain.probe(above_m, 1e6)?;
    let n = probe.normal;
    let align = UnitQuaternion::rotation_between(&Vector3::z(), &n)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let q = UnitQuaternion::from_axis_angle(&n, heading_rad) * align;
    let mut state = LanderState::new(params, probe.point, q);
    let m = state.mass_kg(params);
    let g_n = (-terrain.effective_gravity(&probe.point).dot(&n)).max(0.0);
    let compression = m * g_n / (4.0 * params.contact.normal_stiffness_n_per_m);
    state.pos_m = probe.point + n.into_inner() * (params.bottom_tip_depth_m() - compression);
    // On a curved patch (a crater bowl) the tips away from the probe point sit deeper than the
    // static compression: lift the lander by the excess, or the springs would throw it (1 mm of
    // excess at 1.3e-4 m/s^2 is a hop of tens of metres). Plane patches need no lift (rounding
    // only, below the threshold), so their placements are unchanged.
    for _ in 0..3 {
        let excess = deepest_contact_m(terrain, &state, params) - compression;
        if excess.is_nan() || excess <= PLACEMENT_LIFT_THRESHOLD_M {
            break;
        }
        state.pos_m += n.into_inner() * excess;
    }
    settle(&mut state, params, terrain, 120.0);
    Some(state)
}

/// Placement lifts smaller than this are not applied, m: far below any spring compression that
/// matters (the static compression at 1.3e-4 m/s^2 is 6.5e-9 m) and far above rounding.
const PLACEMENT_LIFT_THRESHOLD_M: f64 = 1e-9;

/// The deepest penetration of any contact point of `state` (0 when none touches), m.
pub fn deepest_contact_m(terrain: &dyn Terrain, state: &LanderState, params: &LanderParams) -> f64 {
    (0..CONTACT_POINT_COUNT)
        .filter_map(|i| {
            let p = state.pos_m + state.terrain_from_body.transform_vector(&params.contact_point_body_m(i));
            terrain.probe(&p, 0.0).map(|s| -s.distance_m)
        })
        .fold(0.0, f64::max)
}

/// Integrates `state` with idle actuation (10 ms steps of 1 ms substeps) until it is at rest or
/// `max_time_s` passed; returns whether it came to rest.
pub fn settle(state: &mut LanderState, params: &LanderParams, terrain: &dyn Terrain, max_time_s: f64) -> bool {
    let mut t = 0.0;
    while t < max_time_s {
        let r = step(state, params, &Actuation::IDLE, terrain, 0.01, 10);
        if r.at_rest {
            return true;
        }
        t += 0.01;
    }
    is_at_rest(state, params)
}

/// Energy of a lander, J (see [`energy`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Energy {
    /// Translational (relative to the terrain frame) plus rotational kinetic energy of the body
    /// (inertial rate) and the three rotors.
    pub kinetic_j: f64,
    /// Gravitational potential energy `-m U(p)` (the terrain's potential), minus the centrifugal
    /// term `m |w x p|^2 / 2` on a spinning terrain.
    pub potential_j: f64,
    /// Elastic energy stored in the contact springs (normal `k (d - p)^2 / 2` beyond the
    /// dent `p`, tangential `k_t s^2 / 2`).
    pub contact_spring_j: f64,
}

impl Energy {
    /// Sum of the three parts.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.potential_j + self.contact_spring_j
    }
}

/// Mechanical energy of the lander (exactly conserved by the continuous model on a non-rotating
/// terrain without actuation, friction sliding or damping).
pub fn energy(state: &LanderState, params: &LanderParams, terrain: &dyn Terrain) -> Energy {
    let m = state.mass_kg(params);
    let r = &state.terrain_from_body;
    let w = terrain.spin();
    let omega_i = state.omega_body_rad_s + r.inverse_transform_vector(&w);
    let i_s = params.body_inertia_kg_m2;
    let i_r = params.wheel_inertia_kg_m2();
    let mut rotor = 0.0;
    for k in 0..3 {
        let a = omega_i[k] + state.wheel_speed_rad_s[k];
        rotor += 0.5 * i_r * a * a;
    }
    let kinetic_j = 0.5 * m * state.vel_m_s.norm_squared() + 0.5 * i_s * omega_i.norm_squared() + rotor;
    let potential_j =
        -m * terrain.gravity(&state.pos_m).potential - 0.5 * m * w.cross(&state.pos_m.coords).norm_squared();
    let c = &params.contact;
    let mut spring = 0.0;
    for i in 0..CONTACT_POINT_COUNT {
        let p = state.pos_m + r.transform_vector(&params.contact_point_body_m(i));
        if let Some(s) = terrain.probe(&p, 0.01) {
            let elastic = -s.distance_m - state.contacts[i].set_m;
            if s.distance_m < 0.0 && elastic > 0.0 {
                spring += 0.5 * c.normal_stiffness_n_per_m * elastic * elastic;
                if let Some(a) = state.contacts[i].anchor_m {
                    let n: &Unit<Vector3<f64>> = &s.normal;
                    let d = s.point - a;
                    let t = d - n.into_inner() * d.dot(n);
                    spring += 0.5 * c.tangential_stiffness_n_per_m * t.norm_squared();
                }
            }
        }
    }
    Energy { kinetic_j, potential_j, contact_spring_j: spring }
}

/// Total angular momentum (body + rotors) about the centre of mass, in terrain-frame coordinates
/// (inertial rates), kg m^2/s.
pub fn angular_momentum_com(state: &LanderState, params: &LanderParams, terrain: &dyn Terrain) -> Vector3<f64> {
    let r = &state.terrain_from_body;
    let omega_i = state.omega_body_rad_s + r.inverse_transform_vector(&terrain.spin());
    let rotor = (omega_i + Vector3::from(state.wheel_speed_rad_s)) * params.wheel_inertia_kg_m2();
    r.transform_vector(&(omega_i * params.body_inertia_kg_m2 + rotor))
}

/// Number of spikes touching in a report.
pub fn spikes_touching(report: &StepReport) -> usize {
    report.spikes[..SPIKE_COUNT].iter().filter(|s| s.touching).count()
}
