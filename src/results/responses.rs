//! `frequency_response.parquet` and `speed_class.parquet`: what the linear
//! model says of the designs without any road sample. The first holds each
//! design's gains per unit road height against frequency; the second the
//! selected designs' expected improvement on stationary ISO roads over a grid
//! of speeds and classes, with feasibility under the peak estimate.

use crate::error::Result;
use crate::model::stationary::Gains;

use super::columns::{Column, Kind};
use super::key::col;
use super::table::{Builder, Columns};
use super::DesignId;
use super::Record;

/// Column names of these files.
pub mod cols {
    /// Frequency, Hz.
    pub const FREQUENCY: &str = "frequency";
    /// Gain of the body acceleration, (m/s²)/m.
    pub const ACCEL: &str = "accel_gain";
    /// Gain of the tire deflection (summed as J2), m/m.
    pub const TIRE: &str = "tire_gain";
    /// Gain of the suspension travel (summed as J2), m/m.
    pub const TRAVEL: &str = "travel_gain";
    /// Gain of pitch, rad/m.
    pub const PITCH: &str = "pitch_gain";
    /// Gain of roll, rad/m.
    pub const ROLL: &str = "roll_gain";
    /// Speed, m/s.
    pub const SPEED: &str = "speed";
    /// ISO 8608 class letter.
    pub const CLASS: &str = "class";
    /// The baseline within the limits.
    pub const BASELINE_FEASIBLE: &str = "baseline_feasible";
}

/// One design's gains at one frequency (the 7-DOF model, tracks independent).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseRow {
    /// `baseline`, a key of `designs:`, or `<variant>/<algorithm>` for the
    /// selected design of the median seed (as in `timeseries.parquet`).
    pub design: DesignId,
    /// Frequency, Hz.
    pub frequency: f64,
    /// The gains there.
    pub gains: Gains,
}

impl Record for ResponseRow {
    const FILE: &'static str = "frequency_response.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(
            &[col::DESIGN],
            Kind::Str,
            "",
            "`baseline`, a `designs:` name, or `<variant>/<algorithm>`",
        ),
        Column::named(&[cols::FREQUENCY], Kind::F64, "Hz", ""),
        Column::named(&[cols::ACCEL], Kind::F64, "(m/s²)/m", "body acceleration"),
        Column::named(
            &[cols::TIRE, cols::TRAVEL],
            Kind::F64,
            "m/m",
            "tire deflection and suspension travel summed over the wheels as J2 sums them",
        ),
        Column::named(&[cols::PITCH, cols::ROLL], Kind::F64, "rad/m", ""),
    ];

    fn write(&self, b: &mut Builder) {
        b.s(col::DESIGN, &self.design.to_string());
        b.f(cols::FREQUENCY, self.frequency);
        b.f(cols::ACCEL, self.gains.accel);
        b.f(cols::TIRE, self.gains.tire);
        b.f(cols::TRAVEL, self.gains.travel);
        b.f(cols::PITCH, self.gains.pitch);
        b.f(cols::ROLL, self.gains.roll);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let design = super::design_id::read_column(c)?;
        let f = c.f64(cols::FREQUENCY)?;
        let g: Vec<&[f64]> = [
            cols::ACCEL,
            cols::TIRE,
            cols::TRAVEL,
            cols::PITCH,
            cols::ROLL,
        ]
        .iter()
        .map(|n| c.f64(n))
        .collect::<Result<_>>()?;
        Ok((0..c.height())
            .map(|i| ResponseRow {
                design: design[i].clone(),
                frequency: f[i],
                gains: Gains {
                    accel: g[0][i],
                    tire: g[1][i],
                    travel: g[2][i],
                    pitch: g[3][i],
                    roll: g[4][i],
                },
            })
            .collect())
    }
}

/// One design's expected J1–J3 against the baseline's on one stationary ISO
/// class at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedClassRow {
    /// The design, named as in [`ResponseRow`].
    pub design: DesignId,
    /// Speed, m/s.
    pub speed: f64,
    /// ISO 8608 class, `A` … `E`.
    pub class: char,
    /// The baseline's expected J1, J2, J3.
    pub baseline: [f64; 3],
    /// The design's.
    pub values: [f64; 3],
    /// `100·(baseline − design)/baseline` of each.
    pub improvement: [f64; 3],
    /// The design's peak estimates within the limits.
    pub feasible: bool,
    /// The baseline's.
    pub baseline_feasible: bool,
}

const J: [&str; 3] = ["J1", "J2", "J3"];

impl Record for SpeedClassRow {
    const FILE: &'static str = "speed_class.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(
            &[col::DESIGN],
            Kind::Str,
            "",
            "as in `frequency_response.parquet`",
        ),
        Column::named(&[cols::SPEED], Kind::F64, "m/s", ""),
        Column::named(&[cols::CLASS], Kind::Str, "", "one letter"),
        Column::named(
            &["baseline_J1", "baseline_J2", "baseline_J3"],
            Kind::F64,
            "",
            "the baseline's expected values",
        ),
        Column::named(
            &["J1", "J2", "J3"],
            Kind::F64,
            "",
            "the design's expected values",
        ),
        Column::named(
            &["J1_improvement", "J2_improvement", "J3_improvement"],
            Kind::F64,
            "%",
            "the improvement",
        ),
        Column::named(
            &[col::FEASIBLE, cols::BASELINE_FEASIBLE],
            Kind::Bool,
            "",
            "the peak estimates within the limits",
        ),
    ];

    fn write(&self, b: &mut Builder) {
        b.s(col::DESIGN, &self.design.to_string());
        b.f(cols::SPEED, self.speed);
        b.s(cols::CLASS, &self.class.to_string());
        for (k, j) in J.iter().enumerate() {
            b.f(&format!("baseline_{j}"), self.baseline[k]);
            b.f(j, self.values[k]);
            b.f(&format!("{j}_improvement"), self.improvement[k]);
        }
        b.b(col::FEASIBLE, self.feasible);
        b.b(cols::BASELINE_FEASIBLE, self.baseline_feasible);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let design = super::design_id::read_column(c)?;
        let speed = c.f64(cols::SPEED)?;
        let class = c.str(cols::CLASS)?;
        let base: Vec<&[f64]> = J
            .iter()
            .map(|j| c.f64(&format!("baseline_{j}")))
            .collect::<Result<_>>()?;
        let val: Vec<&[f64]> = J.iter().map(|j| c.f64(j)).collect::<Result<_>>()?;
        let imp: Vec<&[f64]> = J
            .iter()
            .map(|j| c.f64(&format!("{j}_improvement")))
            .collect::<Result<_>>()?;
        let (feasible, bf) = (c.bool(col::FEASIBLE)?, c.bool(cols::BASELINE_FEASIBLE)?);
        (0..c.height())
            .map(|i| {
                let mut chars = class[i].chars();
                let (Some(letter), None) = (chars.next(), chars.next()) else {
                    return Err(c.error(format!(
                        "column `{}`: expected one ISO class letter, got `{}`",
                        cols::CLASS,
                        class[i]
                    )));
                };
                Ok(SpeedClassRow {
                    design: design[i].clone(),
                    speed: speed[i],
                    class: letter,
                    baseline: std::array::from_fn(|k| base[k][i]),
                    values: std::array::from_fn(|k| val[k][i]),
                    improvement: std::array::from_fn(|k| imp[k][i]),
                    feasible: feasible[i],
                    baseline_feasible: bf[i],
                })
            })
            .collect()
    }
}
