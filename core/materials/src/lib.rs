//! Housen & Holsapple (2011) Table 3: the scaling constants of their eight materials, as
//! reproduced by Cheng et al. (2020, Icarus 352, 113989, Table 3) and Hirata & Ikeya (2021,
//! Icarus 364, 114474, Table B1); nu = 0.4 and n1 = 1.2 for all. Gravity-regime materials
//! (cohesionless) have H1 and no strength; strength-regime ones have H2 and a strength Y.

//!
//! Below both the scenario schema (which checks `impact.material` against it) and the impact
//! models (which scale with it).

mod sizes;
pub use sizes::{SizeDistribution, SizeError, SizeField};

/// A material name that is not in the table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown material {name:?} (known: {known})")]
pub struct UnknownMaterial {
    pub name: String,
    /// The table's names, comma-separated.
    pub known: String,
}

/// One target material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub name: &'static str,
    /// Velocity exponent mu.
    pub mu: f64,
    /// Density exponent nu.
    pub nu: f64,
    /// Mass constant k (eq 4).
    pub k: f64,
    /// Speed constant C1 (eq 14).
    pub c1: f64,
    /// Gravity-regime crater constant H1 (none for strength-regime materials).
    pub h1: Option<f64>,
    /// Strength-regime crater constant H2 (none for cohesionless materials).
    pub h2: Option<f64>,
    /// Inner launch radius n1 a.
    pub n1: f64,
    /// Outer launch radius n2 R.
    pub n2: f64,
    /// Exponent p of the crater-rim term.
    pub p: f64,
    /// The experiments' target bulk density, kg/m^3 (for reference; the scenario sets its own).
    pub density_kg_m3: f64,
    /// Strength Y, Pa (strength-regime materials).
    pub strength_pa: Option<f64>,
}

#[allow(clippy::too_many_arguments)]
const fn gravity(name: &'static str, mu: f64, k: f64, c1: f64, h1: f64, n2: f64, p: f64, rho: f64) -> Material {
    Material { name, mu, nu: 0.4, k, c1, h1: Some(h1), h2: None, n1: 1.2, n2, p, density_kg_m3: rho, strength_pa: None }
}

#[allow(clippy::too_many_arguments)]
const fn strength(
    name: &'static str,
    mu: f64,
    k: f64,
    c1: f64,
    h2: f64,
    n2: f64,
    p: f64,
    rho: f64,
    y: f64,
) -> Material {
    Material {
        name,
        mu,
        nu: 0.4,
        k,
        c1,
        h1: None,
        h2: Some(h2),
        n1: 1.2,
        n2,
        p,
        density_kg_m3: rho,
        strength_pa: Some(y),
    }
}

/// The table; `sand` (C4) is the default target.
pub const MATERIALS: [Material; 7] = [
    gravity("water", 0.55, 0.2, 1.5, 0.68, 1.5, 0.5, 1000.0),
    strength("rock", 0.55, 0.3, 1.5, 1.1, 1.0, 0.5, 3000.0, 30e6),
    strength("weakly-cemented-basalt", 0.46, 0.3, 0.18, 0.38, 1.0, 0.3, 2600.0, 0.45e6),
    gravity("sand", 0.41, 0.3, 0.55, 0.59, 1.3, 0.3, 1600.0),
    gravity("glass-micro-spheres", 0.45, 0.5, 1.0, 0.8, 1.3, 0.3, 1500.0),
    strength("sand-fly-ash", 0.40, 0.3, 0.55, 0.40, 1.0, 0.3, 1500.0, 4e3),
    strength("perlite-sand", 0.35, 0.32, 0.60, 0.81, 1.0, 0.2, 1200.0, 2e3),
];

/// The material called `name`.
pub fn material(name: &str) -> Result<Material, UnknownMaterial> {
    MATERIALS.iter().find(|m| m.name == name).copied().ok_or_else(|| UnknownMaterial {
        name: name.to_string(),
        known: MATERIALS.iter().map(|m| m.name).collect::<Vec<_>>().join(", "),
    })
}

/// A published seismic efficiency: the fraction of an impact's kinetic energy radiated as
/// seismic waves, as its source gives it (`impact.seismic_efficiency = "<name>"` selects it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeismicEfficiency {
    pub name: &'static str,
    pub efficiency: f64,
    /// Where the value comes from, and for what.
    pub source: &'static str,
}

/// The name of the efficiency fitted to Hayabusa2's SCI (`hopswarm_impact::Seismic::fit_sci`):
/// computed from the other seismic parameters, not a fixed number.
pub const SCI_FIT: &str = "sci_fit";

/// Published seismic efficiencies, from competent rock to small impacts on Mars; all are orders
/// of magnitude above what SCI's shaking allows in Ryugu's regolith (docs/impact.md).
pub const SEISMIC_EFFICIENCIES: [SeismicEfficiency; 3] = [
    SeismicEfficiency {
        name: "richardson2005",
        efficiency: 1e-4,
        source: "Richardson, Melosh, Greenberg & O'Brien 2005, Icarus 179, 325-349: the value they adopt for impacts on fractured asteroids",
    },
    SeismicEfficiency {
        name: "daubar2018",
        efficiency: 5e-4,
        source: "Daubar et al. 2018, Space Sci. Rev. 214, 132: the preferred value for impacts on Mars",
    },
    SeismicEfficiency {
        name: "wojcicka2020",
        efficiency: 1e-6,
        source: "Wojcicka et al. 2020, JGR Planets 125, e2020JE006540: small impacts on Mars",
    },
];

/// The published efficiency called `name`, or `None`.
pub fn seismic_efficiency(name: &str) -> Option<SeismicEfficiency> {
    SEISMIC_EFFICIENCIES.iter().find(|e| e.name == name).copied()
}

/// The names `impact.seismic_efficiency` accepts besides a number: [`SCI_FIT`] and the table's.
pub fn seismic_efficiency_names() -> Vec<&'static str> {
    std::iter::once(SCI_FIT).chain(SEISMIC_EFFICIENCIES.iter().map(|e| e.name)).collect()
}
