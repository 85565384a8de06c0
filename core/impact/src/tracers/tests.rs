use super::*;
use crate::{crater, material, Impactor};
use hopswarm_terrain::FlatTerrain;

const G: f64 = 1.3e-4;

/// The SCI crater (2 kg copper at 2 km/s into 1190 kg/m^3, Arakawa et al. 2020) at g = 1.3e-4.
fn sci() -> Ejecta {
    let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
    Ejecta::of(crater(imp, 1190.0, G, material("sand").unwrap()).unwrap())
}

fn flat_site() -> LaunchSite {
    LaunchSite::new(Point3::origin(), Vector3::x(), Vector3::y(), Vector3::z()).unwrap()
}

fn config(count: usize, seed: u64) -> TracerConfig {
    TracerConfig { count, seed, max_range_m: 200.0, ..TracerConfig::default() }
}

#[test]
fn launch_radius_inverts_the_launched_mass() {
    let e = sci();
    let (lo, hi) = e.launch_range_m();
    assert_eq!(radius_at_mass_fraction(&e, 0.0), lo);
    assert!((radius_at_mass_fraction(&e, 1.0) - hi).abs() <= 1e-12 * hi);
    for q in [1e-6, 0.01, 0.3, 0.5, 0.9, 0.999] {
        let got = e.mass_inside_kg(radius_at_mass_fraction(&e, q)) / e.total_mass_kg();
        assert!((got - q).abs() < 1e-12, "{q}: {got}");
    }
}

#[test]
fn the_tracers_carry_the_momentum_the_integral_gives() {
    // The tracers sample the same laws stratified in mass, an unbiased estimate of
    // Ejecta::momentum's integral along the normal (mass times the launch velocity's up
    // component). One cloud is noisy: its first tracer carries
    // a whole share of mass at up to the 0.1 U cap, where little mass is (one SCI cloud of 2000
    // overestimates by about 15 %); over 64 seeds the mean is within 3 % (a sampling tolerance:
    // the first tracers' heavy tail; the slow ejecta, without it, within 1 %).
    let (e, plate) = (sci(), FlatTerrain::new(G));
    let seeds = 64;
    let clouds: Vec<TracerCloud> =
        (0..seeds).map(|seed| TracerCloud::launch(&e, &flat_site(), &plate, &config(2000, seed)).unwrap()).collect();
    let mean_above = |floor: f64| {
        let one = |c: &TracerCloud| {
            let up = |t: &Tracer| c.mass_per_tracer_kg() * t.launch().velocity.z;
            c.tracers().iter().filter(|t| t.launch().speed_m_s > floor).map(up).sum::<f64>()
        };
        clouds.iter().map(one).sum::<f64>() / seeds as f64
    };
    let integral = |floor: f64| e.momentum(45.0, 5.0, floor).unwrap().ejecta_kg_m_s;
    let (all, fast) = (mean_above(0.0), mean_above(0.3));
    println!("tracers {all:.1} (above 0.3 m/s {fast:.1}), integral {:.1} ({:.1})", integral(0.0), integral(0.3));
    assert!((all / integral(0.0) - 1.0).abs() < 0.03, "{all} vs {}", integral(0.0));
    // the slow ejecta, where every tracer carries its share's speed, match to 1 %
    let slow = integral(0.0) - integral(0.3);
    assert!(((all - fast) / slow - 1.0).abs() < 0.01, "{} vs {slow}", all - fast);
}

#[test]
fn launches_are_stratified_in_mass_and_follow_the_config() {
    let (e, plate) = (sci(), FlatTerrain::new(G));
    let n = 1000;
    let cloud = TracerCloud::launch(&e, &flat_site(), &plate, &config(n, 7)).unwrap();
    assert_eq!(cloud.len(), n);
    assert_eq!(cloud.mass_per_tracer_kg(), e.total_mass_kg() / n as f64);
    for (i, t) in cloud.tracers().iter().enumerate() {
        let l = t.launch();
        // tracer i's launch radius holds between i/n and (i+1)/n of the mass
        let q = e.mass_inside_kg(l.radius_m) / e.total_mass_kg();
        assert!(q >= i as f64 / n as f64 - 1e-12 && q <= (i + 1) as f64 / n as f64 + 1e-12, "{i}: {q}");
        assert!((40.0..=50.0).contains(&l.elevation_rad.to_degrees()), "{}", l.elevation_rad.to_degrees());
        assert_eq!(l.speed_m_s, e.speed_m_s(l.radius_m));
        assert!((l.velocity.norm() - l.speed_m_s).abs() <= 1e-12 * l.speed_m_s.max(1e-300));
        assert!((l.velocity.z / l.velocity.norm() - l.elevation_rad.sin()).abs() < 1e-12);
        assert_eq!(l.position.z, 1e-3);
        let horizontal = l.position.coords.xy().norm();
        assert!((horizontal - l.radius_m).abs() < 1e-12, "{horizontal} {}", l.radius_m);
        assert_eq!(t.outcome(), Outcome::InFlight);
        // it leaves when the growing crater reaches its launch radius: later the farther out
        assert_eq!(l.time_s, e.launch_clock().time_at_s(l.radius_m));
        assert_eq!(t.time_s(), l.time_s);
        if i > 0 {
            assert!(l.time_s > cloud.tracers()[i - 1].launch().time_s, "{i}");
        }
    }
    // at the impact every tracer is still waiting for the crater to reach it
    let tally = cloud.tally();
    assert_eq!((tally.pending.count, tally.in_flight.count), (n, 0));
    assert_eq!(cloud.in_flight().count(), 0);
    assert!((tally.total_mass_kg() - e.total_mass_kg()).abs() <= 1e-12 * e.total_mass_kg());
}

#[test]
fn same_seed_same_bits_other_seed_other_launches() {
    let (e, plate) = (sci(), FlatTerrain::new(G));
    let run = |seed| {
        let mut c = TracerCloud::launch(&e, &flat_site(), &plate, &config(300, seed)).unwrap();
        c.run_to_completion(&plate, 1e5).unwrap();
        c
    };
    let (a, b, other) = (run(3), run(3), run(4));
    assert_eq!(a, b);
    let bits = |c: &TracerCloud| -> Vec<u64> {
        c.tracers()
            .iter()
            .flat_map(|t| {
                let (p, v) = t.state();
                [p.x, p.y, p.z, v.x, v.y, v.z, t.time_s()].map(f64::to_bits)
            })
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    let differ = a.tracers().iter().zip(other.tracers()).filter(|(x, y)| x.launch() != y.launch()).count();
    assert_eq!(differ, 300);
}

#[test]
fn slicing_time_does_not_change_the_trajectories() {
    // Each tracer steps on its own clock: 0.1 s lockstep advances give the bits of one advance.
    let (e, plate) = (sci(), FlatTerrain::new(G));
    let cfg = config(100, 11);
    let mut once = TracerCloud::launch(&e, &flat_site(), &plate, &cfg).unwrap();
    once.advance_to(&plate, 300.0).unwrap();
    let mut sliced = TracerCloud::launch(&e, &flat_site(), &plate, &cfg).unwrap();
    for k in 1..=3000 {
        sliced.advance_to(&plate, k as f64 * 0.1).unwrap();
    }
    for (a, b) in once.tracers().iter().zip(sliced.tracers()) {
        assert_eq!(a.state(), b.state());
        assert_eq!(a.outcome(), b.outcome());
    }
    // rendering positions are at the cloud's time, on the last step's path
    for (i, p) in sliced.in_flight() {
        let t = &sliced.tracers()[i];
        assert!(t.time_s() >= 300.0 && p.z >= 0.0, "{i} {p:?}");
    }
}

#[test]
fn bad_config_and_inputs_name_the_value() {
    let (e, plate, site) = (sci(), FlatTerrain::new(G), flat_site());
    let launch = |c: TracerConfig| TracerCloud::launch(&e, &site, &plate, &c).unwrap_err().to_string();
    let base = TracerConfig::default();
    assert_eq!(
        launch(TracerConfig { count: 0, ..base }),
        "tracer count = 0 is out of range (allowed: 1 <= count <= 10000000)"
    );
    assert_eq!(
        launch(TracerConfig { angle_deg: 90.0, ..base }),
        "launch angle (deg) = 90 is out of range (allowed: 0 < x < 90)"
    );
    assert!(launch(TracerConfig { angle_deg: 0.0, ..base }).contains("launch angle (deg) = 0"));
    assert!(launch(TracerConfig { angle_deg: f64::NAN, ..base }).contains("launch angle (deg) = NaN"));
    assert_eq!(
        launch(TracerConfig { angle_deg: 87.0, ..base }),
        "launch angle 87 deg +- scatter 5 deg leaves 0 < angle < 90 deg"
    );
    assert!(launch(TracerConfig { ground_fraction: 1.0, ..base }).contains("ground fraction = 1"));
    assert!(launch(TracerConfig { lost_radius_factor: 5.0, ..base }).contains("lost radius factor = 5"));
    let e_bad = LaunchSite::new(Point3::origin(), Vector3::x(), Vector3::x(), Vector3::z()).unwrap_err();
    assert!(matches!(e_bad, ImpactError::BadSite { .. }), "{e_bad}");
    let mut cloud = TracerCloud::launch(&e, &site, &plate, &config(10, 0)).unwrap();
    cloud.advance_to(&plate, 1.0).unwrap();
    assert_eq!(cloud.advance_to(&plate, 0.5).unwrap_err(), ImpactError::BadTime { to_s: 0.5, now_s: 1.0 });
    assert!(cloud.advance_to(&plate, f64::INFINITY).unwrap_err().to_string().contains("must be finite"));
}
