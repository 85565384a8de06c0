//! Impact physics for the artificial impact the swarm watches (not modelled in Kalita et al. 2017;
//! the reference case is Hayabusa2's SCI on Ryugu, Arakawa et al. 2020, Science 368, 67-71).
//!
//! - [`MATERIALS`]: the target materials of Housen & Holsapple (2011, Icarus 211, 856-875),
//!   Table 3, as data;
//! - [`crater`]: the point-source crater radius in the gravity regime and the strength regime
//!   (the smaller one wins where a material has both), with the regime that set it;
//! - [`Ejecta`]: the launch speed at launch radius x (their eq 14) and the mass launched inside
//!   x (eq 4), with the speed capped at 0.1 U (this project's choice, see [`Ejecta`]), and the
//!   momentum they carry away with the momentum enhancement factor beta ([`Ejecta::momentum`]);
//! - [`TracerCloud`]: that ejecta as equal-mass tracer particles launched from a site on a
//!   [`hopswarm_terrain::Terrain`] and integrated in its field and rotating frame until they land
//!   or escape (the contract: [`tracers`]);
//! - [`SizeDistribution`] and [`FluenceKernel`]: the sizes a tracer's parcel holds and what the
//!   landed tracers leave on a point of the ground (mass and momentum per area, dust on a lens);
//! - [`Seismic`]: the seismic shaking at range r (peak and time history) and the radius within
//!   which resting landers are lofted, with the efficiency fitted to SCI's shaking by default
//!   and the published efficiencies ([`SEISMIC_EFFICIENCIES`]) to choose instead.
//!
//! Pure functions of SI values; no I/O (the tracers step in parallel with rayon, the same bits on
//! any thread count).

mod crater;
mod fluence;
mod seismic;
pub mod tracers;

pub use crater::{crater, Crater, Ejecta, Impactor, LaunchClock, Momentum, Regime, LAUNCH_CELLS};
pub use fluence::{Deposit, FluenceKernel, MIN_ARRIVAL_DEG};
pub use hopswarm_materials::{
    material, seismic_efficiency, seismic_efficiency_names, Material, SeismicEfficiency, SizeDistribution, SizeError,
    SizeField, UnknownMaterial, MATERIALS, SCI_FIT, SEISMIC_EFFICIENCIES,
};
pub use seismic::{
    packet_mean_square, Seismic, MIN_RANGE_M, SCI_DISTURBED_RADIUS_M, SCI_ENERGY_J, SCI_GRAVITY_M_S2,
    SCI_SHAKEN_RADIUS_M, SCI_TARGET_DENSITY_KG_M3,
};
pub use tracers::{
    radius_at_mass_fraction, Launch, LaunchSite, Outcome, Share, Tally, Tracer, TracerCloud, TracerConfig, MAX_TRACERS,
};

/// What is wrong with an input (the name, the value and the allowed range).
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ImpactError {
    #[error("{name} = {value} is out of range (allowed: {allowed})")]
    OutOfRange { name: &'static str, value: f64, allowed: &'static str },
    #[error(transparent)]
    UnknownMaterial(#[from] UnknownMaterial),
    #[error("unknown seismic efficiency {name:?} (known: {known})")]
    UnknownSeismicEfficiency { name: String, known: String },
    #[error("launch angle {angle_deg} deg +- scatter {scatter_deg} deg leaves 0 < angle < 90 deg")]
    AngleRange { angle_deg: f64, scatter_deg: f64 },
    #[error("launch site basis east {east:?}, north {north:?}, up {up:?} is not right-handed orthonormal and finite")]
    BadSite { east: [f64; 3], north: [f64; 3], up: [f64; 3] },
    #[error("no surface below the launch point {radius_m} m from the site at azimuth {azimuth_deg} deg")]
    NoLaunchSurface { radius_m: f64, azimuth_deg: f64 },
    #[error(transparent)]
    BadSizes(#[from] SizeError),
    #[error("cannot advance tracers to {to_s} s: the time must be finite and not before the cloud's {now_s} s")]
    BadTime { to_s: f64, now_s: f64 },
}
