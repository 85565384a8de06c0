//! The lockstep protocol's rules, as state machines with no I/O, no clock and no middleware.
//!
//! The world steps in lockstep with its followers (every lander and the mothership): it ticks
//! each of them, waits for their answers or a timeout, and applies the answers in lander-id
//! order, so that a run never depends on process scheduling. This crate holds the rules of
//! that exchange; the nodes and the in-process twin feed it what arrives and do what it
//! returns.
//!
//! - [`barrier`]: the world's side: joins and topic ownership, the answers a step takes,
//!   rejoins, the mothership's liveness, the counters;
//! - [`follower`]: a lander's or the mothership's side: when to ask to join, when to ask to
//!   rejoin after a silence, when the run is over.

pub mod barrier;
pub mod follower;

pub use barrier::{Answer, Barrier, Join, Mothership, Rejoin};
pub use follower::{Follower, FollowerConfig, Idle, NoTick, Tick};
pub use hopswarm_proto::{LanderId, HOLD_STEP, JOIN_STEP};

/// Why an answer was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reject {
    /// A value is NaN or infinite.
    NonFinite,
    /// The answer is for another step than the one in progress.
    WrongStep,
    /// The answer names another lander than the topic it came on.
    WrongLander,
    /// The commanded force exceeds the actuator limit.
    OutOfRange,
    /// The lander is lost or not part of the scenario.
    NotExpected,
}

impl Reject {
    pub fn as_str(&self) -> &'static str {
        match self {
            Reject::NonFinite => "non_finite",
            Reject::WrongStep => "wrong_step",
            Reject::WrongLander => "wrong_lander",
            Reject::OutOfRange => "out_of_range",
            Reject::NotExpected => "not_expected",
        }
    }
}

/// Why the world refuses to take a lander back into the lockstep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RejoinRefused {
    #[error("no such lander")]
    NoSuchLander,
    #[error("it is not lost")]
    NotLost,
    #[error("the impact destroyed it")]
    Destroyed,
}

/// Counters the world keeps about the lockstep and the input it refused (reported on
/// `/diagnostics` and in `summary.json`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Expected answers that did not arrive in time, summed over the steps.
    pub unresponsive: u64,
    pub rejected_non_finite: u64,
    pub rejected_wrong_step: u64,
    pub rejected_wrong_lander: u64,
    pub rejected_out_of_range: u64,
    pub rejected_not_expected: u64,
    pub rejected_impostor: u64,
    pub rejected_malformed: u64,
    pub duplicate_answers: u64,
    /// Landers taken back after a restart (`lander_node --rejoin`).
    pub rejoined: u64,
}

impl Counters {
    /// Every refused message (duplicates and missed answers are not refusals).
    pub fn rejected_total(&self) -> u64 {
        self.rejected_non_finite
            + self.rejected_wrong_step
            + self.rejected_wrong_lander
            + self.rejected_out_of_range
            + self.rejected_not_expected
            + self.rejected_impostor
            + self.rejected_malformed
    }

    /// Count one answer refused for `reason`.
    pub fn count(&mut self, reason: Reject) {
        match reason {
            Reject::NonFinite => self.rejected_non_finite += 1,
            Reject::WrongStep => self.rejected_wrong_step += 1,
            Reject::WrongLander => self.rejected_wrong_lander += 1,
            Reject::OutOfRange => self.rejected_out_of_range += 1,
            Reject::NotExpected => self.rejected_not_expected += 1,
        }
    }
}

#[cfg(test)]
mod tests;
