//! The report: Table 1 beside the paper's numbers, the selected designs, the
//! ablation, the figures and an honest reading, regenerated from the typed
//! results alone; and `check`, which guards the same numbers.
//!
//! The work is split by job: [`study`] computes every number once, [`markdown`]
//! writes them, [`figures`] gathers each figure's data and names its file,
//! [`plot`] draws, and [`check`] compares the study with the committed
//! expectations. Nothing here imports the runner.

pub mod check;
pub mod figures;
pub mod markdown;
pub mod plot;
pub mod stats;
pub mod study;

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::optim::pareto::igd;
use crate::results::key::NONE;
use crate::results::{Results, Staging};
use crate::spec::{Experiment, ProblemKind};

use figures::Figure;
use markdown::{BenchmarkRow, Figures};
use study::Study;

/// Reads `results/<name>/` of an experiment, with a hint of the command that writes it.
pub fn load(exp: &Experiment, results_root: &Path) -> Result<Results> {
    Results::load(
        results_root,
        &exp.spec.name,
        &format!("suspension-lab run {}", exp.path.display()),
    )
}

/// Writes `reports/<name>/` (report.md and the figures) from `results/<name>/`;
/// returns the path of report.md. The folder is swapped in whole.
pub fn write(exp: &Experiment, results_root: &Path, reports_root: &Path) -> Result<PathBuf> {
    let res = load(exp, results_root)?;
    let study = Study::of(exp, &res)?;
    let target = reports_root.join(&exp.spec.name);
    let staging = Staging::new(&target)?;
    let md = if exp
        .variants
        .iter()
        .all(|v| v.spec.problem == ProblemKind::FullCar)
    {
        car_report(exp, &res, &study, &staging.dir)?
    } else {
        benchmark_report(exp, &res, &study, &staging.dir)?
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
    let main = &exp.variants[0].spec;
    let mut figs = Figures::default();
    let shown = main
        .report
        .road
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
            main.report.detail,
            dir,
        )?;
    }
    for t in &study.roads {
        if let Some(f) = figures::pareto(res, study, &t.variant, &t.road, dir)? {
            figs.others.push(f);
        }
        figs.others.push(figures::convergence(
            res,
            &t.variant,
            &t.road,
            Figure::Convergence(t.road.clone()),
            dir,
        )?);
    }
    // Out of sample: one figure per road set validated on.
    let mut validated: Vec<&str> = Vec::new();
    for o in &study.out_of_sample {
        if !validated.contains(&o.road.as_str()) {
            validated.push(&o.road);
        }
    }
    for road in validated {
        if let Some(f) = figures::out_of_sample(study, road, dir)? {
            figs.others.push(f);
        }
    }
    if let Some(f) = figures::frequency_response(exp, res, study, dir)? {
        figs.model.push(f);
    }
    for (i, r) in exp.spec.roads.iter().enumerate() {
        if let Some(f) = figures::output_psd(exp, res, study, r, i, dir)? {
            figs.model.push(f);
        }
    }
    if let Some((f, _)) = figures::speed_class(exp, res, study, dir)? {
        figs.model.push(f);
    }
    figs.ablation = Some(figures::ablation(study, dir)?);
    Ok(markdown::car(exp, res, study, &figs))
}

fn benchmark_report(exp: &Experiment, res: &Results, study: &Study, dir: &Path) -> Result<String> {
    let mut rows = Vec::new();
    let mut figs = Figures::default();
    for v in &exp.variants {
        let Some(b) = v.spec.benchmark() else {
            continue;
        };
        let tf = b.true_front(if b.n_obj > 2 { 400 } else { 500 });
        for g in res.groups().into_iter().filter(|g| g.variant == v.name) {
            let mut seeds: Vec<u64> = res.fronts_of(&g).map(|r| r.key.seed).collect();
            seeds.dedup();
            let igds = seeds
                .iter()
                .map(|s| {
                    let pts: Vec<Vec<f64>> = res
                        .fronts_of(&g)
                        .filter(|r| r.key.seed == *s)
                        .map(|r| r.scores.objectives(&[]))
                        .collect();
                    igd(&pts, &tf)
                })
                .collect();
            rows.push(BenchmarkRow {
                variant: v.name.clone(),
                problem: format!("{:?}", b.kind),
                algorithm: g.algorithm,
                hypervolumes: study
                    .ablation_of(&v.name, NONE, g.algorithm)
                    .map(|r| r.finals.clone())
                    .unwrap_or_default(),
                true_hypervolume: b.true_hypervolume(),
                igd: igds,
            });
        }
        figs.others
            .push(figures::benchmark_front(res, &v.name, &b, &tf, dir)?);
        figs.others.push(figures::convergence(
            res,
            &v.name,
            NONE,
            Figure::Convergence(v.name.clone()),
            dir,
        )?);
    }
    figs.ablation = Some(figures::ablation(study, dir)?);
    Ok(markdown::benchmark(exp, res, study, &rows, &figs))
}
