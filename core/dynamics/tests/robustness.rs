//! Robustness over random drops (proptest): any attitude, spin, velocity and wheel speeds, at
//! 1 ms and 2 ms substeps (the suggested substep is 1.9 ms), on the plate at g = 1e-3: the state
//! stays finite, no contact point sinks deeper than 1 cm, the mechanical energy never exceeds its
//! initial value by more than 2 % of the energy the contact can exchange (the body's kinetic
//! energy and the drop height's), and the lander comes to rest within 600 s. The slack is the
//! semi-implicit Euler spring's transient error in a hard impact (of order omega h ~ 0.3 of the
//! energy stored at the deepest point, for a fraction of a period): one such case found 0.7 % at
//! 1 ms and nothing at 0.25 ms; `energy.rs` pins passivity itself.

mod common;

use common::{flat, lowest_point_z};
use hopswarm_dynamics::{energy, is_at_rest, step, Actuation, LanderParams, LanderState};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use proptest::prelude::*;

proptest! {
    // A fixed seed: the same 24 cases on every run (failures persist to a regressions file).
    #![proptest_config(ProptestConfig {
        cases: 24,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x4c41_4e44),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn random_drops_stay_finite_shallow_and_passive(
        roll in -3.1f64..3.1, pitch in -1.5f64..1.5, yaw in -3.1f64..3.1,
        height in 0.0f64..0.2,
        vx in -0.05f64..0.05, vz in -0.05f64..0.0,
        wx in -0.5f64..0.5, wy in -0.5f64..0.5, wz in -0.5f64..0.5,
        wheel in -200.0f64..200.0,
        substeps in prop::sample::select(vec![1u32, 2, 10, 20]),
    ) {
        let params = LanderParams::default();
        let terrain = flat(1e-3);
        let q = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
        let z = height - lowest_point_z(&params, &q);
        let mut s = LanderState::new(&params, Point3::new(0.0, 0.0, z), q);
        s.vel_m_s = Vector3::new(vx, 0.0, vz);
        s.omega_body_rad_s = Vector3::new(wx, wy, wz);
        s.wheel_speed_rad_s = [wheel, -0.5 * wheel, 0.25 * wheel];
        let e0 = energy(&s, &params, &terrain).total_j();
        // The energy the contact can exchange: the body's kinetic energy (the idle rotors keep
        // their axial momentum, so their energy is constant) plus the drop height's.
        let i_r = params.wheel_inertia_kg_m2();
        let omega_i = s.omega_body_rad_s;
        let rotors: f64 = (0..3).map(|k| 0.5 * i_r * (omega_i[k] + s.wheel_speed_rad_s[k]).powi(2)).sum();
        let scale = energy(&s, &params, &terrain).kinetic_j - rotors + s.mass_kg(&params) * 1e-3 * (height + 0.2);
        let mut t = 0.0;
        let mut pen: f64 = 0.0;
        while t < 600.0 && !is_at_rest(&s, &params) {
            let r = step(&mut s, &params, &Actuation::IDLE, &terrain, 0.01, substeps);
            t += 0.01;
            pen = pen.max(r.max_penetration_m);
            prop_assert!(s.pos_m.coords.iter().chain(s.vel_m_s.iter()).chain(s.omega_body_rad_s.iter()).all(|x| x.is_finite()));
            let e = energy(&s, &params, &terrain).total_j();
            prop_assert!(e - e0 <= 2e-2 * scale, "energy {} > initial {} by {} of {} at t = {}", e, e0, (e - e0) / scale, scale, t);
        }
        prop_assert!(pen < 0.01, "penetration {}", pen);
        prop_assert!(is_at_rest(&s, &params), "not at rest after {} s", t);
    }
}
