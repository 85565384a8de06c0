//! One face's share of the polyhedron field: the single-layer integral `I_f(p) = ∫_f dA / |r - p|`.
//!
//! Werner & Scheeres' sums regroup per face (each face with all three of its edges, using its own
//! outward in-plane edge normals `ê_k` instead of the two-face dyad `E_e`):
//!
//! ```text
//!   I_f    = sum_k (ê_k . w_k) L_k  -  (n . w) omega_f        (w_k = corner_k - p)
//!   U_f    = G rho / 2 (n . w) I_f,      a_f = -G rho n I_f
//!   grad I_f = n omega_f - sum_k ê_k L_k
//! ```
//!
//! Summed over all faces, `U_f` and `a_f` give the polyhedron's potential and acceleration
//! exactly. `I_f` is continuous everywhere (its only non-smooth set is the face itself), which is
//! what lets [`FastField`](crate::FastField) subtract the faces near a cell and interpolate the
//! rest. Finite everywhere, with the same conventions as [`Polyhedron`](crate::Polyhedron) on the
//! face plane, edges and corners.

use crate::gravity::{edge_log, solid_angle};
use crate::mesh::{cross, dot, norm, sub, Mesh};

/// Corners, unit normal and the three outward in-plane edge normals of one face.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Facet {
    corners: [[f64; 3]; 3],
    normal: [f64; 3],
    /// Outward in-plane unit normal of edge `k` (corner `k` to corner `k + 1`).
    edge_normals: [[f64; 3]; 3],
    lengths: [f64; 3],
    twice_area: f64,
}

impl Facet {
    pub(crate) fn all(mesh: &Mesh) -> Vec<Facet> {
        (0..mesh.faces().len()).map(|f| Facet::new(mesh.triangle(f))).collect()
    }

    fn new(corners: [[f64; 3]; 3]) -> Facet {
        let [a, b, c] = corners;
        let n = cross(sub(b, a), sub(c, a));
        let twice_area = norm(n);
        let normal = n.map(|x| x / twice_area);
        let mut edge_normals = [[0.0; 3]; 3];
        let mut lengths = [0.0; 3];
        for k in 0..3 {
            let d = sub(corners[(k + 1) % 3], corners[k]);
            lengths[k] = norm(d);
            let t = d.map(|x| x / lengths[k]);
            let e = cross(t, normal);
            let en = norm(e);
            edge_normals[k] = e.map(|x| x / en);
        }
        Facet { corners, normal, edge_normals, lengths, twice_area }
    }

    pub(crate) fn normal(&self) -> [f64; 3] {
        self.normal
    }

    /// `(n . w, I_f)` at `p`; `n . w` is the signed distance of the face plane from `p` along the
    /// normal (negative outside the face).
    #[inline(always)]
    pub(crate) fn layer(&self, p: [f64; 3]) -> (f64, f64) {
        let (nd, i, _) = self.terms::<false>(p);
        (nd, i)
    }

    /// Length of edge `k` (corner `k` to corner `k + 1`), m.
    pub(crate) fn length(&self, k: usize) -> f64 {
        self.lengths[k]
    }

    /// [`Facet::layer`] from the corners' `w_k = corner_k - p`, `r_k = |w_k|` and the edges'
    /// `L_k`, computed once for the faces that share them.
    #[inline(always)]
    pub(crate) fn layer_shared(&self, w: [[f64; 3]; 3], r: [f64; 3], l: [f64; 3]) -> (f64, f64) {
        let n = self.normal;
        let nd = dot(n, w[0]);
        let omega = solid_angle(w, r, nd * self.twice_area);
        let mut i = -nd * omega;
        for k in 0..3 {
            i += dot(self.edge_normals[k], w[k]) * l[k];
        }
        (nd, i)
    }

    /// `(n . w, I_f, grad I_f)` at `p`.
    pub(crate) fn layer_with_gradient(&self, p: [f64; 3]) -> (f64, f64, [f64; 3]) {
        self.terms::<true>(p)
    }

    #[inline(always)]
    fn terms<const GRAD: bool>(&self, p: [f64; 3]) -> (f64, f64, [f64; 3]) {
        let w = self.corners.map(|c| sub(c, p));
        let r = w.map(norm);
        let n = self.normal;
        let nd = dot(n, w[0]);
        let omega = solid_angle(w, r, nd * self.twice_area);
        let mut i = -nd * omega;
        let mut g = if GRAD { n.map(|x| x * omega) } else { [0.0; 3] };
        for k in 0..3 {
            let j = (k + 1) % 3;
            let l = edge_log(w[k], r[k], w[j], r[j], self.lengths[k]);
            let e = self.edge_normals[k];
            i += dot(e, w[k]) * l;
            if GRAD {
                for c in 0..3 {
                    g[c] -= e[c] * l;
                }
            }
        }
        (nd, i, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Polyhedron, GRAVITATIONAL_CONSTANT};

    fn octahedron() -> Mesh {
        let v = vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        let f = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
        Mesh::new(v, f).unwrap()
    }

    #[test]
    fn faces_sum_to_the_polyhedron() {
        let mesh = octahedron();
        let body = Polyhedron::new(&mesh, 1.0, GRAVITATIONAL_CONSTANT).unwrap();
        let facets = Facet::all(&mesh);
        let gr = GRAVITATIONAL_CONSTANT;
        for p in [[0.3, 0.2, 0.1], [2.0, -1.0, 0.5], [0.5, 0.5, 0.0], [1.0, 0.0, 0.0], [0.2, 0.3, 0.5]] {
            let (mut u, mut a) = (0.0, [0.0; 3]);
            for f in &facets {
                let (nd, i) = f.layer(p);
                u += 0.5 * gr * nd * i;
                for c in 0..3 {
                    a[c] -= gr * f.normal[c] * i;
                }
            }
            let (u0, a0) = body.accel_potential(p);
            assert!((u - u0).abs() < 1e-14 * u0.abs(), "U at {p:?}: {u} vs {u0}");
            let an = norm(a0);
            for c in 0..3 {
                assert!((a[c] - a0[c]).abs() < 1e-13 * an, "a at {p:?}: {a:?} vs {a0:?}");
            }
        }
    }

    #[test]
    fn gradient_is_the_derivative_of_the_layer() {
        let f = Facet::new([[0.0, 0.0, 0.0], [3.0, 0.5, 0.2], [0.4, 2.0, -0.3]]);
        for p in [[1.0, 1.0, 1.0], [0.5, 0.4, -0.2], [5.0, -2.0, 3.0], [1.2, 0.8, 0.05]] {
            let (_, _, g) = f.layer_with_gradient(p);
            let h = 1e-5;
            for c in 0..3 {
                let mut q = p;
                q[c] += h;
                let up = f.layer(q).1;
                q[c] -= 2.0 * h;
                let down = f.layer(q).1;
                let fd = (up - down) / (2.0 * h);
                assert!((fd - g[c]).abs() < 1e-7 * norm(g).max(1e-3), "dI/dx{c} at {p:?}: {fd} vs {}", g[c]);
            }
        }
    }

    #[test]
    fn finite_on_corners_edges_and_the_face() {
        let f = Facet::new([[0.0, 0.0, 0.0], [3.0, 0.5, 0.2], [0.4, 2.0, -0.3]]);
        let c = f.corners;
        let mid = |a: [f64; 3], b: [f64; 3]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])];
        let centroid = [
            (c[0][0] + c[1][0] + c[2][0]) / 3.0,
            (c[0][1] + c[1][1] + c[2][1]) / 3.0,
            (c[0][2] + c[1][2] + c[2][2]) / 3.0,
        ];
        for p in [c[0], c[1], c[2], mid(c[0], c[1]), mid(c[1], c[2]), centroid] {
            let (nd, i, g) = f.layer_with_gradient(p);
            assert!(nd.is_finite() && i.is_finite() && i > 0.0 && g.iter().all(|x| x.is_finite()), "{p:?}");
        }
    }
}
