//! Test helpers: a seeded RNG and an exact reference area by Green's theorem.
#![allow(dead_code)]

use hopswarm_metrics::{Disc, Rect, P2};
use std::f64::consts::{PI, TAU};

/// The seeded generator of the test configurations.
pub use hopswarm_rng::SplitMix64 as Rng;

/// Area of the lens (intersection) of two discs of radii `r1`, `r2` at centre distance `d`
/// (standard circle-circle intersection formula, e.g. Weisstein, "Circle-Circle Intersection",
/// MathWorld).
pub fn lens_area(r1: f64, r2: f64, d: f64) -> f64 {
    if d >= r1 + r2 {
        return 0.0;
    }
    if d <= (r1 - r2).abs() {
        let r = r1.min(r2);
        return PI * r * r;
    }
    let a1 = ((d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1)).acos();
    let a2 = ((d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2)).acos();
    r1 * r1 * a1 + r2 * r2 * a2 - 0.5 * ((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)).sqrt()
}

fn in_disc(p: P2, d: &Disc) -> bool {
    let dx = p[0] - d.center[0];
    let dy = p[1] - d.center[1];
    dx * dx + dy * dy < d.radius * d.radius
}

fn in_rect(p: P2, r: &Rect) -> bool {
    p[0] > r.min[0] && p[0] < r.max[0] && p[1] > r.min[1] && p[1] < r.max[1]
}

/// Angles (in [0, 2π)) where circle `a` crosses circle `b`.
fn circle_circle(a: &Disc, b: &Disc, out: &mut Vec<f64>) {
    let dx = b.center[0] - a.center[0];
    let dy = b.center[1] - a.center[1];
    let d = (dx * dx + dy * dy).sqrt();
    if d == 0.0 || d >= a.radius + b.radius || d <= (a.radius - b.radius).abs() {
        return;
    }
    let base = dy.atan2(dx);
    let alpha = ((d * d + a.radius * a.radius - b.radius * b.radius) / (2.0 * d * a.radius)).acos();
    out.push((base + alpha).rem_euclid(TAU));
    out.push((base - alpha).rem_euclid(TAU));
}

/// Angles where circle `a` crosses the rect's four edge lines.
fn circle_lines(a: &Disc, r: &Rect, out: &mut Vec<f64>) {
    for x in [r.min[0], r.max[0]] {
        let c = (x - a.center[0]) / a.radius;
        if c.abs() < 1.0 {
            let t = c.acos();
            out.push(t.rem_euclid(TAU));
            out.push((-t).rem_euclid(TAU));
        }
    }
    for y in [r.min[1], r.max[1]] {
        let s = (y - a.center[1]) / a.radius;
        if s.abs() < 1.0 {
            let t = s.asin();
            out.push(t.rem_euclid(TAU));
            out.push((PI - t).rem_euclid(TAU));
        }
    }
}

/// ½∮(x dy − y dx) over the counter-clockwise arc of `c` from `t1` to `t2`.
fn arc_term(c: &Disc, t1: f64, t2: f64) -> f64 {
    let [cx, cy] = c.center;
    let r = c.radius;
    0.5 * (r * r * (t2 - t1) + cx * r * (t2.sin() - t1.sin()) - cy * r * (t2.cos() - t1.cos()))
}

/// Pieces `[t1, t2]` of circle `c` between consecutive crossings.
fn pieces(mut cuts: Vec<f64>) -> Vec<(f64, f64)> {
    if cuts.is_empty() {
        return vec![(0.0, TAU)];
    }
    cuts.sort_by(f64::total_cmp);
    let mut out = Vec::with_capacity(cuts.len());
    for i in 0..cuts.len() {
        let a = cuts[i];
        let b = if i + 1 < cuts.len() { cuts[i + 1] } else { cuts[0] + TAU };
        if b > a {
            out.push((a, b));
        }
    }
    out
}

fn point_on(c: &Disc, t: f64) -> P2 {
    [c.center[0] + c.radius * t.cos(), c.center[1] + c.radius * t.sin()]
}

/// Exact area of (∪ sensing discs ∩ rect) ∖ ∪ obstacles, by Green's theorem over the boundary arcs
/// and segments. Assumes general position (no coincident circles, no tangencies), which random
/// inputs satisfy with probability 1.
pub fn exact_covered_area(rect: &Rect, sensors: &[Disc], obstacles: &[Disc]) -> f64 {
    let covered = |p: P2| sensors.iter().any(|d| in_disc(p, d));
    let blocked = |p: P2| obstacles.iter().any(|d| in_disc(p, d));
    let mut area = 0.0;
    let all: Vec<(bool, usize, Disc)> = sensors
        .iter()
        .enumerate()
        .map(|(i, d)| (true, i, *d))
        .chain(obstacles.iter().enumerate().map(|(i, d)| (false, i, *d)))
        .collect();
    for &(is_sensor, idx, c) in &all {
        let mut cuts = Vec::new();
        for &(s2, i2, o) in &all {
            if s2 == is_sensor && i2 == idx {
                continue;
            }
            circle_circle(&c, &o, &mut cuts);
        }
        circle_lines(&c, rect, &mut cuts);
        for (t1, t2) in pieces(cuts) {
            let p = point_on(&c, 0.5 * (t1 + t2));
            if !in_rect(p, rect) {
                continue;
            }
            if is_sensor {
                let other_sensor = sensors.iter().enumerate().any(|(j, d)| j != idx && in_disc(p, d));
                if !other_sensor && !blocked(p) {
                    area += arc_term(&c, t1, t2);
                }
            } else {
                let other_obstacle = obstacles.iter().enumerate().any(|(j, d)| j != idx && in_disc(p, d));
                if covered(p) && !other_obstacle {
                    area -= arc_term(&c, t1, t2);
                }
            }
        }
    }
    // Rect edges, counter-clockwise.
    let [x0, y0] = rect.min;
    let [x1, y1] = rect.max;
    let corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
    for k in 0..4 {
        let p = corners[k];
        let q = corners[(k + 1) % 4];
        let mut ts = vec![0.0, 1.0];
        for &(_, _, c) in &all {
            // Solve |p + t (q - p) - c| = r.
            let dx = q[0] - p[0];
            let dy = q[1] - p[1];
            let fx = p[0] - c.center[0];
            let fy = p[1] - c.center[1];
            let a = dx * dx + dy * dy;
            let b = 2.0 * (fx * dx + fy * dy);
            let cc = fx * fx + fy * fy - c.radius * c.radius;
            let disc = b * b - 4.0 * a * cc;
            if disc > 0.0 {
                for t in [(-b - disc.sqrt()) / (2.0 * a), (-b + disc.sqrt()) / (2.0 * a)] {
                    if t > 0.0 && t < 1.0 {
                        ts.push(t);
                    }
                }
            }
        }
        ts.sort_by(f64::total_cmp);
        for w in ts.windows(2) {
            let tm = 0.5 * (w[0] + w[1]);
            let m = [p[0] + tm * (q[0] - p[0]), p[1] + tm * (q[1] - p[1])];
            if covered(m) && !blocked(m) {
                let a = [p[0] + w[0] * (q[0] - p[0]), p[1] + w[0] * (q[1] - p[1])];
                let b = [p[0] + w[1] * (q[0] - p[0]), p[1] + w[1] * (q[1] - p[1])];
                area += 0.5 * (a[0] * b[1] - b[0] * a[1]);
            }
        }
    }
    area
}

/// Exact free area: rect ∖ ∪ obstacles (one sensing disc covering the whole rect).
pub fn exact_free_area(rect: &Rect, obstacles: &[Disc]) -> f64 {
    let c = [0.5 * (rect.min[0] + rect.max[0]), 0.5 * (rect.min[1] + rect.max[1])];
    let big = Disc { center: c, radius: 2.0 * (rect.width() + rect.height()) };
    exact_covered_area(rect, &[big], obstacles)
}

pub fn discs(points: &[P2], r: f64) -> Vec<Disc> {
    points.iter().map(|&center| Disc { center, radius: r }).collect()
}
