//! The paper's protocol: independent NSGA-II runs over the four objectives, the best design
//! picked by eq (18) over the runs' seeds, and scoring designs on chosen seeds.

use crate::{measure, Design, EnergyMeasure, Fitness, Measurement, ObjectiveSet, Reference, GENOME_BITS};
use hopswarm_evolve::{BinaryCrossover, BinaryGenetics, BitMutation, Bits, EvolveError, Nsga2, Nsga2Config, Problem};
use hopswarm_scenario::seeds::{stream, Purpose};
use hopswarm_scenario::{Scenario, ScenarioError};
use hopswarm_world::{World, WorldError};
use rand::Rng;
use rayon::prelude::*;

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

    /// The scenario a run (or a scoring seed) evaluates on: `base` with `seed` and the kills.
    pub fn scenario(&self, base: &Scenario, seed: u64) -> Result<Scenario, ScenarioError> {
        let mut s = base.clone();
        s.seed = seed;
        s.faults.kill_fraction = self.kill_fraction;
        s.faults.kill_step = self.kill_step;
        s.validated("the evolution's base scenario")
    }
}

/// The design problem on one seed: genotype in, `-[A_n, D_n, T_n, E_n]` out (NSGA-II
/// minimises).
pub struct DesignProblem<'a> {
    pub scenario: Scenario,
    pub reference: Reference,
    pub degree_required: f64,
    pub objectives: ObjectiveSet,
    pub world: &'a WorldFactory<'a>,
    pub progress: &'a Progress<'a>,
}

impl DesignProblem<'_> {
    /// The measurement and fitness of `design` on this problem's seed.
    pub fn assess(&self, design: &Design) -> Result<(Measurement, Fitness), DesignError> {
        let s = design.apply(&self.scenario, "the evolution's base scenario")?;
        let m = measure((self.world)(&s)?)?;
        Ok((m, Fitness::of(&m, &self.reference, self.degree_required, self.objectives)))
    }
}

impl Problem for DesignProblem<'_> {
    type Genome = Bits;
    fn objectives(&self) -> usize {
        4
    }
    fn evaluate(&self, g: &Bits) -> Vec<f64> {
        // every genotype decodes to a valid design on a valid base (checked before the run);
        // should one still fail (e.g. no room to deploy), it scores zero everywhere
        let fit = self.assess(&Design::decode(g)).map(|(_, f)| f).unwrap_or(Fitness {
            area: 0.0,
            degree: 0.0,
            time: 0.0,
            energy: 0.0,
        });
        (self.progress)();
        fit.as_array().iter().map(|v| -v).collect()
    }
}

/// A member of a final front.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    pub genome: Bits,
    pub design: Design,
    pub fitness: Fitness,
    pub overall: f64,
}

/// Per-generation statistics of one run's population.
#[derive(Clone, Debug, PartialEq)]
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

fn candidate(genome: Bits, objectives: &[f64]) -> Candidate {
    let f = Fitness { area: -objectives[0], degree: -objectives[1], time: -objectives[2], energy: -objectives[3] };
    Candidate { design: Design::decode(&genome), genome, fitness: f, overall: f.overall() }
}

fn by_overall(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    b.overall.total_cmp(&a.overall).then(a.genome.cmp(&b.genome))
}

/// Run the protocol on `base` (the coverage scenario) against the `human` design.
pub fn evolve(
    base: &Scenario,
    human: &Design,
    cfg: &EvolveConfig,
    world: &WorldFactory,
    progress: &Progress,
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
    // every design must be a valid scenario on every seed: check the extremes up front
    let problems: Vec<DesignProblem> = (0..cfg.runs)
        .map(|r| {
            let scenario = cfg.scenario(base, cfg.seed + r as u64)?;
            for g in [Bits(vec![false; GENOME_BITS]), Bits(vec![true; GENOME_BITS])] {
                Design::decode(&g).apply(&scenario, "the evolution's base scenario")?;
            }
            let human_s = human.apply(&scenario, "the human design")?;
            let reference = Reference::from(&measure(world(&human_s)?)?, cfg.energy);
            let degree_required = cfg.degree_required;
            Ok(DesignProblem { scenario, reference, degree_required, objectives: cfg.objectives, world, progress })
        })
        .collect::<Result<_, DesignError>>()?;

    let runs: Vec<RunOutcome> = problems
        .par_iter()
        .enumerate()
        .map(|(r, problem)| -> Result<RunOutcome, DesignError> {
            let human_fit = problem.assess(human)?.1;
            let seed = stream(cfg.seed, Purpose::Evolution, r as u64).random::<u64>();
            let mut history = Vec::with_capacity(cfg.generations + 1);
            let last = Nsga2::new(problem, &genetics, Nsga2Config { seed, ..nsga })?.run(|pop| {
                let members: Vec<Candidate> =
                    pop.members.iter().map(|m| candidate(m.genome.clone(), &m.objectives)).collect();
                let fits: Vec<Fitness> = members.iter().map(|c| c.fitness).collect();
                let best = members.iter().min_by(|a, b| by_overall(a, b)).expect("a population").clone();
                history.push(GenerationStats {
                    generation: pop.generation,
                    evaluations: pop.evaluations,
                    best,
                    mean: Fitness::mean(&fits),
                    front_size: pop.front(0).count(),
                });
            });
            let mut front: Vec<Candidate> = last.front(0).map(|m| candidate(m.genome.clone(), &m.objectives)).collect();
            front.sort_by(by_overall);
            Ok(RunOutcome {
                seed: problem.scenario.seed,
                reference: problem.reference,
                human: human_fit,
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
    let mut scored: Vec<(Candidate, Vec<Fitness>)> = finalists
        .par_iter()
        .map(|c| -> Result<(Candidate, Vec<Fitness>), DesignError> {
            let per_run: Vec<Fitness> =
                problems.iter().map(|p| p.assess(&c.design).map(|(_, f)| f)).collect::<Result<_, _>>()?;
            let mean = Fitness::mean(&per_run);
            Ok((Candidate { fitness: mean, overall: mean.overall(), ..c.clone() }, per_run))
        })
        .collect::<Result<_, _>>()?;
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
    world: &WorldFactory,
) -> Result<Vec<Vec<(Measurement, Fitness)>>, DesignError> {
    cfg.check()?;
    let no_progress = || {};
    let problems: Vec<DesignProblem> = seeds
        .iter()
        .map(|&seed| {
            let scenario = cfg.scenario(base, seed)?;
            let human_s = human.apply(&scenario, "the human design")?;
            let reference = Reference::from(&measure(world(&human_s)?)?, cfg.energy);
            Ok(DesignProblem {
                scenario,
                reference,
                degree_required: cfg.degree_required,
                objectives: cfg.objectives,
                world,
                progress: &no_progress,
            })
        })
        .collect::<Result<_, DesignError>>()?;
    designs.iter().map(|d| problems.par_iter().map(|p| p.assess(d)).collect()).collect()
}
