//! `designs.parquet`: the baseline and every named design on every road set.

use crate::error::Result;
use crate::model::{Metrics, Suspension};

use super::columns::{is_metric, Column, Kind};
use super::key::col;
use super::table::{Builder, Columns};
use super::values::{write_metrics, MetricColumns};
use super::DesignId;
use super::Record;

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

impl Record for DesignRow {
    const FILE: &'static str = "designs.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::VARIANT, col::ROAD, col::DESIGN], Kind::Str, "", ""),
        Column::named(
            &["stiffness_1", "stiffness_2", "stiffness_3", "stiffness_4"],
            Kind::F64,
            "N/m",
            "per wheel (1 FL, 2 FR, 3 RR, 4 RL)",
        ),
        Column::named(
            &["damping_1", "damping_2", "damping_3", "damping_4"],
            Kind::F64,
            "Ns/m",
            "per wheel",
        ),
        Column::family(
            "metrics",
            is_metric,
            Kind::F64,
            "",
            "as in `fronts.parquet`",
        ),
        Column::named(&[col::FEASIBLE], Kind::Bool, "", ""),
    ];

    fn write(&self, b: &mut Builder) {
        b.s(col::VARIANT, &self.variant);
        b.s(col::ROAD, &self.road);
        b.s(col::DESIGN, &self.design.to_string());
        for w in 0..4 {
            b.f(&stiffness_column(w), self.suspension.stiffness[w]);
        }
        for w in 0..4 {
            b.f(&damping_column(w), self.suspension.damping[w]);
        }
        write_metrics(b, &self.metrics);
        b.b(col::FEASIBLE, self.feasible);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let variant = c.str(col::VARIANT)?;
        let road = c.str(col::ROAD)?;
        let design = super::design_id::read_column(c)?;
        let k: Vec<&[f64]> = (0..4)
            .map(|w| c.f64(&stiffness_column(w)))
            .collect::<Result<_>>()?;
        let d: Vec<&[f64]> = (0..4)
            .map(|w| c.f64(&damping_column(w)))
            .collect::<Result<_>>()?;
        let metrics = MetricColumns::new(c)?;
        let feasible = c.bool(col::FEASIBLE)?;
        Ok((0..c.height())
            .map(|i| DesignRow {
                variant: variant[i].clone(),
                road: road[i].clone(),
                design: design[i].clone(),
                suspension: Suspension {
                    stiffness: std::array::from_fn(|w| k[w][i]),
                    damping: std::array::from_fn(|w| d[w][i]),
                    anti_roll_bar: None,
                    rebound_ratio: None,
                },
                metrics: metrics.get(i),
                feasible: feasible[i],
            })
            .collect())
    }
}
