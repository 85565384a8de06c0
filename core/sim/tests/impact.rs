//! The impact in the in-process twin: seismic lofting against distance (the SCI fit and a
//! published efficiency), landers in the crater, the ejecta's mass, determinism and bad input.
//!
//! Flat ground with Ryugu's gravity 1.3e-4 m/s^2 (Watanabe et al. 2019) so the distances are
//! exact; the landers hold still (the mission is issued only at the last step) and rest on the
//! plate (at rest for more than the dynamics' 1 s rest time) when the impactor strikes at t = 3 s.

use hopswarm_scenario::FaultKind;
use hopswarm_scenario::Scenario;
use hopswarm_sim::Sim;
use hopswarm_world::{LossCause, Standing};

/// SCI on a plate, `n` landers in the annulus `r0..r1` m around the site, with `extra` keys
/// appended to the `[impact]` table.
fn scenario(n: u16, r0: f64, r1: f64, extra: &str) -> Scenario {
    let text = format!(
        "name = \"imp\"\nseed = 3\nsteps = 60\nlanders = {n}\n\
         [dynamics]\nmodel = \"rigid_body\"\ndt_s = 0.1\nsubsteps = 20\n\
         [terrain]\nkind = \"flat\"\ngravity_m_s2 = 1.3e-4\n\
         [area]\nmin_m = [-150.0, -150.0]\nmax_m = [150.0, 150.0]\n[obstacles]\ncount = 0\n\
         [deploy]\nshape = \"annulus\"\nradius_min_m = {r0}\nradius_max_m = {r1}\nmin_separation_m = 0.5\n\
         [mission]\nissue_step = 59\nsafe_radius_m = 0.0\n\
         [impact]\ntime_s = 3.0\ntracers = 200\n{extra}\n"
    );
    Scenario::from_toml(&text, "imp.toml").unwrap()
}

fn run(s: &Scenario) -> Sim {
    let mut sim = Sim::new(s, "imp.toml").unwrap();
    sim.run_fast().expect("the twin steps");
    sim
}

fn lofted(sim: &Sim) -> usize {
    sim.world().impact().unwrap().fates.iter().filter(|f| f.lofted_at.is_some()).count()
}

#[test]
fn the_sci_fit_lofts_near_landers_only_and_a_published_efficiency_lofts_far_ones() {
    // With the efficiency fitted to SCI's shaking (boulders moved out to about 30 m of the
    // crater's centre, disturbed out to 40 m: Honda et al. 2021), no lander beyond about 40 m
    // of an SCI-sized impact is lofted; the lofting radius is 30 m on this plate at Ryugu's
    // 1.3e-4 m/s^2 (hopswarm_impact's seismic tests). Within a few metres of the rim they are.
    let far = run(&scenario(6, 42.0, 46.0, ""));
    let imp = far.world().impact().unwrap();
    assert!((imp.lofting_radius_m / 30.0 - 1.0).abs() < 1e-6, "{}", imp.lofting_radius_m);
    assert_eq!(lofted(&far), 0, "{:?}", imp.fates);
    let near = run(&scenario(6, 9.0, 12.0, ""));
    assert_eq!(lofted(&near), 6, "{:?}", near.world().impact().unwrap().fates);
    // a published efficiency by name (Richardson et al. 2005, 1e-4): the same far landers are lofted
    let stiff = run(&scenario(6, 42.0, 46.0, "seismic_efficiency = \"richardson2005\""));
    let imp = stiff.world().impact().unwrap();
    assert_eq!(imp.seismic.efficiency, 1e-4);
    assert!(imp.lofting_radius_m > 1000.0, "{}", imp.lofting_radius_m);
    assert_eq!(lofted(&stiff), 6, "{:?}", imp.fates);
    // a Q so low that no efficiency up to 1 reaches SCI's 30 m: one line naming the key and why
    let e = Sim::new(&scenario(2, 42.0, 46.0, "seismic_q = 0.1"), "imp.toml").map(|_| ()).unwrap_err().to_string();
    assert!(
        e.contains("`impact.seismic_efficiency`") && e.contains("raise impact.seismic_q") && !e.contains('\n'),
        "{e}"
    );
    // nobody escaped or was hit out there, and everyone is still in the run
    assert!(stiff.world().standing().iter().all(|s| *s == Standing::Active));
}

#[test]
fn landers_inside_the_rim_are_lost_and_the_ejecta_mass_is_conserved() {
    let sim = run(&scenario(8, 0.5, 5.0, ""));
    let imp = sim.world().impact().unwrap();
    // SCI on a plate at 1.3e-4: D = 14.5-15.5 m over 1.5-1.0e-4 (Housen & Holsapple 2011 gravity
    // scaling, sand; observed 14.5 +- 0.8 m, Arakawa et al. 2020)
    assert!((7.2..7.8).contains(&imp.crater.radius_m), "{}", imp.crater.radius_m);
    for (i, f) in imp.fates.iter().enumerate() {
        assert_eq!(f.lost, Some((LossCause::Crater, 30)), "lander {i}");
        assert_eq!(sim.world().standing()[i], Standing::Lost { at_step: 30 });
    }
    let t = imp.tally();
    let total = hopswarm_impact::Ejecta::of(imp.crater).total_mass_kg();
    assert!((t.total_mass_kg() - total).abs() <= 1e-9 * total, "{} vs {total}", t.total_mass_kg());
    assert_eq!(t.pending.count + t.in_flight.count + t.landed.count + t.escaped.count, 200);
    // 3 s after the impact the crater is still growing: most tracers are waiting for it
    assert!(t.pending.count > 150 && t.in_flight.count > 0, "{t:?}");
    // the safe radius is derived: 1.2 x max(lofting radius, 5 R)
    let want = 1.2 * imp.lofting_radius_m.max(5.0 * imp.crater.radius_m);
    assert_eq!(imp.safe_radius_m, want);
}

#[test]
fn the_impact_is_deterministic() {
    let s = scenario(6, 9.0, 30.0, "");
    let (a, b) = (run(&s), run(&s));
    let (ra, rb) = (a.world().rigid().unwrap(), b.world().rigid().unwrap());
    for (x, y) in ra.states.iter().zip(&rb.states) {
        assert_eq!(x.pos_m.coords.map(f64::to_bits), y.pos_m.coords.map(f64::to_bits));
        assert_eq!(x.vel_m_s.map(f64::to_bits), y.vel_m_s.map(f64::to_bits));
    }
    let (ca, cb) =
        (a.world().impact().unwrap().cloud.as_ref().unwrap(), b.world().impact().unwrap().cloud.as_ref().unwrap());
    assert_eq!(ca, cb);
}

#[test]
fn an_impact_site_off_the_surface_fails_with_the_key() {
    // the built-in two-lobed body is 1.63 km long: a map point 5 km from the site has no surface
    let text = "name = \"imp\"\nsteps = 20\nlanders = 2\n[dynamics]\nmodel = \"rigid_body\"\n\
                [terrain]\nkind = \"two_lobed\"\nfast_gravity = false\n[obstacles]\ncount = 0\n\
                [impact]\ntime_s = 1.0\nsite_m = [5000.0, 0.0]\ntracers = 10\n";
    let s = Scenario::from_toml(text, "off.toml").unwrap();
    let e = Sim::new(&s, "off.toml").unwrap_err().to_string();
    assert!(e.starts_with("off.toml: key `impact.site_m`") && e.contains("off the surface"), "{e}");
    assert!(!e.contains('\n'));
}

#[test]
fn the_mothership_station_keeps_or_flies_a_keplerian_circle() {
    // the built-in two-lobed body: Castalia's volume (0.667817 km^3, from the Hudson & Ostro 1994
    // shape, data/castalia/README.md) at the paper's 2100 kg/m^3 (Sec. 3), GM = 93.6 m^3/s^2
    let base = "name = \"ms\"\nsteps = 20\nlanders = 2\n[dynamics]\nmodel = \"rigid_body\"\n\
                [terrain]\nkind = \"two_lobed\"\nfast_gravity = false\n[obstacles]\ncount = 0\n\
                [impact]\ntime_s = 1.0\ntracers = 10\n[mothership]\nstation_range_m = 5000.0\n";
    let world = |extra: &str| {
        let s = Scenario::from_toml(&format!("{base}{extra}"), "ms.toml").unwrap();
        Sim::new(&s, "ms.toml").unwrap()
    };
    let station = world("");
    let sci = station.world().science().unwrap();
    let spin_period_s = 4.07 * 3600.0;
    let (p0, p_day) = (sci.mothership_at(0.0), sci.mothership_at(spin_period_s));
    // fixed in inertial space: back over the same terrain point after one rotation, and the
    // same distance from the spin axis' origin meanwhile
    assert!((p0 - p_day).norm() < 1e-6 * p0.coords.norm(), "{p0} vs {p_day}");
    assert!((sci.mothership_at(1234.5).coords.norm() - p0.coords.norm()).abs() < 1e-6);
    let orbit = world("orbit = \"circular\"\n");
    let sci = orbit.world().science().unwrap();
    let a = sci.mothership_at(0.0).coords.norm();
    let gm = 93.601;
    let period_s = 2.0 * std::f64::consts::PI * (a * a * a / gm).sqrt();
    // a circle: constant radius; after one orbital period it is back where it started in
    // inertial space, i.e. where the body's rotation over that period puts the start point
    for t in [100.0, 5000.0, 0.5 * period_s] {
        assert!((sci.mothership_at(t).coords.norm() - a).abs() < 1e-6 * a, "t = {t}");
    }
    // half an orbit later it is opposite its start in inertial space (the terrain frame turned
    // forward by the body's rotation), to 3 % of the radius: the orbit takes GM from the field
    // at its start, where this elongated body's non-central terms are about 1 % (measured: 85 m
    // of 5.8 km after half an orbit)
    let spin = orbit.world().rigid().unwrap().setup.terrain.spin();
    assert!((spin.norm() - 2.0 * std::f64::consts::PI / spin_period_s).abs() < 1e-12);
    let t = 0.5 * period_s;
    let to_inertial = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(spin), spin.norm() * t);
    let inertial_half = to_inertial * sci.mothership_at(t);
    let start = sci.mothership_at(0.0);
    assert!((inertial_half.coords + start.coords).norm() < 0.03 * a, "{inertial_half} vs -{start}");
}

/// SCI on the plate with two landers, 12 m and 24 m from the site (1.6 and 3.2 crater radii),
/// 20000 tracers, run 700 s after the impact (the ejecta that land out to 30 m are down), with
/// `damage` keys appended to the `[impact]` table. The shaking is turned down so that the landers
/// stay where they are (the SCI fit would loft both).
fn two_landers(damage: &str) -> Scenario {
    let text = format!(
        "name = \"dmg\"\nseed = 3\nsteps = 7030\nlanders = 2\n\
         [dynamics]\nmodel = \"rigid_body\"\ndt_s = 0.1\nsubsteps = 20\n\
         [terrain]\nkind = \"flat\"\ngravity_m_s2 = 1.3e-4\n\
         [area]\nmin_m = [-150.0, -150.0]\nmax_m = [150.0, 150.0]\n[obstacles]\ncount = 0\n\
         [deploy]\nshape = \"points\"\npoints_m = [[12.0, 0.0], [0.0, -24.0]]\n\
         [mission]\nissue_step = 7029\nsafe_radius_m = 0.0\n\
         [impact]\ntime_s = 3.0\ntracers = 20000\nseismic_efficiency = 1e-20\n{damage}\n"
    );
    Scenario::from_toml(&text, "dmg.toml").unwrap()
}

/// The momentum fluence threshold of the damage test, N s/m^2.
const THRESHOLD_N_S_M2: f64 = 1.3;

#[test]
fn the_ejecta_damage_a_lander_at_twice_the_threshold_and_spare_one_at_half_of_it() {
    // the flux each lander sees, with no damage
    let off = "damage_radio_n_s_m2 = 1e12\ndamage_destroy_n_s_m2 = 1e12\ndamage_camera_transmission = 0.0";
    let clean = run(&two_landers(off));
    let imp = clean.world().impact().unwrap();
    let seen: Vec<_> = imp.fates.iter().map(|f| f.deposit).collect();
    let light = [imp.camera_transmission(0), imp.camera_transmission(1)];
    eprintln!(
        "12 m: {:.3} kg/m^2, {:.3} N s/m^2, lens {:.2e}; 24 m: {:.3} kg/m^2, {:.3} N s/m^2, lens {:.3}",
        seen[0].fluence_kg_m2,
        seen[0].momentum_n_s_m2,
        light[0],
        seen[1].fluence_kg_m2,
        seen[1].momentum_n_s_m2,
        light[1]
    );
    // at 1.6 R the blanket is ten times as thick as at 3.2 R (it thins as about r^-3, see
    // hopswarm_impact's flat_ejecta tests): the near lander sees more than twice the threshold,
    // the far one less than half of it
    assert!(seen[0].momentum_n_s_m2 >= 2.0 * THRESHOLD_N_S_M2, "{:?}", seen[0]);
    assert!(seen[1].momentum_n_s_m2 <= 0.5 * THRESHOLD_N_S_M2, "{:?}", seen[1]);
    // the dust: the default threshold (a tenth of the light) between the two lenses
    assert!(light[0] < 0.1 && light[1] > 0.1, "{light:?}");
    assert!(imp
        .fates
        .iter()
        .all(|f| f.lost.is_none() && f.radio_damaged_at.is_none() && f.camera_obscured_at.is_none()));
    assert!(imp.fates.iter().all(|f| f.lofted_at.is_none()), "the landers stay put: {:?}", imp.fates);

    // the radio threshold there, and the default camera threshold: the near lander's radio and
    // camera fail, and from the next step on its onboard software has the hardware faults (no
    // frames, no mothership in view); the far one keeps both
    let mut sim = Sim::new(&two_landers(&format!("damage_radio_n_s_m2 = {THRESHOLD_N_S_M2}")), "dmg.toml").unwrap();
    let (mut frames_before, mut frames_after, mut in_view_after, mut far_frames) = (0, 0, 0, 0);
    sim.run(|w, _| {
        let f = &w.impact().unwrap().fates[0];
        let (near, far) = (w.lander_tick(0).science, w.lander_tick(1).science);
        match (f.camera_obscured_at, near.camera_in_view) {
            (None, Some(_)) => frames_before += 1,
            (Some(_), Some(_)) => frames_after += 1,
            _ => {}
        }
        far_frames += usize::from(far.camera_in_view.is_some());
        if f.radio_damaged_at.is_some() && near.mothership_in_view {
            in_view_after += 1;
        }
    })
    .unwrap();
    let world = sim.world();
    let imp = world.impact().unwrap();
    let (near, far) = (&imp.fates[0], &imp.fates[1]);
    let (radio_at, camera_at) = (near.radio_damaged_at.unwrap(), near.camera_obscured_at.unwrap());
    assert!(
        near.lost.is_none() && far.lost.is_none() && far.radio_damaged_at.is_none() && far.camera_obscured_at.is_none()
    );
    assert_eq!(imp.damage_lists(), (vec![0], vec![0]));
    // damage changes nothing of the physics: the same flux, bit for bit
    assert_eq!(near.deposit, seen[0]);
    assert_eq!(far.deposit, seen[1]);
    assert!(
        frames_before > 0 && frames_after == 0 && far_frames > frames_before,
        "{frames_before} {frames_after} {far_frames}"
    );
    assert_eq!(in_view_after, 0);
    assert!(!world.radio_up(0, world.step()) && world.radio_up(1, world.step()));
    let kinds: Vec<_> = world.hardware_faults(0, world.step()).map(|f| (f.kind, f.step)).collect();
    assert!(
        kinds.contains(&(FaultKind::Radio, radio_at + 1)) && kinds.contains(&(FaultKind::Camera, camera_at + 1)),
        "{kinds:?}"
    );
    assert_eq!(world.hardware_faults(1, world.step()).count(), 0);
    eprintln!(
        "radio damaged after step {radio_at}, camera obscured after step {camera_at}; {frames_before} frames before"
    );

    // the destruction threshold there: the near lander is lost when its flux crosses it
    let sim = run(&two_landers(&format!("damage_destroy_n_s_m2 = {THRESHOLD_N_S_M2}")));
    let imp = sim.world().impact().unwrap();
    let Some((LossCause::Hit, k)) = imp.fates[0].lost else { panic!("{:?}", imp.fates[0]) };
    assert_eq!(sim.world().standing()[0], Standing::Lost { at_step: k });
    assert!(
        imp.fates[0].deposit.momentum_n_s_m2 >= THRESHOLD_N_S_M2
            && imp.fates[0].deposit.momentum_n_s_m2 < seen[0].momentum_n_s_m2
    );
    assert_eq!(imp.fates[1].lost, None);
    assert_eq!(imp.fates[1].deposit, seen[1]);
    assert_eq!(imp.fate_lists().0, vec![0]);
}
