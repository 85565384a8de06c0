//! The crate's one error type.

/// A configuration the algorithm cannot run with; the message names the value and the range.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum EvolveError {
    #[error("population must be at least 2 (got {0})")]
    Population(usize),
    #[error("{name} must be a probability in [0, 1] (got {value})")]
    Probability { name: &'static str, value: f64 },
    #[error("{name} must be finite and >= 0 (got {value})")]
    Index { name: &'static str, value: f64 },
    #[error("bounds of variable {index}: lower {lower} must be finite and below upper {upper}")]
    Bounds { index: usize, lower: f64, upper: f64 },
    #[error("a genome needs at least one {0}")]
    EmptyGenome(&'static str),
}
