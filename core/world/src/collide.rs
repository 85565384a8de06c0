//! Lander-lander contact in the rigid-body model (issue 20, item 4).
//!
//! # Model
//! Each lander's 22 contact points (8 spike tips, 8 cube corners, 6 face centres,
//! [`LanderParams::contact_point_body_m`]) are tested against the other lander's cube (an
//! oriented box of side `cube_side_m`; the spikes are thin and touch nothing but a cube), in both
//! directions. A point inside the other cube presses on the face its contact began on (for a new
//! contact, the nearest of the faces it is moving in through): the penalty contact of
//! the ground ([`hopswarm_dynamics::contact::point_contact_probed`]: a spring-damper on the
//! penetration along the face normal, a bristle of stick-slip Coulomb friction in its plane) with
//! the scenario's `[contact]` stiffness, damper and friction, but elastic
//! ([`NormalLaw::SpringDamper`]): the bodies are aluminium, not regolith, and keep no dent. The
//! contact is computed in the other lander's body frame, with the point's velocity relative to
//! that body's surface, so the friction anchor rides on the body it sticks to. The force acts at
//! the contact point, equal and opposite on the two landers (each gets its torque about its own
//! centre of mass), so the pair's linear and angular momentum are conserved by construction.
//!
//! # Integration
//! Landers whose bodies could meet within the step ([`close_pairs`]: a contact point of one
//! closer to the other's cube than both can travel in the step) form clusters (connected groups of such pairs); the landers of
//! a cluster are integrated together one substep at a time, the contact forces between them
//! evaluated at the start of each substep (as the ground's are) and handed to
//! [`hopswarm_dynamics::step`] as an external force and torque. The substep is at most half the
//! lander's [`LanderParams::suggested_substep_s`] (the pair's reduced mass is half a lander's) and
//! the step is cut where a lander's burn ends. Everything is in a fixed order (pairs by id,
//! points by index): same input, same bits.

use std::collections::BTreeMap;

use hopswarm_dynamics::contact::point_contact_probed;
use hopswarm_dynamics::{ContactMemory, ContactParams, LanderParams, LanderState, NormalLaw, CONTACT_POINT_COUNT};
use hopswarm_terrain::SurfaceProbe;
use nalgebra::{Point3, Unit, Vector3};

/// Margin added to what two landers can travel in a step, m.
const PAIR_MARGIN_M: f64 = 0.005;

/// The contact memories of one close pair `(a, b)`, `a < b`: `a`'s points on `b`'s cube, then
/// `b`'s on `a`'s.
pub type PairMemory = [ContactMemory; 2 * CONTACT_POINT_COUNT];

/// The pairs `(a, b)`, `a < b`, of landers whose bodies could touch within a step of `dt_s`: a
/// contact point of one is closer to the other's cube than what both can travel in the step
/// (checked for centres closer than twice the contact reach plus that travel).
pub fn close_pairs(states: &[LanderState], params: &LanderParams, dt_s: f64) -> Vec<(usize, usize)> {
    let reach = params.reach_m();
    // thrust and gravity move a lander less than this in a step
    let accel = params.thruster.thrust_n / params.dry_mass_kg + 1.0;
    let travel = |s: &LanderState| (s.vel_m_s.norm() + s.omega_body_rad_s.norm() * reach) * dt_s + accel * dt_s * dt_s;
    let mut pairs = Vec::new();
    for a in 0..states.len() {
        for b in a + 1..states.len() {
            let moves = travel(&states[a]) + travel(&states[b]) + PAIR_MARGIN_M;
            let centres = 2.0 * reach + moves;
            if (states[a].pos_m - states[b].pos_m).norm_squared() <= centres * centres
                && gap_m(&states[a], &states[b], params) <= moves
            {
                pairs.push((a, b));
            }
        }
    }
    pairs
}

/// The smallest distance from a contact point of either lander to the other's cube, m
/// (negative: inside).
pub fn gap_m(a: &LanderState, b: &LanderState, params: &LanderParams) -> f64 {
    let half = 0.5 * params.cube_side_m;
    let to_cube = |p: &LanderState, c: &LanderState| {
        (0..CONTACT_POINT_COUNT)
            .map(|i| {
                let point = p.pos_m + p.terrain_from_body * params.contact_point_body_m(i);
                let q = c.terrain_from_body.inverse_transform_vector(&(point - c.pos_m)).map(|x| x.abs() - half);
                q.map(|x| x.max(0.0)).norm() + q.max().min(0.0)
            })
            .fold(f64::INFINITY, f64::min)
    };
    to_cube(a, b).min(to_cube(b, a))
}

/// The clusters of `n` landers joined by `pairs` (connected components), each ascending, ordered
/// by their lowest id; landers in no pair are left out.
pub fn clusters(n: usize, pairs: &[(usize, usize)]) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for &(a, b) in pairs {
        let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &(a, b) in pairs {
        for i in [a, b] {
            let r = root(&mut parent, i);
            let g = groups.entry(r).or_default();
            if !g.contains(&i) {
                g.push(i);
            }
        }
    }
    groups
        .into_values()
        .map(|mut g| {
            g.sort_unstable();
            g
        })
        .collect()
}

/// The contact law between two landers' bodies: the scenario's, elastic.
pub fn body_contact(params: &LanderParams) -> ContactParams {
    ContactParams { law: NormalLaw::SpringDamper, ..params.contact }
}

/// Force and torques of one pair's contact at the start of a substep.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairForce {
    /// Force on `a`, terrain frame, N (`b` feels the opposite).
    pub force_on_a_n: Vector3<f64>,
    /// Torque on `a` about its centre of mass, terrain frame, N m.
    pub torque_on_a_n_m: Vector3<f64>,
    /// Torque on `b` about its centre of mass, terrain frame, N m.
    pub torque_on_b_n_m: Vector3<f64>,
    /// Contact points pressing.
    pub touching: u32,
}

/// The contact between landers `a` and `b` (see the module docs), updating the pair's memory.
pub fn pair_force(
    a: &LanderState,
    b: &LanderState,
    params: &LanderParams,
    contact: &ContactParams,
    memory: &mut PairMemory,
) -> PairForce {
    let mut out = PairForce::default();
    let (mem_ab, mem_ba) = memory.split_at_mut(CONTACT_POINT_COUNT);
    // a's points on b's cube: the force on a
    for (i, m) in mem_ab.iter_mut().enumerate() {
        if let Some((p, f)) = point_on_cube(a, b, params, contact, i, m) {
            out.force_on_a_n += f;
            out.torque_on_a_n_m += (p - a.pos_m).cross(&f);
            out.torque_on_b_n_m -= (p - b.pos_m).cross(&f);
            out.touching += 1;
        }
    }
    // b's points on a's cube: the force on b is the opposite of a's
    for (i, m) in mem_ba.iter_mut().enumerate() {
        if let Some((p, f)) = point_on_cube(b, a, params, contact, i, m) {
            out.force_on_a_n -= f;
            out.torque_on_a_n_m -= (p - a.pos_m).cross(&f);
            out.torque_on_b_n_m += (p - b.pos_m).cross(&f);
            out.touching += 1;
        }
    }
    out
}

/// Contact point `i` of lander `p` pressing into lander `c`'s cube: where (terrain frame) and the
/// force on `p` there, or `None` (the memory forgotten) when it is outside.
fn point_on_cube(
    p: &LanderState,
    c: &LanderState,
    params: &LanderParams,
    contact: &ContactParams,
    i: usize,
    memory: &mut ContactMemory,
) -> Option<(Point3<f64>, Vector3<f64>)> {
    let r = p.terrain_from_body * params.contact_point_body_m(i);
    let point = p.pos_m + r;
    // in c's body frame
    let local = c.terrain_from_body.inverse_transform_vector(&(point - c.pos_m));
    let half = 0.5 * params.cube_side_m;
    let q = local.map(|x| x.abs() - half);
    if q.max() >= 0.0 {
        memory.forget();
        return None;
    }
    // velocities relative to the terrain, then relative to c's surface at the point
    let v_point = p.vel_m_s + (p.terrain_from_body * p.omega_body_rad_s).cross(&r);
    let v_surface = c.vel_m_s + (c.terrain_from_body * c.omega_body_rad_s).cross(&(point - c.pos_m));
    let v_local = c.terrain_from_body.inverse_transform_vector(&(v_point - v_surface));
    // The face it presses through: the one its contact began on (the friction anchor lies on
    // that face's plane); for a new contact the nearest of the faces it moves in through, else
    // the nearest. (The nearest face alone fails for a corner level with the other cube's top:
    // it is "inside" through the top by a rounding error.)
    let nearest = |ks: &mut dyn Iterator<Item = usize>| {
        ks.fold(None, |m: Option<usize>, k| match m {
            Some(b) if q[b] >= q[k] => Some(b),
            _ => Some(k),
        })
    };
    let (k, sign) = match memory.anchor_m.and_then(|a| (0..3).find(|&k| a[k].abs() == half).map(|k| (k, a[k].signum())))
    {
        Some(face) => face,
        None => {
            let k = nearest(&mut (0..3).filter(|&k| v_local[k] * local[k].signum() < 0.0))
                .or_else(|| nearest(&mut (0..3)))
                .expect("three axes");
            (k, local[k].signum())
        }
    };
    let depth = local[k] * sign - half;
    let mut normal = Vector3::zeros();
    normal[k] = sign;
    let mut surface = local;
    surface[k] = half * sign;
    let probe = SurfaceProbe { distance_m: depth, normal: Unit::new_unchecked(normal), point: Point3::from(surface) };
    let pc = point_contact_probed(Some(probe), contact, memory, &v_local);
    pc.touching.then(|| (point, c.terrain_from_body * pc.force_n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn clusters_are_connected_components_in_id_order() {
        assert_eq!(clusters(6, &[(3, 5), (0, 1), (1, 2)]), vec![vec![0, 1, 2], vec![3, 5]]);
        assert!(clusters(3, &[]).is_empty());
    }

    #[test]
    fn a_corner_in_a_face_is_pushed_out_along_its_normal_and_the_pair_feels_opposite_forces() {
        let params = LanderParams::default();
        let contact = body_contact(&params);
        let q = UnitQuaternion::identity();
        let a = LanderState::new(&params, Point3::origin(), q);
        // b's -x face 1 mm inside a's +x corners (cube side 0.1 m): a's corners 4-7 (+x) press on it
        let b = LanderState::new(&params, Point3::new(0.1 - 1e-3, 0.0, 0.0), q);
        let mut memory = [ContactMemory::default(); 2 * CONTACT_POINT_COUNT];
        let f = pair_force(&a, &b, &params, &contact, &mut memory);
        assert!(f.touching > 0);
        assert!(f.force_on_a_n.x < 0.0 && f.force_on_a_n.y.abs() < 1e-12 && f.force_on_a_n.z.abs() < 1e-12);
        // symmetric contact: no net torque on either
        assert!(f.torque_on_a_n_m.norm() < 1e-12 && f.torque_on_b_n_m.norm() < 1e-12, "{f:?}");
        // a corner level with the other cube's top (the same height: "inside" through the top by a
        // rounding error) moving in through the side is pushed back through the side, not up
        let mut c = LanderState::new(&params, Point3::new(0.1 - 1e-3, 0.07, 1e-17), q);
        c.vel_m_s = Vector3::new(-0.01, 0.0, 0.0);
        let mut memory = [ContactMemory::default(); 2 * CONTACT_POINT_COUNT];
        let f = pair_force(&a, &c, &params, &contact, &mut memory);
        assert!(f.touching > 0 && f.force_on_a_n.x < -1.0, "{f:?}");
        assert!(f.force_on_a_n.z.abs() < 1e-6 * f.force_on_a_n.x.abs(), "{f:?}");
        // far apart: nothing, and the memory is forgotten
        let far = LanderState::new(&params, Point3::new(1.0, 0.0, 0.0), q);
        assert_eq!(pair_force(&a, &far, &params, &contact, &mut memory), PairForce::default());
        assert!(memory.iter().all(|m| *m == ContactMemory::default()));
    }
}
