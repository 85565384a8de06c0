//! Tracer-steps per second (not a test; no criterion, like the workspace's other benches:
//! `std::time::Instant`, best of 3 runs), for the SCI ejecta:
//!
//! - `flat`: 20,000 tracers on the plate at g = 1.3e-4 to completion (leaving at 10 R);
//! - `castalia exact`: 300 tracers at a waist site of Castalia with the exact polyhedron gravity,
//!   the first 2,000 s after the impact (the ejecta curtain's busiest part: many tracers near the
//!   ground);
//! - `castalia fast`: the same with the fast field (default parameters; built here, 15-25 s).
//!
//! Each on one thread and on the default rayon pool. The baseline, measured in the same run, is
//! the floor of a step: one gravity evaluation and one surface probe at the same kind of points
//! (the tracers' own positions), one thread; the ratio says what the stepping itself costs.
//!
//! Run: `cargo bench -p hopswarm-impact --bench tracers` (needs data/castalia).

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use hopswarm_asteroid::{FastField, FastFieldParams, GravityField, Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_impact::{crater, material, Ejecta, Impactor, LaunchSite, TracerCloud, TracerConfig};
use hopswarm_terrain::{
    load_castalia_text, FlatTerrain, MeshTerrain, SiteFrame, Terrain, CASTALIA_DENSITY_KG_M3, CASTALIA_SPIN_PERIOD_S,
};
use nalgebra::{Point3, Vector3};

const RUNS: usize = 3;

fn sci(g: f64) -> Ejecta {
    let imp = Impactor { mass_kg: 2.0, speed_m_s: 2000.0, density_kg_m3: 8960.0 };
    Ejecta::of(crater(imp, 1190.0, g, material("sand").unwrap()).unwrap())
}

/// Best steps/s over RUNS of `run` (which returns the steps it took), on `threads` threads.
fn best<F: Fn() -> u64 + Sync + Send>(threads: usize, run: F) -> (f64, u64) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let mut best = (0.0f64, 0);
    for _ in 0..RUNS {
        let start = Instant::now();
        let steps = pool.install(&run);
        let rate = steps as f64 / start.elapsed().as_secs_f64();
        if rate > best.0 {
            best = (rate, steps);
        }
    }
    best
}

/// Gravity evaluations plus probes per second at `points`, one thread, best of RUNS.
fn floor<T: Terrain>(terrain: &T, points: &[Point3<f64>]) -> f64 {
    let mut best = 0.0f64;
    for _ in 0..RUNS {
        let start = Instant::now();
        let mut sum = 0.0;
        for p in points {
            sum += terrain.gravity(p).accel.x + terrain.probe(p, 1.0).map_or(0.0, |s| s.distance_m);
        }
        black_box(sum);
        best = best.max(points.len() as f64 / start.elapsed().as_secs_f64());
    }
    best
}

fn report<T: Terrain>(name: &str, terrain: &T, site: &LaunchSite, e: &Ejecta, config: &TracerConfig, until_s: f64) {
    let run = || {
        let mut cloud = TracerCloud::launch(e, site, terrain, config).unwrap();
        cloud.advance_to(terrain, until_s).unwrap();
        cloud.total_steps()
    };
    // The baseline's points: the tracers' positions at ten times of the same run.
    let mut cloud = TracerCloud::launch(e, site, terrain, config).unwrap();
    let mut points = Vec::new();
    for k in 1..=10 {
        cloud.advance_to(terrain, until_s.min(3000.0) * k as f64 / 10.0).unwrap();
        points.extend(cloud.tracers().iter().map(|t| t.state().0));
    }
    points.truncate(20_000);
    let base = floor(terrain, &points);
    let (one, steps) = best(1, run);
    let threads = rayon::current_num_threads();
    let (all, _) = best(threads, run);
    println!(
        "{name:<15} {:>6} tracers, {steps:>7} steps: {one:>10.0} steps/s on 1 thread, {all:>10.0} on {threads}; \
         floor (gravity + probe) {base:>10.0} /s, a step costs {:.2}x the floor",
        config.count,
        base / one
    );
}

fn main() {
    let g = 1.3e-4;
    let e = sci(g);
    let plate = FlatTerrain::new(g);
    let site = LaunchSite::new(Point3::origin(), Vector3::x(), Vector3::y(), Vector3::z()).unwrap();
    let config = TracerConfig { count: 20_000, max_range_m: 10.0 * e.crater.radius_m, ..TracerConfig::default() };
    report("flat", &plate, &site, &e, &config, 1e6);

    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path} ({e})"));
    let mesh = load_castalia_text(&text, 1000.0).unwrap();
    let exact = Arc::new(Polyhedron::new(&mesh, CASTALIA_DENSITY_KG_M3, GRAVITATIONAL_CONSTANT).unwrap());
    let config = TracerConfig { count: 300, ..TracerConfig::default() };
    let castalia =
        |field: Arc<dyn GravityField>| MeshTerrain::new(mesh.clone(), field, CASTALIA_SPIN_PERIOD_S).unwrap();
    let t = castalia(exact.clone());
    let site = LaunchSite::from_frame(&SiteFrame::new(&t, &Vector3::new(0.3, 0.8, 0.5)).unwrap());
    let e = sci(t.effective_gravity(&site.point).norm());
    report("castalia exact", &t, &site, &e, &config, 2000.0);

    let start = Instant::now();
    let fast = Arc::new(FastField::build(&exact, &mesh, &FastFieldParams::default()).unwrap());
    println!("(fast field built in {:.1} s)", start.elapsed().as_secs_f64());
    report("castalia fast", &castalia(fast), &site, &e, &config, 2000.0);
}
