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
use crate::spec::Experiment;
use crate::staging::Staging;

use doc::Doc;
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
    let study = Study::load(exp, results)?;
    if let Some(d) = &study.decision {
        json::write(d, results)?;
    }
    let target = reports_root.join(&study.header.name);
    let staging = Staging::new(&target)?;
    let md = markdown::print::print(&render(&study, &staging.dir)?);
    let path = staging.dir.join("report.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
    staging.commit()?;
    Ok(target.join("report.md"))
}

/// The report of a study: draws its figures into `dir` and returns the
/// document that embeds them.
pub fn render(study: &Study, dir: &Path) -> Result<Doc> {
    if study.experiment.is_car() {
        car_report(study, dir)
    } else {
        benchmark_report(study, dir)
    }
}

fn car_report(study: &Study, dir: &Path) -> Result<Doc> {
    let mut figs = Figures::default();
    if let Some(h) = &study.time {
        figs.time = figures::time_histories(study, h, dir)?;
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
    if let Some(f) = figures::frequency_response(study, dir)? {
        figs.model.push(f);
    }
    figs.model.extend(figures::output_psds(study, dir)?);
    if let Some(f) = figures::speed_class(study, dir)? {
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
    Ok(markdown::car(study, &figs))
}

fn benchmark_report(study: &Study, dir: &Path) -> Result<Doc> {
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
    Ok(markdown::benchmark(study, &figs))
}

/// Draws the distance figure of every reference front.
fn reference_figures(study: &Study, dir: &Path) -> Result<Vec<Figure>> {
    study
        .references
        .iter()
        .map(|r| figures::distance(r, dir))
        .collect()
}
