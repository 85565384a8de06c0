//! Seismic shaking from the impact (not modelled in Kalita et al. 2017; the paper only names the
//! "resultant seismic activity" as a target): how hard the ground shakes at range r and when, and
//! where resting landers are lofted.
//!
//! Model: the impact puts `E_s = eta_s E_k` into seismic waves, which leave the site as a
//! hemispherical shell one period thick (`v_p / f`), attenuated by `exp(-2 pi f r / (Q v_p))` in
//! energy. The energy density at range r is
//!
//! `eps(r) = E_s exp(-2 pi f r / (Q v_p)) / (2 pi r^2 v_p / f)`,
//!
//! shared equally between kinetic and strain energy, so the peak particle velocity is
//! `v = sqrt(eps / rho)` and the peak acceleration of a sinusoid at f is `a = 2 pi f v`. A
//! lander resting on the ground is lofted where `a` exceeds the local gravity g (the ground
//! falls away faster than the lander can follow): [`Seismic::lofting_radius_m`].
//!
//! Ranges below [`MIN_RANGE_M`] are clamped to it (the point-source 1/r law diverges at the
//! source; inside the crater the excavation flow, not shaking, moves things anyway).
//!
//! The time history at range r ([`Seismic::ground_accel_m_s2`]) is a Hann-windowed cosine of
//! `cycles` periods that arrives at `r / v_p`: `a(t) = -A sin^2(pi tau / T) cos(2 pi f (tau - T/2))`
//! with `tau = t - r / v_p`, `T = cycles / f`, zero outside `0 <= tau <= T`. Its largest excursion
//! is `-A` (downward, along the outward vertical the caller projects it on) at the packet's
//! centre, exactly the model's peak, so a lander is lofted by the waveform where
//! [`Seismic::peak_accel_m_s2`] exceeds g; the other lobes reach `cos^2(pi / (2 cycles))` of it.
//! With a whole number of cycles (at least 2) the packet starts and ends at rest and leaves the
//! ground where it was (zero net velocity and displacement). A 3-cycle packet carries 9/8 of the
//! energy of one full-amplitude period (the Hann window's mean square is 3/8).
//!
//! Pure functions of SI values; no I/O. Every function checks its inputs and the parameters.

use std::f64::consts::PI;

use crate::ImpactError;

/// Ranges are clamped below to this, m (see the module docs).
pub const MIN_RANGE_M: f64 = 1.0;

/// Seismic parameters of the target (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seismic {
    /// Seismic efficiency `eta_s`: the fraction of the impact's kinetic energy that becomes
    /// seismic waves, in `(0, 1]`.
    pub efficiency: f64,
    /// Seismic quality factor Q (> 0): the energy falls by `exp(-2 pi / Q)` per wavelength.
    pub q: f64,
    /// P-wave speed `v_p`, m/s (> 0).
    pub p_wave_speed_m_s: f64,
    /// Dominant frequency f, Hz (> 0).
    pub frequency_hz: f64,
    /// Periods in the waveform's packet (>= 2); the peak does not depend on it.
    pub cycles: u32,
}

impl Seismic {
    /// The default, calibrated on Hayabusa2's SCI impact on Ryugu (Arakawa et al. 2020):
    /// - `eta_s = 1e-10`: an apparent efficiency calibrated here to Arakawa et al. 2020's
    ///   observation that nothing moved beyond about 30-40 m of the SCI crater (no regolith
    ///   hopping was seen just outside it); with the values below it lofts a resting lander
    ///   within 28.8 m of the SCI impact (4 MJ into 1190 kg/m^3 under 1.3e-4 m/s^2). Arakawa et
    ///   al. (Kobe University press release for DPS 2020) report that the area where boulders were
    ///   shaken by centimetres reached about 30 m from the crater centre;
    /// - `v_p = 150 m/s`: this project's choice of a regolith P-wave speed of order 100-200 m/s
    ///   (not measured on Ryugu or Castalia);
    /// - `f = 10 Hz`: the wavelength `v_p / f` = 15 m, about the crater's diameter (14.5 m), the
    ///   source's own size; within the 1-200 Hz band of impact seismograms (Richardson, Melosh &
    ///   Greenberg, LPSC abstract, "The seismic effect of impacts on asteroid surface morphology");
    /// - `Q = 2000`: dry, fractured rock of lunar type attenuates weakly (Q of thousands; Dainty et
    ///   al. 1974 find 5000 for the lunar scattering layer); at these ranges attenuation is
    ///   negligible (`exp(-pi f r / (Q v_p))` = 0.997 in amplitude at 30 m), so `eta_s` carries
    ///   the calibration;
    /// - 3 cycles.
    pub const CALIBRATED: Seismic =
        Seismic { efficiency: 1e-10, q: 2000.0, p_wave_speed_m_s: 150.0, frequency_hz: 10.0, cycles: 3 };

    /// The textbook efficiency `eta_s = 1e-4` (from explosions and impacts in competent rock;
    /// Schultz & Gault 1975, Richardson et al. 2005, Icarus 179, 325-349), which lofts landers
    /// everywhere for SCI, against Arakawa et al. 2020's observation; everything else as
    /// [`Seismic::CALIBRATED`], so the two differ only in efficiency: lofting reaches about 10 km
    /// for SCI, beyond any point of Castalia (1.6 km).
    pub const STIFF_ROCK: Seismic = Seismic { efficiency: 1e-4, ..Seismic::CALIBRATED };

    /// Checks the parameters (finite, in range).
    pub fn validate(&self) -> Result<(), ImpactError> {
        positive("seismic efficiency", self.efficiency, 1.0, "0 < x <= 1")?;
        positive("seismic quality factor Q", self.q, f64::MAX, "0 < x, finite")?;
        positive("P-wave speed (m/s)", self.p_wave_speed_m_s, f64::MAX, "0 < x, finite")?;
        positive("seismic frequency (Hz)", self.frequency_hz, f64::MAX, "0 < x, finite")?;
        if self.cycles < 2 {
            return Err(ImpactError::OutOfRange {
                name: "seismic packet cycles",
                value: self.cycles as f64,
                allowed: "a whole number >= 2",
            });
        }
        Ok(())
    }

    /// Seismic energy density at range `r_m` (clamped to [`MIN_RANGE_M`]) after an impact of
    /// kinetic energy `impact_energy_j`, J/m^3.
    pub fn energy_density_j_m3(&self, impact_energy_j: f64, r_m: f64) -> Result<f64, ImpactError> {
        self.validate()?;
        non_negative("impact energy (J)", impact_energy_j)?;
        non_negative("range (m)", r_m)?;
        let r = r_m.max(MIN_RANGE_M);
        let (f, v) = (self.frequency_hz, self.p_wave_speed_m_s);
        let shell_m3 = 2.0 * PI * r * r * v / f;
        let decay = (-2.0 * PI * f * r / (self.q * v)).exp();
        Ok(self.efficiency * impact_energy_j * decay / shell_m3)
    }

    /// Peak particle velocity at range `r_m`, m/s: `sqrt(eps / rho)` (kinetic plus strain energy)
    /// in a target of bulk density `target_density_kg_m3`.
    pub fn peak_velocity_m_s(
        &self,
        impact_energy_j: f64,
        target_density_kg_m3: f64,
        r_m: f64,
    ) -> Result<f64, ImpactError> {
        positive("target density (kg/m^3)", target_density_kg_m3, f64::MAX, "0 < x, finite")?;
        Ok((self.energy_density_j_m3(impact_energy_j, r_m)? / target_density_kg_m3).sqrt())
    }

    /// Peak ground acceleration at range `r_m` (clamped to [`MIN_RANGE_M`]), m/s^2:
    /// `2 pi f` times the peak velocity.
    ///
    /// ```
    /// use hopswarm_impact::Seismic;
    ///
    /// // The SCI impact (2 kg at 2 km/s) on Ryugu's regolith, 40 m away: below Ryugu's gravity.
    /// let a = Seismic::CALIBRATED.peak_accel_m_s2(4e6, 1190.0, 40.0)?;
    /// assert!(a < 1.3e-4);
    /// # Ok::<(), hopswarm_impact::ImpactError>(())
    /// ```
    pub fn peak_accel_m_s2(
        &self,
        impact_energy_j: f64,
        target_density_kg_m3: f64,
        r_m: f64,
    ) -> Result<f64, ImpactError> {
        Ok(2.0 * PI * self.frequency_hz * self.peak_velocity_m_s(impact_energy_j, target_density_kg_m3, r_m)?)
    }

    /// When the packet reaches range `r_m` (not clamped), s after the impact: `r / v_p`.
    pub fn arrival_s(&self, r_m: f64) -> Result<f64, ImpactError> {
        self.validate()?;
        non_negative("range (m)", r_m)?;
        Ok(r_m / self.p_wave_speed_m_s)
    }

    /// How long the packet lasts at any range, s: `cycles / f`.
    pub fn duration_s(&self) -> f64 {
        self.cycles as f64 / self.frequency_hz
    }

    /// The ground's acceleration at range `r_m`, `t_since_impact_s` after the impact, m/s^2,
    /// along the outward vertical (negative: the ground accelerates downward); see the module
    /// docs for the waveform. Zero before the packet arrives and after it has passed.
    pub fn ground_accel_m_s2(
        &self,
        impact_energy_j: f64,
        target_density_kg_m3: f64,
        r_m: f64,
        t_since_impact_s: f64,
    ) -> Result<f64, ImpactError> {
        if !t_since_impact_s.is_finite() {
            return Err(ImpactError::OutOfRange {
                name: "time since impact (s)",
                value: t_since_impact_s,
                allowed: "finite",
            });
        }
        let peak = self.peak_accel_m_s2(impact_energy_j, target_density_kg_m3, r_m)?;
        let tau = t_since_impact_s - self.arrival_s(r_m)?;
        let period_s = self.duration_s();
        if !(0.0..=period_s).contains(&tau) {
            return Ok(0.0);
        }
        let window = (PI * tau / period_s).sin().powi(2);
        Ok(-peak * window * (2.0 * PI * self.frequency_hz * (tau - 0.5 * period_s)).cos())
    }

    /// The range within which the peak acceleration reaches `gravity_m_s2` (a resting lander is
    /// lofted), m, by bisection to 1e-12 relative; 0 when even [`MIN_RANGE_M`] stays below it.
    pub fn lofting_radius_m(
        &self,
        impact_energy_j: f64,
        target_density_kg_m3: f64,
        gravity_m_s2: f64,
    ) -> Result<f64, ImpactError> {
        positive("gravity (m/s^2)", gravity_m_s2, f64::MAX, "0 < x, finite")?;
        let accel = |r: f64| self.peak_accel_m_s2(impact_energy_j, target_density_kg_m3, r);
        let at_min = accel(MIN_RANGE_M)?;
        if at_min <= gravity_m_s2 {
            return Ok(0.0);
        }
        // a(r) <= a(1 m) (1 m / r) (the decay only lowers it): below g beyond a(1 m) / g metres.
        let (mut lo, mut hi) = (MIN_RANGE_M, 2.0 * MIN_RANGE_M * at_min / gravity_m_s2);
        for _ in 0..200 {
            if hi - lo <= 1e-12 * hi {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if accel(mid)? > gravity_m_s2 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }
}

impl Default for Seismic {
    fn default() -> Seismic {
        Seismic::CALIBRATED
    }
}

/// `lo < value <= hi`, finite (`lo` = 0).
fn positive(name: &'static str, value: f64, hi: f64, allowed: &'static str) -> Result<(), ImpactError> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(ImpactError::OutOfRange { name, value, allowed })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), ImpactError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ImpactError::OutOfRange { name, value, allowed: "0 <= x, finite" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Impactor;

    /// Hayabusa2's SCI, 2 kg at 2 km/s (4 MJ; Arakawa et al. 2020), into regolith of 1190 kg/m^3
    /// under g = 1.3e-4 m/s^2 (Ryugu, Watanabe et al. 2019).
    const SCI_J: f64 = 4e6;
    const RHO: f64 = 1190.0;
    const G: f64 = 1.3e-4;

    #[test]
    fn sci_energy_is_the_impactors() {
        let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
        assert_eq!(imp.kinetic_energy_j(), SCI_J);
    }

    #[test]
    fn calibrated_lofts_within_metres_and_not_beyond_40_m() {
        // The 1e-10 calibration (this project's) to Arakawa et al. 2020's observation that
        // nothing moved beyond about 30-40 m; landers a few metres out are lofted.
        let s = Seismic::CALIBRATED;
        assert!(s.peak_accel_m_s2(SCI_J, RHO, 3.0).unwrap() > 5.0 * G);
        for r in [40.0, 60.0, 200.0, 1000.0] {
            assert!(s.peak_accel_m_s2(SCI_J, RHO, r).unwrap() < G, "{r} m");
        }
        let r = s.lofting_radius_m(SCI_J, RHO, G).unwrap();
        println!("calibrated lofting radius {r:.3} m");
        assert!((3.0..=40.0).contains(&r), "{r}");
        // Where the peak equals g, to the bisection's tolerance.
        assert!((s.peak_accel_m_s2(SCI_J, RHO, r).unwrap() / G - 1.0).abs() < 1e-9);
        // Closed form without attenuation: a = 2 pi f sqrt(eta E f / (2 pi v_p rho)) / r; the
        // attenuation at 29 m is 0.3 %.
        let c = 2.0 * PI * 10.0 * (1e-10 * SCI_J * 10.0 / (2.0 * PI * 150.0 * RHO)).sqrt();
        assert!((r - c / G).abs() / (c / G) < 0.005, "{r} vs {}", c / G);
    }

    #[test]
    fn stiff_rock_lofts_everywhere_on_castalia() {
        // The textbook 1e-4 (Richardson et al. 2005) lofts landers everywhere for SCI.
        let stiff = Seismic::STIFF_ROCK.lofting_radius_m(SCI_J, RHO, G).unwrap();
        let cal = Seismic::CALIBRATED.lofting_radius_m(SCI_J, RHO, G).unwrap();
        println!("stiff-rock lofting radius {stiff:.1} m (calibrated {cal:.3} m)");
        assert!(stiff > 1626.0, "beyond Castalia's longest extent: {stiff}");
        assert!(stiff > 100.0 * cal);
        assert!(Seismic::STIFF_ROCK.peak_accel_m_s2(SCI_J, RHO, 500.0).unwrap() > 10.0 * G);
    }

    #[test]
    fn waveform_peaks_at_the_peak_after_the_arrival() {
        let s = Seismic::CALIBRATED;
        for r in [0.0, 0.5, 3.0, 25.0, 300.0] {
            let arrival = s.arrival_s(r).unwrap();
            assert_eq!(arrival, r / 150.0);
            let peak = s.peak_accel_m_s2(SCI_J, RHO, r).unwrap();
            assert_eq!(s.ground_accel_m_s2(SCI_J, RHO, r, arrival - 1e-9).unwrap(), 0.0);
            assert_eq!(s.ground_accel_m_s2(SCI_J, RHO, r, arrival + s.duration_s() + 1e-9).unwrap(), 0.0);
            let centre = s.ground_accel_m_s2(SCI_J, RHO, r, arrival + 0.5 * s.duration_s()).unwrap();
            assert!((centre / -peak - 1.0).abs() < 1e-12, "{r}: {centre} vs {peak}");
            // A dense scan: never beyond the peak; starts and ends at rest, returns to its place.
            let n = 30_000;
            let dt = s.duration_s() / n as f64;
            let (mut max_abs, mut v, mut x) = (0.0f64, 0.0, 0.0);
            for i in 0..n {
                let a = s.ground_accel_m_s2(SCI_J, RHO, r, arrival + (i as f64 + 0.5) * dt).unwrap();
                max_abs = max_abs.max(a.abs());
                x += (v + 0.5 * a * dt) * dt;
                v += a * dt;
            }
            assert!(max_abs <= peak * (1.0 + 1e-12) && max_abs > peak * (1.0 - 1e-6), "{r}");
            let scale = peak * s.duration_s();
            assert!(v.abs() < 1e-6 * scale && x.abs() < 1e-6 * scale * s.duration_s(), "{r}: v {v}, x {x}");
        }
        // Clamped below 1 m.
        assert_eq!(s.peak_accel_m_s2(SCI_J, RHO, 0.2).unwrap(), s.peak_accel_m_s2(SCI_J, RHO, 1.0).unwrap());
    }

    #[test]
    fn energy_density_is_the_shell_and_bad_input_is_named() {
        let s = Seismic::CALIBRATED;
        let eps = s.energy_density_j_m3(SCI_J, 10.0).unwrap();
        let want = 1e-10 * SCI_J * (-2.0 * PI * 10.0 * 10.0 / (2000.0 * 150.0)).exp() / (2.0 * PI * 100.0 * 15.0);
        assert!((eps / want - 1.0).abs() < 1e-14);
        let v = s.peak_velocity_m_s(SCI_J, RHO, 10.0).unwrap();
        assert!((RHO * v * v / eps - 1.0).abs() < 1e-14, "kinetic + strain = rho v^2");
        assert_eq!(s.lofting_radius_m(0.0, RHO, G).unwrap(), 0.0);
        let e = s.peak_accel_m_s2(SCI_J, -1.0, 10.0).unwrap_err();
        assert_eq!(e.to_string(), "target density (kg/m^3) = -1 is out of range (allowed: 0 < x, finite)");
        let bad = Seismic { q: 0.0, ..s };
        assert!(bad
            .peak_accel_m_s2(SCI_J, RHO, 10.0)
            .unwrap_err()
            .to_string()
            .starts_with("seismic quality factor Q = 0"));
        assert!(Seismic { cycles: 1, ..s }.validate().is_err());
        assert!(Seismic { efficiency: 1.5, ..s }.validate().is_err());
        assert!(Seismic { frequency_hz: f64::NAN, ..s }.validate().is_err());
        assert!(s.arrival_s(-1.0).is_err() && s.ground_accel_m_s2(SCI_J, RHO, 1.0, f64::INFINITY).is_err());
        assert!(s.lofting_radius_m(SCI_J, RHO, 0.0).is_err());
        assert_eq!(Seismic::default(), Seismic::CALIBRATED);
    }
}
