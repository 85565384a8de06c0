//! A fast approximation of the polyhedron field for the hot path: landers within about a hundred
//! metres of the surface.
//!
//! # Design (this project's own split: smooth far field interpolated, near facets exact)
//! A uniform grid of cubic cells (edge [`FastFieldParams::cell_m`]) covers the band from
//! [`depth_m`](FastFieldParams::depth_m) below to [`band_m`](FastFieldParams::band_m) above the
//! surface. For each cell, the *near faces* are those within `near_m + cell_m sqrt(3) / 2` of its
//! centre, so every face left out is at least [`near_m`](FastFieldParams::near_m) from every point
//! of the cell. The field of the faces left out (the total minus the near faces' single-layer
//! terms, see [`facet`](crate::facet)) is harmonic and smooth over the cell: it is interpolated
//! by a 32-parameter cubic Hermite element from the exact values and gradients at the cell's
//! 8 corners (potential from `U, grad U`; each acceleration component from `a_i` and row `i` of
//! the exact gradient tensor), and the near faces are added exactly at run time. The surface's
//! kinks (the jump of the tensor across faces, its logarithmic divergence at edges) live only in
//! the exact near terms, so cells need not shrink at the surface.
//!
//! Elsewhere: outside the covered cells, the exact [`Polyhedron`]; beyond
//! [`far_m`](FastFieldParams::far_m) from the centroid, a point mass `GM / r` (relative error
//! about `(R / r)^2`, 1e-6 at 1000 km for Castalia, where the exact sums' own rounding is 2e-10).
//!
//! # Contract
//! - Input: a point in the mesh frame, metres. Output: potential `U` (m^2/s^2) and acceleration
//!   `+grad U` (m/s^2), as [`Polyhedron::accel_potential`]. Finite for every finite input,
//!   including exactly on faces, edges and vertices (the near terms use the exact code's
//!   conventions there). The interpolant is continuous inside a cell; between cells it may jump by
//!   up to the interpolation error (neighbouring cells have different near sets).
//! - Deterministic: [`FastField::build`] gives the same bits whatever the thread count (rayon
//!   fans out over nodes and cells, results are collected in index order); evaluation is pure.
//! - Error on Castalia (density 2100 kg/m^3, defaults), against the exact field on 12,000 seeded
//!   points 0-100 m above the surface plus 2,000 on it (`tests/fast_field.rs`, held to 1e-4):
//!   acceleration `|a_fast - a| / |a|` max 7.8e-5, mean 5.2e-6; potential max 2.3e-6, mean
//!   2.2e-7. On the mesh's vertices, edge midpoints and face centroids: max 7.5e-5.
//! - Cost (defaults, Castalia, 2 cores shared with other builds): build 13-24 s (115,120 exact
//!   evaluations with the tensor), 96,312 cells, 52 MB serialised; evaluation 1.1-1.45 us in
//!   random order, 97-122x faster than [`Polyhedron::accel_potential`] in the same run (memory
//!   latency bound), 0.55 us and about 250x when consecutive calls stay in a cell.

use rayon::prelude::*;

use crate::error::AsteroidError;
use crate::facet::Facet;
use crate::gravity::Polyhedron;
use crate::hermite;
use crate::mesh::{dot, norm, sub, Mesh};

/// Build parameters of a [`FastField`]. Part of the cache key: a field built with other
/// parameters is never loaded in place of this one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastFieldParams {
    /// Cell edge, m. Default 20. The interpolation error falls as `cell_m^4`; memory and build time
    /// grow as `1 / cell_m^3`.
    pub cell_m: f64,
    /// Minimum distance from any point of a cell to a face that is interpolated instead of summed
    /// exactly, m. Default 30. The error falls as about `near_m^-3`; the run-time cost grows with
    /// the number of near faces, about `pi (near_m + 0.87 cell_m)^2` of surface per cell.
    pub near_m: f64,
    /// Height above the surface covered by cells, m. Default 110 (the 0-100 m band and a margin).
    pub band_m: f64,
    /// Depth below the surface covered by cells, m. Default 5 (points on and just under the
    /// surface: spikes in the regolith).
    pub depth_m: f64,
    /// Beyond this distance from the centroid the field is a point mass, m. Default 1e6.
    pub far_m: f64,
}

impl Default for FastFieldParams {
    fn default() -> Self {
        FastFieldParams { cell_m: 20.0, near_m: 30.0, band_m: 110.0, depth_m: 5.0, far_m: 1.0e6 }
    }
}

impl FastFieldParams {
    /// The fields in a fixed order (serialisation, cache key, error messages).
    pub(crate) fn named(&self) -> [(&'static str, f64); 5] {
        [
            ("cell_m", self.cell_m),
            ("near_m", self.near_m),
            ("band_m", self.band_m),
            ("depth_m", self.depth_m),
            ("far_m", self.far_m),
        ]
    }

    pub(crate) fn from_values(v: [f64; 5]) -> Self {
        FastFieldParams { cell_m: v[0], near_m: v[1], band_m: v[2], depth_m: v[3], far_m: v[4] }
    }

    #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail the checks
    fn validate(&self) -> Result<(), AsteroidError> {
        let bad = |name, value, reason| Err(AsteroidError::BadFieldParam { name, value, reason });
        if !(self.cell_m.is_finite() && self.cell_m > 0.0) {
            return bad("cell_m", self.cell_m, "must be positive and finite");
        }
        for (name, value) in [("near_m", self.near_m), ("band_m", self.band_m), ("depth_m", self.depth_m)] {
            if !(value.is_finite() && value >= 0.0) {
                return bad(name, value, "must be non-negative and finite");
            }
        }
        if !(self.far_m > 0.0) {
            return bad("far_m", self.far_m, "must be positive");
        }
        Ok(())
    }
}

/// What a serialised [`FastField`] must match to be used: the mesh, the density, the
/// gravitational constant and the build parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastFieldKey {
    /// [`Mesh::content_hash`] of the mesh.
    pub mesh_hash: u64,
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// Gravitational constant, m^3 kg^-1 s^-2.
    pub gravitational_constant: f64,
    /// Build parameters.
    pub params: FastFieldParams,
}

impl FastFieldKey {
    /// The key of a field built from `poly` with `params`.
    pub fn new(poly: &Polyhedron, params: &FastFieldParams) -> Self {
        FastFieldKey {
            mesh_hash: poly.mesh_hash(),
            density_kg_m3: poly.density_kg_m3(),
            gravitational_constant: poly.gravitational_constant(),
            params: *params,
        }
    }

    /// A stable 64-bit digest of the key and the format version (FNV-1a over the bits), e.g. for a
    /// cache file name. Same key, same digest, on every platform.
    pub fn digest(&self) -> u64 {
        let mut h = crate::fast_bytes::Checksum::new();
        h.word(u64::from(crate::fast_bytes::FORMAT_VERSION));
        h.word(self.mesh_hash);
        h.word(self.density_kg_m3.to_bits());
        h.word(self.gravitational_constant.to_bits());
        for (_, v) in self.params.named() {
            h.word(v.to_bits());
        }
        h.finish()
    }
}

/// Size figures of a built field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastFieldStats {
    /// Grid dimensions in cells.
    pub grid: [u32; 3],
    /// Cells that carry an interpolant.
    pub cells: usize,
    /// Grid nodes where the exact field was evaluated during the build.
    pub nodes: usize,
    /// Mean and maximum number of near faces per cell.
    pub near_faces_mean: f64,
    pub near_faces_max: usize,
}

/// Coefficients per cell: potential, then `a_x`, `a_y`, `a_z`, 32 each.
pub(crate) const COEFS: usize = 4 * hermite::N;

/// Marks an empty grid cell in [`FastField::cell_of`].
pub(crate) const NO_CELL: u32 = u32::MAX;

/// The fast field; see the module docs.
///
/// ```no_run
/// use hopswarm_asteroid::{parse_obj, FastField, FastFieldParams, GravityField, Polyhedron};
/// let mesh = parse_obj(&std::fs::read_to_string("castalia.obj").unwrap(), 1000.0)?;
/// let exact = Polyhedron::with_codata_g(&mesh, 2100.0)?;
/// let fast = FastField::build(&exact, &mesh, &FastFieldParams::default())?;
/// let (u, a) = fast.accel_potential([0.0, 0.0, 450.0]);
/// let bytes = fast.to_bytes();
/// let again = FastField::from_bytes(&bytes, &fast.key())?;
/// assert_eq!(again.accel_potential([0.0, 0.0, 450.0]), (u, a));
/// # Ok::<(), hopswarm_asteroid::AsteroidError>(())
/// ```
#[derive(Clone)]
pub struct FastField {
    pub(crate) key: FastFieldKey,
    pub(crate) mesh: Mesh,
    pub(crate) exact: Polyhedron,
    pub(crate) facets: Vec<Facet>,
    pub(crate) centroid: [f64; 3],
    pub(crate) gm: f64,
    /// Corner of the grid, m.
    pub(crate) origin: [f64; 3],
    pub(crate) dims: [u32; 3],
    /// Linear grid index `(i * ny + j) * nz + k` of each cell, increasing.
    pub(crate) cells: Vec<u32>,
    /// Offset in `records` of each grid cell's record, or [`NO_CELL`].
    pub(crate) cell_of: Vec<u32>,
    /// Offset in `records` of the record of `cells[s]`.
    pub(crate) offsets: Vec<u32>,
    /// One contiguous record per cell, so an evaluation touches one grid entry and one record:
    /// `[n, nv, ne]`, the `n` near faces (increasing), their `nv` distinct vertices, `ne` distinct
    /// edges (`a | b << 8 | face << 16 | k << 24`: local vertex ends, and the local face and side
    /// whose length it is) and per face two words (local corners, local edges, 8 bits each), then
    /// the [`COEFS`] interpolant coefficients as `f32` bits (half the memory and cache traffic of
    /// `f64`; the rounding adds about 1e-7 of the acceleration). The vertex and edge lists (derived
    /// from the near faces and the mesh, not serialised) let the faces share their corners'
    /// distances and their edges' logarithms; `nv = 0` (a patch too large for the stack buffers)
    /// evaluates face by face.
    pub(crate) records: Vec<u32>,
    pub(crate) nodes: usize,
}

impl FastField {
    /// Builds the field of `poly` (which must have been built from `mesh`). Evaluates the exact
    /// field with its tensor at every corner of every covered cell, in parallel (rayon); the
    /// result does not depend on the thread count.
    pub fn build(poly: &Polyhedron, mesh: &Mesh, params: &FastFieldParams) -> Result<FastField, AsteroidError> {
        FastField::build_with_progress(poly, mesh, params, &|_, _| {})
    }

    /// [`FastField::build`], calling `progress(done, total)` from the worker threads as the
    /// exact field is sampled at the grid's nodes (most of the build's time), about once per
    /// thousandth and at the end. The field does not depend on it.
    pub fn build_with_progress(
        poly: &Polyhedron,
        mesh: &Mesh,
        params: &FastFieldParams,
        progress: &(dyn Fn(u64, u64) + Sync),
    ) -> Result<FastField, AsteroidError> {
        params.validate()?;
        if poly.mesh_hash() != mesh.content_hash() {
            return Err(AsteroidError::MeshMismatch { expected: poly.mesh_hash(), found: mesh.content_hash() });
        }
        let grid = Grid::new(mesh, params)?;
        let cells = grid.covered_cells(mesh, params);
        let near = grid.near_faces(mesh, &cells, params);
        let mut field = FastField::assemble(FastFieldKey::new(poly, params), mesh.clone(), poly.clone(), &grid);
        let words = near.iter().map(|l| 3 + 9 * l.len() + COEFS).sum::<usize>();
        if words >= NO_CELL as usize {
            return Err(AsteroidError::BadFieldParam {
                name: "cell_m",
                value: params.cell_m,
                reason: "too small for this mesh: the cell records would exceed 2^32 words",
            });
        }
        field.cells = cells;
        let coef = field.fit(&grid, &near, progress);
        let cells = std::mem::take(&mut field.cells);
        field.set_cells(cells, &near, &coef);
        Ok(field)
    }

    /// A field with its grid and no cells yet.
    pub(crate) fn assemble(key: FastFieldKey, mesh: Mesh, exact: Polyhedron, grid: &Grid) -> FastField {
        let facets = Facet::all(&mesh);
        FastField {
            key,
            centroid: mesh.centroid_m(),
            gm: exact.gm_m3_s2(),
            mesh,
            exact,
            facets,
            origin: grid.origin,
            dims: grid.dims,
            cells: Vec::new(),
            cell_of: Vec::new(),
            offsets: Vec::new(),
            records: Vec::new(),
            nodes: 0,
        }
    }

    /// Sets the cells, their near faces and their coefficients ([`COEFS`] per cell). The caller
    /// has checked that the records fit in `u32` offsets.
    pub(crate) fn set_cells(&mut self, cells: Vec<u32>, near: &[Vec<u32>], coef: &[f32]) {
        let total = self.dims.iter().map(|&d| d as usize).product();
        self.cell_of = vec![NO_CELL; total];
        self.offsets = Vec::with_capacity(cells.len());
        self.records = Vec::with_capacity(near.iter().map(|l| 3 + 9 * l.len() + COEFS).sum());
        for (s, &c) in cells.iter().enumerate() {
            let at = self.records.len() as u32;
            self.cell_of[c as usize] = at;
            self.offsets.push(at);
            let (verts, edges, words) = patch(self.mesh.faces(), &near[s]).unwrap_or_default();
            self.records.extend([near[s].len() as u32, verts.len() as u32, edges.len() as u32]);
            self.records.extend_from_slice(&near[s]);
            self.records.extend(verts.into_iter().chain(edges).chain(words));
            self.records.extend(coef[s * COEFS..(s + 1) * COEFS].iter().map(|c| c.to_bits()));
        }
        self.cells = cells;
        self.nodes = self.node_list().len();
    }

    /// Near faces and coefficient bits of the record at `at`.
    #[inline(always)]
    pub(crate) fn record(&self, at: usize) -> (&[u32], &[u32]) {
        let (faces, _, coef) = self.record_with_patch(at);
        (faces, coef)
    }

    /// Near faces, the patch `(vertices, edges, face words)` and coefficient bits at `at`.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn record_with_patch(&self, at: usize) -> (&[u32], (&[u32], &[u32], &[u32]), &[u32]) {
        let r = &self.records;
        let (n, nv, ne) = (r[at] as usize, r[at + 1] as usize, r[at + 2] as usize);
        let nw = if nv == 0 { 0 } else { 2 * n };
        let faces = at + 3;
        let verts = faces + n;
        let edges = verts + nv;
        let words = edges + ne;
        let coef = words + nw;
        (&r[faces..verts], (&r[verts..edges], &r[edges..words], &r[words..coef]), &r[coef..coef + COEFS])
    }

    /// The key this field was built for.
    pub fn key(&self) -> FastFieldKey {
        self.key
    }

    /// The exact field it falls back to.
    pub fn exact(&self) -> &Polyhedron {
        &self.exact
    }

    /// Size figures.
    pub fn stats(&self) -> FastFieldStats {
        let counts: Vec<usize> = self.offsets.iter().map(|&o| self.records[o as usize] as usize).collect();
        FastFieldStats {
            grid: self.dims,
            cells: self.cells.len(),
            nodes: self.nodes,
            near_faces_mean: counts.iter().sum::<usize>() as f64 / self.cells.len().max(1) as f64,
            near_faces_max: counts.iter().copied().max().unwrap_or(0),
        }
    }

    /// Whether `p` falls in a covered cell (interpolated), rather than on the exact or point-mass
    /// fallback.
    pub fn covers(&self, p: [f64; 3]) -> bool {
        self.locate(p).is_some()
    }

    /// Potential (m^2/s^2) and acceleration (m/s^2) at `p` (metres, mesh frame).
    #[inline]
    pub fn accel_potential(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        if let Some((at, t)) = self.locate(p) {
            return self.interpolate(at, t, p);
        }
        let d = sub(p, self.centroid);
        let r = norm(d);
        if r > self.key.params.far_m {
            let k = self.gm / (r * r * r);
            return (self.gm / r, d.map(|x| -k * x));
        }
        self.exact.accel_potential(p)
    }

    /// The record of the covered cell holding `p`, and `p` in that cell's unit coordinates.
    #[inline(always)]
    fn locate(&self, p: [f64; 3]) -> Option<(usize, [f64; 3])> {
        let h = self.key.params.cell_m;
        let mut idx = [0usize; 3];
        let mut t = [0.0; 3];
        for k in 0..3 {
            let x = (p[k] - self.origin[k]) / h;
            // false for NaN too
            if !(x >= 0.0 && x < self.dims[k] as f64) {
                return None;
            }
            let i = (x as usize).min(self.dims[k] as usize - 1);
            idx[k] = i;
            t[k] = x - i as f64;
        }
        let lin = (idx[0] * self.dims[1] as usize + idx[1]) * self.dims[2] as usize + idx[2];
        let at = self.cell_of[lin];
        (at != NO_CELL).then_some((at as usize, t))
    }

    #[inline(always)]
    fn interpolate(&self, at: usize, t: [f64; 3], p: [f64; 3]) -> (f64, [f64; 3]) {
        let m = hermite::monomials(t);
        let (near, patch, c) = self.record_with_patch(at);
        let mut q = [0.0; 4];
        for (k, qk) in q.iter_mut().enumerate() {
            // four partial sums (a fixed order: same bits everywhere), to shorten the add chain
            let ck = &c[k * hermite::N..(k + 1) * hermite::N];
            let mut part = [0.0f64; 4];
            for (mm, cc) in m.chunks_exact(4).zip(ck.chunks_exact(4)) {
                for l in 0..4 {
                    part[l] += mm[l] * f64::from(f32::from_bits(cc[l]));
                }
            }
            *qk = (part[0] + part[1]) + (part[2] + part[3]);
        }
        let gr = self.key.gravitational_constant * self.key.density_kg_m3;
        let (u_near, a_near) =
            if patch.0.is_empty() { self.near_faces(near, p) } else { self.near_patch(near, patch, p) };
        (q[0] + 0.5 * gr * u_near, [q[1] + gr * a_near[0], q[2] + gr * a_near[1], q[3] + gr * a_near[2]])
    }

    /// The near faces' `sum (n . w) I_f` and `-sum n I_f`, face by face.
    fn near_faces(&self, near: &[u32], p: [f64; 3]) -> (f64, [f64; 3]) {
        let (mut u, mut a) = (0.0, [0.0; 3]);
        for &f in near {
            let facet = &self.facets[f as usize];
            let (nd, i) = facet.layer(p);
            u += nd * i;
            let n = facet.normal();
            for c in 0..3 {
                a[c] -= n[c] * i;
            }
        }
        (u, a)
    }

    /// [`FastField::near_faces`] with each distinct vertex's distance and each distinct edge's
    /// logarithm computed once.
    #[inline(always)]
    fn near_patch(
        &self,
        near: &[u32],
        (verts, edges, words): (&[u32], &[u32], &[u32]),
        p: [f64; 3],
    ) -> (f64, [f64; 3]) {
        let v = self.mesh.vertices();
        let mut r = [0.0; PATCH_VERTICES];
        for (rk, &g) in r.iter_mut().zip(verts) {
            *rk = norm(sub(v[g as usize], p));
        }
        let w = |local: u32| sub(v[verts[local as usize] as usize], p);
        let mut l = [0.0; PATCH_EDGES];
        for (lk, &e) in l.iter_mut().zip(edges) {
            let (a, b, face, k) = (e & 0xff, (e >> 8) & 0xff, (e >> 16) & 0xff, (e >> 24) as usize);
            let length = self.facets[near[face as usize] as usize].length(k);
            *lk = crate::gravity::edge_log(w(a), r[a as usize], w(b), r[b as usize], length);
        }
        let (mut u, mut acc) = (0.0, [0.0; 3]);
        for (fi, &f) in near.iter().enumerate() {
            let (cw, ew) = (words[2 * fi], words[2 * fi + 1]);
            let corner = [cw & 0xff, (cw >> 8) & 0xff, (cw >> 16) & 0xff];
            let edge = [ew & 0xff, (ew >> 8) & 0xff, (ew >> 16) & 0xff];
            let facet = &self.facets[f as usize];
            let (nd, i) = facet.layer_shared(corner.map(w), corner.map(|c| r[c as usize]), edge.map(|e| l[e as usize]));
            u += nd * i;
            let n = facet.normal();
            for c in 0..3 {
                acc[c] -= n[c] * i;
            }
        }
        (u, acc)
    }

    /// Grid nodes at the corners of covered cells, as linear indices into the `(n + 1)^3` node
    /// grid, increasing.
    fn node_list(&self) -> Vec<u32> {
        let [nx, ny, nz] = self.dims.map(|d| d as usize + 1);
        let mut used = vec![false; nx * ny * nz];
        for &c in &self.cells {
            let [i, j, k] = self.cell_ijk(c);
            for corner in 0..8 {
                let [di, dj, dk] = hermite::corner(corner);
                used[((i + di) * ny + j + dj) * nz + k + dk] = true;
            }
        }
        (0..used.len()).filter(|&n| used[n]).map(|n| n as u32).collect()
    }

    fn cell_ijk(&self, c: u32) -> [usize; 3] {
        let (ny, nz) = (self.dims[1] as usize, self.dims[2] as usize);
        let c = c as usize;
        [c / (ny * nz), (c / nz) % ny, c % nz]
    }

    /// Exact samples at the nodes, then each cell's interpolant of the far part.
    fn fit(&self, grid: &Grid, near_lists: &[Vec<u32>], progress: &(dyn Fn(u64, u64) + Sync)) -> Vec<f32> {
        let [_, ny, nz] = self.dims.map(|d| d as usize + 1);
        let nodes = self.node_list();
        let node_pos = |n: u32| {
            let n = n as usize;
            grid.node([n / (ny * nz), (n / nz) % ny, n % nz])
        };
        let (total, done) = (nodes.len() as u64, std::sync::atomic::AtomicU64::new(0));
        let every = (total / 1000).max(1);
        // the last count reported: reports go out one at a time and only forwards, so that
        // whoever draws them sees `total` last
        let reported = std::sync::Mutex::new(0u64);
        let samples: Vec<crate::GravitySample> = nodes
            .par_iter()
            .map(|&n| {
                let sample = self.exact.eval(node_pos(n));
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if d % every == 0 || d == total {
                    let mut last = reported.lock().unwrap_or_else(|p| p.into_inner());
                    let now = done.load(std::sync::atomic::Ordering::Relaxed).max(d);
                    if now > *last {
                        *last = now;
                        progress(now, total);
                    }
                }
                sample
            })
            .collect();
        let inverse = hermite::inverse();
        let gr = self.key.gravitational_constant * self.key.density_kg_m3;
        let h = self.key.params.cell_m;
        let per_cell: Vec<[f32; COEFS]> = (0..self.cells.len())
            .into_par_iter()
            .map(|s| {
                let [i, j, k] = self.cell_ijk(self.cells[s]);
                let near = &near_lists[s];
                let mut dof = [[0.0; hermite::N]; 4];
                for corner in 0..8 {
                    let [di, dj, dk] = hermite::corner(corner);
                    let n = (((i + di) * ny + j + dj) * nz + k + dk) as u32;
                    let x = node_pos(n);
                    let sample = &samples[nodes.binary_search(&n).expect("corner nodes are sampled")];
                    let (mut u, mut gu, mut a, mut ga) =
                        (sample.potential, sample.accel, sample.accel, sample.gradient);
                    for &f in near {
                        let facet = &self.facets[f as usize];
                        let nrm = facet.normal();
                        let (nd, li, gi) = facet.layer_with_gradient(x);
                        u -= 0.5 * gr * nd * li;
                        for c in 0..3 {
                            gu[c] -= 0.5 * gr * (-nrm[c] * li + nd * gi[c]);
                            a[c] += gr * nrm[c] * li;
                            for d in 0..3 {
                                ga[c][d] += gr * nrm[c] * gi[d];
                            }
                        }
                    }
                    dof[0][4 * corner] = u;
                    for d in 0..3 {
                        dof[0][4 * corner + 1 + d] = h * gu[d];
                    }
                    for c in 0..3 {
                        dof[1 + c][4 * corner] = a[c];
                        for d in 0..3 {
                            dof[1 + c][4 * corner + 1 + d] = h * ga[c][d];
                        }
                    }
                }
                let mut out = [0.0; COEFS];
                for q in 0..4 {
                    for r in 0..hermite::N {
                        out[q * hermite::N + r] = dot_n(&inverse[r], &dof[q]) as f32;
                    }
                }
                out
            })
            .collect();
        per_cell.into_iter().flatten().collect()
    }
}

/// The key and the size figures, not the megabytes of cells.
impl std::fmt::Debug for FastField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FastField").field("key", &self.key).field("stats", &self.stats()).finish_non_exhaustive()
    }
}

impl crate::field::GravityField for FastField {
    fn accel_potential(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        FastField::accel_potential(self, p)
    }
}

/// Stack buffers of [`FastField::near_patch`]: patches with more distinct vertices or edges
/// are evaluated face by face.
const PATCH_VERTICES: usize = 64;
const PATCH_EDGES: usize = 128;

/// The distinct vertices and edges of the faces `near` and each face's local corners and edges
/// (see [`FastField::records`]), or `None` if they exceed the stack buffers.
#[allow(clippy::type_complexity)]
fn patch(faces: &[[u32; 3]], near: &[u32]) -> Option<(Vec<u32>, Vec<u32>, Vec<u32>)> {
    if near.is_empty() {
        return None;
    }
    let mut verts: Vec<u32> = near.iter().flat_map(|&f| faces[f as usize]).collect();
    verts.sort_unstable();
    verts.dedup();
    if verts.len() > PATCH_VERTICES {
        return None;
    }
    let local = |g: u32| verts.binary_search(&g).expect("vertex of a near face") as u32;
    // (low, high) global ends -> first (face, side) that has the edge, in face order
    let mut keyed: Vec<((u32, u32), u32, u32)> = Vec::with_capacity(3 * near.len());
    for (fi, &f) in near.iter().enumerate() {
        let t = faces[f as usize];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            keyed.push(((a.min(b), a.max(b)), fi as u32, k as u32));
        }
    }
    keyed.sort_unstable();
    keyed.dedup_by_key(|e| e.0);
    if keyed.len() > PATCH_EDGES || near.len() > 255 {
        return None;
    }
    let edges: Vec<u32> = keyed
        .iter()
        .map(|&(_, fi, k)| {
            let t = faces[near[fi as usize] as usize];
            let (a, b) = (local(t[k as usize]), local(t[(k as usize + 1) % 3]));
            a | b << 8 | fi << 16 | k << 24
        })
        .collect();
    let mut words = Vec::with_capacity(2 * near.len());
    for &f in near {
        let t = faces[f as usize];
        let c = t.map(local);
        let e = [0, 1, 2].map(|k| {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            keyed.binary_search_by_key(&(a.min(b), a.max(b)), |x| x.0).expect("edge of a near face") as u32
        });
        words.push(c[0] | c[1] << 8 | c[2] << 16);
        words.push(e[0] | e[1] << 8 | e[2] << 16);
    }
    Some((verts, edges, words))
}

fn dot_n(a: &[f64; hermite::N], b: &[f64; hermite::N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The cell grid: a box around the mesh, padded by the band and one cell.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    pub origin: [f64; 3],
    pub dims: [u32; 3],
    pub cell_m: f64,
}

/// At most this many grid cells (the dense index costs 4 bytes each).
const MAX_GRID_CELLS: f64 = 1.0e9;

impl Grid {
    pub(crate) fn new(mesh: &Mesh, params: &FastFieldParams) -> Result<Grid, AsteroidError> {
        let (lo, hi) = mesh.bounding_box_m();
        let pad = params.band_m.max(params.depth_m) + params.cell_m;
        let origin = lo.map(|x| x - pad);
        let mut dims = [0u32; 3];
        let mut total = 1.0;
        for k in 0..3 {
            let n = ((hi[k] - lo[k] + 2.0 * pad) / params.cell_m).ceil().max(1.0);
            total *= n;
            if total > MAX_GRID_CELLS {
                return Err(AsteroidError::BadFieldParam {
                    name: "cell_m",
                    value: params.cell_m,
                    reason: "too small for this mesh: the grid would exceed 1e9 cells",
                });
            }
            dims[k] = n as u32;
        }
        Ok(Grid { origin, dims, cell_m: params.cell_m })
    }

    pub(crate) fn node(&self, ijk: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.origin[k] + ijk[k] as f64 * self.cell_m)
    }

    fn centre(&self, ijk: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|k| self.origin[k] + (ijk[k] as f64 + 0.5) * self.cell_m)
    }

    fn half_diagonal(&self) -> f64 {
        0.5 * 3f64.sqrt() * self.cell_m
    }

    fn linear(&self, ijk: [usize; 3]) -> u32 {
        ((ijk[0] * self.dims[1] as usize + ijk[1]) * self.dims[2] as usize + ijk[2]) as u32
    }

    /// Calls `visit(cell, centre, distance, nearest point)` for each cell whose centre lies within
    /// `radius` of face `f`, in increasing cell order.
    fn cells_near_face(&self, tri: [[f64; 3]; 3], radius: f64, mut visit: impl FnMut(u32, [f64; 3], f64, [f64; 3])) {
        let mut lo = [0usize; 3];
        let mut hi = [0usize; 3];
        for k in 0..3 {
            let a = tri[0][k].min(tri[1][k]).min(tri[2][k]) - radius;
            let b = tri[0][k].max(tri[1][k]).max(tri[2][k]) + radius;
            // centres at origin + (i + 0.5) h
            let first = ((a - self.origin[k]) / self.cell_m - 0.5).ceil().max(0.0) as usize;
            let last = ((b - self.origin[k]) / self.cell_m - 0.5).floor();
            if last < 0.0 {
                return;
            }
            lo[k] = first;
            hi[k] = (last as usize).min(self.dims[k] as usize - 1);
            if lo[k] > hi[k] {
                return;
            }
        }
        for i in lo[0]..=hi[0] {
            for j in lo[1]..=hi[1] {
                for k in lo[2]..=hi[2] {
                    let c = self.centre([i, j, k]);
                    let q = closest_point_on_triangle(c, tri);
                    let d = norm(sub(c, q));
                    if d <= radius {
                        visit(self.linear([i, j, k]), c, d, q);
                    }
                }
            }
        }
    }

    /// Cells that hold a point between `depth_m` below and `band_m` above the surface: centre
    /// within `depth_m + h` of the surface, or within `band_m + h` and outside (by the nearest
    /// face's normal; a misjudged cell only moves points between the interpolant and the exact
    /// fallback). Increasing linear indices.
    fn covered_cells(&self, mesh: &Mesh, params: &FastFieldParams) -> Vec<u32> {
        let h = self.half_diagonal();
        let reach = params.band_m.max(params.depth_m) + h;
        let total: usize = self.dims.iter().map(|&d| d as usize).product();
        // (distance, outside) of the nearest face seen so far; faces in index order, ties keep the first
        let mut nearest: Vec<(f64, bool)> = vec![(f64::INFINITY, false); total];
        for f in 0..mesh.faces().len() {
            let tri = mesh.triangle(f);
            let n = unit_normal(tri);
            self.cells_near_face(tri, reach, |cell, c, d, q| {
                let slot = &mut nearest[cell as usize];
                if d < slot.0 {
                    *slot = (d, dot(n, sub(c, q)) >= 0.0);
                }
            });
        }
        (0..total as u32)
            .filter(|&c| {
                let (d, outside) = nearest[c as usize];
                d <= params.depth_m + h || (outside && d <= params.band_m + h)
            })
            .collect()
    }

    /// For each of `cells`, the faces within `near_m + h` of its centre, increasing.
    fn near_faces(&self, mesh: &Mesh, cells: &[u32], params: &FastFieldParams) -> Vec<Vec<u32>> {
        let radius = params.near_m + self.half_diagonal();
        let mut out = vec![Vec::new(); cells.len()];
        for f in 0..mesh.faces().len() {
            self.cells_near_face(mesh.triangle(f), radius, |cell, _, _, _| {
                if let Ok(s) = cells.binary_search(&cell) {
                    out[s].push(f as u32);
                }
            });
        }
        out
    }
}

fn unit_normal(t: [[f64; 3]; 3]) -> [f64; 3] {
    let n = crate::mesh::cross(sub(t[1], t[0]), sub(t[2], t[0]));
    let l = norm(n);
    n.map(|x| x / l)
}

/// The point of triangle `t` nearest to `p` (Ericson 2005, Real-Time Collision Detection, 5.1.5).
fn closest_point_on_triangle(p: [f64; 3], t: [[f64; 3]; 3]) -> [f64; 3] {
    let [a, b, c] = t;
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let along = |o: [f64; 3], d: [f64; 3], s: f64| [o[0] + s * d[0], o[1] + s * d[1], o[2] + s * d[2]];
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return along(a, ab, d1 / (d1 - d3));
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return along(a, ac, d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return along(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    [a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_regions() {
        let t = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let q = closest_point_on_triangle([0.2, 0.2, 1.0], t);
        assert!(norm(sub(q, [0.2, 0.2, 0.0])) < 1e-15, "{q:?}");
        assert_eq!(closest_point_on_triangle([-1.0, -1.0, 0.0], t), [0.0, 0.0, 0.0]);
        assert_eq!(closest_point_on_triangle([2.0, -0.5, 0.3], t), [1.0, 0.0, 0.0]);
        assert_eq!(closest_point_on_triangle([0.5, -2.0, 0.0], t), [0.5, 0.0, 0.0]);
        let q = closest_point_on_triangle([1.0, 1.0, 0.0], t);
        assert!((q[0] - 0.5).abs() < 1e-15 && (q[1] - 0.5).abs() < 1e-15);
    }

    /// The shared-vertex path and the face-by-face path agree to rounding.
    #[test]
    fn patch_matches_face_by_face() {
        let mesh = Mesh::cube(1.0).unwrap();
        let poly = Polyhedron::new(&mesh, 2000.0, crate::GRAVITATIONAL_CONSTANT).unwrap();
        let params = FastFieldParams { cell_m: 0.2, near_m: 0.3, band_m: 0.4, depth_m: 0.1, far_m: 1e4 };
        let field = FastField::build(&poly, &mesh, &params).unwrap();
        let mut checked = 0;
        for i in 0..400 {
            let p = [-1.3 + 0.0067 * i as f64, 0.9 - 0.003 * i as f64, 1.0 + 0.2 * ((i % 7) as f64 - 3.0) / 3.0];
            let Some((at, _)) = field.locate(p) else { continue };
            let (near, patch, _) = field.record_with_patch(at);
            if patch.0.is_empty() {
                continue;
            }
            let (u1, a1) = field.near_faces(near, p);
            let (u2, a2) = field.near_patch(near, patch, p);
            assert!((u1 - u2).abs() <= 1e-12 * u1.abs().max(1e-3), "{p:?}: {u1} {u2}");
            assert!(norm(sub(a1, a2)) <= 1e-12 * norm(a1).max(1e-3), "{p:?}: {a1:?} {a2:?}");
            checked += 1;
        }
        assert!(checked > 100, "{checked}");
    }

    #[test]
    fn params_are_checked() {
        for (p, name) in [
            (FastFieldParams { cell_m: 0.0, ..Default::default() }, "cell_m"),
            (FastFieldParams { near_m: -1.0, ..Default::default() }, "near_m"),
            (FastFieldParams { band_m: f64::NAN, ..Default::default() }, "band_m"),
            (FastFieldParams { far_m: 0.0, ..Default::default() }, "far_m"),
        ] {
            match p.validate() {
                Err(AsteroidError::BadFieldParam { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
