//! `comparisons.parquet`: every pair of algorithms that ran with the same seeds,
//! per variant, road set and metric, compared by a two-sided Mann–Whitney U
//! test with Holm's adjustment over the pairs of one variant × road set ×
//! metric, and the Vargha–Delaney effect size A12.

use std::collections::BTreeMap;

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::model::Metric;
use crate::stats::{a12, holm, mann_whitney};

use super::key::{col, parse_algorithm};
use super::selected::improvement_column;
use super::table::{Builder, Columns};
use super::{GeneralisationRow, GenerationRow, Record, SelectedRow};

/// Column names of this file.
pub mod cols {
    /// What is compared: `hypervolume`, `<metric>_improvement`, or
    /// `<metric>_improvement_out_of_sample`.
    pub const METRIC: &str = "metric";
    /// The first algorithm.
    pub const ALGORITHM_A: &str = "algorithm_a";
    /// The second algorithm.
    pub const ALGORITHM_B: &str = "algorithm_b";
    /// Values of the first (seeds with a value).
    pub const N_A: &str = "n_a";
    /// Values of the second.
    pub const N_B: &str = "n_b";
    /// Median of the first.
    pub const MEDIAN_A: &str = "median_a";
    /// Median of the second.
    pub const MEDIAN_B: &str = "median_b";
    /// U of the first sample.
    pub const U: &str = "u";
    /// Two-sided p-value.
    pub const P_VALUE: &str = "p_value";
    /// Whether the p-value is exact (no ties, both samples below 50).
    pub const EXACT: &str = "exact";
    /// Holm-adjusted p-value.
    pub const P_HOLM: &str = "p_holm";
    /// Vargha–Delaney A12 of a against b.
    pub const A12: &str = "a12";
}

/// The name of the final-hypervolume metric.
pub const HYPERVOLUME: &str = "hypervolume";

/// One pair of algorithms compared on one metric of one variant and road set.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// The variant.
    pub variant: String,
    /// The road set (`none` for benchmarks).
    pub road: String,
    /// `hypervolume` (final, per run) or `<metric>_improvement` (the selected design's).
    pub metric: String,
    /// The first algorithm (earlier in the spec).
    pub algorithm_a: AlgorithmKind,
    /// The second algorithm.
    pub algorithm_b: AlgorithmKind,
    /// Values of the first: its seeds with a value (a selected design, for improvements).
    pub n_a: usize,
    /// Values of the second.
    pub n_b: usize,
    /// Median of the first's values.
    pub median_a: f64,
    /// Median of the second's values.
    pub median_b: f64,
    /// Mann–Whitney U of the first sample.
    pub u: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Whether `p_value` is exact.
    pub exact: bool,
    /// Holm's adjustment over the pairs of this variant, road set and metric.
    pub p_holm: f64,
    /// P(a > b) + ½·P(a = b): above ½ the first tends to the larger values.
    pub a12: f64,
}

/// The median of finite values (NaN for none).
pub fn median(v: &[f64]) -> f64 {
    let mut f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return f64::NAN;
    }
    f.sort_by(f64::total_cmp);
    let n = f.len();
    if n % 2 == 1 {
        f[n / 2]
    } else {
        0.5 * (f[n / 2 - 1] + f[n / 2])
    }
}

/// Compares every pair of algorithms of every variant and road set: on the
/// final hypervolume of each run, on each objective's improvement of the
/// selected designs (`objectives` of each variant by name; seeds without a
/// feasible design have no value), and, with validation, on each seed's mean
/// improvement over the fresh realisations (`<metric>_improvement_out_of_sample`).
/// Pairs whose seeds differ are left out.
pub fn compare(
    generations: &[GenerationRow],
    selected: &[SelectedRow],
    generalisation: &[GeneralisationRow],
    objectives: &[(String, Vec<Metric>)],
) -> Vec<ComparisonRow> {
    // (variant, road) → algorithm → seed → final hypervolume, in order of appearance.
    type Finals = BTreeMap<u64, (usize, f64)>;
    type Cell = ((String, String), Vec<(AlgorithmKind, Finals)>);
    let mut cells: Vec<Cell> = Vec::new();
    for r in generations {
        let g = &r.key.group;
        let cell_key = (g.variant.clone(), g.road.clone());
        let pos = match cells.iter().position(|c| c.0 == cell_key) {
            Some(p) => p,
            None => {
                cells.push((cell_key, Vec::new()));
                cells.len() - 1
            }
        };
        let algs = &mut cells[pos].1;
        let a = match algs.iter().position(|x| x.0 == g.algorithm) {
            Some(p) => p,
            None => {
                algs.push((g.algorithm, BTreeMap::new()));
                algs.len() - 1
            }
        };
        let e = algs[a]
            .1
            .entry(r.key.seed)
            .or_insert((r.generation, r.hypervolume));
        if r.generation >= e.0 {
            *e = (r.generation, r.hypervolume);
        }
    }
    let mut out = Vec::new();
    for ((variant, road), algs) in &cells {
        if algs.len() < 2 {
            continue;
        }
        let mut metrics: Vec<(String, Vec<Vec<f64>>)> = vec![(
            HYPERVOLUME.to_string(),
            algs.iter()
                .map(|(_, f)| f.values().map(|x| x.1).collect())
                .collect(),
        )];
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
                                        .filter(|g| g.selected == Some((*a, *seed)))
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

impl Record for ComparisonRow {
    const FILE: &'static str = "comparisons.parquet";

    fn write(&self, b: &mut Builder) {
        b.s(col::VARIANT, &self.variant);
        b.s(col::ROAD, &self.road);
        b.s(cols::METRIC, &self.metric);
        b.s(cols::ALGORITHM_A, self.algorithm_a.name());
        b.s(cols::ALGORITHM_B, self.algorithm_b.name());
        b.i(cols::N_A, self.n_a as i64);
        b.i(cols::N_B, self.n_b as i64);
        b.f(cols::MEDIAN_A, self.median_a);
        b.f(cols::MEDIAN_B, self.median_b);
        b.f(cols::U, self.u);
        b.f(cols::P_VALUE, self.p_value);
        b.b(cols::EXACT, self.exact);
        b.f(cols::P_HOLM, self.p_holm);
        b.f(cols::A12, self.a12);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let (variant, road, metric) = (
            c.str(col::VARIANT)?,
            c.str(col::ROAD)?,
            c.str(cols::METRIC)?,
        );
        let (aa, ab) = (c.str(cols::ALGORITHM_A)?, c.str(cols::ALGORITHM_B)?);
        let (na, nb) = (c.count(cols::N_A)?, c.count(cols::N_B)?);
        let (ma, mb, u, p, ph, e) = (
            c.f64(cols::MEDIAN_A)?,
            c.f64(cols::MEDIAN_B)?,
            c.f64(cols::U)?,
            c.f64(cols::P_VALUE)?,
            c.f64(cols::P_HOLM)?,
            c.f64(cols::A12)?,
        );
        let exact = c.bool(cols::EXACT)?;
        (0..c.height())
            .map(|i| {
                Ok(ComparisonRow {
                    variant: variant[i].clone(),
                    road: road[i].clone(),
                    metric: metric[i].clone(),
                    algorithm_a: parse_algorithm(c, &aa[i])?,
                    algorithm_b: parse_algorithm(c, &ab[i])?,
                    n_a: na[i] as usize,
                    n_b: nb[i] as usize,
                    median_a: ma[i],
                    median_b: mb[i],
                    u: u[i],
                    p_value: p[i],
                    exact: exact[i],
                    p_holm: ph[i],
                    a12: e[i],
                })
            })
            .collect()
    }
}
