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

/// IGD+ (Ishibuchi et al. 2015): the mean, over the reference front, of the
/// distance from each reference point to the nearest point of `front`,
/// counting only the amounts by which that point is worse (`max(a − z, 0)`),
/// so that a front which dominates the reference scores 0. Weakly Pareto
/// compliant, unlike IGD. Infinite for an empty front.
pub fn igd_plus(front: &[Vec<f64>], reference: &[Vec<f64>]) -> f64 {
    if front.is_empty() {
        return f64::INFINITY;
    }
    if reference.is_empty() {
        return f64::NAN;
    }
    // The front by objective, contiguous, so that the inner loop over its
    // points vectorises.
    let m = reference[0].len();
    let n = front.len();
    let mut cols = vec![0.0; m * n];
    for (i, a) in front.iter().enumerate() {
        for k in 0..m {
            cols[k * n + i] = a[k];
        }
    }
    let mut d2 = vec![0.0; n];
    let total: f64 = reference
        .iter()
        .map(|z| {
            d2.iter_mut().for_each(|d| *d = 0.0);
            for (k, zk) in z.iter().enumerate() {
                let col = &cols[k * n..(k + 1) * n];
                for (d, a) in d2.iter_mut().zip(col) {
                    let e = (a - zk).max(0.0);
                    *d += e * e;
                }
            }
            d2.iter().copied().fold(f64::INFINITY, f64::min).sqrt()
        })
        .sum();
    total / reference.len() as f64
}

/// A key that orders `f64`s as `total_cmp` does.
fn ordered(v: f64) -> u64 {
    let b = v.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

/// Indices of the non-dominated points with duplicates dropped (of equal
/// points the first kept), in lexicographic order of the points. Points are
/// visited in that order, where no later point can dominate an earlier one,
/// and each is kept unless a kept point weakly dominates it; with three
/// objectives that question is one look-up in the staircase of the kept
/// points' last two objectives (`O(n log n)`), otherwise a scan of the kept.
pub fn non_dominated_unique(points: &[Vec<f64>]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a]
            .iter()
            .zip(&points[b])
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    let mut kept: Vec<usize> = Vec::new();
    if points.first().is_some_and(|p| p.len() == 3) {
        // f2 → f3 of the kept points' 2-D non-dominated staircase: f3 falls as f2 grows.
        let mut stair: std::collections::BTreeMap<u64, f64> = std::collections::BTreeMap::new();
        for i in order {
            let (y, z) = (points[i][1], points[i][2]);
            let below = stair.range(..=ordered(y)).next_back().map(|(_, &f3)| f3);
            if below.is_some_and(|f3| f3 <= z) {
                continue;
            }
            kept.push(i);
            // Entries from y on whose f3 is at least z are now covered by (y, z).
            let covered: Vec<u64> = stair
                .range(ordered(y)..)
                .take_while(|(_, &f3)| f3 >= z)
                .map(|(&k, _)| k)
                .collect();
            for k in covered {
                stair.remove(&k);
            }
            stair.insert(ordered(y), z);
        }
        return kept;
    }
    for i in order {
        let p = &points[i];
        if !kept
            .iter()
            .any(|&k| points[k] == *p || dominates(&points[k], p))
        {
            kept.push(i);
        }
    }
    kept
}

#[cfg(test)]
mod indicator_tests {
    use super::*;

    #[test]
    fn igd_plus_counts_only_what_is_worse() {
        // Ishibuchi et al.'s example (their IGD+ of A is 1.48): reference
        // {(0,10),(1,6),(2,2),(6,1),(10,0)}, A = {(2,4),(3,3),(4,2)}; d+ per
        // reference point by hand: 2, 1, √2 (to (3,3)), 1, 2.
        let z = vec![
            vec![0.0, 10.0],
            vec![1.0, 6.0],
            vec![2.0, 2.0],
            vec![6.0, 1.0],
            vec![10.0, 0.0],
        ];
        let a = vec![vec![2.0, 4.0], vec![3.0, 3.0], vec![4.0, 2.0]];
        let expected = (2.0 + 1.0 + 2f64.sqrt() + 1.0 + 2.0) / 5.0;
        assert!((igd_plus(&a, &z) - expected).abs() < 1e-12);
        // A front that dominates every reference point scores 0, where IGD does not.
        let better: Vec<Vec<f64>> = z.iter().map(|p| vec![p[0] - 0.5, p[1] - 0.5]).collect();
        assert_eq!(igd_plus(&better, &z), 0.0);
        assert!(igd(&better, &z) > 0.5);
        assert_eq!(igd_plus(&z, &z), 0.0);
        assert!(igd_plus(&a, &z) <= igd(&a, &z));
        assert_eq!(igd_plus(&[], &z), f64::INFINITY);
    }

    #[test]
    fn igd_plus_is_weakly_pareto_compliant() {
        // B is A with every point moved worse: IGD+ cannot improve.
        let z: Vec<Vec<f64>> = (0..=20)
            .map(|i| {
                let t = i as f64 / 20.0;
                vec![t, 1.0 - t.sqrt()]
            })
            .collect();
        let a: Vec<Vec<f64>> = (0..7)
            .map(|i| {
                let t = i as f64 / 6.0;
                vec![t + 0.01, 1.02 - t.sqrt()]
            })
            .collect();
        let b: Vec<Vec<f64>> = a.iter().map(|p| vec![p[0] + 0.03, p[1]]).collect();
        assert!(igd_plus(&a, &z) < igd_plus(&b, &z));
    }

    #[test]
    fn unique_filter_agrees_with_the_quadratic_one() {
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 33) % 8) as f64
        };
        for m in [2, 3, 4] {
            let pts: Vec<Vec<f64>> = (0..300).map(|_| (0..m).map(|_| next()).collect()).collect();
            let mut slow: Vec<Vec<f64>> = non_dominated(&pts)
                .into_iter()
                .map(|i| pts[i].clone())
                .collect();
            slow.sort_by(|a, b| a.partial_cmp(b).unwrap());
            slow.dedup();
            let mut fast: Vec<Vec<f64>> = non_dominated_unique(&pts)
                .into_iter()
                .map(|i| pts[i].clone())
                .collect();
            fast.sort_by(|a, b| a.partial_cmp(b).unwrap());
            assert_eq!(fast, slow, "{m} objectives");
        }
        // The first of equal points is the one kept.
        let dup = vec![vec![1.0, 1.0], vec![0.0, 2.0], vec![1.0, 1.0]];
        assert_eq!(non_dominated_unique(&dup), vec![1, 0]);
        let dup3 = vec![
            vec![1.0, 1.0, 1.0],
            vec![0.0, 2.0, 2.0],
            vec![1.0, 1.0, 1.0],
            vec![-0.5, 3.0, -1.0],
        ];
        assert_eq!(non_dominated_unique(&dup3), vec![3, 1, 0]);
    }
}
