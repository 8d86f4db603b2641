//! `timeseries.parquet`: every time step of the designs the report's time
//! histories show, one record per design and road set.

use crate::error::Result;
use crate::model::Trace;

use super::codec::Part;
use super::columns::{Column, Kind};
use super::key::col;
use super::table::{Builder, Columns};
use super::DesignId;
use super::Record;

/// Column names of this file.
pub mod cols {
    /// Time in s.
    pub const T: &str = "t";
    /// Body heave `x_c` in m.
    pub const HEAVE: &str = "heave";
    /// Roll `θx` in rad.
    pub const ROLL: &str = "roll";
    /// Pitch `θy` in rad.
    pub const PITCH: &str = "pitch";
    /// Body acceleration `ẍ_c` in m/s².
    pub const ACCEL: &str = "accel";
    /// Roll acceleration `θ̈x` in rad/s².
    pub const ROLL_ACCEL: &str = "roll_accel";
    /// Pitch acceleration `θ̈y` in rad/s².
    pub const PITCH_ACCEL: &str = "pitch_accel";

    /// Road height under wheel `w` (0-based).
    pub fn road(w: usize) -> String {
        format!("road_{}", w + 1)
    }

    /// Tire deflection of wheel `w` (0-based).
    pub fn tire_deflection(w: usize) -> String {
        format!("tire_deflection_{}", w + 1)
    }

    /// Suspension deflection of wheel `w` (0-based).
    pub fn suspension_deflection(w: usize) -> String {
        format!("suspension_deflection_{}", w + 1)
    }

    /// The prefix of a seat mass's acceleration column, `seat_accel_<seat>`.
    pub const SEAT_ACCEL: &str = "seat_accel_";

    /// A seat mass's acceleration column (`seat_accel_driver`).
    pub fn seat_accel(seat: &str) -> String {
        format!("{SEAT_ACCEL}{seat}")
    }

    /// True for a seat mass's acceleration column.
    pub fn is_seat_accel(name: &str) -> bool {
        name.strip_prefix(SEAT_ACCEL).is_some_and(|s| !s.is_empty())
    }
}

/// The time histories of one design on one road set.
#[derive(Debug, Clone)]
pub struct TraceRecord {
    /// The variant whose road set it is.
    pub variant: String,
    /// The road set's name.
    pub road: String,
    /// `baseline`, a named design, or `<variant>/<algorithm>` for a selected design.
    pub design: DesignId,
    /// Every time step.
    pub trace: Trace,
}

/// One time step of one design's record: a row of `timeseries.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceSample {
    /// The variant whose road set it is.
    pub variant: String,
    /// The road set's name.
    pub road: String,
    /// Whose response it is.
    pub design: DesignId,
    /// Time, s.
    pub t: f64,
    /// Road height under each wheel, m.
    pub road_height: [f64; 4],
    /// Body heave `x_c`, m.
    pub heave: f64,
    /// Roll `θx`, rad.
    pub roll: f64,
    /// Pitch `θy`, rad.
    pub pitch: f64,
    /// Body acceleration `ẍ_c`, m/s².
    pub accel: f64,
    /// Roll acceleration, rad/s².
    pub roll_accel: f64,
    /// Pitch acceleration, rad/s².
    pub pitch_accel: f64,
    /// Each tyre's deflection, m.
    pub tire_deflection: [f64; 4],
    /// Each suspension's deflection, m.
    pub suspension_deflection: [f64; 4],
    /// Each seat mass's acceleration, by seat.
    pub seat_accel: Vec<(String, f64)>,
}

crate::record! {
    TraceSample => "timeseries.parquet";
    [variant] = cell(col::VARIANT, "", ""),
    [road] = cell(col::ROAD, "", ""),
    [design] = cell(col::DESIGN, "", "`baseline`, a named design, or `<variant>/<algorithm>`"),
    [t] = cell(cols::T, "s", ""),
    [road_height] = part(PerWheel<RoadHeight>, (), &[Column::named(&["road_1", "road_2", "road_3", "road_4"], Kind::F64, "m", "road height under each wheel")]),
    [heave] = cell(cols::HEAVE, "m", "x_c"),
    [roll] = cell(cols::ROLL, "rad", "θx, θy"),
    [pitch] = cell(cols::PITCH, "rad", "θx, θy"),
    [accel] = cell(cols::ACCEL, "m/s²", "ẍ_c"),
    [roll_accel] = cell(cols::ROLL_ACCEL, "rad/s²", "θ̈x, θ̈y (a seat at (x, y) feels ẍ_c − y·θ̈x − x·θ̈y)"),
    [pitch_accel] = cell(cols::PITCH_ACCEL, "rad/s²", "θ̈x, θ̈y (a seat at (x, y) feels ẍ_c − y·θ̈x − x·θ̈y)"),
    [tire_deflection] = part(PerWheel<TireDeflection>, (), &[Column::named(&["tire_deflection_1", "tire_deflection_2", "tire_deflection_3", "tire_deflection_4"], Kind::F64, "m", "x_wi − x_ri")]),
    [suspension_deflection] = part(PerWheel<SuspensionDeflection>, (), &[Column::named(&["suspension_deflection_1", "suspension_deflection_2", "suspension_deflection_3", "suspension_deflection_4"], Kind::F64, "m", "δ_i")]),
    [seat_accel] = part(SeatAccels, (), &[Column::family("`seat_accel_<seat>`, one per seat with its own mass", cols::is_seat_accel, Kind::F64, "m/s²", "the seat mass's vertical acceleration on its cushion (what its occupant feels); none without a seat mass")]),
}

/// How a per-wheel quantity's four columns are named.
pub trait WheelColumns {
    /// The column of wheel `w` (0-based).
    fn name(w: usize) -> String;
}

/// `road_1` … `road_4`.
pub struct RoadHeight;
impl WheelColumns for RoadHeight {
    fn name(w: usize) -> String {
        cols::road(w)
    }
}

/// `tire_deflection_1` … `tire_deflection_4`.
pub struct TireDeflection;
impl WheelColumns for TireDeflection {
    fn name(w: usize) -> String {
        cols::tire_deflection(w)
    }
}

/// `suspension_deflection_1` … `suspension_deflection_4`.
pub struct SuspensionDeflection;
impl WheelColumns for SuspensionDeflection {
    fn name(w: usize) -> String {
        cols::suspension_deflection(w)
    }
}

/// One value per wheel, in four columns named by `N`.
pub struct PerWheel<N>(std::marker::PhantomData<N>);

impl<N: WheelColumns> Part for PerWheel<N> {
    type Value = [f64; 4];
    type Ctx = ();
    type Reader<'c> = Vec<&'c [f64]>;
    fn put(v: &[f64; 4], b: &mut Builder, _: ()) {
        for (w, x) in v.iter().enumerate() {
            b.f(&N::name(w), *x);
        }
    }
    fn reader(c: &Columns) -> Result<Vec<&[f64]>> {
        (0..4).map(|w| c.f64(&N::name(w))).collect()
    }
    fn get<'c>(r: &mut Vec<&'c [f64]>, _: &'c Columns, i: usize, _: ()) -> Result<[f64; 4]> {
        Ok(std::array::from_fn(|w| r[w][i]))
    }
}

/// Each seat mass's acceleration, `seat_accel_<seat>`, in the order written.
pub struct SeatAccels;

impl Part for SeatAccels {
    type Value = Vec<(String, f64)>;
    type Ctx = ();
    type Reader<'c> = Vec<(String, &'c [f64])>;
    fn put(v: &Vec<(String, f64)>, b: &mut Builder, _: ()) {
        for (seat, a) in v {
            b.f(&cols::seat_accel(seat), *a);
        }
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        c.f64_where(cols::is_seat_accel)
    }
    fn get<'c>(r: &mut Self::Reader<'c>, _: &'c Columns, i: usize, _: ()) -> Result<Self::Value> {
        Ok(r.iter()
            .map(|(n, v)| (n[cols::SEAT_ACCEL.len()..].to_string(), v[i]))
            .collect())
    }
}

/// A design's record is its samples, one row each, in time order; reading
/// groups consecutive rows of the same variant, road set and design.
impl Record for TraceRecord {
    const FILE: &'static str = TraceSample::FILE;

    fn columns() -> Vec<Column> {
        TraceSample::columns()
    }

    fn write(&self, b: &mut Builder) {
        let t = &self.trace;
        for k in 0..t.time.len() {
            TraceSample {
                variant: self.variant.clone(),
                road: self.road.clone(),
                design: self.design.clone(),
                t: t.time[k],
                road_height: std::array::from_fn(|w| t.road[w][k]),
                heave: t.heave[k],
                roll: t.roll[k],
                pitch: t.pitch[k],
                accel: t.accel[k],
                roll_accel: t.roll_accel[k],
                pitch_accel: t.pitch_accel[k],
                tire_deflection: std::array::from_fn(|w| t.tire_deflection[w][k]),
                suspension_deflection: std::array::from_fn(|w| t.suspension_deflection[w][k]),
                seat_accel: t
                    .seat_masses
                    .iter()
                    .map(|(seat, a)| (seat.clone(), a[k]))
                    .collect(),
            }
            .write(b);
        }
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let mut out: Vec<TraceRecord> = Vec::new();
        for s in TraceSample::read(c)? {
            let same = out.last().is_some_and(|r| {
                r.variant == s.variant && r.road == s.road && r.design == s.design
            });
            if !same {
                out.push(TraceRecord {
                    variant: s.variant.clone(),
                    road: s.road.clone(),
                    design: s.design.clone(),
                    trace: Trace {
                        seat_masses: s
                            .seat_accel
                            .iter()
                            .map(|(seat, _)| (seat.clone(), Vec::new()))
                            .collect(),
                        ..Trace::default()
                    },
                });
            }
            let tr = &mut out.last_mut().expect("just pushed").trace;
            tr.time.push(s.t);
            tr.heave.push(s.heave);
            tr.roll.push(s.roll);
            tr.pitch.push(s.pitch);
            tr.accel.push(s.accel);
            tr.roll_accel.push(s.roll_accel);
            tr.pitch_accel.push(s.pitch_accel);
            for w in 0..4 {
                tr.road[w].push(s.road_height[w]);
                tr.tire_deflection[w].push(s.tire_deflection[w]);
                tr.suspension_deflection[w].push(s.suspension_deflection[w]);
            }
            for ((_, a), (_, v)) in tr.seat_masses.iter_mut().zip(&s.seat_accel) {
                a.push(*v);
            }
        }
        Ok(out)
    }
}
