//! Degrees and connected components of the unit-disc communication graph.

use hopswarm_metrics::{components, degree_stats, degrees, DegreeStats, P2};
use proptest::prelude::*;

#[test]
fn hand_made_graph() {
    // Path a-b-c (spacing 5 = R_c, inclusive), isolated d, pair e-f.
    let pts = [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [20.0, 20.0], [40.0, 0.0], [43.0, 4.0]];
    assert_eq!(degrees(&pts, 5.0), vec![1, 2, 1, 0, 1, 1]);
    assert_eq!(components(&pts, 5.0), 3);
    let s = degree_stats(&pts, 5.0);
    assert_eq!(s, DegreeStats { mean: 1.0, min: 0 });
    // Just below the spacing: every link of length exactly 5 breaks.
    assert_eq!(degrees(&pts, 4.999), vec![0, 0, 0, 0, 0, 0]);
    assert_eq!(components(&pts, 4.999), 6);
    // Large range: complete graph.
    assert_eq!(degrees(&pts, 1e3), vec![5; 6]);
    assert_eq!(components(&pts, 1e3), 1);
}

#[test]
fn triangle_and_square() {
    let tri = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.8]];
    assert_eq!(degrees(&tri, 1.0), vec![2, 2, 2]);
    let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    assert_eq!(degrees(&sq, 1.0), vec![2, 2, 2, 2]); // diagonals sqrt(2) > 1
    assert_eq!(degrees(&sq, 1.5), vec![3, 3, 3, 3]);
    assert_eq!(components(&sq, 1.0), 1);
}

#[test]
fn empty_and_invalid() {
    assert!(degrees(&[], 5.0).is_empty());
    assert_eq!(components(&[], 5.0), 0);
    assert_eq!(DegreeStats::of(&[]), DegreeStats { mean: 0.0, min: 0 });
    let pts = [[0.0, 0.0], [1.0, 0.0]];
    assert_eq!(degrees(&pts, -1.0), vec![0, 0]);
    assert_eq!(components(&pts, f64::NAN), 2);
    assert_eq!(degrees(&[[f64::NAN, 0.0], [0.0, 0.0]], 5.0), vec![0, 0]);
    assert_eq!(components(&pts, 0.0), 2);
    assert_eq!(components(&[[1.0, 1.0], [1.0, 1.0]], 0.0), 1); // coincident, distance 0 <= 0
}

fn bfs_components(pts: &[P2], r: f64) -> usize {
    let n = pts.len();
    let mut seen = vec![false; n];
    let mut count = 0;
    for s in 0..n {
        if seen[s] {
            continue;
        }
        count += 1;
        seen[s] = true;
        let mut queue = vec![s];
        while let Some(i) = queue.pop() {
            for j in 0..n {
                let d2 = (pts[i][0] - pts[j][0]).powi(2) + (pts[i][1] - pts[j][1]).powi(2);
                if !seen[j] && d2 <= r * r {
                    seen[j] = true;
                    queue.push(j);
                }
            }
        }
    }
    count
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// 1 <= components <= n, equal to a BFS count; degrees sum to an even number.
    #[test]
    fn components_in_range(pts in proptest::collection::vec((0.0f64..30.0, 0.0f64..30.0), 1..60), r in 0.0f64..10.0) {
        let pts: Vec<P2> = pts.iter().map(|&(x, y)| [x, y]).collect();
        let c = components(&pts, r);
        prop_assert!(c >= 1 && c <= pts.len());
        prop_assert_eq!(c, bfs_components(&pts, r));
        let sum: u32 = degrees(&pts, r).iter().map(|&d| u32::from(d)).sum();
        prop_assert_eq!(sum % 2, 0);
    }

    /// A chain whose consecutive points are within range is one component, in any order.
    #[test]
    fn chain_is_connected(
        steps in proptest::collection::vec((0.0f64..1.0, 0.0f64..std::f64::consts::TAU), 1..50),
        r in 0.5f64..6.0,
        rot in 0usize..50,
    ) {
        let mut p = [0.0, 0.0];
        let mut pts = vec![p];
        for &(f, a) in &steps {
            p = [p[0] + 0.999 * f * r * a.cos(), p[1] + 0.999 * f * r * a.sin()];
            pts.push(p);
        }
        let k = rot % pts.len();
        pts.rotate_left(k);
        prop_assert_eq!(components(&pts, r), 1);
        prop_assert!(DegreeStats::of(&degrees(&pts, r)).min >= 1);
    }
}
