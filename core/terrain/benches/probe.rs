//! Surface-query throughput of `MeshTerrain` on Castalia (4092 faces) and the two-lobed body
//! (4096 faces), one thread, against brute force over every face measured in the same run.
//!
//! Run: `cargo bench -p hopswarm-terrain --bench probe` (needs data/castalia for
//! Castalia; the two-lobed body is built in).

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use hopswarm_asteroid::{Mesh, Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_terrain::{
    load_castalia_text, two_lobed_mesh, Boulders, MeshTerrain, Scatter, SiteFrame, SplitMix64, Terrain,
    CASTALIA_DENSITY_KG_M3, CASTALIA_SOURCE, CASTALIA_SPIN_PERIOD_S,
};
use nalgebra::{Point3, Unit, Vector3};

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    match std::fs::read_to_string(path) {
        Ok(text) => run("castalia", load_castalia_text(&text, 1000.0).unwrap()),
        Err(e) => eprintln!("skipping Castalia: cannot read {path} ({e}): {CASTALIA_SOURCE}"),
    }
    run("two-lobed", two_lobed_mesh());
}

fn run(name: &str, mesh: Mesh) {
    let g = Arc::new(Polyhedron::new(&mesh, CASTALIA_DENSITY_KG_M3, GRAVITATIONAL_CONSTANT).unwrap());
    let t0 = Instant::now();
    let bare = MeshTerrain::new(mesh.clone(), g, CASTALIA_SPIN_PERIOD_S).unwrap();
    let build_ms = t0.elapsed().as_secs_f64() * 1e3;
    let site = SiteFrame::new(&bare, &Vector3::new(0.3, 0.8, 0.5)).unwrap();
    let spec = Scatter {
        around: site.origin(),
        radius_m: 60.0,
        count: 40,
        radius_min_m: 0.5,
        radius_max_m: 3.0,
        sink_fraction: 0.3,
        seed: 1,
    };
    let boulders = Boulders::scatter(&bare, &spec).unwrap();
    let rocky = bare.clone().with_boulders(boulders);
    println!("{name}: {} faces, terrain built in {build_ms:.1} ms", mesh.faces().len());

    let mut rng = SplitMix64(2024);
    let surface: Vec<Point3<f64>> = (0..20_000).map(|_| random_surface_point(&mesh, &mut rng)).collect();
    let near: Vec<Point3<f64>> = surface.iter().map(|p| p + dir(&mut rng) * rng.range(-0.5, 0.5)).collect();
    let above: Vec<Point3<f64>> =
        surface.iter().map(|p| p + (p - bare.centroid()).normalize() * rng.range(100.0, 300.0)).collect();
    let shell: Vec<Point3<f64>> =
        surface.iter().map(|p| p + (p - bare.centroid()).normalize() * rng.range(2.0, 10.0)).collect();
    let far: Vec<Point3<f64>> = (0..20_000).map(|_| Point3::from(dir(&mut rng) * 5000.0)).collect();
    let patch: Vec<Point3<f64>> = (0..20_000)
        .map(|_| site.from_map([rng.range(-60.0, 60.0), rng.range(-60.0, 60.0)], rng.range(0.0, 1.0)))
        .collect();

    let brute = bench(&near[..200], |p| brute_force(&mesh, p));
    let near_rate = bench(&near, |p| bare.probe(p, 1.0).map_or(0.0, |s| s.distance_m));
    println!("  probe within 0.5 m of the surface (max_dist 1 m):  {near_rate:>12.0} /s");
    println!(
        "  brute force over every face (baseline):          {brute:>12.0} /s   (probe is {:.0}x faster)",
        near_rate / brute
    );
    let r = bench(&near, |p| bare.probe(p, f64::INFINITY).map_or(0.0, |s| s.distance_m));
    println!("  same points, no distance limit:                  {r:>12.0} /s");
    let r = bench(&above, |p| bare.probe(p, 1.0).map_or(0.0, |s| s.distance_m));
    println!("  100-300 m above the surface, max_dist 1 m:       {r:>12.0} /s");
    let r = bench(&shell, |p| bare.probe(p, 1.0).map_or(0.0, |s| s.distance_m));
    println!("  2-10 m above the surface, max_dist 1 m:          {r:>12.0} /s");
    let r = bench(&far, |p| bare.probe(p, 1.0).map_or(0.0, |s| s.distance_m));
    println!("  5 km out (bounding-box reject):                  {r:>12.0} /s");
    let r = bench(&patch, |p| rocky.probe(p, 1.0).map_or(0.0, |s| s.distance_m));
    println!("  0-1 m over a patch with 40 boulders:             {r:>12.0} /s");
    let down: Vec<(Point3<f64>, Unit<Vector3<f64>>)> = surface
        .iter()
        .map(|p| {
            let up = (p - bare.centroid()).normalize();
            (p + up * 50.0, Unit::new_normalize(-up))
        })
        .collect();
    let r = bench(&down, |(o, d)| bare.surface_along(o, d, 1e4).map_or(0.0, |h| h.distance_m));
    println!("  ray cast down from 50 m (surface_along):         {r:>12.0} /s");
}

/// Queries per second of `f` over `items` (best of 3 passes).
fn bench<T>(items: &[T], mut f: impl FnMut(&T) -> f64) -> f64 {
    let mut best = 0.0f64;
    for _ in 0..3 {
        let t = Instant::now();
        let mut sum = 0.0;
        for x in items {
            sum += f(black_box(x));
        }
        black_box(sum);
        best = best.max(items.len() as f64 / t.elapsed().as_secs_f64());
    }
    best
}

fn brute_force(mesh: &Mesh, p: &Point3<f64>) -> f64 {
    let mut best = f64::INFINITY;
    for f in 0..mesh.faces().len() {
        let [a, b, c] = mesh.triangle(f).map(|v| Point3::new(v[0], v[1], v[2]));
        let tri = parry3d_f64::shape::Triangle::new(a, b, c);
        use parry3d_f64::query::PointQuery;
        best = best.min(tri.distance_to_local_point(p, false));
    }
    best
}

fn dir(rng: &mut SplitMix64) -> Vector3<f64> {
    let z = rng.range(-1.0, 1.0);
    let phi = rng.range(0.0, std::f64::consts::TAU);
    let s = (1.0 - z * z).sqrt();
    Vector3::new(s * phi.cos(), s * phi.sin(), z)
}

fn random_surface_point(mesh: &Mesh, rng: &mut SplitMix64) -> Point3<f64> {
    let f = (rng.next_u64() % mesh.faces().len() as u64) as usize;
    let [a, b, c] = mesh.triangle(f).map(|v| Point3::new(v[0], v[1], v[2]));
    let (mut s, mut t) = (rng.unit(), rng.unit());
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    a + (b - a) * s + (c - a) * t
}
