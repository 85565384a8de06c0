//! What the ejecta do to a lander: what the landed tracers leave on a point of the ground (mass
//! and momentum per area, and the dust's optical depth on a lens), given the sizes of the
//! particles each tracer's parcel holds ([`crate::SizeDistribution`], from `hopswarm_materials`).
//!
//! # Deposit ([`Deposit`], [`FluenceKernel`])
//! The tracers that land are a sample of the ejecta blanket: each spreads its mass over a disc
//! around its landing point with the two-dimensional Epanechnikov kernel
//! `K(d) = 2 (1 - d^2/h^2) / (pi h^2)` (`d < h`), its radius `h` a fraction of its landing range
//! from the site (the range taken as at least one crater radius): an adaptive kernel, because the
//! blanket thins as about `r^-3` and a fixed radius would be all noise far out or all bias near in
//! (with a fifth of the range, SCI's 20000 flat-ground tracers put about 60 in a kernel at 2 R and
//! 20 at 5 R). A point's
//! - **ground deposit** is the sum of `m K(d)` over the landed tracers (kg per m^2 of ground; on
//!   flat ground it follows the blanket of eq 4 and eq 14's ballistic ranges, and McGetchin et
//!   al. 1973's `r^-3` thinning: `tests/flat_ejecta.rs`);
//! - **fluence** is the mass per area facing the flow, `m K(d) / sin(alpha)` with `alpha` the
//!   landing velocity's angle to the ground (clamped at 10 deg): what crosses a lander's
//!   cross-section per m^2 of it;
//! - **momentum fluence** is the same with each tracer's landing speed, N s/m^2;
//! - **optical depth** of the dust the fluence leaves on a lens is `fluence x` the size
//!   distribution's projected area per kg ([`crate::SizeDistribution::area_per_mass_m2_kg`]): every
//!   size sticks (an upper bound; the area is in the smallest grains), and the lens transmits
//!   `exp(-tau)`.
//!
//! The landers feel what lands around them whether they rest or not: one in flight more than a
//! kernel radius above the landing points receives nothing from them.

use nalgebra::{Point3, Vector3};

/// The ejecta that came down on one point so far (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Deposit {
    /// Mass per m^2 of ground, kg/m^2.
    pub ground_kg_m2: f64,
    /// Mass per m^2 facing the flow, kg/m^2.
    pub fluence_kg_m2: f64,
    /// Momentum per m^2 facing the flow, N s/m^2.
    pub momentum_n_s_m2: f64,
}

impl Deposit {
    /// Adds `other`'s amounts.
    pub fn add(&mut self, other: &Deposit) {
        self.ground_kg_m2 += other.ground_kg_m2;
        self.fluence_kg_m2 += other.fluence_kg_m2;
        self.momentum_n_s_m2 += other.momentum_n_s_m2;
    }
}

/// Landing velocities closer to the ground than this count at this angle, deg.
pub const MIN_ARRIVAL_DEG: f64 = 10.0;

/// How landed tracers spread their mass around their landing points (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluenceKernel {
    /// The impact point.
    pub site: Point3<f64>,
    /// The kernel radius is this fraction of the landing range from the site (0 < f <= 1) ...
    pub fraction: f64,
    /// ... times at least this range, m (the crater radius).
    pub min_range_m: f64,
}

impl FluenceKernel {
    /// The kernel radius of a tracer that landed at `landing`, m.
    pub fn radius_m(&self, landing: &Point3<f64>) -> f64 {
        self.fraction * (landing - self.site).norm().max(self.min_range_m)
    }

    /// What a tracer of `mass_kg` that landed at `landing` with velocity `velocity` on ground of
    /// outward normal `normal` (unit) leaves at `point`; zero beyond its kernel radius.
    pub fn deposit_at(
        &self,
        point: &Point3<f64>,
        landing: &Point3<f64>,
        velocity: &Vector3<f64>,
        normal: &Vector3<f64>,
        mass_kg: f64,
    ) -> Deposit {
        let h = self.radius_m(landing);
        let d2 = (point - landing).norm_squared();
        if d2 >= h * h {
            return Deposit::default();
        }
        let ground = mass_kg * 2.0 * (1.0 - d2 / (h * h)) / (std::f64::consts::PI * h * h);
        let speed = velocity.norm();
        let sin = if speed > 0.0 { (velocity.dot(normal).abs() / speed).min(1.0) } else { 1.0 };
        let facing = ground / sin.max(MIN_ARRIVAL_DEG.to_radians().sin());
        Deposit { ground_kg_m2: ground, fluence_kg_m2: facing, momentum_n_s_m2: facing * speed }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_landed_tracer_spreads_its_mass_over_its_kernel() {
        let k = FluenceKernel { site: Point3::origin(), fraction: 0.2, min_range_m: 5.0 };
        let landing = Point3::new(20.0, 0.0, 0.0);
        assert_eq!(k.radius_m(&landing), 4.0);
        assert_eq!(k.radius_m(&Point3::new(1.0, 0.0, 0.0)), 1.0);
        // coming down at 30 deg, 0.2 m/s: the mass over the kernel's disc integrates to the mass,
        // the fluence is the ground deposit over sin 30, the momentum that times the speed
        let v = Vector3::new(0.2 * 30f64.to_radians().cos(), 0.0, -0.2 * 30f64.to_radians().sin());
        let (n, h) = (400, 4.0);
        let mut total = 0.0;
        for i in 0..n {
            for j in 0..n {
                let p = Point3::new(
                    20.0 - h + 2.0 * h * (i as f64 + 0.5) / n as f64,
                    -h + 2.0 * h * (j as f64 + 0.5) / n as f64,
                    0.0,
                );
                total += k.deposit_at(&p, &landing, &v, &Vector3::z(), 3.0).ground_kg_m2;
            }
        }
        total *= (2.0 * h / n as f64).powi(2);
        assert!((total / 3.0 - 1.0).abs() < 1e-3, "{total}");
        let at = k.deposit_at(&landing, &landing, &v, &Vector3::z(), 3.0);
        assert!((at.ground_kg_m2 - 6.0 / (std::f64::consts::PI * 16.0)).abs() < 1e-12);
        assert!((at.fluence_kg_m2 / at.ground_kg_m2 - 2.0).abs() < 1e-12);
        assert!((at.momentum_n_s_m2 / at.fluence_kg_m2 - 0.2).abs() < 1e-12);
        assert_eq!(k.deposit_at(&Point3::new(24.0, 0.0, 0.0), &landing, &v, &Vector3::z(), 3.0), Deposit::default());
        // grazing arrivals count at 10 deg
        let flat = k.deposit_at(&landing, &landing, &Vector3::x(), &Vector3::z(), 3.0);
        assert!((flat.fluence_kg_m2 * 10f64.to_radians().sin() / flat.ground_kg_m2 - 1.0).abs() < 1e-12);
    }
}
