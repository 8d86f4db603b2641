//! `timeseries.parquet`: every time step of the designs the report's time
//! histories show, one record per design and road set.

use crate::error::Result;
use crate::model::Trace;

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

impl Record for TraceRecord {
    const FILE: &'static str = "timeseries.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::VARIANT, col::ROAD], Kind::Str, "", ""),
        Column::named(
            &[col::DESIGN],
            Kind::Str,
            "",
            "`baseline`, a named design, or `<variant>/<algorithm>`",
        ),
        Column::named(&[cols::T], Kind::F64, "s", ""),
        Column::named(
            &["road_1", "road_2", "road_3", "road_4"],
            Kind::F64,
            "m",
            "road height under each wheel",
        ),
        Column::named(&[cols::HEAVE], Kind::F64, "m", "x_c"),
        Column::named(&[cols::ROLL, cols::PITCH], Kind::F64, "rad", "θx, θy"),
        Column::named(&[cols::ACCEL], Kind::F64, "m/s²", "ẍ_c"),
        Column::named(
            &[cols::ROLL_ACCEL, cols::PITCH_ACCEL],
            Kind::F64,
            "rad/s²",
            "θ̈x, θ̈y (a seat at (x, y) feels ẍ_c − y·θ̈x − x·θ̈y)",
        ),
        Column::named(
            &[
                "tire_deflection_1",
                "tire_deflection_2",
                "tire_deflection_3",
                "tire_deflection_4",
            ],
            Kind::F64,
            "m",
            "x_wi − x_ri",
        ),
        Column::named(
            &[
                "suspension_deflection_1",
                "suspension_deflection_2",
                "suspension_deflection_3",
                "suspension_deflection_4",
            ],
            Kind::F64,
            "m",
            "δ_i",
        ),
        Column::family(
            "`seat_accel_<seat>`, one per seat with its own mass",
            cols::is_seat_accel,
            Kind::F64,
            "m/s²",
            "the seat mass's vertical acceleration on its cushion (what its occupant feels); none without a seat mass",
        ),
    ];

    fn write(&self, b: &mut Builder) {
        let t = &self.trace;
        for k in 0..t.time.len() {
            b.s(col::VARIANT, &self.variant);
            b.s(col::ROAD, &self.road);
            b.s(col::DESIGN, &self.design.to_string());
            b.f(cols::T, t.time[k]);
            for w in 0..4 {
                b.f(&cols::road(w), t.road[w][k]);
            }
            b.f(cols::HEAVE, t.heave[k]);
            b.f(cols::ROLL, t.roll[k]);
            b.f(cols::PITCH, t.pitch[k]);
            b.f(cols::ACCEL, t.accel[k]);
            b.f(cols::ROLL_ACCEL, t.roll_accel[k]);
            b.f(cols::PITCH_ACCEL, t.pitch_accel[k]);
            for w in 0..4 {
                b.f(&cols::tire_deflection(w), t.tire_deflection[w][k]);
            }
            for w in 0..4 {
                b.f(
                    &cols::suspension_deflection(w),
                    t.suspension_deflection[w][k],
                );
            }
            for (seat, a) in &t.seat_masses {
                b.f(&cols::seat_accel(seat), a[k]);
            }
            b.end();
        }
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let variant = c.str(col::VARIANT)?;
        let road = c.str(col::ROAD)?;
        let design = super::design_id::read_column(c)?;
        let per_wheel = |name: fn(usize) -> String| -> Result<Vec<&[f64]>> {
            (0..4).map(|w| c.f64(&name(w))).collect()
        };
        let (t, heave, roll, pitch, accel) = (
            c.f64(cols::T)?,
            c.f64(cols::HEAVE)?,
            c.f64(cols::ROLL)?,
            c.f64(cols::PITCH)?,
            c.f64(cols::ACCEL)?,
        );
        let (roll_accel, pitch_accel) = (c.f64(cols::ROLL_ACCEL)?, c.f64(cols::PITCH_ACCEL)?);
        let (rd, tire, susp) = (
            per_wheel(cols::road)?,
            per_wheel(cols::tire_deflection)?,
            per_wheel(cols::suspension_deflection)?,
        );
        let seats = c.f64_where(cols::is_seat_accel)?;
        let mut out: Vec<TraceRecord> = Vec::new();
        for i in 0..c.height() {
            let same = out.last().is_some_and(|r| {
                r.variant == variant[i] && r.road == road[i] && r.design == design[i]
            });
            if !same {
                out.push(TraceRecord {
                    variant: variant[i].clone(),
                    road: road[i].clone(),
                    design: design[i].clone(),
                    trace: Trace {
                        seat_masses: seats
                            .iter()
                            .map(|(n, _)| (n[cols::SEAT_ACCEL.len()..].to_string(), Vec::new()))
                            .collect(),
                        ..Trace::default()
                    },
                });
            }
            let tr = &mut out.last_mut().expect("just pushed").trace;
            tr.time.push(t[i]);
            tr.heave.push(heave[i]);
            tr.roll.push(roll[i]);
            tr.pitch.push(pitch[i]);
            tr.accel.push(accel[i]);
            tr.roll_accel.push(roll_accel[i]);
            tr.pitch_accel.push(pitch_accel[i]);
            for w in 0..4 {
                tr.road[w].push(rd[w][i]);
                tr.tire_deflection[w].push(tire[w][i]);
                tr.suspension_deflection[w].push(susp[w][i]);
            }
            for ((_, a), (_, v)) in tr.seat_masses.iter_mut().zip(&seats) {
                a.push(v[i]);
            }
        }
        Ok(out)
    }
}
