//! The interface every gravity model offers to the rest of the system.

use crate::gravity::Polyhedron;

/// A static gravity field in the body-fixed frame (no spin terms: those belong to the frame,
/// see the terrain crate).
///
/// Contract: `p` in metres in the mesh frame; returns `(U, a)` with potential `U > 0`
/// (m^2/s^2) and acceleration `a = +grad U` (m/s^2). Deterministic: same input, same bits.
pub trait GravityField: Send + Sync + std::fmt::Debug {
    fn accel_potential(&self, p: [f64; 3]) -> (f64, [f64; 3]);
}

impl GravityField for Polyhedron {
    fn accel_potential(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        Polyhedron::accel_potential(self, p)
    }
}
