//! `results/<name>/verdict.json`: the decision as CONTRACT.md's "The verdict,
//! machine-readable" writes it, for scripts and checks that read the answer
//! rather than the report.

use std::path::Path;

use serde_json::{json, Map, Value};

use crate::analysis::decision::{Candidate, Decision};
use crate::error::{Error, Result};

/// The file's name inside the results folder.
pub const FILE: &str = "verdict.json";

/// Objective name → value.
fn by_objective(d: &Decision, values: impl Iterator<Item = Value>) -> Value {
    Value::Object(
        d.objectives
            .iter()
            .map(|m| m.name().to_string())
            .zip(values)
            .collect::<Map<_, _>>(),
    )
}

/// A candidate's gains and intervals by objective.
fn gains(d: &Decision, c: &Candidate) -> (Value, Value) {
    (
        by_objective(d, c.delivered.iter().map(|v| json!(v))),
        by_objective(d, c.interval.iter().map(|(lo, hi)| json!([lo, hi]))),
    )
}

/// The decision as the JSON document CONTRACT.md describes.
pub fn document(d: &Decision) -> Value {
    let variables = |v: &[(String, f64)]| {
        Value::Object(
            v.iter()
                .map(|(n, x)| (n.clone(), json!(x)))
                .collect::<Map<_, _>>(),
        )
    };
    let candidates: Vec<Value> = d
        .candidates
        .iter()
        .map(|c| {
            let (delivered, interval) = gains(d, c);
            json!({
                "variant": c.variant,
                "algorithm": c.algorithm.map(|a| a.name()),
                "seed": c.seed,
                "label": c.label,
                "tuned_on": c.tuned_on,
                "design": variables(&c.variables),
                "delivered": delivered,
                "interval": interval,
                "every_index_better": c.every_index_better,
                "seeds_holding": c.seeds_holding.map(|(k, n)| json!({"holds": k, "of": n})),
                "seeds_interval": by_objective(d, c.seeds_interval.iter().map(|(lo, hi)| json!([lo, hi]))),
                "seeds_spread": Value::Object(
                    c.seeds_spread
                        .iter()
                        .map(|(n, lo, hi)| (n.clone(), json!([lo, hi])))
                        .collect::<Map<_, _>>()
                ),
                "clears_margin": c.clears(d.margin),
            })
        })
        .collect();
    let mut out = match d.built() {
        Some(c) => {
            let (delivered, interval) = gains(d, c);
            json!({
                "decision": "build",
                "design": variables(&c.variables),
                "variant": c.variant,
                "algorithm": c.algorithm.map(|a| a.name()),
                "seed": c.seed,
                "rule": d.rule,
                "delivered": delivered,
                "interval": interval,
            })
        }
        None => json!({
            "decision": "keep_baseline",
            "design": variables(&d.baseline),
            "variant": null,
            "algorithm": null,
            "seed": null,
            "rule": d.rule,
            "delivered": by_objective(d, d.objectives.iter().map(|_| json!(0.0))),
            "interval": by_objective(d, d.objectives.iter().map(|_| json!([0.0, 0.0]))),
            "shortfall": Value::Object(
                d.shortfalls()
                    .iter()
                    .map(|(m, lo)| (m.name().to_string(), json!(lo)))
                    .collect::<Map<_, _>>()
            ),
        }),
    };
    let o = out.as_object_mut().expect("an object");
    o.insert("road".into(), json!(d.road));
    o.insert("margin".into(), json!(d.margin));
    o.insert("candidates".into(), Value::Array(candidates));
    o.insert(
        "evaluation_set".into(),
        json!({
            "realisations": d.realisations,
            "scenarios": d.conditions.as_ref().map_or(1, |c| c.1 * c.2),
            "conditions_of": d.conditions.as_ref().map(|c| c.0.clone()),
        }),
    );
    o.insert(
        "excluded_variants".into(),
        json!(d.excluded.iter().map(|e| &e.0).collect::<Vec<_>>()),
    );
    o.insert("warnings".into(), json!(d.warnings));
    if let Some(e) = &d.equivalent {
        // The best by the rule, equivalent within the margin to the simpler
        // candidate built in its place.
        let best = &d.candidates[e.best];
        o.insert(
            "instead_of".into(),
            json!({
                "variant": best.variant,
                "algorithm": best.algorithm.map(|a| a.name()),
                "seed": best.seed,
                "label": best.label,
                "largest_difference": e.largest,
            }),
        );
    }
    if let Some(r) = &d.rounded {
        o.insert(
            "rounded".into(),
            json!({
                "design": variables(&r.variables),
                "delivered": by_objective(d, r.delivered.iter().map(|g| json!(g))),
                "feasible_share": r.feasible_share,
            }),
        );
    }
    if let Some(t) = &d.tolerance {
        o.insert(
            "tolerance".into(),
            json!({
                "draws": t.draws,
                "stiffness": t.stiffness,
                "damping": t.damping,
                "every_index_better": t.every_index_better,
                "clears_margin": t.clears_margin,
            }),
        );
    }
    out
}

/// Writes `verdict.json` into a results folder (through a temporary file, so
/// a reader never sees half of it).
pub fn write(d: &Decision, results: &Path) -> Result<()> {
    let path = results.join(FILE);
    let tmp = results.join(format!(".{FILE}.tmp"));
    let text = serde_json::to_string_pretty(&document(d)).expect("JSON of plain values") + "\n";
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))
}

/// A warning read back: its kind, where, and its message.
pub type ReadWarning = (String, String, String);

/// The decision and the warnings of a results folder's `verdict.json`, as
/// `run` prints them after the report: `None` where there is none (a
/// benchmark) or it does not read.
pub fn read_back(results: &Path) -> Option<(String, Vec<ReadWarning>)> {
    let text = std::fs::read_to_string(results.join(FILE)).ok()?;
    let v: Value = serde_json::from_str(&text).ok()?;
    let decision = v.get("decision")?.as_str()?.to_string();
    let warnings = v
        .get("warnings")?
        .as_array()?
        .iter()
        .filter_map(|w| {
            let s = |k: &str| w.get(k).and_then(Value::as_str).map(str::to_string);
            Some((s("kind")?, s("where")?, s("message")?))
        })
        .collect();
    Some((decision, warnings))
}
