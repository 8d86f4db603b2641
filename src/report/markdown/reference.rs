//! The section on the reference fronts: how each was found, which source
//! contributes its points, and each algorithm's distance to it with the
//! evaluations it needed against the budget it was given.

use super::super::doc::{Doc, Table};
use super::super::figures::Figure;
use super::super::format::{grouped, sig};
use crate::analysis::reference::{BudgetRow, Reach, CANDIDATE_TOLS, CANDIDATE_WINDOWS, KEEP};
use crate::analysis::reference::{Stop, SETTINGS};
use crate::analysis::Study;

/// Evaluations as the table shows them.
fn evals(v: u64) -> String {
    grouped(v as f64)
}

/// One reach cell: median (range over the seeds that reached it), and how many did.
fn reach_cell(r: &Reach, seeds: usize) -> String {
    match (r.median, r.range) {
        (Some(m), Some((lo, hi))) if r.reached == seeds => {
            format!("{} ({}–{})", evals(m), evals(lo), evals(hi))
        }
        (Some(m), Some((lo, hi))) => format!(
            "{} ({}–{}; {} of {} seeds)",
            evals(m),
            evals(lo),
            evals(hi),
            r.reached,
            seeds
        ),
        (None, Some((lo, _))) => format!(
            "not reached by most ({} of {} seeds, from {})",
            r.reached,
            seeds,
            evals(lo)
        ),
        _ => format!("not reached (0 of {seeds})"),
    }
}

/// An exponent in superscript digits.
fn superscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string()
        .chars()
        .map(|c| DIGITS[c.to_digit(10).expect("a digit") as usize])
        .collect()
}

/// Why the refinement stopped, with the last round's growth.
fn stop_words(s: Stop, growth: f64) -> String {
    let g = format!("{growth:.1e}");
    match s {
        Stop::Converged => format!("the refinement converged (the first round at a halved step grew the hypervolume by {g})"),
        Stop::FrontCap => format!("the refinement stopped at its cap of {} front points, its last round still growing the hypervolume by {g}: the reference's hypervolume is a lower bound on the true front's, short of it by about that much or more", grouped(SETTINGS.max_front as f64)),
        Stop::EvaluationCap => format!("the refinement stopped at its budget (as many designs as the grid, at least {}), its last round still growing the hypervolume by {g}: a lower bound on the true front's", grouped(SETTINGS.min_budget as f64)),
        Stop::RoundCap => format!("the refinement stopped at its cap of rounds, its last round growing the hypervolume by {g}"),
    }
}

fn percent_share(v: f64) -> String {
    if (1.0 - v).abs() < 5e-5 {
        format!("{:.3} %", v * 100.0)
    } else {
        format!("{:.2} %", v * 100.0)
    }
}

/// A label at the start of a sentence (`Random search`, `NSGA-II`).
fn capitalised(label: &str) -> String {
    let mut c = label.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

/// When the algorithm matched what the control ended with, against the
/// control's budget (empty without a control).
fn control_words(b: &BudgetRow, all: &[BudgetRow]) -> String {
    let Some((kind, reach)) = &b.control else {
        return String::new();
    };
    let budget = all
        .iter()
        .find(|c| c.algorithm == *kind)
        .map_or(b.budget, |c| c.budget);
    let label = kind.label();
    match reach.median {
        Some(m) => format!(
            " It matched the {label}'s median final front ({} of the reference hypervolume after {} evaluations) after {} (median over seeds, {}; {:.0} % of the {label}'s budget).",
            percent_share(reach.target),
            evals(budget),
            evals(m),
            match reach.range {
                Some((lo, hi)) if reach.reached == b.seeds => format!("{}–{}", evals(lo), evals(hi)),
                Some((lo, hi)) => format!("{}–{}, {} of {} seeds", evals(lo), evals(hi), reach.reached, b.seeds),
                None => "none".into(),
            },
            m as f64 / budget.max(1) as f64 * 100.0
        ),
        None => format!(
            " Most of its runs did not reach the {label}'s median final front ({} of the reference hypervolume).",
            percent_share(reach.target)
        ),
    }
}

/// What `termination:` setting would have done the algorithm's work here,
/// measured on its own full-budget runs (empty for the random search).
fn setting_words(b: &BudgetRow) -> String {
    if !b.algorithm.takes_termination() {
        return String::new();
    }
    if b.terminated {
        return " Its runs stopped by their own `termination:` rule, so the full-budget front is not known here and no setting is measured.".into();
    }
    match b.setting {
        Some(s) => format!(
            " Measured on these runs, `termination: {{hv_tol: {:e}, window: {}}}` is the cheapest setting tried ({} tolerances × {} windows) that keeps every seed's front within {:.0} % of its full-budget hypervolume: {:.0} % of the budget on average (at most {:.0} %), every seed keeping at least {:.2} %.",
            s.termination.hv_tol,
            s.termination.window,
            CANDIDATE_TOLS.len(),
            CANDIDATE_WINDOWS.len(),
            (1.0 - KEEP) * 100.0,
            s.mean_share * 100.0,
            s.max_share * 100.0,
            s.kept * 100.0
        ),
        None => format!(
            " No setting tried ({} tolerances × {} windows) stops a run early and keeps every seed's front within {:.0} % of its full-budget hypervolume: keep its budget.",
            CANDIDATE_TOLS.len(),
            CANDIDATE_WINDOWS.len(),
            (1.0 - KEEP) * 100.0
        ),
    }
}

/// `## Distance to the reference front`, one part per reference front, its
/// figure embedded; nothing where the study has none.
pub fn reference_section(study: &Study, figures: &[Figure], doc: &mut Doc) {
    if study.references.is_empty() {
        return;
    }
    doc.heading(2, "Distance to the reference front");
    doc.paragraph(format!("Where the true front is unknown, each road set's reference front is the best that could be found: every point of a grid over the bounds, the feasible non-dominated set refined by a pattern search (steps halving) until a round grows its hypervolume by less than {:e} relative, then joined with every run's final front, so that no run can beat it. Hypervolumes are in baseline-normalised objectives with the runs' reference point; IGD+ (Ishibuchi et al. 2015) is the mean distance from the reference points to the region a front dominates, in the same units.", SETTINGS.growth));
    for (r, fig) in study.references.iter().zip(figures) {
        let s = &r.search;
        let heading = if r.road == crate::identity::NO_ROAD {
            format!("variant {}", r.variant)
        } else {
            format!("{} (variant {})", r.road, r.variant)
        };
        doc.heading(3, heading);
        let sources: Vec<String> = r
            .by_source
            .iter()
            .map(|(src, n)| {
                format!(
                    "{n} from {}",
                    match src {
                        crate::identity::ReferenceSource::Grid => "the grid search".to_string(),
                        crate::identity::ReferenceSource::Algorithm(a) =>
                            format!("{}'s runs", a.label()),
                    }
                )
            })
            .collect();
        doc.paragraph(format!(
            "A grid of {} values per variable ({}{} = {} designs) and {} refinement rounds ({} designs): {} evaluations in all; {}. The front has {} points: {}. Its hypervolume is {} (the grid alone {}, refined {}).",
            s.grid,
            s.grid,
            superscript(r.n_var),
            evals(s.grid_evaluations),
            s.rounds,
            evals(s.evaluations - s.grid_evaluations),
            evals(s.evaluations),
            stop_words(s.stopped, s.last_growth),
            evals(r.points as u64),
            sources.join(", "),
            sig(s.hypervolume),
            sig(s.grid_hypervolume),
            sig(s.refined_hypervolume),
        ));
        let mut table = Table::new()
            .text("algorithm")
            .number("seeds")
            .number("budget (evaluations)")
            .number("evaluations to 99 % of the reference hypervolume: median (range)")
            .number("to 99.9 %")
            .number("final hypervolume fraction: median (range)")
            .number("final IGD+: median (range)");
        let grid_only = r
            .budgets
            .iter()
            .any(|b| b.final_igd_plus_grid.0.is_finite());
        if grid_only {
            table = table.number("final IGD+ to the grid's front alone");
        }
        let mut table = table.number("final normalised hypervolume: median (range)");
        for b in &r.budgets {
            let (f, flo, fhi) = b.final_fraction;
            let (d, dlo, dhi) = b.final_igd_plus;
            let (n, nlo, nhi) = b.final_normalised;
            let mut row = vec![
                b.algorithm.label().to_string(),
                b.seeds.to_string(),
                evals(b.budget),
                reach_cell(&b.reach[0], b.seeds),
                reach_cell(&b.reach[1], b.seeds),
                format!(
                    "{} ({}–{})",
                    percent_share(f),
                    percent_share(flo),
                    percent_share(fhi)
                ),
                format!("{} ({}–{})", sig(d), sig(dlo), sig(dhi)),
            ];
            if grid_only {
                let (g, glo, ghi) = b.final_igd_plus_grid;
                row.push(format!("{} ({}–{})", sig(g), sig(glo), sig(ghi)));
            }
            row.push(format!("{} ({}–{})", sig(n), sig(nlo), sig(nhi)));
            table.row(row);
        }
        doc.table(table);
        let (own, h) = r.normalised;
        doc.paragraph(format!(
            "Normalised hypervolume (Ishibuchi et al. 2017): every objective scaled by the reference front's ideal and nadir points to 0–1 and the reference point 1 + 1/H = {:.4} in each, H = {h} the divisions of the largest simplex lattice the population holds, so a front's extremes count no more than its middle; the reference front's own is {}. The fraction above uses the runs' reference point in baseline units, which rewards a front's extremes more.{}",
            1.0 + 1.0 / h as f64,
            sig(own),
            if grid_only {
                " IGD+ to the grid's front alone measures every run against the grid search's refined points only, so that no algorithm is measured partly against its own points, as it is against the joined front."
            } else {
                ""
            }
        ));
        let mut items = Vec::new();
        for b in &r.budgets {
            let (f, _, _) = b.final_fraction;
            let first = &b.reach[0];
            let bought = match first.median {
                Some(m) => format!(
                    "reached 99 % of the reference hypervolume after {} evaluations (median over seeds, {:.0} % of its budget of {})",
                    evals(m),
                    m as f64 / b.budget.max(1) as f64 * 100.0,
                    evals(b.budget)
                ),
                None => format!(
                    "did not reach 99 % of the reference hypervolume in most runs within its budget of {}",
                    evals(b.budget)
                ),
            };
            items.push(format!(
                "{} {bought}; its final fronts hold {} of it (median).{}{}",
                capitalised(b.algorithm.label()),
                percent_share(f),
                control_words(b, &r.budgets),
                setting_words(b)
            ));
        }
        doc.list(items);
        fig.embed(doc);
    }
}
