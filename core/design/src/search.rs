//! The paper's protocol: independent NSGA-II runs over the four objectives, the best design
//! picked by eq (18) over the runs' seeds, and scoring designs on chosen seeds.

use crate::{Design, EnergyMeasure, Evaluator, Fitness, Job, Kills, Measurement, ObjectiveSet, Reference, GENOME_BITS};
use hopswarm_evolve::{
    BinaryCrossover, BinaryGenetics, BitMutation, Bits, EvolveError, Nsga2, Nsga2Config, Population, Problem,
};
use hopswarm_scenario::seeds::{stream, Purpose};
use hopswarm_scenario::{Scenario, ScenarioError};
use hopswarm_world::{World, WorldError};
use rand::Rng;
use rayon::prelude::*;
use std::sync::Mutex;

/// Builds the world of a scenario (the planar model: [`World::new`]; the rigid-body model: on
/// its terrain, with the gravity field loaded once by the caller).
pub type WorldFactory<'a> = dyn Fn(&Scenario) -> Result<World, ScenarioError> + Sync + 'a;
/// Called once after every evaluation (from any thread), for progress display.
pub type Progress<'a> = dyn Fn() + Sync + 'a;

/// Why the protocol cannot run.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Evolve(#[from] EvolveError),
    #[error(transparent)]
    World(#[from] WorldError),
    /// The evaluator could not measure (every worker gone, a job refused), or a job failed
    /// elsewhere, said as that evaluator says it.
    #[error("{0}")]
    Evaluator(String),
    #[error("evolution setting {key} = {value} is out of range (allowed: {allowed})")]
    OutOfRange { key: &'static str, value: String, allowed: &'static str },
}

/// The protocol's settings; [`EvolveConfig::paper`] gives the paper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvolveConfig {
    pub population: usize,
    pub generations: usize,
    /// Probability that a pair of parents is crossed.
    pub crossover_prob: f64,
    /// Probability that a child gets one random bit flipped (per individual).
    pub mutation_prob: f64,
    pub crossover: BinaryCrossover,
    /// Independent runs; run r evaluates on scenario seed `seed + r`.
    pub runs: usize,
    pub seed: u64,
    /// Fraction of the landers killed in every evaluation, at `kill_step`.
    pub kill_fraction: f64,
    pub kill_step: u64,
    /// D_req in D_n = mean degree / D_req.
    pub degree_required: f64,
    /// The energy E_n compares.
    pub energy: EnergyMeasure,
    /// How the measurements are scored.
    pub objectives: ObjectiveSet,
    /// Best members (by eq 18) of each run's final front re-scored on every run's seed to pick
    /// the best design.
    pub finalists_per_run: usize,
}

impl EvolveConfig {
    /// The paper's protocol: population 50, 40 generations, crossover 0.8, mutation 0.2,
    /// 5 runs, 10 % killed (at step 20 of 200, while the swarm still spreads), D_req 3 (the
    /// paper's Sec. 6 requirement), the swarm's energy, single-point crossover, the paper's
    /// objectives.
    pub fn paper() -> EvolveConfig {
        EvolveConfig {
            population: 50,
            generations: 40,
            crossover_prob: 0.8,
            mutation_prob: 0.2,
            crossover: BinaryCrossover::SinglePoint,
            runs: 5,
            seed: 1,
            kill_fraction: 0.1,
            kill_step: 20,
            degree_required: 3.0,
            energy: EnergyMeasure::Swarm,
            objectives: ObjectiveSet::Paper,
            finalists_per_run: 5,
        }
    }

    fn check(&self) -> Result<(), DesignError> {
        if self.runs == 0 {
            return Err(DesignError::OutOfRange { key: "runs", value: "0".into(), allowed: "at least 1" });
        }
        if !(self.degree_required.is_finite() && self.degree_required > 0.0) {
            let value = self.degree_required.to_string();
            return Err(DesignError::OutOfRange { key: "degree_required", value, allowed: "a finite number > 0" });
        }
        Ok(())
    }

    /// The protocol's kills.
    pub fn kills(&self) -> Kills {
        Kills { fraction: self.kill_fraction, step: self.kill_step }
    }

    /// The scenario a run (or a scoring seed) evaluates on: `base` with `seed` and the kills.
    pub fn scenario(&self, base: &Scenario, seed: u64) -> Result<Scenario, ScenarioError> {
        crate::evaluate::protocol_scenario(base, self.kills(), seed)
    }
}

/// The design problem on one seed: genotype in, `-[A_n, D_n, T_n, E_n]` out (NSGA-II
/// minimises). Each generation goes to the evaluator as one batch.
pub struct DesignProblem<'a> {
    base: &'a Scenario,
    kills: Kills,
    seed: u64,
    reference: Reference,
    degree_required: f64,
    objectives: ObjectiveSet,
    evaluator: &'a dyn Evaluator,
    progress: &'a Progress<'a>,
    /// The evaluator's first failure: the search stops with it.
    failure: Mutex<Option<DesignError>>,
}

impl DesignProblem<'_> {
    /// The fitness of `m` against this seed's reference.
    fn fitness(&self, m: &Measurement) -> Fitness {
        Fitness::of(m, &self.reference, self.degree_required, self.objectives)
    }

    /// The fitness of every job; a design that cannot be measured (e.g. no room to deploy)
    /// scores zero everywhere, and a failed evaluator is kept for the search to report.
    fn fitnesses(&self, jobs: &[Job]) -> Vec<Fitness> {
        if self.failed() {
            return vec![Fitness::ZERO; jobs.len()];
        }
        match self.evaluator.measure(self.base, self.kills, jobs) {
            Ok(ms) => ms.iter().map(|m| m.as_ref().map_or(Fitness::ZERO, |m| self.fitness(m))).collect(),
            Err(e) => {
                self.failure.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                vec![Fitness::ZERO; jobs.len()]
            }
        }
    }

    fn failed(&self) -> bool {
        self.failure.lock().unwrap_or_else(|p| p.into_inner()).is_some()
    }

    fn take_failure(&self) -> Option<DesignError> {
        self.failure.lock().unwrap_or_else(|p| p.into_inner()).take()
    }
}

impl Problem for DesignProblem<'_> {
    type Genome = Bits;
    fn objectives(&self) -> usize {
        4
    }
    fn evaluate(&self, g: &Bits) -> Vec<f64> {
        self.evaluate_all(std::slice::from_ref(g)).remove(0)
    }
    fn evaluate_all(&self, genomes: &[Bits]) -> Vec<Vec<f64>> {
        let jobs: Vec<Job> =
            genomes.iter().map(|g| Job { design: Design::decode(g), seed: self.seed, whole: false }).collect();
        let fits = self.fitnesses(&jobs);
        for _ in genomes {
            (self.progress)();
        }
        fits.iter().map(|f| f.as_array().iter().map(|v| -v).collect()).collect()
    }
}

/// A member of a final front.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Candidate {
    pub genome: Bits,
    pub design: Design,
    pub fitness: Fitness,
    pub overall: f64,
}

/// Per-generation statistics of one run's population.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GenerationStats {
    pub generation: usize,
    pub evaluations: u64,
    /// The member with the best eq (18) value.
    pub best: Candidate,
    /// The population's mean objectives.
    pub mean: Fitness,
    /// Size of the first non-dominated front.
    pub front_size: usize,
}

/// One run of the protocol.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    pub seed: u64,
    pub reference: Reference,
    /// The human design's fitness on this seed (T_n and E_n are 1 by construction).
    pub human: Fitness,
    pub history: Vec<GenerationStats>,
    /// The final first front, by descending eq (18) value.
    pub front: Vec<Candidate>,
}

/// The whole protocol's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct EvolveOutcome {
    pub runs: Vec<RunOutcome>,
    /// Finalists re-scored on every run's seed: (candidate with mean fitness, per-run fitness),
    /// by descending mean eq (18) value.
    pub finalists: Vec<(Candidate, Vec<Fitness>)>,
}

impl EvolveOutcome {
    /// The best design by mean eq (18) over the runs' seeds.
    pub fn best(&self) -> &Candidate {
        &self.finalists[0].0
    }
}

/// One run's state after a generation: what continues it bit for bit ([`evolve_from`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunState {
    pub population: Population<Bits>,
    /// The run's random stream position ([`Nsga2::word_pos`]), in decimal.
    pub rng_word_pos: String,
    /// The statistics of every generation so far.
    pub history: Vec<GenerationStats>,
}

/// Called with a run's index and its state after each of its generations (from any thread):
/// a checkpoint.
pub type Checkpoint<'a> = dyn Fn(usize, &RunState) + Sync + 'a;

fn candidate(genome: Bits, objectives: &[f64]) -> Candidate {
    let f = Fitness { area: -objectives[0], degree: -objectives[1], time: -objectives[2], energy: -objectives[3] };
    Candidate { design: Design::decode(&genome), genome, fitness: f, overall: f.overall() }
}

/// The statistics of one generation's population.
fn generation_stats(pop: &Population<Bits>) -> GenerationStats {
    let members: Vec<Candidate> = pop.members.iter().map(|m| candidate(m.genome.clone(), &m.objectives)).collect();
    let fits: Vec<Fitness> = members.iter().map(|c| c.fitness).collect();
    let best = members.iter().min_by(|a, b| by_overall(a, b)).expect("a population").clone();
    GenerationStats {
        generation: pop.generation,
        evaluations: pop.evaluations,
        best,
        mean: Fitness::mean(&fits),
        front_size: pop.front(0).count(),
    }
}

fn by_overall(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    b.overall.total_cmp(&a.overall).then(a.genome.cmp(&b.genome))
}

/// The measurements of `jobs`, every one required (a failed job fails the whole call).
fn measure_all(
    evaluator: &dyn Evaluator,
    base: &Scenario,
    kills: Kills,
    jobs: &[Job],
) -> Result<Vec<Measurement>, DesignError> {
    evaluator.measure(base, kills, jobs)?.into_iter().collect()
}

/// The protocol's scenario on every seed checked, with the extreme designs and the human one
/// (so that every genotype decodes to a valid scenario), and the human design measured on
/// each: the references.
fn references(
    base: &Scenario,
    human: &Design,
    seeds: &[u64],
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
) -> Result<Vec<Measurement>, DesignError> {
    for &seed in seeds {
        let scenario = cfg.scenario(base, seed)?;
        for g in [Bits(vec![false; GENOME_BITS]), Bits(vec![true; GENOME_BITS])] {
            Design::decode(&g).apply(&scenario, "the evolution's base scenario")?;
        }
        human.apply(&scenario, "the human design")?;
    }
    let jobs: Vec<Job> = seeds.iter().map(|&seed| Job { design: *human, seed, whole: true }).collect();
    measure_all(evaluator, base, cfg.kills(), &jobs)
}

/// One problem per seed, against the human design's measurement on it.
fn problems<'a>(
    base: &'a Scenario,
    seeds: &[u64],
    human: &[Measurement],
    cfg: &EvolveConfig,
    evaluator: &'a dyn Evaluator,
    progress: &'a Progress<'a>,
) -> Vec<DesignProblem<'a>> {
    seeds
        .iter()
        .zip(human)
        .map(|(&seed, m)| DesignProblem {
            base,
            kills: cfg.kills(),
            seed,
            reference: Reference::from(m, cfg.energy),
            degree_required: cfg.degree_required,
            objectives: cfg.objectives,
            evaluator,
            progress,
            failure: Mutex::new(None),
        })
        .collect()
}

/// Run the protocol on `base` (the coverage scenario) against the `human` design, every
/// evaluation on `evaluator`.
pub fn evolve(
    base: &Scenario,
    human: &Design,
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
    progress: &Progress,
) -> Result<EvolveOutcome, DesignError> {
    evolve_from(base, human, cfg, evaluator, progress, &[], &|_, _| {})
}

/// [`evolve`], each run continued from its state in `from` (if there: a checkpoint of the same
/// protocol) and `checkpoint` called after each generation. Continued from any checkpoints,
/// the outcome is the same bits as a search never stopped.
pub fn evolve_from(
    base: &Scenario,
    human: &Design,
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
    progress: &Progress,
    from: &[Option<RunState>],
    checkpoint: &Checkpoint,
) -> Result<EvolveOutcome, DesignError> {
    cfg.check()?;
    let genetics = BinaryGenetics::new(
        GENOME_BITS,
        cfg.crossover,
        cfg.crossover_prob,
        BitMutation::OneBitPerIndividual(cfg.mutation_prob),
    )?;
    let nsga =
        Nsga2Config { population: cfg.population, generations: cfg.generations, seed: 0, eliminate_duplicates: true };
    if nsga.population < 2 {
        return Err(EvolveError::Population(nsga.population).into());
    }
    let seeds: Vec<u64> = (0..cfg.runs).map(|r| cfg.seed + r as u64).collect();
    let human_m = references(base, human, &seeds, cfg, evaluator)?;
    let problems = problems(base, &seeds, &human_m, cfg, evaluator, progress);

    let runs: Vec<RunOutcome> = problems
        .par_iter()
        .zip(&human_m)
        .enumerate()
        .map(|(r, (problem, human_m))| -> Result<RunOutcome, DesignError> {
            let seed = stream(cfg.seed, Purpose::Evolution, r as u64).random::<u64>();
            let start = from.get(r).cloned().flatten();
            let mut run = Nsga2::new(problem, &genetics, Nsga2Config { seed, ..nsga })?;
            let (mut history, start) = match start {
                Some(s) => {
                    let pos = s.rng_word_pos.parse::<u128>().map_err(|_| {
                        let value = s.rng_word_pos.clone();
                        DesignError::OutOfRange { key: "rng_word_pos", value, allowed: "a decimal integer" }
                    })?;
                    run = run.resume(pos);
                    (s.history, Some(s.population))
                }
                None => (Vec::with_capacity(cfg.generations + 1), None),
            };
            let last = run.run_from(start, |pop, pos| {
                history.push(generation_stats(pop));
                // a failed evaluator's zero scores are never kept for a resume
                if !problem.failed() {
                    let state =
                        RunState { population: pop.clone(), rng_word_pos: pos.to_string(), history: history.clone() };
                    checkpoint(r, &state);
                }
            });
            if let Some(e) = problem.take_failure() {
                return Err(e);
            }
            let mut front: Vec<Candidate> = last.front(0).map(|m| candidate(m.genome.clone(), &m.objectives)).collect();
            front.sort_by(by_overall);
            Ok(RunOutcome {
                seed: problem.seed,
                reference: problem.reference,
                human: problem.fitness(human_m),
                history,
                front,
            })
        })
        .collect::<Result<_, _>>()?;

    // finalists: the best few of each final front, re-scored on every run's seed
    let mut finalists: Vec<Candidate> = Vec::new();
    for run in &runs {
        for c in run.front.iter().take(cfg.finalists_per_run) {
            if !finalists.iter().any(|f| f.genome == c.genome) {
                finalists.push(c.clone());
            }
        }
    }
    let jobs: Vec<Job> =
        finalists.iter().flat_map(|c| seeds.iter().map(|&seed| Job { design: c.design, seed, whole: false })).collect();
    let measured = measure_all(evaluator, base, cfg.kills(), &jobs)?;
    let mut scored: Vec<(Candidate, Vec<Fitness>)> = finalists
        .iter()
        .zip(measured.chunks(seeds.len().max(1)))
        .map(|(c, ms)| {
            let per_run: Vec<Fitness> = problems.iter().zip(ms).map(|(p, m)| p.fitness(m)).collect();
            let mean = Fitness::mean(&per_run);
            (Candidate { fitness: mean, overall: mean.overall(), ..c.clone() }, per_run)
        })
        .collect();
    scored.sort_by(|a, b| by_overall(&a.0, &b.0));
    Ok(EvolveOutcome { runs, finalists: scored })
}

/// Score `designs` on each of `seeds` (the scenario `base` with that seed and the protocol's
/// kills), normalised against `human` on the same seed; per design, per seed:
/// (measurement, fitness).
pub fn score(
    base: &Scenario,
    human: &Design,
    designs: &[Design],
    seeds: &[u64],
    cfg: &EvolveConfig,
    evaluator: &dyn Evaluator,
) -> Result<Vec<Vec<(Measurement, Fitness)>>, DesignError> {
    cfg.check()?;
    let no_progress = || {};
    let human_m = references(base, human, seeds, cfg, evaluator)?;
    let problems = problems(base, seeds, &human_m, cfg, evaluator, &no_progress);
    let jobs: Vec<Job> =
        designs.iter().flat_map(|&design| seeds.iter().map(move |&seed| Job { design, seed, whole: false })).collect();
    let measured = measure_all(evaluator, base, cfg.kills(), &jobs)?;
    Ok(measured
        .chunks(seeds.len().max(1))
        .take(designs.len())
        .map(|ms| problems.iter().zip(ms).map(|(p, m)| (*m, p.fitness(m))).collect())
        .collect())
}
