//! Issue 3 acceptance, with the real binaries: `scenarios/castalia.toml` runs 40 rigid-body
//! landers as separate processes on Castalia's polyhedron; no lander can escape or leaves the
//! surface for good; the IMU and status topics are recorded; and the distributed run equals the
//! in-process twin bit for bit at every step.

use hopswarm_msgs::lander_msgs::LanderStatus;
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_scenario::Scenario;
use hopswarm_sim::Sim;
use hopswarm_tests::{cache_dir, domain_for, launch, messages, root, topic_counts};

/// Long enough for every lander to turn on its spikes, burn, fly and land at least once
/// (the first hops start about 40 s in and last about 100 s on Castalia).
const STEPS: u64 = 2000;

#[test]
fn forty_rigid_body_landers_on_castalia_match_the_twin_and_stay_bound() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let steps = STEPS.to_string();
    let out = launch(&root().join("scenarios/castalia.toml"), domain_for("castalia"), &dir, &["--steps", &steps]);
    assert!(out.status.success(), "swarm.sh failed ({}):\n{}", out.status, String::from_utf8_lossy(&out.stderr));
    let rec = dir.join("run.mcap");

    // The twin of the resolved scenario, on the same terrain and cached fast field.
    std::env::set_var("HOPSWARM_CACHE_DIR", cache_dir());
    let resolved = dir.join("scenario.toml");
    let s = Scenario::from_toml(&std::fs::read_to_string(&resolved).unwrap(), "scenario.toml").unwrap();
    assert_eq!(s.landers, 40);
    let mut sim = Sim::with_world(hopswarm_terrain_io::load_world(&s, &resolved).unwrap());
    let tf = messages(&rec, "/tf");
    assert_eq!(tf.len() as u64, s.steps, "one /tf per step");
    let (mut max_height, mut max_energy, mut launched) = (f64::MIN, f64::MIN, 0u32);
    let d = s.planner.degree;
    for (k, (_, payload)) in tf.iter().enumerate() {
        let m = sim.step().expect("the twin steps").metrics;
        // the planner's link guard keeps every lander's links through the hops
        assert!(
            m.min_degree >= d && m.components == 1,
            "step {k}: min degree {} (D = {d}), {} components",
            m.min_degree,
            m.components
        );
        let r = sim.world().rigid().expect("rigid-body world");
        let msg: TFMessage = hopswarm_msgs::decode(payload).unwrap();
        for (i, t) in msg.transforms.iter().enumerate() {
            let p = r.body_state(i).position_m;
            let got = [t.transform.translation.x, t.transform.translation.y, t.transform.translation.z];
            assert!(
                (0..3).all(|c| got[c].to_bits() == p[c].to_bits()),
                "step {k}, lander {i}: distributed {got:?} != in-process {p:?}"
            );
            // Bound: the specific orbital energy relative to the spinning body is negative
            // (inertial speed^2 / 2 < U), so no lander can leave for good.
            let terrain = r.setup.terrain.as_ref();
            let st = &r.states[i];
            let v_inertial = st.vel_m_s + terrain.spin().cross(&st.pos_m.coords);
            let u = terrain.gravity(&st.pos_m).potential;
            let e = 0.5 * v_inertial.norm_squared() - u;
            max_energy = max_energy.max(e / u);
            let h = terrain.probe(&st.pos_m, 1e3).map_or(f64::INFINITY, |p| p.distance_m);
            max_height = max_height.max(h);
        }
    }
    let r = sim.world().rigid().unwrap();
    for log in &r.logs {
        launched += log.hops;
    }
    assert!(max_energy < -0.5, "every lander stays deeply bound: max E/U = {max_energy}");
    assert!(max_height < 20.0, "no lander rose more than 20 m above the surface (max {max_height} m)");
    assert!(launched >= 40, "the landers hopped ({launched} hops)");
    // at the end, every lander is on the ground or in a hop that comes back down
    for (i, st) in r.states.iter().enumerate() {
        let h = r.setup.terrain.probe(&st.pos_m, 1e3).map_or(f64::INFINITY, |p| p.distance_m);
        assert!(h < 20.0, "lander {i} ends {h} m above the surface");
    }

    // The rigid-body topics are recorded and decode.
    let counts = topic_counts(&rec);
    let every = s.telemetry.odom_every;
    for topic in ["/lander_000/imu", "/lander_039/status", "/lander_017/odom"] {
        assert_eq!(counts.get(topic).copied(), Some(s.steps.div_ceil(every)), "{topic}");
    }
    let imu: Imu = hopswarm_msgs::decode(&messages(&rec, "/lander_000/imu")[0].1).unwrap();
    assert_eq!(imu.header.frame_id, "lander_000/base_link");
    let q = imu.orientation;
    assert!(((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt() - 1.0).abs() < 1e-12);
    let last = messages(&rec, "/lander_039/status");
    let st: LanderStatus = hopswarm_msgs::decode(&last.last().unwrap().1).unwrap();
    assert_eq!(st.lander_id, 39);
    assert!(st.propellant_kg < 0.05 && st.propellant_used_kg > 0.0, "lander 39 burnt propellant: {st:?}");
}

/// The five Castalia sites of the hop-aiming test (issue 20, item 2): directions from the centre
/// of mass (the mesh frame), named for where the site frame's ray meets the surface.
const AIM_SITES: [(&str, [f64; 3]); 5] = [
    ("+x end", [1.0, 0.0, 0.0]),
    ("-x end", [-1.0, 0.0, 0.0]),
    ("+x lobe, side", [0.35, 1.0, 0.0]),
    ("-x lobe, side", [-0.35, 1.0, 0.0]),
    ("neck", [0.0, 0.0, 1.0]),
];
/// Hop lengths, m.
const AIM_LENGTHS_M: [f64; 3] = [1.0, 4.0, 16.0];

/// One scripted hop of the aiming test, as flown.
struct AimedFlight {
    /// Where the onboard planner predicts it lands, and where the world lands it (first
    /// touchdown: a step with a contact after a second without; centre of mass at the end of
    /// that step), map frame.
    predicted: nalgebra::Vector3<f64>,
    landed: nalgebra::Vector3<f64>,
    /// The requested target (the start plus the request), map frame.
    target: nalgebra::Vector3<f64>,
    /// The site's effective gravity, m/s^2.
    g: f64,
    /// The largest error of the onboard model's blended expansions against its exact polyhedron
    /// on and 1 m either side of the hop's arc, relative to `|g_eff|`: at points more than 1 m
    /// above the ground, and at points 5 cm to 1 m above it.
    model_error: [f64; 2],
}

/// The hop of `length_m` east at the site along `direction`, aimed with `aim`.
fn aimed_hop(
    source: &hopswarm_terrain_io::TerrainSource,
    base: &Scenario,
    direction: [f64; 3],
    length_m: f64,
    aim: hopswarm_scenario::HopAim,
) -> AimedFlight {
    use nalgebra::Vector3;
    let mut s = base.clone();
    s.terrain.site_direction = direction;
    s.control.hop_aim = aim;
    s.control.script = vec![hopswarm_scenario::ScriptedHop {
        lander: 0,
        step: 10,
        displacement_m: [length_m, 0.0],
        elevation_deg: 45.0,
    }];
    let mut sim = Sim::with_world(source.world(&s, "castalia.toml").unwrap());
    let start = Vector3::from(sim.world().rigid().unwrap().body_state(0).position_m);
    let g = Vector3::from(sim.world().rigid().unwrap().body_state(0).gravity_m_s2).norm();
    let target = start + Vector3::new(length_m, 0.0, 0.0);
    // the onboard model along the arc of the hop (apex a quarter of its length) and 1 m off it
    // (the uniform-field planner has none)
    let mut model_error = [0.0f64; 2];
    let model = hopswarm_sim::onboard_body(sim.world());
    for k in (0..=32).filter(|_| model.is_some()) {
        let model = model.as_ref().expect("filtered");
        let field = model.local_field(&start, &target, &nalgebra::UnitQuaternion::identity());
        let f = k as f64 / 32.0;
        for off in [Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, -1.0, 0.0)] {
            let p = start + (target - start) * f + Vector3::z() * (length_m * f * (1.0 - f)) + off;
            if model.height_m(&p) < 0.05 {
                continue; // in or on the ground: no hop flies there
            }
            let exact = model.effective_gravity(&p);
            let blended = hopswarm_control::FlightField::effective_gravity(&field, &p);
            let e = (blended - exact).norm() / exact.norm();
            let k = usize::from(model.height_m(&p) < 1.0);
            model_error[k] = model_error[k].max(e);
        }
    }
    let (mut predicted, mut air) = (None, 0);
    while !sim.is_done() {
        sim.step().expect("the twin steps");
        if predicted.is_none() {
            if let hopswarm_onboard::Onboard::Rigid(l) = sim.onboard(0) {
                predicted = l.thruster_plan().map(|p| p.landing_point_m);
            }
        }
        let b = sim.world().rigid().unwrap().body_state(0);
        let touched = sim.world().rigid().unwrap().logs[0].report.touched_during_step;
        if touched && air >= 10 {
            let predicted = predicted.expect("a thruster hop was planned");
            return AimedFlight { predicted, landed: Vector3::from(b.position_m), target, g, model_error };
        }
        air = if touched { 0 } else { air + 1 };
    }
    panic!("the {length_m} m hop at {direction:?} did not come down in {} steps", s.steps);
}

/// Issue 20, item 2: at five Castalia sites (both ends of the long axis, both lobes, the neck),
/// hops of 1, 4 and 16 m aimed through the onboard model in the rotating frame land within
/// max(2 % of the hop, 5 cm) of where the planner predicts, in the world on the fast field (the
/// issue's tolerance); the uniform-field planner is measured in the same test and misses by far
/// more on the long hops. Prints the table of docs/model.md Sec. 2.5.
#[test]
fn hops_aimed_in_the_rotating_frame_land_where_the_planner_predicts() {
    use hopswarm_scenario::HopAim;
    std::env::set_var("HOPSWARM_CACHE_DIR", cache_dir());
    let path = root().join("scenarios/castalia.toml");
    let mut base = Scenario::from_toml(&std::fs::read_to_string(&path).unwrap(), "castalia.toml").unwrap();
    base.landers = 1;
    base.steps = 12_000;
    base.obstacles.count = 0;
    base.deploy.min_m = [0.0, 0.0];
    base.deploy.max_m = [0.0, 0.0];
    base.area.min_m = [-30.0, -30.0];
    base.area.max_m = [30.0, 30.0];
    let source = hopswarm_terrain_io::TerrainSource::load(&base, &path).unwrap();
    let mut table = String::from(
        "| site | g_eff (m/s^2) | hop (m) | rotating frame: landed - predicted (m) | landed - target, map x y (m) | uniform field: landed - predicted (m) | landed - target, map x y (m) | tolerance (m) | onboard model error, > 1 m / < 1 m above ground |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut failures = Vec::new();
    let mut worst_model = [0.0f64; 2];
    for (name, direction) in AIM_SITES {
        for length in AIM_LENGTHS_M {
            let a = aimed_hop(&source, &base, direction, length, HopAim::Rotating);
            let u = aimed_hop(&source, &base, direction, length, HopAim::Uniform);
            let miss = (a.landed - a.predicted).norm();
            let u_miss = (u.landed - u.predicted).norm();
            let off = |f: &AimedFlight| (f.landed - f.target).xy().norm();
            let tolerance = (0.02 * length).max(0.05);
            table += &format!(
                "| {name} | {:.3e} | {length} | {miss:.3} | {:.3} | {u_miss:.3} | {:.3} | {tolerance:.2} | {:.1e} / {:.1e} |\n",
                a.g,
                off(&a),
                off(&u),
                a.model_error[0],
                a.model_error[1]
            );
            if miss > tolerance {
                failures.push(format!("{name}, {length} m: miss {miss:.3} m > {tolerance} m"));
            }
            worst_model = [worst_model[0].max(a.model_error[0]), worst_model[1].max(a.model_error[1])];
        }
    }
    println!("{table}");
    assert!(failures.is_empty(), "{failures:?}\n{table}");
    // the onboard model's stated accuracy (crate docs of hopswarm-onboard, docs/model.md)
    assert!(
        worst_model[0] < 5e-3 && worst_model[1] < 5e-3,
        "onboard model error {:.2e} / {:.2e} of |g_eff| (> 1 m, < 1 m above the ground)\n{table}",
        worst_model[0],
        worst_model[1]
    );
}
