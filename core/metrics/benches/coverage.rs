//! Benchmark of [`CoverageGrid::coverage_with`]: the paper's 30 x 30 area with 8 obstacles,
//! sensing radius 2.5, N = 40, 65 and 127 sensors spread at random, at 200 rows (the design
//! search's per-step coverage) and 1000 rows (the default). Prints the best time per call over
//! a few thousand calls and a checksum of the results (equal between builds iff the values are).
//!
//! `cargo bench -p hopswarm-metrics --bench coverage`

use hopswarm_metrics::{CoverageGrid, CoverageScratch, Disc, Rect};
use std::time::Instant;

/// A fixed pseudo-random stream, uniform in [0, 1).
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = hopswarm_rng::SplitMix64(seed);
    move || rng.unit()
}

fn main() {
    let mut rnd = stream(0x9e37_79b9_7f4a_7c15);
    let rect = Rect { min: [-15.0, -15.0], max: [15.0, 15.0] };
    let obstacles: Vec<Disc> = (0..8)
        .map(|_| Disc { center: [30.0 * rnd() - 15.0, 30.0 * rnd() - 15.0], radius: 0.3 + 0.7 * rnd() })
        .collect();
    let mut checksum = 0u64;
    for rows in [200usize, 1000] {
        let grid = CoverageGrid::new(rect, &obstacles, rows);
        for n in [40usize, 65, 127] {
            // 50 swarms, from bunched up (a 10 x 10 m box) to spread over the area
            let swarms: Vec<Vec<[f64; 2]>> = (0..50)
                .map(|k| {
                    let side = 10.0 + 20.0 * k as f64 / 49.0;
                    (0..n).map(|_| [side * (rnd() - 0.5), side * (rnd() - 0.5)]).collect()
                })
                .collect();
            let mut scratch = CoverageScratch::default();
            let mut best = f64::INFINITY;
            for _ in 0..20 {
                let t0 = Instant::now();
                for s in &swarms {
                    let c = grid.coverage_with(&mut scratch, s, 2.5);
                    checksum = checksum.rotate_left(5) ^ c.fraction.to_bits();
                }
                best = best.min(t0.elapsed().as_secs_f64() / swarms.len() as f64);
            }
            println!("rows {rows:4} N {n:3}: {:6.2} us/call", best * 1e6);
        }
    }
    println!("checksum {checksum:016x}");
}
