//! A uniform grid of square cells over a set of points, for fixed-radius neighbour search.
//!
//! Contract: after [`CellGrid::build`] with reach `reach_m` and span `s`, every indexed point
//! within `reach_m` of a query point `p` in each coordinate (so also every point within
//! `reach_m` in Euclidean distance) lies in the (2s + 1) x (2s + 1) cells around `p`'s cell,
//! which [`CellGrid::rows_near`] lists. Cells are at least `reach_m / s` wide (`1 + 1e-6` times
//! it, so rounding in the cell index never puts such points s + 1 cells apart; wider when the
//! points spread over more cells than the grid allows), so the grid only prunes: callers apply
//! their own exact test to each candidate. Within each cell the points are in the order they
//! were indexed (a stable counting sort by cell), with their positions copied alongside.
//!
//! The grid's floats never reach a result: it decides which pairs are examined, never how
//! they are computed.

use hopswarm_proto::V2;

/// Relative widening of the cells over reach / span, far above the rounding of the cell index.
const WIDEN: f64 = 1e-6;

/// A reusable uniform grid (buffers kept between builds).
#[derive(Clone, Debug, Default)]
pub(crate) struct CellGrid {
    origin: V2,
    inv_cell: f64,
    dims: [usize; 2],
    span: usize,
    /// Cell c's points are `ids[start[c]..start[c + 1]]`, at `points[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    ids: Vec<u32>,
    points: Vec<V2>,
    /// Cell of each indexed point, in indexing order.
    cell_of: Vec<u32>,
}

impl CellGrid {
    /// Index the points `positions[i]` for `i` in `ids` for queries of reach `reach_m` over
    /// `span` cells each way. Returns false (and the grid must not be queried) when it cannot
    /// be used: no point, a non-finite coordinate, a reach that is not finite and positive.
    pub(crate) fn build(
        &mut self,
        positions: &[V2],
        ids: impl Iterator<Item = usize> + Clone,
        reach_m: f64,
        span: usize,
    ) -> bool {
        if !(reach_m.is_finite() && reach_m > 0.0) || span == 0 {
            return false;
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut count = 0usize;
        for i in ids.clone() {
            let p = positions[i];
            if !(p[0].is_finite() && p[1].is_finite()) {
                return false;
            }
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            count += 1;
        }
        if count == 0 || count > u32::MAX as usize / 2 {
            return false;
        }
        // at most about four cells per point (and never fewer than 64 allowed)
        let max_cells = (4 * count + 64) as f64;
        let extent = [hi[0] - lo[0], hi[1] - lo[1]];
        let mut cell = (reach_m * (1.0 + WIDEN) / span as f64).max(extent[0].max(extent[1]) / max_cells);
        if !cell.is_finite() {
            return false;
        }
        let cells_for = |cell: f64| ((extent[0] / cell).floor() + 1.0) * ((extent[1] / cell).floor() + 1.0);
        while cells_for(cell) > max_cells {
            cell *= (cells_for(cell) / max_cells).sqrt().max(1.05);
        }
        self.origin = lo;
        self.inv_cell = 1.0 / cell;
        self.dims = [(extent[0] / cell) as usize + 1, (extent[1] / cell) as usize + 1];
        self.span = span;
        let cells = self.dims[0] * self.dims[1];

        self.cell_of.clear();
        self.start.clear();
        self.start.resize(cells + 1, 0);
        for i in ids.clone() {
            let c = self.cell(positions[i]);
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        self.ids.clear();
        self.ids.resize(count, 0);
        self.points.clear();
        self.points.resize(count, [0.0; 2]);
        // fill each cell in indexing order; `start[c]` is advanced as a cursor, then restored
        for (k, i) in ids.enumerate() {
            let c = self.cell_of[k] as usize;
            let at = self.start[c] as usize;
            self.ids[at] = i as u32;
            self.points[at] = positions[i];
            self.start[c] += 1;
        }
        for c in (1..=cells).rev() {
            self.start[c] = self.start[c - 1];
        }
        self.start[0] = 0;
        true
    }

    /// The cell of `p` (clamped into the grid: points outside it belong to the border cells).
    fn cell_xy(&self, p: V2) -> [usize; 2] {
        let mut out = [0usize; 2];
        for k in 0..2 {
            let t = (p[k] - self.origin[k]) * self.inv_cell;
            // `as` saturates (NaN to 0), so any point maps to a valid cell
            out[k] = (t.max(0.0) as usize).min(self.dims[k] - 1);
        }
        out
    }

    fn cell(&self, p: V2) -> usize {
        let [x, y] = self.cell_xy(p);
        y * self.dims[0] + x
    }

    /// The indexed points in the cells within `span` of `p`'s cell, one row of cells at a time
    /// as (ids, positions): a superset of those within the reach of `p`.
    pub(crate) fn rows_near(&self, p: V2) -> impl Iterator<Item = (&[u32], &[V2])> + '_ {
        let [x, y] = self.cell_xy(p);
        let s = self.span;
        let (x0, x1) = (x.saturating_sub(s), (x + s).min(self.dims[0] - 1));
        let (y0, y1) = (y.saturating_sub(s), (y + s).min(self.dims[1] - 1));
        (y0..=y1).map(move |cy| {
            let row = cy * self.dims[0];
            let (a, b) = (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize);
            (&self.ids[a..b], &self.points[a..b])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_near_list_every_point_within_reach() {
        let mut rnd = crate::test_rng::uniform(0x2545_f491_4f6c_dd1du64);
        let mut grid = CellGrid::default();
        for round in 0..60 {
            let n = 1 + round * 3;
            let scale = [1.0, 30.0, 1e4][round % 3];
            let pts: Vec<V2> = (0..n).map(|_| [scale * (rnd() - 0.5), scale * rnd()]).collect();
            let reach = [0.5, 5.0, 0.01][round % 3];
            let span = 1 + round % 4;
            assert!(grid.build(&pts, 0..n, reach, span));
            for p in &pts {
                let mut near = Vec::new();
                for (ids, at) in grid.rows_near(*p) {
                    for (&i, q) in ids.iter().zip(at) {
                        assert_eq!(pts[i as usize], *q);
                        near.push(i as usize);
                    }
                }
                near.sort_unstable();
                let before = near.len();
                near.dedup();
                assert_eq!(near.len(), before, "a point listed twice");
                for (j, q) in pts.iter().enumerate() {
                    if (p[0] - q[0]).abs() <= reach && (p[1] - q[1]).abs() <= reach {
                        assert!(near.binary_search(&j).is_ok(), "round {round}: {j} missing");
                    }
                }
            }
        }
    }

    #[test]
    fn unusable_inputs_are_refused() {
        let mut grid = CellGrid::default();
        assert!(!grid.build(&[[0.0, 0.0]], 0..1, 0.0, 1));
        assert!(!grid.build(&[[0.0, 0.0]], 0..1, f64::NAN, 1));
        assert!(!grid.build(&[[0.0, 0.0]], 0..1, 1.0, 0));
        assert!(!grid.build(&[[f64::NAN, 0.0]], 0..1, 1.0, 1));
        assert!(!grid.build(&[], 0..0, 1.0, 1));
        assert!(grid.build(&[[-1e300, 0.0], [1e300, 1e300]], 0..2, 1.0, 2));
        assert!(!grid.build(&[[-f64::MAX, 0.0], [f64::MAX, 0.0]], 0..2, 1.0, 1));
    }
}
