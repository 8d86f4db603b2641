//! When two of the verdict's candidates are the same answer: equivalence
//! within the practical margin by two one-sided tests on their paired gains,
//! and the simpler candidate built in place of the best by the rule.

use super::decision::{Candidate, MIN_REALISATIONS};
use super::summary::bootstrap_interval_90;

/// Two candidates equivalent within the margin: the best by the rule, and
/// the simpler one built in its place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equivalent {
    /// The best candidate by the rule (an index into the candidates).
    pub best: usize,
    /// Over the objectives, the largest magnitude of an end of the 90 %
    /// interval of the paired difference (built − best), %: inside the margin.
    pub largest: f64,
}

/// Whether two candidates' delivered gains are equivalent within `margin`:
/// on every objective the 90 % bootstrap interval of the mean paired
/// difference `a − b` over the same realisations lies inside ±margin, which
/// is two one-sided tests at 5 % each (TOST). Returns the largest magnitude
/// of an interval end, or `None` where they cannot be paired (no
/// realisations, or not the same number) or are not equivalent.
pub fn equivalent(a: &[Vec<f64>], b: &[Vec<f64>], margin: f64) -> Option<f64> {
    if a.is_empty() || a.len() != b.len() {
        return None;
    }
    let mut largest = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        if x.len() != y.len() || x.len() < MIN_REALISATIONS {
            return None;
        }
        let d: Vec<f64> = x.iter().zip(y).map(|(p, q)| p - q).collect();
        let (lo, hi) = bootstrap_interval_90(&d);
        if !(lo > -margin && hi < margin) {
            return None;
        }
        largest = largest.max(lo.abs()).max(hi.abs());
    }
    Some(largest)
}

/// The candidate to build in place of `best` (the best by the rule): one
/// tuned to fewer conditions that clears the margin too and is
/// [`equivalent`] to it within the margin, the fewest conditions first, then
/// the score; with the largest interval end of their paired difference.
pub fn simpler_equivalent(
    candidates: &[Candidate],
    best: usize,
    margin: f64,
) -> Option<(usize, f64)> {
    let top = &candidates[best];
    candidates
        .iter()
        .enumerate()
        .filter(|(i, c)| *i != best && c.clears(margin) && c.conditions < top.conditions)
        .filter_map(|(i, c)| {
            equivalent(&c.per_realisation, &top.per_realisation, margin).map(|e| (i, e))
        })
        .min_by(|(i, _), (j, _)| {
            let (a, b) = (&candidates[*i], &candidates[*j]);
            a.conditions
                .cmp(&b.conditions)
                .then(b.score.total_cmp(&a.score))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::decision::tests::candidate;

    #[test]
    fn a_simpler_candidate_is_built_only_when_equivalent_clearing_and_tuned_to_fewer_conditions() {
        // Three candidates on 20 realisations: the best by the rule, tuned to
        // 16 conditions; one 0.2 point below it on each realisation, tuned to
        // 1; one 0.2 below but tuned to 16 as well.
        let road: Vec<f64> = (0..20).map(|r| 2.0 + ((r as f64) * 1.3).sin()).collect();
        let with = |shift: f64, conditions: u64, score: f64| Candidate {
            per_realisation: vec![road.iter().map(|x| x - shift).collect(); 2],
            conditions,
            ..candidate([(1.0, 3.0), (1.0, 3.0)], score)
        };
        let cands = vec![with(0.0, 16, 2.0), with(0.2, 1, 1.8), with(0.2, 16, 1.8)];
        let (i, e) = simpler_equivalent(&cands, 0, 0.5).expect("the simpler one");
        assert_eq!(i, 1);
        assert!((e - 0.2).abs() < 1e-9, "{e}");
        // Not equivalent at a margin below their difference.
        assert!(simpler_equivalent(&cands, 0, 0.15).is_none());
        // A simpler one that does not clear the margin is never built.
        let mut short = cands.clone();
        short[1].interval = vec![(0.3, 3.0), (1.0, 3.0)];
        assert!(simpler_equivalent(&short, 0, 0.5).is_none());
        // Of two simpler equivalent ones, the fewest conditions.
        let mut two = cands.clone();
        two[2].conditions = 0;
        assert_eq!(simpler_equivalent(&two, 0, 0.5).map(|x| x.0), Some(2));
    }

    #[test]
    fn two_candidates_are_equivalent_only_when_their_paired_difference_stays_inside_the_margin() {
        // Thirty realisations whose gains vary a lot between realisations but
        // little between the two candidates on each: pairing cancels the
        // road's noise, and a difference of 0.1 point is inside 0.5.
        let road: Vec<f64> = (0..30).map(|r| 3.0 * ((r as f64) * 1.7).sin()).collect();
        let jitter = |r: usize| 0.05 * ((r as f64) * 0.9).cos();
        let a = vec![road.clone(), road.iter().map(|x| x + 1.0).collect()];
        let b: Vec<Vec<f64>> = a
            .iter()
            .map(|v| {
                v.iter()
                    .enumerate()
                    .map(|(r, x)| x - 0.1 + jitter(r))
                    .collect()
            })
            .collect();
        let e = equivalent(&a, &b, 0.5).expect("equivalent within 0.5");
        assert!(e > 0.05 && e < 0.5, "{e}");
        // Shifted by 0.6 on one index: not equivalent, whatever the other.
        let mut far = b.clone();
        far[1] = a[1].iter().map(|x| x - 0.6).collect();
        assert!(equivalent(&a, &far, 0.5).is_none());
        // The same mean difference with the road's noise unpaired (another
        // order of the realisations) is too uncertain to call equivalent.
        let mut shuffled = b.clone();
        shuffled[0].rotate_left(7);
        assert!(equivalent(&a, &shuffled, 0.5).is_none());
        // Nothing to pair: no verdict of equivalence.
        assert!(equivalent(&a, &b[..1], 0.5).is_none());
        assert!(equivalent(&[], &[], 0.5).is_none());
    }
}
