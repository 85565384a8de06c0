//! Cost of `step` per substep and per simulated second (no criterion: `std::time::Instant`, best of
//! 5 runs), at 10 ms steps of 1 ms substeps and at the scenarios' 0.1 s ticks of 20, for the cases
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

/// Cost per substep and per simulated second (best of 5), and how many landers one core could run
/// at 200x real time; 10 ms steps of 1 ms substeps.
fn measure(name: &str, params: &LanderParams, start: LanderState, steps: u32, baseline: Option<f64>) -> f64 {
    measure_at(name, params, start, steps, baseline, DT_S, SUBSTEPS)
}

/// As [`measure`] with the step `dt_s` of `substeps`; returns simulated seconds per wall second.
fn measure_at(
    name: &str,
    params: &LanderParams,
    start: LanderState,
    steps: u32,
    baseline: Option<f64>,
    dt_s: f64,
    substeps: u32,
) -> f64 {
    // `cargo bench --bench step -- WORD`: only the baseline and the cases whose name contains WORD.
    let filter: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    if baseline.is_some() && !filter.is_empty() && !filter.iter().any(|f| name.contains(f.as_str())) {
        return 0.0;
    }
    let terrain = FlatTerrain::new(1e-3);
    let mut best = f64::INFINITY;
    let mut run = 0u64;
    for _ in 0..5 {
        let mut s = start;
        run = 0;
        let t0 = Instant::now();
        for _ in 0..steps {
            run += black_box(step(&mut s, params, &Actuation::IDLE, &terrain, dt_s, substeps)).substeps_run as u64;
        }
        best = best.min(t0.elapsed().as_secs_f64());
        black_box(s);
    }
    let sim_per_wall = steps as f64 * dt_s / best;
    let ns_per_substep = if run > 0 { best * 1e9 / run as f64 } else { 0.0 };
    let ratio = baseline.map_or(String::from("baseline"), |b| format!("{:.2}x baseline", sim_per_wall / b));
    println!(
        "{name:<36} {ns_per_substep:>7.1} ns/substep {:>9.1} us per simulated s {:>9.1} landers at 200x per core  ({ratio})",
        1e6 / sim_per_wall,
        sim_per_wall / 200.0,
    );
    sim_per_wall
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

    // The scenarios' tick: 0.1 s steps of 20 substeps (5 ms); contact subdivides to 1.9 ms.
    measure_at("tick 0.1 s/20: resting awake", &awake, resting, 2_000, Some(base), 0.1, 20);
    measure_at("tick 0.1 s/20: asleep", &params, asleep, 20_000, Some(base), 0.1, 20);
    measure_at("tick 0.1 s/20: flight, high", &params, high, 2_000, Some(base), 0.1, 20);
}
