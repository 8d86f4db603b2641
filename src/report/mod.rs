//! The report: Table 1 beside the paper's numbers, the selected designs, the
//! ablation, the figures and an honest reading, regenerated from the Parquet
//! results alone; and `check`, which guards the improvement percentages.
//!
//! Lines of `report.md` that differ between two runs of the same spec (wall
//! times, the commit) carry the words "this run", so a staleness check can
//! ignore exactly them; everything else is a pure function of the results.

pub mod check;
pub mod figures;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::model::Metric;
use crate::results::{Manifest, Staging, Table};
use crate::runner::RunTiming;
use crate::spec::{Experiment, ProblemKind};
use figures::{color_of, marker_of, palette, Line, Marker, Panel, Points};

/// Everything the runner wrote for one experiment.
#[derive(Debug, Clone)]
pub struct Results {
    /// `results/<name>/`.
    pub dir: PathBuf,
    /// Final fronts.
    pub fronts: Table,
    /// Per-generation history.
    pub generations: Table,
    /// Selected design per run.
    pub selected: Table,
    /// Time histories (car problems only).
    pub timeseries: Option<Table>,
    /// Baseline and named designs (car problems only).
    pub designs: Option<Table>,
    /// The manifest.
    pub manifest: Manifest,
    /// Wall time of each run.
    pub timings: Vec<RunTiming>,
}

impl Results {
    /// Reads `results/<name>/` for an experiment.
    pub fn load(root: &Path, exp: &Experiment) -> Result<Results> {
        let dir = root.join(&exp.spec.name);
        let manifest_path = dir.join("manifest.json");
        if !manifest_path.exists() {
            return Err(Error::input(
                &dir,
                None,
                format!(
                    "no results here: run `suspension-lab run {}` first",
                    exp.path.display()
                ),
            ));
        }
        let manifest = Manifest::read(&manifest_path)?;
        let opt = |f: &str| -> Result<Option<Table>> {
            let p = dir.join(f);
            if p.exists() {
                Table::read_parquet(&p).map(Some)
            } else {
                Ok(None)
            }
        };
        let need = |f: &str| Table::read_parquet(&dir.join(f));
        let tp = dir.join("timings.json");
        let timings = match std::fs::read_to_string(&tp) {
            Ok(t) => {
                serde_json::from_str(&t).map_err(|e| Error::input(&tp, None, e.to_string()))?
            }
            Err(_) => Vec::new(),
        };
        Ok(Results {
            fronts: need("fronts.parquet")?,
            generations: need("generations.parquet")?,
            selected: need("selected.parquet")?,
            timeseries: opt("timeseries.parquet")?,
            designs: opt("designs.parquet")?,
            manifest,
            timings,
            dir,
        })
    }
}

/// Indices of the rows whose text columns equal the given values.
pub fn rows_where(t: &Table, conds: &[(&str, &str)]) -> Vec<usize> {
    let cols: Vec<Option<&[String]>> = conds.iter().map(|(c, _)| t.str(c)).collect();
    (0..t.height())
        .filter(|&i| {
            conds
                .iter()
                .zip(&cols)
                .all(|((_, v), c)| c.is_some_and(|c| c[i] == *v))
        })
        .collect()
}

/// The row of `designs.parquet` holding one design of a variant on a road set.
pub fn design_row(designs: &Table, variant: &str, road: &str, design: &str) -> Option<usize> {
    rows_where(
        designs,
        &[("variant", variant), ("road", road), ("design", design)],
    )
    .first()
    .copied()
}

/// Distinct values of a text column, in order of first appearance.
pub fn distinct(t: &Table, col: &str, rows: &[usize]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    if let Some(c) = t.str(col) {
        for &i in rows {
            if !out.contains(&c[i]) {
                out.push(c[i].clone());
            }
        }
    }
    out
}

fn values(t: &Table, col: &str, rows: &[usize]) -> Vec<f64> {
    t.f64(col)
        .map(|c| rows.iter().map(|&i| c[i]).collect())
        .unwrap_or_default()
}

/// Mean and sample standard deviation of the finite values.
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = f.iter().sum::<f64>() / f.len() as f64;
    let sd = if f.len() > 1 {
        (f.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (f.len() - 1) as f64).sqrt()
    } else {
        0.0
    };
    (m, sd)
}

/// A number with four significant digits.
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$}")
}

/// A percentage with one decimal and its sign.
pub fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{v:+.1} %")
    } else {
        "–".into()
    }
}

fn pretty_algorithm(a: &str) -> &str {
    match a {
        "nsga2" => "NSGA-II",
        "weighted_sum_ga" => "weighted-sum GA",
        other => other,
    }
}

/// Writes `reports/<name>/` (report.md and the figures) from `results/<name>/`;
/// returns the path of report.md.
pub fn write(exp: &Experiment, results_root: &Path, reports_root: &Path) -> Result<PathBuf> {
    let res = Results::load(results_root, exp)?;
    let target = reports_root.join(&exp.spec.name);
    let staging = Staging::new(&target)?;
    let md = if exp
        .variants
        .iter()
        .all(|v| v.spec.problem == ProblemKind::FullCar)
    {
        car_report(exp, &res, &staging.dir)?
    } else {
        benchmark_report(exp, &res, &staging.dir)?
    };
    let path = staging.dir.join("report.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))?;
    staging.commit()?;
    Ok(target.join("report.md"))
}

fn header(exp: &Experiment, res: &Results, out: &mut String) {
    let m = &res.manifest;
    let _ = writeln!(out, "# {}\n", exp.spec.name);
    if !exp.spec.description.trim().is_empty() {
        let _ = writeln!(out, "{}\n", exp.spec.description.trim());
    }
    let _ = writeln!(
        out,
        "Regenerated by `suspension-lab report {}` from `results/{}/`: {} optimisation runs, {} evaluations, spec hash `{}`.\n",
        exp.path.display(),
        exp.spec.name,
        m.runs,
        m.evaluations,
        &m.spec_hash[..12.min(m.spec_hash.len())]
    );
    let _ = writeln!(
        out,
        "Provenance of this run: suspension-lab {}, commit {}{}, {} threads on {} cores, kernel {}, {:.1} s wall time.\n",
        m.crate_version,
        m.git_commit.as_deref().map(|c| &c[..12.min(c.len())]).unwrap_or("unknown"),
        if m.git_dirty == Some(true) { " (dirty)" } else { "" },
        m.threads,
        m.cores,
        m.kernel_isa,
        m.wall_time_s
    );
    let current =
        crate::runner::spec_hash(exp, m.files.iter().any(|f| f == "population.parquet")).ok();
    if current.as_deref() != Some(m.spec_hash.as_str()) {
        let _ = writeln!(out, "> **Note.** The spec has changed since these results were computed; rerun `suspension-lab run {}` to bring them up to date.\n", exp.path.display());
    }
}

fn car_report(exp: &Experiment, res: &Results, dir: &Path) -> Result<String> {
    let mut out = String::new();
    header(exp, res, &mut out);
    let main = &exp.variants[0];
    let designs = res.designs.as_ref().ok_or_else(|| {
        Error::input(
            &res.dir,
            None,
            "designs.parquet is missing: rerun with --force",
        )
    })?;
    let sel = &res.selected;
    // Every road set of the experiment, each with the first variant that runs it.
    let mut pairs: Vec<(String, String)> = Vec::new();
    for v in &exp.variants {
        for r in distinct(sel, "road", &rows_where(sel, &[("variant", &v.name)])) {
            if !pairs.iter().any(|p| p.0 == r) {
                pairs.push((r, v.name.clone()));
            }
        }
    }
    let algorithms_of = |vname: &str, road: &str| {
        distinct(
            sel,
            "algorithm",
            &rows_where(sel, &[("variant", vname), ("road", road)]),
        )
    };
    let named: Vec<String> = main
        .spec
        .named_designs(&exp.path)?
        .into_iter()
        .map(|d| d.name)
        .collect();
    let paper_design = named
        .iter()
        .find(|n| n.contains("paper"))
        .or(named.first())
        .cloned();
    let objectives: Vec<Metric> = main.spec.objectives.clone();
    let mut metrics: Vec<Metric> = objectives.clone();
    for m in [
        Metric::MaxSuspensionTravel,
        Metric::MaxRoll,
        Metric::MaxPitch,
    ] {
        if !metrics.contains(&m) {
            metrics.push(m);
        }
    }
    let paper = &main.spec.paper;

    let _ = writeln!(out, "## Summary\n");
    let mut summary = String::new();
    for (road, vname) in &pairs {
        let algorithms = algorithms_of(vname, road);
        let drow = |d: &str| design_row(designs, vname, road, d);
        let (Some(b), Some(p)) = (drow("baseline"), paper_design.as_deref().and_then(drow)) else {
            continue;
        };
        let imps: Vec<(Metric, f64)> = objectives
            .iter()
            .map(|m| {
                (
                    *m,
                    crate::optim::select::improvement(
                        designs.f64(m.name()).unwrap()[b],
                        designs.f64(m.name()).unwrap()[p],
                    ),
                )
            })
            .collect();
        let all_better = imps.iter().all(|(_, v)| *v > 0.0);
        let _ = write!(
            summary,
            "- **{road}**: the paper's design improves on the baseline by {}; the paper reports {}. {}",
            imps.iter().map(|(m, v)| format!("{} {}", m.name(), pct(*v))).collect::<Vec<_>>().join(", "),
            objectives
                .iter()
                .filter_map(|m| paper.improvement.get(m.name()).map(|v| format!("{} {}", m.name(), pct(*v))))
                .collect::<Vec<_>>()
                .join(", "),
            if all_better {
                "Every index improves, as in the paper."
            } else {
                "Not every index improves: the paper's claim does not reproduce on this road."
            }
        );
        for a in &algorithms {
            let r = rows_where(
                sel,
                &[
                    ("variant", vname.as_str()),
                    ("road", road),
                    ("algorithm", a),
                ],
            );
            let parts: Vec<String> = objectives
                .iter()
                .map(|m| {
                    format!(
                        "{} {}",
                        m.name(),
                        pct(mean_sd(&values(sel, &format!("{}_improvement", m.name()), &r)).0)
                    )
                })
                .collect();
            let _ = write!(
                summary,
                " {}'s selected design (mean of {} seeds): {}.",
                pretty_algorithm(a),
                r.len(),
                parts.join(", ")
            );
        }
        summary.push('\n');
    }
    let _ = writeln!(out, "{summary}");
    let _ = writeln!(
        out,
        "Improvements are (baseline − design)/baseline, the paper's sign: positive is better.\n"
    );

    for (road, vname) in &pairs {
        let algorithms = algorithms_of(vname, road);
        let _ = writeln!(out, "## Table 1 — road `{road}` (variant `{vname}`)\n");
        let drow = |d: &str| design_row(designs, vname, road, d);
        let b = drow("baseline");
        let p = paper_design.as_deref().and_then(drow);
        let mut head = "| metric | baseline | paper's design | improvement".to_string();
        let mut rule = "|---|---:|---:|---:".to_string();
        for a in &algorithms {
            let _ = write!(
                head,
                " | {} selected (mean ± sd) | improvement",
                pretty_algorithm(a)
            );
            rule.push_str("|---:|---:");
        }
        head.push_str(" | paper: baseline | paper: optimised | paper: improvement |");
        rule.push_str("|---:|---:|---:|");
        let _ = writeln!(out, "{head}\n{rule}");
        for m in &metrics {
            let name = m.name();
            let get = |i: Option<usize>| {
                i.and_then(|i| designs.f64(name).map(|c| c[i]))
                    .unwrap_or(f64::NAN)
            };
            let (bv, pv) = (get(b), get(p));
            let mut line = format!(
                "| {name} [{}] | {} | {} | {}",
                m.unit(),
                sig(bv),
                sig(pv),
                pct(crate::optim::select::improvement(bv, pv))
            );
            for a in &algorithms {
                let r = rows_where(
                    sel,
                    &[
                        ("variant", vname.as_str()),
                        ("road", road),
                        ("algorithm", a),
                    ],
                );
                let (mv, sd) = mean_sd(&values(sel, name, &r));
                let (mi, si) = mean_sd(&values(sel, &format!("{name}_improvement"), &r));
                let _ = write!(
                    line,
                    " | {} ± {} | {} ± {:.1}",
                    sig(mv),
                    sig(sd),
                    pct(mi),
                    si
                );
            }
            let pb = paper
                .baseline
                .get(name)
                .map(|v| sig(*v))
                .unwrap_or_else(|| "–".into());
            let po = paper
                .optimized
                .get(name)
                .map(|v| sig(*v))
                .unwrap_or_else(|| "–".into());
            let pi = paper
                .improvement
                .get(name)
                .map(|v| pct(*v))
                .unwrap_or_else(|| "–".into());
            let _ = writeln!(out, "{line} | {pb} | {po} | {pi} |");
        }
        let feasible = |i: Option<usize>| {
            i.and_then(|i| designs.bool("feasible").map(|c| c[i]))
                .unwrap_or(false)
        };
        let _ = writeln!(
            out,
            "\nFeasible within the limits ({} m travel, {} rad roll, {} rad pitch): baseline {}, paper's design {}.\n",
            main.spec.constraints.max_suspension_travel,
            main.spec.constraints.max_roll,
            main.spec.constraints.max_pitch,
            if feasible(b) { "yes" } else { "no" },
            if feasible(p) { "yes" } else { "no" }
        );
    }

    let _ = writeln!(out, "## Selected designs against the paper's\n");
    let _ = writeln!(out, "Selection rule: `{}`. Mean ± sd over seeds; the paper's design is 27 800 / 32 150 N/m and 3 650 / 4 050 Ns/m.\n", serde_json::to_string(&main.spec.selection).unwrap_or_default().replace('"', ""));
    for v in &exp.variants {
        let vrows = rows_where(sel, &[("variant", &v.name)]);
        if vrows.is_empty() {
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
        for road in distinct(sel, "road", &vrows) {
            for a in distinct(sel, "algorithm", &vrows) {
                let r = rows_where(
                    sel,
                    &[("variant", &v.name), ("road", &road), ("algorithm", &a)],
                );
                let feas = sel
                    .bool("feasible")
                    .map(|c| r.iter().filter(|&&i| c[i]).count())
                    .unwrap_or(0);
                let cells: Vec<String> = vars
                    .iter()
                    .map(|n| {
                        let (m, s) = mean_sd(&values(sel, n, &r));
                        format!("{} ± {}", sig(m), sig(s))
                    })
                    .collect();
                let _ = writeln!(
                    out,
                    "| {} | {road} | {feas}/{} | {} |",
                    pretty_algorithm(&a),
                    r.len(),
                    cells.join(" | ")
                );
            }
        }
        if v.spec.grouping == crate::problems::Grouping::FrontRear {
            let _ = writeln!(out, "| *paper* | – | – | 27800 | 32150 | 3650 | 4050 |");
        }
        out.push('\n');
    }

    ablation_table(exp, res, &mut out);

    // Figures.
    let _ = writeln!(out, "## Figures\n");
    let fig = main
        .spec
        .report
        .road
        .as_ref()
        .and_then(|r| pairs.iter().find(|p| &p.0 == r))
        .or(pairs.first())
        .cloned();
    if let (Some(ts), Some((road, vname))) = (&res.timeseries, fig) {
        let mut labels = vec!["baseline".to_string()];
        labels.extend(paper_design.iter().cloned());
        labels.extend(
            algorithms_of(&vname, &road)
                .iter()
                .take(1)
                .map(|a| format!("{vname}/{a}")),
        );
        time_figures(ts, &road, &labels, main.spec.report.detail, dir, &mut out)?;
    }
    for (road, vname) in &pairs {
        pareto_figure(
            exp,
            res,
            vname,
            road,
            paper_design.as_deref(),
            dir,
            &mut out,
        )?;
        convergence_figure(res, vname, road, dir, &mut out)?;
    }
    ablation_figure(res, dir, &mut out)?;

    reading(exp, res, &pairs, paper_design.as_deref(), &mut out);
    Ok(out)
}

fn ablation_table(exp: &Experiment, res: &Results, out: &mut String) {
    let g = &res.generations;
    let _ = writeln!(out, "## Ablation\n");
    let _ = writeln!(out, "Final hypervolume of each run (baseline-normalised objectives, reference point {} per objective), over seeds.\n", exp.variants[0].spec.hypervolume_reference.as_ref().map(|r| format!("{r:?}")).unwrap_or_else(|| "1.5".into()));
    let _ = writeln!(out, "| variant | grouping | algorithm | road | seeds | hypervolume mean ± sd | best | evaluations per run | front size (mean) |");
    let _ = writeln!(out, "|---|---|---|---|---:|---:|---:|---:|---:|");
    let mut timing_lines = Vec::new();
    for (variant, grouping, algorithm, road, finals, evals) in final_hypervolumes(g) {
        let (m, s) = mean_sd(&finals);
        let best = finals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let fr = rows_where(
            &res.fronts,
            &[
                ("variant", &variant),
                ("algorithm", &algorithm),
                ("road", &road),
            ],
        );
        let _ = writeln!(
            out,
            "| {variant} | {grouping} | {} | {road} | {} | {} ± {} | {} | {evals} | {:.1} |",
            pretty_algorithm(&algorithm),
            finals.len(),
            sig(m),
            sig(s),
            sig(best),
            fr.len() as f64 / finals.len().max(1) as f64
        );
        let t: Vec<f64> = res
            .timings
            .iter()
            .filter(|t| t.variant == variant && t.algorithm == algorithm && t.road == road)
            .map(|t| t.wall_time_s)
            .collect();
        timing_lines.push(format!(
            "| {variant} | {} | {road} | {:.2} s, this run |",
            pretty_algorithm(&algorithm),
            mean_sd(&t).0
        ));
    }
    let _ = writeln!(out, "\nWall time per run (runs share the machine's cores, so these are wall, not CPU, seconds):\n");
    let _ = writeln!(
        out,
        "| variant | algorithm | road | mean wall time per run |\n|---|---|---|---:|"
    );
    for l in timing_lines {
        let _ = writeln!(out, "{l}");
    }
    out.push('\n');
}

/// A run's identity apart from its seed: (variant, grouping, algorithm, road).
type RunKey = (String, String, String, String);

/// One algorithm's convergence: its name, the median line and the min–max band.
type Curve = (String, Vec<(f64, f64)>, Vec<(f64, f64, f64)>);

/// Per (variant, grouping, algorithm, road): the final hypervolume of each seed
/// and the evaluations of one run.
pub fn final_hypervolumes(g: &Table) -> Vec<(String, String, String, String, Vec<f64>, i64)> {
    let mut order: Vec<RunKey> = Vec::new();
    // Per run key, per seed: (last generation, its hypervolume, its evaluations).
    let mut finals: BTreeMap<RunKey, BTreeMap<i64, (i64, f64, i64)>> = BTreeMap::new();
    let (Some(v), Some(gr), Some(a), Some(r), Some(seed), Some(gen), Some(hv), Some(ev)) = (
        g.str("variant"),
        g.str("grouping"),
        g.str("algorithm"),
        g.str("road"),
        g.i64("seed"),
        g.i64("generation"),
        g.f64("hypervolume"),
        g.i64("evaluations"),
    ) else {
        return Vec::new();
    };
    for i in 0..g.height() {
        let key = (v[i].clone(), gr[i].clone(), a[i].clone(), r[i].clone());
        if !order.contains(&key) {
            order.push(key.clone());
        }
        let e = finals
            .entry(key)
            .or_default()
            .entry(seed[i])
            .or_insert((-1, 0.0, 0));
        if gen[i] > e.0 {
            *e = (gen[i], hv[i], ev[i]);
        }
    }
    order
        .into_iter()
        .map(|k| {
            let f = &finals[&k];
            let hvs = f.values().map(|x| x.1).collect();
            let ev = f.values().next().map(|x| x.2).unwrap_or(0);
            (k.0, k.1, k.2, k.3, hvs, ev)
        })
        .collect()
}

fn series(ts: &Table, rows: &[usize], col: &str) -> Vec<(f64, f64)> {
    let (t, y) = (ts.f64("t").unwrap_or(&[]), ts.f64(col).unwrap_or(&[]));
    rows.iter().map(|&i| (t[i], y[i])).collect()
}

fn label_of(l: &str) -> String {
    match l.split_once('/') {
        Some((v, a)) => format!("{} selected ({v})", pretty_algorithm(a)),
        None if l == "baseline" => "baseline".into(),
        None => format!("{l} (published)"),
    }
}

fn to_lines(data: &[(String, Vec<(f64, f64)>)]) -> Vec<Line<'_>> {
    data.iter()
        .map(|(l, p)| Line {
            label: label_of(l),
            color: color_of(l),
            points: p,
            faint: l == "baseline",
        })
        .collect()
}

fn time_figures(
    ts: &Table,
    road: &str,
    labels: &[String],
    detail: Option<[f64; 2]>,
    dir: &Path,
    out: &mut String,
) -> Result<()> {
    let rows: Vec<(String, Vec<usize>)> = labels
        .iter()
        .map(|l| (l.clone(), rows_where(ts, &[("road", road), ("design", l)])))
        .filter(|(_, r)| !r.is_empty())
        .collect();
    if rows.is_empty() {
        return Ok(());
    }
    let base = &rows[0].1;
    let lines = |col: &str| -> Vec<(String, Vec<(f64, f64)>)> {
        rows.iter()
            .map(|(l, r)| (l.clone(), series(ts, r, col)))
            .collect()
    };
    // Fig. 3: road and chassis displacement.
    let road_fl = series(ts, base, "road_1");
    let road_fr = series(ts, base, "road_2");
    let heave = lines("heave");
    let f3 = dir.join("fig3_road_heave.png");
    figures::stacked(
        &f3,
        &format!("Fig. 3 — road profile and chassis displacement (road {road})"),
        &[
            Panel {
                title: "road height under the front wheels".into(),
                x_label: "time [s]".into(),
                y_label: "height [m]".into(),
                lines: vec![
                    Line {
                        label: "front left".into(),
                        color: palette::ROAD,
                        points: &road_fl,
                        faint: false,
                    },
                    Line {
                        label: "front right".into(),
                        color: palette::OTHERS[0],
                        points: &road_fr,
                        faint: true,
                    },
                ],
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: "chassis displacement x_c".into(),
                x_label: "time [s]".into(),
                y_label: "x_c [m]".into(),
                lines: to_lines(&heave),
                x_range: None,
                bands: vec![],
            },
        ],
    )?;
    // Fig. 4: body acceleration.
    let accel = lines("accel");
    let window = detail.map(|d| (d[0], d[1])).unwrap_or_else(|| {
        let tire = series(ts, base, "tire_deflection_1");
        let peak = tire
            .iter()
            .fold((0.0, 0.0f64), |a, p| {
                if p.1.abs() > a.1 {
                    (p.0, p.1.abs())
                } else {
                    a
                }
            })
            .0;
        (peak - 0.75, peak + 1.5)
    });
    let f4 = dir.join("fig4_accel.png");
    figures::stacked(
        &f4,
        &format!("Fig. 4 — chassis vertical acceleration, a measure of ride comfort (road {road})"),
        &[
            Panel {
                title: "whole run".into(),
                x_label: "time [s]".into(),
                y_label: "ẍ_c [m/s²]".into(),
                lines: to_lines(&accel),
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: format!("detail, {:.2}–{:.2} s", window.0, window.1),
                x_label: "time [s]".into(),
                y_label: "ẍ_c [m/s²]".into(),
                lines: to_lines(&accel),
                x_range: Some(window),
                bands: vec![],
            },
        ],
    )?;
    // Fig. 5: tire deflection with an enlarged detail.
    let tire = lines("tire_deflection_1");
    let f5 = dir.join("fig5_tire.png");
    figures::stacked(
        &f5,
        &format!("Fig. 5 — tire deflection at the front-left wheel, a measure of road holding (road {road})"),
        &[
            Panel { title: "whole run".into(), x_label: "time [s]".into(), y_label: "x_w1 − x_r1 [m]".into(), lines: to_lines(&tire), x_range: None, bands: vec![] },
            Panel { title: format!("enlarged detail, {:.2}–{:.2} s", window.0, window.1), x_label: "time [s]".into(), y_label: "x_w1 − x_r1 [m]".into(), lines: to_lines(&tire), x_range: Some(window), bands: vec![] },
        ],
    )?;
    let pitch = lines("pitch");
    let roll = lines("roll");
    let fa = dir.join("attitude.png");
    figures::stacked(
        &fa,
        &format!("Body attitude — pitch θy and roll θx (road {road})"),
        &[
            Panel {
                title: "pitch θy".into(),
                x_label: "time [s]".into(),
                y_label: "θy [rad]".into(),
                lines: to_lines(&pitch),
                x_range: None,
                bands: vec![],
            },
            Panel {
                title: "roll θx".into(),
                x_label: "time [s]".into(),
                y_label: "θx [rad]".into(),
                lines: to_lines(&roll),
                x_range: None,
                bands: vec![],
            },
        ],
    )?;
    let _ = writeln!(out, "Time histories on road `{road}`: the baseline, the paper's published design and NSGA-II's selected design (the median seed by the balanced score).\n");
    for (f, cap) in [
        (
            "fig3_road_heave.png",
            "Fig. 3: road profile and chassis displacement",
        ),
        ("fig4_accel.png", "Fig. 4: chassis vertical acceleration"),
        (
            "fig5_tire.png",
            "Fig. 5: tire deflection, with an enlarged detail",
        ),
        ("attitude.png", "Pitch and roll"),
    ] {
        let _ = writeln!(out, "![{cap}]({f})\n");
    }
    Ok(())
}

fn pareto_figure(
    exp: &Experiment,
    res: &Results,
    variant: &str,
    road: &str,
    paper_design: Option<&str>,
    dir: &Path,
    out: &mut String,
) -> Result<()> {
    let main = &exp.variants[0];
    let names: Vec<String> = main
        .spec
        .objectives
        .iter()
        .map(|m| format!("{} [{}]", m.name(), m.unit()))
        .collect();
    if names.len() < 2 {
        return Ok(());
    }
    let cols: Vec<&str> = main.spec.objectives.iter().map(|m| m.name()).collect();
    let pts = |t: &Table, rows: &[usize]| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|&i| {
                cols.iter()
                    .map(|c| t.f64(c).map(|v| v[i]).unwrap_or(f64::NAN))
                    .collect()
            })
            .collect()
    };
    let mut sets = Vec::new();
    for a in distinct(
        &res.fronts,
        "algorithm",
        &rows_where(&res.fronts, &[("variant", variant), ("road", road)]),
    ) {
        let r = rows_where(
            &res.fronts,
            &[("variant", variant), ("road", road), ("algorithm", &a)],
        );
        let r: Vec<usize> = r
            .into_iter()
            .filter(|&i| res.fronts.bool("feasible").is_some_and(|f| f[i]))
            .collect();
        sets.push(Points {
            label: format!("{} fronts (all seeds)", pretty_algorithm(&a)),
            color: color_of(&a),
            marker: marker_of(&a),
            points: pts(&res.fronts, &r),
        });
    }
    if let Some(d) = &res.designs {
        for (name, marker, color) in [("baseline", Marker::Cross, palette::BASELINE)]
            .into_iter()
            .chain(paper_design.map(|p| (p, Marker::Ring, palette::PAPER)))
        {
            let r = rows_where(d, &[("variant", variant), ("road", road), ("design", name)]);
            sets.push(Points {
                label: if name == "baseline" {
                    "baseline".into()
                } else {
                    format!("{name} (published)")
                },
                color,
                marker,
                points: pts(d, &r),
            });
        }
    }
    let r = rows_where(
        &res.selected,
        &[("variant", variant), ("road", road), ("algorithm", "nsga2")],
    );
    sets.push(Points {
        label: "NSGA-II selected (per seed)".into(),
        color: palette::SELECTED,
        marker: Marker::Square,
        points: pts(&res.selected, &r),
    });
    let file = format!("pareto_{road}.png");
    figures::pairwise(
        &dir.join(&file),
        &format!("Pareto fronts, pairwise projections (road {road})"),
        &names,
        &sets,
        None,
    )?;
    let _ = writeln!(out, "![Pareto fronts on {road}]({file})\n");
    Ok(())
}

fn convergence_figure(
    res: &Results,
    variant: &str,
    road: &str,
    dir: &Path,
    out: &mut String,
) -> Result<()> {
    let g = &res.generations;
    let rows = rows_where(g, &[("variant", variant), ("road", road)]);
    let algs = distinct(g, "algorithm", &rows);
    let mut data: Vec<Curve> = Vec::new();
    for a in &algs {
        let r = rows_where(g, &[("variant", variant), ("road", road), ("algorithm", a)]);
        let mut by_eval: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
        if let (Some(ev), Some(hv)) = (g.i64("evaluations"), g.f64("hypervolume")) {
            for &i in &r {
                by_eval.entry(ev[i]).or_default().push(hv[i]);
            }
        }
        let mut median = Vec::new();
        let mut band = Vec::new();
        for (e, mut v) in by_eval {
            v.sort_by(f64::total_cmp);
            median.push((e as f64, v[v.len() / 2]));
            band.push((e as f64, v[0], v[v.len() - 1]));
        }
        data.push((a.clone(), median, band));
    }
    let file = format!("convergence_{road}.png");
    figures::stacked(
        &dir.join(&file),
        &format!("Convergence — hypervolume against evaluations (road {road}, variant {variant})"),
        &[Panel {
            title: "median over seeds, shaded: range".into(),
            x_label: "evaluations".into(),
            y_label: "hypervolume (baseline-normalised)".into(),
            lines: data
                .iter()
                .map(|(a, m, _)| Line {
                    label: pretty_algorithm(a).into(),
                    color: color_of(a),
                    points: m,
                    faint: false,
                })
                .collect(),
            x_range: None,
            bands: data
                .iter()
                .map(|(a, _, b)| (color_of(a), b.clone()))
                .collect(),
        }],
    )?;
    let _ = writeln!(out, "![Convergence on {road}]({file})\n");
    Ok(())
}

fn ablation_figure(res: &Results, dir: &Path, out: &mut String) -> Result<()> {
    let cats: Vec<(String, plotters::style::RGBColor, Vec<f64>)> =
        final_hypervolumes(&res.generations)
            .into_iter()
            .map(|(v, _, a, r, hv, _)| {
                (
                    format!("{v} · {} · {r}", pretty_algorithm(&a)),
                    color_of(&a),
                    hv,
                )
            })
            .collect();
    figures::strips(
        &dir.join("ablation.png"),
        "Ablation — final hypervolume per variant and algorithm (dots: seeds, bar: mean)",
        "hypervolume",
        &cats,
    )?;
    let _ = writeln!(
        out,
        "![Ablation: final hypervolume per variant and algorithm](ablation.png)\n"
    );
    Ok(())
}

fn reading(
    exp: &Experiment,
    res: &Results,
    pairs: &[(String, String)],
    paper_design: Option<&str>,
    out: &mut String,
) {
    let main = &exp.variants[0];
    let _ = writeln!(out, "## Reading\n");
    let designs = res.designs.as_ref();
    let mut reproduces = Vec::new();
    let mut fails = Vec::new();
    if let (Some(d), Some(p)) = (designs, paper_design) {
        for (road, vname) in pairs {
            if let (Some(b), Some(q)) = (
                design_row(d, vname, road, "baseline"),
                design_row(d, vname, road, p),
            ) {
                let j1 = d
                    .f64("J1")
                    .map(|c| crate::optim::select::improvement(c[b], c[q]))
                    .unwrap_or(f64::NAN);
                if main
                    .spec
                    .objectives
                    .iter()
                    .all(|m| d.f64(m.name()).is_some_and(|c| c[q] < c[b]))
                {
                    reproduces.push(format!("`{road}` (J1 {})", pct(j1)));
                } else {
                    fails.push(format!("`{road}` (J1 {})", pct(j1)));
                }
            }
        }
    }
    if !reproduces.is_empty() {
        let _ = writeln!(
            out,
            "- The paper's published design improves every index over the baseline on {}.",
            reproduces.join(", ")
        );
    }
    if !fails.is_empty() {
        let _ = writeln!(
            out,
            "- The paper's design does not improve every index on {}: its dampers (3 650 / 4 050 Ns/m against 1 500) are far firmer, and on a road with broad-band content above the body's resonance a firmer damper passes more of it to the body, so ride comfort J1 gets worse, not 19.7 % better.",
            fails.join(", ")
        );
    }
    let hv = final_hypervolumes(&res.generations);
    for (road, vname) in pairs {
        let get = |a: &str| {
            hv.iter()
                .find(|h| &h.0 == vname && h.2 == a && &h.3 == road)
                .map(|h| mean_sd(&h.4).0)
        };
        if let (Some(n), Some(w)) = (get("nsga2"), get("weighted_sum_ga")) {
            let _ = writeln!(
                out,
                "- On `{road}` NSGA-II's fronts reach a mean hypervolume of {} against {} for the weighted-sum GA at the same number of evaluations ({}).",
                sig(n),
                sig(w),
                if n > w { "NSGA-II covers more of the trade-off" } else { "the weighted sum does as well here" }
            );
        }
    }
    let _ = writeln!(out, "- The balanced selection picks, from each front, the feasible design whose worst improvement over the baseline is largest: the paper's \"balanced improvement across all objectives\". Where that worst improvement is negative, no design on the front improves every index at once.");
    let _ = writeln!(out, "\n### How the paper's ambiguities were resolved\n");
    let _ = writeln!(out, "- **J1** is printed as the RMS of ẋ_c but named chassis acceleration and given in m/s²: this tool uses the body's vertical acceleration ẍ_c.");
    let _ = writeln!(out, "- **The constraints' angle names are swapped** in the paper (\"pitch |θx|\", \"roll |θy|\", while θx is roll and θy pitch everywhere else): `max_roll` is max |θx|, `max_pitch` is max |θy|. Both limits are 0.1 rad, so the swap cannot change a result.");
    let _ = writeln!(out, "- **The road** is described only as \"random broad-band excitation followed by a single road bump, 15 s\": the spec states the road set used (see `roads:` in `{}`), with the rear wheels seeing the front profile (a + b)/v later, as the paper says.", exp.path.display());
    let _ = writeln!(out, "- **J2** sums the squared tire deflections of the four wheels inside the root, as printed (not their mean).");
    let _ = writeln!(out, "- **Start and gravity**: the car starts at rest in static equilibrium with all states 0; gravity is left out, as in the paper's equations.");
    let _ = writeln!(out, "- **\"A balanced weighting of three objectives\"**: NSGA-II has no weights; the balance enters only in choosing one design from the front (the selection rule above).");
}

fn benchmark_report(exp: &Experiment, res: &Results, dir: &Path) -> Result<String> {
    let mut out = String::new();
    header(exp, res, &mut out);
    let _ = writeln!(out, "## Fronts against the true fronts\n");
    let _ = writeln!(
        out,
        "| variant | problem | algorithm | seeds | hypervolume mean ± sd | true front | IGD mean |"
    );
    let _ = writeln!(out, "|---|---|---|---:|---:|---:|---:|");
    let hv = final_hypervolumes(&res.generations);
    let mut figs = Vec::new();
    for v in &exp.variants {
        let Some(b) = crate::runner::benchmark_of(v) else {
            continue;
        };
        let tf = b.true_front(if b.n_obj > 2 { 400 } else { 500 });
        let hv_true = b.true_hypervolume();
        let cols: Vec<String> = (1..=b.n_obj).map(|k| format!("f{k}")).collect();
        let mut sets = Vec::new();
        for a in distinct(
            &res.fronts,
            "algorithm",
            &rows_where(&res.fronts, &[("variant", &v.name)]),
        ) {
            let rows = rows_where(&res.fronts, &[("variant", &v.name), ("algorithm", &a)]);
            let mut igds = Vec::new();
            if let Some(seeds) = res.fronts.i64("seed") {
                let mut ss: Vec<i64> = rows.iter().map(|&i| seeds[i]).collect();
                ss.dedup();
                for s in ss {
                    let pts: Vec<Vec<f64>> = rows
                        .iter()
                        .filter(|&&i| seeds[i] == s)
                        .map(|&i| cols.iter().map(|c| res.fronts.f64(c).unwrap()[i]).collect())
                        .collect();
                    igds.push(crate::optim::pareto::igd(&pts, &tf));
                }
            }
            let h = hv
                .iter()
                .find(|h| h.0 == v.name && h.2 == a)
                .map(|h| h.4.clone())
                .unwrap_or_default();
            let (m, s) = mean_sd(&h);
            let _ = writeln!(
                out,
                "| {} | {:?} | {} | {} | {} ± {} | {} | {} |",
                v.name,
                b.kind,
                pretty_algorithm(&a),
                h.len(),
                sig(m),
                sig(s),
                sig(hv_true),
                sig(mean_sd(&igds).0)
            );
            let first_seed = res
                .fronts
                .i64("seed")
                .and_then(|s| rows.first().map(|&i| s[i]));
            let pts: Vec<Vec<f64>> = rows
                .iter()
                .filter(|&&i| Some(res.fronts.i64("seed").unwrap()[i]) == first_seed)
                .map(|&i| cols.iter().map(|c| res.fronts.f64(c).unwrap()[i]).collect())
                .collect();
            sets.push(Points {
                label: format!("{} (first seed)", pretty_algorithm(&a)),
                color: color_of(&a),
                marker: marker_of(&a),
                points: pts,
            });
        }
        let file = format!("front_{}.png", v.name);
        figures::pairwise(
            &dir.join(&file),
            &format!("{:?}: final fronts against the true front", b.kind),
            &cols,
            &sets,
            Some(&tf),
        )?;
        figs.push(file);
        convergence_figure(res, &v.name, "none", dir, &mut String::new())?;
        let conv = format!("convergence_{}.png", v.name);
        std::fs::rename(dir.join("convergence_none.png"), dir.join(&conv))
            .map_err(|e| Error::io(dir.join(&conv), e))?;
        figs.push(conv);
    }
    let _ = writeln!(out, "\nHypervolumes use the reference point 1.1 in every objective; the true front's value is analytic for DTLZ2 and integrated along the front for ZDT.\n");
    ablation_table(exp, res, &mut out);
    let _ = writeln!(out, "## Figures\n");
    for f in figs {
        let _ = writeln!(out, "![{f}]({f})\n");
    }
    ablation_figure(res, dir, &mut out)?;
    Ok(out)
}
