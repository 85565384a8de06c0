//! One evaluation: run a scenario on the twin, measure, normalise, by one of two objective sets
//! ([`ObjectiveSet`]):
//! - **paper**: eqs 14-18, with the area of eq 13 taken as the disc union and eqs 15-17 clipped
//!   to [0, 1] (as printed, D_n can exceed 1 and (t40 - (t - t40)) / t40 = 2 - t / t40 is
//!   unbounded). The mean degree saturates at D_req in any dense swarm, and time and energy clip
//!   at 1 for every design faster or thriftier than the 40-lander reference, so this set cannot
//!   tell apart what the paper asks about: redundancy that survives the kills.
//! - **redundancy**: the same area; D_n the *minimum* degree of the survivors over D_req (clipped
//!   at 1), and 0 unless the survivors form one connected graph; T_n = 1 / (1 + t / t40) and
//!   E_n = 1 / (1 + e / e40), which keep ranking designs beyond the reference (0.5 at it).

use hopswarm_metrics::{components, CoverageGrid, CoverageScratch, Disc, Rect};
use hopswarm_scenario::{Model, Scenario};
use hopswarm_sim::Sim;
use hopswarm_world::{Standing, World, WorldError};

/// eq (18): weights of A_n, D_n, T_n, E_n in the overall fitness.
pub const WEIGHTS: [f64; 4] = [0.5, 0.25, 0.125, 0.125];

/// What one run of a design measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Landers deployed.
    pub landers: u16,
    /// Landers still active at the end (the killed ones are lost).
    pub live: u16,
    /// Coverage of the free target area by the union of the live landers' sensing discs, 0..1.
    pub coverage: f64,
    /// Mean number of live neighbours within R_c, over the live landers.
    pub mean_degree: f64,
    pub min_degree: u16,
    pub components: u16,
    /// Settling time t: steps until the coverage stays within [`SETTLE_BAND`] of its final
    /// value (1 if it always was).
    pub settle_steps: u64,
    /// The swarm's cumulative energy, J (planar: the work of the commanded forces; rigid
    /// body: wheel energy and jet kinetic energy).
    pub energy_j: f64,
    /// `energy_j` divided by the landers deployed, J.
    pub energy_per_lander_j: f64,
    /// Hops (planar: lander-steps with motion), all landers.
    pub hops: u64,
    /// Steps integrated: the scenario's steps, or fewer when the evaluation was cut short.
    pub steps_run: u64,
    /// Cut short as failed: the survivors stayed split for [`FRAGMENTED_S_TO_CUT`] (rigid body).
    /// The other fields are the state at the cut; the objectives are all zero.
    pub cut_short: bool,
}

/// Coverage band of the settling time: the swarm has settled once its coverage stays within
/// this (a fraction of the free area) of its final value.
pub const SETTLE_BAND: f64 = 0.01;
/// Scanlines of the per-step coverage used for the settling time (the final coverage uses the
/// scenario's `metrics.coverage_rows`); its error, about 1e-3, is well inside [`SETTLE_BAND`].
pub const TRAJECTORY_ROWS: usize = 200;

/// A rigid-body evaluation is cut short, and the design scores zero on every objective as one
/// that cannot be deployed ([`Measurement::cut_short`]), once its survivors have stayed split
/// (more than one connected group under the radio range R_c, or fewer than two left) for this
/// long after the kills were counted lost: twice the manoeuvre sequencer's orient timeout
/// (300 s, the longest the first phase of a hop may take), so every lander had the time for a
/// hop back. A swarm still split has lost what the mission asks of it, a network that relays
/// every lander's data (the paper's Sec. 6 degree requirement), and the rest of its run would
/// only rank failures. The references (the human design measured for t40 and e40,
/// [`crate::Job::whole`]) are never cut, and neither is the planar model (its 200 steps cost
/// milliseconds, and its protocol keeps the paper's reading).
pub const FRAGMENTED_S_TO_CUT: f64 = 600.0;

/// The steps after which an evaluation of `s` whose survivors stay split is cut
/// ([`FRAGMENTED_S_TO_CUT`] in control steps, at least one), or `None` when `s` is never cut
/// (the planar model).
pub fn cut_steps(s: &Scenario) -> Option<u64> {
    (s.dynamics.model == Model::RigidBody).then(|| ((FRAGMENTED_S_TO_CUT / s.dynamics.dt_s).ceil() as u64).max(1))
}

/// Counts the consecutive states in which the survivors are split, from the first state after
/// the kills were counted lost (`faults.kill_step + lockstep.lost_after_missed`: the world's
/// step then, the killed landers out of the survivors).
#[derive(Clone, Copy, Debug)]
pub struct SplitWatch {
    counted_from: u64,
    limit: u64,
    run: u64,
}

impl SplitWatch {
    /// For scenario `s` (its kills), cut after `limit` split states.
    pub fn of(s: &Scenario, limit: u64) -> SplitWatch {
        let counted_from =
            if s.faults.kill_fraction > 0.0 { s.faults.kill_step + u64::from(s.lockstep.lost_after_missed) } else { 0 };
        SplitWatch::new(counted_from, limit)
    }

    /// Counting the states from world step `counted_from` on, cut after `limit` split states.
    pub fn new(counted_from: u64, limit: u64) -> SplitWatch {
        SplitWatch { counted_from, limit, run: 0 }
    }

    /// The state after world step `step` (the world's [`World::step`] then) is `split` or not;
    /// whether the evaluation is cut here.
    pub fn observe(&mut self, step: u64, split: bool) -> bool {
        self.run = if split && step >= self.counted_from { self.run + 1 } else { 0 };
        self.run > 0 && self.run >= self.limit
    }
}

/// Run `world` (fresh, at step 0) to the end on the twin, or, rigid body, until its survivors
/// have stayed split for [`FRAGMENTED_S_TO_CUT`] ([`cut_steps`]); the measurement.
///
/// The settling time is the paper's "time step required for maximum coverage" (Sec. 7) read
/// as a settling time: the landers of the virtual-force planner never stop dithering by a
/// few centimetres, so "doesn't move further" is judged on the coverage, which does settle.
///
/// Only the steps from the last one back to the last step outside the band are needed: the
/// live landers' positions are kept for every step and the per-step coverage is computed
/// backwards from the end until that step is found (each value is the one a forward pass
/// computes, so the result is the same).
pub fn measure(world: World) -> Result<Measurement, WorldError> {
    let cut = cut_steps(world.scenario());
    measure_cut(world, cut)
}

/// [`measure`], cut after its survivors stayed split for `fragmented_steps` states (`None`:
/// never cut, the whole run).
pub fn measure_cut(world: World, fragmented_steps: Option<u64>) -> Result<Measurement, WorldError> {
    let grid = {
        let area = world.area();
        let discs: Vec<Disc> =
            world.obstacles().iter().map(|o| Disc { center: o.center_m, radius: o.radius_m }).collect();
        CoverageGrid::new(Rect { min: area.min_m, max: area.max_m }, &discs, TRAJECTORY_ROWS)
    };
    let sensing = world.scenario().sensing.sensing_range_m;
    let mut scratch = CoverageScratch::default();
    let mut sim = Sim::with_world(world);
    // step k's live positions are `live[ends[k - 1]..ends[k]]` (`ends[-1]` = 0)
    let steps = sim.world().scenario().steps as usize;
    let mut live = Vec::with_capacity(steps * sim.world().lander_count());
    let mut ends = Vec::with_capacity(steps);
    let comm_range = sim.world().scenario().radio.comm_range_m;
    let mut watch = fragmented_steps.map(|limit| SplitWatch::of(sim.world().scenario(), limit));
    let mut cut_short = false;
    while !sim.is_done() {
        sim.step_fast()?;
        let w = sim.world();
        let from = live.len();
        live.extend(
            w.bodies().iter().zip(w.standing()).filter(|(_, s)| **s == Standing::Active).map(|(b, _)| b.position_m),
        );
        ends.push(live.len());
        if let Some(watch) = &mut watch {
            let survivors = &live[from..];
            if watch.observe(w.step(), survivors.len() < 2 || components(survivors, comm_range) > 1) {
                cut_short = true;
                break;
            }
        }
    }
    let mut coverage = |k: usize| {
        let from = if k == 0 { 0 } else { ends[k - 1] };
        grid.coverage_with(&mut scratch, &live[from..ends[k]], sensing).fraction
    };
    let settled_from = match ends.len() {
        0 => 0,
        n => {
            let last = coverage(n - 1);
            (0..n - 1).rev().find(|&k| (coverage(k) - last).abs() > SETTLE_BAND).map_or(0, |k| k + 1)
        }
    };
    let landers = sim.world().lander_count() as u16;
    let m = sim.metrics();
    Ok(Measurement {
        landers,
        live: m.landers_live,
        coverage: m.coverage,
        mean_degree: m.mean_degree,
        min_degree: m.min_degree,
        components: m.components,
        settle_steps: settled_from as u64 + 1,
        energy_j: m.cumulative_energy_j,
        energy_per_lander_j: m.cumulative_energy_j / f64::from(landers.max(1)),
        hops: m.hops,
        steps_run: sim.world().step(),
        cut_short,
    })
}

/// Which energy the objective E_n compares with the reference's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnergyMeasure {
    /// The whole swarm's energy against the 40-lander swarm's ("the time required and energy
    /// dissipated by a 40-lander swarm", Sec. 7): more landers cost more.
    Swarm,
    /// Energy per lander ("the average energy consumed by each lander", Sec. 7).
    PerLander,
}

impl EnergyMeasure {
    pub fn of(self, m: &Measurement) -> f64 {
        match self {
            EnergyMeasure::Swarm => m.energy_j,
            EnergyMeasure::PerLander => m.energy_per_lander_j,
        }
    }
}

/// The reference values t40 and e40: the 40-lander human design measured on the same seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    pub t40_steps: f64,
    pub e40_j: f64,
    pub energy: EnergyMeasure,
}

impl Reference {
    /// From the human design's measurement; a zero reference (a swarm that never moved) is
    /// raised to one step and 1e-12 J so the ratios stay finite.
    pub fn from(m: &Measurement, energy: EnergyMeasure) -> Reference {
        Reference { t40_steps: (m.settle_steps as f64).max(1.0), e40_j: energy.of(m).max(1e-12), energy }
    }
}

/// How a measurement is scored (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ObjectiveSet {
    /// Kalita et al.'s eqs 14-18 as read here (mean degree, clipped time and energy).
    #[default]
    Paper,
    /// Minimum degree of a connected survivor graph; unclipped time and energy ratios.
    Redundancy,
}

impl ObjectiveSet {
    pub const ALL: [ObjectiveSet; 2] = [ObjectiveSet::Paper, ObjectiveSet::Redundancy];

    /// The set called `name` (`paper`, `redundancy`).
    pub fn named(name: &str) -> Option<ObjectiveSet> {
        ObjectiveSet::ALL.into_iter().find(|o| o.as_str() == name)
    }

    pub fn as_str(self) -> &'static str {
        match self {
            ObjectiveSet::Paper => "paper",
            ObjectiveSet::Redundancy => "redundancy",
        }
    }
}

/// The four normalised objectives, each in [0, 1], 1 best.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Fitness {
    /// A_n: coverage of the free area by the union of sensing discs (eq 13-14 as redefined).
    pub area: f64,
    /// D_n: paper, clip(mean degree / D_req, 0, 1) (eq 15, clipped); redundancy, clip(minimum
    /// degree of the survivors / D_req, 0, 1) when they are connected, else 0.
    pub degree: f64,
    /// T_n: paper, clip(2 - t / t40, 0, 1) (eq 16, clipped); redundancy, 1 / (1 + t / t40).
    pub time: f64,
    /// E_n: paper, clip(2 - e / e40, 0, 1) (eq 17, clipped); redundancy, 1 / (1 + e / e40).
    pub energy: f64,
}

impl Fitness {
    /// Zero on every objective: a design that cannot be measured or was cut short as failed.
    pub const ZERO: Fitness = Fitness { area: 0.0, degree: 0.0, time: 0.0, energy: 0.0 };

    /// Normalise `m` against `r` by the objective set `set`; `degree_required` is D_req, the
    /// mission's required degree (not the design's own D, which would let a design set its own
    /// bar).
    pub fn of(m: &Measurement, r: &Reference, degree_required: f64, set: ObjectiveSet) -> Fitness {
        if m.cut_short {
            return Fitness::ZERO;
        }
        let clip = |v: f64| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        let (t, e) = (m.settle_steps as f64 / r.t40_steps, r.energy.of(m) / r.e40_j);
        match set {
            ObjectiveSet::Paper => Fitness {
                area: clip(m.coverage),
                degree: clip(m.mean_degree / degree_required),
                time: clip(2.0 - t),
                energy: clip(2.0 - e),
            },
            ObjectiveSet::Redundancy => {
                let connected = m.live > 0 && m.components == 1;
                Fitness {
                    area: clip(m.coverage),
                    degree: if connected { clip(f64::from(m.min_degree) / degree_required) } else { 0.0 },
                    time: clip(1.0 / (1.0 + t)),
                    energy: clip(1.0 / (1.0 + e)),
                }
            }
        }
    }

    /// The objectives as an array in the order A_n, D_n, T_n, E_n.
    pub fn as_array(&self) -> [f64; 4] {
        [self.area, self.degree, self.time, self.energy]
    }

    /// eq (18): 0.5 A_n + 0.25 D_n + 0.125 T_n + 0.125 E_n.
    pub fn overall(&self) -> f64 {
        self.as_array().iter().zip(WEIGHTS).map(|(v, w)| v * w).sum()
    }

    /// The component-wise mean of several fitnesses.
    pub fn mean(all: &[Fitness]) -> Fitness {
        let n = all.len().max(1) as f64;
        let sum = |f: fn(&Fitness) -> f64| all.iter().map(f).sum::<f64>() / n;
        Fitness { area: sum(|f| f.area), degree: sum(|f| f.degree), time: sum(|f| f.time), energy: sum(|f| f.energy) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(coverage: f64, degree: f64, t: u64, e: f64) -> Measurement {
        Measurement {
            landers: 40,
            live: 36,
            coverage,
            mean_degree: degree,
            min_degree: 1,
            components: 1,
            settle_steps: t,
            energy_j: 40.0 * e,
            energy_per_lander_j: e,
            hops: 0,
            steps_run: 200,
            cut_short: false,
        }
    }

    #[test]
    fn a_split_is_cut_after_exactly_its_limit_of_states_from_the_counted_kills() {
        // kills at step 20 counted lost 3 steps later
        let mut w = SplitWatch::new(23, 5);
        // split before the kills are counted (states up to step 22) does not count
        assert!((0..23).all(|k| !w.observe(k, true)));
        // split for 4 states, then one group again: not cut, and the count starts over
        assert!((23..27).all(|k| !w.observe(k, true)));
        assert!(!w.observe(27, false));
        assert!((28..32).all(|k| !w.observe(k, true)));
        assert!(w.observe(32, true), "the 5th split state in a row is cut");
        // a limit of 0 is treated as 1: a connected state is never cut
        assert!(SplitWatch::new(0, 0).observe(0, true));
        assert!(!SplitWatch::new(0, 0).observe(0, false));
    }

    #[test]
    fn normalisation_clips_eqs_15_to_17_to_0_1() {
        let r = Reference { t40_steps: 100.0, e40_j: 2.0, energy: EnergyMeasure::PerLander };
        let f = Fitness::of(&m(0.6, 4.5, 150, 1.0), &r, 3.0, ObjectiveSet::Paper);
        assert_eq!(f, Fitness { area: 0.6, degree: 1.0, time: 0.5, energy: 1.0 });
        assert!((f.overall() - (0.3 + 0.25 + 0.0625 + 0.125)).abs() < 1e-15);
        let slow = Fitness::of(&m(0.6, 1.5, 250, 5.0), &r, 3.0, ObjectiveSet::Paper);
        assert_eq!((slow.degree, slow.time, slow.energy), (0.5, 0.0, 0.0));
        let swarm = Reference { energy: EnergyMeasure::Swarm, e40_j: 80.0, ..r };
        assert_eq!(Fitness::of(&m(0.6, 4.5, 150, 3.0), &swarm, 3.0, ObjectiveSet::Paper).energy, 0.5);
    }

    #[test]
    fn redundancy_scores_the_weakest_survivor_of_a_connected_swarm_and_ranks_beyond_the_reference() {
        let r = Reference { t40_steps: 100.0, e40_j: 2.0, energy: EnergyMeasure::PerLander };
        let set = ObjectiveSet::Redundancy;
        // a dense swarm (mean degree 4.5) whose weakest survivor has one neighbour: 1/3, where
        // the paper's set gives it the full 1
        let dense = m(0.6, 4.5, 150, 1.0);
        let f = Fitness::of(&dense, &r, 3.0, set);
        assert_eq!((f.area, f.degree), (0.6, 1.0 / 3.0));
        assert_eq!(Fitness::of(&dense, &r, 3.0, ObjectiveSet::Paper).degree, 1.0);
        // ... 3 or more: the full score; split in two: nothing, whatever its degrees
        assert_eq!(Fitness::of(&Measurement { min_degree: 4, ..dense }, &r, 3.0, set).degree, 1.0);
        assert_eq!(Fitness::of(&Measurement { min_degree: 4, components: 2, ..dense }, &r, 3.0, set).degree, 0.0);
        assert_eq!(Fitness::of(&Measurement { live: 0, components: 0, ..dense }, &r, 3.0, set).degree, 0.0);
        // time and energy: 0.5 at the reference, still ordered beyond it (the paper's set gives
        // every design at least as fast as the reference 1)
        assert_eq!(Fitness::of(&m(0.6, 4.5, 100, 2.0), &r, 3.0, set).time, 0.5);
        assert_eq!(Fitness::of(&m(0.6, 4.5, 100, 2.0), &r, 3.0, set).energy, 0.5);
        let (fast, faster) =
            (Fitness::of(&m(0.6, 4.5, 50, 1.0), &r, 3.0, set), Fitness::of(&m(0.6, 4.5, 25, 0.5), &r, 3.0, set));
        assert!(faster.time > fast.time && fast.time > 0.5 && faster.energy > fast.energy && fast.energy > 0.5);
        assert_eq!((fast.time, fast.energy), (1.0 / 1.5, 1.0 / 1.5));
        let paper = |t, e| Fitness::of(&m(0.6, 4.5, t, e), &r, 3.0, ObjectiveSet::Paper);
        assert_eq!((paper(50, 1.0).time, paper(25, 0.5).time), (1.0, 1.0));
    }
}
