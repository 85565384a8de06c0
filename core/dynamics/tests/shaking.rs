//! Ground shaking (`Actuation::ground_accel_m_s2`, the world's seismic input): a lander resting
//! on the plate at Ryugu-like gravity (g = 1.3e-4 m/s^2, Watanabe et al. 2019) wakes up when the
//! ground shakes; a shake whose downward ground acceleration exceeds g (the lander feels more
//! than g upward) for one period lofts it (no contact for a while), a shake below g leaves it in
//! contact throughout; the accelerometer reads the contact forces, which carry the shaking.

mod common;

use common::{flat, DT_S, SUBSTEPS};
use hopswarm_dynamics::{rest_on, step, Actuation, LanderParams, LanderState, StepReport};
use nalgebra::{Point3, Vector3};

const G: f64 = 1.3e-4;
/// The shaking's frequency, Hz (the seismic model's 10 Hz): one period is 10 steps of 10 ms.
const F_HZ: f64 = 10.0;

fn asleep_on_plate(params: &LanderParams) -> LanderState {
    let s = rest_on(&flat(G), &Point3::new(0.0, 0.0, 1.0), 0.2, params).unwrap();
    assert!(s.sleep.asleep, "rest_on leaves it asleep");
    s
}

fn shaking(a_z: f64) -> Actuation {
    Actuation { ground_accel_m_s2: [0.0, 0.0, a_z], ..Actuation::IDLE }
}

/// Steps `n` steps, the ground accelerating along z by `a_z(step)`; returns the reports.
fn run(s: &mut LanderState, params: &LanderParams, n: usize, a_z: impl Fn(usize) -> f64) -> Vec<StepReport> {
    let t = flat(G);
    (0..n).map(|k| step(s, params, &shaking(a_z(k)), &t, DT_S, SUBSTEPS)).collect()
}

#[test]
fn a_shake_stronger_than_gravity_lofts_a_resting_lander() {
    let params = LanderParams::default();
    let mut s = asleep_on_plate(&params);
    let z0 = s.pos_m.z;
    // The ground accelerates downward at 2 g for one period (0.1 s): the lander feels g upward
    // net, leaves the ground, rises and falls back.
    let period_steps = (1.0 / F_HZ / DT_S).round() as usize;
    let reports = run(&mut s, &params, 400, |k| if k < period_steps { -2.0 * G } else { 0.0 });
    assert!(!reports[0].asleep && reports[0].substeps_run > 0, "the shake wakes it: {:?}", reports[0]);
    let free: Vec<usize> = (0..reports.len()).filter(|&k| !reports[k].touched_during_step).collect();
    // Unloading takes a few ms (contact springs at 22 Hz); then free flight: up for ~0.1 s with
    // g net, up again ballistically for ~0.1 s, down for ~0.2 s.
    println!("no contact in {} steps, from step {:?} to {:?}", free.len(), free.first(), free.last());
    // The first flight, from the first shaking steps, then smaller bounces (the contact
    // dampers return about 60 % of the landing speed).
    let first = free.iter().enumerate().take_while(|&(i, &k)| k == free[0] + i).count();
    println!("first flight: {first} steps from step {}", free[0]);
    assert!(free[0] <= 2 && first >= 20, "lofted from step {} for {first} steps: {free:?}", free[0]);
    // In flight the accelerometer reads nothing (free fall, shaking or not).
    let k = period_steps / 2;
    assert!(free.contains(&k), "in flight at step {k}, while the ground shakes");
    assert!(reports[k].specific_force_body_m_s2.norm() < 1e-12, "{:?}", reports[k].specific_force_body_m_s2);
    // It came down again on the same spot and settles.
    let last = reports.last().unwrap();
    assert!(last.touched_during_step && (s.pos_m.z - z0).abs() < 1e-6, "{:?}", s.pos_m);
    let mut settle = s;
    let r = run(&mut settle, &params, 1000, |_| 0.0);
    assert!(r.iter().any(|r| r.asleep), "settles and sleeps after the shake");
}

#[test]
fn a_shake_weaker_than_gravity_keeps_it_in_contact_and_shows_on_the_accelerometer() {
    let params = LanderParams::default();
    let rest = asleep_on_plate(&params);
    let at_rest = rest.sleep.cached.specific_force_body_m_s2;
    assert!((at_rest - Vector3::new(0.0, 0.0, G)).norm() < 1e-15, "{at_rest:?}");
    // Three periods of a Hann-windowed 10 Hz shake, peak 0.5 g (a seismic packet below g).
    let mut s = rest;
    let n = (3.0 / F_HZ / DT_S).round() as usize;
    let shake = |k: usize| {
        let t = (k as f64 + 0.5) * DT_S;
        let w = (std::f64::consts::PI * t * F_HZ / 3.0).sin().powi(2);
        -0.5 * G * w * (2.0 * std::f64::consts::PI * F_HZ * (t - 1.5 / F_HZ)).cos()
    };
    let reports = run(&mut s, &params, n, shake);
    assert!(!reports[0].asleep);
    for (k, r) in reports.iter().enumerate() {
        assert!(r.contacts_touching >= 4 && r.touched_during_step, "step {k}: {r:?}");
        assert_eq!(r.contacts_sliding, 0, "step {k}");
    }
    // The accelerometer follows the shaking: the contact force is m (g + a_ground) on average.
    let max_dev = reports.iter().map(|r| (r.specific_force_body_m_s2 - at_rest).norm()).fold(0.0, f64::max);
    println!("largest accelerometer change during the shake {:.3} g", max_dev / G);
    assert!(max_dev > 0.3 * G && max_dev < 1.0 * G, "{max_dev:e}");
    // A constant ground acceleration down at 0.5 g, after the springs settle: reads 0.5 g.
    let mut c = rest;
    let r = run(&mut c, &params, 200, |_| -0.5 * G);
    assert!(r.iter().all(|r| r.contacts_touching >= 4));
    let sf = r.last().unwrap().specific_force_body_m_s2;
    assert!((sf - Vector3::new(0.0, 0.0, 0.5 * G)).norm() < 1e-3 * G, "{sf:?}");
}

#[test]
fn still_ground_is_no_input_and_non_finite_shaking_counts_as_none() {
    let params = LanderParams::default();
    let rest = asleep_on_plate(&params);
    let idle = Actuation { ground_accel_m_s2: [0.0, -0.0, 0.0], ..Actuation::IDLE };
    assert!(idle.is_idle(&rest) && idle.ground_accel().is_none());
    let nan = Actuation { ground_accel_m_s2: [f64::NAN, f64::INFINITY, 0.0], ..Actuation::IDLE };
    assert!(nan.is_idle(&rest));
    assert!(!shaking(1e-9).is_idle(&rest));
    // Asleep and idle: untouched.
    let mut s = rest;
    let r = step(&mut s, &params, &idle, &flat(G), DT_S, SUBSTEPS);
    assert!(r.asleep && s == rest);
}
