//! Micro-benchmark of the exact Castalia gravity (not a test): evaluations per second of
//! `Polyhedron::eval` (potential, acceleration and tensor) and `Polyhedron::accel_potential`
//! over 10,000 seeded points 0-100 m above the surface, one thread, best of 5 runs; then the
//! same for `FastField::accel_potential` (default parameters; its build time, size and error on
//! these points are printed too) and its ratio to `accel_potential` measured in the same run.
//!
//! Run: `cargo bench -p hopswarm-asteroid --bench gravity`. When the repository's venv exists, the
//! baseline is measured in the same run: ESA's polyhedral-gravity through
//! `tests/python/check_gravity_esa.py --bench 2000` (the same kind of points; ESA always computes
//! the tensor too, so the ratio is taken against `eval`). Set `HOPSWARM_BENCH_NO_ESA=1` to skip it.

use std::hint::black_box;
use std::time::Instant;

use hopswarm_asteroid::{parse_obj, FastField, FastFieldParams, Mesh, Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_rng::SplitMix64;

const POINTS: usize = 10_000;
const RUNS: usize = 5;

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {path} ({e}): see data/castalia/README.md"));
    let mesh = parse_obj(&text, 1000.0).expect("valid mesh");
    let body = Polyhedron::new(&mesh, 2100.0, GRAVITATIONAL_CONSTANT).unwrap();
    let points = near_surface_points(&mesh, POINTS, 0x5eed);
    let (faces, edges) = body.size();
    println!("castalia: {faces} faces, {edges} edges; {POINTS} points 0-100 m above the surface; best of {RUNS}");

    let eval = best_rate(&points, |p| {
        let s = body.eval(p);
        s.potential + s.accel[0] + s.gradient[0][0]
    });
    let accel = best_rate(&points, |p| {
        let (u, a) = body.accel_potential(p);
        u + a[0]
    });
    println!("eval (potential + acceleration + tensor): {eval:>9.0} evaluations/s ({:.1} us each)", 1e6 / eval);
    println!("accel_potential (no tensor):              {accel:>9.0} evaluations/s ({:.1} us each)", 1e6 / accel);
    let start = Instant::now();
    let fast = FastField::build(&body, &mesh, &FastFieldParams::default()).unwrap();
    let build_s = start.elapsed().as_secs_f64();
    let bytes = fast.to_bytes().len();
    let stats = fast.stats();
    let (mut max_err, mut sum_err) = (0.0f64, 0.0);
    for &p in &points {
        let (_, a) = fast.accel_potential(p);
        let (_, e) = body.accel_potential(p);
        let d = [a[0] - e[0], a[1] - e[1], a[2] - e[2]];
        let err = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        max_err = max_err.max(err);
        sum_err += err;
    }
    println!(
        "fast field: built in {build_s:.1} s ({} threads), {} cells, {} nodes, {:.1} near faces per cell (max {}), {:.1} MB",
        rayon_threads(),
        stats.cells,
        stats.nodes,
        stats.near_faces_mean,
        stats.near_faces_max,
        bytes as f64 / 1e6
    );
    println!(
        "fast field error on these points: max {max_err:.2e}, mean {:.2e} (|a_fast - a| / |a|)",
        sum_err / POINTS as f64
    );
    let fast_rate = best_rate(&points, |p| {
        let (u, a) = fast.accel_potential(p);
        u + a[0]
    });
    // the same points again in a walk order: each point evaluated 10 times, moving 1 mm each time
    // (a lander's consecutive steps stay in one cell)
    let walk: Vec<[f64; 3]> =
        points.iter().flat_map(|&p| (0..10).map(move |k| [p[0] + 1e-3 * k as f64, p[1], p[2]])).collect();
    let walk_rate = best_rate(&walk, |p| {
        let (u, a) = fast.accel_potential(p);
        u + a[0]
    });
    println!(
        "FastField::accel_potential, random order:   {fast_rate:>9.0} evaluations/s ({:.2} us each)",
        1e6 / fast_rate
    );
    println!(
        "FastField::accel_potential, walk order:     {walk_rate:>9.0} evaluations/s ({:.2} us each)",
        1e6 / walk_rate
    );
    println!(
        "ratio fast / exact accel_potential: {:.0}x (random order), {:.0}x (walk order)",
        fast_rate / accel,
        walk_rate / accel
    );
    match esa_rate() {
        Some((line, esa)) => {
            println!("{line}");
            println!("ratio eval / ESA: {:.1}x; accel_potential / ESA: {:.1}x", eval / esa, accel / esa);
        }
        None => println!("ESA baseline skipped (no .venv, HOPSWARM_BENCH_NO_ESA set, or the script failed)"),
    }
}

/// ESA's evaluations per second from `check_gravity_esa.py --bench 2000`, with its report line.
fn esa_rate() -> Option<(String, f64)> {
    if std::env::var_os("HOPSWARM_BENCH_NO_ESA").is_some() {
        return None;
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::process::Command::new(root.join(".venv/bin/python"))
        .arg(root.join("tests/python/check_gravity_esa.py"))
        .args(["--bench", "2000"])
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!("{}", String::from_utf8_lossy(&out.stderr));
        return None;
    }
    let line = String::from_utf8_lossy(&out.stdout).trim().to_owned();
    let rate = line.split(" evaluations/s").next()?.rsplit(' ').next()?.parse().ok()?;
    Some((line, rate))
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn best_rate(points: &[[f64; 3]], f: impl Fn([f64; 3]) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..RUNS {
        let start = Instant::now();
        let mut sink = 0.0;
        for &p in points {
            sink += f(black_box(p));
        }
        black_box(sink);
        best = best.min(start.elapsed().as_secs_f64());
    }
    points.len() as f64 / best
}

/// Points at a uniform random height 0-100 m along the outward normal above a random point of a
/// random face (area-weighted), from a fixed SplitMix64 stream.
pub fn near_surface_points(mesh: &Mesh, n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = SplitMix64(seed);
    let areas: Vec<f64> = (0..mesh.faces().len()).map(|f| area(mesh.triangle(f))).collect();
    let total: f64 = areas.iter().sum();
    let mut cumulative = Vec::with_capacity(areas.len());
    let mut acc = 0.0;
    for a in &areas {
        acc += a / total;
        cumulative.push(acc);
    }
    (0..n)
        .map(|_| {
            let x = rng.unit();
            let f = cumulative.partition_point(|&c| c < x).min(areas.len() - 1);
            let [a, b, c] = mesh.triangle(f);
            let (mut s, mut t) = (rng.unit(), rng.unit());
            if s + t > 1.0 {
                (s, t) = (1.0 - s, 1.0 - t);
            }
            let normal = unit_normal([a, b, c]);
            let h = 100.0 * rng.unit();
            std::array::from_fn(|k| a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]) + h * normal[k])
        })
        .collect()
}

fn cross_ab(t: [[f64; 3]; 3]) -> [f64; 3] {
    let u: [f64; 3] = std::array::from_fn(|k| t[1][k] - t[0][k]);
    let v: [f64; 3] = std::array::from_fn(|k| t[2][k] - t[0][k]);
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

fn area(t: [[f64; 3]; 3]) -> f64 {
    let c = cross_ab(t);
    0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
}

fn unit_normal(t: [[f64; 3]; 3]) -> [f64; 3] {
    let c = cross_ab(t);
    let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    c.map(|x| x / n)
}
