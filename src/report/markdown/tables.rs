//! The report's tables: Table 1 per road set, the selected designs, out of
//! sample, tuned pairs, the ablation and the algorithm comparison.

use std::fmt::Write as _;

use super::super::format::{pct, points, sig};
use super::words::{describe, median_gap, native_grouping, p_value, verdict, who_label};
use crate::analysis::{RoadTable, Stat, Study};
use crate::results::Results;
use crate::spec::Experiment;

pub(super) fn table_one(
    study: &Study,
    t: &RoadTable,
    main: &crate::spec::Variant,
    out: &mut String,
) {
    let paper = study.paper.as_ref();
    let published = t.published.is_some();
    let _ = writeln!(
        out,
        "## {} — road `{}` (variant `{}`)\n",
        if paper.is_some() {
            "Table 1"
        } else {
            "Designs"
        },
        t.road,
        t.variant
    );
    if let Some(k) = t.peak_factor {
        let _ = writeln!(
            out,
            "A stationary road set: every value is an expected value from the frequency response, not a simulation, and the peaks the limits bound are {k} standard deviations.\n"
        );
    }
    let mut head = "| metric | baseline".to_string();
    let mut rule = "|---|---:".to_string();
    if published {
        head.push_str(" | paper's design | improvement");
        rule.push_str("|---:|---:");
    }
    for d in &t.named {
        let _ = write!(head, " | {} | improvement", d.design);
        rule.push_str("|---:|---:");
    }
    for s in &t.selected {
        let _ = write!(
            head,
            " | {} selected (mean ± sd, {}) | improvement",
            s.group.algorithm.label(),
            s.metric(study.objectives[0]).1.seeds()
        );
        rule.push_str("|---:|---:");
    }
    if paper.is_some() {
        head.push_str(" | paper: baseline | paper: optimised | paper: improvement");
        rule.push_str("|---:|---:|---:");
    }
    let _ = writeln!(out, "{head} |\n{rule}|");
    for m in &study.table_metrics {
        let name = m.name();
        let bv = t
            .baseline
            .as_ref()
            .map(|d| m.of(&d.metrics))
            .unwrap_or(f64::NAN);
        let mut line = format!("| {name} [{}] | {}", m.unit(), sig(bv));
        if let Some(p) = &t.published {
            let _ = write!(
                line,
                " | {} | {}",
                sig(m.of(&p.metrics)),
                pct(t.published_improvement(*m))
            );
        }
        for d in &t.named {
            let name = d.design.named().unwrap_or_default();
            let _ = write!(
                line,
                " | {} | {}",
                sig(m.of(&d.metrics)),
                pct(t.named_improvement(name, *m))
            );
        }
        for s in &t.selected {
            let (v, i): (Stat, Stat) = s.metric(*m);
            let _ = write!(
                line,
                " | {} ± {} | {} ± {:.1}",
                sig(v.mean),
                sig(v.sd),
                pct(i.mean),
                i.sd
            );
        }
        if let Some(p) = paper {
            let get = |map: &std::collections::BTreeMap<String, f64>, f: fn(f64) -> String| {
                map.get(name).map(|v| f(*v)).unwrap_or_else(|| "–".into())
            };
            let _ = write!(
                line,
                " | {} | {} | {}",
                get(&p.baseline, sig),
                get(&p.optimized, sig),
                get(&p.improvement, pct)
            );
        }
        let _ = writeln!(out, "{line} |");
    }
    let yes = |d: &Option<crate::results::DesignRow>| {
        if d.as_ref().is_some_and(|d| d.feasible) {
            "yes"
        } else {
            "no"
        }
    };
    let c = &main.spec.constraints;
    let _ = write!(
        out,
        "\nFeasible within the limits ({} m travel, {} rad roll, {} rad pitch; a peak at its limit is feasible): baseline {}",
        c.max_suspension_travel,
        c.max_roll,
        c.max_pitch,
        yes(&t.baseline)
    );
    if published {
        let _ = write!(out, ", paper's design {}", yes(&t.published));
    }
    for d in &t.named {
        let _ = write!(out, ", {} {}", d.design, yes(&Some(d.clone())));
    }
    let _ = writeln!(out, ".\n");
}

pub(super) fn selected_designs(exp: &Experiment, study: &Study, out: &mut String) {
    let main = exp.main();
    let _ = writeln!(
        out,
        "## {}\n",
        if exp.spec.paper.is_some() {
            "Selected designs against the paper's"
        } else {
            "Selected designs"
        }
    );
    let _ = write!(
        out,
        "Selection rule: `{}`. Mean ± sd over the seeds whose front has a feasible design",
        serde_json::to_string(&main.spec.selection)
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
        if groups.is_empty() {
            continue;
        }
        let vars = v.spec.grouping.variables();
        let _ = writeln!(
            out,
            "Variant `{}` (grouping `{}`):\n",
            v.name,
            v.spec.grouping.name()
        );
        let _ = writeln!(
            out,
            "| algorithm | road | feasible | {} |",
            vars.join(" | ")
        );
        let _ = writeln!(out, "|---|---|---:|{}", "---:|".repeat(vars.len()));
        // Road sets in order, then algorithms in order, as the runs were written.
        for road in crate::stats::distinct(groups.iter().map(|s| s.group.road.as_str())) {
            for s in groups.iter().filter(|s| s.group.road == road) {
                let cells: Vec<String> = s
                    .variables
                    .iter()
                    .map(|(_, st)| format!("{} ± {}", sig(st.mean), sig(st.sd)))
                    .collect();
                let _ = writeln!(
                    out,
                    "| {} | {road} | {}/{} | {} |",
                    s.group.algorithm.label(),
                    s.feasible.k,
                    s.feasible.n,
                    cells.join(" | ")
                );
            }
        }
        // The published design, in the grouping it is written in.
        if let Some(x) = study
            .published
            .as_ref()
            .filter(|p| native_grouping(&p.suspension) == v.spec.grouping)
            .and_then(|p| v.spec.grouping.variables_of(&p.suspension))
        {
            let _ = writeln!(
                out,
                "| *paper* | – | – | {} |",
                x.iter().map(|v| sig(*v)).collect::<Vec<_>>().join(" | ")
            );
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
            " | {} as tuned | {} out of sample [95 %]",
            h.metric.name(),
            h.metric.name()
        );
        rule.push_str("|---:|---:");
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
                " | {} | {} [{}, {}]",
                pct(h.in_sample),
                pct(h.out),
                pct(h.low),
                pct(h.high)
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
        p_value(crate::stats::smallest_p(study.tuned[0].seeds.0, study.tuned[0].seeds.1))
    );
    let _ = writeln!(out, "| validated on | tuned to the sample of | tuned to the expectation of | algorithm | objective | tuned to the sample | tuned to the expectation | difference [95 %] | p (seeds) | p (Holm) | A12 (median difference) | reading |");
    let _ = writeln!(
        out,
        "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---|"
    );
    for t in &study.tuned {
        for m in &t.metrics {
            let reading = match m.expectation_better() {
                Some(true) => "expectation better",
                Some(false) => "sample better",
                None => "cannot tell",
            };
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} | {} | {} [{}, {}] | {} | {} | {:.2} ({}) | {reading} |",
                t.road,
                t.sample,
                t.elsewhere,
                t.algorithm.label(),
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
    }
    let _ = writeln!(
        out,
        "\nHolm's family: the {} objectives of one algorithm on one validated road set (each row group of {} above); the adjustment is not carried across algorithms or road sets, whose questions differ.\n",
        study.tuned[0].metrics.len(),
        study.tuned[0].metrics.len()
    );
}

/// The ablation table and the wall times (car and benchmark reports).
pub fn ablation_table(exp: &Experiment, study: &Study, out: &mut String) {
    if study.ablation.len() < 2 {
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
                .spec
                .hypervolume_reference
                .as_ref()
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
    let _ = writeln!(out, "| variant | grouping | algorithm | road | seeds | hypervolume mean ± sd | best | evaluations per run | front size (mean) |");
    let _ = writeln!(out, "|---|---|---|---|---:|---:|---:|---:|---:|");
    for r in &study.ablation {
        let g = &r.group;
        let s = Stat::of(&r.finals);
        let best = r.finals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} ± {} | {} | {} | {:.1} |",
            g.variant,
            g.grouping.map(|g| g.name()).unwrap_or("none"),
            g.algorithm.label(),
            g.road,
            r.finals.len(),
            sig(s.mean),
            sig(s.sd),
            sig(best),
            r.evaluations,
            r.front_size
        );
    }
    out.push('\n');
    wall_times(study, out);
}

/// Each run group's mean wall time per run.
fn wall_times(study: &Study, out: &mut String) {
    let _ = writeln!(out, "Wall time per run (runs share the machine's cores, so these are wall, not CPU, seconds):\n");
    let _ = writeln!(
        out,
        "| variant | algorithm | road | mean wall time per run |\n|---|---|---|---:|"
    );
    for r in &study.ablation {
        let g = &r.group;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:.2} s, this run |",
            g.variant,
            g.algorithm.label(),
            g.road,
            r.wall_time.mean
        );
    }
    out.push('\n');
}

/// The algorithm comparison: rank tests and effect sizes of every pair.
pub(super) fn comparison_table(res: &Results, out: &mut String) {
    if res.comparisons.is_empty() {
        return;
    }
    let _ = writeln!(out, "## Algorithm comparison\n");
    let n = res
        .comparisons
        .iter()
        .map(|c| c.n_a.min(c.n_b))
        .min()
        .unwrap_or(0);
    let _ = writeln!(
        out,
        "Each pair of algorithms that ran with the same seeds, per variant and road set: the final hypervolume of every run (and, with a reference front, its fraction of the reference's and its IGD+ to it), each objective's improvement by the run's selected design (seeds without a feasible design have none), and, with validation, that design's mean improvement over the fresh realisations (`_out_of_sample`). Two-sided Mann–Whitney U test (exact without ties, both samples under 50), Holm's adjustment over the pairs of one variant, road set and metric, and the Vargha–Delaney A12: the chance that a run of A has the larger value (½: no tendency; larger is better for every metric but `igd_plus`, the distance to the reference front, where smaller is), beside the size of the difference: A's median minus B's, in percentage points for improvements, else in the metric's units with its share of B's median. An algorithm is called better only where the adjusted p-value is below 0.05. With {n} seeds per algorithm the smallest two-sided p-value the exact test can give is {}.\n",
        p_value(crate::stats::smallest_p(n, n))
    );
    let _ = writeln!(out, "| variant | road | metric | A | B | seeds | median A | median B | A − B | p | p (Holm) | A12 | reading |");
    let _ = writeln!(
        out,
        "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for c in &res.comparisons {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {}/{} | {} | {} | {} | {} | {} | {:.2} ({}) | {} |",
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
            crate::stats::a12_label(c.a12),
            verdict(c)
        );
    }
    out.push('\n');
}
