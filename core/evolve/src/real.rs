//! Real-coded genotypes within bounds: simulated binary crossover (SBX, Deb & Agrawal 1995) and
//! polynomial mutation (Deb & Goyal 1996), in the bounded forms of Deb's NSGA-II code, with the
//! conventions and defaults of pymoo 0.6 (`SBX(eta=15, prob=0.9)`, each variable crossed with
//! probability 1/2 and the children's values swapped with probability 1/2; `PM(eta=20)` with a
//! per-variable probability min(1/2, 1/n)).

use crate::binary::check_probability;
use crate::{EvolveError, Genetics};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Parents closer than this in a variable are not crossed in it.
const SBX_EPS: f64 = 1e-14;

/// SBX and polynomial mutation over variables in `bounds`.
#[derive(Clone, Debug, PartialEq)]
pub struct RealGenetics {
    /// `(lower, upper)` per variable.
    pub bounds: Vec<(f64, f64)>,
    /// Probability that a pair of parents is crossed (else the children are copies).
    pub crossover_prob: f64,
    /// SBX distribution index eta_c (larger: children nearer the parents).
    pub eta_c: f64,
    /// Probability that a variable takes part in a crossing.
    pub crossover_var_prob: f64,
    /// Probability that a child's variable is mutated.
    pub mutation_var_prob: f64,
    /// Polynomial mutation distribution index eta_m.
    pub eta_m: f64,
}

impl RealGenetics {
    /// pymoo 0.6's NSGA-II defaults over `bounds`: crossover 0.9, eta_c 15, eta_m 20, mutation
    /// probability min(1/2, 1/n) per variable.
    pub fn pymoo_defaults(bounds: Vec<(f64, f64)>) -> Self {
        let n = bounds.len().max(1) as f64;
        RealGenetics {
            bounds,
            crossover_prob: 0.9,
            eta_c: 15.0,
            crossover_var_prob: 0.5,
            mutation_var_prob: (1.0 / n).min(0.5),
            eta_m: 20.0,
        }
    }

    /// Check the bounds, the probabilities and the indices.
    pub fn validated(self) -> Result<Self, EvolveError> {
        if self.bounds.is_empty() {
            return Err(EvolveError::EmptyGenome("variable"));
        }
        for (index, &(lower, upper)) in self.bounds.iter().enumerate() {
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(EvolveError::Bounds { index, lower, upper });
            }
        }
        check_probability("crossover probability", self.crossover_prob)?;
        check_probability("crossover variable probability", self.crossover_var_prob)?;
        check_probability("mutation probability", self.mutation_var_prob)?;
        for (name, value) in [("eta_c", self.eta_c), ("eta_m", self.eta_m)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(EvolveError::Index { name, value });
            }
        }
        Ok(self)
    }

    fn sbx(&self, x: &mut [f64], y: &mut [f64], rng: &mut ChaCha8Rng) {
        let eta = self.eta_c;
        for (k, &(xl, xu)) in self.bounds.iter().enumerate() {
            if !rng.random_bool(self.crossover_var_prob) || (x[k] - y[k]).abs() <= SBX_EPS {
                continue;
            }
            let (y1, y2) = if x[k] < y[k] { (x[k], y[k]) } else { (y[k], x[k]) };
            let delta = y2 - y1;
            let u: f64 = rng.random();
            let betaq = |beta: f64| {
                let alpha = 2.0 - beta.powf(-(eta + 1.0));
                if u <= 1.0 / alpha {
                    (u * alpha).powf(1.0 / (eta + 1.0))
                } else {
                    (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
                }
            };
            let c1 = 0.5 * ((y1 + y2) - betaq(1.0 + 2.0 * (y1 - xl) / delta) * delta);
            let c2 = 0.5 * ((y1 + y2) + betaq(1.0 + 2.0 * (xu - y2) / delta) * delta);
            let (c1, c2) = if rng.random_bool(0.5) { (c2, c1) } else { (c1, c2) };
            x[k] = c1.clamp(xl, xu);
            y[k] = c2.clamp(xl, xu);
        }
    }

    fn polynomial_mutation(&self, x: &mut [f64], rng: &mut ChaCha8Rng) {
        let eta = self.eta_m;
        let power = 1.0 / (eta + 1.0);
        for (k, &(xl, xu)) in self.bounds.iter().enumerate() {
            if !rng.random_bool(self.mutation_var_prob) {
                continue;
            }
            let span = xu - xl;
            let u: f64 = rng.random();
            let deltaq = if u <= 0.5 {
                let xy = 1.0 - (x[k] - xl) / span;
                (2.0 * u + (1.0 - 2.0 * u) * xy.powf(eta + 1.0)).powf(power) - 1.0
            } else {
                let xy = 1.0 - (xu - x[k]) / span;
                1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy.powf(eta + 1.0)).powf(power)
            };
            x[k] = (x[k] + deltaq * span).clamp(xl, xu);
        }
    }
}

impl Genetics for RealGenetics {
    type Genome = Vec<f64>;

    fn random(&self, rng: &mut ChaCha8Rng) -> Vec<f64> {
        self.bounds.iter().map(|&(lo, hi)| lo + (hi - lo) * rng.random::<f64>()).collect()
    }

    fn mate(&self, a: &Vec<f64>, b: &Vec<f64>, rng: &mut ChaCha8Rng) -> [Vec<f64>; 2] {
        let (mut x, mut y) = (a.clone(), b.clone());
        if rng.random_bool(self.crossover_prob) {
            self.sbx(&mut x, &mut y, rng);
        }
        self.polynomial_mutation(&mut x, rng);
        self.polynomial_mutation(&mut y, rng);
        [x, y]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn children_stay_in_bounds_and_centre_on_the_parents() {
        let ops = RealGenetics::pymoo_defaults(vec![(0.0, 1.0); 4]).validated().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (a, b) = (vec![0.2, 0.0, 1.0, 0.5], vec![0.6, 0.0, 0.9, 0.5]);
        let mut mean0 = 0.0;
        let trials = 20_000;
        for _ in 0..trials {
            let [x, y] = ops.mate(&a, &b, &mut rng);
            assert!(x.iter().chain(&y).all(|v| (0.0..=1.0).contains(v)));
            mean0 += x[0] + y[0];
        }
        // SBX is mean-preserving away from the bounds: the children's mean stays at 0.4
        let mean = mean0 / (2.0 * trials as f64);
        assert!((mean - 0.4).abs() < 0.01, "{mean}");
    }

    #[test]
    fn bad_bounds_and_rates_are_refused() {
        let e = RealGenetics::pymoo_defaults(vec![(0.0, 1.0), (2.0, 2.0)]).validated().unwrap_err();
        assert_eq!(e.to_string(), "bounds of variable 1: lower 2 must be finite and below upper 2");
        let mut g = RealGenetics::pymoo_defaults(vec![(0.0, 1.0)]);
        g.crossover_prob = f64::NAN;
        assert!(g.validated().is_err());
    }
}
