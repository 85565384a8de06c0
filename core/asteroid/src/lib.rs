//! Asteroid shape and gravity for hopswarm: a pure core crate (no I/O, no clock, no hash maps;
//! same input, same output bits; only [`FastField::build`] fans out with rayon, collecting in index
//! order, so its result does not depend on the thread count).
//!
//! - [`parse_obj`] / [`Mesh::new`]: a closed, consistently outward-oriented triangle mesh in
//!   metres, validated on load (the first offending face or edge is named in the error), with its
//!   volume, centroid, inertia tensor, surface area and a stable content hash.
//! - [`Polyhedron`]: the exact gravity of that mesh at constant density (Werner & Scheeres 1997):
//!   potential `U > 0` (m^2/s^2), acceleration `+grad U` (m/s^2, into the body) and the
//!   gravity-gradient tensor (1/s^2), valid inside, on and outside the body.
//! - [`FastField`]: an approximation of that field for points near the surface (a grid of cubic
//!   Hermite interpolants of the far faces' field plus the near faces summed exactly), built once
//!   in parallel and serialised without I/O ([`FastField::to_bytes`], [`FastField::from_bytes`]).
//!
//! Frames: everything is in the mesh's own (body-fixed) frame. Units: SI throughout; OBJ text is
//! scaled to metres on load.

mod error;
mod facet;
mod fast;
mod fast_bytes;
mod field;
mod gravity;
mod hermite;
mod mesh;
mod obj;

pub use error::{AsteroidError, FaceRef, VertexRef};
pub use fast::{FastField, FastFieldKey, FastFieldParams, FastFieldStats};
pub use fast_bytes::FORMAT_VERSION as FAST_FIELD_FORMAT_VERSION;
pub use field::GravityField;
pub use gravity::{GravitySample, Polyhedron, GRAVITATIONAL_CONSTANT};
pub use mesh::Mesh;
pub use obj::parse_obj;
