//! Exact gravity of a constant-density polyhedron (Werner & Scheeres 1997).
//!
//! Werner, R. A. & Scheeres, D. J. (1997), "Exterior gravitation of a polyhedron derived and
//! compared with harmonic and mascon gravitation representations of asteroid 4769 Castalia",
//! Celestial Mechanics and Dynamical Astronomy 65, 313-344:
//!
//! ```text
//!   U     =  G rho / 2 [ sum_e  w_e . E_e . w_e  L_e  -  sum_f  w_f . F_f . w_f  omega_f ]
//!   grad U = G rho     [ -sum_e E_e . w_e  L_e    +  sum_f  F_f . w_f  omega_f ]
//!   grad grad U = G rho [ sum_e E_e L_e  -  sum_f F_f omega_f ]
//! ```
//!
//! with `w` the vector from the field point to any point of the edge or face, `F_f = n_f n_f^T`,
//! `E_e = n_A n_A,e^T + n_B n_B,e^T` (face normals times the outward in-plane edge normals of the
//! two faces at the edge), `L_e = ln((r_a + r_b + e)/(r_a + r_b - e))` (the integral of `1/r`
//! along the edge) and `omega_f` the signed solid angle of face `f` (Van Oosterom & Strackee
//! 1983: `tan(omega/2) = w_a.(w_b x w_c) / (r_a r_b r_c + r_a w_b.w_c + r_b w_c.w_a + r_c w_a.w_b)`).
//!
//! # Contract
//! - Input: a field point in the mesh frame, metres. Output: potential `U > 0` (m^2/s^2),
//!   acceleration `+grad U` (m/s^2, pointing into the body), gradient tensor `grad grad U`
//!   (1/s^2, symmetric; trace `-4 pi G rho` inside, `0` outside, `-2 pi G rho` on a face).
//! - Valid inside, on and outside the body. Potential and acceleration are finite and continuous
//!   everywhere, including exactly on faces, edges and vertices: there the singular factors
//!   (`L_e` on an edge or vertex, `omega_f` in a face's plane) multiply a vanishing vector and the
//!   limit, zero, is taken.
//! - The tensor is discontinuous across faces (jump `4 pi G rho n n^T`) and diverges
//!   logarithmically towards an edge. Exactly on a face it is the mean of the two sides; exactly
//!   on an edge or vertex the divergent `L_e` of that edge is dropped (a finite convention, not
//!   a limit).
//! - One thread, no allocation per call; deterministic (same input, same bits).
//!
//! # Numerics
//! - `omega_f`'s numerator, the triple product, is computed as `(n . w_a) 2A` (identical in exact
//!   arithmetic, free of the triple product's cancellation far away).
//! - Faces and edges seen small (`|tan(omega/2)| <= 0.1`, `e / (r_a + r_b) <= 0.1`: most of them)
//!   use 9-term Taylor series of `atan` and `atanh` (truncation below 1e-19) instead of `atan2`
//!   and `ln_1p`; the others use `atan2` and `L_e = ln_1p(2e / (r_a + r_b - e))`, and within
//!   `1e-4 e` of the edge segment that denominator is rebuilt without cancellation from the
//!   distance to the edge line.
//! - One pass over face-major arrays (each face with the edges it owns); each face's terms are
//!   summed, then added to compensated (Neumaier) totals.
//! - Rounding, measured against 40-digit arithmetic on Castalia: potential within 6e-14, each
//!   acceleration component within 2e-14 of itself near the body. The absolute rounding is about
//!   1e-19 m/s^2 wherever the point is, because each edge term is of the order of its length
//!   while the field falls off as `1/r^2`: relative to `|a|` it is 1e-13 at 20 km, 2e-12 at
//!   100 km, 2.4e-10 at 1000 km, 3e-8 at 10,000 km. Use a point mass beyond ~1000 km.

use crate::error::AsteroidError;
use crate::mesh::{cross, dot, norm, sub, Mesh};

/// Newtonian constant of gravitation, CODATA 2018, m^3 kg^-1 s^-2.
pub const GRAVITATIONAL_CONSTANT: f64 = 6.674_30e-11;

/// Potential, acceleration and gravity-gradient tensor at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravitySample {
    /// Gravitational potential `U > 0`, m^2/s^2.
    pub potential: f64,
    /// Acceleration `+grad U`, m/s^2 (points into the body).
    pub accel: [f64; 3],
    /// Gravity-gradient tensor `d2U/dx_i dx_j`, 1/s^2, symmetric.
    pub gradient: [[f64; 3]; 3],
}

/// Precomputed per-face data: corners and unit outward normal.
#[derive(Debug, Clone, Copy)]
struct FaceData {
    corners: [[f64; 3]; 3],
    normal: [f64; 3],
    /// Twice the area, m^2.
    twice_area: f64,
}

/// Precomputed per-edge data, stored with the face that owns the edge.
#[derive(Debug, Clone, Copy)]
struct EdgeData {
    /// `E_e` as `[xx, yy, zz, xy, xz, yz]`.
    dyad: [f64; 6],
    /// Edge length, m.
    length: f64,
    /// The edge's end points as corner indices (0..3) of the owning face.
    ends: [u8; 2],
}

/// A constant-density polyhedron with its face and edge dyads precomputed.
///
/// ```
/// use hopswarm_asteroid::{Mesh, Polyhedron, GRAVITATIONAL_CONSTANT};
/// // The cube [-1, 1]^3 m, density 1 kg/m^3.
/// let v: Vec<[f64; 3]> = (0..8).map(|i| [(i & 1) as f64 * 2.0 - 1.0, (i >> 1 & 1) as f64 * 2.0 - 1.0,
///     (i >> 2 & 1) as f64 * 2.0 - 1.0]).collect();
/// let f = vec![[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
///              [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]];
/// let cube = Polyhedron::new(&Mesh::new(v, f)?, 1.0, GRAVITATIONAL_CONSTANT)?;
/// let s = cube.eval([1.0, 1.0, 1.0]); // exactly on a vertex: finite
/// assert!((s.potential - 3.17707007008174e-10).abs() < 1e-22);
/// assert!(s.accel.iter().all(|a| (a + 1.2939973360439e-10).abs() < 1e-22));
/// # Ok::<(), hopswarm_asteroid::AsteroidError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Polyhedron {
    faces: Vec<FaceData>,
    edges: Vec<EdgeData>,
    /// Edges owned by face `f` are `edges[edge_start[f]..edge_start[f + 1]]`.
    edge_start: Vec<u32>,
    density_kg_m3: f64,
    g: f64,
    volume_m3: f64,
    mesh_hash: u64,
}

/// Within this fraction of the edge length of the edge segment, `L_e` is computed without
/// cancellation.
const NEAR_EDGE: f64 = 1e-4;

impl Polyhedron {
    /// Precomputes normals and dyads for `mesh` (metres) at `density_kg_m3` with the
    /// gravitational constant `g` (m^3 kg^-1 s^-2).
    pub fn new(mesh: &Mesh, density_kg_m3: f64, g: f64) -> Result<Self, AsteroidError> {
        if !(density_kg_m3.is_finite() && density_kg_m3 > 0.0) {
            return Err(AsteroidError::BadDensity(density_kg_m3));
        }
        if !(g.is_finite() && g > 0.0) {
            return Err(AsteroidError::BadGravitationalConstant(g));
        }
        let faces: Vec<FaceData> = (0..mesh.faces().len())
            .map(|f| {
                let corners = mesh.triangle(f);
                let [a, b, c] = corners;
                let n = cross(sub(b, a), sub(c, a));
                FaceData { corners, normal: unit(n), twice_area: norm(n) }
            })
            .collect();
        // Directed edges (from, to) -> (face, corner of `from`), sorted for lookup.
        let mut directed: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(faces.len() * 3);
        for (f, tri) in mesh.faces().iter().enumerate() {
            for k in 0..3 {
                directed.push((tri[k], tri[(k + 1) % 3], f as u32, k as u8));
            }
        }
        directed.sort_unstable();
        let twin = |a: u32, b: u32| {
            let i = directed.partition_point(|d| (d.0, d.1) < (a, b));
            directed[i].2 as usize
        };
        let mut owned: Vec<Vec<EdgeData>> = vec![Vec::new(); faces.len()];
        for &(a, b, fa, k) in &directed {
            if a > b {
                continue; // each undirected edge once, owned by the face that runs it a -> b, a < b
            }
            let fb = twin(b, a);
            let (va, vb) = (mesh.vertices()[a as usize], mesh.vertices()[b as usize]);
            let d = sub(vb, va);
            let length = norm(d);
            let t = d.map(|x| x / length);
            let (na, nb) = (faces[fa as usize].normal, faces[fb].normal);
            // Outward in-plane edge normals: face A runs the edge along t, face B along -t.
            let ea = unit(cross(t, na));
            let eb = unit(cross(t.map(|x| -x), nb));
            let mut m = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] = na[i] * ea[j] + nb[i] * eb[j];
                }
            }
            // E_e is symmetric in exact arithmetic; store the symmetric part.
            let sym = |i: usize, j: usize| 0.5 * (m[i][j] + m[j][i]);
            owned[fa as usize].push(EdgeData {
                dyad: [m[0][0], m[1][1], m[2][2], sym(0, 1), sym(0, 2), sym(1, 2)],
                length,
                ends: [k, (k + 1) % 3],
            });
        }
        let mut edges = Vec::with_capacity(mesh.edge_count());
        let mut edge_start = Vec::with_capacity(faces.len() + 1);
        for list in owned {
            edge_start.push(edges.len() as u32);
            edges.extend(list);
        }
        edge_start.push(edges.len() as u32);
        Ok(Polyhedron {
            faces,
            edges,
            edge_start,
            density_kg_m3,
            g,
            volume_m3: mesh.volume_m3(),
            mesh_hash: mesh.content_hash(),
        })
    }

    /// Same as [`Polyhedron::new`] with [`GRAVITATIONAL_CONSTANT`].
    pub fn with_codata_g(mesh: &Mesh, density_kg_m3: f64) -> Result<Self, AsteroidError> {
        Self::new(mesh, density_kg_m3, GRAVITATIONAL_CONSTANT)
    }

    /// Density, kg/m^3.
    pub fn density_kg_m3(&self) -> f64 {
        self.density_kg_m3
    }

    /// Gravitational constant used, m^3 kg^-1 s^-2.
    pub fn gravitational_constant(&self) -> f64 {
        self.g
    }

    /// Mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.density_kg_m3 * self.volume_m3
    }

    /// `G M`, m^3/s^2.
    pub fn gm_m3_s2(&self) -> f64 {
        self.g * self.mass_kg()
    }

    /// [`Mesh::content_hash`] of the mesh this was built from.
    pub fn mesh_hash(&self) -> u64 {
        self.mesh_hash
    }

    /// Number of faces and edges summed per evaluation.
    pub fn size(&self) -> (usize, usize) {
        (self.faces.len(), self.edges.len())
    }

    /// Potential, acceleration and gravity-gradient tensor at `p` (metres, mesh frame).
    pub fn eval(&self, p: [f64; 3]) -> GravitySample {
        let (u, a, t) = self.sum::<true>(p);
        let gr = self.g * self.density_kg_m3;
        let [xx, yy, zz, xy, xz, yz] = t.map(|x| gr * x);
        GravitySample {
            potential: 0.5 * gr * u,
            accel: a.map(|x| gr * x),
            gradient: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
        }
    }

    /// Potential (m^2/s^2) and acceleration (m/s^2) at `p`, without the tensor; the same bits as
    /// [`Polyhedron::eval`] gives for them.
    pub fn accel_potential(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let (u, a, _) = self.sum::<false>(p);
        let gr = self.g * self.density_kg_m3;
        (0.5 * gr * u, a.map(|x| gr * x))
    }

    /// The bracketed sums of the module docs (without `G rho`), one pass over the faces and the
    /// edges each face owns. Each face's own terms are summed plainly, then added to compensated
    /// (Neumaier) totals: the totals cancel by orders of magnitude (far away, each edge term is
    /// of order its length while the sum falls off as `V / r^2`).
    #[inline(always)]
    fn sum<const TENSOR: bool>(&self, p: [f64; 3]) -> (f64, [f64; 3], [f64; 6]) {
        let mut u = Neumaier::default();
        let mut acc = [Neumaier::default(); 3];
        let mut ten = [0.0; 6];
        for (f, face) in self.faces.iter().enumerate() {
            let w = face.corners.map(|c| sub(c, p));
            let r = w.map(norm);
            let n = face.normal;
            let nd = dot(n, w[0]);
            let omega = solid_angle(w, r, nd * face.twice_area);
            let k = nd * omega;
            let mut fu = -nd * k;
            let mut fa = [n[0] * k, n[1] * k, n[2] * k];
            if TENSOR {
                ten[0] -= n[0] * n[0] * omega;
                ten[1] -= n[1] * n[1] * omega;
                ten[2] -= n[2] * n[2] * omega;
                ten[3] -= n[0] * n[1] * omega;
                ten[4] -= n[0] * n[2] * omega;
                ten[5] -= n[1] * n[2] * omega;
            }
            let range = self.edge_start[f] as usize..self.edge_start[f + 1] as usize;
            for edge in &self.edges[range] {
                let [i, j] = edge.ends.map(usize::from);
                let l = edge_log(w[i], r[i], w[j], r[j], edge.length);
                let e = edge.dyad;
                let wa = w[i];
                let ew = [
                    e[0] * wa[0] + e[3] * wa[1] + e[4] * wa[2],
                    e[3] * wa[0] + e[1] * wa[1] + e[5] * wa[2],
                    e[4] * wa[0] + e[5] * wa[1] + e[2] * wa[2],
                ];
                fu += dot(wa, ew) * l;
                fa[0] -= ew[0] * l;
                fa[1] -= ew[1] * l;
                fa[2] -= ew[2] * l;
                if TENSOR {
                    for c in 0..6 {
                        ten[c] += e[c] * l;
                    }
                }
            }
            u.add(fu);
            for c in 0..3 {
                acc[c].add(fa[c]);
            }
        }
        (u.value(), acc.map(Neumaier::value), ten)
    }
}

/// Neumaier's compensated sum (Neumaier 1974, improved Kahan-Babuska).
#[derive(Debug, Clone, Copy, Default)]
struct Neumaier {
    sum: f64,
    carry: f64,
}

impl Neumaier {
    #[inline(always)]
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.carry += if self.sum.abs() >= x.abs() { (self.sum - t) + x } else { (x - t) + self.sum };
        self.sum = t;
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.sum + self.carry
    }
}

/// Below this `|tan(omega/2)|` (and this `e / (r_a + r_b)`), the Taylor series replace `atan2`
/// (and `ln_1p`): 9 terms leave a truncation below `0.1^18 / 19 < 1e-19` relative.
const SERIES_MAX: f64 = 0.1;

/// `atan(t)` for `|t| <= SERIES_MAX`: `t - t^3/3 + t^5/5 - ...` to `t^17`.
#[inline(always)]
fn atan_series(t: f64) -> f64 {
    let z = t * t;
    let mut p = 1.0 / 17.0;
    p = 1.0 / 15.0 - z * p;
    p = 1.0 / 13.0 - z * p;
    p = 1.0 / 11.0 - z * p;
    p = 1.0 / 9.0 - z * p;
    p = 1.0 / 7.0 - z * p;
    p = 1.0 / 5.0 - z * p;
    p = 1.0 / 3.0 - z * p;
    t - t * (z * p)
}

/// `atanh(x)` for `0 <= x <= SERIES_MAX`: `x + x^3/3 + x^5/5 + ...` to `x^17`.
#[inline(always)]
fn atanh_series(x: f64) -> f64 {
    let z = x * x;
    let mut p = 1.0 / 17.0;
    p = 1.0 / 15.0 + z * p;
    p = 1.0 / 13.0 + z * p;
    p = 1.0 / 11.0 + z * p;
    p = 1.0 / 9.0 + z * p;
    p = 1.0 / 7.0 + z * p;
    p = 1.0 / 5.0 + z * p;
    p = 1.0 / 3.0 + z * p;
    x + x * (z * p)
}

/// Signed solid angle of the triangle seen from the field point (Van Oosterom & Strackee 1983),
/// positive when the point is on the inner side. `num` is the triple product
/// `w_a . (w_b x w_c)`, passed in as `(n . w_a) 2 A`: the same in exact arithmetic, and free of
/// the cancellation the triple product suffers far away. Zero when the point is in the
/// triangle's plane (outside the triangle that is the exact value; inside it, the mean of the two
/// one-sided limits `+-2 pi`) or on a corner.
#[inline(always)]
pub(crate) fn solid_angle(w: [[f64; 3]; 3], r: [f64; 3], num: f64) -> f64 {
    let rrr = r[0] * r[1] * r[2];
    if num == 0.0 || rrr == 0.0 {
        return 0.0;
    }
    let den = rrr + r[0] * dot(w[1], w[2]) + r[1] * dot(w[2], w[0]) + r[2] * dot(w[0], w[1]);
    if num.abs() <= SERIES_MAX * den {
        return 2.0 * atan_series(num / den);
    }
    2.0 * num.atan2(den)
}

/// `L_e = ln((r_a + r_b + e) / (r_a + r_b - e)) = 2 atanh(e / (r_a + r_b))`, the integral of
/// `1/r` along the edge from the field point. Zero when the point is on the closed edge segment
/// (where it only ever multiplies a vector that vanishes faster than `L_e` grows).
#[inline(always)]
pub(crate) fn edge_log(wa: [f64; 3], ra: f64, wb: [f64; 3], rb: f64, e: f64) -> f64 {
    let s = ra + rb;
    if e <= SERIES_MAX * s {
        return 2.0 * atanh_series(e / s);
    }
    let den = s - e;
    if den > NEAR_EDGE * e {
        return (2.0 * e / den).ln_1p();
    }
    near_edge_log(wa, ra, wb, rb, e)
}

/// [`edge_log`] close to the edge segment: `r_a + r_b - e = (r_a - a) + (r_b - b)` where `a`, `b`
/// are the distances along the edge from the foot of the perpendicular to its ends, and
/// `r - a = h^2 / (r + a)` with `h` the distance to the edge line.
#[cold]
#[inline(never)]
fn near_edge_log(wa: [f64; 3], ra: f64, wb: [f64; 3], rb: f64, e: f64) -> f64 {
    let t = sub(wb, wa).map(|x| x / e);
    let a = -dot(wa, t);
    let b = dot(wb, t);
    let x = cross(wa, t);
    let h2 = dot(x, x);
    let da = if a > 0.0 { h2 / (ra + a) } else { ra - a };
    let db = if b > 0.0 { h2 / (rb + b) } else { rb - b };
    let den = da + db;
    if den == 0.0 {
        return 0.0;
    }
    (ra + rb + e).ln() - den.ln()
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = norm(v);
    v.map(|x| x / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_log_fast_and_near_paths_agree() {
        // Edge from (0,0,0) to (10,0,0); field point at height h above x = 3.
        for h in [1e-2, 3e-2, 1e-1] {
            let p = [3.0, h, 0.0];
            let wa = sub([0.0; 3], p);
            let wb = sub([10.0, 0.0, 0.0], p);
            let (ra, rb) = (norm(wa), norm(wb));
            let fast = (2.0 * 10.0 / (ra + rb - 10.0)).ln_1p();
            let near = near_edge_log(wa, ra, wb, rb, 10.0);
            let exact = (7.0 / h).asinh() + (3.0 / h).asinh();
            assert!((near - exact).abs() < 1e-14 * exact, "h {h}: near {near} exact {exact}");
            assert!((fast - exact).abs() < 1e-9 * exact, "h {h}: fast {fast} exact {exact}");
        }
        // On the segment and at its ends: zero.
        assert_eq!(near_edge_log([-3.0, 0.0, 0.0], 3.0, [7.0, 0.0, 0.0], 7.0, 10.0), 0.0);
        assert_eq!(near_edge_log([0.0; 3], 0.0, [10.0, 0.0, 0.0], 10.0, 10.0), 0.0);
    }

    #[test]
    fn series_match_libm() {
        for i in 0..=1000 {
            let t = SERIES_MAX * i as f64 / 1000.0;
            for x in [t, -t] {
                let (got, want) = (atan_series(x), x.atan());
                assert!((got - want).abs() <= 2.5e-16 * want.abs(), "atan({x}): {got} vs {want}");
            }
            let (got, want) = (atanh_series(t), t.atanh());
            assert!((got - want).abs() <= 2.5e-16 * want.abs(), "atanh({t}): {got} vs {want}");
        }
    }

    #[test]
    fn solid_angle_of_a_triangle_seen_from_its_corner_region() {
        // Octant triangle seen from the origin: 4 pi / 8.
        let w = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let o = solid_angle(w, [1.0; 3], dot(w[0], cross(w[1], w[2])));
        assert!((o - std::f64::consts::PI / 2.0).abs() < 1e-15);
    }
}
