//! The manoeuvre sequencer's transitions, tick by tick, with hand-fed sensor data.

use hopswarm_control::{
    plan_thruster_hop, plan_tumble, plan_wheel_hop, AttitudeController, BodyParams, Event, HopSite, PdGains, Phase,
    Plan, Sequencer, SequencerParams, ThrusterHopRequest, ThrusterParams, TickInput, WheelHopRequest, WheelParams,
};
use nalgebra::{UnitQuaternion, Vector3};

const DT: f64 = 0.1;

fn sequencer() -> Sequencer {
    Sequencer::new(SequencerParams::new(DT), AttitudeController::new(PdGains::default(), WheelParams::default(), DT))
}

fn still(q: UnitQuaternion<f64>, contacts: u8) -> TickInput {
    TickInput {
        terrain_from_body: q,
        body_rate_rad_s: Vector3::zeros(),
        wheel_speed_rad_s: Vector3::zeros(),
        contacts,
        velocity_m_s: Some(Vector3::zeros()),
    }
}

fn thruster_plan() -> Plan {
    let site = HopSite {
        gravity_m_s2: Vector3::new(0.0, 0.0, -1e-3),
        up: Vector3::z_axis(),
        position_m: Vector3::zeros(),
        escape_speed_m_s: 1.0,
    };
    let req = ThrusterHopRequest::new(Vector3::new(3.0, 0.0, 0.0), 1.0, 5e-5);
    Plan::Thruster(plan_thruster_hop(&site, &ThrusterParams::default(), &req, &UnitQuaternion::identity()).unwrap())
}

#[test]
fn a_thruster_hop_orients_burns_its_ticks_coasts_and_settles() {
    let mut s = sequencer();
    let plan = thruster_plan();
    let Plan::Thruster(hop) = plan else { unreachable!() };
    assert_eq!(s.step(&still(UnitQuaternion::identity(), 4)).phase, Phase::Idle);
    s.start(plan).unwrap();
    assert!(s.start(plan).is_err(), "busy while a manoeuvre runs");
    // 45 deg off: Orient, the PD turning towards the burn attitude, no thrust
    let out = s.step(&still(UnitQuaternion::identity(), 4));
    assert!(matches!(out.phase, Phase::Orient { .. }));
    assert!(!out.actuation.thruster_on && out.actuation.wheel_torque_n_m.norm() > 0.0);
    // at the burn attitude but still turning: no burn yet
    let mut spinning = still(hop.terrain_from_body, 4);
    spinning.body_rate_rad_s = Vector3::new(0.0, 0.05, 0.0);
    assert!(matches!(s.step(&spinning).phase, Phase::Orient { .. }));
    // at rest at the burn attitude: the burn starts on this tick
    let mut on = 0;
    let out = s.step(&still(hop.terrain_from_body, 4));
    assert_eq!(out.event, Some(Event::BurnStarted));
    on += out.actuation.thruster_on as u64;
    let mut events = vec![];
    while on < 100 {
        let out = s.step(&still(hop.terrain_from_body, 4));
        if !out.actuation.thruster_on {
            events.push(out.event);
            break;
        }
        on += 1;
    }
    assert_eq!(on, s.burn_ticks(hop.burn_s));
    assert_eq!(on, (hop.burn_s / DT).round() as u64);
    assert_eq!(events, vec![Some(Event::BurnEnded)]);
    assert!(matches!(s.phase(), Phase::Coast { .. }));
    // contact during the first 2 s of the coast is the launch, not a landing
    for _ in 0..15 {
        assert_eq!(s.step(&still(hop.terrain_from_body, 4)).event, None);
    }
    // in flight: rate damping
    let mut flying = still(hop.terrain_from_body, 0);
    flying.body_rate_rad_s = Vector3::new(0.1, 0.0, 0.0);
    for _ in 0..100 {
        let out = s.step(&flying);
        assert!(out.actuation.wheel_torque_n_m.x > 0.0, "body torque opposes the rate");
        assert!(!out.actuation.thruster_on);
    }
    // touchdown; on two spikes the lander is balanced, not resting: never quiet
    assert_eq!(s.step(&still(hop.terrain_from_body, 2)).event, Some(Event::Touchdown));
    for _ in 0..100 {
        assert_eq!(
            s.step(&still(hop.terrain_from_body, 2)).phase,
            Phase::Settling { quiet_ticks: 0, airborne_ticks: 0 }
        );
    }
    // three spikes and still: quiet; a slide restarts the count
    assert_eq!(s.step(&still(hop.terrain_from_body, 3)).phase, Phase::Settling { quiet_ticks: 1, airborne_ticks: 0 });
    let mut moving = still(hop.terrain_from_body, 4);
    moving.velocity_m_s = Some(Vector3::new(0.01, 0.0, 0.0));
    assert_eq!(s.step(&moving).phase, Phase::Settling { quiet_ticks: 0, airborne_ticks: 0 });
    let mut settled = None;
    let n = s.params().settle_ticks;
    assert_eq!(n, 50, "5 s at 10 Hz");
    for k in 1..=n {
        let out = s.step(&still(hop.terrain_from_body, 3));
        if k < n {
            assert_eq!(out.phase, Phase::Settling { quiet_ticks: k, airborne_ticks: 0 });
        } else {
            settled = out.event;
            assert_eq!(out.phase, Phase::Idle);
        }
    }
    assert_eq!(settled, Some(Event::Settled));
    assert!(s.plan().is_none());
}

#[test]
fn an_orient_that_never_converges_times_out_without_firing() {
    let mut s = sequencer();
    s.start(thruster_plan()).unwrap();
    let timeout_ticks = (s.params().orient_timeout_s / DT).ceil() as usize;
    let mut last = None;
    for _ in 0..timeout_ticks + 5 {
        let out = s.step(&still(UnitQuaternion::identity(), 4));
        assert!(!out.actuation.thruster_on);
        if out.event.is_some() {
            last = out.event;
        }
    }
    assert!(matches!(last, Some(Event::TimedOut { phase: Phase::Orient { .. } })));
    assert_eq!(s.phase(), Phase::Idle);
}

/// Integrates the commanded wheel: motor torque, or the brake (torque opposing the speed).
fn spin_wheel(speed: &mut Vector3<f64>, out: &hopswarm_control::Actuation, wheel: &WheelParams) {
    for i in 0..3 {
        if out.brake[i] {
            let dw = wheel.brake_torque_n_m / wheel.inertia_kg_m2 * DT;
            speed[i] = if speed[i].abs() <= dw { 0.0 } else { speed[i] - dw.copysign(speed[i]) };
        } else {
            speed[i] += out.wheel_torque_n_m[i] / wheel.inertia_kg_m2 * DT;
        }
    }
}

#[test]
fn a_wheel_hop_spins_up_to_the_planned_speed_brakes_coasts_and_settles() {
    let (body, wheel) = (BodyParams::default(), WheelParams::default());
    let req = WheelHopRequest::new(
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(0.0, 0.0, -1e-3),
        Vector3::z_axis(),
        UnitQuaternion::identity(),
    );
    let hop = plan_wheel_hop(&body, &wheel, &req).unwrap();
    let mut s = sequencer();
    s.start(Plan::WheelHop(hop)).unwrap();
    let mut input = still(UnitQuaternion::identity(), 4);
    let mut ticks = 0;
    let mut events = vec![];
    let mut max_torque = 0.0f64;
    while s.phase() != Phase::Idle || ticks == 0 {
        let out = s.step(&input);
        max_torque = max_torque.max(out.actuation.wheel_torque_n_m.amax());
        if let Some(e) = out.event {
            events.push(e);
        }
        spin_wheel(&mut input.wheel_speed_rad_s, &out.actuation, &wheel);
        // only the planned wheel moves; it never overshoots the planned speed
        for i in 0..3 {
            if i != hop.spin.wheel {
                assert_eq!(input.wheel_speed_rad_s[i], 0.0);
            }
        }
        assert!(input.wheel_speed_rad_s[hop.spin.wheel].abs() <= hop.spin.wheel_speed_rad_s.abs() * (1.0 + 1e-12));
        if matches!(out.phase, Phase::Brake { .. }) {
            assert!(out.actuation.brake[hop.spin.wheel] && out.actuation.wheel_torque_n_m == Vector3::zeros());
        }
        ticks += 1;
        assert!(ticks < 100_000, "stuck in {:?}", s.phase());
    }
    assert_eq!(events, vec![Event::SpunUp, Event::Braked, Event::Touchdown, Event::Settled]);
    assert!(max_torque <= hop.spin.spin_up_torque_n_m.abs() + 1e-18);
    // the spin-up took the planned time (to a tick)
    let spin_up_ticks = (hop.spin.spin_up_s / DT).ceil();
    assert!(ticks as f64 > spin_up_ticks);
}

#[test]
fn tumbles_repeat_until_the_count_is_done() {
    let (body, wheel) = (BodyParams::default(), WheelParams::default());
    let req = WheelHopRequest::new(
        Vector3::new(0.3, 0.0, 0.0),
        Vector3::new(0.0, 0.0, -1e-3),
        Vector3::z_axis(),
        UnitQuaternion::identity(),
    );
    let tumble = plan_tumble(&body, &wheel, &req, 2.0).unwrap();
    assert_eq!(tumble.tumbles, 2);
    let mut s = sequencer();
    s.start(Plan::Tumble(tumble)).unwrap();
    // A stand-in for the ground: while the wheel is driven the body rolls 1 deg per tick about +y
    // (the axis the body torque points along), then lands upright again.
    let mut rest = UnitQuaternion::identity();
    let mut tilt_deg = 0.0;
    let mut events = vec![];
    for _ in 0..100_000 {
        let q = rest * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), f64::to_radians(tilt_deg));
        let out = s.step(&still(q, if tilt_deg > 0.0 { 2 } else { 4 }));
        if let Some(e) = out.event {
            events.push(e);
        }
        let tau = out.actuation.wheel_torque_n_m;
        if matches!(out.phase, Phase::Tip { .. }) {
            // only the planned wheel, at the planned torque, pushing the body towards +x
            assert_eq!(tau, Vector3::new(0.0, tumble.tip_torque_n_m, 0.0));
            assert!(-tau.y > 0.0);
            tilt_deg += 1.0;
        } else if tilt_deg > 0.0 {
            rest = q * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), f64::to_radians(90.0 - tilt_deg));
            tilt_deg = 0.0;
        }
        if s.phase() == Phase::Idle {
            break;
        }
    }
    use Event::*;
    assert_eq!(events, vec![Tipped, Touchdown, TumbleDone { left: 1 }, Tipped, Touchdown, Settled]);
}

#[test]
fn abort_stops_a_burn_at_once() {
    let mut s = sequencer();
    let plan = thruster_plan();
    let Plan::Thruster(hop) = plan else { unreachable!() };
    s.start(plan).unwrap();
    assert!(s.step(&still(hop.terrain_from_body, 4)).actuation.thruster_on);
    s.abort();
    let out = s.step(&still(hop.terrain_from_body, 4));
    assert!(!out.actuation.thruster_on && out.phase == Phase::Idle);
}

#[test]
fn the_sequencer_is_deterministic() {
    let run = || {
        let mut s = sequencer();
        s.start(thruster_plan()).unwrap();
        let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        (0..50).map(|k| s.step(&still(q.powf(k as f64 / 50.0), (k % 3) as u8))).collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

#[test]
fn a_bounce_goes_back_to_coast_and_chatter_does_not() {
    let mut s = sequencer();
    let plan = thruster_plan();
    let Plan::Thruster(hop) = plan else { unreachable!() };
    s.start(plan).unwrap();
    let q = hop.terrain_from_body;
    while !matches!(s.step(&still(q, 0)).phase, Phase::Coast { .. }) {}
    while s.step(&still(q, 0)).event.is_none() || s.phase() == Phase::Idle {
        // coast until the first contact after min_coast_s
        if s.step(&still(q, 2)).event == Some(Event::Touchdown) {
            break;
        }
    }
    assert!(matches!(s.phase(), Phase::Settling { .. }));
    // a one-tick gap (chatter) stays in Settling
    assert_eq!(s.step(&still(q, 0)).phase, Phase::Settling { quiet_ticks: 0, airborne_ticks: 1 });
    assert_eq!(s.step(&still(q, 4)).phase, Phase::Settling { quiet_ticks: 1, airborne_ticks: 0 });
    // 2 s without contact: a bounce, rate damping again, and the next contact is a touchdown
    for _ in 0..20 {
        s.step(&still(q, 0));
    }
    assert!(matches!(s.phase(), Phase::Coast { .. }));
    assert_eq!(s.step(&still(q, 3)).event, Some(Event::Touchdown));
}

#[test]
fn idle_on_the_ground_unloads_the_wheels_gently_and_not_in_flight() {
    let mut s = sequencer();
    let wheel = WheelParams::default();
    let mut input = still(UnitQuaternion::identity(), 4);
    input.wheel_speed_rad_s = Vector3::new(100.0, -50.0, 0.2);
    let out = s.step(&input);
    let tau = out.actuation.wheel_torque_n_m;
    assert!((tau.norm() - 5e-6).abs() < 1e-18, "{tau}");
    assert!((tau.normalize() + input.wheel_speed_rad_s.normalize()).norm() < 1e-12, "against the speeds");
    // below the eq (3) tipping torque at g = 1e-4 with the model's pivot (0.1523 m)
    assert!(tau.norm() < 1.0 * 1e-4 * 0.1523 * std::f64::consts::FRAC_PI_4.sin());
    // a slow wheel is stopped exactly, not reversed
    input.wheel_speed_rad_s = Vector3::new(1e-4, 0.0, 0.0);
    let out = s.step(&input);
    let after = input.wheel_speed_rad_s.x + out.actuation.wheel_torque_n_m.x / wheel.inertia_kg_m2 * DT;
    assert!(after.abs() < 1e-15);
    // in flight the wheels are left alone
    input.contacts = 0;
    assert_eq!(s.step(&input).actuation.wheel_torque_n_m, Vector3::zeros());
}
