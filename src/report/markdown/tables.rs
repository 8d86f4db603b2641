//! The report's tables: Table 1 per road set, the selected designs, out of
//! sample, tuned pairs, the ablation and the algorithm comparison.

use super::super::doc::{Doc, Table};
use super::super::format::{grouped, mean_sd, mean_sd4, pct, pct_sd, points, sig, sig3};
use super::words::{describe, median_gap, p_value, verdict, who_label};
use crate::algorithms::AlgorithmKind;
use crate::analysis::{RoadTable, Stat, Study};
use crate::model::Metric;
use crate::spec::Experiment;

/// One road set's designs: their objectives with the improvements, then their
/// peaks against the limits, one row per design; with `paper:`, Table 1 side
/// by side with the paper's numbers first.
pub(super) fn table_one(study: &Study, t: &RoadTable, main: &crate::spec::Variant, doc: &mut Doc) {
    if study.paper.is_some() && t.published.is_some() {
        paper_table(study, t, doc);
    }
    doc.heading(
        2,
        format!("Designs — road `{}` (variant `{}`)", t.road, t.variant),
    );
    if let Some(k) = t.peak_factor {
        doc.paragraph(format!(
            "A stationary road set: every value is an expected value from the frequency response, not a simulation, and the peaks the limits bound are {k} standard deviations."
        ));
    }
    // Each row: a label, the values per metric and the improvements, as text.
    struct Row {
        label: String,
        raw: Vec<f64>,
        values: Vec<String>,
        gains: Vec<String>,
        feasible: String,
    }
    let metric_of = |d: &&crate::model::Metrics, m: Metric| m.of(d);
    let mut rows = Vec::new();
    let yes = |f: bool| if f { "yes" } else { "no" }.to_string();
    if let Some(b) = &t.baseline {
        rows.push(Row {
            label: "baseline".into(),
            raw: study
                .table_metrics
                .iter()
                .map(|m| metric_of(&&b.metrics, *m))
                .collect(),
            values: study
                .table_metrics
                .iter()
                .map(|m| sig3(metric_of(&&b.metrics, *m)))
                .collect(),
            gains: study
                .table_metrics
                .iter()
                .map(|_| "–".to_string())
                .collect(),
            feasible: yes(b.feasible),
        });
    }
    for d in t.published.iter().chain(&t.named) {
        let name = d.design.named().unwrap_or_default();
        let label = if t.published.as_ref() == Some(d) {
            format!("{name} (published)")
        } else {
            name.to_string()
        };
        rows.push(Row {
            label,
            raw: study
                .table_metrics
                .iter()
                .map(|m| metric_of(&&d.metrics, *m))
                .collect(),
            values: study
                .table_metrics
                .iter()
                .map(|m| sig3(metric_of(&&d.metrics, *m)))
                .collect(),
            gains: study
                .table_metrics
                .iter()
                .map(|m| pct(t.named_improvement(name, *m)))
                .collect(),
            feasible: yes(d.feasible),
        });
    }
    for s in &t.selected {
        rows.push(Row {
            label: format!(
                "{} selected ({})",
                s.group.algorithm.label(),
                s.metric(study.objectives[0]).1.seeds()
            ),
            raw: study
                .table_metrics
                .iter()
                .map(|m| s.metric(*m).0.mean)
                .collect(),
            values: study
                .table_metrics
                .iter()
                .map(|m| {
                    let v = s.metric(*m).0;
                    mean_sd(v.mean, v.sd)
                })
                .collect(),
            gains: study
                .table_metrics
                .iter()
                .map(|m| {
                    let i = s.metric(*m).1;
                    pct_sd(i.mean, i.sd)
                })
                .collect(),
            feasible: format!("{} of {}", s.feasible.k, s.feasible.n),
        });
    }
    let k = study.objectives.len();
    let (objectives, peaks) = study.table_metrics.split_at(k);
    let mut table = Table::new().text("design");
    for m in objectives {
        table = table
            .number(format!("{} [{}]", m.name(), m.unit()))
            .number(format!("{} gain", m.name()));
    }
    for r in &rows {
        let mut row = vec![r.label.clone()];
        for j in 0..k {
            row.push(r.values[j].clone());
            row.push(r.gains[j].clone());
        }
        table.row(row);
    }
    doc.table(table);
    let c = &main.constraints;
    let limit = |m: Metric| match m {
        Metric::MaxSuspensionTravel => c.max_suspension_travel,
        Metric::MaxRoll => c.max_roll,
        Metric::MaxPitch => c.max_pitch,
        _ => f64::NAN,
    };
    doc.paragraph(
        "Gain: (baseline − design)/baseline, positive is better; selected designs as mean ± sd over the seeds with a feasible design.",
    );
    let mut table = Table::new().text("design");
    for m in peaks {
        table = table
            .number(format!("{} [{}]", m.name(), m.unit()))
            .number(format!("% of {} {}", limit(*m), m.unit()));
    }
    let mut table = table.text("feasible");
    for r in &rows {
        let mut row = vec![r.label.clone()];
        for (j, m) in peaks.iter().enumerate() {
            row.push(r.values[k + j].clone());
            // A selected design's share is its mean's.
            let share = 100.0 * r.raw[k + j] / limit(*m);
            row.push(if share.is_finite() {
                format!("{share:.0} %")
            } else {
                "–".into()
            });
        }
        row.push(r.feasible.clone());
        table.row(row);
    }
    doc.table(table);
    doc.paragraph(
        "Feasible: every peak within its limit (a peak at its limit is feasible); for selected designs, the seeds whose front had a feasible design.",
    );
}

/// Table 1 as the paper prints it, beside the same figures on one road set.
fn paper_table(study: &Study, t: &RoadTable, doc: &mut Doc) {
    let Some(p) = &study.paper else {
        return;
    };
    doc.heading(
        2,
        format!(
            "Table 1 against the paper — road `{}` (variant `{}`)",
            t.road, t.variant
        ),
    );
    let mut table = Table::new()
        .text("metric")
        .number("paper: baseline")
        .number("paper: optimised")
        .number("paper: improvement")
        .number("baseline")
        .number("published design")
        .number("improvement");
    let get = |map: &std::collections::BTreeMap<String, f64>, f: fn(f64) -> String, m: Metric| {
        map.get(m.name())
            .map(|v| f(*v))
            .unwrap_or_else(|| "–".into())
    };
    for m in &study.objectives {
        let of = |d: Option<&crate::model::Metrics>| {
            d.map(|d| sig3(m.of(d))).unwrap_or_else(|| "–".into())
        };
        table.row(vec![
            format!("{} [{}]", m.name(), m.unit()),
            get(&p.baseline, sig3, *m),
            get(&p.optimized, sig3, *m),
            get(&p.improvement, pct, *m),
            of(t.baseline.as_ref().map(|d| &d.metrics)),
            of(t.published.as_ref().map(|d| &d.metrics)),
            pct(t.published_improvement(*m)),
        ]);
    }
    doc.table(table);
    let all = study
        .objectives
        .iter()
        .all(|m| t.published_improvement(*m) > 0.0);
    doc.paragraph(if all {
        "Every index improves, as in the paper."
    } else {
        "Not every index improves: the paper's claim does not reproduce on this road set."
    });
}

/// The unit of a design variable by its name: springs and bars in N/m,
/// dampers in Ns/m.
pub(super) fn variable_unit(name: &str) -> &'static str {
    if name.contains("stiffness") || name.contains("anti_roll_bar") {
        "N/m"
    } else if name.contains("damping") {
        "Ns/m"
    } else {
        "–"
    }
}

pub(super) fn selected_designs(exp: &Experiment, study: &Study, doc: &mut Doc) {
    let main = exp.main();
    doc.heading(
        2,
        if exp.paper.is_some() {
            "Selected designs against the paper's"
        } else {
            "Selected designs"
        },
    );
    doc.paragraph(format!(
        "Selection rule: `{}`. Mean ± sd over the seeds whose front has a feasible design{}.",
        serde_json::to_string(&main.selection)
            .unwrap_or_default()
            .replace('"', ""),
        match &study.published {
            Some(p) => format!("; the paper's design is {}", describe(&p.suspension)),
            None => String::new(),
        }
    ));
    for t in &study.variables {
        let vars = &t.variables;
        doc.paragraph(format!(
            "Variant `{}` (grouping `{}`):",
            t.variant, t.grouping
        ));
        let mut rows: Vec<(String, String, Vec<String>)> = t
            .rows
            .iter()
            .map(|r| {
                (
                    format!("{} on {}", r.algorithm.label(), r.road),
                    format!("{}/{}", r.feasible.k, r.feasible.n),
                    r.values.iter().map(|st| mean_sd(st.mean, st.sd)).collect(),
                )
            })
            .collect();
        // The published design, in the grouping it is written in.
        if let Some(x) = &t.published {
            rows.push((
                "*paper*".into(),
                "–".into(),
                x.iter().map(|v| grouped(*v)).collect(),
            ));
        }
        let heads: Vec<String> = vars
            .iter()
            .map(|n| format!("{n} [{}]", variable_unit(n)))
            .collect();
        if vars.len() + 2 <= 8 {
            let mut table = Table::new().text("selected by").number("feasible");
            for h in &heads {
                table = table.number(h.clone());
            }
            for (who, feasible, cells) in rows {
                let mut row = vec![who, feasible];
                row.extend(cells);
                table.row(row);
            }
            doc.table(table);
        } else {
            // Too many variables for a row: one row per variable instead.
            let mut table = Table::new().text("variable");
            for r in &rows {
                table = table.number(format!("{} ({} feasible)", r.0, r.1));
            }
            for (k, h) in heads.iter().enumerate() {
                let mut row = vec![h.clone()];
                row.extend(rows.iter().map(|r| r.2[k].clone()));
                table.row(row);
            }
            doc.table(table);
        }
    }
}

/// In-sample improvements beside the out-of-sample ones, with intervals.
pub(super) fn out_of_sample_table(study: &Study, doc: &mut Doc) {
    let Some(first) = study.out_of_sample.first() else {
        return;
    };
    doc.heading(2, "Out of sample");
    doc.paragraph(format!(
        "The baseline, the named designs and every run's selected design simulated again on {} fresh realisations of each road set: realisation r draws every random segment's phases from a stream of its own for (its seed, r), so no two seeds share a realisation (r = 0 is the road the optimiser saw). As tuned: on the road set optimised on, mean over seeds: realisation 0, or for designs tuned to a stationary road set (`validation: {{on: [...]}}`) their expected improvement there. Out of sample: the mean over realisations 1 … {} of the mean over seeds, with a 95 % percentile-bootstrap interval over realisations. Every index better: the (seed, realisation) pairs out of sample on which every objective improves on the baseline of the same realisation. Rows: `generalisation.parquet`.",
        first.realisations, first.realisations
    ));
    let mut table = Table::new().text("road").text("tuned on").text("design");
    for h in &first.metrics {
        table = table.number(format!(
            "{} gain [%]: as tuned → out of sample [95 %]",
            h.metric.name()
        ));
    }
    let mut table = table.number("every index better");
    for o in &study.out_of_sample {
        let mut row = vec![
            o.road.clone(),
            if o.elsewhere() {
                o.tuned_on.clone()
            } else {
                "itself".into()
            },
            who_label(&o.who),
        ];
        for h in &o.metrics {
            row.push(format!(
                "{:+.1} → {:+.1} [{:+.1}, {:+.1}]",
                h.in_sample, h.out, h.low, h.high
            ));
        }
        row.push(format!("{} of {}", o.all_improve.0, o.all_improve.1));
        table.row(row);
    }
    doc.table(table);
    tuned_table(study, doc);
}

/// Designs tuned to a stationary road set's expectation against designs tuned
/// to the sample, on the same fresh realisations.
pub(super) fn tuned_table(study: &Study, doc: &mut Doc) {
    if study.tuned.is_empty() {
        return;
    }
    doc.heading(3, "Tuned to the expectation or to the sample");
    doc.paragraph(format!(
        "The same algorithm, budget and seeds, once optimised on a sampled road set and once on the expected values of a stationary road set (no sample to tune to), both validated on the same fresh realisations of a sampled road set (`validation.on`). Difference: the expectation-tuned designs' out-of-sample improvement minus the sample-tuned ones', paired by realisation, with a 95 % bootstrap interval over realisations; rank test: two-sided Mann–Whitney U of the two sets of per-seed means, with A12 = P(expectation-tuned seed > sample-tuned seed) beside the difference of the two medians over seeds (percentage points). Called better only where the interval excludes 0 (the road's noise) and Holm's adjusted p < 0.05 (the optimiser's: with {} seeds the smallest p possible is {}); otherwise \"cannot tell\". Each index is decided on its own.",
        study.tuned[0].seeds.0.min(study.tuned[0].seeds.1),
        p_value(study.tuned[0].smallest_p)
    ));
    for t in &study.tuned {
        doc.paragraph(format!(
            "{} on fresh realisations of `{}`: tuned to the sample of `{}` against tuned to the expectation of `{}`.",
            t.algorithm.label(),
            t.road,
            t.sample,
            t.elsewhere
        ));
        let mut table = Table::new()
            .text("objective")
            .number("sample-tuned gain")
            .number("expectation-tuned gain")
            .number("difference [95 %]")
            .number("p (seeds); Holm")
            .number("A12 (median difference)")
            .text("reading");
        for m in &t.metrics {
            let reading = match m.expectation_better() {
                Some(true) => "expectation better",
                Some(false) => "sample better",
                None => "cannot tell",
            };
            table.row(vec![
                m.metric.name().to_string(),
                pct(m.here),
                pct(m.elsewhere),
                format!("{} [{}, {}]", pct(m.difference), pct(m.low), pct(m.high)),
                format!("{}; {}", p_value(m.p_value), p_value(m.p_holm)),
                format!("{:.2} ({})", m.a12, points(m.median_difference)),
                reading.to_string(),
            ]);
        }
        doc.table(table);
    }
    doc.paragraph(format!(
        "Holm's family: the {} objectives of one algorithm on one validated road set (each table above); the adjustment is not carried across algorithms or road sets, whose questions differ.",
        study.tuned[0].metrics.len()
    ));
}

/// The ablation table and the wall times (car and benchmark reports).
pub fn ablation_table(exp: &Experiment, study: &Study, doc: &mut Doc) {
    if study.compared_ablation.len() < 2 {
        // One run group compares nothing: only its run time.
        doc.heading(2, "Run time");
        wall_times(study, doc);
        return;
    }
    doc.heading(2, "Ablation");
    let space = if exp.is_car() {
        format!(
            "baseline-normalised objectives, reference point {} per objective",
            exp.main()
                .car()
                .and_then(|c| c.reference_point.as_ref())
                .map(|r| format!("{r:?}"))
                .unwrap_or_else(|| "1.5".into())
        )
    } else {
        "the problem's objectives; reference point 1.1 per objective, times its `objective_scale` factor".to_string()
    };
    doc.paragraph(format!(
        "Final hypervolume of each run ({space}), over seeds."
    ));
    let mut table = Table::new()
        .text("variant (grouping)")
        .text("algorithm")
        .text("road")
        .number("seeds")
        .number("hypervolume mean ± sd")
        .number("best")
        .number("evaluations per run")
        .number("front size (mean)");
    for r in &study.compared_ablation {
        let g = &r.group;
        let s = Stat::of(&r.finals);
        let best = r.finals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        table.row(vec![
            format!(
                "{} ({})",
                g.variant,
                g.grouping
                    .map(|g| g.name())
                    .unwrap_or_else(|| "none".into())
            ),
            g.algorithm.label().to_string(),
            g.road.clone(),
            r.finals.len().to_string(),
            mean_sd4(s.mean, s.sd),
            sig(best),
            evaluations_cell(r),
            format!("{:.1}", r.front_size),
        ]);
    }
    doc.table(table);
    wall_times(study, doc);
}

/// A group's evaluations per run: the one number where every run made the
/// same, else the mean and the range (runs a `termination:` rule stopped).
fn evaluations_cell(r: &crate::analysis::tables::AblationRow) -> String {
    let (lo, hi) = (
        r.used.iter().copied().min().unwrap_or(r.evaluations),
        r.used.iter().copied().max().unwrap_or(r.evaluations),
    );
    if lo == hi {
        return r.evaluations.to_string();
    }
    let mean = r.used.iter().sum::<u64>() as f64 / r.used.len() as f64;
    format!("{mean:.0} ({lo}–{hi})")
}

/// Each run group's mean wall time per run and, where a `termination:`
/// rule may have stopped runs early, where they stopped and what share of
/// the budget they used.
fn wall_times(study: &Study, doc: &mut Doc) {
    let stopping = study.ablation.iter().any(|r| r.termination.is_some());
    doc.paragraph(format!("Wall time per run (runs share the machine's cores, so these are wall, not CPU, seconds){}:", if stopping { ", and where each run stopped: the generation its `termination:` rule ended it at (the budget's last without one) and the share of its budget it used" } else { "" }));
    let mut table = Table::new()
        .text("variant")
        .text("algorithm")
        .text("road")
        .number("mean wall time per run");
    if stopping {
        table = table
            .text("termination")
            .number("stopped at generation: median (range)")
            .number("budget used: mean (largest)");
    }
    for r in &study.ablation {
        let g = &r.group;
        let mut row = vec![
            g.variant.clone(),
            g.algorithm.label().to_string(),
            g.road.clone(),
            format!("{:.2} s, this run", r.wall_time.mean),
        ];
        if stopping {
            let rule = match r.termination {
                Some(t) => format!("hv_tol {:e}, window {}", t.hv_tol, t.window),
                None => "none (the budget)".into(),
            };
            let mut at = r.stopped_at.clone();
            at.sort_unstable();
            let stopped = match (at.first(), at.last()) {
                (Some(lo), Some(hi)) => format!("{} ({lo}–{hi})", at[at.len() / 2]),
                _ => "–".into(),
            };
            let shares = r.shares();
            let used = if shares.is_empty() {
                "–".into()
            } else {
                let mean = shares.iter().sum::<f64>() / shares.len() as f64;
                let most = shares.iter().copied().fold(0.0, f64::max);
                format!("{:.0} % ({:.0} %)", 100.0 * mean, 100.0 * most)
            };
            row.extend([rule, stopped, used]);
        }
        table.row(row);
    }
    doc.table(table);
}

/// The algorithm comparison in brief: per metric, the pairs the rank test
/// decides and how many it cannot; the full table is [`comparison_appendix`].
pub(super) fn comparison_table(study: &Study, doc: &mut Doc) {
    let Some((n, smallest)) = study.fewest_seeds else {
        return;
    };
    doc.heading(2, "Algorithm comparison");
    doc.paragraph(format!(
        "Per metric, the pairs of algorithms a two-sided Mann–Whitney test over their seeds decides after Holm's adjustment (p < 0.05) and whose medians differ by at least a practical margin ({} points for an improvement, {:.0} % of the larger median for a hypervolume or its fraction, {:.0} % for IGD+), with the road sets where it does; every pair with its effect size A12 and the medians' difference is in the appendix. Holm's family: the pairs of one variant, road set and metric. With {n} seeds per algorithm the smallest p-value the exact test can give is {}.",
        crate::analysis::compared::IMPROVEMENT_MARGIN,
        100.0 * crate::analysis::compared::HYPERVOLUME_MARGIN,
        100.0 * crate::analysis::compared::IGD_MARGIN,
        p_value(smallest)
    ));
    let mut table = Table::new()
        .text("metric")
        .text("decided")
        .number("not called better");
    for metric in
        crate::analysis::summary::distinct(study.compared.iter().map(|c| c.metric.as_str()))
    {
        let rows: Vec<_> = study
            .compared
            .iter()
            .filter(|c| c.metric == metric)
            .collect();
        // Each decided pair once, with the road sets where it was decided.
        let mut decided: Vec<((AlgorithmKind, AlgorithmKind), Vec<String>)> = Vec::new();
        for c in &rows {
            if let Some(w) = c.winner {
                let place = c.road.clone();
                match decided.iter_mut().find(|d| d.0 == w) {
                    Some(d) => d.1.push(place),
                    None => decided.push((w, vec![place])),
                }
            }
        }
        let decided: Vec<String> = decided
            .iter()
            .map(|((w, l), roads)| {
                format!("{} over {} ({})", w.label(), l.label(), roads.join(", "))
            })
            .collect();
        let n_decided: usize = rows.iter().filter(|c| c.winner.is_some()).count();
        let small = rows.iter().filter(|c| c.below_margin).count();
        table.row(vec![
            metric.to_string(),
            if decided.is_empty() {
                "–".to_string()
            } else {
                format!("better: {}", decided.join("; "))
            },
            if small == 0 {
                format!("{} of {}", rows.len() - n_decided, rows.len())
            } else {
                format!(
                    "{} of {} ({small} decided below the margin)",
                    rows.len() - n_decided,
                    rows.len()
                )
            },
        ]);
    }
    doc.table(table);
}

/// Every pair's rank test, the appendix the comparison summary points to.
pub(super) fn comparison_appendix(study: &Study, doc: &mut Doc) {
    if study.compared.is_empty() {
        return;
    }
    doc.heading(2, "Appendix: every algorithm comparison");
    doc.paragraph(
        "Each pair of algorithms that ran with the same seeds, per variant and road set: the final hypervolume of every run (and, with a reference front, its fraction of the reference's and its IGD+ to it), each objective's improvement by the run's selected design (seeds without a feasible design have none), and, with validation, that design's mean improvement over the fresh realisations (`_out_of_sample`). Two-sided Mann–Whitney U test (exact without ties, both samples under 50), Holm's adjustment over the pairs of one variant, road set and metric, and the Vargha–Delaney A12: the chance that a run of A has the larger value (½: no tendency; larger is better for every metric but `igd_plus`, the distance to the reference front, where smaller is), beside the size of the difference: A's median minus B's, in percentage points for improvements, else in the metric's units with its share of B's median. An algorithm is called better only where the adjusted p-value is below 0.05 and the medians differ by at least the practical margin (above); a decided difference below it is said so, not called better.",
    );
    let mut table = Table::new()
        .text("variant/road")
        .text("metric")
        .text("A vs B (seeds)")
        .number("medians A; B")
        .number("A − B")
        .number("p; Holm")
        .number("A12")
        .text("reading");
    for c in &study.compared {
        table.row(vec![
            format!("{}/{}", c.variant, c.road),
            c.metric.clone(),
            format!(
                "{} vs {} ({}/{})",
                c.algorithm_a.label(),
                c.algorithm_b.label(),
                c.n_a,
                c.n_b
            ),
            format!("{}; {}", sig(c.median_a), sig(c.median_b)),
            median_gap(c),
            format!("{}; {}", p_value(c.p_value), p_value(c.p_holm)),
            format!("{:.2} ({})", c.a12, c.effect),
            verdict(c),
        ]);
    }
    doc.table(table);
}
