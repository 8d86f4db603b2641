//! The performance indices of one simulated design and the feasibility test
//! against the spec's limits.

use serde::{Deserialize, Serialize};

/// What one simulation of one design measures, as docs/spec.md ("Metrics")
/// defines it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// J1: RMS body vertical acceleration `ẍ_c` in m/s².
    pub j1: f64,
    /// J2: `sqrt((1/T)∫Σ_i (x_wi − x_ri)² dt)`, the tire deflection in m.
    pub j2: f64,
    /// J3: `sqrt((1/T)∫(θx² + θy²) dt)`, the body attitude in rad.
    pub j3: f64,
    /// `sqrt((1/T)∫Σ_i δ_i² dt)`: suspension deflection summed like J2, in m.
    pub rms_suspension_travel: f64,
    /// ISO 2631-1 Wk-weighted RMS body acceleration in m/s² (NaN when not computed).
    pub wk_accel: f64,
    /// Largest |suspension deflection| over time and wheels, in m.
    pub max_suspension_travel: f64,
    /// Largest |θx| (roll) in rad.
    pub max_roll: f64,
    /// Largest |θy| (pitch) in rad.
    pub max_pitch: f64,
    /// The tyres, the travel from the design position and the seats, where
    /// they were asked for (NaN where not).
    pub extended: Extended,
    /// False when the simulation produced a non-finite value.
    pub finite: bool,
}

/// The metrics a simulation measures only when a spec asks for them (as an
/// objective or a limit): the tyres on the road, the travel from the design
/// position and comfort at the seats, as CONTRACT.md ("Gravity, static
/// loads, tyres, travel"; "Anti-roll bars and seats") defines them.
/// Two are equal when their values have the same bits, so that a record
/// with metrics not measured (NaN) equals itself.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct Extended {
    /// The largest over the wheels of RMS(dynamic tyre force) / static tyre load.
    pub dlc: f64,
    /// The share (0–1) of the samples at which some tyre's deflection
    /// exceeds its static deflection.
    pub lift_off: f64,
    /// The largest compression from the design position (a load's extra
    /// static compression counted), m.
    pub max_bump_travel: f64,
    /// The largest extension from the design position, m.
    pub max_rebound_travel: f64,
    /// The largest RMS vertical acceleration over the seats, m/s².
    pub seat_accel: f64,
    /// The largest ISO 2631-1 Wk-weighted RMS acceleration over the seats, m/s².
    pub seat_wk: f64,
    /// The largest vibration dose value over the seats, m/s^1.75.
    pub seat_vdv: f64,
    /// The largest crest factor of the weighted acceleration over the seats.
    pub seat_crest_factor: f64,
}

impl Extended {
    /// None of them measured: every value NaN.
    pub const NONE: Extended = Extended {
        dlc: f64::NAN,
        lift_off: f64::NAN,
        max_bump_travel: f64::NAN,
        max_rebound_travel: f64::NAN,
        seat_accel: f64::NAN,
        seat_wk: f64::NAN,
        seat_vdv: f64::NAN,
        seat_crest_factor: f64::NAN,
    };
}

impl Extended {
    /// The values in [`Metric::ALL`]'s order of the extended metrics.
    fn values(&self) -> [f64; 8] {
        [
            self.dlc,
            self.lift_off,
            self.max_bump_travel,
            self.max_rebound_travel,
            self.seat_accel,
            self.seat_wk,
            self.seat_vdv,
            self.seat_crest_factor,
        ]
    }
}

impl PartialEq for Extended {
    fn eq(&self, other: &Self) -> bool {
        self.values().map(f64::to_bits) == other.values().map(f64::to_bits)
    }
}

impl Default for Extended {
    fn default() -> Self {
        Extended::NONE
    }
}

impl Metrics {
    /// Metrics from their values in [`Metric::ALL`]'s order; finite when J1–J3 are
    /// (the Wk value is NaN where it was not computed).
    pub fn from_values(v: [f64; Metric::COUNT]) -> Metrics {
        Metrics {
            j1: v[0],
            j2: v[1],
            j3: v[2],
            rms_suspension_travel: v[3],
            wk_accel: v[4],
            max_suspension_travel: v[5],
            max_roll: v[6],
            max_pitch: v[7],
            extended: Extended {
                dlc: v[8],
                lift_off: v[9],
                max_bump_travel: v[10],
                max_rebound_travel: v[11],
                seat_accel: v[12],
                seat_wk: v[13],
                seat_vdv: v[14],
                seat_crest_factor: v[15],
            },
            finite: v[..3].iter().all(|x| x.is_finite()),
        }
    }

    /// The values in [`Metric::ALL`]'s order.
    pub fn values(&self) -> [f64; Metric::COUNT] {
        Metric::ALL.map(|m| m.of(self))
    }

    /// Every value NaN when the simulation diverged, so that a blown-up design can
    /// never look good (a NaN sum would otherwise read as 0 after `max`).
    pub fn or_nan_if_diverged(self) -> Metrics {
        if self.finite {
            self
        } else {
            Metrics::nan()
        }
    }

    /// Metrics of a design that has none: every value NaN, not finite.
    pub fn nan() -> Metrics {
        Metrics {
            j1: f64::NAN,
            j2: f64::NAN,
            j3: f64::NAN,
            rms_suspension_travel: f64::NAN,
            wk_accel: f64::NAN,
            max_suspension_travel: f64::NAN,
            max_roll: f64::NAN,
            max_pitch: f64::NAN,
            extended: Extended::NONE,
            finite: false,
        }
    }
}

/// A metric that can be chosen as an objective or reported, by its spec name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Metric {
    /// RMS body acceleration.
    J1,
    /// RMS tire deflection over the four wheels.
    J2,
    /// RMS pitch and roll.
    J3,
    /// RMS suspension deflection over the four wheels.
    #[serde(rename = "rms_suspension_travel")]
    RmsSuspensionTravel,
    /// ISO 2631-1 Wk-weighted RMS body acceleration.
    #[serde(rename = "wk_accel")]
    WkAccel,
    /// Peak suspension deflection.
    #[serde(rename = "max_suspension_travel")]
    MaxSuspensionTravel,
    /// Peak roll angle.
    #[serde(rename = "max_roll")]
    MaxRoll,
    /// Peak pitch angle.
    #[serde(rename = "max_pitch")]
    MaxPitch,
    /// Dynamic load coefficient: the largest wheel's RMS dynamic tyre force
    /// over its static load.
    #[serde(rename = "dlc")]
    Dlc,
    /// Share of the time some tyre would pull on the road.
    #[serde(rename = "lift_off")]
    LiftOff,
    /// Peak compression from the design position.
    #[serde(rename = "max_bump_travel")]
    MaxBumpTravel,
    /// Peak extension from the design position.
    #[serde(rename = "max_rebound_travel")]
    MaxReboundTravel,
    /// RMS vertical acceleration at the worst seat.
    #[serde(rename = "seat_accel")]
    SeatAccel,
    /// ISO 2631-1 Wk-weighted RMS acceleration at the worst seat.
    #[serde(rename = "seat_wk")]
    SeatWk,
    /// Vibration dose value at the worst seat.
    #[serde(rename = "seat_vdv")]
    SeatVdv,
    /// Crest factor of the weighted acceleration at the worst seat.
    #[serde(rename = "seat_crest_factor")]
    SeatCrestFactor,
}

impl Metric {
    /// How many metrics one simulation measures: the length of every metric
    /// array (results rows, improvements, bit patterns).
    pub const COUNT: usize = 16;

    /// Every metric, in the order results files store them: the eight every
    /// simulation measures, then the [`Extended`] ones.
    pub const ALL: [Metric; Metric::COUNT] = [
        Metric::J1,
        Metric::J2,
        Metric::J3,
        Metric::RmsSuspensionTravel,
        Metric::WkAccel,
        Metric::MaxSuspensionTravel,
        Metric::MaxRoll,
        Metric::MaxPitch,
        Metric::Dlc,
        Metric::LiftOff,
        Metric::MaxBumpTravel,
        Metric::MaxReboundTravel,
        Metric::SeatAccel,
        Metric::SeatWk,
        Metric::SeatVdv,
        Metric::SeatCrestFactor,
    ];

    /// True for a metric of [`Extended`]: measured only where a spec asks
    /// for it, and a results column only where it was measured.
    pub fn is_extended(self) -> bool {
        self >= Metric::Dlc
    }

    /// True for a metric at the seats (which needs `vehicle.seats`).
    pub fn is_seat(self) -> bool {
        self >= Metric::SeatAccel
    }

    /// The metric a spec or results column names, if any.
    pub fn from_name(name: &str) -> Option<Metric> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The metric's name as in specs and result columns.
    pub fn name(self) -> &'static str {
        match self {
            Metric::J1 => "J1",
            Metric::J2 => "J2",
            Metric::J3 => "J3",
            Metric::RmsSuspensionTravel => "rms_suspension_travel",
            Metric::WkAccel => "wk_accel",
            Metric::MaxSuspensionTravel => "max_suspension_travel",
            Metric::MaxRoll => "max_roll",
            Metric::MaxPitch => "max_pitch",
            Metric::Dlc => "dlc",
            Metric::LiftOff => "lift_off",
            Metric::MaxBumpTravel => "max_bump_travel",
            Metric::MaxReboundTravel => "max_rebound_travel",
            Metric::SeatAccel => "seat_accel",
            Metric::SeatWk => "seat_wk",
            Metric::SeatVdv => "seat_vdv",
            Metric::SeatCrestFactor => "seat_crest_factor",
        }
    }

    /// What it measures, in an engineer's words ("ride comfort, RMS body
    /// acceleration").
    pub fn meaning(self) -> &'static str {
        match self {
            Metric::J1 => "ride comfort, RMS body heave acceleration",
            Metric::J2 => "road holding, RMS tyre deflection",
            Metric::J3 => "attitude, RMS pitch and roll",
            Metric::RmsSuspensionTravel => "RMS suspension travel",
            Metric::WkAccel => "ISO 2631-1 weighted RMS acceleration",
            Metric::MaxSuspensionTravel => "peak suspension travel",
            Metric::MaxRoll => "peak roll",
            Metric::MaxPitch => "peak pitch",
            Metric::Dlc => "road holding, dynamic load coefficient",
            Metric::LiftOff => "share of the time a tyre would leave the road",
            Metric::MaxBumpTravel => "peak bump travel from the design position",
            Metric::MaxReboundTravel => "peak rebound travel from the design position",
            Metric::SeatAccel => "RMS acceleration at the worst seat",
            Metric::SeatWk => "ISO 2631-1 weighted RMS acceleration at the worst seat",
            Metric::SeatVdv => "vibration dose value at the worst seat",
            Metric::SeatCrestFactor => "crest factor at the worst seat",
        }
    }

    /// Its unit, for tables and axis labels.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::J1 | Metric::WkAccel | Metric::SeatAccel | Metric::SeatWk => "m/s²",
            Metric::J2
            | Metric::RmsSuspensionTravel
            | Metric::MaxSuspensionTravel
            | Metric::MaxBumpTravel
            | Metric::MaxReboundTravel => "m",
            Metric::J3 | Metric::MaxRoll | Metric::MaxPitch => "rad",
            Metric::SeatVdv => "m/s^1.75",
            Metric::Dlc | Metric::LiftOff | Metric::SeatCrestFactor => "–",
        }
    }

    /// Its value in a set of metrics.
    pub fn of(self, m: &Metrics) -> f64 {
        match self {
            Metric::J1 => m.j1,
            Metric::J2 => m.j2,
            Metric::J3 => m.j3,
            Metric::RmsSuspensionTravel => m.rms_suspension_travel,
            Metric::WkAccel => m.wk_accel,
            Metric::MaxSuspensionTravel => m.max_suspension_travel,
            Metric::MaxRoll => m.max_roll,
            Metric::MaxPitch => m.max_pitch,
            Metric::Dlc => m.extended.dlc,
            Metric::LiftOff => m.extended.lift_off,
            Metric::MaxBumpTravel => m.extended.max_bump_travel,
            Metric::MaxReboundTravel => m.extended.max_rebound_travel,
            Metric::SeatAccel => m.extended.seat_accel,
            Metric::SeatWk => m.extended.seat_wk,
            Metric::SeatVdv => m.extended.seat_vdv,
            Metric::SeatCrestFactor => m.extended.seat_crest_factor,
        }
    }
}

/// Limits a feasible design must stay within (paper: 0.15 m, 0.1 rad, 0.1 rad),
/// and, where the spec gives them, limits on [`Extended`] metrics
/// (`constraints: {lift_off: 0, max_bump_travel: 0.08}`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Largest allowed |suspension deflection| in m.
    pub max_suspension_travel: f64,
    /// Largest allowed |θx| (roll) in rad.
    pub max_roll: f64,
    /// Largest allowed |θy| (pitch) in rad.
    pub max_pitch: f64,
    /// Largest allowed dynamic load coefficient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dlc: Option<f64>,
    /// Largest allowed share of the time a tyre is off the road (0: never).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lift_off: Option<f64>,
    /// Largest allowed compression from the design position, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_bump_travel: Option<f64>,
    /// Largest allowed extension from the design position, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_rebound_travel: Option<f64>,
    /// Largest allowed RMS acceleration at any seat, m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat_accel: Option<f64>,
    /// Largest allowed Wk-weighted RMS acceleration at any seat, m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat_wk: Option<f64>,
    /// Largest allowed vibration dose value at any seat, m/s^1.75.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat_vdv: Option<f64>,
    /// Largest allowed crest factor at any seat.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat_crest_factor: Option<f64>,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_suspension_travel: 0.15,
            max_roll: 0.1,
            max_pitch: 0.1,
            dlc: None,
            lift_off: None,
            max_bump_travel: None,
            max_rebound_travel: None,
            seat_accel: None,
            seat_wk: None,
            seat_vdv: None,
            seat_crest_factor: None,
        }
    }
}

/// How far `value` is over `limit`: 0 at or below it, else `value/limit − 1`
/// (never 0 above it), or `value` itself over a limit of 0.
fn over(value: f64, limit: f64) -> f64 {
    if value <= limit {
        0.0
    } else if limit > 0.0 {
        // Never 0 for a peak above its limit, even where the ratio rounds to 1.
        (value / limit - 1.0).max(f64::MIN_POSITIVE)
    } else {
        value.max(f64::MIN_POSITIVE)
    }
}

/// True when these objectives or limits need the [`Extended`] metrics
/// measured (the pass that costs extra time).
pub fn needs_extended(objectives: &[Metric], limits: &Limits) -> bool {
    objectives.iter().any(|o| o.is_extended()) || !limits.extended().is_empty()
}

impl Limits {
    /// Every limit in force: the three peaks', then each extended limit the
    /// spec gives, as (metric, limit).
    pub fn all(&self) -> Vec<(Metric, f64)> {
        let mut v = vec![
            (Metric::MaxSuspensionTravel, self.max_suspension_travel),
            (Metric::MaxRoll, self.max_roll),
            (Metric::MaxPitch, self.max_pitch),
        ];
        v.extend(self.extended());
        v
    }

    /// The extended limits the spec gives, as (metric, limit).
    pub fn extended(&self) -> Vec<(Metric, f64)> {
        [
            (Metric::Dlc, self.dlc),
            (Metric::LiftOff, self.lift_off),
            (Metric::MaxBumpTravel, self.max_bump_travel),
            (Metric::MaxReboundTravel, self.max_rebound_travel),
            (Metric::SeatAccel, self.seat_accel),
            (Metric::SeatWk, self.seat_wk),
            (Metric::SeatVdv, self.seat_vdv),
            (Metric::SeatCrestFactor, self.seat_crest_factor),
        ]
        .into_iter()
        .filter_map(|(m, l)| l.map(|l| (m, l)))
        .collect()
    }

    /// Constraint violations, each `peak/limit − 1` when the peak exceeds its limit
    /// and 0 when it does not, so a peak equal to its limit is feasible; a diverged
    /// simulation violates everything by an infinite amount. This is the one
    /// feasibility rule: [`Limits::feasible`] and the optimisers both read it.
    /// The three peaks come first, then the extended limits in force (an
    /// extended metric that was not measured, NaN, violates its limit).
    pub fn violations(&self, m: &Metrics) -> Vec<f64> {
        let all = self.all();
        if !m.finite {
            return vec![f64::INFINITY; all.len()];
        }
        all.into_iter()
            .map(|(metric, limit)| {
                let v = metric.of(m);
                if v.is_nan() && metric.is_extended() {
                    f64::INFINITY
                } else {
                    over(v, limit)
                }
            })
            .collect()
    }

    /// The largest value over limit ratio of the limits in force, which
    /// orders scenarios by how close they come to infeasible (a limit of 0
    /// counts as infinitely exceeded by any positive value).
    pub fn ratio(&self, m: &Metrics) -> f64 {
        let mut r = (m.max_suspension_travel / self.max_suspension_travel)
            .max(m.max_roll / self.max_roll)
            .max(m.max_pitch / self.max_pitch);
        for (metric, limit) in self.extended() {
            let v = metric.of(m);
            r = r.max(if limit > 0.0 {
                v / limit
            } else if v > 0.0 {
                f64::INFINITY
            } else {
                0.0
            });
        }
        r
    }

    /// True when the design simulated to finite values and every peak is at or
    /// below its limit: every violation of [`Limits::violations`] is 0.
    pub fn feasible(&self, m: &Metrics) -> bool {
        self.violations(m).iter().all(|v| *v == 0.0)
    }

    /// Why a design is infeasible, or `None` if it is feasible.
    pub fn reason(&self, m: &Metrics) -> Option<String> {
        if !m.finite {
            return Some("simulation produced a non-finite value".into());
        }
        let v = self.violations(m);
        let mut r = Vec::new();
        if v[0] > 0.0 {
            r.push(format!(
                "suspension travel {:.4} m > {} m",
                m.max_suspension_travel, self.max_suspension_travel
            ));
        }
        if v[1] > 0.0 {
            r.push(format!(
                "roll {:.4} rad > {} rad",
                m.max_roll, self.max_roll
            ));
        }
        if v[2] > 0.0 {
            r.push(format!(
                "pitch {:.4} rad > {} rad",
                m.max_pitch, self.max_pitch
            ));
        }
        for ((metric, limit), v) in self.extended().into_iter().zip(&v[3..]) {
            if *v > 0.0 {
                let value = metric.of(m);
                r.push(if value.is_nan() {
                    format!("{} not measured (limit {limit})", metric.name())
                } else {
                    format!("{} {value:.4} > {limit}", metric.name())
                });
            }
        }
        (!r.is_empty()).then(|| r.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peaks(travel: f64, roll: f64, pitch: f64) -> Metrics {
        Metrics {
            max_suspension_travel: travel,
            max_roll: roll,
            max_pitch: pitch,
            finite: true,
            ..Metrics::nan()
        }
    }

    #[test]
    fn a_peak_at_its_limit_is_feasible_by_every_reading() {
        let l = Limits::default();
        let at = peaks(0.15, 0.1, 0.1);
        assert_eq!(l.violations(&at), vec![0.0; 3]);
        assert!(l.feasible(&at) && l.reason(&at).is_none());
        // One ulp above a limit is infeasible, and every reading says so.
        let above = peaks(0.15, f64::from_bits(0.1f64.to_bits() + 1), 0.1);
        assert!(l.violations(&above)[1] > 0.0);
        assert!(!l.feasible(&above));
        assert!(l.reason(&above).unwrap().contains("roll"));
        let diverged = Metrics::nan();
        assert!(!l.feasible(&diverged) && l.violations(&diverged)[0].is_infinite());
    }
}
