//! `check`: the figures the report states (Table-1 improvements and final
//! hypervolumes), taken from the same [`Study`] the report renders, compared
//! with the expectations committed in the repository, so CI notices when they
//! drift.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::algorithms::AlgorithmKind;
use crate::analysis::{Study, Subject};
use crate::error::{Error, Result};
use crate::model::Metric;
use crate::results::selected::improvement_column;
use crate::results::DesignId;
use crate::spec::Experiment;

/// One expected figure: its value and how far it may move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// The expected value (percent for improvements).
    pub value: f64,
    /// The largest allowed absolute difference.
    pub tolerance: f64,
}

/// A figure `check` guards (not a drawn figure: those are
/// `report::figures::Figure`), typed: what it measures decides its key and its
/// default tolerance.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Guarded {
    /// A named design's improvement over the baseline on a road set: the model
    /// alone, deterministic to rounding.
    Design {
        /// The road set.
        road: String,
        /// The design.
        design: DesignId,
        /// The metric.
        metric: Metric,
    },
    /// The mean improvement of an algorithm's selected designs over its seeds:
    /// what an optimiser found.
    Selected {
        /// The variant.
        variant: String,
        /// The road set.
        road: String,
        /// The algorithm.
        algorithm: AlgorithmKind,
        /// The metric.
        metric: Metric,
    },
    /// An improvement out of sample: mean over fresh realisations of a named
    /// design's (deterministic) or an algorithm's selected designs' (mean over seeds).
    OutOfSample {
        /// The variant.
        variant: String,
        /// The road set.
        road: String,
        /// The design's or the algorithm's name.
        who: String,
        /// Whether `who` is an algorithm (an optimiser's result) or a design (the model alone).
        algorithm: bool,
        /// The metric.
        metric: Metric,
    },
    /// The verdict's decision: 1 to build, 0 to keep the baseline.
    Decision,
    /// The delivered gain of the design the verdict builds (or, keeping the
    /// baseline, of the closest candidate) on its evaluation set.
    Delivered {
        /// The metric.
        metric: Metric,
    },
    /// The mean final hypervolume of an algorithm over its seeds.
    Hypervolume {
        /// The variant.
        variant: String,
        /// The road set (`none` for benchmarks).
        road: String,
        /// The algorithm.
        algorithm: AlgorithmKind,
    },
}

impl Guarded {
    /// The key it has in the expectations file.
    pub fn key(&self) -> String {
        match self {
            Guarded::Design {
                road,
                design,
                metric,
            } => format!("{road}.{design}.{}", improvement_column(*metric)),
            Guarded::Selected {
                variant,
                road,
                algorithm,
                metric,
            } => format!(
                "{variant}.{road}.{algorithm}.{}",
                improvement_column(*metric)
            ),
            Guarded::OutOfSample {
                variant,
                road,
                who,
                metric,
                ..
            } => format!(
                "{variant}.{road}.{who}.{}_out_of_sample",
                improvement_column(*metric)
            ),
            Guarded::Decision => "verdict.decision".into(),
            Guarded::Delivered { metric } => format!("verdict.delivered.{}", metric.name()),
            Guarded::Hypervolume {
                variant,
                road,
                algorithm,
            } => format!("{variant}.{road}.{algorithm}.hypervolume"),
        }
    }

    /// How far it may move before `check` calls it drifted, when expectations
    /// are written: tight for the model alone, looser for what an optimiser
    /// found, and always below the differences the report decides on. Runs
    /// are bit-reproducible, so a figure moves only when the model, the
    /// optimisers or the data do. The smallest hypervolume gap the committed
    /// paper report calls decided is 0.0007 (NSGA-II over NSGA-III on
    /// `paper_road`, [`SMALLEST_DECIDED_HYPERVOLUME_GAP`]); out-of-sample
    /// improvements as small as 0.1 points are stated, and an improvement may
    /// in addition never change sign ([`check`]).
    pub fn tolerance(&self) -> f64 {
        match self {
            Guarded::Design { .. } => 0.05,
            Guarded::Selected { .. } => 0.5,
            Guarded::OutOfSample { algorithm, .. } => {
                if *algorithm {
                    0.1
                } else {
                    0.05
                }
            }
            Guarded::Decision => 0.0,
            Guarded::Delivered { .. } => 0.1,
            Guarded::Hypervolume { .. } => 1e-4,
        }
    }

    /// True for an improvement (percent), whose sign `check` also guards.
    pub fn is_improvement(key: &str) -> bool {
        !key.ends_with(".hypervolume") && key != "verdict.decision"
    }
}

/// The smallest gap between two algorithms' median final hypervolumes that
/// the committed paper report calls decided: the hypervolume tolerance must
/// stay well below it (tested).
pub const SMALLEST_DECIDED_HYPERVOLUME_GAP: f64 = 0.0007;

/// The result of a check: the printed table and the figures that drifted.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOutcome {
    /// figure, expected, got, tolerance, verdict.
    pub table: String,
    /// Keys of the figures outside their tolerance (or missing).
    pub drifted: Vec<String>,
}

/// Every figure the study states, with its value: each named design's
/// improvement on each road set, and per variant, road set and algorithm the
/// mean over seeds of the selected design's improvement and of the final
/// hypervolume.
pub fn figures(study: &Study) -> Vec<(Guarded, f64)> {
    let mut out = Vec::new();
    for d in &study.design_improvements {
        out.push((
            Guarded::Design {
                road: d.road.clone(),
                design: d.design.clone(),
                metric: d.metric,
            },
            d.value,
        ));
    }
    for s in &study.selected {
        if !s.group.is_car() {
            continue;
        }
        for &metric in &study.objectives {
            out.push((
                Guarded::Selected {
                    variant: s.group.variant.clone(),
                    road: s.group.road.clone(),
                    algorithm: s.group.algorithm,
                    metric,
                },
                s.metric(metric).1.mean,
            ));
        }
    }
    for o in &study.out_of_sample {
        for h in &o.metrics {
            out.push((
                Guarded::OutOfSample {
                    variant: o.variant.clone(),
                    // Designs tuned elsewhere: both road sets in the key.
                    road: if o.elsewhere() {
                        format!("{}_tuned_on_{}", o.road, o.tuned_on)
                    } else {
                        o.road.clone()
                    },
                    who: o.who.key(),
                    algorithm: matches!(o.who, Subject::Algorithm(_)),
                    metric: h.metric,
                },
                h.out,
            ));
        }
    }
    for r in &study.ablation {
        out.push((
            Guarded::Hypervolume {
                variant: r.group.variant.clone(),
                road: r.group.road.clone(),
                algorithm: r.group.algorithm,
            },
            r.stat().mean,
        ));
    }
    // The verdict: what it decides and what the design it names delivers.
    if let Some(d) = &study.decision {
        out.push((Guarded::Decision, if d.built.is_some() { 1.0 } else { 0.0 }));
        if let Some(c) = d.built().or(d.best()) {
            for (m, v) in d.objectives.iter().zip(&c.delivered) {
                out.push((Guarded::Delivered { metric: *m }, *v));
            }
        }
    }
    out.sort_by_key(|f| f.0.key());
    out
}

/// Reads an expectations file: one `key: {value: v, tolerance: t}` per line.
pub fn read_expectations(path: &Path) -> Result<BTreeMap<String, Expectation>> {
    let text = crate::road::file::read_text(
        path,
        crate::spec::limits::MAX_SPEC_BYTES,
        "an expectations file (`key: {value, tolerance}` per line)",
    )?;
    crate::spec::limits::yaml_budget(&text).map_err(|m| Error::input(path, None, m))?;
    serde_yaml::from_str(&text).map_err(|e| {
        let at = e
            .location()
            .map(|l| format!("line {} column {}", l.line(), l.column()));
        Error::input(
            path,
            at.as_deref(),
            format!("expected lines `key: {{value: number, tolerance: number}}`: {e}"),
        )
    })
}

fn study(exp: &Experiment, results_root: &Path) -> Result<Study> {
    let res = crate::analysis::load(exp, results_root)?;
    Ok(Study::of(exp, &res))
}

/// Writes the current figures as the expectations file (what `check --update` does).
pub fn write_expectations(exp: &Experiment, results_root: &Path) -> Result<usize> {
    let figs = figures(&study(exp, results_root)?);
    let path = exp.expectations_path();
    let mut text = format!(
        "# Expected Table-1 figures of `{}`, checked by `suspension-lab check {}`.\n\
         # Improvements in percent ((baseline − design)/baseline, positive is better), with the\n\
         # largest allowed absolute difference. Regenerate with `check --update` after a\n\
         # deliberate change to the model or the optimisers, and say why in the commit.\n",
        exp.name,
        exp.path.display()
    );
    for (f, v) in &figs {
        let _ = writeln!(
            text,
            "{}: {{value: {}, tolerance: {}}}",
            f.key(),
            round(*v),
            f.tolerance()
        );
    }
    std::fs::write(path, text).map_err(|e| Error::io(path, e))?;
    Ok(figs.len())
}

fn round(v: f64) -> String {
    if v.is_finite() {
        format!("{:.4}", v)
    } else {
        ".nan".into()
    }
}

/// Compares the recomputed figures with the committed expectations.
pub fn check(exp: &Experiment, results_root: &Path) -> Result<CheckOutcome> {
    let figs: BTreeMap<String, f64> = figures(&study(exp, results_root)?)
        .into_iter()
        .map(|(f, v)| (f.key(), v))
        .collect();
    let path = exp.expectations_path();
    if !path.exists() {
        return Err(Error::input(
            path,
            None,
            format!(
                "no expectations yet: run `suspension-lab check {} --update` to write them from these results, and commit the file",
                exp.path.display()
            ),
        ));
    }
    let expected = read_expectations(path)?;
    Ok(compare(&figs, &expected, path))
}

/// Compares figures with expectations: a figure is within tolerance when it
/// lies within its expectation's tolerance and, for an improvement, has the
/// expectation's sign (a gain that turns into a loss has drifted, however
/// small).
pub fn compare(
    figs: &BTreeMap<String, f64>,
    expected: &BTreeMap<String, Expectation>,
    path: &Path,
) -> CheckOutcome {
    let mut table = format!(
        "{:<60} {:>11} {:>11} {:>9}  verdict\n",
        "figure", "expected", "got", "tolerance"
    );
    let mut drifted = Vec::new();
    for (k, e) in expected {
        let got = figs.get(k).copied();
        let same_sign = |g: f64| {
            !Guarded::is_improvement(k) || e.value == 0.0 || g.signum() == e.value.signum()
        };
        let ok = got.is_some_and(|g| {
            ((g - e.value).abs() <= e.tolerance && same_sign(g)) || (g.is_nan() && e.value.is_nan())
        });
        let verdict = match got {
            None => "MISSING",
            Some(_) if ok => "ok",
            Some(_) => "DRIFTED",
        };
        let _ = writeln!(
            table,
            "{k:<60} {:>11.4} {:>11} {:>9}  {verdict}",
            e.value,
            got.map(|g| format!("{g:.4}")).unwrap_or_else(|| "–".into()),
            e.tolerance
        );
        if !ok {
            drifted.push(k.clone());
        }
    }
    let new: Vec<&String> = figs.keys().filter(|k| !expected.contains_key(*k)).collect();
    if !new.is_empty() {
        let _ = writeln!(
            table,
            "({} figures have no expectation yet: {})",
            new.len(),
            new.iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        table,
        "{} of {} figures within tolerance ({})",
        expected.len() - drifted.len(),
        expected.len(),
        path.display()
    );
    CheckOutcome { table, drifted }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figures_tolerance_follows_what_it_measures_not_its_name() {
        // A design named `v1.1` on a road `r`: the old rule (count the dots)
        // would have given it an optimiser's tolerance.
        let d = Guarded::Design {
            road: "r".into(),
            design: DesignId::Named("v1.1".into()),
            metric: Metric::J1,
        };
        assert_eq!(d.key(), "r.v1.1.J1_improvement");
        assert_eq!(d.tolerance(), 0.05);
        let s = Guarded::Selected {
            variant: "v".into(),
            road: "r".into(),
            algorithm: AlgorithmKind::Nsga2,
            metric: Metric::J2,
        };
        assert_eq!(s.key(), "v.r.nsga2.J2_improvement");
        assert_eq!(s.tolerance(), 0.5);
        let h = Guarded::Hypervolume {
            variant: "v".into(),
            road: "r".into(),
            algorithm: AlgorithmKind::WeightedSumGa,
        };
        assert_eq!(h.key(), "v.r.weighted_sum_ga.hypervolume");
        assert_eq!(h.tolerance(), 1e-4);
    }

    fn one(key: &str, value: f64, tolerance: f64) -> BTreeMap<String, Expectation> {
        BTreeMap::from([(key.to_string(), Expectation { value, tolerance })])
    }

    #[test]
    fn moving_a_hypervolume_by_the_smallest_decided_gap_fails_check() {
        let h = Guarded::Hypervolume {
            variant: "front_rear".into(),
            road: "paper_road".into(),
            algorithm: AlgorithmKind::Nsga3,
        };
        let expected = one(&h.key(), 0.1773, h.tolerance());
        let at = |v: f64| {
            compare(
                &BTreeMap::from([(h.key(), v)]),
                &expected,
                Path::new("e.yaml"),
            )
        };
        assert!(at(0.1773).drifted.is_empty());
        // The expectations file rounds to four decimals: that much must pass.
        assert!(at(0.17735).drifted.is_empty());
        // NSGA-III moved onto NSGA-II's hypervolume: a decided gap vanishes.
        let moved = at(0.1773 + SMALLEST_DECIDED_HYPERVOLUME_GAP);
        assert_eq!(moved.drifted, vec![h.key()], "{}", moved.table);
        assert!(h.tolerance() < SMALLEST_DECIDED_HYPERVOLUME_GAP / 4.0);
    }

    #[test]
    fn an_improvement_that_changes_sign_has_drifted_however_small() {
        let o = Guarded::OutOfSample {
            variant: "front_rear".into(),
            road: "paper_road".into(),
            who: "nsga2".into(),
            algorithm: true,
            metric: Metric::J1,
        };
        let expected = one(&o.key(), 0.05, o.tolerance());
        let at = |v: f64| {
            compare(
                &BTreeMap::from([(o.key(), v)]),
                &expected,
                Path::new("e.yaml"),
            )
            .drifted
        };
        assert!(at(0.12).is_empty());
        assert_eq!(at(-0.03), vec![o.key()], "within 0.1 but a loss now");
        assert_eq!(at(0.3), vec![o.key()], "beyond the tolerance");
        // A missing figure is reported too.
        let none = compare(&BTreeMap::new(), &expected, Path::new("e.yaml"));
        assert_eq!(none.drifted, vec![o.key()]);
    }
}
