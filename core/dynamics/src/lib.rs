//! Lander rigid-body dynamics (a pure core crate: no I/O, no clock): a 1 kg, 10 cm cube with a
//! spike at each corner, three orthogonal reaction wheels, a thruster along body +z and a
//! propellant budget, in contact with a [`hopswarm_terrain::Terrain`].
//!
//! Contract: [`step`]`(state, params, actuation, terrain, dt_s, substeps) -> StepReport` advances
//! one lander by `dt_s` seconds in `substeps` fixed substeps; it is a pure function of its inputs
//! (same inputs, same bits). Units are SI and carried in names (`_m`, `_s`, `_kg`, `_nm`, `_n`,
//! `_rad_s`). Frames: the terrain frame (the terrain's own, rotating at `terrain.spin()` relative
//! to inertial space) and the body frame (origin at the centre of mass, axes along the cube's
//! edges); `terrain_from_body` maps body vectors into the terrain frame.
//!
//! - [`params`]: [`LanderParams`] and its defaults (Kalita et al. 2017, Secs. 4-5), geometry, validation.
//! - [`state`]: [`LanderState`] (pose, rates, wheel speeds, propellant, friction memory, sleep) and
//!   [`Actuation`].
//! - [`contact`]: spring-damper normal force, stick-slip Coulomb friction at each contact point.
//! - [`integrate`]: [`step`], the gyrostat and the semi-implicit Euler integrator, [`StepReport`].
//! - [`rest`]: settling detection and sleeping, [`rest_on`] placement, energy and momentum.
//!
//! ```
//! use hopswarm_dynamics::{rest_on, step, Actuation, LanderParams};
//! use hopswarm_terrain::FlatTerrain;
//! use nalgebra::Point3;
//!
//! let terrain = FlatTerrain::new(1e-3);
//! let params = LanderParams::default();
//! params.validate().unwrap();
//! let mut lander = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
//! assert!(hopswarm_dynamics::is_at_rest(&lander, &params));
//! // Fire the thruster for one 10 ms step of ten 1 ms substeps.
//! let act = Actuation { thruster_on: true, ..Actuation::IDLE };
//! let report = step(&mut lander, &params, &act, &terrain, 0.01, 10);
//! assert!(report.propellant_used_kg > 0.0 && lander.vel_m_s.z > 0.0);
//! ```

pub mod contact;
pub mod drop;
pub mod integrate;
pub mod params;
pub mod rest;
pub mod state;

pub use hopswarm_units::STANDARD_GRAVITY_M_S2;
pub use integrate::{step, SpikeReport, StepReport, GRAVITY_JUMP_M, GRAVITY_REUSE_M, PLANE_TRAVEL_M};
pub use params::{
    ContactParams, LanderParams, NormalLaw, ParamError, SleepParams, ThrusterParams, WheelParams, CONTACT_POINT_COUNT,
    HULL_POINT_COUNT, SPIKE_COUNT,
};
pub use rest::{angular_momentum_com, deepest_contact_m, energy, is_at_rest, rest_on, settle, spikes_touching, Energy};
pub use state::{Actuation, ContactMemory, GravityMemo, LanderState, SleepState};
