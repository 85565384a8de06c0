//! The built-in two-lobed body: a smooth union of two ellipsoids with Castalia's extents and
//! volume, so the default terrain needs no file.
//!
//! Construction (deterministic, a few milliseconds):
//! 1. directions `d` on a latitude-longitude grid whose poles are on the long (`x`) axis: 32
//!    rings of 64 points plus the two poles, 2050 vertices and 4096 triangles (Castalia's model
//!    has 2048 and 4092, so per-face costs compare);
//! 2. each vertex at `r(d) d` with `r = (r1^6 + r2^6)^(1/6)`, a smooth maximum of the distances
//!    `r1`, `r2` at which a ray from the origin leaves each ellipsoid; the origin is inside both,
//!    so the body is star-shaped from the origin and every triangle faces away from it (closed,
//!    manifold, outward);
//! 3. the axes are scaled so the bounding box is exactly [`TWO_LOBED_EXTENTS_M`], and the lobe
//!    separation is bisected so the volume is [`TWO_LOBED_VOLUME_M3`] (a final uniform scale
//!    absorbs what bisection leaves, below 1e-12);
//! 4. the body is translated so its volume centroid is the origin (the spin axis passes
//!    through it).
//!
//! The bigger lobe is on `-x`, like Castalia's. Frame: body-fixed, metres; the principal axes
//! are the coordinate axes (the body is symmetric under `y -> -y` and `z -> -z`) and `z` is
//! the axis of maximum moment.

use hopswarm_asteroid::Mesh;

/// Bounding-box extents of the two-lobed body along x, y, z, m: those of Castalia's model
/// (1.626 x 0.998 x 0.843 km, data/castalia/README.md).
pub const TWO_LOBED_EXTENTS_M: [f64; 3] = [1626.0, 998.0, 843.0];

/// Volume of the two-lobed body, m^3: Castalia's, 0.667817 km^3 (the Hudson & Ostro 1994 model,
/// data/castalia/README.md).
pub const TWO_LOBED_VOLUME_M3: f64 = 0.667817e9;

const RINGS: usize = 32;
const SECTORS: usize = 64;
const SMOOTH_POWER: f64 = 6.0;

/// The built-in two-lobed body (see the module docs); passes [`Mesh::new`]'s validation.
pub fn two_lobed_mesh() -> Mesh {
    let dirs = directions();
    let faces = faces();
    let (mut lo, mut hi) = (0.05, 0.9);
    let fill_target = TWO_LOBED_VOLUME_M3;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        // Wider separation, deeper neck, less volume in the same box.
        if volume(&scaled_vertices(&dirs, mid), &faces) > fill_target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut v = scaled_vertices(&dirs, 0.5 * (lo + hi));
    let s = (TWO_LOBED_VOLUME_M3 / volume(&v, &faces)).cbrt();
    for p in &mut v {
        *p = p.map(|x| x * s);
    }
    let c = Mesh::new(v.clone(), faces.clone()).expect("the two-lobed body is a valid mesh").centroid_m();
    for p in &mut v {
        *p = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
    }
    Mesh::new(v, faces).expect("the two-lobed body is a valid mesh")
}

/// Unit directions: pole `+x`, rings from `+x` to `-x`, pole `-x`.
fn directions() -> Vec<[f64; 3]> {
    let mut d = Vec::with_capacity(RINGS * SECTORS + 2);
    d.push([1.0, 0.0, 0.0]);
    for i in 1..=RINGS {
        let theta = std::f64::consts::PI * i as f64 / (RINGS + 1) as f64;
        for j in 0..SECTORS {
            let phi = std::f64::consts::TAU * j as f64 / SECTORS as f64;
            d.push([theta.cos(), theta.sin() * phi.cos(), theta.sin() * phi.sin()]);
        }
    }
    d.push([-1.0, 0.0, 0.0]);
    d
}

/// Triangles, counter-clockwise seen from outside.
fn faces() -> Vec<[u32; 3]> {
    let ring = |i: usize, j: usize| (1 + i * SECTORS + j % SECTORS) as u32;
    let south = (1 + RINGS * SECTORS) as u32;
    let mut f = Vec::with_capacity(2 * SECTORS * RINGS);
    for j in 0..SECTORS {
        f.push([0, ring(0, j), ring(0, j + 1)]);
    }
    for i in 0..RINGS - 1 {
        for j in 0..SECTORS {
            let (a, b, c, d) = (ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1));
            f.push([a, c, d]);
            f.push([a, d, b]);
        }
    }
    for j in 0..SECTORS {
        f.push([south, ring(RINGS - 1, j + 1), ring(RINGS - 1, j)]);
    }
    f
}

/// Vertices for lobe-separation parameter `q`, axes scaled to the target extents.
fn scaled_vertices(dirs: &[[f64; 3]], q: f64) -> Vec<[f64; 3]> {
    // Big lobe on -x, small lobe on +x; the origin is inside both for q < 0.94.
    let lobes = [([-q, 0.0, 0.0], [1.0, 1.0, 0.85]), ([0.9 * q, 0.0, 0.0], [0.85, 0.85, 0.75])];
    let mut v: Vec<[f64; 3]> = dirs
        .iter()
        .map(|d| {
            let [r1, r2] = lobes.map(|(c, axes)| exit_distance(*d, c, axes));
            let r = (r1.powf(SMOOTH_POWER) + r2.powf(SMOOTH_POWER)).powf(1.0 / SMOOTH_POWER);
            d.map(|x| r * x)
        })
        .collect();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &v {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let scale: [f64; 3] = std::array::from_fn(|k| TWO_LOBED_EXTENTS_M[k] / (hi[k] - lo[k]));
    for p in &mut v {
        *p = std::array::from_fn(|k| p[k] * scale[k]);
    }
    v
}

/// Distance `t > 0` at which the ray `t d` from the origin (inside the ellipsoid) leaves the
/// ellipsoid with centre `c` and semi-axes `axes`.
fn exit_distance(d: [f64; 3], c: [f64; 3], axes: [f64; 3]) -> f64 {
    let (mut a, mut b, mut e) = (0.0, 0.0, -1.0);
    for k in 0..3 {
        let w = 1.0 / (axes[k] * axes[k]);
        a += w * d[k] * d[k];
        b += w * d[k] * c[k];
        e += w * c[k] * c[k];
    }
    debug_assert!(e < 0.0, "the origin must be inside the ellipsoid");
    (b + (b * b - a * e).sqrt()) / a
}

/// Signed volume of a closed mesh (tetrahedra from the origin), m^3.
fn volume(v: &[[f64; 3]], faces: &[[u32; 3]]) -> f64 {
    faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| v[i as usize]);
            let bc = [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]];
            (a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]) / 6.0
        })
        .sum()
}
