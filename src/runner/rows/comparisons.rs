//! The algorithm comparison: every pair of algorithms that ran with the same
//! seeds, per variant, road set and metric, by a two-sided Mann–Whitney U
//! test with Holm's adjustment over the pairs of one variant × road set ×
//! metric, and the Vargha–Delaney A12. The runner writes these rows to
//! `comparisons.parquet`; the report and `check` read them back.

use std::collections::BTreeMap;

use crate::algorithms::AlgorithmKind;
use crate::model::Metric;
use crate::results::comparisons::{ComparisonRow, HYPERVOLUME, IGD_PLUS};
use crate::results::selected::improvement_column;
use crate::results::{GeneralisationRow, GenerationRow, SelectedRow};
use crate::stats::{a12, holm, mann_whitney};

use crate::results::generations::final_generations;
use crate::stats::{distinct, median};

/// Compares every pair of algorithms of every variant and road set: on the
/// final hypervolume of each run, on each objective's improvement of the
/// selected designs (`objectives` of each variant by name; seeds without a
/// feasible design have no value), and, with validation, on each seed's mean
/// improvement over the fresh realisations (`<metric>_improvement_out_of_sample`);
/// with a reference front, on the final `igd_plus`.
/// Pairs whose seeds differ are left out.
pub fn compare(
    generations: &[GenerationRow],
    selected: &[SelectedRow],
    generalisation: &[GeneralisationRow],
    objectives: &[(String, Vec<Metric>)],
) -> Vec<ComparisonRow> {
    // (variant, road) → algorithm → seed → final hypervolume, in order of appearance.
    type Finals<'a> = BTreeMap<u64, &'a GenerationRow>;
    type Cell<'a> = ((String, String), Vec<(AlgorithmKind, Finals<'a>)>);
    let mut cells: Vec<Cell> = Vec::new();
    for g in distinct(generations.iter().map(|r| &r.key.group)) {
        let cell_key = (g.variant.clone(), g.road.clone());
        let pos = match cells.iter().position(|c| c.0 == cell_key) {
            Some(p) => p,
            None => {
                cells.push((cell_key, Vec::new()));
                cells.len() - 1
            }
        };
        let finals = final_generations(generations.iter().filter(|r| &r.key.group == g));
        cells[pos].1.push((g.algorithm, finals));
    }
    let mut out = Vec::new();
    for ((variant, road), algs) in &cells {
        if algs.len() < 2 {
            continue;
        }
        let mut metrics: Vec<(String, Vec<Vec<f64>>)> = vec![(
            HYPERVOLUME.to_string(),
            algs.iter()
                .map(|(_, f)| f.values().map(|r| r.hypervolume).collect())
                .collect(),
        )];
        // Distances to the reference front, where the cell has one.
        let has_reference = algs
            .iter()
            .all(|(_, f)| !f.is_empty() && f.values().all(|r| !r.hv_fraction.is_nan()));
        // Not `hv_fraction`: the hypervolume over one reference per cell, its
        // ranks, p and A12 would be the hypervolume's again.
        if has_reference {
            metrics.push((
                IGD_PLUS.to_string(),
                algs.iter()
                    .map(|(_, f)| {
                        f.values()
                            .map(|r| r.igd_plus)
                            .filter(|v| v.is_finite())
                            .collect()
                    })
                    .collect(),
            ));
        }
        let car = selected
            .iter()
            .any(|s| &s.key.group.variant == variant && s.key.group.is_car());
        let objs: &[Metric] = objectives
            .iter()
            .find(|o| &o.0 == variant)
            .map(|o| o.1.as_slice())
            .unwrap_or_default();
        if car {
            for &m in objs {
                let values = algs
                    .iter()
                    .map(|(a, f)| {
                        f.keys()
                            .filter_map(|seed| {
                                selected.iter().find(|s| {
                                    let g = &s.key.group;
                                    &g.variant == variant
                                        && &g.road == road
                                        && g.algorithm == *a
                                        && s.key.seed == *seed
                                })
                            })
                            .map(|s| s.improvement_of(m))
                            .filter(|v| v.is_finite())
                            .collect()
                    })
                    .collect();
                metrics.push((improvement_column(m), values));
            }
            // Out of sample: per seed, the mean over realisations 1 … R.
            let tuned: Vec<&GeneralisationRow> = generalisation
                .iter()
                .filter(|g| &g.variant == variant && &g.tuned_on == road && g.realisation > 0)
                .collect();
            // One road set validated on: the one tuned on where it was, else
            // the first `validation.on` names.
            let on = if tuned.iter().any(|g| &g.road == road) {
                Some(road.clone())
            } else {
                tuned.first().map(|g| g.road.clone())
            };
            let fresh: Vec<&GeneralisationRow> = tuned
                .into_iter()
                .filter(|g| Some(&g.road) == on.as_ref())
                .collect();
            if !fresh.is_empty() {
                for &m in objs {
                    let values = algs
                        .iter()
                        .map(|(a, f)| {
                            f.keys()
                                .map(|seed| {
                                    let v: Vec<f64> = fresh
                                        .iter()
                                        .filter(|g| g.selected() == Some((*a, *seed)))
                                        .map(|g| g.improvement_of(m))
                                        .collect();
                                    if v.is_empty() {
                                        f64::NAN
                                    } else {
                                        v.iter().sum::<f64>() / v.len() as f64
                                    }
                                })
                                .filter(|v| v.is_finite())
                                .collect()
                        })
                        .collect();
                    metrics.push((format!("{}_out_of_sample", improvement_column(m)), values));
                }
            }
        }
        for (metric, values) in metrics {
            let mut rows: Vec<ComparisonRow> = Vec::new();
            for i in 0..algs.len() {
                for j in i + 1..algs.len() {
                    if algs[i].1.keys().ne(algs[j].1.keys()) {
                        continue;
                    }
                    let (a, b) = (&values[i], &values[j]);
                    let t = mann_whitney(a, b);
                    rows.push(ComparisonRow {
                        variant: variant.clone(),
                        road: road.clone(),
                        metric: metric.clone(),
                        algorithm_a: algs[i].0,
                        algorithm_b: algs[j].0,
                        n_a: a.len(),
                        n_b: b.len(),
                        median_a: median(a),
                        median_b: median(b),
                        u: t.u,
                        p_value: t.p,
                        exact: t.exact,
                        p_holm: f64::NAN,
                        a12: a12(a, b),
                    });
                }
            }
            let adjusted = holm(&rows.iter().map(|r| r.p_value).collect::<Vec<_>>());
            for (r, p) in rows.iter_mut().zip(adjusted) {
                r.p_holm = p;
            }
            out.extend(rows);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::key::{RunGroup, RunKey};

    fn finals(algorithm: AlgorithmKind, hv: &[f64]) -> Vec<GenerationRow> {
        hv.iter()
            .enumerate()
            .map(|(i, &h)| GenerationRow {
                key: RunKey {
                    group: RunGroup {
                        variant: "v".into(),
                        grouping: None,
                        algorithm,
                        road: "none".into(),
                    },
                    seed: i as u64 + 1,
                },
                generation: 10,
                evaluations: 100,
                hypervolume: h,
                feasible_fraction: 1.0,
                hv_fraction: f64::NAN,
                igd_plus: f64::NAN,
                best: Vec::new(),
            })
            .collect()
    }

    #[test]
    fn holm_decides_over_the_pairs_of_one_metric_with_enough_seeds() {
        // Eight seeds each. NSGA-II lies above both others everywhere: exact
        // two-sided p = 2/C(16, 8) = 0.00016, ×3 and ×2 by Holm, still decided.
        // NSGA-III against the weighted sum: two overlaps, decided too. A third run with the weighted sum's values
        // interleaved with NSGA-III's: cannot tell.
        let nsga2: Vec<f64> = (0..8).map(|i| 10.0 + i as f64).collect();
        let nsga3: Vec<f64> = (0..8).map(|i| 3.0 + i as f64 * 0.5).collect();
        let mut ws: Vec<f64> = (0..8).map(|i| 1.0 + i as f64 * 0.25).collect();
        ws[7] = 3.2;
        ws[6] = 3.1;
        let mut rows = finals(AlgorithmKind::Nsga2, &nsga2);
        rows.extend(finals(AlgorithmKind::WeightedSumGa, &ws));
        rows.extend(finals(AlgorithmKind::Nsga3, &nsga3));
        let c = compare(&rows, &[], &[], &[]);
        assert_eq!(c.len(), 3);
        let find = |a: AlgorithmKind, b: AlgorithmKind| {
            c.iter()
                .find(|r| r.algorithm_a == a && r.algorithm_b == b)
                .unwrap()
        };
        let (ab, ac, bc) = (
            find(AlgorithmKind::Nsga2, AlgorithmKind::WeightedSumGa),
            find(AlgorithmKind::Nsga2, AlgorithmKind::Nsga3),
            find(AlgorithmKind::WeightedSumGa, AlgorithmKind::Nsga3),
        );
        let p_min = 2.0 / 12870.0;
        assert!((ab.p_value - p_min).abs() < 1e-12 && (ac.p_value - p_min).abs() < 1e-12);
        assert!((ab.p_holm - 3.0 * p_min).abs() < 1e-12, "{}", ab.p_holm);
        assert_eq!((ab.a12, ac.a12), (1.0, 1.0));
        assert!(bc.p_holm < 0.05 && bc.a12 < 0.5, "{bc:?}");
        // The largest p of the family keeps its value (multiplied by 1).
        assert_eq!(bc.p_holm, bc.p_value);
        // Holm can undo a raw p below 0.05: eight seeds with 14 of 64 pairs
        // reversed give a raw p between 0.025 and 0.05, which three pairs lift
        // above 0.05.
        let a: Vec<f64> = (0..8).map(|i| i as f64).collect();
        let b: Vec<f64> = vec![3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5, 10.5];
        let t = mann_whitney(&a, &b);
        let adjusted = holm(&[t.p, 0.5, 0.9]);
        assert!(
            t.p < 0.05 && adjusted[0] >= 0.05,
            "{} → {}",
            t.p,
            adjusted[0]
        );
    }
}
