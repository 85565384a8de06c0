//! Communication graph: degrees and connected components of the unit-disc graph.

use crate::P2;

fn linked(p: P2, q: P2, r2: f64) -> bool {
    let dx = p[0] - q[0];
    let dy = p[1] - q[1];
    dx * dx + dy * dy <= r2
}

/// Squared range, or `None` when nothing can be linked (`comm_range` negative or NaN).
fn range2(comm_range: f64) -> Option<f64> {
    (comm_range >= 0.0).then_some(comm_range * comm_range)
}

/// For each point, the number of *other* points within `comm_range` (distance `<= comm_range`,
/// compared as squared distances). Saturates at `u16::MAX`. A negative or NaN range links nothing;
/// a point with a non-finite coordinate links nothing. O(n²).
pub fn degrees(points: &[P2], comm_range: f64) -> Vec<u16> {
    let mut deg = vec![0u16; points.len()];
    let Some(r2) = range2(comm_range) else {
        return deg;
    };
    for i in 0..points.len() {
        for j in (i + 1)..points.len() {
            if linked(points[i], points[j], r2) {
                deg[i] = deg[i].saturating_add(1);
                deg[j] = deg[j].saturating_add(1);
            }
        }
    }
    deg
}

/// Summary of a degree vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DegreeStats {
    /// Mean degree (the paper's `D_ach`, eq (15)); 0 for no landers.
    pub mean: f64,
    /// Minimum degree; 0 for no landers.
    pub min: u16,
}

impl DegreeStats {
    /// Mean and minimum of `degrees` (empty: both 0).
    pub fn of(degrees: &[u16]) -> Self {
        if degrees.is_empty() {
            return Self { mean: 0.0, min: 0 };
        }
        let sum: u64 = degrees.iter().map(|&d| u64::from(d)).sum();
        Self { mean: sum as f64 / degrees.len() as f64, min: degrees.iter().copied().min().unwrap_or(0) }
    }
}

/// `DegreeStats::of(&degrees(points, comm_range))`.
pub fn degree_stats(points: &[P2], comm_range: f64) -> DegreeStats {
    DegreeStats::of(&degrees(points, comm_range))
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Number of connected components of the graph linking points within `comm_range` (same link
/// rule as [`degrees`]); 0 for no points, `n` when nothing is linked. Union-find, O(n²).
pub fn components(points: &[P2], comm_range: f64) -> usize {
    let n = points.len();
    let Some(r2) = range2(comm_range) else {
        return n;
    };
    let mut parent: Vec<usize> = (0..n).collect();
    let mut size = vec![1usize; n];
    let mut count = n;
    for i in 0..n {
        for j in (i + 1)..n {
            if linked(points[i], points[j], r2) {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                if a != b {
                    let (big, small) = if size[a] >= size[b] { (a, b) } else { (b, a) };
                    parent[small] = big;
                    size[big] += size[small];
                    count -= 1;
                }
            }
        }
    }
    count
}
