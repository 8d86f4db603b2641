//! `frequency_response.parquet` and `speed_class.parquet`: what the linear
//! model says of the designs without any road sample. The first holds each
//! design's gains per unit road height against frequency; the second the
//! selected designs' expected improvement on stationary ISO roads over a grid
//! of speeds and classes, with feasibility under the peak estimate.

use crate::error::Result;
use crate::model::stationary::Gains;

use super::codec::Part;
use super::columns::{Column, Kind};
use super::key::col;
use super::table::{Builder, Columns};
use super::DesignId;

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

crate::record! {
    ResponseRow => "frequency_response.parquet";
    [design] = cell(col::DESIGN, "", "`baseline`, a `designs:` name, or `<variant>/<algorithm>`"),
    [frequency] = cell(cols::FREQUENCY, "Hz", ""),
    [gains] = part(GainsPart, (), &[
        Column::named(&[cols::ACCEL], Kind::F64, "(m/s²)/m", "body acceleration"),
        Column::named(&[cols::TIRE, cols::TRAVEL], Kind::F64, "m/m", "tire deflection and suspension travel summed over the wheels as J2 sums them"),
        Column::named(&[cols::PITCH, cols::ROLL], Kind::F64, "rad/m", ""),
    ]),
}

/// A design's gains per unit road height at one frequency, one column each.
pub struct GainsPart;

/// The gains' columns, in [`Gains`]' order.
const GAINS: [&str; 5] = [
    cols::ACCEL,
    cols::TIRE,
    cols::TRAVEL,
    cols::PITCH,
    cols::ROLL,
];

impl Part for GainsPart {
    type Value = Gains;
    type Ctx = ();
    type Reader<'c> = Vec<&'c [f64]>;
    fn put(g: &Gains, b: &mut Builder, _: ()) {
        for (name, v) in GAINS
            .iter()
            .zip([g.accel, g.tire, g.travel, g.pitch, g.roll])
        {
            b.f(name, v);
        }
    }
    fn reader(c: &Columns) -> Result<Vec<&[f64]>> {
        GAINS.iter().map(|n| c.f64(n)).collect()
    }
    fn get<'c>(g: &mut Vec<&'c [f64]>, _: &'c Columns, i: usize, _: ()) -> Result<Gains> {
        Ok(Gains {
            accel: g[0][i],
            tire: g[1][i],
            travel: g[2][i],
            pitch: g[3][i],
            roll: g[4][i],
        })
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

crate::record! {
    SpeedClassRow => "speed_class.parquet";
    [design] = cell(col::DESIGN, "", "as in `frequency_response.parquet`"),
    [speed] = cell(cols::SPEED, "m/s", ""),
    [class] = cell(cols::CLASS, "", "one letter"),
    [baseline, values, improvement] = part(Indices, (), &[
        Column::named(&["baseline_J1", "baseline_J2", "baseline_J3"], Kind::F64, "", "the baseline's expected values"),
        Column::named(&["J1", "J2", "J3"], Kind::F64, "", "the design's expected values"),
        Column::named(&["J1_improvement", "J2_improvement", "J3_improvement"], Kind::F64, "%", "the improvement"),
    ]),
    [feasible] = cell(col::FEASIBLE, "", "the peak estimates within the limits"),
    [baseline_feasible] = cell(cols::BASELINE_FEASIBLE, "", "the peak estimates within the limits"),
}

/// J1–J3 of the baseline and the design with the improvement, index by
/// index (`baseline_J1`, `J1`, `J1_improvement`, then J2's, J3's).
pub struct Indices;

impl Part for Indices {
    type Value = ([f64; 3], [f64; 3], [f64; 3]);
    type Ctx = ();
    type Reader<'c> = [Vec<&'c [f64]>; 3];
    fn put(v: &Self::Value, b: &mut Builder, _: ()) {
        let (base, values, imp) = v;
        for (k, j) in J.iter().enumerate() {
            b.f(&format!("baseline_{j}"), base[k]);
            b.f(j, values[k]);
            b.f(&format!("{j}_improvement"), imp[k]);
        }
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        let named = |name: &dyn Fn(&str) -> String| -> Result<Vec<&[f64]>> {
            J.iter().map(|j| c.f64(&name(j))).collect()
        };
        Ok([
            named(&|j| format!("baseline_{j}"))?,
            named(&|j| j.to_string())?,
            named(&|j| format!("{j}_improvement"))?,
        ])
    }
    fn get<'c>(r: &mut Self::Reader<'c>, _: &'c Columns, i: usize, _: ()) -> Result<Self::Value> {
        let [base, values, imp] = r;
        Ok((
            std::array::from_fn(|k| base[k][i]),
            std::array::from_fn(|k| values[k][i]),
            std::array::from_fn(|k| imp[k][i]),
        ))
    }
}
