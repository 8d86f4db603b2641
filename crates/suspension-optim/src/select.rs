//! Choosing one design from a front, as a designer would: the paper's balanced
//! compromise, the knee, or the closest point to the ideal under given weights.

use serde::{Deserialize, Serialize};

/// How one design is picked from a front.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SelectionRule {
    /// The feasible design whose smallest percentage improvement over the baseline,
    /// across the objectives, is largest: the paper's "balanced improvement".
    #[default]
    Balanced,
    /// The point farthest below the plane through the front's extremes, in the
    /// front's min–max normalised space: the smallest sum of normalised objectives.
    Knee,
    /// The point closest to the ideal point in min–max normalised space, distance
    /// weighted per objective.
    Weights(Vec<f64>),
}

/// Percentage improvement of `value` over `baseline` (positive is better, minimising).
pub fn improvement(baseline: f64, value: f64) -> f64 {
    100.0 * (baseline - value) / baseline
}

/// Index of the chosen design among `objectives`, considering only `feasible`
/// ones; `None` when no design is feasible. Ties go to the lower index.
pub fn select(
    rule: &SelectionRule,
    objectives: &[Vec<f64>],
    feasible: &[bool],
    baseline: &[f64],
) -> Option<usize> {
    let cand: Vec<usize> = (0..objectives.len()).filter(|&i| feasible[i]).collect();
    if cand.is_empty() {
        return None;
    }
    let m = objectives[cand[0]].len();
    let score: Vec<f64> = match rule {
        SelectionRule::Balanced => cand
            .iter()
            .map(|&i| {
                -(0..m)
                    .map(|k| improvement(baseline[k], objectives[i][k]))
                    .fold(f64::INFINITY, f64::min)
            })
            .collect(),
        SelectionRule::Knee | SelectionRule::Weights(_) => {
            let lo: Vec<f64> = (0..m)
                .map(|k| {
                    cand.iter()
                        .map(|&i| objectives[i][k])
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            let hi: Vec<f64> = (0..m)
                .map(|k| {
                    cand.iter()
                        .map(|&i| objectives[i][k])
                        .fold(f64::NEG_INFINITY, f64::max)
                })
                .collect();
            let z = |i: usize, k: usize| {
                let span = hi[k] - lo[k];
                if span > 0.0 {
                    (objectives[i][k] - lo[k]) / span
                } else {
                    0.0
                }
            };
            match rule {
                SelectionRule::Knee => cand
                    .iter()
                    .map(|&i| (0..m).map(|k| z(i, k)).sum())
                    .collect(),
                SelectionRule::Weights(w) => cand
                    .iter()
                    .map(|&i| (0..m).map(|k| w[k] * z(i, k).powi(2)).sum())
                    .collect(),
                SelectionRule::Balanced => unreachable!(),
            }
        }
    };
    let mut best = 0;
    for j in 1..cand.len() {
        if score[j] < score[best] {
            best = j;
        }
    }
    Some(cand[best])
}

/// The representative of several runs' picks: the median by `score` (the
/// balanced score, the worst of a design's improvements), the lower middle
/// for an even count, ties kept in the given order; with how many picks it is
/// the median of. The one rule the runner's model files and the report's
/// verdict, time histories and modes use to show one design per algorithm.
pub fn median_pick<T>(mut picks: Vec<(f64, T)>) -> Option<(T, usize)> {
    picks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = picks.len();
    if n == 0 {
        return None;
    }
    Some((picks.swap_remove((n - 1) / 2).1, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_pick_is_the_lower_middle_by_score_with_ties_in_order() {
        assert_eq!(median_pick::<u8>(Vec::new()), None);
        assert_eq!(
            median_pick(vec![(3.0, 'a'), (1.0, 'b'), (2.0, 'c')]),
            Some(('c', 3))
        );
        // Even count: the lower of the two middles.
        assert_eq!(
            median_pick(vec![(4.0, 'a'), (1.0, 'b'), (3.0, 'c'), (2.0, 'd')]),
            Some(('d', 4))
        );
        // Equal scores keep their order (a stable sort): the first of the tie.
        assert_eq!(
            median_pick(vec![(1.0, 'a'), (1.0, 'b'), (1.0, 'c')]),
            Some(('b', 3))
        );
        assert_eq!(median_pick(vec![(1.0, 'a'), (1.0, 'b')]), Some(('a', 2)));
    }

    #[test]
    fn balanced_maximises_the_smallest_improvement() {
        let base = [1.0, 1.0, 1.0];
        let objs = vec![
            vec![0.5, 0.99, 0.9],
            vec![0.9, 0.9, 0.9],
            vec![0.95, 0.5, 0.5],
            vec![0.1, 0.1, 0.1],
        ];
        // The last is best but infeasible; of the rest, the second improves every
        // objective by at least 10 %.
        assert_eq!(
            select(
                &SelectionRule::Balanced,
                &objs,
                &[true, true, true, false],
                &base
            ),
            Some(1)
        );
        assert_eq!(
            select(&SelectionRule::Balanced, &objs, &[false; 4], &base),
            None
        );
    }

    #[test]
    fn knee_of_a_bent_front() {
        // The corner (0.1, 0.1) of an L-shaped front is its knee.
        let objs = vec![
            vec![0.0, 1.0],
            vec![0.1, 0.1],
            vec![1.0, 0.0],
            vec![0.5, 0.45],
        ];
        assert_eq!(
            select(&SelectionRule::Knee, &objs, &[true; 4], &[1.0, 1.0]),
            Some(1)
        );
        // Weighting the first objective heavily picks the point best in it.
        let w = SelectionRule::Weights(vec![100.0, 1.0]);
        assert_eq!(select(&w, &objs, &[true; 4], &[1.0, 1.0]), Some(0));
    }
}
