//! The follower's side of the lockstep: a lander or the mothership, from its start to the end
//! of the run.
//!
//! A follower waits for ticks. Before its first tick it asks the world to join (the world
//! starts stepping when every follower has asked), as soon as it has discovered the world's
//! endpoints and then every [`Follower::REPEAT`] until ticked. After a tick it answers; a
//! silence longer than the world takes to count it lost makes a lander ask to rejoin; a tick
//! far beyond its last one means the world took it back after counting it lost, and its
//! onboard software starts afresh. While the world is paused it sends holds (ticks for
//! [`hopswarm_proto::HOLD_STEP`]), which end a silence and are not answered. The run ends with a
//! shutdown tick, or, when the shutdown tick of a lossy link never comes, a silence after the
//! run's last step.
//!
//! The node feeds [`Follower::idle`] each time [`Follower::POLL`] passes without a tick and
//! [`Follower::tick`] with each tick; what to do comes back as a value. No clock is read:
//! time is counted in polls.

use std::time::Duration;

/// The lockstep's timing as a follower sees it (from the scenario's `[lockstep]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FollowerConfig {
    /// How long a follower waits for its first tick: `discovery_timeout_s` + 30 s (the world
    /// gives up after `discovery_timeout_s` without everyone; the margin covers its start).
    pub first_wait: Duration,
    /// How long a follower that was ticked waits for the next tick before it gives up
    /// (`idle_timeout_s`).
    pub idle: Duration,
    /// How long the world takes to count a silent follower lost, plus a second:
    /// `timeout_ms` x `lost_after_missed` + 1 s. After that much silence a lander asks to
    /// rejoin, and after the run's last step a follower stops waiting for its shutdown tick.
    pub lost_wait: Duration,
    /// More than this many steps between two ticks: the world counted the lander lost and
    /// took it back (`lost_after_missed`).
    pub lost_after_missed: u32,
    /// The run's last step (`steps` - 1).
    pub last_step: u64,
    /// Landers ask to rejoin after a silence and restart after a gap; the mothership does
    /// neither (the world never counts it lost, it only stops waiting for it).
    pub rejoins: bool,
}

impl FollowerConfig {
    /// The timing of a run of `steps` steps with the scenario's `[lockstep]` numbers.
    pub fn new(
        timeout_ms: u64,
        lost_after_missed: u32,
        discovery_timeout_s: u64,
        idle_timeout_s: u64,
        steps: u64,
        rejoins: bool,
    ) -> FollowerConfig {
        FollowerConfig {
            first_wait: Duration::from_secs(discovery_timeout_s + 30),
            idle: Duration::from_secs(idle_timeout_s),
            lost_wait: Duration::from_millis(timeout_ms * u64::from(lost_after_missed)) + Duration::from_secs(1),
            lost_after_missed,
            last_step: steps.saturating_sub(1),
            rejoins,
        }
    }
}

/// What to do after a poll passed without a tick.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Idle {
    /// Nothing: wait for the next poll.
    Wait,
    /// Ask the world to join (before the first tick).
    AskToJoin,
    /// Ask the world to take this lander back after `silent` without a tick since `last_step`;
    /// `first` on the first request of this silence.
    AskToRejoin { first: bool, silent: Duration, last_step: u64 },
    /// The run's last step was answered and no shutdown tick came: the run is over.
    Done,
    /// No tick for too long: the world is gone.
    GiveUp(NoTick),
}

/// A follower gave up waiting for the world.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no tick from the world for {} s (last step {last_step:?})", waited.as_secs())]
pub struct NoTick {
    pub waited: Duration,
    pub last_step: Option<u64>,
}

/// What to do with a tick.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Tick {
    /// The world says the run is over.
    Shutdown,
    /// A repeat of a step already answered: ignore it.
    Repeat,
    /// A hold ([`hopswarm_proto::HOLD_STEP`]): the world is paused; nothing to answer.
    Hold,
    /// Answer it. `first`: the follower's first tick; `restart_after`: the world took this
    /// lander back after counting it lost (the step it last answered): its onboard software
    /// starts afresh before it answers.
    Answer { first: bool, restart_after: Option<u64> },
}

/// One follower's place in the run.
#[derive(Debug, Clone)]
pub struct Follower {
    config: FollowerConfig,
    /// Polls waited for the first tick, and when the last join request went out.
    waited: Duration,
    last_ask: Option<Duration>,
    /// The last step answered.
    last_step: Option<u64>,
    /// Silence since the last tick, after the first.
    silent: Duration,
}

impl Follower {
    /// How long a follower waits for a tick before it looks again.
    pub const POLL: Duration = Duration::from_millis(500);
    /// How often an unanswered join request is repeated. The request is reliable; it is
    /// repeated only for the case where it was written just before its writer matched the
    /// world's reader (a volatile writer skips what it wrote before a match). Repeating it
    /// often would load the world at the start of a large swarm.
    pub const REPEAT: Duration = Duration::from_secs(5);

    pub fn new(config: FollowerConfig) -> Follower {
        Follower { config, waited: Duration::ZERO, last_ask: None, last_step: None, silent: Duration::ZERO }
    }

    /// At the start, before any poll: ask to join if the world is already known.
    /// `world_known` (the world's tick writer and answer reader discovered) is asked only when
    /// a request would be due.
    pub fn start(&mut self, world_known: impl FnOnce() -> bool) -> bool {
        self.join_due(world_known)
    }

    /// A poll passed without a tick.
    pub fn idle(&mut self, world_known: impl FnOnce() -> bool) -> Idle {
        let c = self.config;
        let Some(last_step) = self.last_step else {
            if self.waited >= c.first_wait {
                return Idle::GiveUp(NoTick { waited: c.first_wait, last_step: None });
            }
            self.waited += Self::POLL;
            return if self.join_due(world_known) { Idle::AskToJoin } else { Idle::Wait };
        };
        self.silent += Self::POLL;
        if self.silent >= c.lost_wait.min(c.idle) && last_step == c.last_step {
            return Idle::Done;
        }
        if self.silent >= c.idle {
            return Idle::GiveUp(NoTick { waited: c.idle, last_step: Some(last_step) });
        }
        if c.rejoins && self.silent >= c.lost_wait {
            let first = self.silent < c.lost_wait + Self::POLL;
            return Idle::AskToRejoin { first, silent: self.silent, last_step };
        }
        Idle::Wait
    }

    /// A tick came: the silence is over.
    pub fn heard(&mut self) {
        self.silent = Duration::ZERO;
    }

    /// A sample came that could not be read. A follower that does not rejoin (the mothership)
    /// counts it as the end of a silence; one that rejoins (a lander) does not, so unreadable
    /// samples cannot hold off its request to rejoin.
    pub fn unreadable(&mut self) {
        if !self.config.rejoins {
            self.heard();
        }
    }

    /// A tick for `step` came, addressed to this follower; `shutdown` if the world says the run
    /// is over.
    pub fn tick(&mut self, step: u64, shutdown: bool) -> Tick {
        if shutdown {
            return Tick::Shutdown;
        }
        if step == hopswarm_proto::HOLD_STEP {
            // paused before the first step: the wait for the first tick starts again
            if self.last_step.is_none() {
                self.waited = Duration::ZERO;
            }
            return Tick::Hold;
        }
        match self.last_step {
            Some(s) if step <= s => Tick::Repeat,
            Some(s) if self.config.rejoins && step > s + u64::from(self.config.lost_after_missed) => {
                Tick::Answer { first: false, restart_after: Some(s) }
            }
            Some(_) => Tick::Answer { first: false, restart_after: None },
            None => Tick::Answer { first: true, restart_after: None },
        }
    }

    /// The follower answered the tick of `step`.
    pub fn answered(&mut self, step: u64) {
        self.last_step = Some(step);
    }

    /// The last step answered.
    pub fn last_step(&self) -> Option<u64> {
        self.last_step
    }

    /// How long the follower has waited for its first tick (it stops counting at that tick).
    pub fn first_wait_so_far(&self) -> Duration {
        self.waited
    }

    fn join_due(&mut self, world_known: impl FnOnce() -> bool) -> bool {
        let due = self.last_ask.is_none_or(|t| self.waited >= t + Self::REPEAT) && world_known();
        if due {
            self.last_ask = Some(self.waited);
        }
        due
    }
}
