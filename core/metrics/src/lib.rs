//! Swarm metrics: coverage of the union of sensing discs, degree, connectivity.
//!
//! A pure, deterministic library (no I/O, no clock, no threads, no hash maps): the same input gives
//! the same output bits. Everything works in the plane on plain `[f64; 2]` points ([`P2`]) in the
//! caller's length unit (the paper's 30 x 30 target area uses abstract "units"; areas are in
//! units squared).
//!
//! - [`CoverageGrid`]: the coverage objective this project uses in place of the paper's eq (13)
//!   (whose shoelace area depends on the vertex order and ignores R_s; see docs/model.md):
//!   area of (union of sensing discs ∩ target rectangle ∖ obstacle discs) divided by the free area
//!   (rectangle ∖ obstacle discs), computed by horizontal scanlines that are exact in x and use the
//!   midpoint rule in y, with an error bound reported next to every value
//!   (see [`Coverage::error_bound`]).
//! - [`convex_hull_area`]: the paper's eq (13) shoelace area, evaluated over the convex hull in
//!   counter-clockwise order (eq (13) itself depends on the vertex order; the hull is the reading
//!   the project adopts), kept for comparison with the paper. [`shoelace_area`] is eq (13)
//!   verbatim for a given order.
//! - [`degrees`], [`DegreeStats`], [`components`]: the communication graph with links between
//!   landers at distance `<= comm_range` (the paper's degree objective, eq (15), uses `R_c = 5`).

mod coverage;
mod graph;
mod hull;

pub use coverage::{
    Coverage, CoverageGrid, CoverageScratch, Disc, Rect, CAP_CONSTANT, DEFAULT_ROWS, MODEL_MIN_RADIUS_IN_ROWS,
    MODEL_SAFETY,
};
pub use graph::{components, degree_stats, degrees, DegreeStats};
pub use hull::{convex_hull, convex_hull_area, shoelace_area};

/// A point (or vector) in the plane: `[x, y]`.
pub type P2 = [f64; 2];
