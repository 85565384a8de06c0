//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002), generic over genotype and objectives.
//!
//! A pure library: no I/O, no clock, no global state. Randomness comes from one seeded
//! [`ChaCha8Rng`](rand_chacha::ChaCha8Rng) drawn on the calling thread only; evaluations fan out
//! with rayon and come back in index order, so a run is the same bits whatever the thread count.
//!
//! - [`Problem`]: what is optimised (genome in, objective vector out, **every objective
//!   minimised**; negate an objective to maximise it);
//! - [`Genetics`]: how genomes are made and recombined: [`BinaryGenetics`] (single-point or
//!   uniform crossover, bit-flip mutation) and [`RealGenetics`] (simulated binary crossover and
//!   polynomial mutation within bounds, Deb & Agrawal 1995, Deb & Goyal 1996);
//! - [`Nsga2`]: the algorithm: fast non-dominated sorting, crowding distance, binary tournament
//!   on the crowded comparison, elitist survival over parents and children, with optional
//!   elimination of duplicate offspring (as pymoo does by default);
//! - [`hypervolume`]: the exact hypervolume indicator (any number of objectives);
//! - [`problems`]: ZDT1, ZDT2, ZDT3 and DTLZ2, for validation against other implementations.
//!
//! ```
//! use hopswarm_evolve::{hypervolume, problems::Zdt, Nsga2, Nsga2Config, RealGenetics};
//! let problem = Zdt::zdt1(30);
//! let genetics = RealGenetics::pymoo_defaults(vec![(0.0, 1.0); 30]);
//! let cfg = Nsga2Config { population: 40, generations: 100, seed: 7, eliminate_duplicates: true };
//! let last = Nsga2::new(&problem, &genetics, cfg).unwrap().run(|_| {});
//! let front: Vec<Vec<f64>> = last.front(0).map(|m| m.objectives.clone()).collect();
//! assert!(hypervolume(&front, &[1.1, 1.1]) > 0.4);
//! ```

mod binary;
mod error;
mod hv;
mod nsga2;
pub mod problems;
mod real;
mod sort;

pub use binary::{BinaryCrossover, BinaryGenetics, BitMutation, Bits};
pub use error::EvolveError;
pub use hv::hypervolume;
pub use nsga2::{Genetics, Member, Nsga2, Nsga2Config, Population, Problem};
pub use real::RealGenetics;
pub use sort::{crowding_distance, dominates, non_dominated_sort};
