//! Manoeuvres flown end to end: the planner's plan, the sequencer at 20 Hz and the rigid-body
//! dynamics (`hopswarm-dynamics`, full spike contact) on the paper's `flat` plate at g = 1e-3 m/s^2.
//! The lander starts at rest on its four bottom spikes (`rest_on`). Thruster hop: it turns on its
//! spikes to the burn attitude, burns, coasts with rate damping, lands and settles. Wheel hop: it
//! spins a wheel up, brakes it, flies, lands and settles. The sensors are ideal: the dynamics'
//! attitude, gyro, wheel speeds, contacts and velocity.

use hopswarm_control::{
    plan_thruster_hop, plan_tumble, plan_wheel_hop, AttitudeController, BodyParams, Event, HopSite, PdGains, Phase,
    Plan, Sequencer, SequencerParams, ThrusterHopRequest, ThrusterParams, TickInput, WheelHopRequest, WheelParams,
};
use hopswarm_dynamics::{rest_on, spikes_touching, step, Actuation, LanderParams, LanderState, StepReport};
use hopswarm_terrain::{FlatTerrain, Terrain};
use nalgebra::{Point3, Vector3};

const DT_S: f64 = 0.05;
const SUBSTEPS: u32 = 50;

fn control_wheel(params: &LanderParams) -> WheelParams {
    WheelParams {
        inertia_kg_m2: params.wheel_inertia_kg_m2(),
        max_torque_n_m: params.wheel.max_torque_n_m,
        max_speed_rad_s: params.wheel.max_speed_rad_s,
        brake_torque_n_m: params.wheel.brake_torque_n_m,
    }
}

fn input(state: &LanderState, report: &StepReport) -> TickInput {
    TickInput {
        terrain_from_body: state.terrain_from_body,
        body_rate_rad_s: report.gyro_body_rad_s,
        wheel_speed_rad_s: Vector3::from(state.wheel_speed_rad_s),
        // any contact in any substep of the last step counts (spikes chatter on a slide)
        contacts: if report.touched_during_step { spikes_touching(report).max(1) as u8 } else { 0 },
        velocity_m_s: Some(state.vel_m_s),
    }
}

struct Flown {
    events: Vec<(f64, Event)>,
    /// Centre of mass at the first touchdown.
    touchdown_m: Option<Point3<f64>>,
    start_m: Point3<f64>,
    /// Centre of mass when the manoeuvre settled.
    end_m: Point3<f64>,
    /// Attitude when the manoeuvre settled.
    attitude_end: nalgebra::UnitQuaternion<f64>,
    /// Largest distance from `end_m` while Idle afterwards (wheels unloading).
    max_idle_drift_m: f64,
    wheel_speed_end_rad_s: Vector3<f64>,
    max_speed_m_s: f64,
    propellant_used_kg: f64,
}

/// Flies `plan` until the sequencer is Idle (or `limit_s`), then keeps ticking the Idle sequencer
/// for `idle_s` (it unloads the wheels on the ground at 5e-5 N m, half the eq (3) tipping torque at
/// g = 1e-3 with the model's pivot).
fn fly(
    params: &LanderParams,
    terrain: &dyn Terrain,
    mut state: LanderState,
    plan: Plan,
    limit_s: f64,
    idle_s: f64,
) -> Flown {
    let ctl = AttitudeController::new(PdGains::default(), control_wheel(params), DT_S);
    let seq_params = SequencerParams { unload_torque_n_m: 5e-5, ..SequencerParams::new(DT_S) };
    let mut seq = Sequencer::new(seq_params, ctl);
    seq.start(plan).unwrap();
    let start_m = state.pos_m;
    let propellant0 = state.propellant_kg;
    let mut report = step(&mut state, params, &Actuation::IDLE, terrain, DT_S, SUBSTEPS);
    let mut events = vec![];
    let mut touchdown_m = None;
    let (mut settled_m, mut idle_t, mut max_idle_drift_m) = (None, 0.0, 0.0f64);
    let mut attitude_end = None;
    let mut max_speed = 0.0f64;
    let mut t = 0.0;
    while t < limit_s + idle_s {
        let out = seq.step(&input(&state, &report));
        if let Some(e) = out.event {
            events.push((t, e));
            if e == Event::Touchdown && touchdown_m.is_none() {
                touchdown_m = Some(state.pos_m);
            }
        }
        if out.phase == Phase::Idle {
            let settled_m = *settled_m.get_or_insert(state.pos_m);
            attitude_end.get_or_insert(state.terrain_from_body);
            idle_t += DT_S;
            max_idle_drift_m = max_idle_drift_m.max((state.pos_m - settled_m).norm());
            if idle_t > idle_s {
                break;
            }
        }
        let a = out.actuation;
        let act = Actuation {
            wheel_torque_nm: a.wheel_torque_n_m.into(),
            brake: a.brake,
            thruster_on: a.thruster_on,
            ..Actuation::IDLE
        };
        report = step(&mut state, params, &act, terrain, DT_S, SUBSTEPS);
        max_speed = max_speed.max(state.vel_m_s.norm());
        t += DT_S;
    }
    Flown {
        events,
        touchdown_m,
        start_m,
        end_m: settled_m.unwrap_or(state.pos_m),
        attitude_end: attitude_end.unwrap_or(state.terrain_from_body),
        max_idle_drift_m,
        wheel_speed_end_rad_s: Vector3::from(state.wheel_speed_rad_s),
        max_speed_m_s: max_speed,
        propellant_used_kg: propellant0 - state.propellant_kg,
    }
}

#[test]
fn a_planned_thruster_hop_lands_near_its_target() {
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(1e-3);
    let state = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.3, &params).unwrap();
    let site = HopSite {
        gravity_m_s2: terrain.effective_gravity(&state.pos_m),
        up: Vector3::z_axis(),
        position_m: state.pos_m.coords,
        escape_speed_m_s: 0.5,
    };
    let want = Vector3::new(2.0, -2.0, 0.0);
    let req = ThrusterHopRequest::new(want, state.mass_kg(&params), state.propellant_kg);
    let plan = plan_thruster_hop(&site, &ThrusterParams::default(), &req, &state.terrain_from_body).unwrap();
    let flown = fly(&params, &terrain, state, Plan::Thruster(plan), 900.0, 400.0);
    let kinds: Vec<_> = flown.events.iter().map(|(_, e)| *e).collect();
    eprintln!("events {:?}", flown.events);
    assert_eq!(kinds[..3], [Event::BurnStarted, Event::BurnEnded, Event::Touchdown]);
    assert_eq!(kinds.last(), Some(&Event::Settled));
    let down = flown.touchdown_m.unwrap() - flown.start_m;
    let miss = (Vector3::new(down.x, down.y, 0.0) - want).norm();
    let rest = flown.end_m - flown.start_m;
    eprintln!(
        "hop: touched down {:.3?} (wanted {:.3?}), miss {:.3} m, came to rest at {:.3?} after {} touchdowns; \
         max speed {:.4} m/s (plan {:.4}), propellant {:.2} mg (plan {:.2} mg)",
        down.as_slice(),
        want.as_slice(),
        miss,
        rest.as_slice(),
        kinds.iter().filter(|e| **e == Event::Touchdown).count(),
        flown.max_speed_m_s,
        plan.delta_v_m_s,
        flown.propellant_used_kg * 1e6,
        plan.propellant_kg * 1e6
    );
    // The turn on the spikes moves the centre of mass about 0.14 m along the hop before the burn
    // (the plan is made from the resting position): 10 % of the hop.
    assert!(miss < 0.1 * want.norm(), "missed by {miss} m");
    // one 50 ms tick of thrust is 2.2 mg; the speed stays near the planned delta-v
    assert!((flown.propellant_used_kg - plan.propellant_kg).abs() <= 0.5 * 2.3e-6, "{}", flown.propellant_used_kg);
    assert!(flown.max_speed_m_s < 1.1 * plan.delta_v_m_s);
    // the turn on the spikes and the in-flight damping left momentum in the wheels; Idle on the
    // ground unloads it without moving the lander
    eprintln!(
        "unloading: wheels {:.3?} rad/s after 400 s idle, drift {:.2e} m",
        flown.wheel_speed_end_rad_s.as_slice(),
        flown.max_idle_drift_m
    );
    assert!(flown.wheel_speed_end_rad_s.amax() < 1e-6, "{}", flown.wheel_speed_end_rad_s);
    assert!(flown.max_idle_drift_m < 1e-2, "{} m", flown.max_idle_drift_m);
}

#[test]
fn a_planned_wheel_hop_goes_the_planned_way_and_distance() {
    // The planner told the model's geometry: pivot l = 0.1523 m (`pivot_distance_m`), not the
    // paper's 0.1 m. Brake 30 mN m, mu = 1 (dynamics defaults). Eq (7) is a level-ground range from
    // the lift-off height; the lander touches down a little before its centre of mass is back at
    // that height (it turns in flight). Tolerance 5 % on the first touchdown (measured 1.0 %).
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(1e-3);
    let state = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
    let body = BodyParams {
        mass_kg: state.mass_kg(&params),
        inertia_kg_m2: params.body_inertia_kg_m2,
        pivot_m: params.pivot_distance_m(),
        alpha_rad: std::f64::consts::FRAC_PI_4,
    };
    let want = Vector3::new(0.0, -1.0, 0.0);
    let req =
        WheelHopRequest::new(want, terrain.effective_gravity(&state.pos_m), Vector3::z_axis(), state.terrain_from_body);
    let plan = plan_wheel_hop(&body, &control_wheel(&params), &req).unwrap();
    assert!(!plan.limited);
    let flown = fly(&params, &terrain, state, Plan::WheelHop(plan), 2000.0, 0.0);
    let kinds: Vec<_> = flown.events.iter().map(|(_, e)| *e).collect();
    eprintln!("events {:?}", flown.events);
    assert_eq!(kinds[..3], [Event::SpunUp, Event::Braked, Event::Touchdown]);
    assert_eq!(kinds.last(), Some(&Event::Settled));
    let down = flown.touchdown_m.unwrap() - flown.start_m;
    let along = down.dot(&want.normalize());
    let across = (down - want.normalize() * along).xy().norm();
    eprintln!(
        "wheel hop: touched down {:.3?}: {along:.3} m along, {across:.3} m across (planned {:.3} m, wheel {:.1} rpm)",
        down.as_slice(),
        plan.predicted_distance_m,
        hopswarm_units::rpm_of_rad_s(plan.spin.wheel_speed_rad_s)
    );
    assert!((along / plan.predicted_distance_m - 1.0).abs() < 0.05, "{along} m");
    assert!(across < 0.05 * along, "{across} m off the line");
}

#[test]
fn planned_tumbles_roll_the_lander_over_face_by_face() {
    // Two tumbles towards +x by a steady wheel torque of twice eq (3) (model pivot l = 0.1523 m):
    // each rolls the cube a quarter turn about a bottom edge, so it rests on a new face, one step
    // (2 l sin 45 deg = 0.215 m) further along +x, with no sideways motion.
    let params = LanderParams::default();
    let terrain = FlatTerrain::new(1e-3);
    let state = rest_on(&terrain, &Point3::new(0.0, 0.0, 1.0), 0.0, &params).unwrap();
    let body = BodyParams {
        mass_kg: state.mass_kg(&params),
        inertia_kg_m2: params.body_inertia_kg_m2,
        pivot_m: params.pivot_distance_m(),
        alpha_rad: std::f64::consts::FRAC_PI_4,
    };
    let req = WheelHopRequest::new(
        Vector3::new(0.4, 0.0, 0.0),
        terrain.effective_gravity(&state.pos_m),
        Vector3::z_axis(),
        state.terrain_from_body,
    );
    let plan = plan_tumble(&body, &control_wheel(&params), &req, 2.0).unwrap();
    let flown = fly(&params, &terrain, state, Plan::Tumble(plan), 3000.0, 0.0);
    eprintln!("tumbles {} of {:.3} m: events {:?}", plan.tumbles, plan.step_m, flown.events);
    let moved = flown.end_m - flown.start_m;
    eprintln!("tumble: moved {:.3?}", moved.as_slice());
    assert_eq!(flown.events.last().map(|e| e.1), Some(Event::Settled));
    let tipped = flown.events.iter().filter(|e| e.1 == Event::Tipped).count();
    assert_eq!(tipped, 2);
    // one face per tumble (measured 0.440 m for 2 x 0.215 m): 10 %
    let planned = plan.tumbles as f64 * plan.step_m;
    assert!((moved.x / planned - 1.0).abs() < 0.1, "{moved} vs {planned} m");
    assert!(moved.y.abs() < 1e-3, "{moved}");
    // two quarter turns about +y: body +z now points down
    let z_body = flown.attitude_end * Vector3::z();
    assert!((z_body + Vector3::z()).norm() < 0.05, "{z_body}");
}
