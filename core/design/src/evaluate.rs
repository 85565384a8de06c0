//! Where the protocol's evaluations run. Every evaluation is a [`Job`]: a design on the
//! protocol's scenario for one seed, a pure function of the base scenario, the kills and the
//! job. The search hands whole batches (a generation, the references, the finalists) to an
//! [`Evaluator`]: [`Local`] runs them on this process's rayon pool; another evaluator may run
//! them in other processes or on other hosts, and the search's results are the same bits as
//! long as each job is measured by the same code.

use crate::{cut_steps, measure_cut, Design, DesignError, Measurement, WorldFactory};
use hopswarm_scenario::{Scenario, ScenarioError};
use rayon::prelude::*;

/// The protocol's kills: this fraction of the landers is lost at `step` in every evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kills {
    pub fraction: f64,
    pub step: u64,
}

/// One evaluation: `design` on the protocol's scenario for `seed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Job {
    pub design: Design,
    pub seed: u64,
    /// Measured to the end, never cut short ([`crate::FRAGMENTED_S_TO_CUT`]): the references,
    /// whose settling time and energy normalise every design on their seed.
    pub whole: bool,
}

/// The protocol's scenario for `seed`: `base` with that seed and the kills, checked.
pub fn protocol_scenario(base: &Scenario, kills: Kills, seed: u64) -> Result<Scenario, ScenarioError> {
    let mut s = base.clone();
    s.seed = seed;
    s.faults.kill_fraction = kills.fraction;
    s.faults.kill_step = kills.step;
    s.validated("the evolution's base scenario")
}

/// The scenario a job runs: the protocol's scenario for its seed, then the design.
pub fn job_scenario(base: &Scenario, kills: Kills, job: &Job) -> Result<Scenario, DesignError> {
    let s = protocol_scenario(base, kills, job.seed)?;
    Ok(job.design.apply(&s, "the evolution's base scenario")?)
}

/// Measure one job on this thread, its world made by `world`.
pub fn run_job(base: &Scenario, kills: Kills, job: &Job, world: &WorldFactory) -> Result<Measurement, DesignError> {
    let s = job_scenario(base, kills, job)?;
    let cut = if job.whole { None } else { cut_steps(&s) };
    Ok(measure_cut(world(&s)?, cut)?)
}

/// Where the jobs of a search run.
pub trait Evaluator: Sync {
    /// The measurement of every job of `jobs` on `base` with `kills`, in the jobs' order, or why
    /// that job has none (a design that cannot be deployed); `Err` when the evaluator itself
    /// fails (no worker left), which stops the search.
    #[allow(clippy::type_complexity)]
    fn measure(
        &self,
        base: &Scenario,
        kills: Kills,
        jobs: &[Job],
    ) -> Result<Vec<Result<Measurement, DesignError>>, DesignError>;
}

/// Evaluations on this process's rayon pool.
pub struct Local<'a> {
    pub world: &'a WorldFactory<'a>,
}

impl Evaluator for Local<'_> {
    fn measure(
        &self,
        base: &Scenario,
        kills: Kills,
        jobs: &[Job],
    ) -> Result<Vec<Result<Measurement, DesignError>>, DesignError> {
        Ok(jobs.par_iter().map(|j| run_job(base, kills, j, self.world)).collect())
    }
}
