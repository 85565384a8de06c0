//! Propellant: the burn stops when the tank is empty, the mass drops by
//! exactly the propellant used, the velocity gained follows the rocket equation
//! `dv = Isp g0 ln(m0 / m1)` (Isp 370 s, paper Sec. 5.1; g0 = 9.80665), and an empty tank
//! with the thruster commanded on counts as idle (a resting lander stays asleep).
//!
//! Tolerances: propellant and mass bookkeeping exact to 1e-18 kg; burn time within one 1 ms
//! substep of `m_prop / (F / (Isp g0))`; delta-v 1e-6 relative (explicit mass update per 1 ms
//! substep, an O(h) error of about (dm/m) / 2 per substep).

mod common;

use common::flat;
use hopswarm_dynamics::{rest_on, step, Actuation, LanderParams, LanderState, STANDARD_GRAVITY_M_S2};
use hopswarm_terrain::FlatTerrain;
use nalgebra::{Point3, UnitQuaternion, Vector3};

#[test]
fn burn_stops_when_empty_and_mass_drops_by_the_propellant_used() {
    let params = LanderParams { propellant_capacity_kg: 1e-3, ..LanderParams::default() };
    let terrain = FlatTerrain::new(0.0);
    let mut s = LanderState::new(&params, Point3::new(0.0, 0.0, 100.0), UnitQuaternion::identity());
    let m0 = s.mass_kg(&params);
    let on = Actuation { thruster_on: true, ..Actuation::IDLE };
    let mdot = params.thruster.mass_flow_kg_s();
    let burn_s = params.propellant_capacity_kg / mdot;
    let mut used = 0.0;
    let mut last_burning_substep = 0u64;
    let h = 1e-3;
    for k in 0..((burn_s + 5.0) / h) as u64 {
        let r = step(&mut s, &params, &on, &terrain, h, 1);
        used += r.propellant_used_kg;
        if r.propellant_used_kg > 0.0 {
            last_burning_substep = k + 1;
            // The accelerometer reads the thrust along body +z (a 1 ms step, mass from its start).
            let m = s.mass_kg(&params) + r.propellant_used_kg;
            let f = params.thruster.thrust_n * (r.propellant_used_kg / (mdot * h)) / m;
            assert!((r.specific_force_body_m_s2 - Vector3::new(0.0, 0.0, f)).norm() < 1e-15);
        } else {
            assert_eq!(r.specific_force_body_m_s2, Vector3::zeros());
        }
    }
    let t_burn = last_burning_substep as f64 * h;
    let m1 = s.mass_kg(&params);
    let dv_expected = params.thruster.isp_s * STANDARD_GRAVITY_M_S2 * (m0 / m1).ln();
    eprintln!(
        "1 g burn: {t_burn:.3} s (expected {burn_s:.3} s), used {used:.3e} kg, dv {:.6} m/s (rocket eq {dv_expected:.6})",
        s.vel_m_s.z
    );
    assert_eq!(s.propellant_kg, 0.0);
    assert!((used - params.propellant_capacity_kg).abs() < 1e-18);
    assert!((m0 - m1 - used).abs() < 1e-18);
    assert!(t_burn >= burn_s && t_burn - burn_s <= h);
    assert!((s.vel_m_s.z / dv_expected - 1.0).abs() < 1e-6);
    // Thrusting along body +z only.
    assert!(s.vel_m_s.xy().norm() < 1e-15);
}

#[test]
fn empty_tank_is_idle_and_the_lander_stays_asleep() {
    let params = LanderParams::default();
    let terrain = flat(1e-3);
    let mut s = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
    s.propellant_kg = 0.0;
    let on = Actuation { thruster_on: true, ..Actuation::IDLE };
    let p0 = s.pos_m;
    for _ in 0..100 {
        let r = step(&mut s, &params, &on, &terrain, 0.01, 10);
        assert!(r.asleep && r.propellant_used_kg == 0.0);
    }
    assert_eq!(s.pos_m, p0);
}
