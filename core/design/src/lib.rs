//! The paper's swarm design problem (Kalita et al. 2017, Sec. 7, Table 2, eqs (13)-(18)), with
//! eq (13) replaced by the disc-union coverage and eqs (15)-(17) clipped to [0, 1] (as printed,
//! D_n can exceed 1 and T_n = E_n = 2 - t / t40 is unbounded; see docs/model.md).
//!
//! - [`Design`]: the 19-bit genotype (N 7 bits, D 3 bits, C_cov 4 bits, C_com 5 bits;
//!   C_obs = C_cov) and its value ranges ([`Design::decode`]);
//! - [`measure`] runs a design on the in-process twin (the same cores as the distributed run)
//!   and [`Fitness::of`] turns the measurement into the four objectives, each in [0, 1] and
//!   maximised: coverage A_n (union of sensing discs), degree D_n = clip(mean degree / D_req),
//!   settling time T_n = clip(2 - t / t40) and energy E_n = clip(2 - e / e40) against the
//!   40-lander human design measured on the same seed ([`Reference`]; e is the swarm's energy
//!   by default, [`EnergyMeasure`]); eq (18) weighs them
//!   0.5 / 0.25 / 0.125 / 0.125 ([`Fitness::overall`]). [`ObjectiveSet::Redundancy`] scores
//!   instead the minimum degree of a connected survivor graph and unclipped time and energy
//!   ratios, 1 / (1 + t / t40) and 1 / (1 + e / e40);
//! - [`evolve`]: the paper's protocol: independent NSGA-II runs over the four objectives (eq 18
//!   only reports and picks the best), each on its own seed, every evaluation killing a seeded
//!   10 % of the landers before they settle.
//!
//! - [`Evaluator`]: where the evaluations run, in batches of [`Job`]s (a design on a seed);
//!   [`Local`] on this process's threads; the search's results are the same bits on any
//!   evaluator that measures each job with [`run_job`].
//!
//! No I/O: the caller supplies the base scenario, an evaluator (the local one takes a world
//! factory: the planar model needs nothing; the rigid-body model needs its terrain) and a
//! progress callback.

mod evaluate;
mod genotype;
mod objectives;
mod search;

pub use evaluate::{job_scenario, run_job, Evaluator, Job, Kills, Local};
pub use genotype::{Design, C_COM_STEP, C_COV_STEP, GENOME_BITS, MIN_LANDERS};
pub use objectives::{
    cut_steps, measure, measure_cut, EnergyMeasure, Fitness, Measurement, ObjectiveSet, Reference, SplitWatch,
    FRAGMENTED_S_TO_CUT, SETTLE_BAND, TRAJECTORY_ROWS, WEIGHTS,
};
pub use search::{
    evolve, evolve_from, score, Candidate, Checkpoint, DesignError, DesignProblem, EvolveConfig, EvolveOutcome,
    GenerationStats, Progress, RunOutcome, RunState, WorldFactory,
};
