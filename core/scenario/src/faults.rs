//! Which landers the scenario's `[faults]` table kills, and when; and when its network faults
//! start and end.

use crate::seeds::{stream, Purpose};
use crate::{FaultEvent, FaultKind, NetworkFault, NetworkFaultKind, Scenario};
use rand::Rng;
use std::collections::BTreeMap;

/// The landers that fail at `faults.kill_step`, ascending: round(kill_fraction x landers)
/// (halves up) ids drawn without replacement from the seed's `Faults` stream (index 0).
pub fn killed_landers(s: &Scenario) -> Vec<u16> {
    let n = usize::from(s.landers);
    let count = ((s.faults.kill_fraction * n as f64) + 0.5).floor().clamp(0.0, n as f64) as usize;
    if count == 0 {
        return Vec::new();
    }
    // partial Fisher-Yates shuffle of 0..n
    let mut rng = stream(s.seed, Purpose::Faults, 0);
    let mut ids: Vec<u16> = (0..s.landers).collect();
    for k in 0..count {
        let j = rng.random_range(k..n);
        ids.swap(k, j);
    }
    let mut out = ids[..count].to_vec();
    out.sort_unstable();
    out
}

/// Whether lander `id` has failed by `step` (it gives no answer to that step's tick): one of
/// `killed` (from [`killed_landers`]) at `faults.kill_step`, or a `kill` event of its own.
pub fn is_killed(s: &Scenario, killed: &[u16], id: u16, step: u64) -> bool {
    (step >= s.faults.kill_step && killed.binary_search(&id).is_ok())
        || s.faults.events.iter().any(|e| e.kind == FaultKind::Kill && e.lander == id && e.active_at(step))
}

/// The hardware faults (`radio`, `thruster`, `wheel`, `camera`) of `events` (the scenario's
/// `faults.events`, or the world's damage) acting on lander `id` at `step`.
pub fn hardware_faults(events: &[FaultEvent], id: u16, step: u64) -> impl Iterator<Item = &FaultEvent> {
    events.iter().filter(move |e| e.kind != FaultKind::Kill && e.lander == id && e.active_at(step))
}

/// The state of one host's link for one kind of network fault: which `faults.network` entry
/// sets it (the latest started of those acting), or none (the link is healthy in that respect).
pub type LinkStates = BTreeMap<(u8, NetworkFaultKind), Option<usize>>;

/// When the network faults start (the world's step reaches theirs) and end (their `seconds`
/// of wall-clock time have passed), for `hopswarm netfaults`. Pure: the caller brings the step
/// it heard and the time.
#[derive(Clone, Debug)]
pub struct NetworkSchedule {
    faults: Vec<NetworkFault>,
    /// When each fault started, s on the caller's clock.
    started: Vec<Option<f64>>,
}

impl NetworkSchedule {
    pub fn new(faults: &[NetworkFault]) -> Self {
        NetworkSchedule { faults: faults.to_vec(), started: vec![None; faults.len()] }
    }

    /// The faults that started at this call (the world is at `step` at time `now_s`).
    pub fn advance(&mut self, step: u64, now_s: f64) -> Vec<usize> {
        let mut out = Vec::new();
        for (i, f) in self.faults.iter().enumerate() {
            if self.started[i].is_none() && step >= f.step {
                self.started[i] = Some(now_s);
                out.push(i);
            }
        }
        out
    }

    fn acting(&self, i: usize, now_s: f64) -> bool {
        let f = &self.faults[i];
        self.started[i].is_some_and(|t0| f.seconds == 0.0 || now_s - t0 < f.seconds)
    }

    /// What every host's link should be at `now_s`: for each (host, kind) any fault names, the
    /// fault acting on it that started last (ties: the later entry), or `None`.
    pub fn links(&self, now_s: f64) -> LinkStates {
        let mut out = LinkStates::new();
        for (i, f) in self.faults.iter().enumerate() {
            let slot = out.entry((f.host, f.kind)).or_insert(None);
            if self.acting(i, now_s) {
                let later = match *slot {
                    None => true,
                    Some(j) => self.started[i] >= self.started[j],
                };
                if later {
                    *slot = Some(i);
                }
            }
        }
        out
    }

    /// Whether every fault has started, and every one with a length has ended, by `now_s`.
    pub fn is_done(&self, now_s: f64) -> bool {
        (0..self.faults.len())
            .all(|i| self.started[i].is_some() && (self.faults[i].seconds == 0.0 || !self.acting(i, now_s)))
    }

    /// When the next acting fault ends, s on the caller's clock, if any does.
    pub fn next_end(&self, now_s: f64) -> Option<f64> {
        (0..self.faults.len())
            .filter(|&i| self.acting(i, now_s) && self.faults[i].seconds > 0.0)
            .filter_map(|i| self.started[i].map(|t0| t0 + self.faults[i].seconds))
            .min_by(f64::total_cmp)
    }

    /// The faults that have not started.
    pub fn pending(&self) -> impl Iterator<Item = &NetworkFault> {
        self.faults.iter().zip(&self.started).filter(|(_, s)| s.is_none()).map(|(f, _)| f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(landers: u16, fraction: f64, seed: u64) -> Scenario {
        let mut s = Scenario::from_toml("name = \"f\"", "f.toml").unwrap();
        s.landers = landers;
        s.faults.kill_fraction = fraction;
        s.seed = seed;
        s
    }

    #[test]
    fn ten_percent_rounds_halves_up_and_depends_on_the_seed() {
        assert_eq!(killed_landers(&scenario(40, 0.1, 1)).len(), 4);
        assert_eq!(killed_landers(&scenario(65, 0.1, 1)).len(), 7);
        assert_eq!(killed_landers(&scenario(64, 0.1, 1)).len(), 6);
        assert_eq!(killed_landers(&scenario(4, 0.1, 1)).len(), 0);
        assert_eq!(killed_landers(&scenario(10, 1.0, 1)), (0..10).collect::<Vec<u16>>());
        let a = killed_landers(&scenario(100, 0.1, 1));
        assert_eq!(a, killed_landers(&scenario(100, 0.1, 1)));
        assert_ne!(a, killed_landers(&scenario(100, 0.1, 2)));
        assert!(a.windows(2).all(|w| w[0] < w[1]) && a.iter().all(|&i| i < 100));
    }

    #[test]
    fn events_act_from_their_step_for_their_length_and_kills_are_for_good() {
        let text = "name = \"f\"\nlanders = 4\nsteps = 100\n\
                    [[faults.events]]\nkind = \"radio\"\nlander = 1\nstep = 10\nsteps = 5\n\
                    [[faults.events]]\nkind = \"kill\"\nlander = 2\nstep = 20\n\
                    [[faults.events]]\nkind = \"thruster\"\nlander = 3\nstep = 0\n";
        let s = Scenario::from_toml(text, "f.toml").unwrap();
        let radio = |k| hardware_faults(&s.faults.events, 1, k).count();
        assert_eq!((radio(9), radio(10), radio(14), radio(15)), (0, 1, 1, 0));
        assert_eq!(
            hardware_faults(&s.faults.events, 3, 99).map(|e| e.kind).collect::<Vec<_>>(),
            vec![FaultKind::Thruster]
        );
        assert!(!is_killed(&s, &[], 2, 19) && is_killed(&s, &[], 2, 20) && is_killed(&s, &[], 2, 99));
        assert_eq!(hardware_faults(&s.faults.events, 2, 50).count(), 0, "a kill is the lander's own doing");
        // round trip through the resolved file
        assert_eq!(Scenario::from_toml(&s.to_toml(), "r.toml").unwrap().faults, s.faults);
    }

    #[test]
    fn bad_events_are_one_line_naming_the_key() {
        let bad = |ev: &str| {
            let text = format!("name = \"f\"\nlanders = 4\nsteps = 100\n[[faults.events]]\n{ev}\n");
            Scenario::from_toml(&text, "f.toml").unwrap_err().to_string()
        };
        assert!(bad("kind = \"radio\"\nlander = 4\nstep = 1").contains("faults.events[0].lander"));
        assert!(bad("kind = \"radio\"\nlander = 0\nstep = 100").contains("faults.events[0].step"));
        assert!(bad("kind = \"wheel\"\nlander = 0\nstep = 1").contains("wheels need dynamics.model"));
        assert!(bad("kind = \"kill\"\nlander = 0\nstep = 1\nsteps = 3").contains("does not come back"));
        assert!(bad("kind = \"laser\"\nlander = 0\nstep = 1").contains("laser"));
    }

    #[test]
    fn network_faults_start_at_their_step_and_end_after_their_seconds() {
        let text = "name = \"f\"\nlanders = 4\nsteps = 1000\n\
                    [[faults.network]]\nkind = \"partition\"\nhost = 3\nstep = 100\nseconds = 10\n\
                    [[faults.network]]\nkind = \"loss\"\nhost = 2\nstep = 50\npercent = 5\nseconds = 4\n\
                    [[faults.network]]\nkind = \"loss\"\nhost = 2\nstep = 60\npercent = 20\nseconds = 1\n\
                    [[faults.network]]\nkind = \"delay\"\nhost = 0\nstep = 0\nms = 5\njitter_ms = 1\n";
        let s = Scenario::from_toml(text, "f.toml").unwrap();
        assert_eq!(Scenario::from_toml(&s.to_toml(), "r.toml").unwrap().faults, s.faults);
        let mut n = NetworkSchedule::new(&s.faults.network);
        let state = |n: &NetworkSchedule, t: f64, h: u8, k: NetworkFaultKind| n.links(t)[&(h, k)];
        assert_eq!(n.advance(0, 0.0), vec![3]);
        assert_eq!(state(&n, 0.0, 3, NetworkFaultKind::Partition), None);
        assert_eq!(state(&n, 0.0, 0, NetworkFaultKind::Delay), Some(3));
        assert_eq!(n.advance(55, 1.0), vec![1]);
        assert_eq!(n.advance(70, 2.0), vec![2]);
        // the later loss rules while it lasts, then the earlier one again, then none
        assert_eq!(state(&n, 2.5, 2, NetworkFaultKind::Loss), Some(2));
        assert_eq!(state(&n, 3.5, 2, NetworkFaultKind::Loss), Some(1));
        assert_eq!(state(&n, 5.0, 2, NetworkFaultKind::Loss), None);
        assert!(!n.is_done(5.0), "the partition has not started");
        assert_eq!(n.pending().count(), 1);
        assert_eq!(n.advance(100, 6.0), vec![0]);
        assert!(n.advance(200, 7.0).is_empty(), "a fault starts once");
        assert_eq!(state(&n, 15.9, 3, NetworkFaultKind::Partition), Some(0));
        assert_eq!(n.next_end(15.0), Some(16.0));
        assert!(!n.is_done(15.9));
        assert_eq!(state(&n, 16.0, 3, NetworkFaultKind::Partition), None);
        assert!(n.is_done(16.0), "the delay is for the rest of the run");
        assert_eq!(state(&n, 1e9, 0, NetworkFaultKind::Delay), Some(3));
        assert_eq!(n.next_end(16.0), None);
    }

    #[test]
    fn bad_network_faults_are_one_line_naming_the_key() {
        let bad = |ev: &str| {
            let text = format!("name = \"f\"\nlanders = 4\nsteps = 100\n[[faults.network]]\n{ev}\n");
            Scenario::from_toml(&text, "f.toml").unwrap_err().to_string()
        };
        assert!(bad("kind = \"partition\"\nhost = 200\nstep = 1").contains("faults.network[0].host"));
        assert!(bad("kind = \"partition\"\nhost = 1\nstep = 100").contains("faults.network[0].step"));
        assert!(bad("kind = \"partition\"\nhost = 1\nstep = 1\nseconds = -1").contains("faults.network[0].seconds"));
        assert!(bad("kind = \"loss\"\nhost = 1\nstep = 1").contains("faults.network[0].percent"));
        assert!(bad("kind = \"loss\"\nhost = 1\nstep = 1\npercent = 101").contains("faults.network[0].percent"));
        assert!(bad("kind = \"delay\"\nhost = 1\nstep = 1\nms = 5\njitter_ms = 6").contains("jitter_ms"));
        assert!(bad("kind = \"partition\"\nhost = 1\nstep = 1\nms = 5").contains("only kind = \"delay\" has ms"));
        assert!(bad("kind = \"flood\"\nhost = 1\nstep = 1").contains("flood"));
    }
}
