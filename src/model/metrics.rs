//! The performance indices of one simulated design and the feasibility test
//! against the spec's limits.

use serde::{Deserialize, Serialize};

/// What one simulation of one design measures, as CONTRACT.md defines it.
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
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
    /// Constraint violations, each `max(0, peak/limit − 1)`, so 0 means satisfied; a
    /// diverged simulation violates everything by an infinite amount.
    pub fn violations(&self, m: &Metrics) -> [f64; 3] {
        if !m.finite {
            return [f64::INFINITY; 3];
        }
        [
            (m.max_suspension_travel / self.max_suspension_travel - 1.0).max(0.0),
            (m.max_roll / self.max_roll - 1.0).max(0.0),
            (m.max_pitch / self.max_pitch - 1.0).max(0.0),
        ]
    }

    /// True when the design simulated to finite values within every limit.
    pub fn feasible(&self, m: &Metrics) -> bool {
        m.finite
            && m.max_suspension_travel < self.max_suspension_travel
            && m.max_roll < self.max_roll
            && m.max_pitch < self.max_pitch
    }

    /// Why a design is infeasible, or `None` if it is feasible.
    pub fn reason(&self, m: &Metrics) -> Option<String> {
        if !m.finite {
            return Some("simulation produced a non-finite value".into());
        }
        let mut r = Vec::new();
        if m.max_suspension_travel >= self.max_suspension_travel {
            r.push(format!(
                "suspension travel {:.4} m ≥ {} m",
                m.max_suspension_travel, self.max_suspension_travel
            ));
        }
        if m.max_roll >= self.max_roll {
            r.push(format!(
                "roll {:.4} rad ≥ {} rad",
                m.max_roll, self.max_roll
            ));
        }
        if m.max_pitch >= self.max_pitch {
            r.push(format!(
                "pitch {:.4} rad ≥ {} rad",
                m.max_pitch, self.max_pitch
            ));
        }
        (!r.is_empty()).then(|| r.join("; "))
    }
}
