//! The 19-bit genotype of the paper's Table 2 and its value ranges.
//!
//! | field | bits | value |
//! |---|---|---|
//! | N, landers | 0-6 | the unsigned value 0..=127; 0 and 1 are repaired to [`MIN_LANDERS`] = 2 (a swarm needs a link) |
//! | D, required degree | 7-9 | 0..=7 (0: no spring between neighbours, pure spreading) |
//! | C_cov (= C_obs) | 10-13 | (v + 1) x 0.125 = 0.125..=2.0 N m (the human design's 1.0 is v = 7) |
//! | C_com | 14-18 | (v + 1) x 0.01 = 0.01..=0.32 N/m (the human design's 0.05 is v = 4) |
//!
//! Most significant bit first in every field.

use hopswarm_evolve::Bits;
use hopswarm_scenario::{Scenario, ScenarioError};

/// Length of the genotype.
pub const GENOME_BITS: usize = 19;
/// The smallest swarm a genotype decodes to.
pub const MIN_LANDERS: u16 = 2;
/// C_cov (and C_obs) per step of its 4-bit field, N m.
pub const C_COV_STEP: f64 = 0.125;
/// C_com per step of its 5-bit field, N/m.
pub const C_COM_STEP: f64 = 0.01;

const FIELDS: [usize; 4] = [7, 3, 4, 5];

/// A swarm design: what the genotype decides; everything else comes from the base scenario.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Design {
    pub landers: u16,
    pub degree: u16,
    /// C_cov, also used as C_obs (the paper's assumption).
    pub c_cov: f64,
    pub c_com: f64,
}

impl Design {
    /// The design a 19-bit genotype encodes (see the module table).
    pub fn decode(g: &Bits) -> Design {
        assert_eq!(g.len(), GENOME_BITS, "a design genotype has {GENOME_BITS} bits");
        let n = g.field(0, FIELDS[0]) as u16;
        Design {
            landers: n.max(MIN_LANDERS),
            degree: g.field(7, FIELDS[1]) as u16,
            c_cov: (g.field(10, FIELDS[2]) + 1) as f64 * C_COV_STEP,
            c_com: (g.field(14, FIELDS[3]) + 1) as f64 * C_COM_STEP,
        }
    }

    /// The genotype of this design, if it has one (every value on its grid and in range).
    pub fn encode(&self) -> Option<Bits> {
        let step = |c: f64, step: f64, max: u64| {
            let v = (c / step).round() - 1.0;
            ((v * step - (c - step)).abs() < 1e-12 && v >= 0.0 && v <= max as f64).then_some(v as u64)
        };
        if self.landers > 127 || self.degree > 7 {
            return None;
        }
        Some(Bits::from_fields(&[
            (u64::from(self.landers), FIELDS[0]),
            (u64::from(self.degree), FIELDS[1]),
            (step(self.c_cov, C_COV_STEP, 15)?, FIELDS[2]),
            (step(self.c_com, C_COM_STEP, 31)?, FIELDS[3]),
        ]))
    }

    /// The design a scenario already has (its landers, degree and force constants).
    pub fn of(s: &Scenario) -> Design {
        Design { landers: s.landers, degree: s.planner.degree, c_cov: s.planner.c_cov, c_com: s.planner.c_com }
    }

    /// `base` with this design: landers, degree, C_cov, C_com, and C_obs = C_cov.
    pub fn apply(&self, base: &Scenario, file: &str) -> Result<Scenario, ScenarioError> {
        let mut s = base.clone();
        s.landers = self.landers;
        s.planner.degree = self.degree;
        s.planner.c_cov = self.c_cov;
        s.planner.c_obs = self.c_cov;
        s.planner.c_com = self.c_com;
        s.validated(file)
    }
}

impl std::fmt::Display for Design {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "N {} D {} C_cov {} C_com {}", self.landers, self.degree, self.c_cov, self.c_com)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decode_covers_the_documented_ranges() {
        let zero = Design::decode(&Bits(vec![false; 19]));
        assert_eq!(zero, Design { landers: 2, degree: 0, c_cov: 0.125, c_com: 0.01 });
        let ones = Design::decode(&Bits(vec![true; 19]));
        assert_eq!(ones, Design { landers: 127, degree: 7, c_cov: 2.0, c_com: 0.32 });
    }

    #[test]
    fn the_human_design_round_trips() {
        let human = Design { landers: 40, degree: 3, c_cov: 1.0, c_com: 0.05 };
        let g = human.encode().expect("on the grid");
        assert_eq!(g.to_string(), "0101000011011100100");
        assert_eq!(Design::decode(&g), human);
        assert_eq!(Design { c_com: 0.055, ..human }.encode(), None);
        assert_eq!(Design { landers: 128, ..human }.encode(), None);
    }
}
