//! Shared helpers for the behaviour tests: Castalia from the repository's data folder, terrains,
//! brute-force geometry to check the fast queries against.
#![allow(dead_code)]

use std::sync::{Arc, OnceLock};

use hopswarm_asteroid::{Mesh, Polyhedron, GRAVITATIONAL_CONSTANT};
use hopswarm_terrain::{load_castalia_text, MeshTerrain, CASTALIA_DENSITY_KG_M3, CASTALIA_SOURCE};
use nalgebra::{Point3, Vector3};

pub use hopswarm_terrain::SplitMix64;

/// Castalia's OBJ text from `<repo>/data/castalia/castalia.obj`.
pub fn castalia_text() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/castalia/castalia.obj");
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path} ({e}): {CASTALIA_SOURCE}"))
}

/// Castalia in metres (the file is in km), parsed once per test binary.
pub fn castalia_mesh() -> Mesh {
    static MESH: OnceLock<Mesh> = OnceLock::new();
    MESH.get_or_init(|| load_castalia_text(&castalia_text(), 1000.0).expect("castalia.obj is valid")).clone()
}

/// Exact gravity of `mesh` at Castalia's density.
pub fn exact_gravity(mesh: &Mesh) -> Arc<Polyhedron> {
    Arc::new(Polyhedron::new(mesh, CASTALIA_DENSITY_KG_M3, GRAVITATIONAL_CONSTANT).unwrap())
}

/// Castalia with exact gravity at 2100 kg/m^3 and the given spin period.
pub fn castalia_terrain(period_s: f64) -> MeshTerrain {
    let mesh = castalia_mesh();
    let g = exact_gravity(&mesh);
    MeshTerrain::new(mesh, g, period_s).unwrap()
}

pub fn p3(a: [f64; 3]) -> Point3<f64> {
    Point3::new(a[0], a[1], a[2])
}

pub fn triangle(mesh: &Mesh, f: usize) -> [Point3<f64>; 3] {
    mesh.triangle(f).map(p3)
}

pub fn face_normal(mesh: &Mesh, f: usize) -> Vector3<f64> {
    let [a, b, c] = triangle(mesh, f);
    (b - a).cross(&(c - a)).normalize()
}

pub fn face_centroid(mesh: &Mesh, f: usize) -> Point3<f64> {
    let [a, b, c] = triangle(mesh, f);
    Point3::from((a.coords + b.coords + c.coords) / 3.0)
}

/// Closest point on triangle `abc` to `p` (Ericson, Real-Time Collision Detection, 5.1.5).
pub fn closest_on_triangle(p: &Point3<f64>, [a, b, c]: [Point3<f64>; 3]) -> Point3<f64> {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Unsigned distance from `p` to the mesh by brute force over every face.
pub fn brute_distance(mesh: &Mesh, p: &Point3<f64>) -> f64 {
    (0..mesh.faces().len())
        .map(|f| (p - closest_on_triangle(p, triangle(mesh, f))).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Generalised winding number of the closed mesh around `p` (1 inside, 0 outside), from the
/// solid angles of the faces (Van Oosterom & Strackee 1983).
pub fn winding_number(mesh: &Mesh, p: &Point3<f64>) -> f64 {
    let mut total = 0.0;
    for f in 0..mesh.faces().len() {
        let [a, b, c] = triangle(mesh, f).map(|v| v - p);
        let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
        let num = a.dot(&b.cross(&c));
        let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
        total += 2.0 * num.atan2(den);
    }
    total / (4.0 * std::f64::consts::PI)
}

/// A uniformly random point on a random face (area-weighted) and that face's index.
pub fn surface_point(mesh: &Mesh, rng: &mut SplitMix64) -> (Point3<f64>, usize) {
    let areas: Vec<f64> = (0..mesh.faces().len())
        .map(|f| {
            let [a, b, c] = triangle(mesh, f);
            (b - a).cross(&(c - a)).norm()
        })
        .collect();
    let total: f64 = areas.iter().sum();
    let mut x = rng.unit() * total;
    let mut f = 0;
    while f + 1 < areas.len() && x >= areas[f] {
        x -= areas[f];
        f += 1;
    }
    let [a, b, c] = triangle(mesh, f);
    let (mut s, mut t) = (rng.unit(), rng.unit());
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    (a + (b - a) * s + (c - a) * t, f)
}

/// Uniform direction on the unit sphere.
pub fn direction(rng: &mut SplitMix64) -> Vector3<f64> {
    let z = rng.range(-1.0, 1.0);
    let phi = rng.range(0.0, std::f64::consts::TAU);
    let s = (1.0 - z * z).sqrt();
    Vector3::new(s * phi.cos(), s * phi.sin(), z)
}
