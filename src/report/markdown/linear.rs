//! `## The linear model against the car`: a nonlinear car's designs under
//! the car as specified and under the linear model, the error of each
//! objective, and the pairs of designs whose order the linear model reverses.

use super::super::doc::{Doc, Table};
use super::super::format::{pct, sig3};
use crate::analysis::Study;

/// The section, where the main variant's car is nonlinear.
pub(super) fn linear_section(study: &Study, doc: &mut Doc) {
    let Some(c) = &study.linear_check else {
        return;
    };
    if c.designs.is_empty() {
        return;
    }
    doc.heading(2, "The linear model against the car");
    doc.paragraph(format!(
        "On `{}` as written, each design under the car as specified ({}) and under the linear model the paper's equations describe (the design's mean damping, linear in velocity, two-sided tyres, no stops). Error: (linear − car)/car, what a study on the linear model would have misjudged. Rows: `linearised.parquet`.",
        c.road, c.elements
    ));
    let mut table = Table::new().text("design");
    for m in &c.objectives {
        table = table
            .number(format!("{} car [{}]", m.name(), m.unit()))
            .number(format!("{} linear", m.name()))
            .number(format!("{} error", m.name()));
    }
    for d in &c.designs {
        let mut row = vec![d.label.clone()];
        for k in 0..c.objectives.len() {
            row.push(sig3(d.car[k]));
            row.push(sig3(d.linear[k]));
            row.push(pct(d.error(k)));
        }
        table.row(row);
    }
    doc.table(table);
    let largest: Vec<String> = c
        .objectives
        .iter()
        .enumerate()
        .map(|(k, m)| format!("{} on {}", pct(c.largest(k)), m.name()))
        .collect();
    let order = if c.reversed.is_empty() {
        "It orders the designs as the car does on every objective, so here its choice would stand; its figures would not.".to_string()
    } else {
        let pairs: Vec<String> = c
            .reversed
            .iter()
            .take(4)
            .map(|(m, better, worse)| {
                format!(
                    "on {} it puts {worse} ahead of {better}, which the car does the other way",
                    m.name()
                )
            })
            .collect();
        format!(
            "It reverses the order of {} pair{} of designs: {}{}.",
            c.reversed.len(),
            if c.reversed.len() == 1 { "" } else { "s" },
            pairs.join("; "),
            if c.reversed.len() > 4 { "; …" } else { "" }
        )
    };
    doc.paragraph(format!(
        "The linear model errs by up to {}. {order}",
        largest.join(", ")
    ));
}
