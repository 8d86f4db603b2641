//! The scenarios section: for each variant with `scenarios:`, what its
//! objectives are the statistic of (realisations × loads × speeds, weighted),
//! how each load differs from the vehicle, and, per load and speed, the
//! selected designs' gains and how often they stay within the limits.

use super::super::doc::{Doc, Table};
use super::super::figures::Figure;
use super::super::format::pct;
use crate::analysis::robust::{ConditionTable, Robustness, Tuning};
use crate::analysis::Study;
use crate::model::Metric;
use crate::spec::{CarVariant, Experiment, Variant};

/// How a load's vehicle differs from the variant's: `sprung_mass 1850` …
fn load_words(car: &crate::spec::CarSetup, load: &crate::spec::scenarios::Load) -> String {
    let (Ok(serde_json::Value::Object(base)), Ok(serde_json::Value::Object(this))) = (
        serde_json::to_value(car.vehicle),
        serde_json::to_value(load.vehicle),
    ) else {
        return String::new();
    };
    let diff: Vec<String> = this
        .iter()
        .filter(|(k, x)| base.get(*k) != Some(x) && k.as_str() != "speed")
        .map(|(k, x)| match x.as_f64() {
            Some(f) => format!("{k} {f}"),
            None => format!("{k} {x}"),
        })
        .collect();
    if diff.is_empty() {
        "the vehicle as written".into()
    } else {
        diff.join(", ")
    }
}

/// `## Scenarios`, when some variant has more than one scenario.
pub fn scenarios_section(exp: &Experiment, study: &Study, doc: &mut Doc) {
    let many: Vec<CarVariant> = exp
        .variants
        .iter()
        .filter_map(Variant::as_car)
        .filter(|cv| cv.car.scenarios.is_many())
        .collect();
    if many.is_empty() {
        return;
    }
    doc.heading(2, "Scenarios");
    let rule = |cv: &CarVariant| {
        let agg = cv.car.scenarios.aggregate;
        let objectives: Vec<&str> = cv.variant.objectives.iter().map(|m| m.name()).collect();
        format!(
            "{} in every table are the **{}** over the scenarios, weights multiplied, and the gains are (statistic(baseline) − statistic(design))/statistic(baseline). {}",
            objectives.join(", "),
            agg.statistic.label(),
            match agg.feasibility.share() {
                None => "A design is feasible when every scenario is within every limit; its peaks are the largest over the scenarios.".to_string(),
                Some(p) => format!("A design is feasible when the scenarios within every limit weigh at least {p}; its peaks are those of the scenario at that share."),
            }
        )
    };
    let conditions = |cv: &CarVariant| cv.car.scenarios.loads.len() * cv.car.scenarios.speeds.len();
    // Variants that vary only the realisations: one paragraph for all of them.
    let only_roads: Vec<CarVariant> = many
        .iter()
        .copied()
        .filter(|cv| conditions(cv) == 1)
        .collect();
    if let Some(first) = only_roads.first() {
        let names: Vec<String> = only_roads
            .iter()
            .map(|cv| format!("`{}`", cv.variant.name))
            .collect();
        let ks: Vec<String> = only_roads
            .iter()
            .map(|cv| cv.car.scenarios.realisations.to_string())
            .collect();
        let same_rule = only_roads.iter().all(|v| rule(v) == rule(first));
        doc.paragraph(format!(
            "{} tune{} one design to K = {} realisations of each random sampled road set at once: the road as written and realisations 1 … K − 1 of a stream the validation never draws from. {}",
            names.join(", "),
            if names.len() == 1 { "s" } else { "" },
            ks.join(", "),
            if same_rule {
                format!("Their {}", rule(first))
            } else {
                only_roads
                    .iter()
                    .map(|cv| format!("`{}`: {}", cv.variant.name, rule(cv)))
                    .collect::<Vec<_>>()
                    .join(" ")
            }
        ));
    }
    for cv in many.into_iter().filter(|cv| conditions(cv) > 1) {
        let (v, car) = (cv.variant, cv.car);
        let sc = &car.scenarios;
        let speeds: Vec<String> = sc
            .speeds
            .iter()
            .map(|s| match s.speed {
                Some(x) => format!(
                    "{x} m/s ({:.0} %) for {:.1} s",
                    100.0 * s.weight,
                    car.simulation.duration_at(car.vehicle.speed, x)
                ),
                None => format!("{} m/s", car.vehicle.speed),
            })
            .collect();
        let distance = car.vehicle.speed * car.simulation.duration;
        doc.paragraph(format!(
            "`{}` tunes one design to a duty cycle: {} realisation{} (the road as written and realisations of a stream the validation never draws from) × {} load{} × {} speed{} ({}, each driving the same {distance} m of road) of each sampled road set; a stationary road set: the loads × speeds of its expectation. Its {}",
            v.name,
            sc.realisations,
            if sc.realisations == 1 { "" } else { "s" },
            sc.loads.len(),
            if sc.loads.len() == 1 { "" } else { "s" },
            sc.speeds.len(),
            if sc.speeds.len() == 1 { "" } else { "s" },
            speeds.join(", "),
            rule(&cv)
        ));
        let mut table = Table::new()
            .text("load")
            .number("weight")
            .text("differs from the vehicle in");
        for l in &sc.loads {
            table.row(vec![
                l.name.clone(),
                format!("{:.0} %", 100.0 * l.weight),
                load_words(car, l),
            ]);
        }
        doc.table(table);
        for t in study.conditions.iter().filter(|t| t.variant == v.name) {
            by_condition(t, &v.objectives, doc);
        }
    }
}

/// One road set's table: per load and speed, the selected designs' mean gain
/// over seeds and realisations, and the share of (seed, realisation) pairs
/// within every limit.
fn by_condition(t: &ConditionTable, objectives: &[Metric], doc: &mut Doc) {
    let (road, runs, cells) = (&t.road, t.runs, &t.cells);
    doc.paragraph(format!(
        "Road set `{road}`, the selected designs ({runs} run{}) by load and speed, gains over the baseline in the same scenarios, mean over runs and realisations:",
        if runs == 1 { "" } else { "s" }
    ));
    let mut table = Table::new().text("load").number("speed").number("weight");
    for m in objectives {
        table = table.number(format!("{} gain", m.name()));
    }
    let mut table = table.number("within limits");
    for c in cells {
        let mut row = vec![
            c.load.clone(),
            format!("{} m/s", c.speed),
            format!("{:.0} %", 100.0 * c.weight),
        ];
        row.extend(c.gains.iter().map(|x| pct(*x)));
        row.push(format!("{} of {}", c.feasible, c.pairs));
        table.row(row);
    }
    doc.table(table);
}

/// What a tuning was tuned to, in words: `1 realisation`, `8 realisations`,
/// `4 realisations × 6 loads and speeds`.
fn tuned_to(t: &Tuning) -> String {
    let r = format!(
        "{} realisation{}",
        t.realisations,
        if t.realisations == 1 { "" } else { "s" }
    );
    if t.conditions > 1 {
        format!("{r} × {} loads and speeds", t.conditions)
    } else {
        r
    }
}

/// `## Promise against delivery`: per road set and algorithm tuned to
/// scenarios, each variant's gain as tuned beside its gain on fresh
/// realisations, the rank tests against the single-sample variant, where the
/// gap closes, and the figure.
pub fn promise_section(study: &Study, figures: &[Figure], doc: &mut Doc) {
    if study.robustness.is_empty() {
        return;
    }
    doc.heading(2, "Promise against delivery");
    for r in &study.robustness {
        promise_table(r, doc);
        if let Some(f) = figures
            .iter()
            .find(|f| **f == Figure::PromiseDelivery(r.road.clone()))
        {
            f.embed(doc);
        }
    }
}

/// One road set's promise against delivery: the table, the rank tests
/// against the single-sample variant and where the gap closes.
fn promise_table(r: &Robustness, doc: &mut Doc) {
    let Some(first) = r.tunings.first() else {
        return;
    };
    doc.paragraph(format!(
        "{} on `{}`. Promise: the selected designs' gain as tuned, the statistic over the scenarios the optimiser saw, mean over seeds; with K ≥ 2 each seed trains on K realisations of its own (no two seeds share one; K = 1 is the road as written for every seed), so the seeds of one K are independent samples of its promise. Delivery: their gain on the same {} fresh realisations of the road set (never one tuned to), mean over realisations of the mean over seeds, with its 95 % bootstrap interval; a duty-cycle variant's delivery is its statistic over its loads and speeds on each fresh realisation. ✓: promise and delivery are equivalent within ±{} points (each seed's promise minus its delivery on each realisation, the 90 % two-level bootstrap interval of their mean, seeds then realisations, inside the margin: two one-sided tests at 5 %); a wide interval does not earn it.",
        r.algorithm.label(),
        r.road,
        r.realisations,
        r.margin
    ));
    let mut table = Table::new().text("variant").text("tuned to");
    for g in &first.gaps {
        table = table.number(format!("{} promise → delivery", g.metric.name()));
    }
    let mut table = table.number("every index better").number("within limits");
    for t in &r.tunings {
        let cells: Vec<String> = t
            .gaps
            .iter()
            .map(|g| {
                format!(
                    "{:+.1} → {:+.1} [{:+.1}, {:+.1}]{}",
                    g.promise,
                    g.delivery,
                    g.interval.0,
                    g.interval.1,
                    if g.closed(r.margin) { " ✓" } else { "" }
                )
            })
            .collect();
        let mut row = vec![t.variant.clone(), tuned_to(t)];
        row.extend(cells);
        row.push(format!("{} of {}", t.all_improve.0, t.all_improve.1));
        row.push(format!("{} of {}", t.feasible.0, t.feasible.1));
        table.row(row);
    }
    doc.table(table);
    if let Some(reference) = &r.reference {
        let decided: Vec<String> = r
            .tests
            .iter()
            .filter(|x| x.p_holm < 0.05)
            .map(|x| {
                format!(
                    "`{}` {} {} (Holm p = {:.3}, A12 = {:.2})",
                    x.variant,
                    if x.a12 > 0.5 {
                        "delivers more"
                    } else {
                        "delivers less"
                    },
                    x.metric.name(),
                    x.p_holm,
                    x.a12
                )
            })
            .collect();
        doc.paragraph(format!(
            "Against `{reference}` (tuned to one realisation, as the paper is), by a two-sided Mann–Whitney test over the seeds' mean delivered gains, Holm-adjusted over the {} other single-condition variants per index (a duty cycle delivers under its own loads and speeds, so it is not tested against them): {}.",
            r.tunings.iter().filter(|t| t.conditions == 1).count().saturating_sub(1),
            if decided.is_empty() {
                format!("no difference is decided at 5 % ({} tests, {} seeds a side)", r.tests.len(), first.per_seed.first().map(|s| s.len()).unwrap_or(0))
            } else {
                decided.join("; ")
            }
        ));
    }
    let ks = r.by_realisations();
    if ks.len() >= 2 {
        let gap = |t: &Tuning| {
            t.gaps
                .iter()
                .map(|g| {
                    format!(
                        "{} {:+.1} pp [{:+.2}, {:+.2}]",
                        g.metric.name(),
                        g.promise - g.delivery,
                        g.gap_interval.0,
                        g.gap_interval.1
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (lo, hi) = (ks[0], ks[ks.len() - 1]);
        doc.paragraph(format!(
            "Promise minus delivery (mean paired gap [90 % two-level interval]) at K = {}: {}; at K = {}: {}. {}",
            lo.realisations,
            gap(lo),
            hi.realisations,
            gap(hi),
            match r.gap_closes_at {
                Some(k) if k == lo.realisations => format!("At every K promise and delivery are equivalent within ±{} points on every index: the single-sample designs already keep their word here.", r.margin),
                Some(k) => format!("From K = {k} on, promise and delivery are equivalent within ±{} points on every index (two one-sided tests): that is where the gap closes.", r.margin),
                None => {
                    let open: Vec<String> = hi
                        .gaps
                        .iter()
                        .filter(|g| !g.closed(r.margin))
                        .map(|g| {
                            if g.gap_interval.1 >= r.margin {
                                format!("{} may deliver less than it promises (its gap's interval reaches {:+.2})", g.metric.name(), g.gap_interval.1)
                            } else {
                                format!("{} delivers more than it promises (its gap's interval reaches {:+.2})", g.metric.name(), g.gap_interval.0)
                            }
                        })
                        .collect();
                    format!(
                        "No K closes the gap on every index within ±{} points: at K = {}, {}.",
                        r.margin,
                        hi.realisations,
                        open.join("; ")
                    )
                }
            }
        ));
    }
}
