//! `linearised.parquet`: for a car with a nonlinear element, the report's
//! designs on each sampled road set as written, under the car as specified
//! and under its linearisation (the design's mean damping, linear in
//! velocity, two-sided tyres, no stops: the car the paper's equations and
//! the linear tools describe), so the report can say what a linear model
//! misjudges.

use crate::model::Metrics;

use super::columns::{is_metric, Column, Kind};
use super::key::col;
use super::values::MetricsPart;
use super::DesignId;

/// Column names of this file besides the metrics.
pub mod cols {
    /// Which car: the linearisation or the car as specified.
    pub const LINEARISED: &str = "linearised";
}

/// One design on one road set under one of the two cars.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearisedRow {
    /// The variant whose road set and car it is.
    pub variant: String,
    /// The road set (its realisation as written).
    pub road: String,
    /// The baseline, a named design, or an algorithm's median-seed pick.
    pub design: DesignId,
    /// True under the linearised car, false under the car as specified.
    pub linearised: bool,
    /// Every metric under that car.
    pub metrics: Metrics,
}

crate::record! {
    LinearisedRow => "linearised.parquet";
    [variant] = cell(col::VARIANT, "", ""),
    [road] = cell(col::ROAD, "", ""),
    [design] = cell(col::DESIGN, "", "`baseline`, a `designs:` name, or `<variant>/<algorithm>` (the median seed's pick)"),
    [linearised] = cell(cols::LINEARISED, "", "false: the car as specified, its nonlinear elements and all; true: its linearisation (the design's mean damping, linear in velocity, two-sided tyres, no stops)"),
    [metrics] = part(MetricsPart, (), &[Column::family("metrics", is_metric, Kind::F64, "", "as in `fronts.parquet`, under that car")]),
}
