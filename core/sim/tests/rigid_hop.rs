//! The rigid-body model end to end in the in-process twin: the paper's scripted thruster hop on
//! the flat plate (`scenarios/hop.toml`: 3.8 m with the thrust axis 23.5 deg from vertical at
//! g = 1e-3 m/s^2). The world integrates the lander; the onboard software turns it on its spikes,
//! burns and lets it coast and settle, all through the lockstep protocol.

use hopswarm_scenario::Scenario;
use hopswarm_sim::Sim;

fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_toml(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

#[test]
fn the_papers_hop_through_the_lockstep() {
    let s = scenario("hop.toml");
    let mut sim = Sim::new(&s, "hop.toml").unwrap();
    let start = sim.world().rigid().unwrap().states[0].pos_m;
    let (mut launch, mut touchdown, mut apex) = (None, None, f64::MIN);
    let mut last = None;
    while !sim.is_done() {
        let out = sim.step().expect("the twin steps");
        assert!(out.unresponsive.is_empty());
        let r = sim.world().rigid().unwrap();
        let (st, log) = (&r.states[0], &r.logs[0]);
        assert!(st.pos_m.coords.iter().all(|x| x.is_finite()));
        if launch.is_none() && log.airborne && log.actuation.thrust_s > 0.0 {
            launch = Some(st.pos_m);
        }
        if launch.is_some() {
            apex = apex.max(st.pos_m.z);
            if touchdown.is_none() && log.report.touched_during_step {
                touchdown = Some(st.pos_m);
            }
        }
        last = Some(out.metrics);
    }
    let r = sim.world().rigid().unwrap();
    let (launch, touchdown) = (launch.expect("the lander launched"), touchdown.expect("and landed"));
    assert_eq!(last.unwrap().hops, 1);
    // Paper Sec. 5.1: a 3.8 m hop burns 20 mg (23.5 deg from vertical, derived from that burn).
    // The lander turns to the burn attitude on its spikes, which pivots it about the two that
    // stay down and throws it off them at about 2 mm/s; the burn trimmed at ignition cancels
    // that on the range (measured: 3.807 m, 19.1 mg; the paper's burn, untrimmed, lands 4.13 m
    // away). First touchdown (centre of mass, from where the lander stood) 3.8 m +- 2 %,
    // propellant 20 mg +- 10 % (the tolerances). The apex, 2.16 m for the untrimmed burn
    // (derived from it), is lower for the shorter trimmed one (measured 2.04 m): +-10 %.
    let used = r.logs[0].propellant_used_kg;
    assert!((used - 20e-6).abs() < 0.1 * 20e-6, "propellant used {used} kg");
    let hop = (touchdown.x - start.x).hypot(touchdown.y - start.y);
    assert!((hop - 3.8).abs() < 0.02 * 3.8, "hop {hop} m");
    let rise = apex - start.z;
    assert!((rise - 2.16).abs() < 0.10 * 2.16, "apex {rise} m above the start");
    assert!(launch.z > start.z);
    // It comes to rest after a few bounces, and stays on the plate.
    let end = r.states[0].pos_m;
    let touching = r.logs[0].report.spikes.iter().filter(|s| s.touching).count();
    let speed = r.states[0].vel_m_s.norm();
    assert!(touching >= 3 && speed < 1e-3, "standing still at the end: {touching} spikes down, {speed} m/s");
    assert!((end.x - start.x).hypot(end.y - start.y) < 6.0 && end.z < 0.2, "end {end:?}");
}

#[test]
fn the_twin_is_deterministic_bit_for_bit() {
    let s = scenario("hop.toml");
    let run = || {
        let mut sim = Sim::new(&s, "hop.toml").unwrap();
        let mut trace = Vec::new();
        while !sim.is_done() {
            sim.step().expect("the twin steps");
            let st = &sim.world().rigid().unwrap().states[0];
            trace.push((st.pos_m.coords.map(f64::to_bits), st.terrain_from_body.coords.map(f64::to_bits)));
        }
        trace
    };
    assert!(run() == run());
}

#[test]
fn a_scripted_reaction_wheel_hop_lands_near_its_target_without_propellant() {
    // The same plate and lander, flown with the wheels: spin one up, brake it (eqs 5-7, with the
    // model's pivot l = 0.152 m). 1 m along map x; the hop goes along the body axis nearest the
    // request (the lander stands with a random heading), so only its length is compared.
    let mut s = scenario("hop.toml");
    s.control.mobility = hopswarm_scenario::Mobility::Wheels;
    s.control.script[0].displacement_m = [1.0, 0.0];
    let mut sim = Sim::new(&s, "hop.toml").unwrap();
    let start = sim.world().rigid().unwrap().states[0].pos_m;
    let mut touchdown = None;
    // touchdown: the first contact after at least 1 s in the air (a spike lifting for a tick
    // while the lander pivots is not a hop)
    let mut air_ticks = 0;
    while !sim.is_done() {
        sim.step().expect("the twin steps");
        let r = sim.world().rigid().unwrap();
        let log = &r.logs[0];
        if touchdown.is_none() && air_ticks >= 10 && log.report.touched_during_step {
            touchdown = Some(r.states[0].pos_m);
        }
        air_ticks = if log.airborne && !log.report.touched_during_step { air_ticks + 1 } else { 0 };
    }
    let r = sim.world().rigid().unwrap();
    assert_eq!(r.logs[0].hops, 1);
    assert_eq!(r.logs[0].propellant_used_kg, 0.0);
    assert!(r.logs[0].wheel_energy_j > 0.0);
    let t = touchdown.expect("the wheel hop left the ground and came down");
    let hop = (t.x - start.x).hypot(t.y - start.y);
    // eq (7) with the model's pivot plans the wheel speed for 1 m; the first touchdown lands
    // within 5 % (the tolerance for brakes >= 30 mN m with mu >= 1; measured 1.004 m)
    assert!((hop - 1.0).abs() < 0.05, "wheel hop {hop} m");
}
