//! Reaction-wheel hops and tumbles against a table computed from Kalita et al. 2017, eqs (3)-(7)
//! (Sec. 5.2, whose Figs 12-13 plot the torques), with the paper's l = 0.1 m, m = 1 kg, a 100 g
//! disc wheel of r = 4.3 cm (Sec. 5.1), I_s = m a^2 / 6 = 1.667e-3 kg m^2 for its 1U cube (Sec. 4),
//! alpha = 45 deg, beta = 0 and eta = I_r / (I_s + m l^2 + I_r), derived from angular momentum
//! about the spike tip (see docs/model.md). Tolerance: the digits the table prints, i.e. within
//! half a unit of the last printed digit ([`printed`]).

use hopswarm_control::wheel_hop::{
    hop_distance_m, hop_wheel_speed_rad_s, longest_hop_m, min_brake_torque_n_m, tumble_min_torque_n_m,
    tumble_wheel_speed_rad_s,
};
use hopswarm_control::{plan_tumble, plan_wheel_hop, BodyParams, WheelHopRequest, WheelParams};
use hopswarm_units::{rad_s_of_rpm, rpm_of_rad_s};
use nalgebra::{UnitQuaternion, Vector3};

fn paper() -> (BodyParams, WheelParams) {
    (BodyParams::default(), WheelParams::disc(0.1, 0.043))
}

/// Asserts that `value` rounds to `text` (a number as the table prints it): `|value - text|` is at
/// most half a unit of `text`'s last digit.
#[track_caller]
fn printed(value: f64, text: &str) {
    let (mantissa, exp) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (text, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let half_unit = 0.5 * 10f64.powi(exp - decimals);
    let want: f64 = text.parse().unwrap();
    assert!((value - want).abs() <= half_unit * (1.0 + 1e-9), "{value} does not print as {text}");
}

fn rpm(rad_s: f64) -> f64 {
    rpm_of_rad_s(rad_s)
}

#[test]
fn eta_is_i_r_over_the_pivot_inertia_plus_i_r() {
    // Derived from paper eqs (4)-(7) (eta is undefined there): conserving angular momentum about
    // the spike tip while the brake locks the wheel, eta = I_r / (I_s + m l^2 + I_r) = 7.86e-3;
    // I_r = m r^2 / 2 = 9.25e-5 kg m^2 for the paper's 100 g, 4.3 cm wheel (solid disc)
    let (body, wheel) = paper();
    printed(wheel.inertia_kg_m2, "9.25e-5");
    printed(body.eta(&wheel), "7.86e-3");
}

#[test]
fn tumble_threshold_torque_eq3() {
    let (body, _) = paper();
    printed(tumble_min_torque_n_m(&body, 1e-3, 0.0), "7.07e-5");
    printed(tumble_min_torque_n_m(&body, 1e-4, 0.0), "7.07e-6");
}

#[test]
fn tumble_wheel_speed_eq4() {
    let (body, wheel) = paper();
    printed(rpm(tumble_wheel_speed_rad_s(&body, &wheel, 1e-3, 0.0)), "85.7");
    printed(rpm(tumble_wheel_speed_rad_s(&body, &wheel, 1e-4, 0.0)), "27.1");
}

#[test]
fn hop_wheel_speed_eq5() {
    let (body, wheel) = paper();
    for (g, row) in [(1e-3, ["384", "859", "1215"]), (1e-4, ["121", "272", "384"])] {
        for (d, text) in [1.0, 5.0, 10.0].into_iter().zip(row) {
            printed(rpm(hop_wheel_speed_rad_s(&body, &wheel, g, 0.0, d)), text);
        }
    }
}

#[test]
fn min_braking_torque_eq7() {
    let (body, wheel) = paper();
    // mN m
    for (g, row) in [(1e-3, ["2.1", "10.5", "21"]), (1e-4, ["0.21", "1.05", "2.1"])] {
        for (d, text) in [1.0, 5.0, 10.0].into_iter().zip(row) {
            printed(1e3 * min_brake_torque_n_m(&body, &wheel, g, 0.0, d), text);
        }
    }
}

#[test]
fn longest_hop_at_10_mnm_braking() {
    let (body, wheel) = paper();
    printed(longest_hop_m(&body, &wheel, 1e-3, 0.0, 0.01), "4.77");
    printed(longest_hop_m(&body, &wheel, 1e-4, 0.0, 0.01), "47.7");
}

#[test]
fn the_closed_form_tau_min_matches_eq7_maximised() {
    // Maximising eq (7) over w_r with the small I_r dropped from eta's denominator: tau_min(d) =
    // d g (I_s + m l^2) / (0.5611 l^2), 0.79 % below the exact maximum of (7): tolerance 1 %.
    let (body, wheel) = paper();
    for (g, d) in [(1e-3, 1.0), (1e-4, 5.0), (1e-3, 10.0)] {
        let closed_form = d * g * body.pivot_inertia_kg_m2() / (0.5611 * body.pivot_m * body.pivot_m);
        let exact = min_brake_torque_n_m(&body, &wheel, g, 0.0, d);
        assert!(((exact - closed_form) / exact).abs() < 1e-2, "{exact} vs {closed_form}");
        // ...and exactly the form with I_r kept (0.5611 to its 4 printed digits: 1e-4)
        let with_ir =
            d * g * (body.pivot_inertia_kg_m2() + wheel.inertia_kg_m2) / (0.5611 * body.pivot_m * body.pivot_m);
        assert!(((exact - with_ir) / exact).abs() < 1e-4, "{exact} vs {with_ir}");
        // at that torque the best wheel speed hops exactly d
        let x_best = 0.860333589;
        let w = (x_best * exact / (body.eta(&wheel) * wheel.inertia_kg_m2)).sqrt();
        assert!((hop_distance_m(&body, &wheel, g, 0.0, w, exact) - d).abs() < 1e-9 * d);
    }
}

#[test]
fn eq7_tends_to_eq5_for_an_impulsive_brake() {
    let (body, wheel) = paper();
    let w = hop_wheel_speed_rad_s(&body, &wheel, 1e-3, 0.0, 5.0);
    let d = hop_distance_m(&body, &wheel, 1e-3, 0.0, w, 1e3);
    assert!((d - 5.0).abs() < 1e-4, "{d}");
}

fn level(d_m: f64, g: f64) -> WheelHopRequest {
    WheelHopRequest::new(
        Vector3::new(d_m, 0.0, 0.0),
        Vector3::new(0.0, 0.0, -g),
        Vector3::z_axis(),
        UnitQuaternion::identity(),
    )
}

#[test]
fn the_planner_hops_the_request_with_the_scenario_brake_and_caps_with_a_weak_one() {
    let (body, mut wheel) = paper();
    // 30 mN m brake (scenario default) > 21 mN m: a 10 m hop at g = 1e-3 is possible
    wheel.brake_torque_n_m = 0.03;
    let p = plan_wheel_hop(&body, &wheel, &level(10.0, 1e-3)).unwrap();
    assert!(!p.limited);
    assert!((p.predicted_distance_m - 10.0).abs() < 1e-9);
    // a finite brake needs more than eq (5)'s impulsive speed (1215 rpm)
    assert!(p.spin.wheel_speed_rad_s.abs() > p.impulsive_wheel_speed_rad_s);
    printed(rpm(p.impulsive_wheel_speed_rad_s), "1215");
    let check = hop_distance_m(&body, &wheel, 1e-3, 0.0, p.spin.wheel_speed_rad_s.abs(), 0.03);
    assert!((check - 10.0).abs() < 1e-9);
    // 10 mN m brake: the longest hop is 4.77 m (the table), the plan says so
    wheel.brake_torque_n_m = 0.01;
    let p = plan_wheel_hop(&body, &wheel, &level(10.0, 1e-3)).unwrap();
    assert!(p.limited);
    printed(p.predicted_distance_m, "4.77");
    // the wheel speed limit caps too
    wheel.brake_torque_n_m = 0.03;
    wheel.max_speed_rad_s = rad_s_of_rpm(1000.0);
    let p = plan_wheel_hop(&body, &wheel, &level(10.0, 1e-3)).unwrap();
    assert!(p.limited && p.spin.wheel_speed_rad_s.abs() <= wheel.max_speed_rad_s);
    assert!(p.predicted_distance_m < 10.0);
}

#[test]
fn the_tumble_plan_uses_eq3_and_eq4() {
    let (body, wheel) = paper();
    let t = plan_tumble(&body, &wheel, &level(0.5, 1e-4), 2.0).unwrap();
    printed(t.min_torque_n_m, "7.07e-6");
    printed(rpm(t.brake_mode_wheel_speed_rad_s), "27.1");
    // tipping by torque: twice eq (3), on wheel 1 (up x +x = +y), the body feeling +y
    assert_eq!(t.wheel, 1);
    assert!((t.tip_torque_n_m + 2.0 * t.min_torque_n_m).abs() < 1e-18);
    assert!((t.tip_angle_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    // eq (2) with the full restoring torque: theta = (tau - tau_min) t^2 / (2 (I_s + m l^2))
    let theta = (2.0 - 1.0) * t.min_torque_n_m * t.tip_time_s.powi(2) / (2.0 * body.pivot_inertia_kg_m2());
    assert!((theta - t.tip_angle_rad).abs() < 1e-12);
    // braked at more than ~1.14 times eq (4)'s speed the lander would leave the ground
    assert!(t.brake_mode_lift_off_factor > 1.1 && t.brake_mode_lift_off_factor < 1.2);
    // step 2 l sin(alpha) = 0.1414 m: 0.5 m is 4 tumbles
    assert!((t.step_m - 0.1f64 * 2f64.sqrt()).abs() < 1e-15);
    assert_eq!(t.tumbles, 4);
}
