//! `scenarios.parquet`: with `scenarios:`, the baseline, every named design
//! and every run's selected design in each scenario of the road set it was
//! tuned on (realisation × load × speed), the values the statistic was taken
//! over.

use crate::error::Result;
use crate::model::Metrics;

use super::codec::{Cell, Part};
use super::columns::{is_metric, Column, Kind};
use super::key::{col, parse_algorithm};
use super::table::{Builder, Columns};
use super::values::MetricsPart;
use super::DesignId;

/// Column names of this file besides the metrics.
pub mod cols {
    /// The scenario's realisation of the road set: 0, the road as written
    /// (K = 1), or the road realisation of the run's seed's own set (K ≥ 2);
    /// null on a stationary road set.
    pub const REALISATION: &str = "realisation";
    /// The load's name (`vehicle` for the vehicle as written).
    pub const LOAD: &str = "load";
    /// The speed in m/s.
    pub const SPEED: &str = "speed";
    /// How long the scenario's run lasts.
    pub const DURATION: &str = "duration";
    /// The scenario's weight (a road set's scenarios sum to 1).
    pub const WEIGHT: &str = "weight";
}

/// One design in one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRow {
    /// The variant.
    pub variant: String,
    /// The road set.
    pub road: String,
    /// The baseline, a named design or one seed's selected design (which
    /// fills the `algorithm` and `seed` columns; `""` and null for the others).
    pub design: DesignId,
    /// The realisation; `None` on a stationary road set (it has none).
    pub realisation: Option<u64>,
    /// The load's name.
    pub load: String,
    /// The speed in m/s.
    pub speed: f64,
    /// How long the scenario's run lasts, s: the road as written's distance
    /// over its speed.
    pub duration: f64,
    /// The scenario's weight.
    pub weight: f64,
    /// Every metric in this scenario.
    pub metrics: Metrics,
    /// Within every limit in this scenario.
    pub feasible: bool,
}

crate::record! {
    ScenarioRow => "scenarios.parquet";
    [variant] = cell(col::VARIANT, "", ""),
    [road, design] = part(RoadAndRun, (), &[
        Column::named(&[col::ALGORITHM], Kind::Str, "", "a selected design's run; `\"\"` for the others"),
        Column::named(&[col::SEED], Kind::OptI64, "", "a selected design's run; null for the others"),
        Column::named(&[col::ROAD], Kind::Str, "", ""),
        Column::named(&[col::DESIGN], Kind::Str, "", "`baseline`, a `designs:` name, or `<variant>/<algorithm>/seed<seed>`"),
    ]),
    [realisation] = cell(cols::REALISATION, "", "the road realisation driven: 0 (the road as written, K = 1) or one of the run's seed's own K (`evaluate --realisation` simulates it; the baseline and named designs have rows on every seed's); null on a stationary road set"),
    [load] = cell(cols::LOAD, "", "the load's name; `vehicle` for the vehicle as written"),
    [speed] = cell(cols::SPEED, "m/s", ""),
    [duration] = cell(cols::DURATION, "s", "every speed drives the distance `vehicle.speed × simulation.duration` of the spec as written, so the run lasts that distance over `speed` (rounded to whole steps)"),
    [weight] = cell(cols::WEIGHT, "", "1/K × the load's × the speed's normalised weight: a design's rows on a road set sum to 1"),
    [metrics] = part(MetricsPart, (), &[Column::family("metrics", is_metric, Kind::F64, "", "as in `fronts.parquet`, in this scenario (expected values on a stationary road set)")]),
    [feasible] = cell(col::FEASIBLE, "", "within every limit in this scenario"),
}

/// The road set and the design with the run that selected it: the design's
/// algorithm (`""` for the others) and seed (null), then the road set and
/// the design, whose name must say what the first two do.
pub struct RoadAndRun;

impl Part for RoadAndRun {
    type Value = (String, DesignId);
    type Ctx = ();
    type Reader<'c> = (&'c [String], Vec<Option<i64>>, &'c [String], Vec<DesignId>);
    fn put(v: &(String, DesignId), b: &mut Builder, _: ()) {
        let (road, design) = v;
        let sel = design.seeded();
        b.s(col::ALGORITHM, sel.map(|s| s.0.name()).unwrap_or(""));
        b.oi(col::SEED, sel.map(|s| s.1 as i64));
        b.s(col::ROAD, road);
        b.s(col::DESIGN, &design.to_string());
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        Ok((
            c.str(col::ALGORITHM)?,
            c.opt_i64(col::SEED)?,
            c.str(col::ROAD)?,
            Cell::column(c, col::DESIGN)?,
        ))
    }
    fn get<'c>(r: &mut Self::Reader<'c>, c: &'c Columns, i: usize, _: ()) -> Result<Self::Value> {
        let (algorithm, seed, road, design) = r;
        let written = match (algorithm[i].as_str(), seed[i]) {
            ("", None) => None,
            (a, Some(s)) if !a.is_empty() && s >= 0 => Some((parse_algorithm(c, a)?, s as u64)),
            _ => {
                return Err(c.error(format!(
                    "row {i}: `algorithm` and `seed` must both be set (a selected design) or both empty"
                )))
            }
        };
        let d = design[i].clone();
        if d.seeded() != written {
            return Err(c.error(format!(
                "row {i}: design `{d}` disagrees with its `algorithm` and `seed` columns"
            )));
        }
        Ok((road[i].clone(), d))
    }
}
