//! Bad input is refused with exit code 2 and one line naming what is wrong.

use hopswarm_tests::{bin, domain_for, launch, root};
use std::process::Command;

fn write(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn an_unknown_key_exits_2_with_file_key_and_allowed_keys() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write(tmp.path(), "bad.toml", "name = \"x\"\n[planner]\ndegre = 3\n");
    let out = launch(&f, domain_for("bad_key"), &tmp.path().join("run"), &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err.lines().find(|l| l.contains("bad.toml")).expect("a line naming the file");
    assert!(line.contains("planner.degre") && line.contains("expected one of") && line.contains("`degree`"), "{line}");
}

#[test]
fn an_out_of_range_value_exits_2_with_key_value_and_range() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write(tmp.path(), "bad.toml", "name = \"x\"\n[radio]\ncomm_range_m = -5.0\n");
    for program in ["world_node", "mothership_node"] {
        let out = Command::new(bin(program)).arg("--scenario").arg(&f).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{program}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            err.trim(),
            format!(
                "{program}: {}: key `radio.comm_range_m` = -5 is out of range (allowed: 0 < x <= 100000)",
                f.display()
            )
        );
    }
}

#[test]
fn an_unknown_discovery_mode_exits_2_naming_the_variable_and_the_modes() {
    for program in ["world_node", "lander_node", "mothership_node"] {
        let out = Command::new(bin(program))
            .arg("--scenario")
            .arg(root().join("scenarios/coverage.toml"))
            .args(["--id", "0"].iter().take(if program == "lander_node" { 2 } else { 0 }))
            .env("HOPSWARM_DISCOVERY", "hub")
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{program}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).trim(),
            format!("{program}: HOPSWARM_DISCOVERY = \"hub\" is not a discovery mode (allowed: scoped, all)")
        );
    }
}

#[test]
fn a_lander_id_the_scenario_lacks_exits_2() {
    let out = Command::new(bin("lander_node"))
        .arg("--scenario")
        .arg(root().join("scenarios/coverage.toml"))
        .args(["--id", "40"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--id 40 is not a lander") && err.contains("ids 0..=39"), "{err}");
    for (ids, says) in [("30-40", "lander 40 is out of range (allowed: 0..=39)"), ("5-2", "range 5-2 is empty")] {
        let out = Command::new(bin("lander_node"))
            .arg("--scenario")
            .arg(root().join("scenarios/coverage.toml"))
            .args(["--ids", ids])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says) && err.lines().count() == 1, "{err}");
    }
    let out = Command::new(root().join("launch_scripts/swarm.sh"))
        .arg(root().join("scenarios/coverage.toml"))
        .args(["--per-process", "0", "--no-build"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--per-process 0 must be a positive integer"));
    for (args, says) in [
        (vec!["--role", "robot"], "--role robot must be all, world, mothership or landers"),
        (vec!["--ids", "0-3"], "--ids needs --role landers"),
        (vec!["--role", "landers", "--ids", "30-40"], "--ids \"30-40\": lander 40 is out of range (allowed: 0..=39)"),
    ] {
        let out = Command::new(root().join("launch_scripts/swarm.sh"))
            .arg(root().join("scenarios/coverage.toml"))
            .args(&args)
            .args(["--no-build", "--run-dir"])
            .arg(tempfile::tempdir().unwrap().path().join("r"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(says),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for (args, says) in [
        (vec!["up", "3", "--name", "muchtoolong"], "is longer than 8 characters"),
        (vec!["up", "0"], "N = 0 must be 1..=200"),
        (vec!["link", "1", "sideways"], "link state sideways must be up or down"),
        (vec!["loss", "1", "150"], "loss 150 must be a whole percentage 0..=100"),
        (vec!["delay", "1", "5ms"], "delay 5ms must be MS or MS+JITTER in whole milliseconds"),
        (vec!["delay", "1", "5+9"], "jitter 9 ms must not exceed the delay 5 ms"),
        (vec!["delay", "1", "20000"], "delay 20000 ms must be 0..=10000"),
        (vec!["down", "--emulated"], "--emulated goes with up"),
    ] {
        let out = Command::new(root().join("launch_scripts/testnet.sh")).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(says),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn netfaults_without_faults_is_bad_input_and_without_a_world_names_what_never_started() {
    let tmp = tempfile::tempdir().unwrap();
    let out =
        Command::new(bin("hopswarm")).arg("netfaults").arg(root().join("scenarios/coverage.toml")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [[faults.network]] to apply"));
    // no world on the domain: after lockstep.idle_timeout_s the tool gives up, exit 1, and
    // names the fault that never started (it never touched a link: no test network is needed)
    let f = write(
        tmp.path(),
        "nf.toml",
        "name = \"nf\"\n[lockstep]\nidle_timeout_s = 1\n\
         [[faults.network]]\nkind = \"loss\"\nhost = 2\nstep = 0\npercent = 5\n",
    );
    let domain = domain_for("bad_input_netfaults").to_string();
    let out = Command::new(bin("hopswarm"))
        .arg("netfaults")
        .arg(&f)
        .args(["--net", "nonet", "--domain", &domain])
        .env("HOPSWARM_LOG", "error")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("never started step 0: host 2 loses 5 % of what it receives"), "{err}");
}

#[test]
fn bad_rigid_body_input_exits_2_with_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let rb = "name = \"x\"\n[dynamics]\nmodel = \"rigid_body\"\n";
    // a mesh with a hole: the first offending face and edge are named
    let obj = write(tmp.path(), "broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\n");
    let cases: [(&str, String, &str); 7] = [
        (
            "broken mesh",
            format!("{rb}[terrain]\nkind = \"castalia\"\nshape_file = \"{}\"\nshape_units = \"m\"\n", obj.display()),
            "broken.obj: shape: face",
        ),
        (
            "missing mesh",
            format!("{rb}[terrain]\nkind = \"castalia\"\nshape_file = \"nowhere.obj\"\n"),
            "key `terrain.shape_file`: cannot read",
        ),
        ("unknown terrain", format!("{rb}[terrain]\nkind = \"moon\"\n"), "key `terrain.kind`: unknown variant `moon`"),
        ("negative mass", format!("{rb}[lander]\nmass_kg = -1.0\n"), "key `lander.mass_kg` = -1 is out of range"),
        (
            "negative torque",
            format!("{rb}[lander]\nwheel_max_torque_n_m = -0.01\n"),
            "key `lander.wheel_max_torque_n_m` = -0.01 is out of range",
        ),
        (
            "renamed key",
            format!("{rb}[lander]\ncontact_stiffness_n_m = 5000.0\n"),
            "key `lander.contact_stiffness_n_m` was renamed `contact.stiffness_n_per_m`; use the new name",
        ),
        (
            "negative spike",
            format!("{rb}[lander]\nspike_length_m = -0.1\n"),
            "key `lander.spike_length_m` = -0.1 is out of range",
        ),
    ];
    for (what, text, expected) in cases {
        let f = write(tmp.path(), "bad.toml", &text);
        let out = Command::new(bin("hopswarm")).args(["scenario", "check"]).arg(&f).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{what}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{what}: one line: {err}");
        assert!(err.contains(expected), "{what}: {err}");
        if what == "missing mesh" {
            assert!(err.contains("Hudson & Ostro"), "says where the model comes from: {err}");
        }
    }
}

#[test]
fn bad_keystore_commands_exit_2_with_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let ks = tmp.path().join("keys");
    let ks = ks.to_str().unwrap();
    let keys = |args: &[&str]| Command::new(bin("hopswarm")).arg("keys").args(args).output().unwrap();
    let refused = |args: &[&str], says: &str| {
        let out = keys(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says) && err.trim().lines().count() == 1, "{args:?}: {err}");
    };
    refused(&["enrol", ks, "--lander", "1"], "not a keystore");
    refused(&["init", ks, "--days", "0"], "--days 0 is out of range (allowed: 1..=36500)");
    refused(&["init", ks, "--start", "2026-02-30"], "--start \"2026-02-30\": expected a date YYYY-MM-DD");
    refused(&["init", ks, "--start", "+262140-01-01"], "(years 1970..=9899)");
    refused(&["init", ks, "--landers", "60000"], "--landers 60000 is out of range (allowed: 0..=999)");
    assert!(keys(&["init", ks]).status.success());
    refused(&["init", ks], "already a keystore");
    refused(&["enrol", ks, "--landers", "5-2"], "expected a range A-B of lander ids");
    refused(&["enrol", ks, "--observer", "a/b"], "a name of letters, digits and _");
    // a world started with a keystore that lacks its enclave says which and how to enrol it
    std::fs::remove_dir_all(tmp.path().join("keys/enclaves/hopswarm/world")).unwrap();
    let out = Command::new(bin("world_node"))
        .args(["--scenario", root().join("scenarios/coverage.toml").to_str().unwrap(), "--keystore", ks])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("world is not enrolled") && err.contains("hopswarm keys enrol") && err.contains("--world"),
        "{err}"
    );
    // a secure run serves no simulation services, so it cannot start paused
    let out = Command::new(bin("world_node"))
        .args(["--scenario", root().join("scenarios/coverage.toml").to_str().unwrap(), "--keystore", ks])
        .arg("--start-paused")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("--start-paused needs the simulation services"), "{err}");
}

#[test]
fn ejecta_sizes_that_do_not_integrate_and_bad_damage_thresholds_exit_2_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let base = "name = \"x\"\nsteps = 20\nlanders = 2\n[dynamics]\nmodel = \"rigid_body\"\n\
                [terrain]\nkind = \"flat\"\n[obstacles]\ncount = 0\n[impact]\ntime_s = 1.0\ntracers = 10\n";
    for (extra, want) in [
        (
            "ejecta_size_max_m = inf\n",
            "key `impact.ejecta_size_max_m` = inf is out of range (allowed: finite: with ejecta_size_index <= 3 \
             the mass does not integrate to infinite sizes)",
        ),
        ("ejecta_size_min_m = -0.001\n", "key `impact.ejecta_size_min_m` = -0.001 is out of range"),
        ("ejecta_size_index = 0.0\n", "key `impact.ejecta_size_index` = 0 is out of range"),
        ("damage_radio_n_s_m2 = -1.0\n", "key `impact.damage_radio_n_s_m2` = -1 is out of range (allowed: 0 < x"),
        ("damage_camera_transmission = 1.5\n", "key `impact.damage_camera_transmission` = 1.5 is out of range"),
    ] {
        let f = write(tmp.path(), "sizes.toml", &format!("{base}{extra}"));
        let out = Command::new(bin("hopswarm")).arg("sim").arg(&f).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{extra}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(&format!("{}: {want}", f.display())), "{err}");
    }
}
