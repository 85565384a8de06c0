//! Independent random streams derived from (master seed, purpose, index).
//!
//! Every random draw in a run comes from a stream named here, so adding a new use of
//! randomness never shifts the draws of an existing one, and lander 7's stream is the same
//! whether the swarm runs in one process or in a hundred.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a random stream is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    Obstacles = 1,
    Deploy = 2,
    /// Per-lander streams (index = lander id).
    Lander = 3,
    Faults = 4,
    Evolution = 5,
    /// The impact's ejecta tracers.
    Ejecta = 6,
}

pub use hopswarm_rng::mix64;

/// The stream for (seed, purpose, index).
pub fn stream(seed: u64, purpose: Purpose, index: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(stream_seed(seed, purpose, index))
}

/// The 64-bit key of the stream for (seed, purpose, index), for a consumer that seeds its own
/// generator.
pub fn stream_seed(seed: u64, purpose: Purpose, index: u64) -> u64 {
    mix64(mix64(seed) ^ mix64(purpose as u64).rotate_left(17) ^ mix64(index).rotate_left(41))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_differ_by_purpose_and_index_and_repeat_by_seed() {
        let a: u64 = stream(1, Purpose::Deploy, 0).random();
        let b: u64 = stream(1, Purpose::Deploy, 0).random();
        let c: u64 = stream(1, Purpose::Deploy, 1).random();
        let d: u64 = stream(1, Purpose::Obstacles, 0).random();
        let e: u64 = stream(2, Purpose::Deploy, 0).random();
        assert_eq!(a, b);
        assert!(a != c && a != d && a != e && c != d);
    }
}
