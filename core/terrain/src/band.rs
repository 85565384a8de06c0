//! The near-surface band: a uniform grid whose cells list the triangles that can be nearest to
//! any point of the cell that is within `band_m` of the surface, so contact probes scan a few
//! triangles instead of walking the tree.
//!
//! Contract (`reach = half-diagonal + band_m`, cells of edge `cell_m`, `band_m >= 0.15 cell_m`):
//! - a cell lists every triangle within `reach` of its centre. For a point `p` of the cell whose
//!   nearest triangle is within `band_m`, that triangle is within `reach` of the centre, so it
//!   is listed: when the nearest listed triangle is within `band_m`, it is the global nearest;
//! - a cell that lists nothing is wholly farther than `band_m` from the surface and on one side
//!   of it; that side is the side of the previous cell's centre along `z` (a surface point
//!   between two neighbouring centres is within `cell_m <= reach` of both, which would list
//!   it), starting outside in the margin cell, and is kept as one bit per cell.
//!
//! Queries with `max_dist_m > band_m`, or that the band cannot decide, fall back to the tree.

use nalgebra::{Point3, Vector3};
use parry3d_f64::query::{PointQuery, PointQueryWithLocation};
use parry3d_f64::shape::{Triangle, TrianglePointLocation};

/// The nearest triangle found in a cell.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Nearest {
    pub tri: u32,
    pub point: Point3<f64>,
    pub location: TrianglePointLocation,
}

/// What the band knows about a query.
#[derive(Clone, Copy, Debug)]
pub(crate) enum BandAnswer {
    /// The global nearest triangle (within `band_m`).
    Nearest(Nearest),
    /// The point is outside and farther than `band_m` (so farther than the query's limit).
    OutsideBeyond,
    /// The point is farther than `band_m` from the surface, on an unknown side, and at most
    /// `upper_bound_m` from it (the nearest listed triangle).
    Between { upper_bound_m: f64 },
    /// Ask the tree.
    Unknown,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct Band {
    origin: Point3<f64>,
    cell_m: f64,
    band_m: f64,
    dims: [usize; 3],
    triangles: Vec<Triangle>,
    /// Listing cells of column `(i, j)` are `col_start[c]..col_start[c + 1]`, sorted by `k`.
    col_start: Vec<u32>,
    cell_k: Vec<u32>,
    /// Triangles of listing cell `n` are `tris[tri_start[n]..tri_start[n + 1]]`.
    tri_start: Vec<u32>,
    tris: Vec<u32>,
    /// One bit per cell (linear index `(i ny + j) nz + k`): the cell's centre is inside.
    inside: Vec<u64>,
}

/// The pseudo-normal side test: is `p`, whose nearest surface point `q` is at `location` on
/// triangle `tri`, inside?
pub(crate) type SideTest<'a> = &'a dyn Fn(&Point3<f64>, u32, &Point3<f64>, TrianglePointLocation) -> bool;

/// The band is at least this thick, m (contact queries ask for centimetres to decimetres).
const MIN_BAND_M: f64 = 2.0;
/// Cells per mean edge length, and at most this many cells along the longest axis.
const CELLS_PER_EDGE: f64 = 6.0;
const MAX_CELLS_ALONG: f64 = 256.0;

fn centre(origin: Point3<f64>, cell_m: f64, i: usize, j: usize, k: usize) -> Point3<f64> {
    origin + Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * cell_m
}

/// The (cell, triangle) pairs within `reach` of each other, packed as `cell << 32 | triangle` and
/// sorted, so that a cell's triangles are adjacent.
fn cell_pairs(triangles: &[Triangle], origin: Point3<f64>, cell_m: f64, dims: [usize; 3], reach: f64) -> Vec<u64> {
    let [_, ny, nz] = dims;
    let cell_of = |x: f64, k: usize| (((x - origin[k]) / cell_m).floor().max(0.0) as usize).min(dims[k] - 1);
    let mut pairs: Vec<u64> = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        let n = tri.scaled_normal().normalize();
        let tlo = tri.a.inf(&tri.b).inf(&tri.c);
        let thi = tri.a.sup(&tri.b).sup(&tri.c);
        for i in cell_of(tlo.x - reach, 0)..=cell_of(thi.x + reach, 0) {
            for j in cell_of(tlo.y - reach, 1)..=cell_of(thi.y + reach, 1) {
                for k in cell_of(tlo.z - reach, 2)..=cell_of(thi.z + reach, 2) {
                    let c = centre(origin, cell_m, i, j, k);
                    if n.dot(&(c - tri.a)).abs() <= reach && tri.distance_to_local_point(&c, false) <= reach {
                        pairs.push(((((i * ny + j) * nz + k) as u64) << 32) | t as u64);
                    }
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// The sorted pairs as compressed columns: each (x, y) column's first listed cell
/// (`col_start`), each listed cell's height and first triangle (`cell_k`, `tri_start`), and
/// the triangles of the cells one after another (`tris`).
fn columns(pairs: &[u64], dims: [usize; 3]) -> (Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>) {
    let [nx, ny, nz] = dims;
    let mut col_count = vec![0u32; nx * ny];
    let (mut cell_k, mut tri_start, mut tris) = (Vec::new(), Vec::new(), Vec::with_capacity(pairs.len()));
    let mut last = u64::MAX;
    for &pair in pairs {
        let lin = pair >> 32;
        if lin != last {
            last = lin;
            let lin = lin as usize;
            col_count[lin / nz] += 1;
            cell_k.push((lin % nz) as u32);
            tri_start.push(tris.len() as u32);
        }
        tris.push(pair as u32);
    }
    tri_start.push(tris.len() as u32);
    let mut col_start = Vec::with_capacity(nx * ny + 1);
    let mut acc = 0u32;
    col_start.push(0);
    for c in &col_count {
        acc += c;
        col_start.push(acc);
    }
    (col_start, cell_k, tri_start, tris)
}

impl Band {
    /// Builds the band for `triangles` inside the box `lo..hi`; `is_inside(p, tri, q, location)`
    /// is the pseudo-normal side test for `p` whose nearest point `q` on triangle `tri` is at
    /// `location`.
    pub(crate) fn new(triangles: Vec<Triangle>, lo: Point3<f64>, hi: Point3<f64>, is_inside: SideTest<'_>) -> Band {
        let extent = hi - lo;
        let edge_sum: f64 =
            triangles.iter().map(|t| (t.b - t.a).norm() + (t.c - t.b).norm() + (t.a - t.c).norm()).sum();
        let mean_edge = edge_sum / (3.0 * triangles.len() as f64);
        let cell_m = (mean_edge / CELLS_PER_EDGE).max(extent.max() / MAX_CELLS_ALONG);
        let band_m = MIN_BAND_M.max(0.15 * cell_m);
        // (A hair wider than the contract needs, against rounding in the distances.)
        let reach = (0.5 * 3f64.sqrt() * cell_m + band_m) * (1.0 + 1e-9);
        let origin = lo - Vector3::repeat(cell_m);
        let dims = [0, 1, 2].map(|k| (extent[k] / cell_m).ceil() as usize + 2);
        let [nx, ny, nz] = dims;
        let pairs = cell_pairs(&triangles, origin, cell_m, dims, reach);
        let (col_start, cell_k, tri_start, tris) = columns(&pairs, dims);
        let mut band = Band {
            origin,
            cell_m,
            band_m,
            dims,
            triangles,
            col_start,
            cell_k,
            tri_start,
            tris,
            inside: vec![0u64; (nx * ny * nz).div_ceil(64)],
        };
        band.mark_inside(is_inside);
        band
    }

    /// The centre of cell `(i, j, k)`.
    fn centre(&self, i: usize, j: usize, k: usize) -> Point3<f64> {
        centre(self.origin, self.cell_m, i, j, k)
    }

    /// Mark the cells whose centre is inside, walking each column upwards: a listed cell takes
    /// the side of its nearest triangle, an empty one the side of the listed cell below it.
    fn mark_inside(&mut self, is_inside: SideTest<'_>) {
        let [nx, ny, nz] = self.dims;
        for i in 0..nx {
            for j in 0..ny {
                let col = i * ny + j;
                let mut side_inside = false;
                let mut next = self.col_start[col] as usize;
                let end = self.col_start[col + 1] as usize;
                for k in 0..nz {
                    if next < end && self.cell_k[next] as usize == k {
                        let c = self.centre(i, j, k);
                        let near = self.nearest_listed(next, &c).0;
                        side_inside = is_inside(&c, near.tri, &near.point, near.location);
                        next += 1;
                    }
                    if side_inside {
                        let lin = (i * ny + j) * nz + k;
                        self.inside[lin / 64] |= 1 << (lin % 64);
                    }
                }
            }
        }
    }

    /// The band's thickness, m: queries with larger limits go to the tree.
    pub(crate) fn band_m(&self) -> f64 {
        self.band_m
    }

    /// What the band knows about `p` for a query limited to `max_dist_m`.
    pub(crate) fn query(&self, p: &Point3<f64>, max_dist_m: f64) -> BandAnswer {
        if self.triangles.is_empty() || max_dist_m > self.band_m {
            return BandAnswer::Unknown;
        }
        let u = (p - self.origin) / self.cell_m;
        let idx = [u.x, u.y, u.z];
        if !idx.iter().zip(&self.dims).all(|(x, &n)| *x >= 0.0 && *x < n as f64) {
            return BandAnswer::Unknown;
        }
        let [i, j, k] = idx.map(|x| x as usize);
        let col = i * self.dims[1] + j;
        let cells = self.col_start[col] as usize..self.col_start[col + 1] as usize;
        match self.cell_k[cells.clone()].iter().position(|&ck| ck as usize == k) {
            Some(n) => {
                let (near, d) = self.nearest_listed(cells.start + n, p);
                if d <= self.band_m {
                    BandAnswer::Nearest(near)
                } else {
                    BandAnswer::Between { upper_bound_m: d }
                }
            }
            None => {
                let lin = (col * self.dims[2]) + k;
                if self.inside[lin / 64] >> (lin % 64) & 1 == 1 {
                    BandAnswer::Unknown
                } else {
                    BandAnswer::OutsideBeyond
                }
            }
        }
    }

    /// The triangles listed by the cell containing `p` (every triangle within `band_m` of `p` is
    /// among them), or `None` when `p` is off the grid or in a cell that lists nothing (then
    /// nothing is within `band_m` of `p`).
    pub(crate) fn listed_near(&self, p: &Point3<f64>) -> Option<&[u32]> {
        if self.triangles.is_empty() {
            return None;
        }
        let u = (p - self.origin) / self.cell_m;
        let idx = [u.x, u.y, u.z];
        if !idx.iter().zip(&self.dims).all(|(x, &n)| *x >= 0.0 && *x < n as f64) {
            return None;
        }
        let [i, j, k] = idx.map(|x| x as usize);
        let col = i * self.dims[1] + j;
        let cells = self.col_start[col] as usize..self.col_start[col + 1] as usize;
        let n = cells.start + self.cell_k[cells].iter().position(|&ck| ck as usize == k)?;
        Some(&self.tris[self.tri_start[n] as usize..self.tri_start[n + 1] as usize])
    }

    /// Triangle `t`.
    pub(crate) fn triangle(&self, t: u32) -> &Triangle {
        &self.triangles[t as usize]
    }

    /// The nearest of listing cell `n`'s triangles to `p` (the first on ties) and its distance.
    fn nearest_listed(&self, n: usize, p: &Point3<f64>) -> (Nearest, f64) {
        let list = &self.tris[self.tri_start[n] as usize..self.tri_start[n + 1] as usize];
        let mut best: Option<(Nearest, f64)> = None;
        for &t in list {
            let (proj, location) = self.triangles[t as usize].project_local_point_and_get_location(p, false);
            let d = (p - proj.point).norm();
            if best.is_none_or(|b| d < b.1) {
                best = Some((Nearest { tri: t, point: proj.point, location }, d));
            }
        }
        best.expect("a listing cell lists at least one triangle")
    }
}
