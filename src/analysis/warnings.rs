//! The warnings a reader must see before trusting the verdict (CONTRACT.md,
//! "The verdict, machine-readable"): the spec's own, too few seeds, runs not
//! converged, the built design's variables on a bound.

use crate::algorithms::AlgorithmKind;
use crate::results::Results;
use crate::spec::Experiment;

use super::decision::Decision;

/// One warning of the study, as `verdict.json` lists it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StudyWarning {
    /// The kind, as CONTRACT.md names it.
    pub kind: &'static str,
    /// The spec key or the runs it is about.
    #[serde(rename = "where")]
    pub place: String,
    /// What is wrong, what it means and what to do.
    pub message: String,
}

/// The study's warnings: the spec's own (`event_beyond_distance`), then
/// `too_few_seeds`, `not_converged` and `on_bound`.
pub fn warnings(exp: &Experiment, res: &Results, d: &Decision) -> Vec<StudyWarning> {
    let mut out: Vec<StudyWarning> = exp
        .warnings()
        .into_iter()
        .map(|w| StudyWarning {
            kind: w.kind,
            place: w.key,
            message: w.message,
        })
        .collect();
    // With n seeds a side, the smallest two-sided Mann–Whitney p is 2/C(2n, n).
    let seeds = exp
        .variants
        .iter()
        .map(|v| v.seeds.len())
        .min()
        .unwrap_or(0);
    let p = crate::stats::smallest_p(seeds, seeds);
    if seeds > 0 && p >= 0.05 {
        out.push(StudyWarning {
            kind: "too_few_seeds",
            place: "seeds".into(),
            message: format!(
                "with {seeds} seed{} per run group no rank test between algorithms or variants can reach p < 0.05 (the smallest two-sided p is {p:.2}); give `seeds` at least 4 values, 10 for a test with power",
                if seeds == 1 { "" } else { "s" }
            ),
        });
    }
    // A run still improving at its budget: its hypervolume grew by more
    // than 10⁻³ (relative) over its last 10 % of generations.
    let mut runs: Vec<(&crate::results::RunKey, Vec<(usize, f64)>)> = Vec::new();
    // A random search has no generations to converge over: its batches only
    // add uniform samples.
    for g in res
        .generations
        .iter()
        .filter(|g| g.key.group.algorithm != AlgorithmKind::RandomSearch)
    {
        match runs.iter_mut().find(|(k, _)| *k == &g.key) {
            Some((_, v)) => v.push((g.generation, g.hypervolume)),
            None => runs.push((&g.key, vec![(g.generation, g.hypervolume)])),
        }
    }
    let mut groups: Vec<(String, usize, usize)> = Vec::new();
    for (key, mut hv) in runs {
        hv.sort_by_key(|x| x.0);
        let Some(&(last, end)) = hv.last() else {
            continue;
        };
        let from = last - last / 10;
        let Some(&(_, start)) = hv.iter().find(|x| x.0 >= from) else {
            continue;
        };
        let growing = last >= 10 && end > 0.0 && (end - start) / end > 1e-3;
        let place = format!(
            "{}/{} on {}",
            key.group.variant, key.group.algorithm, key.group.road
        );
        match groups.iter_mut().find(|x| x.0 == place) {
            Some(x) => {
                x.1 += growing as usize;
                x.2 += 1;
            }
            None => groups.push((place, growing as usize, 1)),
        }
    }
    let growing: Vec<String> = groups
        .iter()
        .filter(|g| g.1 > 0)
        .map(|(place, k, n)| format!("{place} ({k} of {n} runs)"))
        .collect();
    if !growing.is_empty() {
        out.push(StudyWarning {
            kind: "not_converged",
            place: "generations".into(),
            message: format!(
                "a run's hypervolume still grew by more than 0.1 % over its last 10 % of generations in {} of {} run groups, so their fronts may not be final: {}; raise `generations` or set a `termination`",
                growing.len(),
                groups.len(),
                growing.join(", ")
            ),
        });
    }
    // The built (or best) design's variables on a bound in most seeds.
    let which = if d.built.is_some() {
        "built"
    } else {
        "closest"
    };
    if let Some(c) = d.built().or(d.best()) {
        if let (Some(a), Some(v)) = (
            c.algorithm,
            exp.variants.iter().find(|v| v.name == c.variant),
        ) {
            if let Some(vc) = v.car() {
                let picks: Vec<_> = res
                    .selected
                    .iter()
                    .filter(|s| {
                        let g = &s.key.group;
                        g.variant == c.variant
                            && g.road == c.tuned_on
                            && g.algorithm == a
                            && s.feasible
                    })
                    .collect();
                for (i, (name, _)) in c.variables.iter().enumerate() {
                    let (bounds, key) = vc.bounds.of_variable(name);
                    let near = 0.01 * (bounds[1] - bounds[0]);
                    let low = picks
                        .iter()
                        .filter(|s| s.variables[i] <= bounds[0] + near)
                        .count();
                    let high = picks
                        .iter()
                        .filter(|s| s.variables[i] >= bounds[1] - near)
                        .count();
                    let (k, side) = if low >= high {
                        (low, "lower")
                    } else {
                        (high, "upper")
                    };
                    if 2 * k > picks.len() {
                        out.push(StudyWarning {
                            kind: "on_bound",
                            place: key.into(),
                            message: format!(
                                "{name} of the {which} design's runs is within 1 % of its {side} bound in {k} of {} seeds: the optimum may lie beyond it; widen `{key}`",
                                picks.len()
                            ),
                        });
                    }
                }
            }
        }
    }
    out
}
