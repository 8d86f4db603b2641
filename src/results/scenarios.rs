//! `scenarios.parquet`: with `scenarios:`, the baseline, every named design
//! and every run's selected design in each scenario of the road set it was
//! tuned on (realisation × load × speed), the values the statistic was taken
//! over.

use crate::error::Result;
use crate::model::Metrics;

use super::columns::{is_metric, Column, Kind};
use super::key::{col, parse_algorithm};
use super::table::{Builder, Columns};
use super::values::{write_metrics, MetricColumns};
use super::DesignId;
use super::Record;

/// Column names of this file besides the metrics.
pub mod cols {
    /// The scenario's realisation of the road set (0 … K − 1; null on a stationary road set).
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

impl Record for ScenarioRow {
    const FILE: &'static str = "scenarios.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::VARIANT], Kind::Str, "", ""),
        Column::named(&[col::ALGORITHM], Kind::Str, "", "a selected design's run; `\"\"` for the others"),
        Column::named(&[col::SEED], Kind::OptI64, "", "a selected design's run; null for the others"),
        Column::named(&[col::ROAD], Kind::Str, "", ""),
        Column::named(&[col::DESIGN], Kind::Str, "", "`baseline`, a `designs:` name, or `<variant>/<algorithm>/seed<seed>`"),
        Column::named(&[cols::REALISATION], Kind::OptI64, "", "k = 0 … K − 1 (0: the road as written); null on a stationary road set"),
        Column::named(&[cols::LOAD], Kind::Str, "", "the load's name; `vehicle` for the vehicle as written"),
        Column::named(&[cols::SPEED], Kind::F64, "m/s", ""),
        Column::named(&[cols::DURATION], Kind::F64, "s", "every speed drives the distance `vehicle.speed × simulation.duration` of the spec as written, so the run lasts that distance over `speed` (rounded to whole steps)"),
        Column::named(&[cols::WEIGHT], Kind::F64, "", "1/K × the load's × the speed's normalised weight: a design's rows on a road set sum to 1"),
        Column::family("metrics", is_metric, Kind::F64, "", "as in `fronts.parquet`, in this scenario (expected values on a stationary road set)"),
        Column::named(&[col::FEASIBLE], Kind::Bool, "", "within every limit in this scenario"),
    ];

    fn write(&self, b: &mut Builder) {
        let sel = self.design.seeded();
        b.s(col::VARIANT, &self.variant);
        b.s(col::ALGORITHM, sel.map(|s| s.0.name()).unwrap_or(""));
        b.oi(col::SEED, sel.map(|s| s.1 as i64));
        b.s(col::ROAD, &self.road);
        b.s(col::DESIGN, &self.design.to_string());
        b.oi(cols::REALISATION, self.realisation.map(|r| r as i64));
        b.s(cols::LOAD, &self.load);
        b.f(cols::SPEED, self.speed);
        b.f(cols::DURATION, self.duration);
        b.f(cols::WEIGHT, self.weight);
        write_metrics(b, &self.metrics);
        b.b(col::FEASIBLE, self.feasible);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let variant = c.str(col::VARIANT)?;
        let algorithm = c.str(col::ALGORITHM)?;
        let seed = c.opt_i64(col::SEED)?;
        let road = c.str(col::ROAD)?;
        let design = super::design_id::read_column(c)?;
        let realisation = c.opt_i64(cols::REALISATION)?;
        let load = c.str(cols::LOAD)?;
        let speed = c.f64(cols::SPEED)?;
        let duration = c.f64(cols::DURATION)?;
        let weight = c.f64(cols::WEIGHT)?;
        let metrics = MetricColumns::new(c)?;
        let feasible = c.bool(col::FEASIBLE)?;
        (0..c.height())
            .map(|i| {
                let written = match (algorithm[i].as_str(), seed[i]) {
                    ("", None) => None,
                    (a, Some(s)) if !a.is_empty() && s >= 0 => {
                        Some((parse_algorithm(c, a)?, s as u64))
                    }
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
                let realisation = match realisation[i] {
                    None => None,
                    Some(r) => Some(u64::try_from(r).map_err(|_| {
                        c.error(format!("row {i}: column `realisation`: expected a non-negative integer, got {r}"))
                    })?),
                };
                Ok(ScenarioRow {
                    variant: variant[i].clone(),
                    road: road[i].clone(),
                    design: d,
                    realisation,
                    load: load[i].clone(),
                    speed: speed[i],
                    duration: duration[i],
                    weight: weight[i],
                    metrics: metrics.get(i),
                    feasible: feasible[i],
                })
            })
            .collect()
    }
}
