//! The report: renders what [`crate::analysis`] computed, as `report.md`
//! (tables, reading and wording, [`markdown`]) and PNG figures ([`figures`]
//! lays out each figure's data, [`plot`] draws), regenerated from the typed
//! results alone. Nothing here computes a number the report states, and
//! nothing imports the runner.

pub mod doc;
pub mod figures;
pub mod format;
pub mod json;
pub mod markdown;
pub mod plot;

use std::path::{Path, PathBuf};

use crate::analysis::Study;
use crate::error::{Error, Result};
use crate::results::{Results, Staging};
use crate::spec::Experiment;

use figures::Figure;
use markdown::Figures;

/// Writes `reports/<name>/` (report.md and the figures) from `results/<name>/`;
/// returns the path of report.md. The folder is swapped in whole.
pub fn write(exp: &Experiment, results_root: &Path, reports_root: &Path) -> Result<PathBuf> {
    write_from(exp, &results_root.join(&exp.name), reports_root)
}

/// The same from a results folder itself: how `run` renders the report from
/// its staged results before swapping them in, so that results whose report
/// failed never replace the old ones.
pub fn write_from(exp: &Experiment, results: &Path, reports_root: &Path) -> Result<PathBuf> {
    let res = crate::analysis::load_dir(exp, results)?;
    let study = Study::of(exp, &res);
    if let Some(d) = &study.decision {
        json::write(d, results)?;
    }
    let target = reports_root.join(&exp.name);
    let staging = Staging::new(&target)?;
    let md = if exp.is_car() {
        car_report(exp, &res, &study, &staging.dir)?
    } else {
        benchmark_report(exp, &study, &staging.dir)?
    };
    let path = staging.dir.join("report.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
    staging.commit()?;
    Ok(target.join("report.md"))
}

fn car_report(exp: &Experiment, res: &Results, study: &Study, dir: &Path) -> Result<String> {
    if res.designs.is_empty() {
        return Err(Error::input(
            &res.dir,
            None,
            "designs.parquet is missing: rerun with --force",
        ));
    }
    let mut figs = Figures::default();
    let shown = exp
        .shown_road
        .as_ref()
        .and_then(|r| study.roads.iter().find(|t| &t.road == r))
        .or(study.roads.first());
    if let Some(t) = shown {
        let algorithms: Vec<_> = t.selected.iter().map(|s| s.group.algorithm).collect();
        figs.time = figures::time_histories(
            res,
            study,
            &t.road,
            &t.variant,
            &algorithms,
            exp.main().car().and_then(|c| c.detail),
            dir,
        )?;
    }
    for (t, c) in study.roads.iter().zip(&study.convergence) {
        if let Some(p) = study.pareto.iter().find(|p| p.road == t.road) {
            figs.others.push(figures::pareto(study, p, dir)?);
        }
        figs.others.push(figures::convergence(
            c,
            Figure::Convergence(t.road.clone()),
            dir,
        )?);
    }
    // Out of sample: one figure per road set validated on.
    for road in crate::analysis::summary::distinct(study.out_of_sample.iter().map(|o| &o.road)) {
        if let Some(f) = figures::out_of_sample(study, road, dir)? {
            figs.others.push(f);
        }
    }
    if let Some(f) = figures::frequency_response(exp, study, dir)? {
        figs.model.push(f);
    }
    figs.model.extend(figures::output_psds(exp, study, dir)?);
    if let Some(f) = figures::speed_class(exp, study, dir)? {
        figs.model.push(f);
    }
    // One run group compares nothing: no ablation figure.
    if study.compared_ablation.len() >= 2 {
        figs.ablation = Some(figures::ablation(study, dir)?);
    }
    figs.reference = reference_figures(study, dir)?;
    for r in &study.robustness {
        figs.promise.push(figures::promise_delivery(r, dir)?);
    }
    Ok(markdown::print::print(&markdown::car(exp, study, &figs)))
}

fn benchmark_report(exp: &Experiment, study: &Study, dir: &Path) -> Result<String> {
    let mut figs = Figures::default();
    for (b, c) in study.benchmarks.iter().zip(&study.convergence) {
        figs.others.push(figures::benchmark_front(b, dir)?);
        figs.others.push(figures::convergence(
            c,
            Figure::Convergence(b.variant.clone()),
            dir,
        )?);
    }
    // One run group compares nothing: no ablation figure.
    if study.ablation.len() >= 2 {
        figs.ablation = Some(figures::ablation(study, dir)?);
    }
    figs.reference = reference_figures(study, dir)?;
    Ok(markdown::print::print(&markdown::benchmark(
        exp, study, &figs,
    )))
}

/// Draws the distance figure of every reference front.
fn reference_figures(study: &Study, dir: &Path) -> Result<Vec<Figure>> {
    study
        .references
        .iter()
        .map(|r| figures::distance(r, dir))
        .collect()
}
