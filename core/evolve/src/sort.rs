//! Fast non-dominated sorting and crowding distance (Deb et al. 2002, Sec. III-A and III-B).
//! Every objective is minimised.

/// `a` Pareto-dominates `b`: no worse in every objective and better in at least one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    debug_assert_eq!(a.len(), b.len());
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}

/// The non-dominated fronts of `objectives`: front 0 holds the points no other point dominates,
/// front 1 those dominated only by front 0, and so on. Indices ascend within each front.
/// O(M N^2) for N points of M objectives.
pub fn non_dominated_sort(objectives: &[Vec<f64>]) -> Vec<Vec<usize>> {
    let n = objectives.len();
    let mut dominated_by_count = vec![0usize; n];
    let mut dominating: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in (i + 1)..n {
            if dominates(&objectives[i], &objectives[j]) {
                dominating[i].push(j);
                dominated_by_count[j] += 1;
            } else if dominates(&objectives[j], &objectives[i]) {
                dominating[j].push(i);
                dominated_by_count[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by_count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominating[i] {
                dominated_by_count[j] -= 1;
                if dominated_by_count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(std::mem::replace(&mut current, next));
    }
    fronts
}

/// Crowding distance of each member of `front` (indices into `objectives`), in the order of
/// `front`: per objective, the members are sorted by value, the two extremes get infinity and
/// each other member adds the normalised gap between its two neighbours. An objective with no
/// spread over the front adds nothing. Ties in the sort are broken by index, so the result is
/// deterministic.
pub fn crowding_distance(objectives: &[Vec<f64>], front: &[usize]) -> Vec<f64> {
    let n = front.len();
    let mut distance = vec![0.0f64; n];
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let m = objectives[front[0]].len();
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..m {
        order.sort_by(|&a, &b| {
            objectives[front[a]][k].total_cmp(&objectives[front[b]][k]).then(front[a].cmp(&front[b]))
        });
        let lo = objectives[front[order[0]]][k];
        let hi = objectives[front[order[n - 1]]][k];
        distance[order[0]] = f64::INFINITY;
        distance[order[n - 1]] = f64::INFINITY;
        let span = hi - lo;
        if span.is_nan() || span <= 0.0 || span.is_infinite() {
            continue;
        }
        for w in 1..n - 1 {
            let gap = objectives[front[order[w + 1]]][k] - objectives[front[order[w - 1]]][k];
            distance[order[w]] += gap / span;
        }
    }
    distance
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominance_is_strict_in_one_objective() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[1.0, 4.0], &[2.0, 3.0]));
    }

    #[test]
    fn fronts_of_a_small_set() {
        // (1,4) (2,2) (4,1) are mutually non-dominated; (3,3) is dominated by (2,2);
        // (4,4) by (3,3) as well; (2,2) duplicated stays in front 0.
        let pts = vec![vec![1.0, 4.0], vec![3.0, 3.0], vec![2.0, 2.0], vec![4.0, 4.0], vec![4.0, 1.0], vec![2.0, 2.0]];
        assert_eq!(non_dominated_sort(&pts), vec![vec![0, 2, 4, 5], vec![1], vec![3]]);
    }

    #[test]
    fn crowding_of_a_line() {
        let pts = vec![vec![0.0, 4.0], vec![1.0, 3.0], vec![3.0, 1.0], vec![4.0, 0.0]];
        let d = crowding_distance(&pts, &[0, 1, 2, 3]);
        assert!(d[0].is_infinite() && d[3].is_infinite());
        // member 1: gaps 3/4 in f1 and 3/4 in f2
        assert!((d[1] - 1.5).abs() < 1e-12 && (d[2] - 1.5).abs() < 1e-12, "{d:?}");
    }
}
