//! `hopswarm nsga2`: the NSGA-II library alone on a test problem with a known front (ZDT1-3,
//! DTLZ2), to validate it against other implementations and to time it.

use crate::cli::Nsga2Args;
use crate::common::{out, with_threads};
use crate::fail::{Failure, OrInput as _};
use hopswarm_evolve::problems::{Dtlz2, Zdt};
use hopswarm_evolve::{hypervolume, Nsga2, Nsga2Config, Problem, RealGenetics};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum TestProblem {
    Zdt1,
    Zdt2,
    Zdt3,
    Dtlz2,
}

/// The run's outcome: the final first front, seconds, evaluations.
pub struct Outcome {
    pub front: Vec<Vec<f64>>,
    pub seconds: f64,
    pub evaluations: u64,
}

/// `hopswarm nsga2`: prints the run and its hypervolume, writes the front with `--out`;
/// bad parameters are bad input.
pub fn command(a: Nsga2Args) -> Result<(), Failure> {
    let Nsga2Args { problem, population, generations, seed, threads, out: csv } = a;
    let outcome = with_threads(threads, || run(problem, population, generations, seed))?.or_input()?;
    if let Some(path) = &csv {
        write_front(path, &outcome.front)?;
    }
    out(&format!(
        "{}: population {population}, {generations} generations, {} evaluations in {:.3} s; \
         hypervolume {:.6} (reference point 1.1)\n",
        format!("{problem:?}").to_lowercase(),
        outcome.evaluations,
        outcome.seconds,
        hv(&outcome.front)
    ))
}

/// Run pymoo's default real-coded NSGA-II configuration on `problem`.
pub fn run(problem: TestProblem, population: usize, generations: usize, seed: u64) -> anyhow::Result<Outcome> {
    match problem {
        TestProblem::Zdt1 => solve(&Zdt::zdt1(30), Zdt::zdt1(30).bounds(), population, generations, seed),
        TestProblem::Zdt2 => solve(&Zdt::zdt2(30), Zdt::zdt2(30).bounds(), population, generations, seed),
        TestProblem::Zdt3 => solve(&Zdt::zdt3(30), Zdt::zdt3(30).bounds(), population, generations, seed),
        TestProblem::Dtlz2 => {
            let p = Dtlz2 { m: 3, n: 12 };
            solve(&p, p.bounds(), population, generations, seed)
        }
    }
}

fn solve<P: Problem<Genome = Vec<f64>>>(
    problem: &P,
    bounds: Vec<(f64, f64)>,
    population: usize,
    generations: usize,
    seed: u64,
) -> anyhow::Result<Outcome> {
    let genetics = RealGenetics::pymoo_defaults(bounds).validated()?;
    let cfg = Nsga2Config { population, generations, seed, eliminate_duplicates: true };
    let t0 = Instant::now();
    let last = Nsga2::new(problem, &genetics, cfg)?.run(|_| {});
    let seconds = t0.elapsed().as_secs_f64();
    let front = last.front(0).map(|m| m.objectives.clone()).collect();
    Ok(Outcome { front, seconds, evaluations: last.evaluations })
}

/// The hypervolume of a front with the reference point 1.1 in every objective.
pub fn hv(front: &[Vec<f64>]) -> f64 {
    let m = front.first().map_or(2, Vec::len);
    hypervolume(front, &vec![1.1; m])
}

/// Write `front` as CSV (`f1,f2[,f3]`).
pub fn write_front(path: &Path, front: &[Vec<f64>]) -> anyhow::Result<()> {
    let m = front.first().map_or(2, Vec::len);
    let mut f = std::io::BufWriter::new(
        std::fs::File::create(path).map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?,
    );
    let header: Vec<String> = (1..=m).map(|k| format!("f{k}")).collect();
    writeln!(f, "{}", header.join(","))?;
    for p in front {
        let row: Vec<String> = p.iter().map(|v| format!("{v:?}")).collect();
        writeln!(f, "{}", row.join(","))?;
    }
    f.flush()?;
    Ok(())
}
