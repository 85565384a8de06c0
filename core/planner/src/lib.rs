//! The lander's local virtual-force planner: paper eqs (8)-(11) (Kalita et al. 2017, Sec. 6),
//! range-limited to the neighbours a lander hears within R_c, with eq (9)'s attraction restricted
//! to critical neighbours after Poduri, S. & Sukhatme, G. S. 2004, "Constrained coverage for
//! mobile sensor networks", ICRA.
//!
//! A lander knows only what its tick tells it: its own state, the beacons it heard (neighbours
//! within R_c, as the world's radio delivered them), its rangefinder returns (obstacles and walls
//! within R_s) and the mission. From those alone it computes a net virtual force:
//!
//! - eq (8) repulsion `C_cov / r` from every neighbour heard;
//! - eq (9) spring attraction `C_com r` to critical neighbours: when the lander hears at most D
//!   neighbours, losing any one would drop it below D, so all of them are critical
//!   (Poduri & Sukhatme 2004). The paper's sum over all N landers is not implementable by a
//!   lander that only hears its neighbours, and makes distant landers pull hardest;
//! - a link guard ([`plan`]): the force is scaled back so the lander's predicted position stays
//!   within reach of its D nearest neighbours' beacons, so no step can break a critical link
//!   (the paper's "attracting landers when they are on the verge of losing connection");
//! - eq (10) repulsion `C_obs / r` from each rangefinder return (obstacles and walls);
//! - in a ring mission, a push of `C_site` away from the impact site while within the safe
//!   radius plus a margin;
//!
//! and saturates the sum at `max_force_n`. With `fade_m` > 0 a neighbour within `fade_m` of R_c
//! (and a rangefinder return within `fade_m` of R_s) weighs less, down to 0 at the range, and the
//! degree that switches eq (9) off is the sum of those weights, so that the force does not jump
//! when a neighbour or a wall enters or leaves range (the jumps kept landers near equilibrium
//! oscillating for ever). A start rule ([`plan`]) keeps a still lander still below
//! `start_force_n`. [`Lander::step`] wraps that as the lander's
//! `tick -> action` process; the node binary and the in-process twin both call it.

use hopswarm_proto::{
    Beacon, LanderAction, LanderId, LanderReport, LanderTick, MissionGoal, RangeReading, NO_ROUTE, V2,
};

/// Planner constants (see the scenario's `[planner]` table for meanings and defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerParams {
    pub degree: u16,
    pub c_cov: f64,
    pub c_com: f64,
    pub c_obs: f64,
    pub c_site: f64,
    pub site_margin_m: f64,
    pub max_force_n: f64,
    pub min_force_n: f64,
    pub start_force_n: f64,
    pub fade_m: f64,
    pub settle_speed_m_s: f64,
    /// The lander's radio range R_c, m.
    pub comm_range_m: f64,
    /// The lander's rangefinder range R_s, m.
    pub sensing_range_m: f64,
    /// The lander's own dynamics (eq 12), used to predict where a force takes it.
    pub mass_kg: f64,
    pub damping_n_s_per_m: f64,
    pub dt_s: f64,
}

impl PlannerParams {
    /// The planner constants of a scenario.
    pub fn from_scenario(s: &hopswarm_scenario::Scenario) -> Self {
        let p = &s.planner;
        PlannerParams {
            degree: p.degree,
            c_cov: p.c_cov,
            c_com: p.c_com,
            c_obs: p.c_obs,
            c_site: p.c_site,
            site_margin_m: p.site_margin_m,
            max_force_n: p.max_force_n,
            min_force_n: p.min_force_n,
            start_force_n: p.start_force_n,
            fade_m: p.fade_m,
            settle_speed_m_s: p.settle_speed_m_s,
            comm_range_m: s.radio.comm_range_m,
            sensing_range_m: s.sensing.sensing_range_m,
            mass_kg: s.dynamics.mass_kg,
            damping_n_s_per_m: s.dynamics.damping_n_s_per_m,
            dt_s: s.dynamics.dt_s,
        }
    }

    /// The most a lander can move in one step: its speed never exceeds `max_force / damping`.
    pub fn max_step_m(&self) -> f64 {
        self.max_force_n / self.damping_n_s_per_m * self.dt_s
    }

    /// Critical links are kept within this distance of the neighbour's last beacon: R_c less
    /// two steps of motion (the beacon is one step old and the neighbour moves one more).
    pub fn keep_range_m(&self) -> f64 {
        self.comm_range_m - 2.0 * self.max_step_m()
    }
}

/// The planner's decision for one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// Net virtual force after saturation, N.
    pub force_n: V2,
    /// Number of neighbours heard.
    pub degree: u16,
}

/// Distances below this are treated as coincident (direction taken from the ids).
const COINCIDENT_M: f64 = 1e-9;

/// The critical neighbours among those heard: all of them when there are at most D, else the
/// D nearest (ties broken by id), nearest first. Losing one of them would take the lander below D.
pub fn critical_neighbours<'a>(p: &PlannerParams, position_m: V2, heard: &[&'a Beacon]) -> Vec<&'a Beacon> {
    let mut nearest = Vec::new();
    select_nearest(usize::from(p.degree), position_m, heard.iter().copied(), &mut nearest);
    nearest.into_iter().map(|n| heard[n.index]).collect()
}

/// A beacon among the nearest ones heard.
#[derive(Clone, Copy, Debug)]
struct Near {
    dist2_m2: f64,
    id: LanderId,
    /// Its index in the list searched.
    index: usize,
    position_m: V2,
}

/// The `count` beacons of `heard` nearest to `position_m` into `out`, nearest first, by
/// (squared distance, id), ties in `heard` order: the first `count` of a stable sort of `heard`
/// by that key, found by insertion into `out` (a short list) instead of sorting all of `heard`.
fn select_nearest<'a>(count: usize, position_m: V2, heard: impl Iterator<Item = &'a Beacon>, out: &mut Vec<Near>) {
    out.clear();
    if count == 0 {
        return;
    }
    for (index, b) in heard.enumerate() {
        let d2 = dist2(position_m, b.position_m);
        // it goes after every entry that sorts before it or equal to it (stability)
        let goes_after = |e: &Near| e.dist2_m2.total_cmp(&d2).then(e.id.cmp(&b.lander_id)).is_le();
        if out.len() == count && goes_after(&out[count - 1]) {
            continue;
        }
        let mut at = out.len();
        while at > 0 && !goes_after(&out[at - 1]) {
            at -= 1;
        }
        if out.len() == count {
            out.pop();
        }
        out.insert(at, Near { dist2_m2: d2, id: b.lander_id, index, position_m: b.position_m });
    }
}

/// The beacons `neighbours` holds from other landers than `own_id`.
fn heard(neighbours: &[Beacon], own_id: LanderId) -> impl Iterator<Item = &Beacon> + Clone {
    neighbours.iter().filter(move |b| b.lander_id != own_id)
}

/// Net virtual force on a lander at `position_m` (eq 11, range-limited), saturated.
pub fn virtual_force(
    p: &PlannerParams,
    own_id: LanderId,
    position_m: V2,
    neighbours: &[Beacon],
    ranges: &[RangeReading],
    goal: &MissionGoal,
) -> Plan {
    let degree = heard(neighbours, own_id).count().min(u16::MAX as usize) as u16;
    if goal.holds() {
        return Plan { force_n: [0.0, 0.0], degree };
    }
    // eq (9) acts while the lander hears at most D neighbours: then every one is critical.
    // With a fade, a neighbour near the edge of R_c counts (and pushes and pulls) only in part.
    let fade = |b: &Beacon| fade_weight(p, dist2(position_m, b.position_m).sqrt());
    let attract = if p.degree == 0 {
        0.0
    } else if p.fade_m > 0.0 {
        let soft: f64 = heard(neighbours, own_id).map(fade).sum();
        (f64::from(p.degree) + 1.0 - soft).clamp(0.0, 1.0)
    } else if degree <= p.degree {
        1.0
    } else {
        0.0
    };
    let mut f = [0.0f64; 2];
    for b in heard(neighbours, own_id) {
        let (u, r) = away(position_m, b.position_m, own_id, b.lander_id);
        // eq (8): repulsion C_cov / r along r_i - r_j; eq (9): attraction C_com r towards a
        // critical neighbour
        let mut mag = p.c_cov / r.max(COINCIDENT_M.sqrt());
        if p.fade_m > 0.0 {
            let w = fade(b);
            mag = w * (mag - attract * p.c_com * r);
        } else if attract > 0.0 {
            mag -= p.c_com * r;
        }
        f[0] += mag * u[0];
        f[1] += mag * u[1];
    }
    for rr in ranges {
        // eq (10): the return points from the lander to the obstacle; push the other way
        let r = (rr.offset_m[0] * rr.offset_m[0] + rr.offset_m[1] * rr.offset_m[1]).sqrt();
        if r < COINCIDENT_M {
            continue;
        }
        let mut mag = p.c_obs / r;
        if p.fade_m > 0.0 {
            mag *= fade_at(p.sensing_range_m, p.fade_m.min(p.sensing_range_m), r);
        }
        f[0] -= mag * rr.offset_m[0] / r;
        f[1] -= mag * rr.offset_m[1] / r;
    }
    if let MissionGoal::Ring { site_m, safe_radius_m, .. } = *goal {
        let (u, r) = away(position_m, site_m, own_id, LanderId::MAX);
        if r < safe_radius_m + p.site_margin_m {
            f[0] += p.c_site * u[0];
            f[1] += p.c_site * u[1];
        }
    }
    let f = saturate(f, p.max_force_n);
    // deadband: a lander does not move for a net force below min_force_n (a hop has a
    // minimum size, and this is what lets the swarm settle instead of chattering)
    let force_n = if (f[0] * f[0] + f[1] * f[1]).sqrt() < p.min_force_n { [0.0, 0.0] } else { f };
    Plan { force_n, degree }
}

/// Where eq (12) takes a lander at `x` with velocity `v` under force `f` in one step.
pub fn predict(p: &PlannerParams, x: V2, v: V2, f: V2) -> V2 {
    let tau = p.mass_kg / p.damping_n_s_per_m;
    predict_with(p, tau, (-p.dt_s / tau).exp(), x, v, f)
}

/// [`predict`] with its time constant `tau` and its decay `exp(-dt / tau)` given.
fn predict_with(p: &PlannerParams, tau: f64, decay: f64, x: V2, v: V2, f: V2) -> V2 {
    let mut out = x;
    for k in 0..2 {
        let v_inf = f[k] / p.damping_n_s_per_m;
        out[k] += v_inf * p.dt_s + (v[k] - v_inf) * tau * (1.0 - decay);
    }
    out
}

/// The planner's full decision: the virtual force, then the link guard. The lander aims where
/// the free force would take it, projected onto the discs of radius
/// [`PlannerParams::keep_range_m`] around its critical neighbours' beacons, and commands the
/// force that lands it there. This keeps every lander's degree at or above min(D, degree)
/// however its neighbours move.
pub fn plan(
    p: &PlannerParams,
    own_id: LanderId,
    position_m: V2,
    velocity_m_s: V2,
    neighbours: &[Beacon],
    ranges: &[RangeReading],
    goal: &MissionGoal,
) -> Plan {
    plan_with(&mut PlanScratch::default(), p, own_id, position_m, velocity_m_s, neighbours, ranges, goal)
}

/// Reusable buffers of [`plan_with`] (their contents on entry do not matter).
#[derive(Clone, Debug, Default)]
pub struct PlanScratch {
    /// The critical neighbours, nearest first.
    critical: Vec<Near>,
}

/// [`plan`], reusing `scratch` (the same result bit for bit).
#[allow(clippy::too_many_arguments)]
pub fn plan_with(
    scratch: &mut PlanScratch,
    p: &PlannerParams,
    own_id: LanderId,
    position_m: V2,
    velocity_m_s: V2,
    neighbours: &[Beacon],
    ranges: &[RangeReading],
    goal: &MissionGoal,
) -> Plan {
    let mut free = virtual_force(p, own_id, position_m, neighbours, ranges, goal);
    if !starts(p, velocity_m_s, free.force_n) {
        free.force_n = [0.0, 0.0];
    }
    let keep = p.keep_range_m();
    if goal.holds() || keep <= 0.0 {
        return free;
    }
    // Leaving an impact site's keep-out zone comes before keeping links.
    if let MissionGoal::Ring { site_m, safe_radius_m, .. } = *goal {
        if dist2(position_m, site_m) < (safe_radius_m + p.site_margin_m).powi(2) {
            return free;
        }
    }
    select_nearest(usize::from(p.degree), position_m, heard(neighbours, own_id), &mut scratch.critical);
    let critical = &scratch.critical;
    // The predicted position is affine in the force: x(f) = x0 + k f, with k the displacement
    // per newton over one step. Each critical neighbour b allows |x - b| <= keep: a disc. The
    // lander aims for where the free force would take it, projected onto the intersection of
    // those discs (cyclic projections), and commands the force that lands it there, so a
    // lander held by its links comes to rest instead of chattering.
    let tau = p.mass_kg / p.damping_n_s_per_m;
    let decay = (-p.dt_s / tau).exp();
    let x0 = predict_with(p, tau, decay, position_m, velocity_m_s, [0.0, 0.0]);
    let k = predict_with(p, tau, decay, [0.0, 0.0], [0.0, 0.0], [1.0, 0.0])[0];
    let target = [x0[0] + k * free.force_n[0], x0[1] + k * free.force_n[1]];
    let inside = |x: V2| critical.iter().all(|c| dist2(x, c.position_m) <= keep * keep);
    if inside(target) {
        return free;
    }
    let project = |mut x: V2| {
        for _ in 0..GUARD_ROUNDS {
            let before = x;
            for c in critical.iter().map(|c| c.position_m) {
                let d = dist2(x, c).sqrt();
                if d > keep {
                    let s = keep / d;
                    x = [c[0] + (x[0] - c[0]) * s, c[1] + (x[1] - c[1]) * s];
                }
            }
            if inside(x) {
                break;
            }
            // a round is a function of x alone: one that leaves x as it was (bit for bit) leaves
            // it so every round after it, so the rounds left cannot change the result
            if x[0].to_bits() == before[0].to_bits() && x[1].to_bits() == before[1].to_bits() {
                break;
            }
        }
        x
    };
    let force_to = |x: V2| [(x[0] - x0[0]) / k, (x[1] - x0[1]) / k];
    let norm = |f: V2| (f[0] * f[0] + f[1] * f[1]).sqrt();
    let mut goal = project(target);
    // deadband, as for the free force: a correction smaller than a minimum hop is not made;
    // the lander stops where it is (within its links) instead
    if dist2(goal, position_m).sqrt() < p.min_force_n * k {
        goal = project(position_m);
    }
    let aim = force_to(goal);
    if norm(aim) <= p.max_force_n {
        return Plan { force_n: aim, degree: free.degree };
    }
    // Out of reach: keep the links with the smallest correction of the coasting path.
    let hold = force_to(project(x0));
    Plan { force_n: saturate(hold, p.max_force_n), degree: free.degree }
}

/// Whether a lander at `position_m` that lands at `landing_m` stays linked to its critical
/// neighbours (the D nearest it hears): within `R_c - max_step` of each, so the link survives the
/// neighbour's own longest move. The test a hopping lander applies to the landing point its hop
/// planner predicts for the flight (which a capped hop, or one the field bends, may not make
/// where [`plan`] aimed).
pub fn keeps_links(
    scratch: &mut PlanScratch,
    p: &PlannerParams,
    own_id: LanderId,
    position_m: V2,
    neighbours: &[Beacon],
    landing_m: V2,
) -> bool {
    // no guard when the planner keeps none (a range too short for its longest step)
    if p.keep_range_m() <= 0.0 {
        return true;
    }
    let reach = p.comm_range_m - p.max_step_m();
    select_nearest(usize::from(p.degree), position_m, heard(neighbours, own_id), &mut scratch.critical);
    scratch.critical.iter().all(|c| dist2(landing_m, c.position_m) <= reach * reach)
}

/// A neighbour's weight at distance `r_m`: 1 within `comm_range_m - fade_m`, falling as a half
/// cosine to 0 at `comm_range_m` (1 everywhere without a fade).
fn fade_weight(p: &PlannerParams, r_m: f64) -> f64 {
    fade_at(p.comm_range_m, p.fade_m, r_m)
}

/// 1 within `range_m - fade_m`, a half cosine down to 0 at `range_m`, 0 beyond (1 if `fade_m` is 0).
fn fade_at(range_m: f64, fade_m: f64, r_m: f64) -> f64 {
    let inner = range_m - fade_m;
    if fade_m <= 0.0 || r_m <= inner {
        1.0
    } else if r_m >= range_m {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * (r_m - inner) / fade_m).cos())
    }
}

/// The start rule (hysteresis on the free force): a lander standing still (slower than
/// `settle_speed_m_s`), or asked to reverse its motion (the force against its velocity), moves
/// only for a force of at least `start_force_n`; a moving lander keeps moving down to the
/// deadband `min_force_n`. Near the swarm's equilibrium its neighbours' small moves keep nudging
/// a lander's net force across the deadband; without a start threshold above it, settled landers
/// creep a few centimetres every few steps and never count as settled.
fn starts(p: &PlannerParams, velocity_m_s: V2, force_n: V2) -> bool {
    let v2 = velocity_m_s[0] * velocity_m_s[0] + velocity_m_s[1] * velocity_m_s[1];
    let reversing = force_n[0] * velocity_m_s[0] + force_n[1] * velocity_m_s[1] < 0.0;
    let still = v2 < p.settle_speed_m_s * p.settle_speed_m_s;
    !(still || reversing) || force_n[0].hypot(force_n[1]) >= p.start_force_n
}

/// Rounds of cyclic projection in the link guard.
const GUARD_ROUNDS: usize = 32;

fn dist2(a: V2, b: V2) -> f64 {
    (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1])
}

fn saturate(f: V2, max: f64) -> V2 {
    let norm = (f[0] * f[0] + f[1] * f[1]).sqrt();
    if norm > max {
        let s = max / norm;
        [f[0] * s, f[1] * s]
    } else {
        f
    }
}

/// Unit vector from `from` to `at` (i.e. along r_i - r_j) and the distance. Coincident points
/// get a deterministic direction from the two ids, so the result is never NaN.
fn away(at: V2, from: V2, id_a: LanderId, id_b: LanderId) -> (V2, f64) {
    let d = [at[0] - from[0], at[1] - from[1]];
    let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if r < COINCIDENT_M {
        let angle = (u32::from(id_a) * 7919 + u32::from(id_b) * 104_729) as f64 * 0.618_033_988_75;
        return ([angle.cos(), angle.sin()], r);
    }
    ([d[0] / r, d[1] / r], r)
}

/// One lander's decision process: `tick -> action`, nothing else in or out.
#[derive(Clone, Debug)]
pub struct Lander {
    pub id: LanderId,
    pub params: PlannerParams,
    /// The planner's buffers (no state: a tick's action depends on the tick alone).
    scratch: PlanScratch,
}

impl Lander {
    pub fn new(id: LanderId, params: PlannerParams) -> Self {
        Lander { id, params, scratch: PlanScratch::default() }
    }

    /// Answer the tick for step k.
    pub fn step(&mut self, tick: &LanderTick) -> LanderAction {
        let plan = plan_with(
            &mut self.scratch,
            &self.params,
            self.id,
            tick.position_m,
            tick.velocity_m_s,
            &tick.neighbours,
            &tick.ranges,
            &tick.mission.goal,
        );
        let v = tick.velocity_m_s;
        let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
        let beacon = Beacon {
            lander_id: self.id,
            position_m: tick.position_m,
            heading_rad: tick.heading_rad,
            degree: plan.degree,
            hops_to_mothership: NO_ROUTE,
        };
        let report = LanderReport {
            lander_id: self.id,
            step: tick.step,
            position_m: tick.position_m,
            degree: plan.degree,
            settled: speed < self.params.settle_speed_m_s,
            records_made: 0,
            records_stored: 0,
        };
        LanderAction {
            step: tick.step,
            lander_id: self.id,
            force_n: plan.force_n,
            actuation: Default::default(),
            beacon,
            report,
            data: None,
        }
    }
}

#[cfg(test)]
mod tests;
