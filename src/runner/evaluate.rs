//! `evaluate`: simulate the baseline and the spec's named designs on every road
//! set, with no optimisation; on a stationary road set, their expected values
//! (the peaks as `peak_factor` standard deviations).

use serde::Serialize;

use super::{car_problem, RoadCache};
use crate::error::{Error, Result};
use crate::model::seats::SeatComfort;
use crate::model::statics::{DesignPosition, TyresAndTravel};
use crate::model::{Limits, Metrics, Simulator};
use crate::problems::full_car::Excitation;
use crate::spec::Experiment;

/// One line of `evaluate --json`: the keys outside checks read first, in a
/// fixed order (`road`, `design`, J1–J3, the peaks, `feasible`), then extras.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalLine {
    /// Road set name.
    pub road: String,
    /// Design name (`baseline` or a key of `designs:`).
    pub design: String,
    /// RMS body acceleration, m/s².
    #[serde(rename = "J1")]
    pub j1: f64,
    /// RMS tire deflection over the four wheels, m.
    #[serde(rename = "J2")]
    pub j2: f64,
    /// RMS pitch and roll, rad.
    #[serde(rename = "J3")]
    pub j3: f64,
    /// Peak suspension deflection, m.
    pub max_suspension_travel: f64,
    /// Peak |roll|, rad.
    pub max_roll: f64,
    /// Peak |pitch|, rad.
    pub max_pitch: f64,
    /// Within every limit and finite.
    pub feasible: bool,
    /// RMS suspension deflection over the four wheels, m.
    pub rms_suspension_travel: f64,
    /// ISO 2631-1 Wk-weighted RMS body acceleration, m/s².
    pub wk_accel: f64,
    /// Why the design is infeasible, when it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub infeasible_because: Option<String>,
    /// Each tyre's force at the design position (gravity, g = 9.81 m/s²),
    /// N, wheels FL, FR, RR, RL.
    pub static_tyre_load: [f64; 4],
    /// Each suspension's compression at the design position, m.
    pub static_compression: [f64; 4],
    /// The tyres and the travel over the response (a stationary road set's
    /// from its Gaussian response), flattened into the line.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub tyres: Option<TyresAndTravel>,
    /// ISO 2631-1 comfort at the vehicle's seats (sampled road sets of a
    /// spec with `vehicle.seats`), flattened into the line.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub seat: Option<SeatKeys>,
    /// On a stationary road set, how many standard deviations its peaks are
    /// (estimates, not maxima); the table says so, the JSON line does not
    /// change.
    #[serde(skip)]
    pub peak_sigmas: Option<f64>,
    /// True when the tyres are one-sided: a lifted wheel is off the road,
    /// which the table states as modelled (the JSON line does not change).
    #[serde(skip)]
    pub one_sided: bool,
}

/// The seat keys of an `evaluate --json` line (CONTRACT.md, "Anti-roll
/// bars and seats"): each the largest over the seats, and every seat's own.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatKeys {
    /// RMS vertical acceleration, m/s².
    pub seat_accel: f64,
    /// ISO 2631-1 Wk-weighted RMS, m/s².
    pub seat_wk: f64,
    /// Vibration dose value of the weighted acceleration, m/s^1.75.
    pub seat_vdv: f64,
    /// Peak over RMS of the weighted acceleration.
    pub seat_crest_factor: f64,
    /// Each seat by its name.
    pub seats: std::collections::BTreeMap<String, SeatComfort>,
}

impl SeatKeys {
    /// The keys from every seat's comfort, in the spec's order.
    pub fn of(seats: Vec<(String, SeatComfort)>) -> SeatKeys {
        let largest =
            |f: fn(&SeatComfort) -> f64| seats.iter().map(|s| f(&s.1)).fold(f64::NAN, f64::max);
        SeatKeys {
            seat_accel: largest(|s| s.accel),
            seat_wk: largest(|s| s.wk),
            seat_vdv: largest(|s| s.vdv),
            seat_crest_factor: largest(|s| s.crest_factor),
            seats: seats.into_iter().collect(),
        }
    }
}

use crate::model::statics::WHEELS;

/// Simulates `baseline` and every named design of the experiment's base spec on
/// each of the road sets it declares, at realisation `realisation` of the
/// sampled ones (0: the roads as written).
/// Refused, naming `designs`, when the simulations are estimated above
/// `max_hours` on this machine.
pub fn evaluate(exp: &Experiment, realisation: u64, max_hours: f64) -> Result<Vec<EvalLine>> {
    // The base spec: every road set it declares, whatever its variants select.
    let v = &exp.base;
    let Some(cv) = v.as_car() else {
        return Err(Error::input(
            &exp.path,
            Some("problem"),
            "`evaluate` simulates the car: expected `problem: full_car`",
        ));
    };
    let designs = cv.car.evaluated();
    // Sampled road sets are simulated; stationary ones have expected values.
    let cache = RoadCache::default();
    let suspensions: Vec<_> = designs.iter().map(|d| d.1).collect();
    let problems: Vec<_> = cache
        .excitations_at(exp, v, realisation)?
        .into_iter()
        .map(|road| car_problem(cv, road))
        .collect();
    let cases: Vec<_> = problems.iter().map(|p| p.cases[0].clone()).collect();
    super::work::estimate_evaluate(cv.car.baseline, designs.len(), &cases, cv.car.simulation.dt)
        .within(exp, max_hours)?;
    let mut out = Vec::new();
    for p in problems {
        let sigmas = match &p.road {
            Excitation::Stationary(p) => Some(p.peak_factor),
            Excitation::Sampled(_) => None,
        };
        for ((id, d), m) in designs.iter().zip(p.all_metrics(&suspensions)) {
            let mut l = line(p.road.name(), &id.to_string(), &m, &v.constraints);
            l.peak_sigmas = sigmas;
            l.one_sided = p.vehicle.tyres.contact == crate::model::vehicle::Contact::OneSided;
            let at = DesignPosition::of(&p.vehicle, d);
            l.static_tyre_load = at.tyre_load;
            l.static_compression = at.compression;
            let kt = p.vehicle.tire_stiffness;
            l.tyres = Some(match &p.road {
                // The response about the design position, traced: the
                // tyres and the travel need every sample, not only the sums.
                Excitation::Sampled(w) => {
                    let (_, trace) = Simulator::new(p.vehicle, p.dt, &w.u, false).trace(d);
                    if !p.vehicle.seats.is_empty() {
                        l.seat = Some(SeatKeys::of(
                            p.vehicle
                                .seats
                                .iter()
                                .map(|s| (s.name().to_string(), SeatComfort::at(&trace, s, p.dt)))
                                .collect(),
                        ));
                    }
                    TyresAndTravel::of(&trace, &at, &p.vehicle, [0.0; 4])
                }
                // A Gaussian response's standard deviations; the seats' RMS
                // values from their spectra (no VDV or crest factor: null).
                Excitation::Stationary(prep) => {
                    let e = prep.expected(&p.vehicle, d);
                    if !p.vehicle.seats.is_empty() {
                        l.seat = Some(SeatKeys::of(
                            p.vehicle
                                .seats
                                .iter()
                                .zip(e.seats)
                                .map(|(s, [accel, wk])| {
                                    let c = SeatComfort {
                                        accel,
                                        wk,
                                        vdv: f64::NAN,
                                        crest_factor: f64::NAN,
                                    };
                                    (s.name().to_string(), c)
                                })
                                .collect(),
                        ));
                    }
                    TyresAndTravel::expected(&e, &at, kt, prep.peak_factor, [0.0; 4])
                }
            });
            out.push(l);
        }
    }
    Ok(out)
}

/// One line from a design's metrics and the spec's limits.
fn line(road: &str, design: &str, m: &Metrics, limits: &Limits) -> EvalLine {
    EvalLine {
        road: road.to_string(),
        design: design.to_string(),
        j1: m.j1,
        j2: m.j2,
        j3: m.j3,
        max_suspension_travel: m.max_suspension_travel,
        max_roll: m.max_roll,
        max_pitch: m.max_pitch,
        feasible: limits.feasible(m),
        rms_suspension_travel: m.rms_suspension_travel,
        wk_accel: m.wk_accel,
        infeasible_because: limits.reason(m),
        static_tyre_load: [f64::NAN; 4],
        static_compression: [f64::NAN; 4],
        tyres: None,
        seat: None,
        peak_sigmas: None,
        one_sided: false,
    }
}

/// A readable table of evaluation lines: each design's J1–J3 with its
/// improvement over the baseline of the same road set (positive is better),
/// the peaks (marked where a stationary road set's are k-σ estimates), Wk and
/// feasibility.
pub fn table(lines: &[EvalLine]) -> String {
    let mut s = format!(
        "{:<16} {:<18} {:>18} {:>18} {:>18} {:>10} {:>9} {:>9} {:>9}  feasible\n",
        "road",
        "design",
        "J1 m/s² (vs base)",
        "J2 m (vs base)",
        "J3 rad (vs base)",
        "travel m",
        "roll rad",
        "pitch rad",
        "Wk m/s²"
    );
    let mut estimated = Vec::new();
    for l in lines {
        let base = lines
            .iter()
            .find(|b| b.road == l.road && b.design == "baseline");
        let with = |v: f64, b: Option<f64>, digits: usize| match b {
            Some(b) if l.design != "baseline" => {
                format!("{v:.digits$} ({:+.1} %)", 100.0 * (b - v) / b)
            }
            _ => format!("{v:.digits$}"),
        };
        let mark = if let Some(k) = l.peak_sigmas {
            if !estimated.iter().any(|(r, _)| r == &l.road) {
                estimated.push((l.road.clone(), k));
            }
            "~"
        } else {
            " "
        };
        s.push_str(&format!(
            "{:<16} {:<18} {:>18} {:>18} {:>18} {:>9.4}{mark} {:>8.4}{mark} {:>8.4}{mark} {:>9.4}  {}\n",
            l.road,
            l.design,
            with(l.j1, base.map(|b| b.j1), 4),
            with(l.j2, base.map(|b| b.j2), 5),
            with(l.j3, base.map(|b| b.j3), 5),
            l.max_suspension_travel,
            l.max_roll,
            l.max_pitch,
            l.wk_accel,
            match &l.infeasible_because {
                None => "yes".to_string(),
                Some(r) => format!("no ({r})"),
            }
        ));
    }
    for (road, k) in estimated {
        s.push_str(&format!(
            "~ {road}: stationary, expected values; its peaks are {k}-σ estimates, not maxima\n"
        ));
    }
    // Where a tyre would pull on the road the linear model does not hold
    // (one-sided tyres model it): say where, once per design and road set.
    for l in lines {
        if let Some(t) = l.tyres.as_ref().filter(|t| t.lift_off > 0.0) {
            s.push_str(&format!(
                "! {} {}: {}; a wheel is off the road for {:.1} % of the run (DLC {:.2}), {}\n",
                l.road,
                l.design,
                match t.longest_lift_off {
                    Some((w, at, lasts)) => format!(
                        "{} off the road for {:.0} ms at {:.1} s (the longest)",
                        WHEELS[w],
                        1e3 * lasts,
                        at
                    ),
                    None => "a wheel leaves the road".into(),
                },
                100.0 * t.lift_off,
                t.dlc,
                if l.one_sided {
                    "which the one-sided tyres model: no force there"
                } else {
                    "where the linear tyre pulls on the road and the model does not hold"
                }
            ));
        }
    }
    s
}
