//! The time-history figures (the paper's Figs. 3–5 and the body attitude) on
//! the road set the report shows.

use std::path::Path;

use super::super::plot::{self, Line, Panel};
use super::Figure;
use crate::analysis::figures::{Look, ShownTrace, TimeHistories};
use crate::analysis::Study;
use crate::error::Result;
use crate::model::simulate::Trace;
use crate::style::{palette, Rgb};

/// Lines of a panel, one per shown design, borrowing their points.
fn to_lines<'a>(data: &'a [(&ShownTrace, Vec<(f64, f64)>)]) -> Vec<Line<'a>> {
    data.iter()
        .map(|(s, p)| Line {
            label: s.legend.clone(),
            color: color(s.look),
            points: p.as_slice(),
            faint: s.look == Look::Baseline,
        })
        .collect()
}

/// The colour of a look in the time histories.
fn color(look: Look) -> Rgb {
    match look {
        Look::Baseline => palette::BASELINE,
        Look::Published => palette::PUBLISHED,
        Look::Named => palette::OTHERS[0],
        Look::Selected(a) => a.identity().color,
    }
}

/// Draws the time-history figures (Figs. 3–5 and attitude) the analysis laid
/// out; returns the sentence that says what they show and the figures.
pub fn time_histories(
    study: &Study,
    h: &TimeHistories,
    dir: &Path,
) -> Result<Option<(String, Vec<Figure>)>> {
    let Some(base) = h.shown.first() else {
        return Ok(None);
    };
    let road = &h.road;
    let series = |f: &dyn Fn(&Trace) -> &[f64]| -> Vec<(&ShownTrace, Vec<(f64, f64)>)> {
        h.shown
            .iter()
            .map(|s| {
                let y = f(&s.trace);
                (
                    s,
                    s.trace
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
    let heave = series(&|r| &r.heave);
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
    let window = h.window;
    let accel = series(&|r| &r.accel);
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
    let tire = series(&|r| &r.tire_deflection[0]);
    // Where the wheel would leave the road: the static deflection, across the run.
    let lift: Vec<(f64, f64)> = match (h.lift_off_deflection, t.time.first(), t.time.last()) {
        // Its ends, and the detail window's, so the detail draws it too.
        (Some(d), Some(&t0), Some(&t1)) => {
            let mut at = vec![t0, window.0.clamp(t0, t1), window.1.clamp(t0, t1), t1];
            at.dedup();
            at.into_iter().map(|t| (t, d)).collect()
        }
        _ => Vec::new(),
    };
    let tire_lines = || {
        let mut lines = to_lines(&tire);
        if !lift.is_empty() {
            lines.push(Line {
                label: "static deflection: the wheel leaves the road above it".into(),
                color: palette::ROAD,
                points: &lift,
                faint: true,
            });
        }
        lines
    };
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
                lines: tire_lines(),
                axes: plot::Axes::Linear(None),
                bands: vec![],
            },
            Panel {
                title: format!("enlarged detail, {:.2}–{:.2} s", window.0, window.1),
                x_label: "time [s]".into(),
                y_label: "x_w1 − x_r1 [m]".into(),
                lines: tire_lines(),
                axes: plot::Axes::Linear(Some(window)),
                bands: vec![],
            },
        ],
    )?;

    // Body attitude.
    let pitch = series(&|r| &r.pitch);
    let roll = series(&|r| &r.roll);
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

    let sentence = h.sentence.clone();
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
