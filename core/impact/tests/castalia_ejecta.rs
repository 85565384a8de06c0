//! SCI ejecta on Castalia (exact polyhedron gravity, 4.07 h spin): every tracer ends, mass is
//! conserved, the integrator keeps the Jacobi integral, fast tracers escape and slow ones land
//! near the site.

use std::sync::Arc;

use hopswarm_asteroid::{Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_impact::{crater, material, Ejecta, Impactor, LaunchSite, Outcome, TracerCloud, TracerConfig};
use hopswarm_terrain::{
    load_castalia_text, MeshTerrain, SiteFrame, Terrain, CASTALIA_DENSITY_KG_M3, CASTALIA_SOURCE,
    CASTALIA_SPIN_PERIOD_S,
};
use nalgebra::{Point3, Vector3};

fn castalia() -> MeshTerrain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path} ({e}): {CASTALIA_SOURCE}"));
    let mesh = load_castalia_text(&text, 1000.0).unwrap();
    let g = Arc::new(Polyhedron::new(&mesh, CASTALIA_DENSITY_KG_M3, GRAVITATIONAL_CONSTANT).unwrap());
    MeshTerrain::new(mesh, g, CASTALIA_SPIN_PERIOD_S).unwrap()
}

/// The Jacobi integral `v^2/2 - U - |w x p|^2/2` (conserved in the rotating frame).
fn jacobi(t: &MeshTerrain, p: &Point3<f64>, v: &Vector3<f64>) -> f64 {
    0.5 * v.norm_squared() - t.gravity(p).potential - 0.5 * t.spin().cross(&p.coords).norm_squared()
}

/// Simulated time allowed: 2 days. At this site (seed 1, 500 tracers) the last tracer ends after
/// 73,229 s (20.3 h; with 300 and 1000 tracers the last ends after 8.3 and 7.7 h). At other sites
/// tried (the tips of the lobes, where the effective gravity is lower) single tracers stay in
/// quasi-orbits for 1.5-8 days or more: this bound holds for this site and seed.
const MAX_TIME_S: f64 = 2.0 * 86400.0;

/// Where a body launched from `p0` at `v0` under uniform `g` with Coriolis `-omega x v` (constant
/// `omega` = twice the spin) comes down through height `rise` above `p0` along `up`: the
/// closed-form solution (drift velocity `-k x g_perp / |omega|`, the rest turning at `-omega`),
/// its last crossing of that height found by a scan and bisection.
fn uniform_field_hop(
    p0: Point3<f64>,
    v0: Vector3<f64>,
    g: Vector3<f64>,
    omega: Vector3<f64>,
    up: Vector3<f64>,
    rise: f64,
) -> Point3<f64> {
    let w = omega.norm();
    if w == 0.0 {
        return uniform_field_hop_no_spin(p0, v0, g, up, rise);
    }
    let k = omega / w;
    let (g_par, g_perp) = (k * k.dot(&g), g - k * k.dot(&g));
    let drift = -k.cross(&g_perp) / w;
    let u = v0 - drift;
    let (u_par, u_perp) = (k * k.dot(&u), u - k * k.dot(&u));
    let at = |t: f64| {
        let (s, c) = (w * t).sin_cos();
        p0 + drift * t + g_par * (0.5 * t * t) + u_par * t + u_perp * (s / w) - k.cross(&u_perp) * ((1.0 - c) / w)
    };
    let height = |t: f64| (at(t) - p0).dot(&up) - rise;
    let flight = 4.0 * v0.norm() / g.norm() + 100.0;
    let n = 10_000;
    let mut last_above = 0.0;
    for i in 1..=n {
        let t = flight * i as f64 / n as f64;
        if height(t) > 0.0 {
            last_above = t;
        }
    }
    let (mut lo, mut hi) = (last_above, last_above + flight / n as f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if height(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(hi)
}

/// The same without spin: a parabola.
fn uniform_field_hop_no_spin(
    p0: Point3<f64>,
    v0: Vector3<f64>,
    g: Vector3<f64>,
    up: Vector3<f64>,
    rise: f64,
) -> Point3<f64> {
    let (vz, gz) = (v0.dot(&up), g.dot(&up));
    let t = (-vz - (vz * vz + 2.0 * gz * rise).sqrt()) / gz;
    p0 + v0 * t + g * (0.5 * t * t)
}

#[test]
fn sci_ejecta_on_castalia_end_conserve_mass_and_sort_by_speed() {
    let t = castalia();
    // A site on the body's waist (direction from the centroid), away from the lobes' tips.
    let frame = SiteFrame::new(&t, &Vector3::new(0.3, 0.8, 0.5)).unwrap();
    let site = LaunchSite::from_frame(&frame);
    let g = t.effective_gravity(&site.point).norm();
    let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
    let e = Ejecta::of(crater(imp, 1190.0, g, material("sand").unwrap()).unwrap());
    let v_esc = (2.0 * t.gravity(&site.point).potential).sqrt();
    let up = site.up.into_inner();
    let config = TracerConfig { count: 500, seed: 1, ..TracerConfig::default() };
    let mut cloud = TracerCloud::launch(&e, &site, &t, &config).unwrap();

    // Jacobi integral after 1000 s, over the tracers still in flight then.
    cloud.advance_to(&t, 1000.0).unwrap();
    let (mut worst_jacobi, mut flying) = (0.0f64, 0);
    for tr in cloud.tracers().iter().filter(|tr| tr.outcome() == Outcome::InFlight) {
        let l = tr.launch();
        let (p, v) = tr.state();
        let change = (jacobi(&t, &p, &v) - jacobi(&t, &l.position, &l.velocity)).abs();
        worst_jacobi = worst_jacobi.max(change / (0.5 * v_esc * v_esc));
        flying += 1;
    }

    let left = cloud.run_to_completion(&t, MAX_TIME_S).unwrap();
    let tally = cloud.tally();
    let last = cloud.tracers().iter().filter_map(|tr| tr.outcome().time_s()).fold(0.0, f64::max);
    let (mut fast, mut slow, mut worst_hop, mut worst_no_coriolis) = (0, 0, 0.0f64, 0.0f64);
    for tr in cloud.tracers() {
        let l = tr.launch();
        let v_inertial = (l.velocity + t.spin().cross(&l.position.coords)).norm();
        if v_inertial > 1.1 * v_esc {
            fast += 1;
            assert!(matches!(tr.outcome(), Outcome::Escaped { .. }), "{l:?}: {:?}", tr.outcome());
        }
        if l.speed_m_s < 0.1 {
            slow += 1;
            let Outcome::Landed { point, .. } = tr.outcome() else { panic!("{l:?}: {:?}", tr.outcome()) };
            // the hop's end height above its start, from the integration; where the uniform-field
            // rotating-frame solution from the launch point reaches that height on the way down,
            // horizontally, with and without the Coriolis term
            let rise = (point - l.position).dot(&up);
            let g_launch = t.effective_gravity(&l.position);
            let horizontal = |d: Vector3<f64>| d - up * d.dot(&up);
            let hop = horizontal(point - l.position).norm();
            let miss = |omega: Vector3<f64>| {
                let want = uniform_field_hop(l.position, l.velocity, g_launch, omega, up, rise);
                horizontal(point - want).norm() / hop
            };
            worst_hop = worst_hop.max(miss(2.0 * t.spin()));
            worst_no_coriolis = worst_no_coriolis.max(miss(Vector3::zeros()));
        }
    }
    eprintln!(
        "Castalia SCI, {} tracers: {tally:?}; last event {last:.0} s; {} steps; v_esc {v_esc:.3} m/s, \
         g_eff {g:.3e}; {fast} faster than 1.1 v_esc, {slow} slower than 0.1 m/s, hops off the uniform-field \
         solution by {worst_hop:.3} of their length ({worst_no_coriolis:.3} without Coriolis); Jacobi change \
         after 1000 s (x v_esc^2/2, {flying} in flight) {worst_jacobi:.2e}",
        config.count,
        cloud.total_steps(),
    );
    assert_eq!(left, 0, "{tally:?}");
    // Mass: each tracer carries total/count, so the shares add up to the total to rounding.
    let total = e.total_mass_kg();
    assert!((tally.total_mass_kg() - total).abs() <= 1e-9 * total, "{} vs {total}", tally.total_mass_kg());
    assert_eq!(tally.landed.count + tally.escaped.count, config.count);
    // Physics. Above 1.1 times the two-body escape speed sqrt(2U) of the site (inertial launch
    // speed), every tracer escapes; there are a handful (the mass above 0.6 m/s is about 1 %).
    assert!(fast >= 3, "{fast}");
    // Below 0.1 m/s relative to the ground (hops up to 55 m, most of the mass) every tracer lands,
    // where the closed-form solution in a uniform field with Coriolis (the effective gravity at
    // its launch point) puts it, given the landing height: measured within 5.6 % of the hop's
    // length (the field turns and changes over 50 m of a 500 m body), held to 10 %. Without the
    // Coriolis term the same solution misses by up to 28 %: the frame terms are integrated.
    assert!(slow > 400, "{slow}");
    assert!(worst_hop < 0.1, "{worst_hop}");
    assert!(worst_no_coriolis > 2.0 * worst_hop, "{worst_no_coriolis}");
    // Velocity Verlet keeps the Jacobi integral: measured 1.7e-5 of v_esc^2/2; held to 1e-3.
    assert!(worst_jacobi < 1e-3, "{worst_jacobi}");

    // Escapes are for good: declared at 40 instead of 10 bounds radii (and lost at 400 instead of
    // 100), the same tracers escape, later, and the others end the same way, bit for bit.
    let far = TracerConfig { escape_radius_factor: 40.0, lost_radius_factor: 400.0, ..config };
    let mut farther = TracerCloud::launch(&e, &site, &t, &far).unwrap();
    assert_eq!(farther.run_to_completion(&t, MAX_TIME_S).unwrap(), 0);
    for (a, b) in cloud.tracers().iter().zip(farther.tracers()) {
        match (a.outcome(), b.outcome()) {
            (Outcome::Escaped { time_s: ta }, Outcome::Escaped { time_s: tb }) => assert!(tb > ta),
            (x, y) => assert_eq!(x, y),
        }
    }
}

#[test]
fn castalia_landings_converge_with_the_step() {
    // Halving every step limit moves the landing points of slow tracers by little: the steps
    // chosen by default are converged: measured 4.4e-4 of the hop (with twice the steps); held
    // to 1 %.
    let t = castalia();
    let site = LaunchSite::from_frame(&SiteFrame::new(&t, &Vector3::new(0.3, 0.8, 0.5)).unwrap());
    let g = t.effective_gravity(&site.point).norm();
    let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
    let e = Ejecta::of(crater(imp, 1190.0, g, material("sand").unwrap()).unwrap());
    let coarse = TracerConfig { count: 100, seed: 3, ..TracerConfig::default() };
    let fine = TracerConfig {
        dt_max_s: 0.5 * coarse.dt_max_s,
        ground_fraction: 0.5 * coarse.ground_fraction,
        min_step_m: 0.5 * coarse.min_step_m,
        accuracy: 0.5 * coarse.accuracy,
        ..coarse
    };
    let run = |c: &TracerConfig| {
        let mut cloud = TracerCloud::launch(&e, &site, &t, c).unwrap();
        assert_eq!(cloud.run_to_completion(&t, MAX_TIME_S).unwrap(), 0);
        cloud
    };
    let (a, b) = (run(&coarse), run(&fine));
    let mut worst = 0.0f64;
    for (x, y) in a.tracers().iter().zip(b.tracers()) {
        if x.launch().speed_m_s >= 0.1 {
            continue;
        }
        let (Outcome::Landed { point: p, .. }, Outcome::Landed { point: q, .. }) = (x.outcome(), y.outcome()) else {
            panic!("{:?} {:?}", x.outcome(), y.outcome())
        };
        worst = worst.max((p - q).norm() / (p - x.launch().position).norm());
    }
    eprintln!(
        "landing moved by {worst:.2e} of the hop with half the steps ({} vs {} steps)",
        a.total_steps(),
        b.total_steps()
    );
    assert!(worst < 0.01, "{worst}");
}
