//! The sizes of an impact's ejecta particles: a truncated power law with its published defaults.
//!
//! A tracer is a parcel of ejecta (of order a hundred kilograms for SCI with 2000 tracers), not
//! one rock. Its particles follow a truncated power law: the number larger than `d` grows as
//! `d^-b` between `min_m` and `max_m` (differential `dN/dd ~ d^-(b+1)`). The defaults
//! ([`SizeDistribution::RYUGU`]):
//! - `b = 2.65`: the cumulative index of Ryugu's boulders, -2.65 +- 0.05 (Michikami & Hagermann
//!   2021, Icarus 357, 114282, for boulders of metres; extrapolated here to the ejecta's sizes);
//!   SCI excavated that surface;
//! - `min_m = 1 mm`: the deficit of particles smaller than about 1 mm that DCAM3's view of the SCI
//!   curtain implies for Ryugu's subsurface (Wada et al. 2021, A&A 647, A43);
//! - `max_m = 0.5 m`: so the mass-median size is 9 cm, inside Wada et al.'s "several centimetres
//!   to decimetres" for the typical SCI ejecta particle (this project's reading).
//!
//! Here, below both the scenario schema (which checks the `impact.ejecta_size_*` keys with
//! [`SizeDistribution::new`]) and the impact models (which use the moments).

/// A size distribution that does not hold: the key, its value and what is allowed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("ejecta size distribution: {field} = {value} is out of range (allowed: {allowed})")]
pub struct SizeError {
    pub field: SizeField,
    pub value: f64,
    pub allowed: &'static str,
}

/// Which parameter of a [`SizeDistribution`] is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SizeField {
    Index,
    Min,
    Max,
}

impl SizeField {
    /// Its scenario key in the `[impact]` table.
    pub fn key(self) -> &'static str {
        match self {
            SizeField::Index => "ejecta_size_index",
            SizeField::Min => "ejecta_size_min_m",
            SizeField::Max => "ejecta_size_max_m",
        }
    }
}

impl std::fmt::Display for SizeField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// Truncated power-law sizes of the ejecta particles (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizeDistribution {
    /// `b`: the number of particles larger than `d` grows as `d^-b` (0 < b <= 6).
    pub cumulative_index: f64,
    /// Smallest and largest particle diameters, m (`max_m` may be infinite when `b > 3`).
    pub min_m: f64,
    pub max_m: f64,
}

/// `integral of d^(s-1) dd` from `lo` to `hi` (`s = 0`: the logarithm; `hi` infinite for `s < 0`).
fn moment(lo: f64, hi: f64, s: f64) -> f64 {
    if s == 0.0 {
        (hi / lo).ln()
    } else {
        (hi.powf(s) - lo.powf(s)) / s
    }
}

impl SizeDistribution {
    /// The defaults: Ryugu's cumulative index with the SCI curtain's sizes (module docs).
    pub const RYUGU: SizeDistribution = SizeDistribution { cumulative_index: 2.65, min_m: 1e-3, max_m: 0.5 };

    /// Checked: `0 < b <= 6`, `0 < min_m < max_m`, a total mass that integrates (a finite
    /// `max_m`, or `b > 3`), and finite moments.
    pub fn new(cumulative_index: f64, min_m: f64, max_m: f64) -> Result<SizeDistribution, SizeError> {
        let bad = |field, value, allowed| Err(SizeError { field, value, allowed });
        let b = cumulative_index;
        if !(b > 0.0 && b <= 6.0) {
            return bad(SizeField::Index, b, "0 < x <= 6 (the number of particles falls with size)");
        }
        if !(min_m > 0.0 && min_m.is_finite()) {
            return bad(SizeField::Min, min_m, "0 < x, finite (the number diverges at zero size)");
        }
        if max_m.is_nan() || max_m <= min_m {
            return bad(SizeField::Max, max_m, "ejecta_size_min_m < x");
        }
        if max_m.is_infinite() && b <= 3.0 {
            return bad(
                SizeField::Max,
                max_m,
                "finite: with ejecta_size_index <= 3 the mass does not integrate to infinite sizes",
            );
        }
        let sizes = SizeDistribution { cumulative_index, min_m, max_m };
        let area = sizes.area_per_mass_m2_kg(1.0);
        let volume = sizes.volume_moment();
        if !(area.is_finite() && area > 0.0 && volume.is_finite() && volume > 0.0) {
            return bad(SizeField::Max, max_m, "a range whose size moments are finite (too wide for this index)");
        }
        Ok(sizes)
    }

    /// `integral of d^3 dN` over the sizes, up to the constant (mass / (rho pi / 6)).
    fn volume_moment(&self) -> f64 {
        moment(self.min_m, self.max_m, 3.0 - self.cumulative_index)
    }

    /// The fraction of the mass in particles smaller than `d`.
    pub fn mass_fraction_below(&self, d: f64) -> f64 {
        let d = d.clamp(self.min_m, self.max_m);
        moment(self.min_m, d, 3.0 - self.cumulative_index) / self.volume_moment()
    }

    /// The size below which half the mass lies, m (bisection in `ln d`).
    pub fn mass_median_m(&self) -> f64 {
        let hi_cap = if self.max_m.is_finite() { self.max_m } else { self.min_m * 1e12 };
        let (mut lo, mut hi) = (self.min_m.ln(), hi_cap.ln());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.mass_fraction_below(mid.exp()) < 0.5 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (0.5 * (lo + hi)).exp()
    }

    /// The particles' projected area per kg of ejecta, m^2/kg, for grains of density
    /// `density_kg_m3` (spheres: `pi d^2 / 4` over `rho pi d^3 / 6`, integrated over the sizes).
    pub fn area_per_mass_m2_kg(&self, density_kg_m3: f64) -> f64 {
        let b = self.cumulative_index;
        1.5 / density_kg_m3 * moment(self.min_m, self.max_m, 2.0 - b) / self.volume_moment()
    }

    /// The number of particles larger than `d` per kg of ejecta (grains of `density_kg_m3`).
    pub fn number_above_per_kg(&self, d: f64, density_kg_m3: f64) -> f64 {
        let b = self.cumulative_index;
        let d = d.clamp(self.min_m, self.max_m);
        let above = (d.powf(-b) - self.max_m.powf(-b)) / b;
        above / (density_kg_m3 * std::f64::consts::PI / 6.0 * self.volume_moment())
    }

    /// The size of the largest particle expected in `mass_kg` of ejecta (one particle expected
    /// above it), m, or `None` when not even one particle of the smallest size is expected.
    pub fn largest_m(&self, mass_kg: f64, density_kg_m3: f64) -> Option<f64> {
        let expected = mass_kg * self.number_above_per_kg(self.min_m, density_kg_m3);
        if expected.is_nan() || expected < 1.0 {
            return None;
        }
        let b = self.cumulative_index;
        let unit = density_kg_m3 * std::f64::consts::PI / 6.0 * self.volume_moment() / mass_kg;
        let d = (b * unit + self.max_m.powf(-b)).powf(-1.0 / b);
        Some(d.clamp(self.min_m, self.max_m))
    }
}

impl Default for SizeDistribution {
    fn default() -> Self {
        SizeDistribution::RYUGU
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ryugu_sizes_have_a_9_cm_mass_median_and_the_moments_agree_with_quadrature() {
        let s = SizeDistribution::RYUGU;
        // mass fraction below d is ((d^0.35 - dmin^0.35) / (dmax^0.35 - dmin^0.35)) for b = 2.65
        let median = s.mass_median_m();
        assert!((median - 0.0939).abs() < 5e-4, "{median}");
        assert!((s.mass_fraction_below(median) - 0.5).abs() < 1e-12);
        assert_eq!(s.mass_fraction_below(1.0), 1.0);
        assert_eq!(s.mass_fraction_below(0.0), 0.0);
        // the area per kg against a midpoint quadrature in ln d of the number density
        let rho = 1190.0;
        let (n, lo, hi) = (200_000, s.min_m.ln(), s.max_m.ln());
        let (mut area, mut mass) = (0.0, 0.0);
        for i in 0..n {
            let d = (lo + (i as f64 + 0.5) * (hi - lo) / n as f64).exp();
            let dn = d.powf(-s.cumulative_index); // dN/dln d, up to a constant
            area += dn * std::f64::consts::PI * d * d / 4.0;
            mass += dn * rho * std::f64::consts::PI * d * d * d / 6.0;
        }
        let want = area / mass;
        assert!((s.area_per_mass_m2_kg(rho) / want - 1.0).abs() < 1e-6, "{} vs {want}", s.area_per_mass_m2_kg(rho));
        // one particle above the largest expected size
        let m = 50.0;
        let d = s.largest_m(m, rho).unwrap();
        assert!((m * s.number_above_per_kg(d, rho) - 1.0).abs() < 1e-9, "{d}");
        assert!(s.largest_m(1e-9, rho).is_none());
        // an unbounded tail integrates when b > 3, and b = 3 (the logarithm) is continuous
        let steep = SizeDistribution::new(3.9, 1e-3, f64::INFINITY).unwrap();
        assert!(steep.area_per_mass_m2_kg(rho).is_finite() && steep.mass_median_m() > 1e-3);
        let (at, near) =
            (SizeDistribution::new(3.0, 1e-3, 1.0).unwrap(), SizeDistribution::new(3.0 + 1e-9, 1e-3, 1.0).unwrap());
        assert!((at.mass_fraction_below(0.1) / near.mass_fraction_below(0.1) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn sizes_that_do_not_integrate_name_the_key() {
        let e = |b, lo, hi| SizeDistribution::new(b, lo, hi).unwrap_err().to_string();
        assert_eq!(
            e(2.65, 1e-3, f64::INFINITY),
            "ejecta size distribution: ejecta_size_max_m = inf is out of range (allowed: finite: with \
             ejecta_size_index <= 3 the mass does not integrate to infinite sizes)"
        );
        assert!(e(0.0, 1e-3, 1.0).contains("ejecta_size_index = 0"));
        assert!(e(f64::NAN, 1e-3, 1.0).contains("ejecta_size_index = NaN"));
        assert!(e(2.0, -1.0, 1.0).contains("ejecta_size_min_m = -1"));
        assert!(e(2.0, 0.0, 1.0).contains("ejecta_size_min_m = 0"));
        assert!(e(2.0, 1.0, 0.5).contains("ejecta_size_max_m = 0.5"));
        // finite but so wide that the moments overflow
        assert!(e(0.5, 1e-3, 1e300).contains("size moments are finite"), "{}", e(0.5, 1e-3, 1e300));
        assert!(e(6.0, 1e-80, 1.0).contains("size moments are finite"), "{}", e(6.0, 1e-80, 1.0));
    }
}
