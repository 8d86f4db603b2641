//! `evaluate`: simulate the baseline and the spec's named designs on every road
//! set, with no optimisation; on a stationary road set, their expected values
//! (the peaks as `peak_factor` standard deviations).

use serde::Serialize;

use super::{car_problem, RoadCache};
use crate::error::{Error, Result};
use crate::model::stationary::expected;
use crate::model::{Limits, Metrics, Simulator};
use crate::spec::{Experiment, ProblemKind};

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
/// each of the road sets it declares.
pub fn evaluate(exp: &Experiment) -> Result<Vec<EvalLine>> {
    // The base spec: every road set it declares, whatever its variants select.
    let base = crate::spec::Variant {
        name: "base".into(),
        spec: exp.spec.clone(),
    };
    let v = &base;
    if v.spec.problem != ProblemKind::FullCar {
        return Err(Error::input(
            &exp.path,
            Some("problem"),
            "`evaluate` simulates the car: expected `problem: full_car`",
        ));
    }
    let mut designs = vec![("baseline".to_string(), v.spec.baseline_design(&exp.path)?)];
    designs.extend(
        v.spec
            .named_designs(&exp.path)?
            .into_iter()
            .map(|d| (d.name, d.suspension)),
    );
    // Sampled road sets are simulated; stationary ones have expected values.
    let sampled = crate::spec::Variant {
        name: "base".into(),
        spec: crate::spec::Spec {
            roads: v
                .spec
                .roads
                .iter()
                .filter(|r| r.stationary.is_none())
                .cloned()
                .collect(),
            ..v.spec.clone()
        },
    };
    let mut cache = RoadCache::default();
    let mut simulated: Vec<Vec<EvalLine>> = Vec::new();
    for inputs in cache.inputs(exp, &sampled)? {
        let p = car_problem(exp, &sampled, inputs.clone())?;
        let sim = Simulator::new(p.vehicle, p.dt, &inputs.u, true);
        let suspensions: Vec<_> = designs.iter().map(|d| d.1).collect();
        simulated.push(
            designs
                .iter()
                .zip(sim.evaluate(&suspensions))
                .map(|((name, _), m)| line(&inputs.name, name, &m, &v.spec.constraints))
                .collect(),
        );
    }
    let mut simulated = simulated.into_iter();
    let mut out = Vec::new();
    for (i, r) in v.spec.roads.iter().enumerate() {
        match &r.stationary {
            None => out.extend(simulated.next().expect("one per sampled road set")),
            Some(st) => {
                let road = st.road(&exp.path, i)?;
                for (name, d) in &designs {
                    let e = expected(&v.spec.vehicle, d, &road);
                    let m = Metrics {
                        j1: e.j1,
                        j2: e.j2,
                        j3: e.j3,
                        rms_suspension_travel: e.rms_suspension_travel,
                        wk_accel: e.wk_accel,
                        max_suspension_travel: st.peak_factor
                            * e.sigma_travel.iter().copied().fold(0.0, f64::max),
                        max_roll: st.peak_factor * e.sigma_roll,
                        max_pitch: st.peak_factor * e.sigma_pitch,
                        finite: [e.j1, e.j2, e.j3].iter().all(|x| x.is_finite()),
                    };
                    out.push(line(&r.name, name, &m, &v.spec.constraints));
                }
            }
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
