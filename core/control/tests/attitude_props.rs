//! Properties of the attitude law over random attitudes, rates and wheel speeds (proptest).

use hopswarm_control::{attitude_error, AttitudeController, AttitudeMode, PdGains, WheelParams};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn quat() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("not near zero", |(w, x, y, z)| w * w + x * x + y * y + z * z > 0.01)
        .prop_map(|(w, x, y, z)| UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)))
}

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    /// The error is the short rotation that takes the actual attitude to the desired one, for
    /// either sign of either quaternion.
    #[test]
    fn error_rotates_actual_onto_desired(act in quat(), des in quat(), flip_a: bool, flip_d: bool) {
        let neg = |q: UnitQuaternion<f64>, f: bool| if f { UnitQuaternion::new_unchecked(-q.into_inner()) } else { q };
        let e = attitude_error(&neg(act, flip_a), &neg(des, flip_d));
        prop_assert!(e.norm() <= std::f64::consts::PI + 1e-12);
        let reached = act * UnitQuaternion::from_scaled_axis(e);
        prop_assert!(reached.angle_to(&des) < 1e-9, "{}", reached.angle_to(&des));
    }

    /// At rest, the body torque has a positive component along the error (it reduces it), and
    /// every limit holds whatever the wheels do.
    #[test]
    fn the_law_reduces_the_error_within_the_limits(
        act in quat(), des in quat(), rate in vec3(2.0), wheels in vec3(700.0)
    ) {
        let c = AttitudeController::new(PdGains::default(), WheelParams::default(), 0.1);
        let at_rest = c.command(&AttitudeMode::hold(des), &act, &Vector3::zeros(), &Vector3::zeros());
        let e = attitude_error(&act, &des);
        if e.norm() > 1e-9 {
            prop_assert!((-at_rest.motor_torque_n_m).dot(&e) > 0.0);
        }
        let cmd = c.command(&AttitudeMode::hold(des), &act, &rate, &wheels);
        let w = c.wheel;
        prop_assert!(cmd.motor_torque_n_m.amax() <= w.max_torque_n_m * (1.0 + 1e-12));
        for i in 0..3 {
            let next = wheels[i] + cmd.motor_torque_n_m[i] / w.inertia_kg_m2 * c.dt_s;
            // never spun further past the limit, never pushed over it
            prop_assert!(next.abs() <= w.max_speed_rad_s.max(wheels[i].abs()) + 1e-9);
        }
    }
}
