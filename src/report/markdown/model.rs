//! The model section: frequency responses, cumulative RMS and the speed × class
//! map, what the linear model says without a road sample.

use super::super::doc::{Doc, Table};
use super::super::figures::Figure;
use super::super::format::{pct, sig3};
use super::Figures;
use crate::analysis::Study;

/// Each model design per axle, from quarter-car models (each corner's share
/// of the body on its spring, the tyre in series), with the spec's
/// `targets:` where it gives them.
fn axles_table(study: &Study, doc: &mut Doc) {
    let targets = study.modes.iter().any(|d| !d.missed.is_empty()) || study.targets;
    doc.paragraph(format!(
        "Per axle, front / rear, from quarter-car models (each corner's share of the body on its spring, the tyre in series): the ride frequency, the rear's over the front's (flat-ride practice keeps the rear 10–20 % higher), the damping ratio c / 2√(k·m) of the corner on its spring, and the front axle's share of the roll stiffness (its springs at their lateral arms). Rates are at the wheel: the design's spring and damper rates times the axle's motion ratio squared (`vehicle.motion_ratio`, 1 by default). Textbook ranges for these are guides, not laws{}.",
        if targets { "; the last column checks the spec's `targets:`" } else { "" }
    ));
    let mut table = Table::new()
        .text("design")
        .number("ride frequency [Hz]")
        .number("rear / front")
        .number("damping ratio")
        .number("front roll stiffness share");
    if targets {
        table = table.text("targets");
    }
    for d in &study.modes {
        let a = &d.axles;
        let mut row = vec![
            d.design.to_string(),
            format!("{:.2} / {:.2}", a.ride_frequency[0], a.ride_frequency[1]),
            format!("{:.2}", a.frequency_ratio),
            format!("{:.2} / {:.2}", a.damping_ratio[0], a.damping_ratio[1]),
            format!("{:.0} %", 100.0 * a.roll_share[0]),
        ];
        if targets {
            row.push(if d.missed.is_empty() {
                "all met".into()
            } else {
                format!("missed: {}", d.missed.join("; "))
            });
        }
        table.row(row);
    }
    doc.table(table);
}

/// The road set the model section's per-design tables are on (the
/// report's time-history road set), where the results have the designs there.
fn shown_road(study: &Study) -> Option<String> {
    study
        .modes
        .iter()
        .find_map(|d| d.margins.as_ref().map(|m| m.road.clone()))
}

/// ISO 2631-1 comfort at each seat of each model design on the report's road
/// set, with the method the standard asks for by the crest factor.
fn seats_table(study: &Study, doc: &mut Doc) {
    let rows: Vec<_> = study
        .modes
        .iter()
        .flat_map(|d| d.seats.iter().map(move |s| (d, s)))
        .collect();
    let Some(road) = shown_road(study).filter(|_| !rows.is_empty()) else {
        return;
    };
    doc.heading(3, "At the seats");
    doc.paragraph(format!(
        "ISO 2631-1 at each seat of `vehicle.seats` on `{road}`, a point on the body that moves x_c − y·θx − x·θy (for a seat with its own mass, that mass on its cushion): the RMS vertical acceleration, its Wk-weighted RMS with the standard's comfort reaction (Annex C), the vibration dose value of the weighted acceleration and its crest factor. The standard's basic RMS method holds at a crest factor of 9 or below; above it the VDV is the measure to use (the last column says which)."
    ));
    let mut table = Table::new()
        .text("design")
        .text("seat")
        .number("RMS [m/s²]")
        .number("Wk-weighted RMS [m/s²]")
        .text("ISO 2631-1 comfort")
        .number("VDV [m/s^1.75]")
        .number("crest factor")
        .text("method");
    for (d, (name, c)) in rows {
        table.row(vec![
            d.design.to_string(),
            name.clone(),
            sig3(c.accel),
            sig3(c.wk),
            crate::analysis::engineering::comfort_band(c.wk).to_string(),
            sig3(c.vdv),
            format!("{:.1}", c.crest_factor),
            if c.crest_factor <= 9.0 {
                "basic RMS"
            } else {
                "VDV (crest factor above 9)"
            }
            .to_string(),
        ]);
    }
    doc.table(table);
}

/// What each model design's tyres and travel do on the report's road set,
/// about its design position under gravity, and where a wheel leaves the
/// road (the linear tyre pulls on it there, and the model does not hold,
/// unless the tyres are one-sided).
fn tyres_table(study: &Study, doc: &mut Doc) {
    let rows: Vec<_> = study
        .modes
        .iter()
        .filter_map(|d| d.tyres.as_ref().map(|t| (d, t)))
        .collect();
    let Some(road) = shown_road(study).filter(|_| !rows.is_empty()) else {
        return;
    };
    doc.heading(3, "The tyres on the road");
    doc.paragraph(format!(
        "The tyres on `{road}`, about each design's static position under gravity (g = 9.81 m/s², solved from the model's stiffness matrix; the response is simulated about it, so J1–J3 do not depend on it): each tyre's static load, the dynamic load coefficient (the largest over the wheels of the RMS dynamic tyre force over the static load), the share of the run at which a tyre's deflection exceeds its static deflection, so that a real wheel would leave the road (the longest such time with its wheel), and the largest compression and extension of a suspension from the static position."
    ));
    let mut table = Table::new()
        .text("design")
        .number("static tyre load front / rear [N]")
        .number("DLC")
        .number("wheel off the road [% of the run]")
        .text("longest")
        .number("bump travel [mm]")
        .number("rebound travel [mm]");
    let wheels = crate::model::statics::WHEELS;
    for (d, t) in &rows {
        let longest = match t.longest_lift_off {
            Some((w, at, lasts)) => {
                format!("{} for {:.0} ms at {:.1} s", wheels[w], 1e3 * lasts, at)
            }
            None => "–".into(),
        };
        table.row(vec![
            d.design.to_string(),
            format!(
                "{:.0} / {:.0}",
                d.position.tyre_load[0], d.position.tyre_load[2]
            ),
            format!("{:.2}", t.dlc),
            format!("{:.2} %", 100.0 * t.lift_off),
            longest,
            format!("{:.0}", 1e3 * t.max_bump_travel),
            format!("{:.0}", 1e3 * t.max_rebound_travel),
        ]);
    }
    doc.table(table);
    let lifting = rows.iter().filter(|(_, t)| t.lift_off > 0.0).count();
    if lifting > 0 {
        doc.paragraph(format!(
            "{} a wheel off `{road}`. {}",
            if lifting == rows.len() {
                format!("Every one of the {} designs lifts", rows.len())
            } else {
                format!(
                    "{lifting} of the {} designs {}",
                    rows.len(),
                    if lifting == 1 { "lifts" } else { "lift" }
                )
            },
            if study.one_sided {
                "The tyres are one-sided (`vehicle.tyres.contact`): there the wheel leaves the road and its tyre gives no force, as a car's does, and the figures are the nonlinear car's."
            } else {
                "The model's tyre is a linear spring that pulls the wheel down when it would leave the road, which no tyre does: over those parts of the run (above) the model does not hold, and the figures there, J1's peaks among them, are the linear model's, not a car's."
            }
        ));
    }
}

/// The ride and wheel-hop modes of each model design: natural frequency and
/// damping ratio from the eigenvalues, and the springs' static deflection.
fn modes_table(study: &Study, doc: &mut Doc) {
    if study.modes.is_empty() {
        return;
    }
    use crate::model::modes::{mode_of, ModeKind};
    let kinds = [
        ModeKind::Heave,
        ModeKind::Pitch,
        ModeKind::Roll,
        ModeKind::FrontHop,
        ModeKind::RearHop,
    ];
    doc.paragraph(
        "Natural frequency and damping ratio ζ of each mode: the undamped modes of M q̈ + K q = 0 (a mode is named by what holds most of its kinetic energy) with the dampers projected on each (φᵀCφ / 2ωφᵀMφ), the undamped approximation, which understates how differently a design damped near critically moves; and the springs' static deflection under the body's weight (front / rear, the weight shared by the lever arms).",
    );
    if let Some(l) = &study.linearised {
        doc.paragraph(l.clone());
    }
    let mut table = Table::new().text("design");
    for k in kinds {
        table = table.number(format!("{} [Hz] (ζ)", k.label()));
    }
    let mut table = table.number("static deflection [mm]");
    for d in &study.modes {
        let mut row = vec![d.design.to_string()];
        for k in kinds {
            row.push(match mode_of(&d.modes, k) {
                Some(m) => format!("{} ({:.2})", sig3(m.frequency), m.damping_ratio),
                None => "–".into(),
            });
        }
        let (f, r) = d.static_deflection;
        row.push(format!("{:.0} / {:.0}", 1e3 * f, 1e3 * r));
        table.row(row);
    }
    doc.table(table);
    axles_table(study, doc);
    let margins: Vec<_> = study
        .modes
        .iter()
        .filter_map(|d| d.margins.as_ref().map(|m| (d, m)))
        .collect();
    let Some((_, first)) = margins.first() else {
        return;
    };
    doc.paragraph(format!(
        "On `{}`: the ISO 2631-1 frequency-weighted RMS vertical acceleration (Wk) with the standard's comfort reaction (Annex C; its bands overlap), each peak as a share of its limit, the limits a peak reaches within 1 % (they bind), and the design variables within 1 % of the bounds' span from a bound.",
        first.road
    ));
    let mut table = Table::new()
        .text("design")
        .number("Wk-weighted RMS [m/s²]")
        .text("ISO 2631-1 comfort")
        .number("peak travel [% of limit]")
        .number("peak roll [% of limit]")
        .number("peak pitch [% of limit]")
        .text("limits that bind")
        .text("on a bound");
    for (d, m) in margins {
        let list = |v: &[String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        table.row(vec![
            d.design.to_string(),
            sig3(m.wk_accel),
            m.comfort.to_string(),
            format!("{:.0} %", m.shares[0]),
            format!("{:.0} %", m.shares[1]),
            format!("{:.0} %", m.shares[2]),
            list(&m.binding.iter().map(|s| s.to_string()).collect::<Vec<_>>()),
            list(&m.at_bounds),
        ]);
    }
    doc.table(table);
}

/// The frequency responses, cumulative RMS and the speed × class map: what the
/// linear model says without a road sample.
pub(super) fn frequency_section(study: &Study, figures: &Figures, doc: &mut Doc) {
    if study.model.gains.is_empty() {
        return;
    }
    doc.heading(2, "Frequency responses");
    doc.paragraph(format!(
        "The gains per unit road height of the baseline, the named designs and each algorithm's selected design (median seed), from the 7-DOF model at {} m/s: each the square root of the output's PSD over one track's PSD with the two tracks independent and the rear wheels seeing each track (a + b)/v later, so the wheelbase filtering is in them. Multiplied by a road's spectrum they give the output PSDs, whose integrals are the expected J1², J2² and pitch² + roll² on a stationary road; the cumulative RMS figures under a stationary road set the study optimises on show those integrals' square roots growing with frequency (from 0.5 Hz), so the frequencies that carry each index are its steepest stretches. Rows: `frequency_response.parquet`.",
        study.model.responses.as_ref().map_or(f64::NAN, |r| r.speed)
    ));
    modes_table(study, doc);
    let mut table = Table::new()
        .text("design")
        .number("body mode: accel gain peak")
        .number("accel gain, 2–8 Hz, vs baseline")
        .number("wheel hop: tire gain peak")
        .number("tire gain, 8–15 Hz, vs baseline");
    for g in &study.model.gains {
        table.row(vec![
            g.design.to_string(),
            format!(
                "{} (m/s²)/m at {:.2} Hz",
                sig3(g.body_peak),
                g.body_frequency
            ),
            format!("{:.2}×", g.accel_ratio),
            format!("{} m/m at {:.1} Hz", sig3(g.tire_peak), g.tire_frequency),
            format!("{:.2}×", g.tire_ratio),
        ]);
    }
    doc.table(table);
    for f in figures
        .model
        .iter()
        .filter(|f| !matches!(f, Figure::SpeedClass))
    {
        f.embed(doc);
    }
    tyres_table(study, doc);
    seats_table(study, doc);
    // The speed × class map.
    let Some(map) = &study.model.speed_map else {
        return;
    };
    doc.heading(3, "Over speed and road class");
    let broken: Vec<String> = map
        .broken
        .iter()
        .filter(|(_, speeds, _)| !speeds.is_empty())
        .map(|(c, speeds, of)| {
            if speeds.len() == *of {
                format!("class {c} at every speed")
            } else {
                let s: Vec<String> = speeds.iter().map(|v| format!("{v}")).collect();
                format!("class {c} at {} m/s", s.join(", "))
            }
        })
        .collect();
    let (ranges, spread, cells, baseline_broken, rows) = (
        map.ranges,
        map.spread,
        map.cells,
        map.baseline_broken,
        &map.rows,
    );
    let design = &map.design;
    doc.paragraph(format!(
        "{}'s selected design (median seed, `{design}`) against the baseline on stationary ISO roads of classes {} to {} at {} to {} m/s, expected values from the frequency responses (`speed_class.parquet`). Over the speeds J1 improves by {} to {}, J2 by {} to {}, J3 by {} to {}. The model is linear and every class has the same spectrum shape, so every RMS value scales with sqrt(Gd(n0)) and an improvement cannot depend on the class: the figure draws one line per index over speed (largest difference between classes at one speed: {} percentage points). The class decides only whether the peak estimates stay within the limits: {}{}.",
        map.algorithm.label(),
        map.classes.0,
        map.classes.1,
        map.speeds.0,
        map.speeds.1,
        pct(ranges[0].0),
        pct(ranges[0].1),
        pct(ranges[1].0),
        pct(ranges[1].1),
        pct(ranges[2].0),
        pct(ranges[2].1),
        if spread < 1e-9 { "below 1e-9".to_string() } else { format!("{spread:.1e}") },
        if broken.is_empty() {
            "the selected design breaks no limit anywhere on the map".to_string()
        } else {
            format!("the selected design breaks one on {cells} of {} (class, speed) cells ({}; the figure's strip)", rows.len(), broken.join("; "))
        },
        if baseline_broken > 0 {
            format!("; the baseline on {baseline_broken}")
        } else {
            String::new()
        }
    ));
    for f in figures
        .model
        .iter()
        .filter(|f| matches!(f, Figure::SpeedClass))
    {
        f.embed(doc);
    }
}
