//! Free flight (no contact): the gyrostat conserves total angular momentum (body + wheels) while the
//! wheels exchange momentum with the body, and kinetic energy when no motor acts; the wheel speed
//! limit, the motor torque limit and the brake behave as documented; in a rotating terrain frame a
//! free lander moves uniformly in inertial space (centrifugal and Coriolis terms).
//!
//! Tolerances: momentum 1e-11 relative (the rotation step is exact in |H|; only rounding over 1e5
//! substeps remains); torque-free kinetic energy 1e-12 relative (the attitude drift is the exact
//! torque-free gyrostat solution, see `integrate.rs`);
//! rotating-frame motion 1e-9 m and 1e-9 rad after 100 s (the frame's turn is applied exactly).

mod common;

use common::{DT_S, SUBSTEPS};
use hopswarm_dynamics::{angular_momentum_com, energy, step, Actuation, LanderParams, LanderState};
use hopswarm_terrain::{FlatTerrain, GravityAt, SurfaceProbe, Terrain};
use nalgebra::{Point3, Rotation3, UnitQuaternion, Vector3};

fn tumbling(params: &LanderParams) -> LanderState {
    let mut s =
        LanderState::new(params, Point3::new(0.0, 0.0, 10.0), UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1));
    s.omega_body_rad_s = Vector3::new(0.3, -0.2, 0.5);
    s.wheel_speed_rad_s = [100.0, -50.0, 30.0];
    s
}

#[test]
fn torque_free_gyrostat_conserves_momentum_and_energy() {
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(0.0);
    let mut s = tumbling(&params);
    let h0 = angular_momentum_com(&s, &params, &terrain);
    let e0 = energy(&s, &params, &terrain).kinetic_j;
    let (mut dh, mut de) = (0.0f64, 0.0f64);
    for _ in 0..10_000 {
        let r = step(&mut s, &params, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS);
        assert_eq!(r.specific_force_body_m_s2, Vector3::zeros());
        dh = dh.max((angular_momentum_com(&s, &params, &terrain) - h0).norm() / h0.norm());
        de = de.max((energy(&s, &params, &terrain).kinetic_j / e0 - 1.0).abs());
    }
    eprintln!("100 s torque-free: |dH|/|H| {dh:.2e}, |dE|/E {de:.2e}; wheels {:?}", s.wheel_speed_rad_s);
    assert!(dh < 1e-11 && de < 1e-12);
}

#[test]
fn wheels_exchange_momentum_with_the_body_and_the_total_is_kept() {
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(0.0);
    let mut s = tumbling(&params);
    let h0 = angular_momentum_com(&s, &params, &terrain);
    let mut dh = 0.0f64;
    let mut energy_used = 0.0;
    for k in 0..2000 {
        let t = k as f64 * DT_S;
        let a =
            Actuation { wheel_torque_nm: [3e-3 * (0.7 * t).sin(), -5e-3 * (1.3 * t).cos(), 2e-3], ..Actuation::IDLE };
        let r = step(&mut s, &params, &a, &terrain, DT_S, SUBSTEPS);
        energy_used += r.wheel_energy_j;
        dh = dh.max((angular_momentum_com(&s, &params, &terrain) - h0).norm() / h0.norm());
    }
    // Then the motors stop: the kinetic energy is constant again.
    let e1 = energy(&s, &params, &terrain).kinetic_j;
    for _ in 0..2000 {
        step(&mut s, &params, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS);
    }
    let de = (energy(&s, &params, &terrain).kinetic_j / e1 - 1.0).abs();
    eprintln!("20 s of motor torques: |dH|/|H| {dh:.2e}, wheel energy {energy_used:.4e} J; then idle |dE|/E {de:.2e}");
    assert!(dh < 1e-11 && de < 1e-12 && energy_used > 0.0);
}

#[test]
fn wheel_speed_limit_and_torque_limit_hold() {
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(0.0);
    let mut s = LanderState::new(&params, Point3::new(0.0, 0.0, 10.0), UnitQuaternion::identity());
    // Commanding 1 N m gives the 10 mN m limit: relative wheel acceleration tau (1/I_r + 1/I_s).
    let a = Actuation { wheel_torque_nm: [1.0, 0.0, -1.0], ..Actuation::IDLE };
    step(&mut s, &params, &a, &terrain, 0.1, 100);
    let couple = 1.0 / params.wheel_inertia_kg_m2() + 1.0 / params.body_inertia_kg_m2;
    let expect = params.wheel.max_torque_n_m * 0.1 * couple;
    assert!((s.wheel_speed_rad_s[0] / expect - 1.0).abs() < 1e-12, "{} vs {expect}", s.wheel_speed_rad_s[0]);
    let mut top: f64 = 0.0;
    for _ in 0..1000 {
        step(&mut s, &params, &a, &terrain, DT_S, SUBSTEPS);
        top = top.max(s.wheel_speed_rad_s[0].abs()).max(s.wheel_speed_rad_s[2].abs());
        assert!(top <= params.wheel.max_speed_rad_s * (1.0 + 1e-12), "wheel at {top}");
    }
    assert!((s.wheel_speed_rad_s[0] / params.wheel.max_speed_rad_s - 1.0).abs() < 1e-12);
    assert!((s.wheel_speed_rad_s[2] / params.wheel.max_speed_rad_s + 1.0).abs() < 1e-12);
}

#[test]
fn brake_stops_the_wheel_without_reversing_it() {
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(0.0);
    let mut s = LanderState::new(&params, Point3::new(0.0, 0.0, 10.0), UnitQuaternion::identity());
    s.wheel_speed_rad_s = [300.0, 0.0, 0.0];
    let h0 = angular_momentum_com(&s, &params, &terrain);
    let a = Actuation { brake: [true; 3], ..Actuation::IDLE };
    let couple = 1.0 / params.wheel_inertia_kg_m2() + 1.0 / params.body_inertia_kg_m2;
    let stop_s = 300.0 / (params.wheel.brake_torque_n_m * couple);
    let mut prev = 300.0;
    let mut stopped_at = None;
    for k in 0..200 {
        let r = step(&mut s, &params, &a, &terrain, DT_S, SUBSTEPS);
        let w = s.wheel_speed_rad_s[0];
        assert!(w >= 0.0 && w <= prev, "wheel speed {w} after {prev}");
        assert_eq!(r.wheel_energy_j, 0.0);
        if w == 0.0 && stopped_at.is_none() {
            stopped_at = Some((k + 1) as f64 * DT_S);
        }
        prev = w;
    }
    let t = stopped_at.expect("wheel never stopped");
    eprintln!("brake: stopped after {t:.3} s (expected {stop_s:.3} s)");
    assert!(t >= stop_s && t - stop_s <= DT_S, "stopped at {t} s, expected {stop_s} s within one step");
    // The body took the wheel's momentum.
    assert!((angular_momentum_com(&s, &params, &terrain) - h0).norm() < 1e-12 * h0.norm());
}

/// No gravity, the frame spinning at `w` about z: a lander must move uniformly in inertial space.
#[derive(Debug)]
struct Spinning {
    w: Vector3<f64>,
}

impl Terrain for Spinning {
    fn probe(&self, _p: &Point3<f64>, _max_dist_m: f64) -> Option<SurfaceProbe> {
        None
    }
    fn gravity(&self, _p: &Point3<f64>) -> GravityAt {
        GravityAt { potential: 0.0, accel: Vector3::zeros() }
    }
    fn spin(&self) -> Vector3<f64> {
        self.w
    }
}

#[test]
fn rotating_frame_motion_is_uniform_in_inertial_space() {
    let params = LanderParams::default();
    let w = Vector3::new(0.0, 0.0, 0.01);
    let terrain = Spinning { w };
    let q0 = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.4);
    let mut s = LanderState::new(&params, Point3::new(3.0, -1.0, 2.0), q0);
    // Inertially: velocity (0.01, 0.02, 0) and no rotation; in the terrain frame subtract w x p and
    // the spin.
    let v_inertial = Vector3::new(0.01, 0.02, 0.0);
    s.vel_m_s = v_inertial - w.cross(&s.pos_m.coords);
    s.omega_body_rad_s = -q0.inverse_transform_vector(&w);
    s.wheel_speed_rad_s = [0.0, 50.0, 0.0];
    let p0 = s.pos_m;
    let t = 100.0;
    for _ in 0..(t / DT_S) as usize {
        step(&mut s, &params, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS);
    }
    // Terrain frame at time t is turned by w t about z from the inertial frame.
    let inertial_from_terrain = Rotation3::from_axis_angle(&Vector3::z_axis(), w.z * t);
    let p_inertial = inertial_from_terrain * s.pos_m;
    let err = (p_inertial - (p0 + v_inertial * t)).norm();
    let q_inertial = UnitQuaternion::from_rotation_matrix(&inertial_from_terrain) * s.terrain_from_body;
    // A gyrostat with isotropic inertia and momentum along a wheel axis: the body is inertially
    // still only if it had no rate; it had none, and the wheel momentum is along body y, so it stays.
    let turn = q_inertial.angle_to(&q0);
    eprintln!("rotating frame, 100 s: inertial position error {err:.2e} m, inertial attitude change {turn:.2e} rad");
    assert!(err < 1e-9, "{err}");
    assert!(turn < 1e-9, "{turn}");
}
