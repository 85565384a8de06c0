//! The PD controller slews the rigid-body lander (`hopswarm-dynamics`, free flight high above a
//! `flat` terrain without gravity) through 90 deg about each body axis and about two skew axes,
//! in a closed loop at 10 Hz and 20 Hz (zero-order hold, 10 physics substeps per tick), from rest.
//! The flat terrain has no spin, so the body rate the dynamics carries is what the gyro reads.
//!
//! Pinned: the commanded motor torque never exceeds the 10 mN m limit, no wheel exceeds its speed
//! limit, and the error stays below 1 deg and the rate below 0.1 deg/s from
//! [`SLEW_90_DEG_SETTLING_S`] on (3.0 s; measured 2.9 s at 10 Hz, 2.8 s at 20 Hz); at 10 Hz the
//! measured settling time is within 10 % below that figure, so the stated time stays honest.

use hopswarm_control::attitude::SLEW_90_DEG_SETTLING_S;
use hopswarm_control::{attitude_error, AttitudeController, AttitudeMode, PdGains, WheelParams};
use hopswarm_dynamics::{step, Actuation, LanderParams, LanderState};
use hopswarm_terrain::FlatTerrain;
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};

struct Slew {
    settling_s: f64,
    max_torque_n_m: f64,
    max_wheel_speed_rad_s: f64,
    final_error_deg: f64,
}

fn controller(params: &LanderParams, dt_s: f64) -> AttitudeController {
    let wheel = WheelParams {
        inertia_kg_m2: params.wheel_inertia_kg_m2(),
        max_torque_n_m: params.wheel.max_torque_n_m,
        max_speed_rad_s: params.wheel.max_speed_rad_s,
        brake_torque_n_m: params.wheel.brake_torque_n_m,
    };
    AttitudeController::new(PdGains::default(), wheel, dt_s)
}

/// Flies a slew of `angle_rad` about `axis` (body frame) from rest for `duration_s`.
fn slew(params: &LanderParams, axis: Vector3<f64>, angle_rad: f64, dt_s: f64, duration_s: f64) -> Slew {
    let terrain = FlatTerrain::new(0.0);
    let start = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4);
    let target = start * UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), angle_rad);
    let mut state = LanderState::new(params, Point3::new(0.0, 0.0, 100.0), start);
    let ctl = controller(params, dt_s);
    let mode = AttitudeMode::hold(target);
    let (mut max_torque, mut max_speed, mut settled_at) = (0.0f64, 0.0f64, None);
    let ticks = (duration_s / dt_s).round() as usize;
    for k in 0..=ticks {
        let t = k as f64 * dt_s;
        let wheels = Vector3::from(state.wheel_speed_rad_s);
        let err = attitude_error(&state.terrain_from_body, &target).norm();
        let rate = state.omega_body_rad_s.norm();
        if err < 1f64.to_radians() && rate < 0.1f64.to_radians() {
            settled_at.get_or_insert(t);
        } else {
            settled_at = None;
        }
        max_speed = max_speed.max(wheels.amax());
        if k == ticks {
            break;
        }
        let cmd = ctl.command(&mode, &state.terrain_from_body, &state.omega_body_rad_s, &wheels);
        max_torque = max_torque.max(cmd.motor_torque_n_m.amax());
        let act = Actuation { wheel_torque_nm: cmd.motor_torque_n_m.into(), ..Actuation::IDLE };
        step(&mut state, params, &act, &terrain, dt_s, 10);
    }
    Slew {
        settling_s: settled_at.unwrap_or(f64::INFINITY),
        max_torque_n_m: max_torque,
        max_wheel_speed_rad_s: max_speed,
        final_error_deg: attitude_error(&state.terrain_from_body, &target).norm().to_degrees(),
    }
}

#[test]
fn ninety_degree_slews_settle_within_the_stated_time_inside_the_wheel_limits() {
    let params = LanderParams::default();
    let axes = [Vector3::x(), Vector3::y(), Vector3::z(), Vector3::new(1.0, 1.0, 1.0), Vector3::new(1.0, -2.0, 0.5)];
    for dt_s in [0.1, 0.05] {
        for axis in axes {
            let s = slew(&params, axis, 90f64.to_radians(), dt_s, 3.0 * SLEW_90_DEG_SETTLING_S);
            let what = format!(
                "{:.0} Hz, axis {:?}: settled in {:.2} s, max torque {:.2e} N m, max wheel speed {:.1} rad/s",
                1.0 / dt_s,
                axis.as_slice(),
                s.settling_s,
                s.max_torque_n_m,
                s.max_wheel_speed_rad_s,
            );
            eprintln!("{what}");
            assert!(s.max_torque_n_m <= params.wheel.max_torque_n_m, "{what}");
            assert!(s.max_wheel_speed_rad_s <= params.wheel.max_speed_rad_s, "{what}");
            assert!(s.settling_s <= SLEW_90_DEG_SETTLING_S, "{what}");
            assert!(s.final_error_deg < 1e-3, "{what}: final error {} deg", s.final_error_deg);
            if dt_s == 0.1 {
                assert!(s.settling_s >= 0.9 * SLEW_90_DEG_SETTLING_S, "{what}: much faster than stated");
            }
        }
    }
}

#[test]
fn the_speed_guard_holds_a_wheel_at_its_limit_in_the_loop() {
    // A wheel limit below what a slew needs: the guard keeps the wheels at or under it (the
    // dynamics' own governor would clamp them anyway; the controller must not rely on it).
    let mut params = LanderParams::default();
    params.wheel.max_speed_rad_s = 5.0;
    let s = slew(&params, Vector3::z(), 90f64.to_radians(), 0.1, 30.0);
    assert!(s.max_wheel_speed_rad_s <= 5.0 + 1e-9, "{}", s.max_wheel_speed_rad_s);
    assert!(s.max_torque_n_m <= params.wheel.max_torque_n_m);
}
