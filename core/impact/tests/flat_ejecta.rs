//! SCI ejecta on flat ground: the integrated tracers against the flat-ground ballistic formula
//! from the same launches, against the scaling-law reading of `crater.rs`, and the blanket their
//! landings lay against the formula's and McGetchin et al.'s (1973).

use hopswarm_impact::{
    crater, material, Ejecta, FluenceKernel, Impactor, LaunchSite, Outcome, TracerCloud, TracerConfig,
};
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
    let left = cloud.run_to_completion(&plate, 1e6).unwrap();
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
    the_landed_tracers_lay_the_blanket_of_the_formula_and_of_mcgetchin(&e, &cloud, &config);
}

/// The blanket's areal mass at `r` on flat ground from the launches' distribution itself: eq 4's
/// mass over 4000 log cells of launch radius times 41 elevations uniform in 45 +- 5 deg, each at
/// its ballistic range, binned over `r +- 5 %`.
fn formula_blanket_kg_m2(e: &Ejecta, r: f64, lift_m: f64) -> f64 {
    let (lo, hi) = e.launch_range_m();
    let (n, m) = (4000, 41);
    let (lo_r, hi_r) = (0.95 * r, 1.05 * r);
    let mut mass = 0.0;
    for i in 0..n {
        let x0 = lo * (hi / lo).powf(i as f64 / n as f64);
        let x1 = lo * (hi / lo).powf((i + 1) as f64 / n as f64);
        let x = (x0 * x1).sqrt();
        let dm = (e.mass_inside_kg(x1) - e.mass_inside_kg(x0)) / m as f64;
        for j in 0..m {
            let th = (40.0 + 10.0 * j as f64 / (m - 1) as f64).to_radians();
            let at = x + ballistic_range(e.speed_m_s(x), th, lift_m);
            if (lo_r..hi_r).contains(&at) {
                mass += dm;
            }
        }
    }
    mass / (std::f64::consts::PI * (hi_r * hi_r - lo_r * lo_r))
}

/// The deposit the landed tracers leave ([`FluenceKernel`], a fifth of the range) at 16 points
/// around each of 2, 3, 4 and 5 crater radii, against the formula's blanket and against the
/// empirical thinning of ejecta blankets, thickness `t = 0.14 R^0.74 (r/R)^-3.0` (McGetchin,
/// Settle & Head 1973, EPSL 20, 226-236, fitted to lunar, explosion and laboratory craters; Melosh
/// 1989, Impact Cratering, s. 6.3, with its exponent's spread of +- 0.5).
fn the_landed_tracers_lay_the_blanket_of_the_formula_and_of_mcgetchin(
    e: &Ejecta,
    cloud: &TracerCloud,
    config: &TracerConfig,
) {
    let r = e.crater.radius_m;
    let kernel = FluenceKernel { site: Point3::origin(), fraction: 0.2, min_range_m: r };
    let mass = cloud.mass_per_tracer_kg();
    let rho = e.crater.target_density_kg_m3;
    let mut got = Vec::new();
    for k in [2.0, 3.0, 4.0, 5.0] {
        let mut sum = 0.0;
        for a in 0..16 {
            let az = std::f64::consts::TAU * a as f64 / 16.0;
            let p = Point3::new(k * r * az.cos(), k * r * az.sin(), 0.0);
            for t in cloud.tracers() {
                if let Outcome::Landed { point, .. } = t.outcome() {
                    sum += kernel.deposit_at(&p, &point, &t.state().1, &Vector3::z(), mass).ground_kg_m2;
                }
            }
        }
        let deposit = sum / 16.0;
        let formula = formula_blanket_kg_m2(e, k * r, config.lift_m);
        let mcgetchin = 0.14 * r.powf(0.74) * k.powf(-3.0) * rho;
        eprintln!(
            "blanket at {k} R: tracers {deposit:.3} kg/m^2, formula {formula:.3}, McGetchin {mcgetchin:.3} \
             (ratio {:.2})",
            deposit / mcgetchin
        );
        // about 60 (at 2 R) to 20 (at 5 R) tracers in each point's kernel, 16 points: a few per
        // cent of noise, and the kernel's bias on an r^-3 profile is about 3 %: held to 15 %
        assert!((deposit / formula - 1.0).abs() < 0.15, "{k} R: {deposit} vs {formula}");
        // the model's blanket is 0.3-0.4 of McGetchin's amplitude (its bulk density is the
        // target's, and the fit's craters are kilometres to metres across in 1 g): an order check
        assert!((0.25..4.0).contains(&(deposit / mcgetchin)), "{k} R: {deposit} vs McGetchin {mcgetchin}");
        got.push((k, deposit));
    }
    let slope = (got[3].1 / got[0].1).ln() / (got[3].0 / got[0].0).ln();
    eprintln!("blanket thinning between 2 R and 5 R: r^{slope:.2}");
    assert!((slope + 3.0).abs() <= 0.5, "{slope}");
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
    assert_eq!(cloud.run_to_completion(&plate, 1e6).unwrap(), 0);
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
