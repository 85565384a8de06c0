//! Resting landers neither creep nor jitter: a lander dropped on the plate
//! comes to rest, then its centre of mass moves less than 1e-6 m and its attitude less than 1e-6 rad
//! over 1000 s simulated, with sleeping disabled (the contact model itself holds it) and enabled
//! (asleep, it is not integrated at all). Also on a 20 deg slope (below the friction angle
//! atan(mu) = 45 deg), where the spikes carry a constant tangential load, and on a spinning
//! spherical asteroid at 45 deg latitude (centrifugal load, Coriolis terms, in the rotating frame).

mod common;

use common::{flat, DT_S, SUBSTEPS};
use hopswarm_dynamics::{is_at_rest, rest_on, step, Actuation, LanderParams, LanderState};
use hopswarm_terrain::{GravityAt, SurfaceProbe, Terrain};
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};

/// A plane through the origin tilted by `slope` about y, solid below, gravity `-g z`.
#[derive(Debug)]
struct Slope {
    n: Unit<Vector3<f64>>,
    g: f64,
}

impl Slope {
    fn new(slope_rad: f64, g: f64) -> Slope {
        Slope { n: Unit::new_normalize(Vector3::new(slope_rad.sin(), 0.0, slope_rad.cos())), g }
    }
}

impl Terrain for Slope {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let d = p.coords.dot(&self.n);
        (d <= max_dist_m).then(|| SurfaceProbe { distance_m: d, normal: self.n, point: p - self.n.into_inner() * d })
    }
    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        GravityAt { potential: -self.g * p.z, accel: Vector3::new(0.0, 0.0, -self.g) }
    }
    fn spin(&self) -> Vector3<f64> {
        Vector3::zeros()
    }
}

/// A spinning spherical asteroid (radius 250 m, surface gravity 2e-4 m/s^2, Castalia's 4.07 h spin
/// about z): at 45 deg latitude the centrifugal term tilts the effective gravity by ~6 deg from the
/// normal, a constant tangential load in the rotating frame.
#[derive(Debug)]
struct SpinningBall {
    r: f64,
    gm: f64,
    w: Vector3<f64>,
}

impl Terrain for SpinningBall {
    fn probe(&self, p: &Point3<f64>, max_dist_m: f64) -> Option<SurfaceProbe> {
        let d = p.coords.norm() - self.r;
        let n = Unit::new_normalize(p.coords);
        (d <= max_dist_m).then(|| SurfaceProbe {
            distance_m: d,
            normal: n,
            point: Point3::from(n.into_inner() * self.r),
        })
    }
    fn gravity(&self, p: &Point3<f64>) -> GravityAt {
        let r = p.coords.norm();
        GravityAt { potential: self.gm / r, accel: -p.coords * (self.gm / (r * r * r)) }
    }
    fn spin(&self) -> Vector3<f64> {
        self.w
    }
}

/// Runs idle until at rest (at most `limit_s`), returns the time it took.
fn settle_idle(s: &mut LanderState, params: &LanderParams, terrain: &dyn Terrain, limit_s: f64) -> f64 {
    let mut t = 0.0;
    while t < limit_s {
        let r = step(s, params, &Actuation::IDLE, terrain, DT_S, SUBSTEPS);
        t += DT_S;
        if r.at_rest {
            return t;
        }
    }
    panic!("not at rest after {limit_s} s");
}

/// Largest drift of the centre of mass (m) and attitude (rad) over `secs` of idle steps.
fn drift(s: &mut LanderState, params: &LanderParams, terrain: &dyn Terrain, secs: f64) -> (f64, f64, u64) {
    let (p0, q0) = (s.pos_m, s.terrain_from_body);
    let (mut dp, mut dq, mut substeps) = (0.0f64, 0.0f64, 0u64);
    for _ in 0..(secs / DT_S).round() as u64 {
        let r = step(s, params, &Actuation::IDLE, terrain, DT_S, SUBSTEPS);
        substeps += r.substeps_run as u64;
        dp = dp.max((s.pos_m - p0).norm());
        dq = dq.max(s.terrain_from_body.angle_to(&q0));
    }
    (dp, dq, substeps)
}

fn dropped(params: &LanderParams) -> LanderState {
    let q = UnitQuaternion::from_euler_angles(0.08, -0.05, 0.3);
    let z = 0.05 - common::lowest_point_z(params, &q);
    let mut s = LanderState::new(params, Point3::new(0.0, 0.0, z), q);
    s.vel_m_s = Vector3::new(0.004, -0.002, 0.0);
    s.omega_body_rad_s = Vector3::new(0.01, 0.02, -0.01);
    s
}

#[test]
fn dropped_lander_settles_and_does_not_creep_awake() {
    let params = LanderParams {
        sleep: hopswarm_dynamics::SleepParams { enabled: false, ..Default::default() },
        ..Default::default()
    };
    let terrain = flat(1e-3);
    let mut s = dropped(&params);
    let t = settle_idle(&mut s, &params, &terrain, 300.0);
    let (dp, dq, n) = drift(&mut s, &params, &terrain, 1000.0);
    eprintln!("awake: at rest after {t:.2} s; drift over 1000 s: {dp:.3e} m, {dq:.3e} rad ({n} substeps)");
    assert!(dp < 1e-6 && dq < 1e-6, "drift {dp} m {dq} rad");
    assert_eq!(n, 100_000 * SUBSTEPS as u64);
    assert!(is_at_rest(&s, &params));
}

#[test]
fn dropped_lander_falls_asleep_and_stays_put() {
    let params = LanderParams::default();
    let terrain = flat(1e-3);
    let mut s = dropped(&params);
    let t = settle_idle(&mut s, &params, &terrain, 300.0);
    assert!(s.sleep.asleep);
    let (dp, dq, n) = drift(&mut s, &params, &terrain, 1000.0);
    eprintln!("asleep: at rest after {t:.2} s; drift over 1000 s: {dp:.3e} m, {dq:.3e} rad ({n} substeps)");
    assert!(dp == 0.0 && dq < 1e-15 && n == 0);
    // The sleeping accelerometer reads the support force: +g along the (up) body axis.
    let r = step(&mut s, &params, &Actuation::IDLE, &terrain, DT_S, SUBSTEPS);
    assert!(r.asleep && r.at_rest);
    let up = s.terrain_from_body.inverse_transform_vector(&Vector3::z());
    assert!((r.specific_force_body_m_s2 - up * 1e-3).norm() < 1e-15);
    // Actuation wakes it.
    let mut a = Actuation::IDLE;
    a.wheel_torque_nm[2] = 1e-4;
    let r = step(&mut s, &params, &a, &terrain, DT_S, SUBSTEPS);
    assert!(!r.asleep && r.substeps_run == SUBSTEPS && !s.sleep.asleep);
}

#[test]
fn lander_on_a_20_deg_slope_does_not_creep() {
    let params = LanderParams {
        sleep: hopswarm_dynamics::SleepParams { enabled: false, ..Default::default() },
        ..Default::default()
    };
    let terrain = Slope::new(20f64.to_radians(), 1e-3);
    let mut s = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.4, &params).unwrap();
    let p_placed = s.pos_m;
    settle_idle(&mut s, &params, &terrain, 100.0);
    let (dp, dq, _) = drift(&mut s, &params, &terrain, 1000.0);
    eprintln!(
        "slope: moved {:.3e} m while settling; drift over 1000 s: {dp:.3e} m, {dq:.3e} rad",
        (s.pos_m - p_placed).norm()
    );
    assert!(dp < 1e-6 && dq < 1e-6, "drift {dp} m {dq} rad");
}

#[test]
fn lander_on_a_spinning_asteroid_does_not_creep() {
    let params = LanderParams {
        sleep: hopswarm_dynamics::SleepParams { enabled: false, ..Default::default() },
        ..Default::default()
    };
    let w = std::f64::consts::TAU / (4.07 * 3600.0);
    let terrain = SpinningBall { r: 250.0, gm: 2e-4 * 250.0 * 250.0, w: Vector3::new(0.0, 0.0, w) };
    let lat = 45f64.to_radians();
    let above = Point3::new(300.0 * lat.cos(), 0.0, 300.0 * lat.sin());
    let mut s = rest_on(&terrain, &above, 0.0, &params).unwrap();
    assert!(is_at_rest(&s, &params));
    let g_eff = terrain.effective_gravity(&s.pos_m);
    let n = s.pos_m.coords.normalize();
    let tilt = (-g_eff.dot(&n) / g_eff.norm()).acos().to_degrees();
    let (dp, dq, _) = drift(&mut s, &params, &terrain, 1000.0);
    eprintln!(
        "spinning asteroid, effective gravity {tilt:.2} deg off the normal: drift over 1000 s {dp:.3e} m, {dq:.3e} rad"
    );
    assert!(tilt > 3.0);
    assert!(dp < 1e-6 && dq < 1e-6, "drift {dp} m {dq} rad");
}

/// At the world's tick (0.1 s steps of 20 substeps: 5 ms, above the 1.9 ms the contact needs) the
/// step subdivides itself while in contact, and a resting lander still holds (drift < 1e-6 m over
/// 1000 s); in flight it keeps the 20 substeps.
#[test]
fn coarse_ticks_subdivide_in_contact_and_hold() {
    let params = LanderParams {
        sleep: hopswarm_dynamics::SleepParams { enabled: false, ..Default::default() },
        ..Default::default()
    };
    let terrain = flat(1e-3);
    let mut s = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
    let p0 = s.pos_m;
    let need = (0.1 / params.suggested_substep_s()).ceil() as u32;
    for _ in 0..10_000 {
        let r = step(&mut s, &params, &Actuation::IDLE, &terrain, 0.1, 20);
        assert_eq!(r.substeps_run, need);
    }
    let dp = (s.pos_m - p0).norm();
    eprintln!("0.1 s ticks: {need} substeps per tick in contact; drift over 1000 s {dp:.3e} m");
    assert!(dp < 1e-6);
    let mut high = LanderState::new(&params, Point3::new(0.0, 0.0, 5.0), UnitQuaternion::identity());
    assert_eq!(step(&mut high, &params, &Actuation::IDLE, &terrain, 0.1, 20).substeps_run, 20);
}
