//! Convex hull and the paper's eq (13) shoelace area.

use crate::P2;

/// Shoelace area of a polygon with the given vertex order: the paper's eq (13) verbatim,
/// `|½ Σ (x_i y_{i+1} - x_{i+1} y_i)|` with wrap-around. Depends on the vertex order (a
/// self-intersecting order gives a meaningless value); 0 for fewer than 3 vertices.
pub fn shoelace_area(polygon: &[P2]) -> f64 {
    if polygon.len() < 3 {
        return 0.0;
    }
    let mut twice = 0.0;
    for (i, p) in polygon.iter().enumerate() {
        let q = polygon[(i + 1) % polygon.len()];
        twice += p[0] * q[1] - q[0] * p[1];
    }
    (0.5 * twice).abs()
}

fn cross(o: P2, a: P2, b: P2) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Vertices of the convex hull in counter-clockwise order, starting at the lowest-x (then
/// lowest-y) point, without collinear points (Andrew's monotone chain). Points with a non-finite
/// coordinate are ignored. Fewer than 3 hull vertices are returned for degenerate input (all
/// points equal or collinear). The result does not depend on the input order.
pub fn convex_hull(points: &[P2]) -> Vec<P2> {
    let mut pts: Vec<P2> = points.iter().copied().filter(|p| p[0].is_finite() && p[1].is_finite()).collect();
    pts.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<P2> = Vec::with_capacity(2 * pts.len());
    for &p in pts.iter() {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
    hull
}

/// The paper's eq (13) read as the shoelace area over the convex hull of the points, taken in
/// counter-clockwise order (units²). 0 for fewer than 3 (finite) points or collinear points.
/// Unlike the coverage metric it ignores the sensing radius and obstacles; kept to compare with
/// the paper (e.g. the four corners of the 30 x 30 area give 900).
pub fn convex_hull_area(points: &[P2]) -> f64 {
    shoelace_area(&convex_hull(points))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_square_with_interior_and_edge_points() {
        let pts = [[0.5, 0.5], [1.0, 0.0], [0.0, 0.0], [0.5, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let h = convex_hull(&pts);
        assert_eq!(h, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    }
}
