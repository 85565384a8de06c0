//! Tumbling threshold, paper eq (3) (Kalita et al. 2017, Sec. 5.2): tau_min = m g l sin(alpha + beta).
//!
//! Geometry: the paper's simulations use l = 0.1 m (Sec. 5.2), for which eq (3) gives tau_min
//! 7.07e-5 N m at g = 1e-3 and 7.07e-6 at 1e-4.
//! Our lander pivots about the edge through two adjacent bottom spike tips; the centre of mass
//! is `l = LanderParams::pivot_distance_m()` = 0.1523 m from that edge at alpha = 45 deg from the
//! vertical (beta = 0 on the plate), so eq (3) evaluated with the model's own l gives
//! tau_min = 1.077e-4 N m at g = 1e-3 and 1.077e-5 N m at g = 1e-4 (1.523 x the table values).
//!
//! Protocol: the lander rests upright (placed by `rest_on`, asleep); the y wheel's motor applies a
//! constant torque so that the body receives `tau` about +y (tipping towards +x) until the body's
//! tilt passes 45 deg (the centre of mass over the pivot: the end of the "pulse") or the time
//! limit; then the motor is idle and the lander settles. Tolerance: 10 % either side of tau_min
//! (and a sharper 2 % check): above, the lander ends on its next face (tilt 90 deg +-3 deg); below,
//! it stays upright (tilt < 1 deg) after holding the torque for the whole time limit.

mod common;

use common::{flat, run, tilt_rad};
use hopswarm_dynamics::{is_at_rest, rest_on, Actuation, LanderParams};
use nalgebra::Point3;

/// Final tilt (deg) after the torque pulse of `tau_n_m` on the body about +y at gravity `g`.
fn tumble_final_tilt_deg(params: &LanderParams, g: f64, tau_n_m: f64, hold_limit_s: f64) -> f64 {
    let params = *params;
    let terrain = flat(g);
    let mut s = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
    assert!(is_at_rest(&s, &params));
    let pulse_over = std::cell::Cell::new(false);
    let mut passed_top = false;
    run(
        &mut s,
        &params,
        &terrain,
        hold_limit_s + 400.0,
        |st, t| {
            if tilt_rad(st) > std::f64::consts::FRAC_PI_4 {
                passed_top = true;
            }
            pulse_over.set(pulse_over.get() || passed_top || t >= hold_limit_s);
            let mut a = Actuation::IDLE;
            if !pulse_over.get() {
                // The body receives the opposite of the motor torque.
                a.wheel_torque_nm[1] = -tau_n_m;
            }
            a
        },
        |_, r, _| pulse_over.get() && r.at_rest,
    );
    assert!(is_at_rest(&s, &params), "did not settle");
    tilt_rad(&s).to_degrees()
}

fn check(g: f64, hold_limit_s: f64, margin: f64) {
    check_with(&LanderParams::default(), g, hold_limit_s, margin);
}

fn check_with(params: &LanderParams, g: f64, hold_limit_s: f64, margin: f64) {
    let m = params.dry_mass_kg + params.propellant_capacity_kg;
    let l = params.pivot_distance_m();
    let tau_min = m * g * l * std::f64::consts::FRAC_PI_4.sin();
    let above = tumble_final_tilt_deg(params, g, (1.0 + margin) * tau_min, hold_limit_s);
    let below = tumble_final_tilt_deg(params, g, (1.0 - margin) * tau_min, hold_limit_s);
    eprintln!(
        "g {g}: tau_min(l = {l:.4}) = {tau_min:.4e} N m; final tilt at (1 + {margin}) tau_min {above:.2} deg, \
         at (1 - {margin}) tau_min {below:.3} deg"
    );
    assert!((above - 90.0).abs() < 3.0, "(1 + {margin}) tau_min: final tilt {above} deg");
    assert!(below < 1.0, "(1 - {margin}) tau_min: final tilt {below} deg");
}

#[test]
fn tumbles_just_above_eq3_threshold_at_1e_3() {
    check(1e-3, 200.0, 0.1);
}

#[test]
fn tumbles_just_above_eq3_threshold_at_1e_4() {
    check(1e-4, 600.0, 0.1);
}

/// The threshold is sharp: 2 % either side at g = 1e-3 and 1e-4.
#[test]
fn the_threshold_is_sharp_to_2_percent() {
    check(1e-3, 300.0, 0.02);
    check(1e-4, 900.0, 0.02);
}

/// The model's threshold against the paper's table value: eq (3) with l = 0.1 gives 7.07e-5 N m at
/// g = 1e-3; with the model's l it is larger by l / 0.1.
#[test]
fn eq3_with_the_paper_l_reproduces_the_table() {
    let tau = |l: f64, g: f64| 1.0 * g * l * std::f64::consts::FRAC_PI_4.sin();
    assert!((tau(0.1, 1e-3) / 7.07e-5 - 1.0).abs() < 1e-3);
    assert!((tau(0.1, 1e-4) / 7.07e-6 - 1.0).abs() < 1e-3);
    let l = LanderParams::default().pivot_distance_m();
    assert!((tau(l, 1e-3) / 1.077e-4 - 1.0).abs() < 1e-3);
}

/// With spikes of 0.03586 m the pivot is the paper's l = 0.1 m and eq (3) is the table's
/// 7.07e-5 / 7.07e-6 N m: the full contact model tumbles 10 % above it and not 10 % below.
#[test]
fn paper_geometry_tumbles_at_the_table_threshold() {
    let params = LanderParams { spike_length_m: (0.1 / 2f64.sqrt() - 0.05) * 3f64.sqrt(), ..LanderParams::default() };
    assert!((params.pivot_distance_m() - 0.1).abs() < 1e-12);
    check_with(&params, 1e-3, 200.0, 0.1);
    check_with(&params, 1e-4, 600.0, 0.1);
}
