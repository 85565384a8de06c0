//! The exact hypervolume indicator for minimisation: the measure of the region that the points
//! dominate and that dominates the reference point. Two objectives by a sweep (O(n log n)), more
//! by slicing along the last objective (Zitzler's HSO: O(n^(d-1) log n), ample for the few
//! hundred points of a population).

/// Hypervolume of `points` with respect to `reference` (points not strictly better than the
/// reference in every objective contribute nothing; dominated and duplicate points are allowed).
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> f64 {
    let d = reference.len();
    let inside: Vec<&[f64]> = points
        .iter()
        .map(|p| p.as_slice())
        .filter(|p| p.len() == d && p.iter().zip(reference).all(|(x, r)| x < r))
        .collect();
    if inside.is_empty() || d == 0 {
        return 0.0;
    }
    slice(inside, reference, d)
}

/// Hypervolume over the first `d` objectives.
fn slice(mut pts: Vec<&[f64]>, reference: &[f64], d: usize) -> f64 {
    match d {
        1 => reference[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => {
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            let mut volume = 0.0;
            let mut best_y = reference[1];
            for p in pts {
                if p[1] < best_y {
                    volume += (reference[0] - p[0]) * (best_y - p[1]);
                    best_y = p[1];
                }
            }
            volume
        }
        _ => {
            let k = d - 1;
            pts.sort_by(|a, b| a[k].total_cmp(&b[k]));
            let mut volume = 0.0;
            for i in 0..pts.len() {
                let top = if i + 1 < pts.len() { pts[i + 1][k] } else { reference[k] };
                let depth = top - pts[i][k];
                if depth > 0.0 {
                    volume += depth * slice(pts[..=i].to_vec(), reference, k);
                }
            }
            volume
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_by_hand() {
        assert_eq!(hypervolume(&[vec![0.0, 0.0]], &[1.0, 2.0]), 2.0);
        // two points: union of [0.2,1]x[0.5,1] and [0.5,1]x[0.1,1]
        let hv = hypervolume(&[vec![0.2, 0.5], vec![0.5, 0.1], vec![0.6, 0.6]], &[1.0, 1.0]);
        assert!((hv - (0.8 * 0.5 + 0.5 * 0.4)).abs() < 1e-15, "{hv}");
        // outside the reference: nothing
        assert_eq!(hypervolume(&[vec![1.0, 0.0]], &[1.0, 1.0]), 0.0);
    }

    #[test]
    fn three_and_four_objectives_match_inclusion_exclusion() {
        let a = vec![0.0, 0.5, 0.5];
        let b = vec![0.5, 0.0, 0.5];
        // |A| = 1*0.5*0.5, |B| = 0.5*1*0.5, |A∩B| = box from (0.5,0.5,0.5): 0.125
        let hv = hypervolume(&[a.clone(), b.clone()], &[1.0, 1.0, 1.0]);
        assert!((hv - (0.25 + 0.25 - 0.125)).abs() < 1e-15, "{hv}");
        let hv4 = hypervolume(&[vec![0.5, 0.5, 0.5, 0.5]], &[1.0; 4]);
        assert!((hv4 - 0.0625).abs() < 1e-15);
    }

    #[test]
    fn zdt1_front_approaches_its_known_value() {
        // the true front f2 = 1 - sqrt(f1): HV with reference 1.1 is 1.21 - 1/3 = 0.87667
        let pts: Vec<Vec<f64>> =
            (0..=2000).map(|i| i as f64 / 2000.0).map(|f1: f64| vec![f1, 1.0 - f1.sqrt()]).collect();
        let hv = hypervolume(&pts, &[1.1, 1.1]);
        assert!((hv - (1.21 - 1.0 / 3.0)).abs() < 1e-3, "{hv}");
    }
}
