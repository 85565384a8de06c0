//! The NSGA-II generational loop.
//!
//! Generation 0 is a random population (duplicates re-drawn when asked). Each generation then
//! draws parents by binary tournament on the crowded comparison (lower rank wins, then larger
//! crowding distance, then a coin), makes children two at a time through the [`Genetics`],
//! evaluates the children in parallel, and keeps the best `population` of parents and children
//! together: whole non-dominated fronts in order, the front that does not fit cut by crowding
//! distance (largest first, ties in a seeded random order).
//!
//! All random draws happen on the calling thread from one ChaCha8 stream seeded by
//! [`Nsga2Config::seed`]; only [`Problem::evaluate_all`] runs elsewhere (the rayon pool), and its results
//! are collected in index order. The run is therefore the same bits on any number of threads,
//! provided `evaluate` is a pure function of the genome.

use crate::sort::{crowding_distance, non_dominated_sort};
use crate::EvolveError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// What is optimised: a genome in, its objective vector out. Every objective is **minimised**.
pub trait Problem: Sync {
    type Genome: Clone + PartialEq + Send + Sync;
    /// The number of objectives.
    fn objectives(&self) -> usize;
    /// The objective vector of `genome` (length [`Problem::objectives`], finite values). Must be
    /// a pure function of the genome for the run to be reproducible.
    fn evaluate(&self, genome: &Self::Genome) -> Vec<f64>;
    /// The objective vectors of a whole generation, in order. By default each genome is
    /// evaluated on the rayon pool; a problem whose evaluations run elsewhere (other
    /// processes, other hosts) hands the batch on at once.
    fn evaluate_all(&self, genomes: &[Self::Genome]) -> Vec<Vec<f64>> {
        genomes.par_iter().map(|g| self.evaluate(g)).collect()
    }
}

/// How genomes are created and recombined.
pub trait Genetics: Sync {
    type Genome;
    /// A uniformly random genome.
    fn random(&self, rng: &mut ChaCha8Rng) -> Self::Genome;
    /// Two children of `a` and `b`: crossover (with the operator's probability), then mutation.
    fn mate(&self, a: &Self::Genome, b: &Self::Genome, rng: &mut ChaCha8Rng) -> [Self::Genome; 2];
}

/// The run's size and seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nsga2Config {
    /// Population size M (parents and children per generation), at least 2.
    pub population: usize,
    /// Generations after the initial population.
    pub generations: usize,
    pub seed: u64,
    /// Re-draw a child (or an initial genome) equal to one already in the population or
    /// among the children, as pymoo's NSGA-II does by default; gives up after
    /// [`MATING_ATTEMPTS`] rounds and then accepts duplicates.
    pub eliminate_duplicates: bool,
}

/// Rounds of mating (or random draws) tried to fill a population without duplicates.
pub const MATING_ATTEMPTS: usize = 100;

/// One evaluated member of a population.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Member<G> {
    pub genome: G,
    pub objectives: Vec<f64>,
    /// Non-dominated front index (0 = best), within the population it was ranked in.
    pub rank: usize,
    /// Crowding distance within its front (infinite at the front's extremes; kept as its bits
    /// when serialised, which JSON's numbers cannot hold).
    #[serde(with = "f64_bits")]
    pub crowding: f64,
}

/// An `f64` serialised as its IEEE 754 bits, so that infinities survive and every value comes
/// back exactly.
mod f64_bits {
    pub fn serialize<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(v.to_bits())
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        <u64 as serde::Deserialize>::deserialize(d).map(f64::from_bits)
    }
}

/// A ranked population after a generation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Population<G> {
    /// 0 for the initial population.
    pub generation: usize,
    /// Evaluations made so far in the run (initial population included).
    pub evaluations: u64,
    pub members: Vec<Member<G>>,
}

impl<G> Population<G> {
    /// The members of front `rank`.
    pub fn front(&self, rank: usize) -> impl Iterator<Item = &Member<G>> {
        self.members.iter().filter(move |m| m.rank == rank)
    }
}

/// An NSGA-II run over `problem` with `genetics`.
pub struct Nsga2<'a, P: Problem, G: Genetics<Genome = P::Genome>> {
    problem: &'a P,
    genetics: &'a G,
    cfg: Nsga2Config,
    rng: ChaCha8Rng,
}

impl<'a, P: Problem, G: Genetics<Genome = P::Genome>> Nsga2<'a, P, G> {
    /// A run; fails on a population below 2.
    pub fn new(problem: &'a P, genetics: &'a G, cfg: Nsga2Config) -> Result<Self, EvolveError> {
        if cfg.population < 2 {
            return Err(EvolveError::Population(cfg.population));
        }
        Ok(Nsga2 { problem, genetics, cfg, rng: ChaCha8Rng::seed_from_u64(cfg.seed) })
    }

    /// Run every generation, calling `observe` with the initial population and after each
    /// generation; the final population.
    pub fn run(self, mut observe: impl FnMut(&Population<P::Genome>)) -> Population<P::Genome> {
        self.run_from(None, |pop, _| observe(pop))
    }

    /// Continue from `start` (a population this run reached, with the random stream set back
    /// by [`Nsga2::resume`]), or from the start, to the last generation, calling `observe` after
    /// each new generation with the population and the random stream's position
    /// ([`Nsga2::word_pos`]): what a checkpoint keeps. A run continued from any of its
    /// checkpoints ends with the same bits as one never stopped.
    pub fn run_from(
        mut self,
        start: Option<Population<P::Genome>>,
        mut observe: impl FnMut(&Population<P::Genome>, u128),
    ) -> Population<P::Genome> {
        let mut pop = match start {
            Some(pop) => pop,
            None => {
                let pop = self.initial();
                observe(&pop, self.word_pos());
                pop
            }
        };
        while pop.generation < self.cfg.generations {
            pop = self.next(pop);
            observe(&pop, self.word_pos());
        }
        pop
    }

    /// The random stream's position: 32-bit words drawn so far.
    pub fn word_pos(&self) -> u128 {
        self.rng.get_word_pos()
    }

    /// This run with its random stream at `word_pos` (from [`Nsga2::word_pos`] at a
    /// checkpoint).
    pub fn resume(mut self, word_pos: u128) -> Self {
        self.rng.set_word_pos(word_pos);
        self
    }

    /// The evaluated, ranked initial population.
    pub fn initial(&mut self) -> Population<P::Genome> {
        let m = self.cfg.population;
        let mut genomes: Vec<P::Genome> = Vec::with_capacity(m);
        let mut attempts = 0;
        while genomes.len() < m {
            let g = self.genetics.random(&mut self.rng);
            attempts += 1;
            if self.cfg.eliminate_duplicates && attempts <= m * MATING_ATTEMPTS && genomes.contains(&g) {
                continue;
            }
            genomes.push(g);
        }
        let objectives = self.evaluate(&genomes);
        let mut members: Vec<Member<P::Genome>> = genomes
            .into_iter()
            .zip(objectives)
            .map(|(genome, objectives)| Member { genome, objectives, rank: 0, crowding: 0.0 })
            .collect();
        rank_in_place(&mut members);
        Population { generation: 0, evaluations: m as u64, members }
    }

    /// One generation: children of `parents`, then survival of the best `population`.
    pub fn next(&mut self, parents: Population<P::Genome>) -> Population<P::Genome> {
        let m = self.cfg.population;
        let children = self.offspring(&parents.members);
        let objectives = self.evaluate(&children);
        let mut all = parents.members;
        all.extend(children.into_iter().zip(objectives).map(|(genome, objectives)| Member {
            genome,
            objectives,
            rank: 0,
            crowding: 0.0,
        }));
        let members = self.survive(all, m);
        Population { generation: parents.generation + 1, evaluations: parents.evaluations + m as u64, members }
    }

    fn evaluate(&self, genomes: &[P::Genome]) -> Vec<Vec<f64>> {
        self.problem.evaluate_all(genomes)
    }

    /// `population` children by tournament selection and mating.
    fn offspring(&mut self, parents: &[Member<P::Genome>]) -> Vec<P::Genome> {
        let m = self.cfg.population;
        let mut children: Vec<P::Genome> = Vec::with_capacity(m + 1);
        let mut rounds = 0;
        while children.len() < m {
            rounds += 1;
            let a = self.tournament(parents);
            let b = self.tournament(parents);
            let pair = self.genetics.mate(&parents[a].genome, &parents[b].genome, &mut self.rng);
            for child in pair {
                if children.len() == m {
                    break;
                }
                let strict = self.cfg.eliminate_duplicates && rounds <= m * MATING_ATTEMPTS;
                if strict && (children.contains(&child) || parents.iter().any(|p| p.genome == child)) {
                    continue;
                }
                children.push(child);
            }
        }
        children
    }

    /// Binary tournament on the crowded comparison; the winner's index.
    fn tournament(&mut self, pop: &[Member<P::Genome>]) -> usize {
        let n = pop.len();
        let a = self.rng.random_range(0..n);
        let mut b = self.rng.random_range(0..n - 1);
        if b >= a {
            b += 1;
        }
        let (x, y) = (&pop[a], &pop[b]);
        if x.rank != y.rank {
            return if x.rank < y.rank { a } else { b };
        }
        if x.crowding != y.crowding {
            return if x.crowding > y.crowding { a } else { b };
        }
        if self.rng.random_bool(0.5) {
            a
        } else {
            b
        }
    }

    /// Elitist survival: whole fronts, the last one cut by crowding distance.
    fn survive(&mut self, all: Vec<Member<P::Genome>>, keep: usize) -> Vec<Member<P::Genome>> {
        let objectives: Vec<Vec<f64>> = all.iter().map(|m| m.objectives.clone()).collect();
        let fronts = non_dominated_sort(&objectives);
        let mut slots: Vec<Option<Member<P::Genome>>> = all.into_iter().map(Some).collect();
        let mut out = Vec::with_capacity(keep);
        for (rank, front) in fronts.iter().enumerate() {
            if out.len() == keep {
                break;
            }
            let crowding = crowding_distance(&objectives, front);
            let mut order: Vec<(usize, f64, u64)> =
                front.iter().zip(&crowding).map(|(&i, &c)| (i, c, self.rng.random::<u64>())).collect();
            if out.len() + front.len() > keep {
                // largest crowding first; equal distances in a seeded random order
                order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.2.cmp(&b.2)));
                order.truncate(keep - out.len());
                order.sort_by_key(|e| e.0);
            }
            for (i, c, _) in order {
                let mut member = slots[i].take().expect("each member survives once");
                member.rank = rank;
                member.crowding = c;
                out.push(member);
            }
        }
        out
    }
}

/// Rank and crowding of a whole population, in place.
fn rank_in_place<G>(members: &mut [Member<G>]) {
    let objectives: Vec<Vec<f64>> = members.iter().map(|m| m.objectives.clone()).collect();
    for (rank, front) in non_dominated_sort(&objectives).iter().enumerate() {
        for (&i, c) in front.iter().zip(crowding_distance(&objectives, front)) {
            members[i].rank = rank;
            members[i].crowding = c;
        }
    }
}
