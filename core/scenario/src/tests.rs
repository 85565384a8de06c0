use super::*;
use crate::layout::Layout;

const MINIMAL: &str = "name = \"t\"\n";

#[test]
fn defaults_are_the_papers_coverage_experiment() {
    let s = Scenario::from_toml(MINIMAL, "t.toml").unwrap();
    assert_eq!(s.landers, 40);
    assert_eq!(s.radio.comm_range_m, 5.0);
    assert_eq!(s.sensing.sensing_range_m, 2.5);
    assert_eq!(s.planner.degree, 3);
    assert_eq!(s.area.max_m[0] - s.area.min_m[0], 30.0);
    assert_eq!(s.steps, 200);
}

#[test]
fn canonical_text_round_trips() {
    let s = Scenario::from_toml("name = \"t\"\nseed = 9\n[planner]\ndegree = 5\n", "t.toml").unwrap();
    let again = Scenario::from_toml(&s.to_toml(), "canonical").unwrap();
    assert_eq!(s, again);
}

#[test]
fn unknown_key_names_file_and_key_on_one_line() {
    let e = Scenario::from_toml("name = \"t\"\n[planner]\ndegre = 3\n", "bad.toml").unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with("bad.toml: "), "{msg}");
    assert!(msg.contains("degre"), "{msg}");
    assert!(msg.contains("line 3"), "{msg}");
    assert!(!msg.contains('\n'), "{msg}");
}

#[test]
fn out_of_range_names_key_value_and_range() {
    let e = Scenario::from_toml("name = \"t\"\n[planner]\ndegree = 9\n", "bad.toml").unwrap_err();
    assert_eq!(e.to_string(), "bad.toml: key `planner.degree` = 9 is out of range (allowed: 0..=7)");
    let e = Scenario::from_toml("name = \"t\"\n[dynamics]\nmass_kg = -1.0\n", "bad.toml").unwrap_err();
    assert_eq!(e.to_string(), "bad.toml: key `dynamics.mass_kg` = -1 is out of range (allowed: 0 < x <= 1000000)");
    let e = Scenario::from_toml("name = \"t\"\nlanders = 0\n", "bad.toml").unwrap_err();
    assert!(e.to_string().contains("`landers` = 0"), "{e}");
}

#[test]
fn wrong_type_is_a_parse_error_with_the_key() {
    let e = Scenario::from_toml("name = \"t\"\n[radio]\ncomm_range_m = \"far\"\n", "bad.toml").unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("radio.comm_range_m"), "{msg}");
}

#[test]
fn overrides_apply_and_revalidate() {
    let s = Scenario::from_toml(MINIMAL, "t.toml").unwrap();
    let o = Overrides { landers: Some(10), steps: Some(50), seed: Some(3) };
    let s2 = s.clone().with_overrides(&o, "t.toml").unwrap();
    assert_eq!((s2.landers, s2.steps, s2.seed), (10, 50, 3));
    let bad = Overrides { landers: Some(0), ..Default::default() };
    assert!(s.with_overrides(&bad, "t.toml").is_err());
}

#[test]
fn layout_is_seeded_and_respects_clearances() {
    let s = Scenario::from_toml(MINIMAL, "t.toml").unwrap();
    let a = Layout::generate(&s, "t").unwrap();
    let b = Layout::generate(&s, "t").unwrap();
    assert_eq!(a, b);
    assert_eq!(a.positions_m.len(), 40);
    for (i, p) in a.positions_m.iter().enumerate() {
        for q in &a.positions_m[..i] {
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            assert!(d >= s.deploy.min_separation_m);
        }
        for o in &a.obstacles {
            let d = ((p[0] - o.center_m[0]).powi(2) + (p[1] - o.center_m[1]).powi(2)).sqrt();
            assert!(d > o.radius_m + s.dynamics.lander_radius_m);
        }
    }
    let s3 = s.clone().with_overrides(&Overrides { seed: Some(2), ..Default::default() }, "t").unwrap();
    assert_ne!(Layout::generate(&s3, "t").unwrap(), a);
}

#[test]
fn impossible_deployment_is_a_clear_error() {
    let text = "name = \"t\"\nlanders = 500\n[deploy]\nmin_m = [0.0, 0.0]\nmax_m = [1.0, 1.0]\n";
    let s = Scenario::from_toml(text, "t.toml").unwrap();
    let e = Layout::generate(&s, "t.toml").unwrap_err().to_string();
    assert!(e.starts_with("t.toml: cannot deploy lander"), "{e}");
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn arbitrary_text_never_panics(text in ".{0,200}") {
            let _ = Scenario::from_toml(&text, "fuzz.toml");
        }

        #[test]
        fn arbitrary_numbers_either_validate_or_error(d in any::<u16>(), m in any::<f64>(), n in any::<u16>()) {
            let text = format!("name = \"t\"\nlanders = {n}\n[planner]\ndegree = {d}\n[dynamics]\nmass_kg = {m:?}\n");
            if let Ok(s) = Scenario::from_toml(&text, "fuzz.toml") {
                prop_assert!(s.planner.degree <= 7 && s.dynamics.mass_kg > 0.0 && s.landers >= 1);
            }
        }
    }
}

#[test]
fn rigid_body_keys_are_range_checked_with_one_line_errors() {
    let rb = "name = \"t\"\n[dynamics]\nmodel = \"rigid_body\"\n";
    let cases = [
        ("[lander]\nmass_kg = -1.0\n", "bad.toml: key `lander.mass_kg` = -1 is out of range (allowed: 0 < x <= 1000)"),
        (
            "[lander]\nwheel_brake_torque_n_m = -0.01\n",
            "bad.toml: key `lander.wheel_brake_torque_n_m` = -0.01 is out of range (allowed: 0 <= x <= 100)",
        ),
        (
            "[lander]\nspike_length_m = -0.1\n",
            "bad.toml: key `lander.spike_length_m` = -0.1 is out of range (allowed: 0 <= x <= 10)",
        ),
        (
            "[lander]\nwheel_max_torque_n_m = 0.0\n",
            "bad.toml: key `lander.wheel_max_torque_n_m` = 0 is out of range (allowed: 0 < x <= 100)",
        ),
        (
            "[terrain]\nkind = \"castalia\"\n",
            "bad.toml: key `terrain.shape_file` = \"\" is out of range (allowed: the path of the Castalia OBJ model, \
             relative to the scenario file (e.g. ../data/castalia/castalia.obj))",
        ),
        (
            "[terrain]\nshape_units = \"miles\"\n",
            "bad.toml: key `terrain.shape_units` = \"miles\" is out of range (allowed: \"km\" or \"m\")",
        ),
    ];
    for (table, expected) in cases {
        let e = Scenario::from_toml(&format!("{rb}{table}"), "bad.toml").unwrap_err();
        assert_eq!(e.to_string(), expected);
    }
    let e = Scenario::from_toml(&format!("{rb}[terrain]\nkind = \"moon\"\n"), "bad.toml").unwrap_err().to_string();
    assert!(e.starts_with("bad.toml: line 5: key `terrain.kind`: unknown variant `moon`"), "{e}");
    assert!(e.contains("two_lobed") && e.contains("castalia") && e.contains("flat") && !e.contains('\n'), "{e}");
    // checked even when the planar model does not use them
    Scenario::from_toml("name = \"t\"\n[lander]\nmass_kg = -1.0\n", "bad.toml").unwrap_err();
}

const IMPACT: &str = "name = \"t\"\nsteps = 1000\n[dynamics]\nmodel = \"rigid_body\"\ndt_s = 0.1\n[impact]\n";

#[test]
fn an_impact_table_defaults_to_sci_and_round_trips() {
    let s = Scenario::from_toml(IMPACT, "t.toml").unwrap();
    let imp = s.impact.as_ref().unwrap();
    assert_eq!((imp.mass_kg, imp.speed_m_s, imp.material.as_str()), (2.0, 2000.0, "sand"));
    assert_eq!(Scenario::from_toml(&s.to_toml(), "canonical").unwrap(), s);
    // absent by default, and then absent from the canonical text too
    let plain = Scenario::from_toml(MINIMAL, "t.toml").unwrap();
    assert!(plain.impact.is_none() && !plain.to_toml().contains("impact"));
}

#[test]
fn bad_impact_input_names_the_key() {
    let bad = |extra: &str| Scenario::from_toml(&format!("{IMPACT}{extra}\n"), "imp.toml").unwrap_err().to_string();
    assert_eq!(
        bad("mass_kg = 0.0"),
        "imp.toml: key `impact.mass_kg` = 0 is out of range (allowed: 0 < x <= 1000000000000000)"
    );
    assert!(bad("speed_m_s = -5.0").contains("`impact.speed_m_s` = -5"));
    let m = bad("material = \"cheese\"");
    assert!(m.contains("`impact.material` = \"cheese\"") && m.contains("sand"), "{m}");
    assert!(bad("time_s = 100.0").contains("before the last step"));
    assert!(bad("direction = [1.0, 0.0, 0.0]").contains("pointing into the ground"));
    assert!(bad("tracers = 0").contains("`impact.tracers` = 0"));
    // the seismic efficiency: a number in (0, 1] or a known name (the names the message lists are
    // the table's)
    let listed = "sci_fit, richardson2005, daubar2018, wojcicka2020";
    assert_eq!(hopswarm_materials::seismic_efficiency_names().join(", "), listed);
    let e = bad("seismic_efficiency = \"granite\"");
    assert!(e.contains("`impact.seismic_efficiency` = \"granite\"") && e.contains("sci_fit, richardson2005"), "{e}");
    assert!(bad("seismic_efficiency = 1.5").contains("`impact.seismic_efficiency` = 1.5"));
    let e = bad("seismic_efficiency = true");
    assert!(e.contains("seismic_efficiency") && e.contains("a number 0 < x <= 1, or one of sci_fit"), "{e}");
    for ok in ["seismic_efficiency = \"daubar2018\"", "seismic_efficiency = 1e-6", "seismic_efficiency = 1"] {
        let s = Scenario::from_toml(&format!("{IMPACT}{ok}\n"), "t.toml").unwrap();
        assert_eq!(Scenario::from_toml(&s.to_toml(), "canonical").unwrap(), s, "{ok}");
    }
    let planar = Scenario::from_toml("name = \"t\"\n[impact]\n", "p.toml").unwrap_err().to_string();
    assert!(planar.contains("rigid_body"), "{planar}");
    // a derived safe radius needs an impact to derive it from
    let ring = "name = \"t\"\n[mission]\nkind = \"ring\"\nsafe_radius_m = 0.0\n";
    assert!(Scenario::from_toml(ring, "r.toml").unwrap_err().to_string().contains("mission.safe_radius_m"));
    let derived = format!("{IMPACT}[mission]\nkind = \"ring\"\nsafe_radius_m = 0.0\nsite_m = [0.0, 0.0]\n");
    assert!(Scenario::from_toml(&derived.replace("[impact]\n[mission]", "[mission]"), "r.toml").is_err());
}

#[test]
fn an_annulus_deploys_every_lander_between_its_radii() {
    let text = "name = \"t\"\nlanders = 30\n[area]\nmin_m = [-50.0, -50.0]\nmax_m = [50.0, 50.0]\n\
                [deploy]\nshape = \"annulus\"\ncenter_m = [3.0, -1.0]\nradius_min_m = 30.0\nradius_max_m = 35.0\n";
    let s = Scenario::from_toml(text, "t.toml").unwrap();
    let layout = Layout::generate(&s, "t.toml").unwrap();
    for p in &layout.positions_m {
        let r = ((p[0] - 3.0).powi(2) + (p[1] + 1.0).powi(2)).sqrt();
        assert!((30.0..=35.0).contains(&r), "{p:?} at {r} m");
    }
    // the annulus must fit in the area
    let e = Scenario::from_toml(&text.replace("35.0", "60.0"), "t.toml").unwrap_err().to_string();
    assert!(e.contains("deploy.radius_max_m"), "{e}");
}

#[test]
fn a_renamed_key_is_refused_in_a_file_with_its_new_name_and_read_in_a_recording() {
    let old = "name = \"t\"\n[lander]\ncontact_stiffness_n_m = 4000.0\nwheel_max_torque_nm = 0.02\n\
               [control]\nkp_nm_per_rad = 0.03\n";
    let e = Scenario::from_toml(old, "old.toml").unwrap_err().to_string();
    assert_eq!(
        e,
        "old.toml: key `lander.wheel_max_torque_nm` was renamed `lander.wheel_max_torque_n_m`; use the new name"
    );
    // the scenario text a recording keeps reads with the old names, to the same scenario; its
    // contact keys under [lander] say it was made with the spring-damper law
    let recorded = Scenario::from_recorded_toml(old, "rec").unwrap();
    let new = "name = \"t\"\n[lander]\nwheel_max_torque_n_m = 0.02\n[control]\nkp_n_m_per_rad = 0.03\n\
               [contact]\nmodel = \"spring_damper\"\nstiffness_n_per_m = 4000.0\n";
    // ... and the keys added since (ADDED_KEYS) with the behaviour of before
    let mut expected = Scenario::from_toml(new, "new.toml").unwrap();
    (expected.planner.fade_m, expected.planner.start_force_n) = (0.0, expected.planner.min_force_n);
    expected.metrics.settle_window_steps = 0;
    expected.control.hop_aim = HopAim::Uniform;
    expected.contact.between_landers = false;
    assert_eq!(recorded, expected);
    assert_eq!((recorded.contact.stiffness_n_per_m, recorded.control.kp_n_m_per_rad), (4000.0, 0.03));
    assert_eq!(recorded.contact.model, ContactModel::SpringDamper);
    // and today's text, which spells out every key, reads as it is
    assert_eq!(Scenario::from_recorded_toml(&expected.to_toml(), "rec").unwrap(), expected);
    let today = Scenario::from_toml("name = \"t\"", "t").unwrap();
    assert_eq!(Scenario::from_recorded_toml(&today.to_toml(), "rec").unwrap(), today);
    // a soft spring-damper of before is not checked against the regolith's hardening
    let soft = "name = \"t\"\n[lander]\ncontact_stiffness_n_per_m = 1000.0\n";
    assert_eq!(Scenario::from_recorded_toml(soft, "rec").unwrap().contact.stiffness_n_per_m, 1000.0);
    let e = Scenario::from_toml("name = \"t\"\n[contact]\nstiffness_n_per_m = 1000.0\n", "r.toml").unwrap_err();
    assert!(e.to_string().contains("key `contact.hardening_n_per_m` = 1750 is out of range"), "{e}");
    let e = Scenario::from_toml("name = \"t\"\n[lander]\nfriction_mu = 0.5\n", "f.toml").unwrap_err().to_string();
    assert!(e.starts_with("f.toml: key `lander.friction_mu` was renamed `contact.friction_mu`; use the new name (the contact law is now `regolith` by default; `contact.model = \"spring_damper\"` keeps"), "{e}");
    // every old name is gone from the schema: the canonical text has only the new ones
    let mut canonical: toml::Table = Scenario::from_toml("name = \"t\"", "t").unwrap().to_toml().parse().unwrap();
    for (old, new) in RENAMED_KEYS {
        assert!(!crate::parent(&mut canonical, old).is_some_and(|(t, k)| t.contains_key(k)), "{old}");
        assert!(crate::parent(&mut canonical, new).is_some_and(|(t, k)| t.contains_key(k)), "{new}");
    }
}

#[test]
fn landers_deploy_at_given_points_or_the_start_names_the_point() {
    let base = "name = \"p\"\nlanders = 2\n[obstacles]\ncount = 0\n[deploy]\nshape = \"points\"\n";
    let s = Scenario::from_toml(&format!("{base}points_m = [[1.0, -2.0], [3.5, 0.0]]\n"), "p.toml").unwrap();
    assert_eq!(crate::layout::Layout::generate(&s, "p.toml").unwrap().positions_m, vec![[1.0, -2.0], [3.5, 0.0]]);
    let e = |text: &str| Scenario::from_toml(&format!("{base}{text}"), "p.toml").unwrap_err().to_string();
    assert!(e("points_m = [[1.0, 0.0]]\n")
        .contains("key `deploy.points_m` = 1 points is out of range (allowed: one point per lander (2))"));
    assert!(e("points_m = [[1.0, 0.0], [1.0, 900.0]]\n").contains("key `deploy.points_m[1][1]` = 900"));
    let square =
        Scenario::from_toml("name = \"p\"\n[deploy]\npoints_m = [[0.0, 0.0]]\n", "q.toml").unwrap_err().to_string();
    assert!(square.contains("none unless deploy.shape = \"points\""), "{square}");
    // two points closer than deploy.min_separation_m: one line naming the point, no retries
    let close = Scenario::from_toml(&format!("{base}points_m = [[1.0, 0.0], [1.2, 0.0]]\n"), "p.toml").unwrap();
    let e = crate::layout::Layout::generate(&close, "p.toml").unwrap_err().to_string();
    assert!(e.contains("at deploy.points_m[1] = [1.2, 0.0]: closer than deploy.min_separation_m = 0.5"), "{e}");
}
