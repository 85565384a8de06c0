//! Penalty contact with stick-slip Coulomb friction at one point (a spike tip or a hull point).
//!
//! Normal: a spring-damper on the penetration depth `d = -distance` along the surface's outward
//! normal `n`, `F_n = max(0, k_n (d - p) - c_n v.n)` beyond the dent `p` the ground keeps: it
//! never pulls (no glue) and its damper only acts while the spring is compressed, so contact can
//! only remove energy in continuous time. With [`NormalLaw::SpringDamper`] the ground is elastic
//! and `p` stays 0. With [`NormalLaw::Regolith`] the spring force is capped by the ground's
//! virgin loading curve `F_b(d) = min(k_n d, F_y + k_h (d - F_y / k_n))` (elastic up to the yield
//! force `F_y`, then flowing with the hardening slope `k_h`); where the cap binds, the dent
//! deepens to `p = d - F_b(d) / k_n`, so the ground unloads and reloads elastically from it.
//! Loading past the yield dissipates the area between the two curves; a drop's restitution
//! without the damper is `e^2 = r + (1 - r) (v_y / v)^2` with `r = k_h / k_n` and
//! `v_y = F_y / sqrt(m k_n)` (one point carrying mass `m`).
//!
//! Tangential (a bristle model that truly sticks): when a point first touches, it leaves an anchor
//! on the surface; the friction force is a spring-damper towards the anchor in the tangent plane,
//! `F_t = -k_t s_t - c_t v_t`. While `|F_t| <= mu F_n` the point sticks (a resting lander holds its
//! place: a constant tangential load gives a constant, tiny spring offset `|F_t| / k_t`, not creep).
//! Beyond it the point slides: the force is capped at `mu F_n` along the trial force and the anchor
//! is pulled along so that the spring's stretch is at most `mu F_n / k_t` (it never grows while
//! sliding, so sliding cannot store energy). Leaving the surface forgets the anchor.

use hopswarm_terrain::{SurfaceProbe, Terrain};
use nalgebra::{Point3, Vector3};

use crate::params::{ContactParams, NormalLaw};
use crate::state::ContactMemory;

/// What one contact point did in one substep.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PointContact {
    /// Penetration depth below the undisturbed surface, m (0 off the surface; it can be > 0 while
    /// not touching, inside the dent the ground kept).
    pub penetration_m: f64,
    /// Force on the lander at the point, terrain frame, N.
    pub force_n: Vector3<f64>,
    /// Normal force magnitude, N.
    pub normal_force_n: f64,
    /// Pressing on the ground (penetration beyond the dent the ground kept).
    pub touching: bool,
    /// The friction force hit the Coulomb limit (sliding).
    pub sliding: bool,
}

/// Contact force at point `p_m` moving at `v_m_s` (both terrain frame), updating its friction
/// memory. `probe_margin_m` is passed to [`Terrain::probe`].
pub fn point_contact(
    terrain: &dyn Terrain,
    params: &ContactParams,
    memory: &mut ContactMemory,
    p_m: &Point3<f64>,
    v_m_s: &Vector3<f64>,
    probe_margin_m: f64,
) -> PointContact {
    point_contact_probed(terrain.probe(p_m, probe_margin_m), params, memory, v_m_s)
}

/// [`point_contact`] given the point's probe (`terrain.probe(p_m, margin)`, or an equal answer
/// from a local plane, or a probe of another body in that body's frame) and its velocity (relative
/// to the surface probed, in the probe's frame).
#[inline]
pub fn point_contact_probed(
    probe: Option<SurfaceProbe>,
    params: &ContactParams,
    memory: &mut ContactMemory,
    v_m_s: &Vector3<f64>,
) -> PointContact {
    let probe = match probe {
        Some(s) if s.distance_m < 0.0 => s,
        _ => {
            memory.forget();
            return PointContact::default();
        }
    };
    let depth = -probe.distance_m;
    let k = params.normal_stiffness_n_per_m;
    let mut spring = k * (depth - memory.set_m);
    if let NormalLaw::Regolith { yield_force_n, hardening_n_per_m } = params.law {
        let virgin = (yield_force_n + hardening_n_per_m * (depth - yield_force_n / k)).min(k * depth);
        if spring > virgin {
            memory.set_m = depth - virgin / k;
            spring = virgin;
        }
    }
    if spring <= 0.0 {
        // inside the dent, not pressing: no force, and the bristle starts afresh when it does
        memory.anchor_m = None;
        return PointContact { penetration_m: depth, ..PointContact::default() };
    }
    let n = probe.normal.into_inner();
    let vn = v_m_s.dot(&n);
    let fn_mag = (spring - params.normal_damping_n_s_per_m * vn).max(0.0);
    // The point's projection onto the surface.
    let surf = probe.point;
    let anchor = *memory.anchor_m.get_or_insert(surf);
    let s = surf - anchor;
    let s_t = s - n * s.dot(&n);
    let v_t = v_m_s - n * vn;
    let trial = -s_t * params.tangential_stiffness_n_per_m - v_t * params.tangential_damping_n_s_per_m;
    let limit = params.friction_mu * fn_mag;
    let trial_sq = trial.norm_squared();
    let (f_t, sliding) = if trial_sq <= limit * limit {
        (trial, false)
    } else {
        let f_t = if trial_sq > 0.0 { trial * (limit / trial_sq.sqrt()) } else { Vector3::zeros() };
        // Slide: pull the anchor along so that the bristle's stretch is at most what the Coulomb
        // limit allows. The stretch only ever shrinks here, so sliding never stores elastic energy.
        let s_max = limit / params.tangential_stiffness_n_per_m;
        let s_mag = s_t.norm();
        if s_mag > s_max {
            memory.anchor_m = Some(surf - s_t * (s_max / s_mag));
        }
        (f_t, true)
    };
    PointContact { penetration_m: depth, force_n: n * fn_mag + f_t, normal_force_n: fn_mag, touching: true, sliding }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hopswarm_terrain::FlatTerrain;

    #[test]
    fn sticks_below_the_limit_and_slides_above() {
        let t = FlatTerrain::new(1e-3);
        let c = ContactParams {
            law: NormalLaw::SpringDamper,
            normal_stiffness_n_per_m: 500.0,
            normal_damping_n_s_per_m: 5.0,
            tangential_stiffness_n_per_m: 500.0,
            tangential_damping_n_s_per_m: 5.0,
            friction_mu: 1.0,
        };
        let mut m = ContactMemory::default();
        let p = Point3::new(0.0, 0.0, -1e-3);
        let f = point_contact(&t, &c, &mut m, &p, &Vector3::zeros(), 0.01);
        assert!(f.touching && !f.sliding);
        assert!((f.normal_force_n - 0.5).abs() < 1e-12);
        // Displaced 0.5 mm: spring 0.25 N < mu N = 0.5 N, sticks and pulls back.
        let f = point_contact(&t, &c, &mut m, &Point3::new(5e-4, 0.0, -1e-3), &Vector3::zeros(), 0.01);
        assert!(!f.sliding);
        assert!((f.force_n.x + 0.25).abs() < 1e-12);
        // Displaced 2 mm: capped at 0.5 N, anchor follows to 1 mm behind.
        let f = point_contact(&t, &c, &mut m, &Point3::new(2e-3, 0.0, -1e-3), &Vector3::zeros(), 0.01);
        assert!(f.sliding);
        assert!((f.force_n.x + 0.5).abs() < 1e-12);
        assert!((m.anchor_m.unwrap().x - 1e-3).abs() < 1e-15);
        // Leaving forgets the anchor; the normal force never pulls.
        let f = point_contact(&t, &c, &mut m, &Point3::new(0.0, 0.0, -1e-4), &Vector3::new(0.0, 0.0, 1.0), 0.01);
        assert_eq!(f.normal_force_n, 0.0);
        let f = point_contact(&t, &c, &mut m, &Point3::new(0.0, 0.0, 1e-4), &Vector3::zeros(), 0.01);
        assert!(!f.touching && m.anchor_m.is_none());
    }

    #[test]
    fn regolith_yields_keeps_its_dent_and_unloads_elastically() {
        let t = FlatTerrain::new(0.0);
        let c = ContactParams {
            law: NormalLaw::Regolith { yield_force_n: 1.0, hardening_n_per_m: 100.0 },
            normal_stiffness_n_per_m: 1000.0,
            normal_damping_n_s_per_m: 0.0,
            ..ContactParams::default()
        };
        let mut m = ContactMemory::default();
        let at = |d: f64| Point3::new(0.0, 0.0, -d);
        let still = Vector3::zeros();
        // elastic below the yield force: 0.5 mm -> 0.5 N, no dent
        let f = point_contact(&t, &c, &mut m, &at(5e-4), &still, 0.01);
        assert!((f.normal_force_n - 0.5).abs() < 1e-12 && m.set_m == 0.0);
        // 11 mm: yields at 1 mm (1 N), then 100 N/m for 10 mm -> 2 N; dent 11 - 2 = 9 mm
        let f = point_contact(&t, &c, &mut m, &at(11e-3), &still, 0.01);
        assert!((f.normal_force_n - 2.0).abs() < 1e-12, "{f:?}");
        assert!((m.set_m - 9e-3).abs() < 1e-15);
        // unloading is elastic from the dent: 10 mm -> 1 N, 9 mm -> nothing, and the dent stays
        let f = point_contact(&t, &c, &mut m, &at(10e-3), &still, 0.01);
        assert!((f.normal_force_n - 1.0).abs() < 1e-12 && (m.set_m - 9e-3).abs() < 1e-15);
        let f = point_contact(&t, &c, &mut m, &at(8e-3), &still, 0.01);
        assert!(!f.touching && f.normal_force_n == 0.0 && m.set_m > 0.0);
        // reloading is elastic up to the virgin curve again (10.5 mm -> 1.5 N, no new flow) ...
        let f = point_contact(&t, &c, &mut m, &at(10.5e-3), &still, 0.01);
        assert!((f.normal_force_n - 1.5).abs() < 1e-12 && (m.set_m - 9e-3).abs() < 1e-15);
        // ... and leaving the surface forgets the dent
        point_contact(&t, &c, &mut m, &at(-1e-3), &still, 0.01);
        assert_eq!(m, ContactMemory::default());
        // the spring-damper never keeps a dent
        let sd = ContactParams { law: NormalLaw::SpringDamper, ..c };
        let f = point_contact(&t, &sd, &mut m, &at(11e-3), &still, 0.01);
        assert!((f.normal_force_n - 11.0).abs() < 1e-12 && m.set_m == 0.0);
    }
}
