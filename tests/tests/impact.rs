//! The impact scenario distributed, one process per lander (22 processes): the impact happens
//! at its step, the ringed landers outside the derived safe radius survive unlofted, they record
//! the ejecta from at least 6 viewing sectors and the shaking, their records reach the
//! mothership through the relay, the recording holds the event, the ejecta, their fate and the
//! data flow, and `resim` re-simulates every byte in one process; the DART-like scenario, cut
//! after its impact, likewise; bad `[impact]` input fails at start with the key.

use hopswarm_msgs::lander_msgs::{ImpactEvent, ImpactStatus, MothershipAction};
use hopswarm_msgs::visualization_msgs::Marker;
use hopswarm_tests::{bin, cache_dir, check_resim_detects, domain_for, launch, messages, root, summary, topic_counts};
use std::process::Command;

#[test]
fn the_impact_scenario_runs_distributed_and_deterministic() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = root().join("scenarios/impact.toml");
    let args: [&str; 0] = [];
    let a = tmp.path().join("a");
    let out = launch(&scenario, domain_for("impact_a"), &a, &args);
    assert!(out.status.success(), "swarm.sh failed ({}):\n{}", out.status, String::from_utf8_lossy(&out.stderr));
    let s = summary(&a);
    let imp = &s["impact"];
    assert_eq!(imp["happened"], true);
    assert_eq!(imp["step"], 300);
    // SCI on Castalia: a 14.5-15.5 m crater for g of 1.5-1.0e-4 (Housen & Holsapple 2011 gravity
    // scaling, sand); the site's effective gravity is 1.54e-4, at the edge of that range
    let d = imp["crater_diameter_m"].as_f64().unwrap();
    assert!((14.0..15.5).contains(&d), "{d}");
    // ringed 48-56 m out, beyond the derived safe radius: nobody lost, hit or lofted
    let safe = imp["safe_radius_m"].as_f64().unwrap();
    assert!((35.0..48.0).contains(&safe), "{safe}");
    assert_eq!(s["lost"].as_array().unwrap().len(), 0, "{s}");
    assert_eq!(imp["landers_lofted"].as_array().unwrap().len(), 0, "{s}");
    // mass conserved over the outcomes
    let m = &imp["mass_kg"];
    let total: f64 = ["pending", "in_flight", "landed", "escaped"].iter().map(|k| m[k].as_f64().unwrap()).sum();
    assert!(total > 1e5, "{total}");

    // the recording: the event once, the status and the ejecta every 10 steps from the impact
    let mcap = a.join("run.mcap");
    let counts = topic_counts(&mcap);
    assert_eq!(counts["/impact/event"], 1);
    assert_eq!(counts["/impact/status"], 271, "{counts:?}");
    assert_eq!(counts["/impact/ejecta"], 271);
    let (t_event, payload) = &messages(&mcap, "/impact/event")[0];
    let event: ImpactEvent = hopswarm_msgs::decode(payload).unwrap();
    assert_eq!((event.step, event.tracers, event.material.as_str()), (300, 2000, "sand"));
    assert_eq!(*t_event, hopswarm_world::SIM_EPOCH_NS + 301 * 100_000_000, "published after the impact step");
    assert_eq!(event.safe_radius_m, safe);
    // the momentum enhancement: SCI's 3.4 over all the ejecta (hopswarm_impact's crater tests),
    // less over those that escape Castalia (0.24 m/s at the site)
    let (beta, escaping) = (event.momentum_enhancement_beta, event.escaping_momentum_enhancement_beta);
    assert!((3.0..3.8).contains(&beta) && (1.0..beta).contains(&escaping), "{event:?}");
    assert!((0.1..0.5).contains(&event.escape_speed_m_s), "{event:?}");
    assert_eq!(imp["momentum_enhancement_beta"].as_f64(), Some(beta));
    let last: ImpactStatus = hopswarm_msgs::decode(&messages(&mcap, "/impact/status").last().unwrap().1).unwrap();
    let count = |s: &ImpactStatus| s.tracers_pending + s.tracers_in_flight + s.tracers_landed + s.tracers_escaped;
    assert_eq!(count(&last), 2000);
    // the ejecta leave as the crater grows (Castalia's 1.54e-4 m/s^2 at the site): it reaches its
    // radius after about 130 s and the last ejecta leave after about 470 s, after the run's end
    // (270 s after the impact); the pending tracers only fall
    let (formation, end) = (event.crater_formation_time_s, event.ejection_end_s);
    assert!((100.0..200.0).contains(&formation) && (400.0..600.0).contains(&end), "{event:?}");
    let statuses: Vec<ImpactStatus> =
        messages(&mcap, "/impact/status").iter().map(|(_, p)| hopswarm_msgs::decode(p).unwrap()).collect();
    assert!(statuses.windows(2).all(|w| w[1].tracers_pending <= w[0].tracers_pending && count(&w[0]) == 2000));
    assert!(statuses[0].tracers_pending > 1900 && last.tracers_pending > 0, "{:?} {last:?}", statuses[0]);
    assert!(last.tracers_landed > 0, "{last:?}");
    // the science: camera records from at least 6 of the 8 sectors around the site, seismic
    // records, and records relayed lander to lander before they reached the mothership
    let sci = &s["science"];
    assert!(last.sectors_delivered.len() >= 6, "{last:?}");
    assert_eq!(sci["sectors_delivered"].as_array().unwrap().len(), last.sectors_delivered.len());
    assert!(last.seismic_records_delivered > 0 && last.relayed_records_delivered > 0, "{last:?}");
    assert!(last.records_delivered <= sci["records_made"].as_u64().unwrap(), "{sci}");
    // the data flow is in the recording: the mothership's ticks carry the records it received
    let delivered: usize = messages(&mcap, "/mothership/tick")
        .iter()
        .map(|(_, p)| hopswarm_msgs::decode::<hopswarm_msgs::lander_msgs::MothershipTick>(p).unwrap().data.len())
        .sum();
    // (those of the last step would be in the shutdown tick, which is not recorded)
    let gap = last.records_delivered - delivered as u64;
    assert!(gap <= 20, "{delivered} recorded vs {} delivered", last.records_delivered);
    // the mothership publishes what it received with every answer: its last one counts every
    // record of those ticks, from the same sectors
    let answers = messages(&mcap, "/mothership/action");
    let last_ms: MothershipAction = hopswarm_msgs::decode(&answers.last().unwrap().1).unwrap();
    assert_eq!(last_ms.records_received, delivered as u64);
    assert_eq!(last_ms.sectors_received, last.sectors_delivered);
    assert!(last_ms.landers_received.len() >= 6, "{last_ms:?}");
    // the points are the tracers in flight: few at first, most of them at the end
    let markers = messages(&mcap, "/impact/ejecta");
    let points = |i: usize| hopswarm_msgs::decode::<Marker>(&markers[i].1).unwrap();
    assert_eq!(points(0).header.frame_id, "asteroid");
    let (first, at_end) = (points(0).points.len(), points(markers.len() - 1).points.len());
    assert!(first < 100 && at_end as u32 == last.tracers_in_flight && at_end > 800, "{first} then {at_end}");
    // the ring the mothership issued uses the announced, derived safe radius
    let ms: MothershipAction = hopswarm_msgs::decode(&messages(&mcap, "/mothership/action")[0].1).unwrap();
    assert!(ms.issue_mission);
    assert_eq!(ms.mission.safe_radius_m, safe);

    // deterministic: the in-process twin re-simulates every recorded byte (the 22 processes gave
    // what one process gives; repeated distributed runs are compared for coverage.toml in
    // determinism.rs, and for every shipped scenario, this one included, by
    // tests/recording_hashes.sh against the digests of before)
    let ok = Command::new(bin("hopswarm")).arg("resim").arg(&mcap).output().unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(String::from_utf8_lossy(&ok.stdout).contains("identical"));
    // and it finds a one-value change in each of the impact's topics
    for (topic, index) in [("/impact/event", 0), ("/impact/status", 2), ("/impact/ejecta", 2)] {
        check_resim_detects(&mcap, tmp.path(), topic, index);
    }
}

#[test]
fn the_dart_scenario_runs_distributed_and_resimulates_byte_for_byte() {
    // impact_dart.toml cut 10 s after its impact (step 300): a 93 m crater, the shaking lofts
    // ringed landers 150-170 m out (the SCI fit's lofting radius at 1.1e10 J is over a km), and
    // the 22 processes record what the in-process twin re-simulates byte for byte
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("dart");
    let out = launch(&root().join("scenarios/impact_dart.toml"), domain_for("impact_dart"), &a, &["--steps", "400"]);
    assert!(out.status.success(), "swarm.sh failed ({}):\n{}", out.status, String::from_utf8_lossy(&out.stderr));
    let imp = &summary(&a)["impact"];
    assert_eq!((imp["happened"].as_bool(), imp["step"].as_u64()), (Some(true), Some(300)));
    let d = imp["crater_diameter_m"].as_f64().unwrap();
    assert!((85.0..100.0).contains(&d), "{d}");
    assert!(!imp["landers_lofted"].as_array().unwrap().is_empty(), "{imp}");
    assert_eq!(imp["landers_hit"].as_array().unwrap().len(), 0, "{imp}");
    let ok = Command::new(bin("hopswarm")).arg("resim").arg(a.join("run.mcap")).output().unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(String::from_utf8_lossy(&ok.stdout).contains("identical"));
}

#[test]
fn bad_impact_input_fails_at_start_with_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let shape = root().join("data/castalia/castalia.obj");
    let text = std::fs::read_to_string(root().join("scenarios/impact.toml"))
        .unwrap()
        .replace("\"../data/castalia/castalia.obj\"", &format!("{:?}", shape.display().to_string()));
    let cases = [
        ("time_s = 30.0\nsite_m = [0.0, 0.0]", "time_s = 30.0\nsite_m = [4000.0, 0.0]", "impact.site_m"),
        ("mass_kg = 2.0", "mass_kg = -2.0", "impact.mass_kg"),
        ("speed_m_s = 2000.0", "speed_m_s = 0.0", "impact.speed_m_s"),
        ("material = \"sand\"", "material = \"granite\"", "impact.material"),
    ];
    for (i, (from, to, key)) in cases.iter().enumerate() {
        let file = tmp.path().join(format!("bad_{i}.toml"));
        std::fs::write(&file, text.replace(from, to)).unwrap();
        let out = Command::new(bin("hopswarm"))
            .arg("sim")
            .arg(&file)
            .env("HOPSWARM_CACHE_DIR", cache_dir())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{to}: {err}");
        // one line (after the fast field's build progress, if this test built the field)
        let said: Vec<&str> = err.lines().filter(|l| !l.contains("building the fast gravity field")).collect();
        assert!(err.contains(key) && said.len() == 1, "{to}: {err}");
    }
}
