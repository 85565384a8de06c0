//! Cost of `step` per substep (no criterion: `std::time::Instant`, best of 5 runs), for the cases
//! a swarm runs: a lander asleep, resting awake (sleeping disabled: 4 spikes in contact), sliding
//! on its spikes, in flight near the ground (spikes probed) and high up (broad phase skips probes).
//! Flat terrain (the probe is nearly free, so this is the dynamics' own cost; mesh probes add
//! theirs per probed point). Ratios are against "resting awake" measured in the same run.
//!
//! Run: `cargo bench -p hopswarm-dynamics --bench step`.

use std::hint::black_box;
use std::time::Instant;

use hopswarm_dynamics::{rest_on, step, Actuation, LanderParams, LanderState, SleepParams};
use hopswarm_terrain::FlatTerrain;
use nalgebra::{Point3, UnitQuaternion, Vector3};

const DT_S: f64 = 0.01;
const SUBSTEPS: u32 = 10;

/// Substeps per second of wall time (best of 5), and how many landers one core could run at
/// 200x real time with 1 ms substeps.
fn measure(name: &str, params: &LanderParams, start: LanderState, steps: u32, baseline: Option<f64>) -> f64 {
    // `cargo bench --bench step -- WORD`: only the baseline and the cases whose name contains WORD.
    let filter: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    if baseline.is_some() && !filter.is_empty() && !filter.iter().any(|f| name.contains(f.as_str())) {
        return 0.0;
    }
    let terrain = FlatTerrain::new(1e-3);
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let mut s = start;
        let t0 = Instant::now();
        for _ in 0..steps {
            black_box(step(&mut s, params, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS));
        }
        best = best.min(t0.elapsed().as_secs_f64());
        black_box(s);
    }
    let substeps = steps as f64 * SUBSTEPS as f64;
    let rate = substeps / best;
    let landers_200x = rate / (200.0 * 1000.0);
    let ratio = baseline.map_or(String::from("baseline"), |b| format!("{:.2}x baseline", rate / b));
    println!(
        "{name:<28} {:>8.1} ns/substep {:>12.3e} substeps/s  {:>8.1} landers at 200x per core  ({ratio})",
        1e9 / rate,
        rate,
        landers_200x
    );
    rate
}

fn main() {
    let terrain = FlatTerrain::new(1e-3);
    let awake = LanderParams { sleep: SleepParams { enabled: false, ..Default::default() }, ..Default::default() };
    let params = LanderParams::default();

    let resting = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &awake).unwrap();
    let base = measure("resting awake (4 spikes)", &awake, resting, 20_000, None);

    let asleep = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
    assert!(asleep.sleep.asleep);
    measure("resting asleep", &params, asleep, 200_000, Some(base));

    // mu = 0.3: slides at 0.1 m/s for 30 s without tipping over (mu = 1 would tip it at this speed).
    let mut slippery = awake;
    slippery.contact.friction_mu = 0.3;
    let mut sliding = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &slippery).unwrap();
    sliding.vel_m_s = Vector3::new(0.1, 0.0, 0.0);
    let mut check = sliding;
    let r = (0..2_000).map(|_| step(&mut check, &slippery, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS)).last().unwrap();
    assert!(r.contacts_sliding == 4 && r.contacts_touching == 4, "not sliding on 4 spikes: {r:?}");
    measure("sliding (4 spikes)", &slippery, sliding, 2_000, Some(base));

    let q = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    let mut low = LanderState::new(&params, Point3::new(0.0, 0.0, 0.195), q);
    low.vel_m_s = Vector3::new(0.05, 0.0, 0.0);
    low.omega_body_rad_s = Vector3::new(0.0, 0.0, 0.2);
    measure("flight, spikes probed", &params, low, 20, Some(base));

    let mut high = LanderState::new(&params, Point3::new(0.0, 0.0, 2.0), q);
    high.vel_m_s = Vector3::new(0.05, 0.0, 0.05);
    high.omega_body_rad_s = Vector3::new(0.1, 0.3, 0.2);
    measure("flight, high (broad phase)", &params, high, 20_000, Some(base));
    measure("resting awake, again", &awake, resting, 20_000, Some(base));
}
