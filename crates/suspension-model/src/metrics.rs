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
    /// False when the simulation produced a non-finite value.
    pub finite: bool,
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
}

impl Metric {
    /// How many metrics one simulation measures: the length of every metric
    /// array (results rows, improvements, bit patterns).
    pub const COUNT: usize = 8;

    /// Every metric, in the order results files store them.
    pub const ALL: [Metric; Metric::COUNT] = [
        Metric::J1,
        Metric::J2,
        Metric::J3,
        Metric::RmsSuspensionTravel,
        Metric::WkAccel,
        Metric::MaxSuspensionTravel,
        Metric::MaxRoll,
        Metric::MaxPitch,
    ];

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
        }
    }

    /// Its unit, for tables and axis labels.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::J1 | Metric::WkAccel => "m/s²",
            Metric::J2 | Metric::RmsSuspensionTravel | Metric::MaxSuspensionTravel => "m",
            Metric::J3 | Metric::MaxRoll | Metric::MaxPitch => "rad",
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
        }
    }
}

/// Limits a feasible design must stay within (paper: 0.15 m, 0.1 rad, 0.1 rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Largest allowed |suspension deflection| in m.
    pub max_suspension_travel: f64,
    /// Largest allowed |θx| (roll) in rad.
    pub max_roll: f64,
    /// Largest allowed |θy| (pitch) in rad.
    pub max_pitch: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_suspension_travel: 0.15,
            max_roll: 0.1,
            max_pitch: 0.1,
        }
    }
}

impl Limits {
    /// Constraint violations, each `peak/limit − 1` when the peak exceeds its limit
    /// and 0 when it does not, so a peak equal to its limit is feasible; a diverged
    /// simulation violates everything by an infinite amount. This is the one
    /// feasibility rule: [`Limits::feasible`] and the optimisers both read it.
    pub fn violations(&self, m: &Metrics) -> [f64; 3] {
        if !m.finite {
            return [f64::INFINITY; 3];
        }
        let over = |peak: f64, limit: f64| {
            if peak <= limit {
                0.0
            } else {
                // Never 0 for a peak above its limit, even where the ratio rounds to 1.
                (peak / limit - 1.0).max(f64::MIN_POSITIVE)
            }
        };
        [
            over(m.max_suspension_travel, self.max_suspension_travel),
            over(m.max_roll, self.max_roll),
            over(m.max_pitch, self.max_pitch),
        ]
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
        assert_eq!(l.violations(&at), [0.0; 3]);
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
