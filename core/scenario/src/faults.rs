//! Which landers the scenario's `[faults]` table kills, and when.

use crate::seeds::{stream, Purpose};
use crate::Scenario;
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

/// Whether lander `id` has failed by `step` (it gives no answer to that step's tick).
pub fn is_killed(s: &Scenario, killed: &[u16], id: u16, step: u64) -> bool {
    step >= s.faults.kill_step && killed.binary_search(&id).is_ok()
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
}
