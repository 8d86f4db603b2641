//! The report's tables: Table 1 per road set, the selected designs, out of
//! sample, tuned pairs, the ablation and the algorithm comparison.

use std::fmt::Write as _;

use super::super::format::{grouped, mean_sd, mean_sd4, pct, pct_sd, points, sig, sig3};
use super::words::{describe, median_gap, native_grouping, p_value, verdict, who_label};
use crate::algorithms::AlgorithmKind;
use crate::analysis::{RoadTable, Stat, Study};
use crate::model::Metric;
use crate::spec::Experiment;

/// One road set's designs: their objectives with the improvements, then their
/// peaks against the limits, one row per design; with `paper:`, Table 1 side
/// by side with the paper's numbers first.
pub(super) fn table_one(
    study: &Study,
    t: &RoadTable,
    main: &crate::spec::Variant,
    out: &mut String,
) {
    if study.paper.is_some() && t.published.is_some() {
        paper_table(study, t, out);
    }
    let _ = writeln!(
        out,
        "## Designs — road `{}` (variant `{}`)\n",
        t.road, t.variant
    );
    if let Some(k) = t.peak_factor {
        let _ = writeln!(
            out,
            "A stationary road set: every value is an expected value from the frequency response, not a simulation, and the peaks the limits bound are {k} standard deviations.\n"
        );
    }
    // Each row: a label, the values per metric and the improvements, as text.
    struct Row {
        label: String,
        raw: Vec<f64>,
        values: Vec<String>,
        gains: Vec<String>,
        feasible: String,
    }
    let metric_of = |d: &crate::results::DesignRow, m: Metric| m.of(&d.metrics);
    let mut rows = Vec::new();
    let yes = |f: bool| if f { "yes" } else { "no" }.to_string();
    if let Some(b) = &t.baseline {
        rows.push(Row {
            label: "baseline".into(),
            raw: study
                .table_metrics
                .iter()
                .map(|m| metric_of(b, *m))
                .collect(),
            values: study
                .table_metrics
                .iter()
                .map(|m| sig3(metric_of(b, *m)))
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
                .map(|m| metric_of(d, *m))
                .collect(),
            values: study
                .table_metrics
                .iter()
                .map(|m| sig3(metric_of(d, *m)))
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
    let mut head = "| design".to_string();
    let mut rule = "|---".to_string();
    for m in objectives {
        let _ = write!(head, " | {} [{}] | {} gain", m.name(), m.unit(), m.name());
        rule.push_str("|---:|---:");
    }
    let _ = writeln!(out, "{head} |\n{rule}|");
    for r in &rows {
        let mut line = format!("| {}", r.label);
        for j in 0..k {
            let _ = write!(line, " | {} | {}", r.values[j], r.gains[j]);
        }
        let _ = writeln!(out, "{line} |");
    }
    let c = &main.constraints;
    let limit = |m: Metric| match m {
        Metric::MaxSuspensionTravel => c.max_suspension_travel,
        Metric::MaxRoll => c.max_roll,
        Metric::MaxPitch => c.max_pitch,
        _ => f64::NAN,
    };
    let _ = writeln!(
        out,
        "\nGain: (baseline − design)/baseline, positive is better; selected designs as mean ± sd over the seeds with a feasible design.\n"
    );
    let mut head = "| design".to_string();
    let mut rule = "|---".to_string();
    for m in peaks {
        let _ = write!(
            head,
            " | {} [{}] | % of {} {}",
            m.name(),
            m.unit(),
            limit(*m),
            m.unit()
        );
        rule.push_str("|---:|---:");
    }
    let _ = writeln!(out, "{head} | feasible |\n{rule}|---|");
    for r in &rows {
        let mut line = format!("| {}", r.label);
        for (j, m) in peaks.iter().enumerate() {
            let v = &r.values[k + j];
            // A selected design's share is its mean's.
            let share = 100.0 * r.raw[k + j] / limit(*m);
            let _ = write!(
                line,
                " | {v} | {}",
                if share.is_finite() {
                    format!("{share:.0} %")
                } else {
                    "–".into()
                }
            );
        }
        let _ = writeln!(out, "{line} | {} |", r.feasible);
    }
    let _ = writeln!(
        out,
        "\nFeasible: every peak within its limit (a peak at its limit is feasible); for selected designs, the seeds whose front had a feasible design.\n"
    );
}

/// Table 1 as the paper prints it, beside the same figures on one road set.
fn paper_table(study: &Study, t: &RoadTable, out: &mut String) {
    let Some(p) = &study.paper else {
        return;
    };
    let _ = writeln!(
        out,
        "## Table 1 against the paper — road `{}` (variant `{}`)\n",
        t.road, t.variant
    );
    let _ = writeln!(
        out,
        "| metric | paper: baseline | paper: optimised | paper: improvement | baseline | published design | improvement |\n|---|---:|---:|---:|---:|---:|---:|"
    );
    let get = |map: &std::collections::BTreeMap<String, f64>, f: fn(f64) -> String, m: Metric| {
        map.get(m.name())
            .map(|v| f(*v))
            .unwrap_or_else(|| "–".into())
    };
    for m in &study.objectives {
        let of = |d: &Option<crate::results::DesignRow>| {
            d.as_ref()
                .map(|d| sig3(m.of(&d.metrics)))
                .unwrap_or_else(|| "–".into())
        };
        let _ = writeln!(
            out,
            "| {} [{}] | {} | {} | {} | {} | {} | {} |",
            m.name(),
            m.unit(),
            get(&p.baseline, sig3, *m),
            get(&p.optimized, sig3, *m),
            get(&p.improvement, pct, *m),
            of(&t.baseline),
            of(&t.published),
            pct(t.published_improvement(*m))
        );
    }
    let all = study
        .objectives
        .iter()
        .all(|m| t.published_improvement(*m) > 0.0);
    let _ = writeln!(
        out,
        "\n{}\n",
        if all {
            "Every index improves, as in the paper."
        } else {
            "Not every index improves: the paper's claim does not reproduce on this road set."
        }
    );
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

pub(super) fn selected_designs(exp: &Experiment, study: &Study, out: &mut String) {
    let main = exp.main();
    let _ = writeln!(
        out,
        "## {}\n",
        if exp.paper.is_some() {
            "Selected designs against the paper's"
        } else {
            "Selected designs"
        }
    );
    let _ = write!(
        out,
        "Selection rule: `{}`. Mean ± sd over the seeds whose front has a feasible design",
        serde_json::to_string(&main.selection)
            .unwrap_or_default()
            .replace('"', "")
    );
    match &study.published {
        Some(p) => {
            let _ = writeln!(
                out,
                "; the paper's design is {}.\n",
                describe(&p.suspension)
            );
        }
        None => {
            let _ = writeln!(out, ".\n");
        }
    }
    for v in &exp.variants {
        let groups: Vec<_> = study
            .selected
            .iter()
            .filter(|s| s.group.variant == v.name)
            .collect();
        let Some(grouping) = v.grouping().filter(|_| !groups.is_empty()) else {
            continue;
        };
        let vars = grouping.variables();
        let _ = writeln!(
            out,
            "Variant `{}` (grouping `{}`):\n",
            v.name,
            grouping.name()
        );
        // Road sets in order, then algorithms in order, as the runs were written.
        let mut rows: Vec<(String, String, Vec<String>)> = Vec::new();
        for road in crate::analysis::summary::distinct(groups.iter().map(|s| s.group.road.as_str()))
        {
            for s in groups.iter().filter(|s| s.group.road == road) {
                rows.push((
                    format!("{} on {road}", s.group.algorithm.label()),
                    format!("{}/{}", s.feasible.k, s.feasible.n),
                    s.variables
                        .iter()
                        .map(|(_, st)| mean_sd(st.mean, st.sd))
                        .collect(),
                ));
            }
        }
        // The published design, in the grouping it is written in.
        if let Some(x) = study
            .published
            .as_ref()
            .filter(|p| native_grouping(&p.suspension) == grouping)
            .and_then(|p| grouping.variables_of(&p.suspension))
        {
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
            let _ = writeln!(out, "| selected by | feasible | {} |", heads.join(" | "));
            let _ = writeln!(out, "|---|---:|{}", "---:|".repeat(vars.len()));
            for (who, feasible, cells) in &rows {
                let _ = writeln!(out, "| {who} | {feasible} | {} |", cells.join(" | "));
            }
        } else {
            // Too many variables for a row: one row per variable instead.
            let _ = writeln!(
                out,
                "| variable | {} |",
                rows.iter()
                    .map(|r| format!("{} ({} feasible)", r.0, r.1))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
            let _ = writeln!(out, "|---|{}", "---:|".repeat(rows.len()));
            for (k, h) in heads.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "| {h} | {} |",
                    rows.iter()
                        .map(|r| r.2[k].clone())
                        .collect::<Vec<_>>()
                        .join(" | ")
                );
            }
        }
        out.push('\n');
    }
}

/// In-sample improvements beside the out-of-sample ones, with intervals.
pub(super) fn out_of_sample_table(study: &Study, out: &mut String) {
    let Some(first) = study.out_of_sample.first() else {
        return;
    };
    let _ = writeln!(out, "## Out of sample\n");
    let _ = writeln!(
        out,
        "The baseline, the named designs and every run's selected design simulated again on {} fresh realisations of each road set: realisation r draws every random segment's phases from a stream of its own for (its seed, r), so no two seeds share a realisation (r = 0 is the road the optimiser saw). As tuned: on the road set optimised on, mean over seeds: realisation 0, or for designs tuned to a stationary road set (`validation: {{on: [...]}}`) their expected improvement there. Out of sample: the mean over realisations 1 … {} of the mean over seeds, with a 95 % percentile-bootstrap interval over realisations. Every index better: the (seed, realisation) pairs out of sample on which every objective improves on the baseline of the same realisation. Rows: `generalisation.parquet`.\n",
        first.realisations, first.realisations
    );
    let mut head = "| road | tuned on | design".to_string();
    let mut rule = "|---|---|---".to_string();
    for h in &first.metrics {
        let _ = write!(
            head,
            " | {} gain [%]: as tuned → out of sample [95 %]",
            h.metric.name()
        );
        rule.push_str("|---:");
    }
    let _ = writeln!(out, "{head} | every index better |\n{rule}|---:|");
    for o in &study.out_of_sample {
        let mut line = format!(
            "| {} | {} | {}",
            o.road,
            if o.elsewhere() {
                o.tuned_on.as_str()
            } else {
                "itself"
            },
            who_label(&o.who)
        );
        for h in &o.metrics {
            let _ = write!(
                line,
                " | {:+.1} → {:+.1} [{:+.1}, {:+.1}]",
                h.in_sample, h.out, h.low, h.high
            );
        }
        let _ = writeln!(out, "{line} | {} of {} |", o.all_improve.0, o.all_improve.1);
    }
    out.push('\n');
    tuned_table(study, out);
}

/// Designs tuned to a stationary road set's expectation against designs tuned
/// to the sample, on the same fresh realisations.
pub(super) fn tuned_table(study: &Study, out: &mut String) {
    if study.tuned.is_empty() {
        return;
    }
    let _ = writeln!(out, "### Tuned to the expectation or to the sample\n");
    let _ = writeln!(
        out,
        "The same algorithm, budget and seeds, once optimised on a sampled road set and once on the expected values of a stationary road set (no sample to tune to), both validated on the same fresh realisations of a sampled road set (`validation.on`). Difference: the expectation-tuned designs' out-of-sample improvement minus the sample-tuned ones', paired by realisation, with a 95 % bootstrap interval over realisations; rank test: two-sided Mann–Whitney U of the two sets of per-seed means, with A12 = P(expectation-tuned seed > sample-tuned seed) beside the difference of the two medians over seeds (percentage points). Called better only where the interval excludes 0 (the road's noise) and Holm's adjusted p < 0.05 (the optimiser's: with {} seeds the smallest p possible is {}); otherwise \"cannot tell\". Each index is decided on its own.\n",
        study.tuned[0].seeds.0.min(study.tuned[0].seeds.1),
        p_value(study.tuned[0].smallest_p)
    );
    for t in &study.tuned {
        let _ = writeln!(
            out,
            "{} on fresh realisations of `{}`: tuned to the sample of `{}` against tuned to the expectation of `{}`.\n",
            t.algorithm.label(),
            t.road,
            t.sample,
            t.elsewhere
        );
        let _ = writeln!(out, "| objective | sample-tuned gain | expectation-tuned gain | difference [95 %] | p (seeds); Holm | A12 (median difference) | reading |");
        let _ = writeln!(out, "|---|---:|---:|---:|---:|---:|---|");
        for m in &t.metrics {
            let reading = match m.expectation_better() {
                Some(true) => "expectation better",
                Some(false) => "sample better",
                None => "cannot tell",
            };
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} [{}, {}] | {}; {} | {:.2} ({}) | {reading} |",
                m.metric.name(),
                pct(m.here),
                pct(m.elsewhere),
                pct(m.difference),
                pct(m.low),
                pct(m.high),
                p_value(m.p_value),
                p_value(m.p_holm),
                m.a12,
                points(m.median_difference)
            );
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "Holm's family: the {} objectives of one algorithm on one validated road set (each table above); the adjustment is not carried across algorithms or road sets, whose questions differ.\n",
        study.tuned[0].metrics.len()
    );
}

/// The ablation table and the wall times (car and benchmark reports).
pub fn ablation_table(exp: &Experiment, study: &Study, out: &mut String) {
    if study.compared_ablation.len() < 2 {
        // One run group compares nothing: only its run time.
        let _ = writeln!(out, "## Run time\n");
        wall_times(study, out);
        return;
    }
    let _ = writeln!(out, "## Ablation\n");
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
    let _ = writeln!(
        out,
        "Final hypervolume of each run ({space}), over seeds.\n"
    );
    let _ = writeln!(out, "| variant (grouping) | algorithm | road | seeds | hypervolume mean ± sd | best | evaluations per run | front size (mean) |");
    let _ = writeln!(out, "|---|---|---|---:|---:|---:|---:|---:|");
    for r in &study.compared_ablation {
        let g = &r.group;
        let s = Stat::of(&r.finals);
        let best = r.finals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let _ = writeln!(
            out,
            "| {} ({}) | {} | {} | {} | {} | {} | {} | {:.1} |",
            g.variant,
            g.grouping
                .map(|g| g.name())
                .unwrap_or_else(|| "none".into()),
            g.algorithm.label(),
            g.road,
            r.finals.len(),
            mean_sd4(s.mean, s.sd),
            sig(best),
            evaluations_cell(r),
            r.front_size
        );
    }
    out.push('\n');
    wall_times(study, out);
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
fn wall_times(study: &Study, out: &mut String) {
    let stopping = study.ablation.iter().any(|r| r.termination.is_some());
    let _ = writeln!(out, "Wall time per run (runs share the machine's cores, so these are wall, not CPU, seconds){}:\n", if stopping { ", and where each run stopped: the generation its `termination:` rule ended it at (the budget's last without one) and the share of its budget it used" } else { "" });
    if stopping {
        let _ = writeln!(
            out,
            "| variant | algorithm | road | mean wall time per run | termination | stopped at generation: median (range) | budget used: mean (largest) |\n|---|---|---|---:|---|---:|---:|"
        );
    } else {
        let _ = writeln!(
            out,
            "| variant | algorithm | road | mean wall time per run |\n|---|---|---|---:|"
        );
    }
    for r in &study.ablation {
        let g = &r.group;
        let _ = write!(
            out,
            "| {} | {} | {} | {:.2} s, this run |",
            g.variant,
            g.algorithm.label(),
            g.road,
            r.wall_time.mean
        );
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
            let _ = write!(out, " {rule} | {stopped} | {used} |");
        }
        out.push('\n');
    }
    out.push('\n');
}

/// The algorithm comparison in brief: per metric, the pairs the rank test
/// decides and how many it cannot; the full table is [`comparison_appendix`].
pub(super) fn comparison_table(study: &Study, out: &mut String) {
    let Some((n, smallest)) = study.fewest_seeds else {
        return;
    };
    let _ = writeln!(out, "## Algorithm comparison\n");
    let _ = writeln!(
        out,
        "Per metric, the pairs of algorithms a two-sided Mann–Whitney test over their seeds decides after Holm's adjustment (p < 0.05), with the road sets where it does; every pair with its effect size A12 and the medians' difference is in the appendix. With {n} seeds per algorithm the smallest p-value the exact test can give is {}.\n",
        p_value(smallest)
    );
    let _ = writeln!(out, "| metric | decided | cannot tell |\n|---|---|---:|");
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
        let _ = writeln!(
            out,
            "| {metric} | {} | {} of {} |",
            if decided.is_empty() {
                "–".to_string()
            } else {
                format!("better: {}", decided.join("; "))
            },
            rows.len() - n_decided,
            rows.len()
        );
    }
    out.push('\n');
}

/// Every pair's rank test, the appendix the comparison summary points to.
pub(super) fn comparison_appendix(study: &Study, out: &mut String) {
    if study.compared.is_empty() {
        return;
    }
    let _ = writeln!(out, "## Appendix: every algorithm comparison\n");
    let _ = writeln!(
        out,
        "Each pair of algorithms that ran with the same seeds, per variant and road set: the final hypervolume of every run (and, with a reference front, its fraction of the reference's and its IGD+ to it), each objective's improvement by the run's selected design (seeds without a feasible design have none), and, with validation, that design's mean improvement over the fresh realisations (`_out_of_sample`). Two-sided Mann–Whitney U test (exact without ties, both samples under 50), Holm's adjustment over the pairs of one variant, road set and metric, and the Vargha–Delaney A12: the chance that a run of A has the larger value (½: no tendency; larger is better for every metric but `igd_plus`, the distance to the reference front, where smaller is), beside the size of the difference: A's median minus B's, in percentage points for improvements, else in the metric's units with its share of B's median. An algorithm is called better only where the adjusted p-value is below 0.05.\n"
    );
    let _ = writeln!(out, "| variant/road | metric | A vs B (seeds) | medians A; B | A − B | p; Holm | A12 | reading |");
    let _ = writeln!(out, "|---|---|---|---:|---:|---:|---:|---|");
    for c in &study.compared {
        let _ = writeln!(
            out,
            "| {}/{} | {} | {} vs {} ({}/{}) | {}; {} | {} | {}; {} | {:.2} ({}) | {} |",
            c.variant,
            c.road,
            c.metric,
            c.algorithm_a.label(),
            c.algorithm_b.label(),
            c.n_a,
            c.n_b,
            sig(c.median_a),
            sig(c.median_b),
            median_gap(c),
            p_value(c.p_value),
            p_value(c.p_holm),
            c.a12,
            c.effect,
            verdict(c)
        );
    }
    out.push('\n');
}
