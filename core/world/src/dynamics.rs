//! Planar dynamics: eq (12), `m r'' + mu r' = F`, integrated exactly over a step with the
//! force held constant, then contacts with walls, obstacles and other landers resolved so that
//! nothing interpenetrates (lander pairs in (i, j > i) order, each applied in place, then each
//! body against the obstacles in index order and the walls; see [`resolve_contacts_with`] for
//! how the pairs are found without examining all of them).

use hopswarm_proto::{Area, V2};
use hopswarm_scenario::layout::ObstacleDisc;

/// A lander's planar body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub position_m: V2,
    pub velocity_m_s: V2,
    /// Direction of travel (kept when at rest), rad.
    pub heading_rad: f64,
}

impl Body {
    pub fn at_rest(position_m: V2) -> Body {
        Body { position_m, velocity_m_s: [0.0, 0.0], heading_rad: 0.0 }
    }
}

/// Advance `b` by `dt_s` under a constant force `f_n`: the exact solution of eq (12),
/// `v(t) = F/mu + (v0 - F/mu) e^{-t mu/m}`, `x(t) = x0 + F/mu t + (v0 - F/mu)(m/mu)(1 - e^{-t mu/m})`.
/// Stable for any step length (unlike explicit Euler for stiff damping).
pub fn integrate_planar(b: &mut Body, f_n: V2, mass_kg: f64, damping: f64, dt_s: f64) {
    PlanarStep::new(mass_kg, damping, dt_s).integrate(b, f_n);
}

/// One step of eq (12) for given constants, its time constant and decay computed once for any
/// number of bodies: [`PlanarStep::integrate`] is [`integrate_planar`], bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarStep {
    damping: f64,
    dt_s: f64,
    /// `m / mu`, s.
    tau: f64,
    /// `e^{-dt / tau}`.
    decay: f64,
}

impl PlanarStep {
    /// The step of `dt_s` for a body of `mass_kg` under linear damping `damping` (N s/m).
    pub fn new(mass_kg: f64, damping: f64, dt_s: f64) -> PlanarStep {
        let tau = mass_kg / damping;
        PlanarStep { damping, dt_s, tau, decay: (-dt_s / tau).exp() }
    }

    /// Advance `b` by one step under the constant force `f_n` (see [`integrate_planar`]).
    pub fn integrate(&self, b: &mut Body, f_n: V2) {
        let PlanarStep { damping, dt_s, tau, decay } = *self;
        let mut moved = false;
        for k in 0..2 {
            let v_inf = f_n[k] / damping;
            let v0 = b.velocity_m_s[k];
            b.position_m[k] += v_inf * dt_s + (v0 - v_inf) * tau * (1.0 - decay);
            b.velocity_m_s[k] = v_inf + (v0 - v_inf) * decay;
            moved |= b.velocity_m_s[k].abs() > 1e-9;
        }
        if moved {
            b.heading_rad = b.velocity_m_s[1].atan2(b.velocity_m_s[0]);
        }
    }
}

/// Push bodies out of each other, out of obstacles and back inside the walls, removing the
/// velocity component into whatever they touched. Pairs are processed in id order, so the
/// result is deterministic. Allocates its scratch; see [`resolve_contacts_with`] to reuse it.
pub fn resolve_contacts(bodies: &mut [Body], obstacles: &[ObstacleDisc], area: &Area, radius_m: f64) {
    resolve_contacts_with(&mut ContactScratch::default(), bodies, obstacles, area, radius_m);
}

/// Reusable buffers of [`resolve_contacts_with`] (their contents on entry never change the
/// result, only how fast it comes: the bodies' order by x is kept, as the next call's start).
#[derive(Clone, Debug, Default)]
pub struct ContactScratch {
    /// Body indices by x at the start of the pass.
    by_x: Vec<usize>,
    start_m: Vec<V2>,
    /// The pairs (i < j) that start within 3 diameters, in (i, j) order.
    pairs: Vec<(usize, usize)>,
    before: Vec<Body>,
    pushed_m: Vec<f64>,
    /// [`far_d2`] of each obstacle's reach.
    obstacle_far_d2: Vec<f64>,
}

/// Below this many bodies the lander pairs are all examined (same result, less set-up).
const ALL_PAIRS_BELOW: usize = 32;

/// [`resolve_contacts`], reusing `scratch`.
///
/// The lander-lander pass is the all-pairs loop in (i, j > i) order with every pair's contact
/// applied in place as it is found. It only examines the pairs that start (positions at the
/// start of the pass, found by a sweep over the bodies sorted by x) within 3 lander diameters:
/// every other pair starts further apart, and while no body has been pushed by more than half a
/// diameter in total it is still more than 2 diameters apart when its turn comes, so the
/// all-pairs loop would skip it too. Should a body be pushed further, the pass restarts from
/// its start state with all pairs. Either way the result is that of the all-pairs loop, bit for
/// bit.
pub fn resolve_contacts_with(
    scratch: &mut ContactScratch,
    bodies: &mut [Body],
    obstacles: &[ObstacleDisc],
    area: &Area,
    radius_m: f64,
) {
    let min_gap = 2.0 * radius_m;
    if min_gap > 0.0 {
        let skip_d2 = far_d2(min_gap);
        if !lander_pairs_near(scratch, bodies, min_gap, skip_d2) {
            for i in 0..bodies.len() {
                for j in (i + 1)..bodies.len() {
                    lander_pair(bodies, i, j, min_gap, skip_d2);
                }
            }
        }
    }
    scratch.obstacle_far_d2.clear();
    scratch.obstacle_far_d2.extend(obstacles.iter().map(|o| far_d2(o.radius_m + radius_m)));
    for b in bodies.iter_mut() {
        for (o, &far) in obstacles.iter().zip(&scratch.obstacle_far_d2) {
            let d = [b.position_m[0] - o.center_m[0], b.position_m[1] - o.center_m[1]];
            let d2 = d[0] * d[0] + d[1] * d[1];
            let reach = o.radius_m + radius_m;
            // clear of the obstacle for sure: no root needed (as for the lander pairs)
            if d2 >= far {
                continue;
            }
            let r = d2.sqrt();
            if r >= reach {
                continue;
            }
            let u = if r > 1e-12 { [d[0] / r, d[1] / r] } else { [1.0, 0.0] };
            b.position_m = [o.center_m[0] + reach * u[0], o.center_m[1] + reach * u[1]];
            let vn = b.velocity_m_s[0] * u[0] + b.velocity_m_s[1] * u[1];
            if vn < 0.0 {
                b.velocity_m_s[0] -= vn * u[0];
                b.velocity_m_s[1] -= vn * u[1];
            }
        }
        for k in 0..2 {
            let lo = area.min_m[k] + radius_m;
            let hi = area.max_m[k] - radius_m;
            if b.position_m[k] < lo {
                b.position_m[k] = lo;
                b.velocity_m_s[k] = b.velocity_m_s[k].max(0.0);
            } else if b.position_m[k] > hi {
                b.position_m[k] = hi;
                b.velocity_m_s[k] = b.velocity_m_s[k].min(0.0);
            }
        }
    }
}

/// A squared distance from which on the distance (`sqrt`, correctly rounded, so monotone) is at
/// least `reach`: `d2 >= far_d2(reach)` implies `d2.sqrt() >= reach`, so such a pair can be
/// skipped without the root. NaN for a NaN reach (nothing is skipped).
fn far_d2(reach: f64) -> f64 {
    let mut d2 = reach * reach;
    // at most a step or two: `reach * reach` is within half an ulp of the exact square
    while d2.sqrt() < reach {
        d2 = d2.next_up();
    }
    d2
}

/// The lander-lander pass over the pairs that start close (see [`resolve_contacts_with`]).
/// Returns false, with `bodies` as on entry, when the all-pairs loop must run instead: few
/// bodies, a non-finite position, coordinates so large that rounding could eat the margin, or a
/// body pushed by more than half a diameter.
fn lander_pairs_near(s: &mut ContactScratch, bodies: &mut [Body], min_gap: f64, skip_d2: f64) -> bool {
    let n = bodies.len();
    if n < ALL_PAIRS_BELOW {
        return false;
    }
    s.start_m.clear();
    s.start_m.extend(bodies.iter().map(|b| b.position_m));
    // rounding in the updates is about 1e-16 of the coordinates: keep it far below the margin
    // (this also rejects non-finite positions)
    if !s.start_m.iter().all(|p| p[0].abs().max(p[1].abs()) <= 1e9 * min_gap) {
        return false;
    }
    // the sweep: with the bodies sorted by x, once one is more than `reach` ahead in x so is
    // every later one
    if s.by_x.len() != n {
        s.by_x.clear();
        s.by_x.extend(0..n);
    }
    let start = &s.start_m;
    // adaptive sort: the order of the last call is nearly sorted
    s.by_x.sort_by(|&a, &b| start[a][0].total_cmp(&start[b][0]));
    let reach = 3.0 * min_gap;
    s.pairs.clear();
    for (a, &i) in s.by_x.iter().enumerate() {
        let p = start[i];
        for &j in &s.by_x[a + 1..] {
            let q = start[j];
            if q[0] - p[0] > reach {
                break;
            }
            let d = [q[0] - p[0], q[1] - p[1]];
            if d[0] * d[0] + d[1] * d[1] <= reach * reach {
                s.pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    if s.pairs.is_empty() {
        return true;
    }
    s.pairs.sort_unstable();
    s.before.clear();
    s.before.extend_from_slice(bodies);
    s.pushed_m.clear();
    s.pushed_m.resize(n, 0.0);
    let budget_m = 0.5 * min_gap;
    for &(i, j) in &s.pairs {
        let push = lander_pair(bodies, i, j, min_gap, skip_d2);
        if push != 0.0 {
            s.pushed_m[i] += push;
            s.pushed_m[j] += push;
            if s.pushed_m[i] > budget_m || s.pushed_m[j] > budget_m {
                bodies.copy_from_slice(&s.before);
                return false;
            }
        }
    }
    true
}

/// The contact of bodies i < j, as the all-pairs loop applies it: push both apart to `min_gap`
/// along the line of centres and equalise their normal velocities (a perfectly inelastic
/// contact). Returns how far each was pushed (0 when they do not touch).
#[inline]
fn lander_pair(bodies: &mut [Body], i: usize, j: usize, min_gap: f64, skip_d2: f64) -> f64 {
    let d = [bodies[j].position_m[0] - bodies[i].position_m[0], bodies[j].position_m[1] - bodies[i].position_m[1]];
    let d2 = d[0] * d[0] + d[1] * d[1];
    if d2 >= skip_d2 {
        return 0.0;
    }
    let r = d2.sqrt();
    if r >= min_gap {
        return 0.0;
    }
    let u = if r > 1e-12 { [d[0] / r, d[1] / r] } else { [1.0, 0.0] };
    let push = 0.5 * (min_gap - r);
    for k in 0..2 {
        bodies[i].position_m[k] -= push * u[k];
        bodies[j].position_m[k] += push * u[k];
    }
    // equalise the normal velocity components (a perfectly inelastic contact)
    let vi = bodies[i].velocity_m_s[0] * u[0] + bodies[i].velocity_m_s[1] * u[1];
    let vj = bodies[j].velocity_m_s[0] * u[0] + bodies[j].velocity_m_s[1] * u[1];
    if vi > vj {
        let mean = 0.5 * (vi + vj);
        for k in 0..2 {
            bodies[i].velocity_m_s[k] += (mean - vi) * u[k];
            bodies[j].velocity_m_s[k] += (mean - vj) * u[k];
        }
    }
    push
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lander-lander pass as first written: every pair, the root always taken.
    fn reference_pairs(bodies: &mut [Body], radius_m: f64) {
        let n = bodies.len();
        let min_gap = 2.0 * radius_m;
        for i in 0..n {
            for j in (i + 1)..n {
                let d = [
                    bodies[j].position_m[0] - bodies[i].position_m[0],
                    bodies[j].position_m[1] - bodies[i].position_m[1],
                ];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if r >= min_gap {
                    continue;
                }
                let u = if r > 1e-12 { [d[0] / r, d[1] / r] } else { [1.0, 0.0] };
                let push = 0.5 * (min_gap - r);
                for k in 0..2 {
                    bodies[i].position_m[k] -= push * u[k];
                    bodies[j].position_m[k] += push * u[k];
                }
                let vi = bodies[i].velocity_m_s[0] * u[0] + bodies[i].velocity_m_s[1] * u[1];
                let vj = bodies[j].velocity_m_s[0] * u[0] + bodies[j].velocity_m_s[1] * u[1];
                if vi > vj {
                    let mean = 0.5 * (vi + vj);
                    for k in 0..2 {
                        bodies[i].velocity_m_s[k] += (mean - vi) * u[k];
                        bodies[j].velocity_m_s[k] += (mean - vj) * u[k];
                    }
                }
            }
        }
    }

    /// The obstacle and wall pass as first written: every obstacle's root taken.
    fn reference_obstacles(bodies: &mut [Body], obstacles: &[ObstacleDisc], area: &Area, radius_m: f64) {
        for b in bodies.iter_mut() {
            for o in obstacles {
                let d = [b.position_m[0] - o.center_m[0], b.position_m[1] - o.center_m[1]];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let reach = o.radius_m + radius_m;
                if r >= reach {
                    continue;
                }
                let u = if r > 1e-12 { [d[0] / r, d[1] / r] } else { [1.0, 0.0] };
                b.position_m = [o.center_m[0] + reach * u[0], o.center_m[1] + reach * u[1]];
                let vn = b.velocity_m_s[0] * u[0] + b.velocity_m_s[1] * u[1];
                if vn < 0.0 {
                    b.velocity_m_s[0] -= vn * u[0];
                    b.velocity_m_s[1] -= vn * u[1];
                }
            }
            for k in 0..2 {
                let lo = area.min_m[k] + radius_m;
                let hi = area.max_m[k] - radius_m;
                if b.position_m[k] < lo {
                    b.position_m[k] = lo;
                    b.velocity_m_s[k] = b.velocity_m_s[k].max(0.0);
                } else if b.position_m[k] > hi {
                    b.position_m[k] = hi;
                    b.velocity_m_s[k] = b.velocity_m_s[k].min(0.0);
                }
            }
        }
    }

    /// Bodies inside, at, just beyond and far from obstacles: the obstacle pass that skips
    /// the root of clear bodies gives the reference bits.
    #[test]
    fn obstacle_pass_equals_the_reference() {
        let mut rnd = crate::test_rng::uniform(0x2f8e_b1d5_8a3c_4e61u64);
        let area = Area { min_m: [-15.0, -15.0], max_m: [15.0, 15.0] };
        let mut scratch = ContactScratch::default();
        let mut moved = 0;
        for round in 0..500 {
            let radius = [0.1, 0.25][round % 2];
            let obstacles: Vec<ObstacleDisc> = (0..8)
                .map(|_| ObstacleDisc { center_m: [30.0 * rnd() - 15.0, 30.0 * rnd() - 15.0], radius_m: 0.3 + rnd() })
                .collect();
            // a body per obstacle at its reach (exactly, an ulp in, an ulp out, or well inside),
            // and a few anywhere
            let mut bodies = Vec::new();
            for (k, o) in obstacles.iter().enumerate() {
                let a = std::f64::consts::TAU * rnd();
                let reach = o.radius_m + radius;
                let dist = [reach, reach.next_down(), reach.next_up(), 0.5 * reach][(round + k) % 4];
                bodies.push(Body {
                    position_m: [o.center_m[0] + dist * a.cos(), o.center_m[1] + dist * a.sin()],
                    velocity_m_s: [rnd() - 0.5, rnd() - 0.5],
                    heading_rad: 0.0,
                });
            }
            bodies.extend((0..4).map(|_| Body::at_rest([30.0 * rnd() - 15.0, 30.0 * rnd() - 15.0])));
            let mut expect = bodies.clone();
            reference_pairs(&mut expect, radius);
            reference_obstacles(&mut expect, &obstacles, &area, radius);
            let before = bodies.clone();
            resolve_contacts_with(&mut scratch, &mut bodies, &obstacles, &area, radius);
            assert_eq!(bodies, expect, "round {round}");
            moved += usize::from(bodies != before);
        }
        assert!(moved > 100, "only {moved} rounds with a contact");
    }

    /// Sparse swarms (pass over the close pairs), crowded ones (pushed past the budget: all pairs
    /// again) and coincident or exactly touching landers all give the reference bits.
    #[test]
    fn close_pair_pass_equals_all_pairs() {
        let mut rnd = crate::test_rng::uniform(0xd1b5_4a32_d192_ed03u64);
        // a huge area: only the lander pairs act
        let area = Area { min_m: [-1e6, -1e6], max_m: [1e6, 1e6] };
        let mut scratch = ContactScratch::default();
        let (mut close_runs, mut touching) = (0, 0);
        for round in 0..300 {
            let n = 2 + round % 150;
            let side = [30.0, 10.0, 3.0, 1.0][round % 4];
            let radius = [0.1, 0.25][round % 2];
            let mut bodies: Vec<Body> = (0..n)
                .map(|_| Body {
                    position_m: [side * rnd(), side * rnd()],
                    velocity_m_s: [rnd() - 0.5, rnd() - 0.5],
                    heading_rad: 0.0,
                })
                .collect();
            if n > 4 {
                bodies[3].position_m = bodies[1].position_m;
                bodies[4].position_m = [bodies[2].position_m[0] + 2.0 * radius, bodies[2].position_m[1]];
            }
            let mut expect = bodies.clone();
            reference_pairs(&mut expect, radius);
            let mut probe = bodies.clone();
            if lander_pairs_near(&mut scratch, &mut probe, 2.0 * radius, far_d2(2.0 * radius)) {
                close_runs += 1;
                touching += usize::from(probe != bodies);
            }
            resolve_contacts_with(&mut scratch, &mut bodies, &[], &area, radius);
            assert_eq!(bodies, expect, "round {round}: n {n} side {side}");
        }
        assert!(close_runs > 50 && touching > 20, "close-pair pass used {close_runs} times, {touching} with contacts");
    }
}
