//! Shared helpers for the behaviour tests: locating the repository's data, building meshes, and the
//! relative-error measure every validation test uses.
#![allow(dead_code)]

use hopswarm_asteroid::{parse_obj, Mesh, Polyhedron, GRAVITATIONAL_CONSTANT};

/// Castalia density assumed by the paper and the reference files, kg/m^3.
pub const CASTALIA_DENSITY: f64 = 2100.0;

/// `<repo>/data/<rel>` (see `data/README.md` for what is there and where it comes from).
pub fn repo_data(rel: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data")).join(rel)
}

pub fn read_data(rel: &str) -> String {
    let path = repo_data(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {} ({e}) \
             (castalia.obj is the Hudson & Ostro 1994 radar model from NASA PDS, see data/castalia/README.md)",
            path.display()
        )
    })
}

pub fn castalia_mesh() -> Mesh {
    parse_obj(&read_data("castalia/castalia.obj"), 1000.0).expect("castalia.obj is a valid mesh")
}

pub fn castalia() -> Polyhedron {
    Polyhedron::new(&castalia_mesh(), CASTALIA_DENSITY, GRAVITATIONAL_CONSTANT).unwrap()
}

/// The cube [-1, 1]^3 m as 8 vertices and 12 outward triangles.
pub fn cube_mesh() -> Mesh {
    Mesh::cube(1.0).unwrap()
}

/// Relative error of one acceleration component: `|got - want| / max(|want|, 1e-6 |a_want|,
/// abs_floor)`. The `1e-6 |a|` floor keeps a component that is tiny next to the vector from
/// demanding more than the last bits of the vector (above 1e-6 of the norm each component is
/// held to its own size); `abs_floor` (m/s^2) only matters where the whole reference vector
/// vanishes, e.g. at the centre of a symmetric body.
pub fn component_rel(got: f64, want: f64, want_norm: f64, abs_floor: f64) -> f64 {
    (got - want).abs() / want.abs().max(1e-6 * want_norm).max(abs_floor)
}

pub fn rel(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs()
}

pub fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Non-comment CSV rows split at commas (header included).
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.split(',').map(|s| s.trim().to_owned()).collect())
        .collect()
}

/// Worst error found in a comparison, with where it happened, for the failure message.
#[derive(Debug, Default)]
pub struct Worst {
    pub err: f64,
    pub at: String,
}

impl Worst {
    pub fn see(&mut self, err: f64, at: impl FnOnce() -> String) {
        if err > self.err || err.is_nan() {
            self.err = err;
            self.at = at();
        }
    }
}

pub use hopswarm_rng::SplitMix64;

/// A uniform direction on the unit sphere.
pub trait Direction {
    fn direction(&mut self) -> [f64; 3];
}

impl Direction for SplitMix64 {
    fn direction(&mut self) -> [f64; 3] {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).sqrt();
        [s * phi.cos(), s * phi.sin(), z]
    }
}

/// A uniformly random point on a random face (area-weighted) and that face's outward unit normal.
pub fn surface_point(mesh: &Mesh, rng: &mut SplitMix64) -> ([f64; 3], [f64; 3]) {
    let areas: Vec<f64> = (0..mesh.faces().len()).map(|f| norm(cross_ab(mesh.triangle(f)))).collect();
    let total: f64 = areas.iter().sum();
    let mut x = rng.unit() * total;
    let mut f = 0;
    while f + 1 < areas.len() && x >= areas[f] {
        x -= areas[f];
        f += 1;
    }
    let [a, b, c] = mesh.triangle(f);
    let (mut s, mut t) = (rng.unit(), rng.unit());
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    let n = cross_ab([a, b, c]);
    let nn = norm(n);
    (std::array::from_fn(|k| a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k])), n.map(|x| x / nn))
}

/// `(b - a) x (c - a)`.
pub fn cross_ab(t: [[f64; 3]; 3]) -> [f64; 3] {
    let u: [f64; 3] = std::array::from_fn(|k| t[1][k] - t[0][k]);
    let v: [f64; 3] = std::array::from_fn(|k| t[2][k] - t[0][k]);
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

/// `p + h n`.
pub fn offset(p: [f64; 3], n: [f64; 3], h: f64) -> [f64; 3] {
    std::array::from_fn(|k| p[k] + h * n[k])
}
