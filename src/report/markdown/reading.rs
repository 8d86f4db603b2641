//! The reading: what reproduces and what does not, the algorithms compared,
//! how the selected designs hold out of sample, and how the paper's
//! ambiguities were resolved.

use super::super::doc::Doc;
use super::super::format::{pct, sig};
use super::words::{dampers, median_gap, p_value, who_subject, with_article};
use crate::analysis::{Stat, Study};
use crate::model::{Metric, Suspension};
use crate::spec::Experiment;

pub(super) fn reading(exp: &Experiment, study: &Study, doc: &mut Doc) {
    doc.heading(2, "Reading");
    let mut items: Vec<String> = Vec::new();
    let objectives = &study.objectives;
    let mut reproduces = Vec::new();
    let mut fails = Vec::new();
    for t in &study.roads {
        if let (Some(b), Some(p)) = (&t.baseline, &t.published) {
            let j1 = format!(
                "`{}` ({} {})",
                t.road,
                objectives[0].name(),
                pct(t.published_improvement(objectives[0]))
            );
            if objectives
                .iter()
                .all(|m| m.of(&p.metrics) < m.of(&b.metrics))
            {
                reproduces.push(j1);
            } else {
                fails.push(j1);
            }
        }
    }
    if !reproduces.is_empty() {
        items.push(format!(
            "The paper's published design improves every index over the baseline on {}.",
            reproduces.join(", ")
        ));
    }
    if !fails.is_empty() {
        let head = format!(
            "The paper's design does not improve every index on {}",
            fails.join(", ")
        );
        let mean_damping = |s: &Suspension| s.damping.iter().sum::<f64>() / 4.0;
        match (&study.published, &study.baseline) {
            (Some(p), Some(b)) if mean_damping(&p.suspension) > mean_damping(b) => {
                let claim = study
                    .paper
                    .as_ref()
                    .and_then(|x| x.improvement.get(Metric::J1.name()))
                    .map(|v| format!(", not {v} % better"))
                    .unwrap_or_default();
                items.push(format!("{head}: its dampers ({} Ns/m against {}) are far firmer, and on a road with broad-band content above the body's resonance a firmer damper passes more of it to the body, so ride comfort J1 gets worse{claim}.",
                    dampers(&p.suspension),
                    dampers(b)
                ));
            }
            _ => items.push(format!("{head}.")),
        }
    }
    // The fronts compared, one line per road set: the mean final
    // hypervolumes once, then each pair the rank test decides or cannot.
    for t in &study.roads {
        let pairs: Vec<_> = study
            .compared
            .iter()
            .filter(|c| c.variant == t.variant && c.road == t.road && c.is_hypervolume())
            .collect();
        if pairs.is_empty() {
            continue;
        }
        let means: Vec<String> = study
            .ablation
            .iter()
            .filter(|r| r.group.variant == t.variant && r.group.road == t.road)
            .map(|r| {
                format!(
                    "{} {}",
                    r.group.algorithm.label(),
                    sig(Stat::of(&r.finals).mean)
                )
            })
            .collect();
        let parts: Vec<String> = pairs
            .iter()
            .map(|c| match c.winner {
                Some((w, l)) => format!(
                    "{} covers more of the trade-off than {} (medians {} apart, Holm-adjusted p = {}, A12 = {:.2})",
                    w.label(),
                    with_article(l.label()),
                    median_gap(c),
                    p_value(c.p_holm),
                    c.a12
                ),
                None if c.below_margin => format!(
                    "{} and {} differ consistently but by less than the practical margin (medians {} apart, Holm-adjusted p = {}, A12 = {:.2})",
                    c.algorithm_a.label(),
                    with_article(c.algorithm_b.label()),
                    median_gap(c),
                    p_value(c.p_holm),
                    c.a12
                ),
                None => format!(
                    "{} cannot tell {} and {} apart (Holm-adjusted p = {}; the smallest possible is {})",
                    if c.n_a == c.n_b {
                        format!("{} seeds", c.n_a)
                    } else {
                        format!("{} and {} seeds", c.n_a, c.n_b)
                    },
                    c.algorithm_a.label(),
                    with_article(c.algorithm_b.label()),
                    p_value(c.p_holm),
                    p_value(c.smallest_p)
                ),
            })
            .collect();
        items.push(format!("On `{}`, by the final fronts at the same number of evaluations (mean hypervolume {}): {}.",
            t.road,
            means.join(", "),
            parts.join("; ")
        ));
    }
    for o in &study.out_of_sample {
        // Each index on its own: holds where the interval over fresh
        // realisations lies above 0, does not hold where it lies below,
        // cannot tell where it straddles 0.
        let verdicts: Vec<String> = o
            .metrics
            .iter()
            .map(|h| {
                format!(
                    "{} {} ({} [{}, {}])",
                    h.metric.name(),
                    holdout_verdict(h.low, h.high),
                    pct(h.out),
                    pct(h.low),
                    pct(h.high)
                )
            })
            .collect();
        let all_hold = o.metrics.iter().all(|h| h.low > 0.0);
        let held_in = o.metrics.iter().all(|h| h.in_sample > 0.0);
        if !held_in || all_hold {
            continue;
        }
        let tuned_in = o
            .metrics
            .iter()
            .map(|h| format!("{} {}", h.metric.name(), pct(h.in_sample)))
            .collect::<Vec<_>>()
            .join(", ");
        let pairs = format!(
            "every index better in {} of {} (seed, realisation) pairs",
            o.all_improve.0, o.all_improve.1
        );
        if study.stationary.contains(&o.tuned_on) {
            items.push(format!("{} tuned to the expectation of `{}` improves every index there ({tuned_in}); on {} fresh realisations of `{}`: {}; {pairs}. An expectation has no sample to overfit: what does not carry over is what the expectation leaves out of `{}`.",
                capitalise(&who_subject(&o.who)),
                o.tuned_on,
                o.realisations,
                o.road,
                verdicts.join(", "),
                o.road
            ));
        } else if o.elsewhere() {
            items.push(format!("{} tuned to the sample of `{}` improves every index there ({tuned_in}); on {} fresh realisations of `{}`: {}; {pairs}.",
                capitalise(&who_subject(&o.who)),
                o.tuned_on,
                o.realisations,
                o.road,
                verdicts.join(", ")
            ));
        } else {
            items.push(format!("On `{}` {} improves every index on the sample it was tuned to ({tuned_in}); on {} fresh realisations: {}; {pairs}. Read its in-sample gain as partly the sample's.",
                o.road,
                who_subject(&o.who),
                o.realisations,
                verdicts.join(", ")
            ));
        }
    }
    // The tuned pairs, one line per validated road set: each algorithm's
    // indices decided on their own (Holm within its indices).
    let groups = crate::analysis::summary::distinct(
        study
            .tuned
            .iter()
            .map(|t| (t.road.clone(), t.sample.clone(), t.elsewhere.clone())),
    );
    for (road, sample, elsewhere) in groups {
        let these: Vec<_> = study
            .tuned
            .iter()
            .filter(|t| t.road == road && t.sample == sample && t.elsewhere == elsewhere)
            .collect();
        let parts: Vec<String> = these
            .iter()
            .map(|t| {
                let decided: Vec<Option<bool>> =
                    t.metrics.iter().map(|m| m.expectation_better()).collect();
                let said = if decided.iter().all(|d| d.is_none()) {
                    format!(
                        "{} seeds each cannot tell the two apart on any index",
                        t.seeds.0.min(t.seeds.1)
                    )
                } else if decided.iter().all(|d| *d == Some(true)) {
                    "the expectation-tuned designs hold better on every index".to_string()
                } else if decided.iter().all(|d| *d == Some(false)) {
                    "the sample-tuned designs hold better on every index".to_string()
                } else {
                    t.metrics
                        .iter()
                        .map(|m| {
                            format!(
                                "{} {} against {} ({})",
                                m.metric.name(),
                                pct(m.elsewhere),
                                pct(m.here),
                                match m.expectation_better() {
                                    Some(true) => "expectation-tuned better",
                                    Some(false) => "sample-tuned better",
                                    None => "cannot tell",
                                }
                            )
                        })
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                format!("{}: {said}", t.algorithm.label())
            })
            .collect();
        items.push(format!("On fresh realisations of `{road}`, designs tuned to the expectation of `{elsewhere}` against those tuned to the sample of `{sample}` (the tables above): {}. Each index is decided on its own, Holm-adjusted within an algorithm's {}.",
            parts.join("; "),
            these.first().map(|t| t.metrics.len()).unwrap_or(0)
        ));
    }
    let paper = study.paper.is_some();
    items.push(format!("The balanced selection picks, from each front, the feasible design whose worst improvement over the baseline is largest{}. Where that worst improvement is negative, no design on the front improves every index at once.", if paper { ": the paper's \"balanced improvement across all objectives\"" } else { "" }));
    let l = &exp.main().constraints;
    if !paper {
        // Another car: the model's conventions, without the paper's wording.
        doc.list(std::mem::take(&mut items));
        doc.heading(3, "Conventions");
        items.push("**J1** is the RMS of the body's vertical acceleration ẍ_c, J2 the root of the summed squared tire deflections of the four wheels, J3 the RMS of pitch and roll together.".into());
        let extended: Vec<String> = l
            .extended()
            .iter()
            .map(|(m, v)| format!("`{}` ≤ {v} ({})", m.name(), m.meaning()))
            .collect();
        let extended = if extended.is_empty() {
            String::new()
        } else {
            format!(" Also limited: {}.", extended.join(", "))
        };
        items.push(format!("**Limits**: `max_roll` bounds max |θx| ({} rad), `max_pitch` max |θy| ({} rad), `max_suspension_travel` the largest spring deflection ({} m); a design is feasible when every peak is at or below its limit, the same rule for the optimisers, the tables and `evaluate`.{extended}", l.max_roll, l.max_pitch, l.max_suspension_travel));
        items.push("**Start and gravity**: the car starts at rest in static equilibrium with all states 0; gravity is left out of the dynamics (it only sets the static deflection).".into());
        doc.list(items);
        return;
    }
    doc.list(std::mem::take(&mut items));
    doc.heading(3, "How the paper's ambiguities were resolved");
    items.push("**J1** is printed as the RMS of ẋ_c but named chassis acceleration and given in m/s²: this tool uses the body's vertical acceleration ẍ_c.".into());
    let swap = if l.max_roll == l.max_pitch {
        format!(
            "Both limits are {} rad here, so the swap cannot change a result.",
            l.max_roll
        )
    } else {
        format!("The limits differ here ({} rad roll, {} rad pitch), so the reading matters: this one follows the angles' definitions, not the constraint's labels.", l.max_roll, l.max_pitch)
    };
    items.push(format!("**The constraints' angle names are swapped** in the paper (\"pitch |θx|\", \"roll |θy|\", while θx is roll and θy pitch everywhere else): `max_roll` is max |θx|, `max_pitch` is max |θy|. {swap}"));
    items.push("**The limits** are written as strict inequalities (\"< 0.15 m\"); here a design is feasible when every peak is at or below its limit, the same rule for the optimisers, the tables and `evaluate`.".into());
    items.push(format!("**The road** is described only as \"random broad-band excitation followed by a single road bump, 15 s\": the spec states the road set used (see `roads:` in `{}`), with the rear wheels seeing the front profile (a + b)/v later, as the paper says.", exp.path.display()));
    items.push("**J2** sums the squared tire deflections of the four wheels inside the root, as printed (not their mean).".into());
    items.push("**Start and gravity**: the car starts at rest in static equilibrium with all states 0; gravity is left out, as in the paper's equations.".into());
    items.push("**\"A balanced weighting of three objectives\"**: NSGA-II has no weights; the balance enters only in choosing one design from the front (the selection rule above).".into());
    doc.list(items);
}

/// What an out-of-sample interval allows one to say of an improvement: it
/// holds (above 0), does not hold (below 0), or cannot tell (straddles 0).
pub(super) fn holdout_verdict(low: f64, high: f64) -> &'static str {
    if low > 0.0 {
        "holds"
    } else if high < 0.0 {
        "does not hold"
    } else {
        "cannot tell"
    }
}

/// The first letter in upper case.
fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
