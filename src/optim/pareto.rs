//! Pareto dominance, non-dominated sorting with Deb's constraint rules, crowding
//! distance, filtering, and IGD.

use super::Evaluation;

/// True when `a` Pareto-dominates `b` (no worse everywhere, better somewhere; minimising).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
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

/// Deb's constraint-domination: a feasible design beats an infeasible one, the
/// smaller total violation wins between infeasible ones, Pareto dominance between
/// feasible ones.
pub fn constrained_dominates(a: &Evaluation, b: &Evaluation) -> bool {
    let (va, vb) = (a.total_violation(), b.total_violation());
    match (va == 0.0, vb == 0.0) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => va < vb,
        (true, true) => dominates(&a.objectives, &b.objectives),
    }
}

/// Indices of the mutually non-dominated points (duplicates are all kept).
pub fn non_dominated(points: &[Vec<f64>]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| !points.iter().any(|q| dominates(q, &points[i])))
        .collect()
}

/// Fast non-dominated sort (Deb et al. 2002) under constraint-domination: the
/// fronts as lists of indices, best first, each in increasing index order.
pub fn sort_fronts(evals: &[&Evaluation]) -> Vec<Vec<usize>> {
    let n = evals.len();
    // Each design's total violation once, not once per comparison.
    let violation: Vec<f64> = evals.iter().map(|e| e.total_violation()).collect();
    // The same relation as `constrained_dominates`, on the precomputed violations.
    let beats = |i: usize, j: usize| match (violation[i] == 0.0, violation[j] == 0.0) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => violation[i] < violation[j],
        (true, true) => dominates(&evals[i].objectives, &evals[j].objectives),
    };
    let mut dominated_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for i in 0..n {
        for j in (i + 1)..n {
            if beats(i, j) {
                dominated_by[i].push(j);
                count[j] += 1;
            } else if beats(j, i) {
                dominated_by[j].push(i);
                count[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominated_by[i] {
                count[j] -= 1;
                if count[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// Crowding distance of each member of one front (infinite at the extremes).
#[allow(clippy::needless_range_loop)] // objective k indexes every member's vector
pub fn crowding_distance(objectives: &[&[f64]]) -> Vec<f64> {
    let n = objectives.len();
    let mut d = vec![0.0; n];
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let m = objectives[0].len();
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..m {
        order.sort_by(|&a, &b| {
            objectives[a][k]
                .total_cmp(&objectives[b][k])
                .then(a.cmp(&b))
        });
        let (lo, hi) = (objectives[order[0]][k], objectives[order[n - 1]][k]);
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        let span = hi - lo;
        if span <= 0.0 || !span.is_finite() {
            continue;
        }
        for w in 1..n - 1 {
            let i = order[w];
            if d[i].is_finite() {
                d[i] += (objectives[order[w + 1]][k] - objectives[order[w - 1]][k]) / span;
            }
        }
    }
    d
}

/// Inverted generational distance: the mean, over the reference front, of the
/// Euclidean distance to the nearest point of `front`.
pub fn igd(front: &[Vec<f64>], reference: &[Vec<f64>]) -> f64 {
    if front.is_empty() {
        return f64::INFINITY;
    }
    let total: f64 = reference
        .iter()
        .map(|r| {
            front
                .iter()
                .map(|p| {
                    p.iter()
                        .zip(r)
                        .map(|(a, b)| (a - b).powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    total / reference.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(f: &[f64], v: f64) -> Evaluation {
        Evaluation {
            objectives: f.to_vec(),
            violations: vec![v],
        }
    }

    #[test]
    fn dominance_basics() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[0.0, 3.0], &[1.0, 2.0]));
    }

    #[test]
    fn feasibility_rules() {
        assert!(constrained_dominates(
            &ev(&[9.0, 9.0], 0.0),
            &ev(&[0.0, 0.0], 0.1)
        ));
        assert!(constrained_dominates(
            &ev(&[9.0, 9.0], 0.1),
            &ev(&[0.0, 0.0], 0.2)
        ));
        assert!(!constrained_dominates(
            &ev(&[0.0, 0.0], 0.2),
            &ev(&[9.0, 9.0], 0.1)
        ));
    }

    #[test]
    fn sorts_into_known_fronts() {
        let e: Vec<Evaluation> = [
            [1.0, 4.0],
            [2.0, 2.0],
            [4.0, 1.0],
            [2.0, 4.0],
            [3.0, 3.0],
            [5.0, 5.0],
        ]
        .iter()
        .map(|f| ev(f, 0.0))
        .collect();
        let refs: Vec<&Evaluation> = e.iter().collect();
        assert_eq!(sort_fronts(&refs), vec![vec![0, 1, 2], vec![3, 4], vec![5]]);
    }

    #[test]
    fn crowding_of_an_even_line() {
        let pts: Vec<Vec<f64>> = (0..5).map(|i| vec![i as f64, 4.0 - i as f64]).collect();
        let refs: Vec<&[f64]> = pts.iter().map(|p| p.as_slice()).collect();
        let d = crowding_distance(&refs);
        assert!(d[0].is_infinite() && d[4].is_infinite());
        for v in &d[1..4] {
            assert!((v - 1.0).abs() < 1e-12, "{d:?}");
        }
    }

    #[test]
    fn igd_is_zero_on_the_reference_and_grows_with_offset() {
        let r: Vec<Vec<f64>> = (0..11)
            .map(|i| vec![i as f64 / 10.0, 1.0 - i as f64 / 10.0])
            .collect();
        assert_eq!(igd(&r, &r), 0.0);
        let shifted: Vec<Vec<f64>> = r.iter().map(|p| vec![p[0] + 0.1, p[1] + 0.1]).collect();
        assert!(igd(&shifted, &r) > 0.1);
    }
}
