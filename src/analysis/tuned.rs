//! Designs tuned to a sample against designs tuned to a stationary road
//! set's expectation, validated on the same fresh realisations: paired
//! differences with bootstrap intervals and rank tests over seeds.

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;

use super::out_of_sample::{OutOfSample, Subject};
use super::summary::{bootstrap_interval, Stat};

/// The same algorithm's selected designs tuned on two road sets and validated
/// on the same fresh realisations of one: tuned to a sample (`here`: a
/// sampled road set, this one or another) against tuned to a stationary road
/// set's expectation (`elsewhere`).
#[derive(Debug, Clone, PartialEq)]
pub struct TunedPair {
    /// The road set validated on.
    pub road: String,
    /// The sampled road set the first designs were tuned on.
    pub sample: String,
    /// The stationary road set the other designs were tuned on.
    pub elsewhere: String,
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Seeds with a selected design: tuned here, tuned elsewhere.
    pub seeds: (usize, usize),
    /// The smallest two-sided p-value the rank test can give with those seeds.
    pub smallest_p: f64,
    /// Per objective: the mean out-of-sample improvement tuned here and tuned
    /// elsewhere, the paired difference (elsewhere − here) over realisations
    /// with its 95 % bootstrap interval, and the rank test over seeds.
    pub metrics: Vec<TunedMetric>,
}

/// One objective of a [`TunedPair`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TunedMetric {
    /// The objective.
    pub metric: Metric,
    /// Tuned to the sample: out-of-sample mean improvement, %.
    pub here: f64,
    /// Tuned elsewhere: the same, %.
    pub elsewhere: f64,
    /// Mean over realisations of (elsewhere − here), percentage points.
    pub difference: f64,
    /// Its 95 % bootstrap interval.
    pub low: f64,
    /// Its upper end.
    pub high: f64,
    /// Two-sided Mann–Whitney p-value of the per-seed means.
    pub p_value: f64,
    /// Holm's adjustment of `p_value` within its family: the objectives of
    /// one algorithm, validated road set and pair of tunings.
    pub p_holm: f64,
    /// Vargha–Delaney A12 of the per-seed means: P(elsewhere > here).
    pub a12: f64,
    /// Median of the expectation-tuned seeds' means minus the sample-tuned
    /// seeds' median, percentage points: the size A12 says nothing of.
    pub median_difference: f64,
}

impl TunedMetric {
    /// Which tuning holds better, decided only where both noises agree: the
    /// road's (the interval over realisations excludes 0) and the optimiser's
    /// (the rank test over seeds, Holm-adjusted within the family, p < 0.05).
    /// `Some(true)`: the expectation; `Some(false)`: the sample; `None`:
    /// cannot tell.
    pub fn expectation_better(&self) -> Option<bool> {
        if self.p_holm.is_nan() || self.p_holm >= 0.05 {
            return None;
        }
        if self.low > 0.0 {
            Some(true)
        } else if self.high < 0.0 {
            Some(false)
        } else {
            None
        }
    }
}

/// Every pair of out-of-sample entries of one algorithm on one road set where
/// one was tuned on a sampled road set and the other on a stationary one
/// (`stationary` names them).
pub fn tuned_pairs(study: &[OutOfSample], stationary: &[String]) -> Vec<TunedPair> {
    let mut out = Vec::new();
    for e in study.iter().filter(|o| stationary.contains(&o.tuned_on)) {
        let Subject::Algorithm(a) = e.who else {
            continue;
        };
        for h in study
            .iter()
            .filter(|o| !stationary.contains(&o.tuned_on) && o.road == e.road && o.who == e.who)
        {
            if h.realisations != e.realisations {
                continue;
            }
            let mut metrics: Vec<TunedMetric> = e
                .metrics
                .iter()
                .enumerate()
                .filter_map(|(k, em)| {
                    let hk = h.metrics.iter().position(|x| x.metric == em.metric)?;
                    let diff: Vec<f64> = e.per_realisation[k]
                        .iter()
                        .zip(&h.per_realisation[hk])
                        .map(|(x, y)| x - y)
                        .collect();
                    let (low, high) = bootstrap_interval(&diff);
                    let (ea, ha): (Vec<f64>, Vec<f64>) = (
                        e.per_seed[k]
                            .iter()
                            .copied()
                            .filter(|v| v.is_finite())
                            .collect(),
                        h.per_seed[hk]
                            .iter()
                            .copied()
                            .filter(|v| v.is_finite())
                            .collect(),
                    );
                    let test = crate::stats::mann_whitney(&ea, &ha);
                    Some(TunedMetric {
                        metric: em.metric,
                        here: h.metrics[hk].out,
                        elsewhere: em.out,
                        difference: Stat::of(&diff).mean,
                        low,
                        high,
                        p_value: test.p,
                        p_holm: f64::NAN,
                        a12: crate::stats::a12(&ea, &ha),
                        median_difference: super::summary::median(&ea)
                            - super::summary::median(&ha),
                    })
                })
                .collect();
            // The family: this pair's objectives.
            let p: Vec<f64> = metrics.iter().map(|m| m.p_value).collect();
            for (m, adjusted) in metrics.iter_mut().zip(crate::stats::holm(&p)) {
                m.p_holm = adjusted;
            }
            let finite = |o: &OutOfSample| {
                o.per_seed
                    .first()
                    .map(|v| v.iter().filter(|x| x.is_finite()).count())
                    .unwrap_or(0)
            };
            out.push(TunedPair {
                seeds: (finite(h), finite(e)),
                smallest_p: crate::stats::smallest_p(finite(h), finite(e)),
                road: e.road.clone(),
                sample: h.tuned_on.clone(),
                elsewhere: e.tuned_on.clone(),
                algorithm: a,
                metrics,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Holdout;

    fn entry(tuned_on: &str, shift: f64, seeds: [f64; 5]) -> OutOfSample {
        let per_r: Vec<f64> = (0..30).map(|r| (r as f64 * 0.7).sin() + shift).collect();
        OutOfSample {
            variant: tuned_on.into(),
            road: "sampled".into(),
            tuned_on: tuned_on.into(),
            who: Subject::Algorithm(AlgorithmKind::Nsga2),
            realisations: 30,
            metrics: vec![Holdout {
                metric: Metric::J1,
                in_sample: f64::NAN,
                out: Stat::of(&per_r).mean,
                low: f64::NAN,
                high: f64::NAN,
            }],
            all_improve: (0, 0),
            values: vec![vec![]],
            per_realisation: vec![per_r],
            per_seed: vec![seeds.to_vec()],
        }
    }

    #[test]
    fn a_tuning_is_better_only_where_realisations_and_seeds_agree() {
        // Paired by realisation the expectation-tuned designs gain exactly 1
        // point everywhere; their seeds all above the sample-tuned ones.
        let here = entry("sampled", 0.0, [1.0, 2.0, 3.0, 4.0, 5.0]);
        let there = entry("expected", 1.0, [6.0, 7.0, 8.0, 9.0, 10.0]);
        let pairs = tuned_pairs(&[here.clone(), there], &["expected".to_string()]);
        assert_eq!(pairs.len(), 1);
        let m = pairs[0].metrics[0];
        assert!((m.difference - 1.0).abs() < 1e-12 && (m.low - 1.0).abs() < 1e-12);
        assert!((m.p_value - 2.0 / 252.0).abs() < 1e-12 && m.a12 == 1.0);
        assert_eq!(m.expectation_better(), Some(true));
        assert_eq!(
            (pairs[0].sample.as_str(), pairs[0].elsewhere.as_str()),
            ("sampled", "expected")
        );
        // The same shift with seeds that overlap: the optimiser's noise decides nothing.
        let mixed = entry("expected", 1.0, [1.5, 2.5, 3.5, 4.5, 5.5]);
        let m = tuned_pairs(&[here.clone(), mixed], &["expected".to_string()])[0].metrics[0];
        assert_eq!(m.expectation_better(), None);
        // Without a stationary road set there is nothing to pair.
        assert!(tuned_pairs(&[here.clone(), entry("other", 1.0, [0.0; 5])], &[]).is_empty());
    }

    fn three(mut e: OutOfSample, seeds: [[f64; 5]; 3]) -> OutOfSample {
        let m = e.metrics[0];
        let r = e.per_realisation[0].clone();
        e.metrics = [Metric::J1, Metric::J2, Metric::J3]
            .iter()
            .map(|&metric| Holdout { metric, ..m })
            .collect();
        e.per_realisation = vec![r; 3];
        e.per_seed = seeds.iter().map(|s| s.to_vec()).collect();
        e
    }

    #[test]
    fn the_verdict_is_holm_adjusted_within_the_pairs_objectives() {
        // J1: one overlap (U = 1, p = 4/252 = 0.016, ×3 = 0.048): decided.
        // J2: two overlaps (U = 2, p = 8/252 = 0.032, below 0.05 raw, ×3 or
        // ×2 above it): not decided, as the raw rule would have it.
        // J3: no difference.
        let low = [1.0, 2.0, 3.0, 4.0, 5.0];
        let here = three(entry("sampled", 0.0, low), [low; 3]);
        let there = three(
            entry("expected", 1.0, low),
            [
                [4.5, 6.0, 7.0, 8.0, 9.0],
                [4.5, 4.8, 6.0, 7.0, 8.0],
                [1.0, 2.0, 3.0, 4.0, 5.0],
            ],
        );
        let pair = &tuned_pairs(&[here, there], &["expected".to_string()])[0];
        let [j1, j2, j3] = [pair.metrics[0], pair.metrics[1], pair.metrics[2]];
        assert!((j1.p_value - 4.0 / 252.0).abs() < 1e-12, "{}", j1.p_value);
        assert!((j2.p_value - 8.0 / 252.0).abs() < 1e-12, "{}", j2.p_value);
        assert!(j2.p_value < 0.05 && j2.p_holm >= 0.05, "{}", j2.p_holm);
        assert!((j1.p_holm - 12.0 / 252.0).abs() < 1e-12);
        assert_eq!(j1.expectation_better(), Some(true));
        assert_eq!(j2.expectation_better(), None);
        assert_eq!(j3.expectation_better(), None);
        // The size beside A12: medians 7 and 3, 6 and 3.
        assert_eq!((j1.median_difference, j2.median_difference), (4.0, 3.0));
        assert_eq!(j1.a12, 24.0 / 25.0);
    }
}
