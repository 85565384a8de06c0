//! Test problems with known Pareto fronts, in the definitions of Zitzler, Deb & Thiele (2000)
//! for ZDT and Deb, Thiele, Laumanns & Zitzler (2002) for DTLZ, as pymoo implements them.
//! Variables lie in [0, 1]; every objective is minimised.

use crate::Problem;
use std::f64::consts::PI;

/// Which ZDT problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZdtKind {
    /// Convex front f2 = 1 - sqrt(f1).
    Zdt1,
    /// Concave front f2 = 1 - f1^2.
    Zdt2,
    /// Disconnected front f2 = 1 - sqrt(f1) - f1 sin(10 pi f1).
    Zdt3,
}

/// ZDT1-3 with `n` variables (30 in the original).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Zdt {
    pub kind: ZdtKind,
    pub n: usize,
}

impl Zdt {
    pub fn zdt1(n: usize) -> Self {
        Zdt { kind: ZdtKind::Zdt1, n }
    }
    pub fn zdt2(n: usize) -> Self {
        Zdt { kind: ZdtKind::Zdt2, n }
    }
    pub fn zdt3(n: usize) -> Self {
        Zdt { kind: ZdtKind::Zdt3, n }
    }
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); self.n]
    }
}

impl Problem for Zdt {
    type Genome = Vec<f64>;
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &Vec<f64>) -> Vec<f64> {
        let f1 = x[0];
        let g = 1.0 + 9.0 / (self.n as f64 - 1.0) * x[1..].iter().sum::<f64>();
        let r = f1 / g;
        let h = match self.kind {
            ZdtKind::Zdt1 => 1.0 - r.sqrt(),
            ZdtKind::Zdt2 => 1.0 - r * r,
            ZdtKind::Zdt3 => 1.0 - r.sqrt() - r * (10.0 * PI * f1).sin(),
        };
        vec![f1, g * h]
    }
}

/// DTLZ2 with `m` objectives and `n` variables (n = m + 9 in the usual setting, k = 10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dtlz2 {
    pub m: usize,
    pub n: usize,
}

impl Dtlz2 {
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); self.n]
    }
}

impl Problem for Dtlz2 {
    type Genome = Vec<f64>;
    fn objectives(&self) -> usize {
        self.m
    }
    fn evaluate(&self, x: &Vec<f64>) -> Vec<f64> {
        let m = self.m;
        let g: f64 = x[m - 1..].iter().map(|v| (v - 0.5) * (v - 0.5)).sum();
        (0..m)
            .map(|i| {
                // f_i = (1+g) prod_{j < m-1-i} cos(x_j pi/2) * (sin(x_{m-1-i} pi/2) if i > 0)
                let mut f = 1.0 + g;
                for xj in &x[..m - 1 - i] {
                    f *= (xj * PI / 2.0).cos();
                }
                if i > 0 {
                    f *= (x[m - 1 - i] * PI / 2.0).sin();
                }
                f
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optimal_points_lie_on_the_known_fronts() {
        let mut x = vec![0.0; 30];
        x[0] = 0.25;
        assert_eq!(Zdt::zdt1(30).evaluate(&x), vec![0.25, 0.5]);
        assert_eq!(Zdt::zdt2(30).evaluate(&x), vec![0.25, 1.0 - 0.0625]);
        let f = Zdt::zdt3(30).evaluate(&x);
        assert!((f[1] - (0.5 - 0.25 * (2.5 * PI).sin())).abs() < 1e-15);
        // DTLZ2: with x_{m..} = 0.5, the objectives lie on the unit sphere
        let d = Dtlz2 { m: 3, n: 12 };
        let mut y = vec![0.5; 12];
        y[0] = 0.3;
        y[1] = 0.8;
        let f = d.evaluate(&y);
        let r2: f64 = f.iter().map(|v| v * v).sum();
        assert!((r2 - 1.0).abs() < 1e-14, "{f:?}");
    }
}
