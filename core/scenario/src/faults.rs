//! Which landers the scenario's `[faults]` table kills, and when.

use crate::seeds::{stream, Purpose};
use crate::{FaultEvent, FaultKind, Scenario};
use rand::Rng;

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

/// The hardware faults (`radio`, `thruster`, `wheel`) acting on lander `id` at `step`.
pub fn hardware_faults(s: &Scenario, id: u16, step: u64) -> impl Iterator<Item = &FaultEvent> {
    s.faults.events.iter().filter(move |e| e.kind != FaultKind::Kill && e.lander == id && e.active_at(step))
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
        let radio = |k| hardware_faults(&s, 1, k).count();
        assert_eq!((radio(9), radio(10), radio(14), radio(15)), (0, 1, 1, 0));
        assert_eq!(hardware_faults(&s, 3, 99).map(|e| e.kind).collect::<Vec<_>>(), vec![FaultKind::Thruster]);
        assert!(!is_killed(&s, &[], 2, 19) && is_killed(&s, &[], 2, 20) && is_killed(&s, &[], 2, 99));
        assert_eq!(hardware_faults(&s, 2, 50).count(), 0, "a kill is the lander's own doing");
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
}
