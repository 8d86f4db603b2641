//! `evaluate`: simulate the baseline and the spec's named designs on every road
//! set, with no optimisation; on a stationary road set, their expected values
//! (the peaks as `peak_factor` standard deviations).

use serde::Serialize;

use super::{car_problem, RoadCache};
use crate::error::{Error, Result};
use crate::model::{Limits, Metrics};
use crate::spec::Experiment;

/// One line of `evaluate --json`, in CONTRACT.md's field order, plus extras.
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
}

/// Simulates `baseline` and every named design of the experiment's base spec on
/// each of the road sets it declares, at realisation `realisation` of the
/// sampled ones (0: the roads as written).
pub fn evaluate(exp: &Experiment, realisation: u64) -> Result<Vec<EvalLine>> {
    // The base spec: every road set it declares, whatever its variants select.
    let v = &exp.base;
    let Some(car) = v.car() else {
        return Err(Error::input(
            &exp.path,
            Some("problem"),
            "`evaluate` simulates the car: expected `problem: full_car`",
        ));
    };
    let designs = car.evaluated();
    // Sampled road sets are simulated; stationary ones have expected values.
    let cache = RoadCache::default();
    let suspensions: Vec<_> = designs.iter().map(|d| d.1).collect();
    let mut out = Vec::new();
    for road in cache.excitations_at(exp, v, realisation)? {
        let p = car_problem(v, road);
        for ((id, _), m) in designs.iter().zip(p.all_metrics(&suspensions)) {
            out.push(line(
                p.road.name(),
                &id.to_string(),
                &m,
                &v.spec.constraints,
            ));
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
    }
}

/// A readable table of evaluation lines.
pub fn table(lines: &[EvalLine]) -> String {
    let mut s = format!(
        "{:<16} {:<18} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9} {:>9}  feasible\n",
        "road",
        "design",
        "J1 m/s²",
        "J2 m",
        "J3 rad",
        "travel m",
        "roll rad",
        "pitch rad",
        "Wk m/s²"
    );
    for l in lines {
        s.push_str(&format!(
            "{:<16} {:<18} {:>9.4} {:>9.5} {:>9.5} {:>10.4} {:>9.4} {:>9.4} {:>9.4}  {}\n",
            l.road,
            l.design,
            l.j1,
            l.j2,
            l.j3,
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
    s
}
