//! The report's first screen: the design to build as its variables, which
//! rule picked it, what it gains on each index in sample and out of sample,
//! how far it stays from the limits, its comfort band, and one sentence on
//! the algorithms.

use std::fmt::Write as _;

use super::super::doc::{Doc, Table};
use super::super::format::{grouped, pct, sig3};
use super::words::{median_gap, p_value, with_article};
use crate::analysis::decision::{Candidate, Decision};
use crate::analysis::verdict::Verdict;
use crate::analysis::Study;

/// A design variable's name in words ("front springs").
fn variable_words(name: &str) -> String {
    name.replace("_stiffness", " springs")
        .replace("_damping", " dampers")
        .replace("stiffness_", "spring ")
        .replace("damping_", "damper ")
        .replace('_', " ")
}

/// A design variable's unit, none where it has none.
fn unit_words(name: &str) -> &'static str {
    match super::tables::variable_unit(name) {
        "–" => "",
        u => u,
    }
}

/// A design variable's value as the report writes it: grouped digits for
/// rates, two decimals for a ratio (a variable without a unit).
fn value_words(name: &str, v: f64) -> String {
    if unit_words(name).is_empty() {
        format!("{v:.2}")
    } else {
        grouped(v)
    }
}

/// A design variable in words with its unit ("front springs 27 800 N/m").
fn variable(name: &str, v: f64) -> String {
    let unit = unit_words(name);
    format!("{} {} {unit}", variable_words(name), value_words(name, v))
        .trim_end()
        .to_string()
}

/// What a selection rule does, for the sentence that names it.
fn rule_words(rule: &str) -> &'static str {
    match rule {
        "balanced" => "the feasible design whose worst improvement over the baseline is largest",
        "knee" => "the knee, farthest below the plane through the front's extremes",
        _ => "the design closest to the ideal point by the spec's weights",
    }
}

/// One sentence on whether the design delivers: per objective, its gain on
/// fresh realisations holds (interval above 0), is within noise, or does not
/// hold (interval below 0); without validation, its in-sample gains.
fn conclusion(v: &Verdict) -> String {
    let names = |f: &dyn Fn(&crate::analysis::verdict::VerdictIndex) -> bool| -> Vec<&str> {
        v.indices
            .iter()
            .filter(|i| f(i))
            .map(|i| i.metric.name())
            .collect()
    };
    let list = |n: &[&str]| match n {
        [] => String::new(),
        [one] => one.to_string(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    };
    if v.delivery.is_none() {
        let better = names(&|i| i.in_sample > 0.0);
        return if better.len() == v.indices.len() {
            "It improves every index on the road it was tuned to; no validation says whether that holds on others.".into()
        } else {
            format!(
                "On the road it was tuned to it improves {} only; no validation says whether that holds on others.",
                if better.is_empty() { "nothing".into() } else { list(&better) }
            )
        };
    }
    let holds = names(&|i| i.out.is_some_and(|o| o.1 > 0.0));
    let noise = names(&|i| i.within_noise());
    let fails = names(&|i| i.out.is_some_and(|o| o.2 < 0.0));
    if holds.len() == v.indices.len() {
        return "On fresh roads it improves every index, each with a 95 % interval above zero."
            .into();
    }
    let mut parts = Vec::new();
    if !holds.is_empty() {
        parts.push(format!("on fresh roads it improves {}", list(&holds)));
    }
    if !noise.is_empty() {
        parts.push(format!("{} within noise", list(&noise)));
    }
    if !fails.is_empty() {
        parts.push(format!("{} worse than the baseline", list(&fails)));
    }
    let mut s = parts.join("; ");
    if let Some(c) = s.get(..1) {
        s = c.to_uppercase() + &s[1..];
    }
    format!("{s}.")
}

/// A candidate's delivered gain on one objective with its interval
/// ("+0.8 [+0.3, +1.4]"), or the gain alone where it has none.
fn gain(d: &Decision, c: &Candidate, k: usize) -> String {
    let (lo, hi) = c.interval[k];
    if d.realisations == 0 || !(lo.is_finite() && hi.is_finite()) {
        pct(c.delivered[k])
    } else {
        format!("{} [{}, {}]", pct(c.delivered[k]), pct(lo), pct(hi))
    }
}

/// Which variants the candidates leave out, and why.
fn excluded_words(d: &Decision) -> String {
    let list = |validated: bool| -> Vec<String> {
        d.excluded
            .iter()
            .filter(|e| e.1 == validated)
            .map(|e| format!("`{}`", e.0))
            .collect()
    };
    let mut s = String::new();
    let (other, none) = (list(true), list(false));
    if !none.is_empty() {
        let _ = write!(
            s,
            " Not validated on `{}`, so not weighed: {}.",
            d.road,
            none.join(", ")
        );
    }
    if !other.is_empty() {
        let _ = write!(
            s,
            " Validated under their own conditions (another car, or a duty cycle's loads and speeds), so not on this set and not weighed: {}.",
            other.join(", ")
        );
    }
    s
}

/// How the built (or closest) candidate's algorithm does over its seeds:
/// the two-level interval of the delivered gains and the picks' spread.
fn seeds_sentence(d: &Decision, c: &Candidate, doc: &mut Doc) {
    let Some((_, n)) = c.seeds_holding.filter(|s| s.1 >= 2) else {
        return;
    };
    let gains: Vec<String> = d
        .objectives
        .iter()
        .zip(&c.seeds_interval)
        .map(|(m, (lo, hi))| format!("{} [{}, {}]", m.name(), pct(*lo), pct(*hi)))
        .collect();
    let spread: Vec<String> = c
        .seeds_spread
        .iter()
        .map(|(name, lo, hi)| {
            let unit = unit_words(name);
            format!(
                "{} {}–{} {unit}",
                variable_words(name),
                value_words(name, *lo),
                value_words(name, *hi)
            )
            .trim_end()
            .to_string()
        })
        .collect();
    doc.paragraph(format!(
        "Over the {n} seeds of the {} candidate's algorithm and variant (a two-level bootstrap: seeds, then realisations), what running the study again delivers lies in {}; their picks span {}: the {} design is one run's.",
        if d.built.is_some() { "built" } else { "closest" },
        gains.join(", "),
        spread.join(", "),
        if d.built.is_some() { "built" } else { "closest" }
    ));
}

/// The decision's opening lines, the rule it applied, the candidates table
/// and the study's warnings.
fn decision_lines(d: &Decision, doc: &mut Doc) {
    let vars = |v: &[(String, f64)]| -> String {
        v.iter()
            .map(|(n, x)| variable(n, *x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let on = if let (true, Some((v, loads, speeds))) = (d.realisations > 0, &d.conditions) {
        let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        let each = format!("{} × {}", plural(*loads, "load"), plural(*speeds, "speed"));
        match v.split(" + ").collect::<Vec<_>>()[..] {
            [one] => format!(
                "on {} fresh realisations of `{}`, each under `{one}`'s {each} by its statistic",
                d.realisations, d.road
            ),
            ref many => format!(
                "on {} fresh realisations of `{}`, each under the union of {} loads and speeds ({each}, each weighted by the mean of its weights over them, by `{}`'s statistic)",
                d.realisations,
                d.road,
                many.iter()
                    .map(|m| format!("`{m}`'s"))
                    .collect::<Vec<_>>()
                    .join(" and "),
                many[0]
            ),
        }
    } else if d.realisations > 0 {
        format!("on {} fresh realisations of `{}`", d.realisations, d.road)
    } else {
        format!("on `{}` itself (the spec has no `validation:`)", d.road)
    };
    match (d.built(), d.best()) {
        (Some(c), _) => {
            doc.paragraph(format!("**Build**: {}.", vars(&c.variables)));
            if let Some(e) = &d.equivalent {
                let best = &d.candidates[e.best];
                doc.paragraph(format!(
                    "{} is built in place of {}, the best by `{}`: on every index their paired difference lies within ±{} % (the largest end of its 90 % interval is {:.2} %: two one-sided tests at 5 %, equivalent), and {} is the simpler, tuned to {} against {}.",
                    c.name(),
                    best.name(),
                    d.rule,
                    d.margin,
                    e.largest,
                    c.name(),
                    conditions(c.conditions),
                    conditions(best.conditions)
                ));
            }
        }
        (None, Some(c)) => {
            let short: Vec<String> = d
                .shortfalls()
                .iter()
                .map(|(m, lo)| {
                    if lo.is_finite() {
                        format!("{} (its interval starts at {})", m.name(), pct(*lo))
                    } else {
                        m.name().to_string()
                    }
                })
                .collect();
            doc.paragraph(format!(
                "**Keep the baseline**: no candidate improves every index by at least {} % {on}. The closest, {}, falls short on {}.",
                d.margin,
                c.name(),
                short.join(" and ")
            ));
        }
        (None, None) => {
            doc.paragraph(format!(
                "**Keep the baseline**: no run found a feasible design with gains {on} to weigh."
            ));
        }
    }
    if !d.candidates.is_empty() {
        doc.paragraph(format!(
            "The rule: of the {} candidates below (each variant's and algorithm's median-seed pick by the rule, that run's comfort-first and road-holding-first knees — the best on J1, resp. J2, among its front designs no worse than the baseline on the other objectives in sample, where they are other designs — and every named design), weighed {on} and paired with the baseline on every realisation, build the best by `{}` among those whose every delivered 95 % interval lies at least {} % above zero, or in its place one tuned to fewer conditions that also clears it and is equivalent to it within ±{} % on every index (the 90 % interval of their paired difference inside the margin: two one-sided tests at 5 %); if none clears it, keep the baseline.{}",
            d.candidates.len(),
            d.rule,
            d.margin,
            d.margin,
            excluded_words(d)
        ));
        let mut table = Table::new().text("candidate").text("tuned on");
        for m in &d.objectives {
            table = table.number(m.name());
        }
        let mut table = table
            .number("every index better")
            .number("seeds holding")
            .mark(format!("clears {} %", d.margin));
        for (i, c) in d.candidates.iter().enumerate() {
            let cells: Vec<String> = (0..d.objectives.len()).map(|k| gain(d, c, k)).collect();
            let name = if d.built == Some(i) {
                format!("**{}** (built)", c.name())
            } else {
                c.name()
            };
            let mut row = vec![name, format!("`{}`", c.tuned_on)];
            row.extend(cells);
            row.push(format!("{:.0} %", 100.0 * c.every_index_better));
            row.push(
                c.seeds_holding
                    .map_or("–".into(), |(k, n)| format!("{k} of {n}")),
            );
            row.push(if c.clears(d.margin) { "yes" } else { "no" }.into());
            table.row(row);
        }
        doc.table(table);
    }
    if let Some(c) = d.built().or(d.best()) {
        seeds_sentence(d, c, doc);
    }
    if let Some(t) = &d.tolerance {
        doc.paragraph(format!(
            "Within its tolerances (springs ±{:.0} %, dampers ±{:.0} %, each variable drawn uniformly and independently, {} draws on the same evaluation set), the {} design improves every index in {:.0} % of the draws and clears the {} % margin on every index in {:.0} %.",
            100.0 * t.stiffness,
            100.0 * t.damping,
            t.draws,
            if d.built.is_some() { "built" } else { "closest" },
            100.0 * t.every_index_better,
            d.margin,
            100.0 * t.clears_margin
        ));
    }
    if let (Some(r), Some(c)) = (&d.rounded, d.built().or(d.best())) {
        let gains: Vec<String> = d
            .objectives
            .iter()
            .zip(&r.delivered)
            .zip(&c.delivered)
            .map(|((m, g), was)| format!("{} {} (as picked {})", m.name(), pct(*g), pct(*was)))
            .collect();
        let clears = r.delivered.iter().all(|g| *g >= d.margin);
        doc.paragraph(format!(
            "Rounded to the catalogue steps (`round:`), the {} design is {}; on the same evaluation set it delivers {}, within every limit on {:.0} % of the realisations: its mean gains {} the {} % margin (means over the realisations: no interval is kept for the rounded design).",
            if d.built.is_some() { "built" } else { "closest" },
            vars(&r.variables),
            gains.join(", "),
            100.0 * r.feasible_share,
            if clears { "still clear" } else { "no longer all clear" },
            d.margin
        ));
    }
    if !d.warnings.is_empty() {
        doc.paragraph("Warnings:");
        doc.list(
            d.warnings
                .iter()
                .map(|w| format!("`{}` ({}): {}.", w.place, w.kind, w.message))
                .collect(),
        );
    }
}

/// The opening section of a car report: the decision, then the built (or
/// closest) design's detail; nothing to build without a feasible design.
pub(super) fn verdict_section(study: &Study, doc: &mut Doc) {
    doc.heading(2, "Verdict");
    if let Some(d) = &study.decision {
        decision_lines(d, doc);
    }
    let Some(v) = &study.verdict else {
        let any_run = study
            .decision
            .as_ref()
            .is_some_and(|d| d.candidates.iter().any(|c| c.algorithm.is_some()));
        if !any_run {
            doc.paragraph(
                "No run found a feasible design: there is nothing to build. The limits may be tighter than any design in the bounds can meet.",
            );
        }
        return;
    };
    let built = study.decision.as_ref().is_none_or(|d| d.built.is_some());
    if !built {
        let vars: Vec<String> = v.variables.iter().map(|(n, x)| variable(n, *x)).collect();
        doc.paragraph(format!("The closest candidate: {}.", vars.join(", ")));
    }
    match study.decision.as_ref().filter(|d| d.built.is_none()) {
        // Not built: what it does, not in bold, and why that is not enough.
        Some(d) => {
            let short: Vec<&str> = d.shortfalls().iter().map(|(m, _)| m.name()).collect();
            doc.paragraph(format!(
                "{} It is not built: {} {} short of the {} % margin.",
                conclusion(v),
                short.join(" and "),
                if short.len() == 1 { "falls" } else { "fall" },
                d.margin
            ));
        }
        None => {
            doc.paragraph(format!("**{}**", conclusion(v)));
        }
    }
    doc.paragraph(format!(
        "This is {}'s selected design of seed {} on `{}`{}, picked from that run's front by `{}` ({}); of the {} seeds' picks it is the median by that score: one run's design, not a mean of parameters.",
        v.algorithm.label(),
        v.seed,
        v.road,
        if study.decision.as_ref().is_some_and(|d| d.candidates.iter().any(|c| c.variant != v.variant)) {
            format!(" (variant `{}`)", v.variant)
        } else {
            String::new()
        },
        v.selection,
        rule_words(&v.selection),
        v.seeds
    ));
    let mut table = Table::new()
        .text("index")
        .number(format!("in sample ({} seeds' range)", v.seeds));
    if let Some(d) = &v.delivery {
        table = table.number(format!(
            "out of sample, {} fresh realisations [95 %]",
            d.realisations
        ));
    }
    for i in &v.indices {
        let mut row = vec![
            format!("{} ({})", i.metric.name(), i.metric.meaning()),
            format!(
                "{} ({} to {})",
                pct(i.in_sample),
                pct(i.seeds_range.0),
                pct(i.seeds_range.1)
            ),
        ];
        if let Some((m, lo, hi)) = i.out {
            row.push(format!(
                "{} [{}, {}]{}",
                pct(m),
                pct(lo),
                pct(hi),
                if i.within_noise() {
                    ", within noise"
                } else if hi < 0.0 {
                    ", worse"
                } else {
                    ""
                }
            ));
        }
        table.row(row);
    }
    doc.table(table);
    let mut said = Vec::new();
    if let Some(d) = &v.delivery {
        said.push(format!(
            "Every index better than the baseline on {} of {} fresh realisations; within every limit on {} of {}.",
            d.all_improve, d.realisations, d.feasible, d.realisations
        ));
    } else {
        said.push("The spec has no `validation:`, so nothing says how the design does on roads it was not tuned to.".into());
    }
    if let Some(m) = &v.margins {
        let bound = if m.at_bounds.is_empty() {
            "no variable is within 1 % of a bound".to_string()
        } else {
            format!(
                "{}, so the optimum may lie beyond the bounds",
                m.at_bounds.join(", ")
            )
        };
        let binding = if m.binding.is_empty() {
            "no limit binds".to_string()
        } else {
            format!("the {} limit binds", m.binding.join(" and "))
        };
        said.push(format!(
            "Margins on `{}`: peak travel {:.0} %, roll {:.0} %, pitch {:.0} % of their limits; {binding}; {bound}.",
            m.road, m.shares[0], m.shares[1], m.shares[2]
        ));
        if let Some(t) = v.tyres.as_ref().filter(|t| t.lift_off > 0.0) {
            let longest = t.longest_lift_off.map_or(String::new(), |(w, at, lasts)| {
                format!(
                    ", longest the {} for {:.0} ms at {:.1} s",
                    crate::model::statics::WHEELS[w],
                    1e3 * lasts,
                    at
                )
            });
            said.push(if study.one_sided {
                format!(
                    "A wheel is off `{}` for {:.1} % of the run{longest} (dynamic load coefficient {:.2}): the one-sided tyres let it leave the road and give no force there, as a car's do.",
                    m.road,
                    100.0 * t.lift_off,
                    t.dlc
                )
            } else {
                format!(
                    "A wheel leaves `{}` for {:.1} % of the run{longest} (dynamic load coefficient {:.2}): there the model's linear tyre pulls on the road and the model does not hold.",
                    m.road,
                    100.0 * t.lift_off,
                    t.dlc
                )
            });
        }
        let j1_better = v
            .indices
            .iter()
            .any(|i| i.metric == crate::model::Metric::J1 && i.in_sample > 0.0);
        if let (Some(b), Some(change)) = (&v.baseline_margins, v.wk_change) {
            said.push(format!(
                "ISO 2631-1 weighted RMS acceleration {} m/s², {} (baseline {} m/s², {}): {}.",
                sig3(m.wk_accel),
                m.comfort,
                sig3(b.wk_accel),
                b.comfort,
                if change > 0.0 {
                    format!("{} better", pct(change).trim_start_matches('+'))
                } else if j1_better {
                    format!(
                        "{} worse although J1 improves: J1 weighs every frequency alike, ISO 2631-1 weighs 4–12.5 Hz, where people feel vertical vibration most, so a lower J1 is not by itself a more comfortable ride",
                        pct(-change).trim_start_matches('+')
                    )
                } else {
                    format!("{} worse", pct(-change).trim_start_matches('+'))
                }
            ));
        }
    }
    for s in said {
        doc.paragraph(s);
    }
    if !v.comparisons.is_empty() {
        let parts: Vec<String> = v
            .comparisons
            .iter()
            .map(|c| match c.winner {
                Some((w, l)) => format!(
                    "{}'s fronts cover more of the trade-off than {}'s (Holm p = {})",
                    with_article(w.label()),
                    with_article(l.label()),
                    p_value(c.p_holm)
                ),
                None if c.below_margin => format!(
                    "{} and {} differ consistently but by less than the practical margin (Holm p = {}, medians {} apart)",
                    with_article(c.algorithm_a.label()),
                    with_article(c.algorithm_b.label()),
                    p_value(c.p_holm),
                    median_gap(c)
                ),
                None => format!(
                    "{} and {} cannot be told apart by their fronts (Holm p = {})",
                    with_article(c.algorithm_a.label()),
                    with_article(c.algorithm_b.label()),
                    p_value(c.p_holm)
                ),
            })
            .collect();
        doc.paragraph(format!(
            "Algorithms on `{}`, at equal evaluations: {}.",
            v.road,
            parts.join("; ")
        ));
    }
}

/// How many conditions a candidate was tuned to, in words: "24 conditions",
/// "1 condition", or none of this study (a named design).
fn conditions(n: u64) -> String {
    match n {
        0 => "no condition of this study (a named design)".into(),
        1 => "1 condition".into(),
        n => format!("{n} conditions"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::AlgorithmKind;
    use crate::analysis::verdict::{Delivery, VerdictIndex};
    use crate::model::Metric;

    fn verdict(outs: [(f64, f64, f64); 3], validated: bool) -> Verdict {
        let indices = [Metric::J1, Metric::J2, Metric::J3]
            .iter()
            .zip(outs)
            .map(|(m, o)| VerdictIndex {
                metric: *m,
                in_sample: 2.0,
                seeds_range: (1.0, 3.0),
                out: validated.then_some(o),
            })
            .collect();
        Verdict {
            variant: "v".into(),
            road: "r".into(),
            algorithm: AlgorithmKind::Nsga2,
            seed: 1,
            seeds: 5,
            selection: "balanced".into(),
            variables: vec![("front_stiffness".into(), 27_812.0)],
            indices,
            delivery: validated.then_some(Delivery {
                realisations: 30,
                all_improve: 20,
                feasible: 30,
            }),
            margins: None,
            baseline_margins: None,
            tyres: None,
            wk_change: None,
            comparisons: Vec::new(),
        }
    }

    #[test]
    fn the_conclusion_reads_each_index_by_where_its_interval_lies() {
        let all = verdict([(1.0, 0.2, 1.8), (0.5, 0.1, 0.9), (3.0, 2.0, 4.0)], true);
        assert!(
            conclusion(&all).contains("improves every index"),
            "{}",
            conclusion(&all)
        );
        let mixed = verdict(
            [(0.6, -0.1, 1.2), (0.8, 0.7, 0.9), (-2.0, -3.0, -1.0)],
            true,
        );
        assert_eq!(
            conclusion(&mixed),
            "On fresh roads it improves J2; J1 within noise; J3 worse than the baseline."
        );
        let unvalidated = verdict([(0.0, 0.0, 0.0); 3], false);
        assert!(conclusion(&unvalidated).contains("no validation"));
    }

    #[test]
    fn a_design_variable_is_written_in_words_with_its_unit() {
        assert_eq!(
            variable("front_stiffness", 27_812.0),
            "front springs 27 812 N/m"
        );
        assert_eq!(variable("rear_damping", 1_830.4), "rear dampers 1 830 Ns/m");
        assert_eq!(variable("stiffness_3", 30_000.0), "spring 3 30 000 N/m");
    }
}
