//! Convex hull area (the paper's eq (13) over the hull) and the verbatim shoelace formula.

mod common;

use common::Rng;
use hopswarm_metrics::{convex_hull, convex_hull_area, shoelace_area, P2};
use proptest::prelude::*;

fn tri_area(a: P2, b: P2, c: P2) -> f64 {
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
}

#[test]
fn unit_square_in_any_order_is_one() {
    // Expected: 1 (area of the unit square), exactly, for all 24 orders of its corners.
    let c = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut perms = vec![];
    for a in 0..4 {
        for b in 0..4 {
            for d in 0..4 {
                for e in 0..4 {
                    let idx = [a, b, d, e];
                    let mut seen = [false; 4];
                    idx.iter().for_each(|&i| seen[i] = true);
                    if seen.iter().all(|&x| x) {
                        perms.push(idx.map(|i| c[i]));
                    }
                }
            }
        }
    }
    assert_eq!(perms.len(), 24);
    for p in &perms {
        assert_eq!(convex_hull_area(p), 1.0);
    }
    // The verbatim eq (13) depends on the order: the crossed order [0,2,1,3] gives 0.
    assert_eq!(shoelace_area(&[c[0], c[2], c[1], c[3]]), 0.0);
    assert_eq!(shoelace_area(&c), 1.0);
}

#[test]
fn paper_corner_landers_give_900() {
    // Paper eqs (13)-(14): four corner landers of the 30 x 30 area give A = 900, A_n = 1 whatever
    // R_s (one reason the disc-union coverage replaces eq (13)).
    let pts = [[0.0, 30.0], [30.0, 0.0], [0.0, 0.0], [30.0, 30.0], [15.0, 15.0]];
    assert_eq!(convex_hull_area(&pts), 900.0);
}

#[test]
fn degenerate_inputs_are_zero() {
    assert_eq!(convex_hull_area(&[]), 0.0);
    assert_eq!(convex_hull_area(&[[1.0, 2.0]]), 0.0);
    assert_eq!(convex_hull_area(&[[1.0, 2.0], [3.0, 4.0]]), 0.0);
    assert_eq!(convex_hull_area(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]), 0.0);
    assert_eq!(convex_hull_area(&[[1.0, 1.0]; 5]), 0.0);
    assert_eq!(convex_hull_area(&[[0.0, 0.0], [1.0, 0.0], [f64::NAN, 5.0], [0.0, 1.0]]), 0.5);
}

#[test]
fn hull_is_counter_clockwise() {
    let mut rng = Rng(5);
    let pts: Vec<P2> = (0..50).map(|_| [rng.range(0.0, 30.0), rng.range(0.0, 30.0)]).collect();
    let h = convex_hull(&pts);
    for i in 0..h.len() {
        let (a, b, c) = (h[i], h[(i + 1) % h.len()], h[(i + 2) % h.len()]);
        let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        assert!(cross > 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Hull area >= every triangle of the points, <= the bounding box, and order-independent.
    #[test]
    fn hull_area_bounds(pts in proptest::collection::vec((-50.0f64..50.0, -50.0f64..50.0), 3..25)) {
        let pts: Vec<P2> = pts.iter().map(|&(x, y)| [x, y]).collect();
        let a = convex_hull_area(&pts);
        for i in 0..pts.len() {
            for j in (i + 1)..pts.len() {
                for k in (j + 1)..pts.len() {
                    let t = tri_area(pts[i], pts[j], pts[k]);
                    prop_assert!(a >= t * (1.0 - 1e-12) - 1e-9, "hull {a} < triangle {t}");
                }
            }
        }
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for p in &pts {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        prop_assert!(a <= (hi[0] - lo[0]) * (hi[1] - lo[1]) * (1.0 + 1e-12));
        let mut rev = pts.clone();
        rev.reverse();
        prop_assert_eq!(convex_hull_area(&rev).to_bits(), a.to_bits());
    }
}
