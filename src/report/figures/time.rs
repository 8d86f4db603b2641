//! The time-history figures (the paper's Figs. 3–5 and the body attitude) on
//! the road set the report shows.

use std::path::Path;

use super::super::plot::{self, Line, Panel};
use super::Figure;
use crate::algorithms::AlgorithmKind;
use crate::analysis::figures::detail_window;
use crate::analysis::Study;
use crate::error::Result;
use crate::results::{DesignId, Results, TraceRecord};
use crate::style::{palette, Rgb};

/// Lines of a panel, one per shown design, borrowing their points.
fn to_lines<'a>(data: &'a [(&Shown, Vec<(f64, f64)>)]) -> Vec<Line<'a>> {
    data.iter()
        .map(|(s, p)| Line {
            label: s.legend.clone(),
            color: s.color,
            points: p.as_slice(),
            faint: s.id.is_baseline(),
        })
        .collect()
}

/// What the time-history figures show: the designs' trace labels with their
/// legend text and colour.
struct Shown {
    id: DesignId,
    legend: String,
    color: Rgb,
}

/// The time-history figures (Figs. 3–5 and attitude) on one road set: the
/// baseline, the published design and the first algorithm's selected design of
/// the median seed. Returns the figures and a sentence saying what they show.
pub fn time_histories(
    res: &Results,
    study: &Study,
    road: &str,
    variant: &str,
    algorithms: &[AlgorithmKind],
    detail: Option<[f64; 2]>,
    dir: &Path,
) -> Result<Option<(String, Vec<Figure>)>> {
    let mut shown = vec![Shown {
        id: DesignId::Baseline,
        legend: DesignId::Baseline.to_string(),
        color: palette::BASELINE,
    }];
    if let Some(p) = &study.published {
        shown.push(Shown {
            id: DesignId::Named(p.name.clone()),
            legend: format!("{} (published)", p.name),
            color: palette::PUBLISHED,
        });
    }
    // Every other named design the results traced on this road.
    for t in res.timeseries.iter().filter(|t| t.road == road) {
        let is_published = study
            .published
            .as_ref()
            .is_some_and(|p| t.design.named() == Some(&p.name));
        if t.design.named().is_some() && !is_published && !shown.iter().any(|s| s.id == t.design) {
            shown.push(Shown {
                id: t.design.clone(),
                legend: t.design.to_string(),
                color: super::design_color(study, &t.design),
            });
        }
    }
    if let Some(a) = algorithms.first() {
        shown.push(Shown {
            id: DesignId::representative(variant, *a),
            legend: format!("{} selected ({variant})", a.label()),
            color: a.identity().color,
        });
    }
    let traces: Vec<(&Shown, &TraceRecord)> = shown
        .iter()
        .filter_map(|s| res.trace(road, &s.id).map(|t| (s, t)))
        .collect();
    let Some((_, base)) = traces.first() else {
        return Ok(None);
    };
    let series = |f: &dyn Fn(&TraceRecord) -> &[f64]| -> Vec<(&Shown, Vec<(f64, f64)>)> {
        traces
            .iter()
            .map(|(s, t)| {
                let y = f(t);
                (
                    *s,
                    t.trace
                        .time
                        .iter()
                        .copied()
                        .zip(y.iter().copied())
                        .collect(),
                )
            })
            .collect()
    };
    let t = &base.trace;
    let time_of =
        |y: &[f64]| -> Vec<(f64, f64)> { t.time.iter().copied().zip(y.iter().copied()).collect() };

    // Fig. 3: road and chassis displacement.
    let road_fl = time_of(&t.road[0]);
    let road_fr = time_of(&t.road[1]);
    let heave = series(&|r| &r.trace.heave);
    plot::stacked(
        &dir.join(Figure::RoadHeave.file()),
        &title(
            study,
            3,
            &format!("road profile and chassis displacement (road {road})"),
        ),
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
                        color: palette::OTHERS[1],
                        points: &road_fr,
                        faint: true,
                    },
                ],
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
            Panel {
                title: "chassis displacement x_c".into(),
                x_label: "time [s]".into(),
                y_label: "x_c [m]".into(),
                lines: to_lines(&heave),
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
        ],
    )?;

    // Fig. 4: body acceleration, whole run and a detail around the baseline's
    // largest front-left tire deflection.
    let window = detail_window(base, detail);
    let accel = series(&|r| &r.trace.accel);
    plot::stacked(
        &dir.join(Figure::Accel.file()),
        &title(
            study,
            4,
            &format!("chassis vertical acceleration, a measure of ride comfort (road {road})"),
        ),
        &[
            Panel {
                title: "whole run".into(),
                x_label: "time [s]".into(),
                y_label: "ẍ_c [m/s²]".into(),
                lines: to_lines(&accel),
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
            Panel {
                title: format!("detail, {:.2}–{:.2} s", window.0, window.1),
                x_label: "time [s]".into(),
                y_label: "ẍ_c [m/s²]".into(),
                lines: to_lines(&accel),
                axes: plot::Axes::Linear(Some(window)),
                bands: vec![],
            },
        ],
    )?;

    // Fig. 5: tire deflection with an enlarged detail.
    let tire = series(&|r| &r.trace.tire_deflection[0]);
    plot::stacked(
        &dir.join(Figure::Tire.file()),
        &title(
            study,
            5,
            &format!(
                "tire deflection at the front-left wheel, a measure of road holding (road {road})"
            ),
        ),
        &[
            Panel {
                title: "whole run".into(),
                x_label: "time [s]".into(),
                y_label: "x_w1 − x_r1 [m]".into(),
                lines: to_lines(&tire),
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
            Panel {
                title: format!("enlarged detail, {:.2}–{:.2} s", window.0, window.1),
                x_label: "time [s]".into(),
                y_label: "x_w1 − x_r1 [m]".into(),
                lines: to_lines(&tire),
                axes: plot::Axes::Linear(Some(window)),
                bands: vec![],
            },
        ],
    )?;

    // Body attitude.
    let pitch = series(&|r| &r.trace.pitch);
    let roll = series(&|r| &r.trace.roll);
    plot::stacked(
        &dir.join(Figure::Attitude.file()),
        &format!("Body attitude — pitch θy and roll θx (road {road})"),
        &[
            Panel {
                title: "pitch θy".into(),
                x_label: "time [s]".into(),
                y_label: "θy [rad]".into(),
                lines: to_lines(&pitch),
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
            Panel {
                title: "roll θx".into(),
                x_label: "time [s]".into(),
                y_label: "θx [rad]".into(),
                lines: to_lines(&roll),
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
        ],
    )?;

    let mut what: Vec<String> = vec!["the baseline".into()];
    if traces.iter().any(|(s, _)| s.color == palette::PUBLISHED) {
        what.push("the paper's published design".into());
    }
    if let Some(a) = algorithms.first() {
        if traces.len() > what.len() {
            what.push(format!(
                "{}'s selected design (the median seed by the balanced score)",
                a.label()
            ));
        }
    }
    let sentence = format!(
        "Time histories on road `{road}`: {}.",
        match what.len() {
            1 => what[0].clone(),
            _ => format!(
                "{} and {}",
                what[..what.len() - 1].join(", "),
                what[what.len() - 1]
            ),
        }
    );
    Ok(Some((
        sentence,
        vec![
            Figure::RoadHeave,
            Figure::Accel,
            Figure::Tire,
            Figure::Attitude,
        ],
    )))
}

/// A time-history title: the paper's figure number first where the spec
/// reproduces the paper, else the text with a capital (another car's report
/// has no paper to number after).
fn title(study: &Study, n: u8, text: &str) -> String {
    if study.paper.is_some() {
        return format!("Fig. {n} — {text}");
    }
    let mut c = text.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}
