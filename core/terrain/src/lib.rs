//! Terrains for rigid-body landers: a pure core crate (no I/O, no clock).
//!
//! A [`Terrain`] is everything a lander's dynamics needs to know about the ground it lives on,
//! in one frame (the terrain frame: body-fixed for an asteroid, the plate's frame for `flat`):
//!
//! - [`Terrain::probe`]: where the surface is near a point (signed distance, outward normal,
//!   closest point), for contact at spike tips and cube faces;
//! - [`Terrain::gravity`]: the static gravitational acceleration and potential;
//! - [`Terrain::spin`]: the frame's angular velocity relative to inertial space, so the dynamics
//!   can add centrifugal and Coriolis terms (zero for `flat`).
//!
//! Frames: right-handed, metres, SI units. Determinism: every query is a pure function of its
//! input (same input, same bits).

mod flat;

pub use flat::FlatTerrain;

use nalgebra::{Point3, Unit, Vector3};

/// The surface near a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceProbe {
    /// Signed distance from the query point to the surface, m: positive outside the solid,
    /// negative inside (penetration depth is `-distance_m`).
    pub distance_m: f64,
    /// Outward unit normal of the surface at `point` (for contact forces).
    pub normal: Unit<Vector3<f64>>,
    /// Closest point on the surface, m.
    pub point: Point3<f64>,
}

/// Static gravity at a point (no spin terms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityAt {
    /// Gravitational potential `U > 0` (m^2/s^2); for `flat`, `-g . p` relative to the plate.
    pub potential: f64,
    /// Gravitational acceleration `+grad U`, m/s^2.
    pub accel: Vector3<f64>,
}

/// The ground a lander lives on, in the terrain frame.
pub trait Terrain: Send + Sync + std::fmt::Debug {
    /// The surface near `p`, or `None` when `p` is certainly farther than `max_dist_m` outside
    /// the surface (a cheap reject; implementations may still answer for farther points).
    /// Points inside the solid always get an answer (negative distance).
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe>;

    /// Static gravitational acceleration and potential at `p` (no centrifugal term).
    fn gravity(&self, p: &Point3<f64>) -> GravityAt;

    /// Angular velocity of the terrain frame relative to inertial space, rad/s, in the terrain
    /// frame (constant). Zero for a non-rotating terrain.
    fn spin(&self) -> Vector3<f64>;

    /// Effective acceleration felt by a body at rest in the terrain frame: gravity plus the
    /// centrifugal term `-w x (w x p)`, m/s^2.
    fn effective_gravity(&self, p: &Point3<f64>) -> Vector3<f64> {
        let w = self.spin();
        self.gravity(p).accel - w.cross(&w.cross(&p.coords))
    }
}
