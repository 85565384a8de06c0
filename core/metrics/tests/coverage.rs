//! Validation of `CoverageGrid` against analytic areas and an exact Green's-theorem reference.
//!
//! Tolerance everywhere: the grid's own `error_bound` (a bound on the fraction error, see the
//! crate docs), unless an exact result is expected.

mod common;

use common::{discs, exact_covered_area, exact_free_area, lens_area, Rng};
use hopswarm_metrics::{Coverage, CoverageGrid, CoverageScratch, Disc, Rect, DEFAULT_ROWS, P2};
use proptest::prelude::*;
use std::f64::consts::PI;

/// The paper's 30 x 30 target area (Kalita et al. 2017, Sec. 7, eq (14)).
const AREA: Rect = Rect { min: [0.0, 0.0], max: [30.0, 30.0] };
/// Paper's sensing radius R_s (Kalita et al. 2017, Sec. 6).
const RS: f64 = 2.5;

fn assert_within(c: &Coverage, exact_fraction: f64, what: &str) {
    let err = (c.fraction - exact_fraction).abs();
    assert!(
        err <= c.error_bound,
        "{what}: fraction {} exact {} err {err:e} > bound {:e}",
        c.fraction,
        exact_fraction,
        c.error_bound
    );
    assert!(c.error_bound <= c.strict_error_bound, "{what}: model bound above strict bound");
}

#[test]
fn single_disc_inside_is_pi_r_squared() {
    // Expected: π r² (area of a disc). Tolerance: error_bound.
    let g = CoverageGrid::with_default_rows(AREA, &[]);
    assert_eq!(g.free_area(), 900.0);
    let c = g.coverage(&[[10.3, 12.7]], RS);
    assert_within(&c, PI * RS * RS / 900.0, "single disc");
    assert!(c.error_bound < 5e-5, "{}", c.error_bound);
}

#[test]
fn disc_cut_by_rect_edges_is_half_disc() {
    // Expected: π r² / 2 (a disc centred on an edge line). Left edge (clipped in x) and bottom edge
    // (a row boundary). Tolerance: error_bound.
    let g = CoverageGrid::with_default_rows(AREA, &[]);
    let half = 0.5 * PI * RS * RS / 900.0;
    assert_within(&g.coverage(&[[0.0, 14.2]], RS), half, "left edge");
    assert_within(&g.coverage(&[[17.1, 0.0]], RS), half, "bottom edge");
    // Quarter disc in a corner.
    assert_within(&g.coverage(&[[30.0, 30.0]], RS), 0.5 * half, "corner");
}

#[test]
fn disc_covering_small_rect_is_exactly_one() {
    // A disc containing the whole rect covers every scanline fully: exactly 1.
    let rect = Rect { min: [2.0, 3.0], max: [3.0, 4.0] };
    let g = CoverageGrid::new(rect, &[], 100);
    let c = g.coverage(&[[2.5, 3.5]], 5.0);
    assert_eq!(c.fraction, 1.0);
    assert!((c.covered_area - 1.0).abs() < 1e-12);
}

#[test]
fn two_overlapping_discs_match_lens_formula() {
    // Expected: 2π r² − lens(r, r, d) with the circle-circle intersection formula
    // (tests/common lens_area). Tolerance: error_bound.
    let g = CoverageGrid::with_default_rows(AREA, &[]);
    for (k, d) in [0.3, 1.0, 2.5, 4.0, 4.9].into_iter().enumerate() {
        let a = [11.0 + 0.01 * k as f64, 13.37];
        let ang: f64 = 0.3 + k as f64;
        let b = [a[0] + d * ang.cos(), a[1] + d * ang.sin()];
        let exact = (2.0 * PI * RS * RS - lens_area(RS, RS, d)) / 900.0;
        assert_within(&g.coverage(&[a, b], RS), exact, &format!("lens d={d}"));
    }
}

#[test]
fn obstacles_excluded_from_numerator_and_denominator() {
    let obstacle = Disc { center: [15.0, 15.0], radius: 4.0 };
    let g = CoverageGrid::with_default_rows(AREA, &[obstacle]);
    // Denominator: 900 − π R² (obstacle inside the rect). Tolerance: error_bound scaled to area.
    let free_exact = 900.0 - PI * 16.0;
    let c = g.coverage(&[[16.0, 14.5]], RS);
    // A sensing disc entirely inside the obstacle contributes nothing, exactly.
    assert_eq!(c.covered_area, 0.0);
    assert_eq!(c.fraction, 0.0);
    assert!((c.free_area - free_exact).abs() <= c.error_bound * free_exact);
    // Partly inside: π r² − lens(r, R, d), over the free area.
    let d = 5.0;
    let c = g.coverage(&[[15.0 + d, 15.0]], RS);
    let exact = (PI * RS * RS - lens_area(RS, 4.0, d)) / free_exact;
    assert_within(&c, exact, "disc partly in obstacle");
}

#[test]
fn overlapping_obstacles_on_the_boundary_match_exact_free_area() {
    // Expected: exact Green's-theorem areas (tests/common). Tolerance: error_bound.
    let obs = [
        Disc { center: [0.5, 10.0], radius: 3.0 },
        Disc { center: [2.0, 12.0], radius: 2.0 },
        Disc { center: [29.0, 29.5], radius: 1.7 },
        Disc { center: [20.0, -0.5], radius: 2.2 },
    ];
    let g = CoverageGrid::with_default_rows(AREA, &obs);
    let free = exact_free_area(&AREA, &obs);
    let sensors = [[1.0, 9.0], [3.0, 13.0], [28.0, 28.0], [21.0, 1.0], [10.0, 10.0]];
    let c = g.coverage(&sensors, RS);
    let exact = exact_covered_area(&AREA, &discs(&sensors, RS), &obs) / free;
    assert_within(&c, exact, "boundary obstacles");
    // The covered-area bound includes every obstacle term, so error_bound * free >= free-area bound.
    assert!((c.free_area - free).abs() <= c.error_bound * free, "{} vs {free}", c.free_area);
}

#[test]
fn exact_reference_sanity() {
    // The Green's-theorem reference itself against closed forms.
    let d = [Disc { center: [10.0, 10.0], radius: 2.0 }];
    assert!((exact_covered_area(&AREA, &d, &[]) - 4.0 * PI).abs() < 1e-9);
    let d = [Disc { center: [0.0, 10.0], radius: 2.0 }];
    assert!((exact_covered_area(&AREA, &d, &[]) - 2.0 * PI).abs() < 1e-9);
    let two = discs(&[[10.0, 10.0], [11.5, 10.2]], 2.0);
    let exact = 8.0 * PI - lens_area(2.0, 2.0, (1.5f64 * 1.5 + 0.04).sqrt());
    assert!((exact_covered_area(&AREA, &two, &[]) - exact).abs() < 1e-9);
}

fn random_config(rng: &mut Rng, n: usize, n_obs: usize) -> (Vec<P2>, Vec<Disc>) {
    let sensors = (0..n).map(|_| [rng.range(-2.0, 32.0), rng.range(-2.0, 32.0)]).collect();
    let obs = (0..n_obs)
        .map(|_| Disc { center: [rng.range(-1.0, 31.0), rng.range(-1.0, 31.0)], radius: rng.range(0.5, 3.0) })
        .collect();
    (sensors, obs)
}

/// Largest observed |error| / error_bound over a run of configurations.
fn check_against_exact(rows: usize, cases: usize, seed: u64) -> f64 {
    let mut rng = Rng(seed);
    let mut worst: f64 = 0.0;
    for case in 0..cases {
        let n = 1 + (rng.next_u64() % 60) as usize;
        let n_obs = (rng.next_u64() % 12) as usize;
        let (sensors, obs) = random_config(&mut rng, n, n_obs);
        let r = if case % 2 == 0 { RS } else { rng.range(1.0, 4.0) };
        let g = CoverageGrid::new(AREA, &obs, rows);
        let c = g.coverage(&sensors, r);
        let exact = exact_covered_area(&AREA, &discs(&sensors, r), &obs) / exact_free_area(&AREA, &obs);
        assert_within(&c, exact, &format!("rows {rows} case {case}"));
        assert!((c.fraction - exact).abs() <= c.strict_error_bound);
        worst = worst.max((c.fraction - exact).abs() / c.error_bound);
    }
    worst
}

#[test]
fn random_configurations_within_bound_at_several_row_counts() {
    // Expected: exact Green's-theorem fraction. Tolerance: error_bound (and strict_error_bound).
    for (rows, cases) in [(2000, 40), (DEFAULT_ROWS, 80), (400, 100), (200, 150), (60, 150), (20, 150)] {
        let worst = check_against_exact(rows, cases, rows as u64);
        println!("rows {rows}: worst |err|/error_bound = {worst:.3}");
    }
}

/// Larger survey behind the figure quoted in the README; prints the worst ratio per row count.
/// `cargo test --release -p hopswarm-metrics --test coverage -- --ignored --nocapture survey`
#[test]
#[ignore]
fn error_bound_survey() {
    for rows in [4000, 2000, DEFAULT_ROWS, 500, 200, 100, 50, 20] {
        let worst = check_against_exact(rows, 2000, 1000 + rows as u64);
        println!("survey rows {rows}: worst |err|/error_bound = {worst:.3} over 2000 configurations");
    }
}

/// Adversarial alignment: every circle's top and bottom tangent line passes through a row centre
/// (grid phase of the worst cap error, |ζ(-1/2)|), non-overlapping discs, so all cap errors add up
/// with the same sign. The model's leading term (without the safety factor) is then attained.
#[test]
fn worst_case_alignment_stays_within_bound() {
    for rows in [2000, DEFAULT_ROWS, 600, 200] {
        let h = 30.0 / rows as f64;
        let r = (2.4 / h).round() * h; // integer number of rows
        let mut centres = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                // Centre on a row centre: y = (k + 0.5) h.
                let y = ((2.5 + 5.0 * j as f64) / h).floor() * h + 0.5 * h;
                centres.push([2.5 + 5.0 * i as f64, y]);
            }
        }
        let g = CoverageGrid::new(AREA, &[], rows);
        let c = g.coverage(&centres, r);
        let exact = exact_covered_area(&AREA, &discs(&centres, r), &[]) / 900.0;
        assert_within(&c, exact, &format!("aligned rows {rows}"));
        let ratio = (c.fraction - exact).abs() / c.error_bound;
        println!("aligned rows {rows}: |err|/error_bound = {ratio:.3}");
        assert!(ratio > 0.3, "alignment should be near worst case: {ratio}");
    }
}

/// Nearly tangent vertical chains and near-tangent pairs (kinks close to the caps).
#[test]
fn near_tangent_chains_within_bound() {
    let mut rng = Rng(7);
    for rows in [DEFAULT_ROWS, 300, 100] {
        let mut worst: f64 = 0.0;
        for _ in 0..30 {
            let mut centres = Vec::new();
            for col in 0..5 {
                let x = 3.0 + 6.0 * col as f64 + rng.range(-0.5, 0.5);
                let mut y = 2.5 + rng.range(0.0, 0.1);
                while y < 28.0 {
                    centres.push([x + rng.range(-0.05, 0.05), y]);
                    y += 2.0 * RS - rng.range(0.0, 0.02);
                }
            }
            let g = CoverageGrid::new(AREA, &[], rows);
            let c = g.coverage(&centres, RS);
            let exact = exact_covered_area(&AREA, &discs(&centres, RS), &[]) / 900.0;
            assert_within(&c, exact, &format!("chains rows {rows}"));
            worst = worst.max((c.fraction - exact).abs() / c.error_bound);
        }
        println!("chains rows {rows}: worst |err|/error_bound = {worst:.3}");
    }
}

#[test]
fn degenerate_inputs() {
    let g = CoverageGrid::with_default_rows(AREA, &[]);
    let zero = g.coverage(&[], RS);
    assert_eq!((zero.fraction, zero.error_bound), (0.0, 0.0));
    assert_eq!(g.coverage(&[[5.0, 5.0]], 0.0).fraction, 0.0);
    assert_eq!(g.coverage(&[[5.0, 5.0]], f64::NAN).fraction, 0.0);
    assert_eq!(g.coverage(&[[f64::NAN, 5.0], [100.0, 100.0]], RS).fraction, 0.0);
    let flat = CoverageGrid::new(Rect { min: [0.0, 0.0], max: [1.0, 0.0] }, &[], 10);
    assert_eq!(flat.coverage(&[[0.5, 0.0]], 1.0).fraction, 0.0);
    // Obstacles covering the whole rect: free area 0, fraction 0.
    let full = CoverageGrid::new(AREA, &[Disc { center: [15.0, 15.0], radius: 30.0 }], 100);
    assert_eq!(full.free_area(), 0.0);
    assert_eq!(full.coverage(&[[1.0, 1.0]], RS).fraction, 0.0);
}

#[test]
fn scratch_reuse_gives_identical_bits() {
    let mut rng = Rng(99);
    let (sensors, obs) = random_config(&mut rng, 40, 10);
    let g = CoverageGrid::with_default_rows(AREA, &obs);
    let mut scratch = CoverageScratch::default();
    let a = g.coverage(&sensors, RS);
    let b = g.coverage_with(&mut scratch, &sensors, RS);
    let _ = g.coverage_with(&mut scratch, &sensors[..7], 1.0);
    let c = g.coverage_with(&mut scratch, &sensors, RS);
    assert_eq!(a, b);
    assert_eq!(a, c);
}

/// Prints the time per call; not a pass/fail test. Run with
/// `cargo test --release -p hopswarm-metrics --test coverage -- --ignored --nocapture timing`.
#[test]
#[ignore]
fn timing_report() {
    let mut rng = Rng(2024);
    let (sensors, _) = random_config(&mut rng, 40, 0);
    let obs: Vec<Disc> = (0..10)
        .map(|_| Disc { center: [rng.range(0.0, 30.0), rng.range(0.0, 30.0)], radius: rng.range(0.5, 2.0) })
        .collect();
    for rows in [500, 1000, 2000] {
        let g = CoverageGrid::new(AREA, &obs, rows);
        let mut scratch = CoverageScratch::default();
        let mut best = std::time::Duration::MAX;
        for _ in 0..100 {
            let t = std::time::Instant::now();
            for _ in 0..100 {
                std::hint::black_box(g.coverage_with(&mut scratch, std::hint::black_box(&sensors), RS));
            }
            best = best.min(t.elapsed() / 100);
        }
        println!("rows {rows}: coverage_with {best:?} per call (best chunk)");
    }
    let t = std::time::Instant::now();
    let g = CoverageGrid::with_default_rows(AREA, &obs);
    println!("new: {:?}", t.elapsed());
    let mut scratch = CoverageScratch::default();
    // Minimum over chunks, to filter out other load on the machine.
    let (chunks, per_chunk) = (100, 200);
    let mut best = std::time::Duration::MAX;
    let mut acc = 0.0;
    for chunk in 0..chunks {
        let mut s = sensors.clone();
        s[chunk % 40][0] += 1e-9 * chunk as f64;
        let t = std::time::Instant::now();
        for _ in 0..per_chunk {
            acc += g.coverage_with(&mut scratch, &s, RS).fraction;
        }
        best = best.min(t.elapsed() / per_chunk);
    }
    println!("coverage_with: {best:?} per call (best chunk; acc {acc})");
    let t = std::time::Instant::now();
    for _ in 0..per_chunk {
        acc += g.coverage(&sensors, RS).fraction;
    }
    println!("coverage: {:?} per call (mean; acc {acc})", t.elapsed() / per_chunk);
    let c = g.coverage(&sensors, RS);
    println!("{c:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Elementary bound: 40 discs of radius 2.5 (paper Sec. 6) cover at most 40 π 2.5² = 785.4 of
    /// the 900-unit² area, 0.8727. Tolerance: error_bound.
    #[test]
    fn forty_discs_never_exceed_upper_bound(
        pts in proptest::collection::vec((-3.0f64..33.0, -3.0f64..33.0), 40),
    ) {
        let sensors: Vec<P2> = pts.iter().map(|&(x, y)| [x, y]).collect();
        let g = CoverageGrid::with_default_rows(AREA, &[]);
        let c = g.coverage(&sensors, RS);
        let cap = 40.0 * PI * RS * RS / 900.0;
        prop_assert!(c.fraction <= cap + c.error_bound, "{} > {}", c.fraction, cap);
        prop_assert!((0.0..=1.0).contains(&c.fraction));
    }

    /// Fraction in [0, 1], matches the exact reference within error_bound, and does not depend on
    /// the order of the sensors (bit for bit).
    #[test]
    fn random_with_obstacles(
        pts in proptest::collection::vec((-3.0f64..33.0, -3.0f64..33.0), 0..70),
        obs in proptest::collection::vec((-2.0f64..32.0, -2.0f64..32.0, 0.2f64..4.0), 0..12),
        r in 0.5f64..6.0,
        rows in 50usize..2500,
    ) {
        let sensors: Vec<P2> = pts.iter().map(|&(x, y)| [x, y]).collect();
        let obstacles: Vec<Disc> = obs.iter().map(|&(x, y, radius)| Disc { center: [x, y], radius }).collect();
        let g = CoverageGrid::new(AREA, &obstacles, rows);
        let c = g.coverage(&sensors, r);
        prop_assert!((0.0..=1.0).contains(&c.fraction));
        prop_assert!(c.covered_area <= c.free_area);
        let free = exact_free_area(&AREA, &obstacles);
        let exact = exact_covered_area(&AREA, &discs(&sensors, r), &obstacles) / free;
        prop_assert!((c.fraction - exact).abs() <= c.error_bound,
            "fraction {} exact {} bound {}", c.fraction, exact, c.error_bound);
        let mut rev = sensors.clone();
        rev.reverse();
        rev.rotate_left(sensors.len() / 3);
        prop_assert_eq!(g.coverage(&rev, r), c);
    }
}
