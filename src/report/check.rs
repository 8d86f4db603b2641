//! `check`: recompute the Table-1 improvement percentages (and hypervolumes)
//! from saved results and compare them with the expectations committed in the
//! repository, so CI notices when they drift.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{design_row, distinct, final_hypervolumes, mean_sd, rows_where, Results};
use crate::error::{Error, Result};
use crate::optim::select::improvement;
use crate::spec::{Experiment, ProblemKind};

/// One expected figure: its value and how far it may move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// The expected value (percent for improvements).
    pub value: f64,
    /// The largest allowed absolute difference.
    pub tolerance: f64,
}

/// The result of a check: the printed table and the figures that drifted.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOutcome {
    /// figure, expected, got, tolerance, verdict.
    pub table: String,
    /// Names of the figures outside their tolerance (or missing).
    pub drifted: Vec<String>,
}

/// Default tolerance of a recomputed figure when expectations are written:
/// tight for the model alone, looser for what an optimiser found.
fn default_tolerance(key: &str) -> f64 {
    if key.ends_with("hypervolume") {
        0.005
    } else if key.split('.').count() == 3 {
        0.05
    } else {
        1.0
    }
}

/// The figures `check` guards, recomputed from results: for each road set,
/// `<road>.<design>.<metric>_improvement` of every named design (the model alone),
/// and for each variant, road set and algorithm the mean over seeds of the
/// selected design's `<metric>_improvement` and of the final `hypervolume`.
pub fn figures(exp: &Experiment, res: &Results) -> Result<BTreeMap<String, f64>> {
    let mut out = BTreeMap::new();
    let main = &exp.variants[0];
    let car = main.spec.problem == ProblemKind::FullCar;
    if car {
        let d = res
            .designs
            .as_ref()
            .ok_or_else(|| Error::input(&res.dir, None, "designs.parquet is missing"))?;
        let mut seen = std::collections::BTreeSet::new();
        for v in &exp.variants {
            let vrows = rows_where(d, &[("variant", &v.name)]);
            for road in distinct(d, "road", &vrows) {
                if !seen.insert(road.clone()) {
                    continue;
                }
                let b = design_row(d, &v.name, &road, "baseline");
                for name in distinct(
                    d,
                    "design",
                    &rows_where(d, &[("variant", &v.name), ("road", &road)]),
                ) {
                    if name == "baseline" {
                        continue;
                    }
                    if let (Some(b), Some(q)) = (b, design_row(d, &v.name, &road, &name)) {
                        for m in &main.spec.objectives {
                            let c = d.f64(m.name()).expect("metric column");
                            out.insert(
                                format!("{road}.{name}.{}_improvement", m.name()),
                                improvement(c[b], c[q]),
                            );
                        }
                    }
                }
            }
        }
    }
    let s = &res.selected;
    for v in &exp.variants {
        let vrows = rows_where(s, &[("variant", &v.name)]);
        for road in distinct(s, "road", &vrows) {
            for a in distinct(s, "algorithm", &vrows) {
                let r = rows_where(
                    s,
                    &[("variant", &v.name), ("road", &road), ("algorithm", &a)],
                );
                if car {
                    for m in &v.spec.objectives {
                        let col = format!("{}_improvement", m.name());
                        let vals: Vec<f64> = r
                            .iter()
                            .map(|&i| s.f64(&col).map(|c| c[i]).unwrap_or(f64::NAN))
                            .collect();
                        out.insert(format!("{}.{road}.{a}.{col}", v.name), mean_sd(&vals).0);
                    }
                }
            }
        }
    }
    for (v, _, a, road, hv, _) in final_hypervolumes(&res.generations) {
        out.insert(format!("{v}.{road}.{a}.hypervolume"), mean_sd(&hv).0);
    }
    Ok(out)
}

/// Reads an expectations file: one `key: {value: v, tolerance: t}` per line.
pub fn read_expectations(path: &Path) -> Result<BTreeMap<String, Expectation>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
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

/// Writes the current figures as the expectations file (what `check --update` does).
pub fn write_expectations(exp: &Experiment, results_root: &Path) -> Result<usize> {
    let res = Results::load(results_root, exp)?;
    let figs = figures(exp, &res)?;
    let path = exp.expectations_path();
    let mut text = format!(
        "# Expected Table-1 figures of `{}`, checked by `suspension-lab check {}`.\n\
         # Improvements in percent ((baseline − design)/baseline, positive is better), with the\n\
         # largest allowed absolute difference. Regenerate with `check --update` after a\n\
         # deliberate change to the model or the optimisers, and say why in the commit.\n",
        exp.spec.name,
        exp.path.display()
    );
    for (k, v) in &figs {
        let _ = writeln!(
            text,
            "{k}: {{value: {}, tolerance: {}}}",
            round(*v),
            default_tolerance(k)
        );
    }
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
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
    let res = Results::load(results_root, exp)?;
    let figs = figures(exp, &res)?;
    let path = exp.expectations_path();
    let expected = read_expectations(&path)?;
    let mut table = format!(
        "{:<60} {:>11} {:>11} {:>9}  verdict\n",
        "figure", "expected", "got", "tolerance"
    );
    let mut drifted = Vec::new();
    for (k, e) in &expected {
        let got = figs.get(k).copied();
        let ok = got.is_some_and(|g| {
            (g - e.value).abs() <= e.tolerance || (g.is_nan() && e.value.is_nan())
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
    Ok(CheckOutcome { table, drifted })
}
