//! `designs.parquet`: the baseline and every named design on every road set.

use crate::error::Result;
use crate::model::{Metrics, Suspension};

use super::codec::Part;
use super::columns::{is_metric, Column, Kind};
use super::key::col;
use super::table::{Builder, Columns};
use super::values::MetricsPart;
use super::DesignId;

/// The name of wheel `w`'s (0-based) stiffness column.
fn stiffness_column(w: usize) -> String {
    format!("stiffness_{}", w + 1)
}

/// The name of wheel `w`'s (0-based) damping column.
fn damping_column(w: usize) -> String {
    format!("damping_{}", w + 1)
}

/// One design simulated on one road set of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRow {
    /// The variant's name.
    pub variant: String,
    /// The road set's name.
    pub road: String,
    /// `baseline` or a key of the spec's `designs:`.
    pub design: DesignId,
    /// Its springs and dampers, per wheel.
    pub suspension: Suspension,
    /// Every metric on the road set.
    pub metrics: Metrics,
    /// Within every limit.
    pub feasible: bool,
}

crate::record! {
    DesignRow => "designs.parquet";
    [variant] = cell(col::VARIANT, "", ""),
    [road] = cell(col::ROAD, "", ""),
    [design] = cell(col::DESIGN, "", ""),
    [suspension] = part(Wheels, (), &[
        Column::named(&["stiffness_1", "stiffness_2", "stiffness_3", "stiffness_4"], Kind::F64, "N/m", "per wheel (1 FL, 2 FR, 3 RR, 4 RL)"),
        Column::named(&["damping_1", "damping_2", "damping_3", "damping_4"], Kind::F64, "Ns/m", "per wheel"),
    ]),
    [metrics] = part(MetricsPart, (), &[Column::family("metrics", is_metric, Kind::F64, "", "as in `fronts.parquet`")]),
    [feasible] = cell(col::FEASIBLE, "", ""),
}

/// A design's spring and damper at each wheel (not its own bars or
/// rebound ratios: the spec has them).
pub struct Wheels;

impl Part for Wheels {
    type Value = Suspension;
    type Ctx = ();
    type Reader<'c> = (Vec<&'c [f64]>, Vec<&'c [f64]>);
    fn put(s: &Suspension, b: &mut Builder, _: ()) {
        for w in 0..4 {
            b.f(&stiffness_column(w), s.stiffness[w]);
        }
        for w in 0..4 {
            b.f(&damping_column(w), s.damping[w]);
        }
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        let k = (0..4)
            .map(|w| c.f64(&stiffness_column(w)))
            .collect::<Result<_>>()?;
        let d = (0..4)
            .map(|w| c.f64(&damping_column(w)))
            .collect::<Result<_>>()?;
        Ok((k, d))
    }
    fn get<'c>(r: &mut Self::Reader<'c>, _: &'c Columns, i: usize, _: ()) -> Result<Suspension> {
        let (k, d) = r;
        Ok(Suspension {
            stiffness: std::array::from_fn(|w| k[w][i]),
            damping: std::array::from_fn(|w| d[w][i]),
            anti_roll_bar: None,
            rebound_ratio: None,
        })
    }
}
