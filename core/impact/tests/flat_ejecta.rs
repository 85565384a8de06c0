//! SCI ejecta on flat ground: the integrated tracers against the flat-ground ballistic formula
//! from the same launches, and against the scaling-law reading of `crater.rs`.

use hopswarm_impact::{crater, material, Ejecta, Impactor, LaunchSite, Outcome, TracerCloud, TracerConfig};
use hopswarm_terrain::FlatTerrain;
use nalgebra::{Point3, Vector3};

const G: f64 = 1.3e-4;

/// Hayabusa2's SCI (Arakawa et al. 2020): 2 kg copper at 2 km/s into 1190 kg/m^3 sand, g 1.3e-4
/// (Watanabe et al. 2019).
fn sci() -> Ejecta {
    let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
    Ejecta::of(crater(imp, 1190.0, G, material("sand").unwrap()).unwrap())
}

/// Horizontal range of a launch at speed `v`, elevation `th`, from height `h` on flat ground.
fn ballistic_range(v: f64, th: f64, h: f64) -> f64 {
    let (vh, vz) = (v * th.cos(), v * th.sin());
    vh * (vz + (vz * vz + 2.0 * G * h).sqrt()) / G
}

#[test]
fn integrated_flat_ground_ejecta_match_the_ballistic_formula() {
    let e = sci();
    let r = e.crater.radius_m;
    let plate = FlatTerrain::new(G);
    let site = LaunchSite::new(Point3::origin(), Vector3::x(), Vector3::y(), Vector3::z()).unwrap();
    // Tracers leaving 10 R horizontally are counted as escaped (they land beyond 5 R: on flat
    // ground without spin the horizontal distance from the site only grows).
    let config = TracerConfig { count: 20_000, seed: 2024, max_range_m: 10.0 * r, ..TracerConfig::default() };
    let mut cloud = TracerCloud::launch(&e, &site, &plate, &config).unwrap();
    let left = cloud.run_to_completion(&plate, 1e6, &[]).unwrap();
    assert_eq!(left, 0);

    let mass = cloud.mass_per_tracer_kg();
    let (mut beyond, mut predicted, mut worst) = (0.0, 0.0, 0.0f64);
    let mut landed = 0;
    for t in cloud.tracers() {
        let l = t.launch();
        let h = config.lift_m;
        let want = l.radius_m + ballistic_range(l.speed_m_s, l.elevation_rad, h);
        if want > 5.0 * r {
            predicted += mass;
        }
        match t.outcome() {
            Outcome::Escaped { .. } => beyond += mass,
            Outcome::Landed { point, .. } => {
                landed += 1;
                let got = point.coords.xy().norm();
                if got > 5.0 * r {
                    beyond += mass;
                }
                worst = worst.max((got - want).abs());
                assert!(point.z.abs() < 1e-9, "{point:?}");
            }
            other => panic!("{other:?}"),
        }
    }
    let total = e.total_mass_kg();
    let (f_int, f_pred) = (beyond / total, predicted / total);
    eprintln!(
        "flat SCI, {} tracers: beyond 5R integrated {:.4} %, formula on the same launches {:.4} %; \
         {landed} landed, worst landing-range error {worst:.3e} m; {} steps",
        config.count,
        100.0 * f_int,
        100.0 * f_pred,
        cloud.total_steps()
    );
    // Verlet is exact in uniform gravity, and the landing is bisected to 1e-6 m: the landing
    // points match the formula to 1e-5 m (rounding over a few hundred steps), and so the fractions
    // agree to one tracer's share (5e-5 here) at most; held to 0.5 points as asked.
    assert!(worst < 1e-5, "{worst}");
    assert!((f_int - f_pred).abs() < 0.005, "{f_int} vs {f_pred}");
    // crater.rs's test reads 8.5 % at exactly 45 deg; the +- 5 deg scatter shortens the mean
    // range by about 1 % (mean of sin 2 theta), so this is a little lower: held to 1 point.
    assert!((f_int - 0.085).abs() < 0.01, "{f_int}");
}

#[test]
fn at_exactly_45_degrees_tracers_land_at_x_plus_v_squared_over_g() {
    let e = sci();
    let r = e.crater.radius_m;
    let plate = FlatTerrain::new(G);
    let site = LaunchSite::new(Point3::origin(), Vector3::x(), Vector3::y(), Vector3::z()).unwrap();
    let config =
        TracerConfig { count: 5000, seed: 9, angle_scatter_deg: 0.0, max_range_m: 10.0 * r, ..TracerConfig::default() };
    let mut cloud = TracerCloud::launch(&e, &site, &plate, &config).unwrap();
    assert_eq!(cloud.run_to_completion(&plate, 1e6, &[]).unwrap(), 0);
    let (mut worst, mut beyond) = (0.0f64, 0usize);
    for t in cloud.tracers() {
        let l = t.launch();
        match t.outcome() {
            Outcome::Landed { point, .. } => {
                let want = l.radius_m + l.speed_m_s * l.speed_m_s / G;
                worst = worst.max((point.coords.xy().norm() - want).abs());
                beyond += usize::from(point.coords.xy().norm() > 5.0 * r);
            }
            Outcome::Escaped { .. } => beyond += 1,
            other => panic!("{other:?}"),
        }
    }
    let fraction = beyond as f64 / config.count as f64;
    eprintln!("45 deg: worst |landing - (x + v^2/g)| {worst:.3e} m, beyond 5R {:.3} %", 100.0 * fraction);
    // The formula launches from the ground, the tracers from 1 mm above it: at 45 deg that adds
    // at most the lift (d range / d height = cot 45 deg = 1 at landing), so 1 mm plus rounding.
    assert!(worst < 1.001e-3, "{worst}");
    // crater.rs: 8.5 % by the same reading (midpoint quadrature in x); the stratified tracers
    // sample it with an error of about one tracer's share: held to 0.2 points.
    assert!((fraction - 0.085).abs() < 0.002, "{fraction}");
}
