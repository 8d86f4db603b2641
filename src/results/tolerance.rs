//! `tolerance.parquet` (with `tolerances:`): each verdict candidate's design
//! drawn within its manufacturing tolerances, every draw's delivered gain on
//! the verdict's evaluation set (the report road's fresh realisations, under
//! the conditions the verdict weighs), paired with the baseline on each.

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::model::Metric;

use super::columns::{is_improvement, Column, Kind};
use super::generalisation::cols::TUNED_ON;
use super::key::{col, parse_algorithm};
use super::selected::improvement_column;
use super::table::{Builder, Columns};
use super::values::{per_metric_columns, per_metric_row, write_per_metric};
use super::Record;

/// Column names of this file besides the shared ones.
pub mod cols {
    /// The draw: 0 is the design as picked, 1 … N the draws.
    pub const DRAW: &str = "draw";
    /// The share of the realisations on which the drawn design is within every limit.
    pub const FEASIBLE_SHARE: &str = "feasible_share";
}

/// One draw of one candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceRow {
    /// The variant the candidate comes from.
    pub variant: String,
    /// The road set evaluated on (the report's).
    pub road: String,
    /// The road set the candidate was tuned on.
    pub tuned_on: String,
    /// Its algorithm.
    pub algorithm: AlgorithmKind,
    /// The run (seed) whose selected design it is: the median seed's.
    pub seed: u64,
    /// 0: the design as picked; 1 … N: a draw within the tolerances.
    pub draw: u64,
    /// The mean over the realisations of `100·(baseline − design)/baseline`,
    /// in [`Metric::ALL`]'s order.
    pub delivered: [f64; Metric::COUNT],
    /// The share of the realisations within every limit.
    pub feasible_share: f64,
}

impl ToleranceRow {
    /// The delivered gain of one metric.
    pub fn delivered_of(&self, m: Metric) -> f64 {
        let k = Metric::ALL
            .iter()
            .position(|x| *x == m)
            .expect("every metric");
        self.delivered[k]
    }
}

impl Record for ToleranceRow {
    const FILE: &'static str = "tolerance.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::VARIANT, col::ROAD], Kind::Str, "", "the candidate's variant; `road`: the road set evaluated on (the report's)"),
        Column::named(&[TUNED_ON], Kind::Str, "", "the road set the candidate was tuned on"),
        Column::named(&[col::ALGORITHM], Kind::Str, "", "the candidate's algorithm"),
        Column::named(&[col::SEED], Kind::I64, "", "the run whose selected design it is (the median seed's)"),
        Column::named(&[cols::DRAW], Kind::I64, "", "0: the design as picked; 1 … N: a draw, every variable times an independent uniform factor in 1 ± its tolerance"),
        Column::family("`J1_improvement`, … (every metric)", is_improvement, Kind::F64, "%", "mean over the fresh realisations of the gain over the baseline on the same realisation"),
        Column::named(&[cols::FEASIBLE_SHARE], Kind::F64, "", "share of the realisations within every limit"),
    ];

    fn write(&self, b: &mut Builder) {
        b.s(col::VARIANT, &self.variant);
        b.s(col::ROAD, &self.road);
        b.s(TUNED_ON, &self.tuned_on);
        b.s(col::ALGORITHM, self.algorithm.name());
        b.i(col::SEED, self.seed as i64);
        b.i(cols::DRAW, self.draw as i64);
        write_per_metric(b, &self.delivered, improvement_column);
        b.f(cols::FEASIBLE_SHARE, self.feasible_share);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let (variant, road, tuned_on, algorithm) = (
            c.str(col::VARIANT)?,
            c.str(col::ROAD)?,
            c.str(TUNED_ON)?,
            c.str(col::ALGORITHM)?,
        );
        let (seed, draw) = (c.count(col::SEED)?, c.count(cols::DRAW)?);
        let delivered = per_metric_columns(c, improvement_column)?;
        let feasible = c.f64(cols::FEASIBLE_SHARE)?;
        (0..c.height())
            .map(|i| {
                Ok(ToleranceRow {
                    variant: variant[i].clone(),
                    road: road[i].clone(),
                    tuned_on: tuned_on[i].clone(),
                    algorithm: parse_algorithm(c, &algorithm[i])?,
                    seed: seed[i],
                    draw: draw[i],
                    delivered: per_metric_row(&delivered, i),
                    feasible_share: feasible[i],
                })
            })
            .collect()
    }
}
