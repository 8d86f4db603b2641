//! `generalisation.parquet`: the designs simulated on fresh realisations of
//! each road set (`validation: {realisations: R}`), realisation r drawing
//! every random segment's phases from the stream of (its seed, r) (r = 0: the
//! road as written).

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::model::{Metric, Metrics};

use super::columns::{is_improvement, is_metric, Column, Kind};
use super::key::{col, parse_algorithm};
use super::selected::improvement_column;
use super::table::{Builder, Columns};
use super::values::{
    per_metric_columns, per_metric_row, write_metrics, write_per_metric, MetricColumns,
};
use super::DesignId;
use super::Record;

/// Column names of this file besides the metrics.
pub mod cols {
    /// The realisation, 0 … R.
    pub const REALISATION: &str = "realisation";
    /// The road set the design was optimised on.
    pub const TUNED_ON: &str = "tuned_on";
}

/// One design on one realisation of one road set.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralisationRow {
    /// The variant whose road set it is.
    pub variant: String,
    /// The road set validated on (realisations of it).
    pub road: String,
    /// The road set a selected design was optimised on: `road` itself, or
    /// another (a stationary road set, with `validation: {on: [...]}`); for
    /// the baseline and the named designs, `road`.
    pub tuned_on: String,
    /// The baseline, a named design, or one seed's selected design (whose
    /// algorithm and seed also fill the `algorithm` and `seed` columns; `""`
    /// and −1 for the others).
    pub design: DesignId,
    /// Which realisation.
    pub realisation: u64,
    /// Every metric on it.
    pub metrics: Metrics,
    /// Within every limit.
    pub feasible: bool,
    /// `100·(baseline − design)/baseline` of every metric against the baseline
    /// on the same realisation, in [`Metric::ALL`]'s order.
    pub improvement: [f64; Metric::COUNT],
}

impl GeneralisationRow {
    /// The algorithm and seed of a selected design; `None` for the others.
    pub fn selected(&self) -> Option<(AlgorithmKind, u64)> {
        self.design.seeded()
    }

    /// The improvement of one metric.
    pub fn improvement_of(&self, m: Metric) -> f64 {
        let k = Metric::ALL
            .iter()
            .position(|x| *x == m)
            .expect("every metric");
        self.improvement[k]
    }
}

impl Record for GeneralisationRow {
    const FILE: &'static str = "generalisation.parquet";
    const COLUMNS: &'static [Column] = &[
        Column::named(&[col::VARIANT, col::ROAD], Kind::Str, "", "`road`: the road set validated on"),
        Column::named(&[cols::TUNED_ON], Kind::Str, "", "the road set the selected design was optimised on (`road` itself, or for instance a stationary road set); `road` for the baseline and named designs"),
        Column::named(&[col::DESIGN], Kind::Str, "", "`baseline`, a `designs:` name, or `<variant>/<algorithm>/seed<seed>`"),
        Column::named(&[col::ALGORITHM], Kind::Str, "", "a selected design's run; `\"\"` for the others"),
        Column::named(&[col::SEED], Kind::I64, "", "a selected design's run; −1 for the others"),
        Column::named(&[cols::REALISATION], Kind::I64, "", "r"),
        Column::family("metrics", is_metric, Kind::F64, "", "as in `fronts.parquet`"),
        Column::named(&[col::FEASIBLE], Kind::Bool, "", ""),
        Column::family("`J1_improvement`, … (every metric)", is_improvement, Kind::F64, "%", "against the baseline on the same realisation"),
    ];

    fn write(&self, b: &mut Builder) {
        b.s(col::VARIANT, &self.variant);
        b.s(col::ROAD, &self.road);
        b.s(cols::TUNED_ON, &self.tuned_on);
        b.s(col::DESIGN, &self.design.to_string());
        b.s(
            col::ALGORITHM,
            self.selected().map(|s| s.0.name()).unwrap_or(""),
        );
        b.i(col::SEED, self.selected().map(|s| s.1 as i64).unwrap_or(-1));
        b.i(cols::REALISATION, self.realisation as i64);
        write_metrics(b, &self.metrics);
        b.b(col::FEASIBLE, self.feasible);
        write_per_metric(b, &self.improvement, improvement_column);
        b.end();
    }

    fn read(c: &Columns) -> Result<Vec<Self>> {
        let (variant, road, design, algorithm) = (
            c.str(col::VARIANT)?,
            c.str(col::ROAD)?,
            super::design_id::read_column(c)?,
            c.str(col::ALGORITHM)?,
        );
        let tuned_on = c.str(cols::TUNED_ON)?;
        let seed = c.i64(col::SEED)?;
        let realisation = c.count(cols::REALISATION)?;
        let metrics = MetricColumns::new(c)?;
        let feasible = c.bool(col::FEASIBLE)?;
        let imp = per_metric_columns(c, improvement_column)?;
        (0..c.height())
            .map(|i| {
                Ok(GeneralisationRow {
                    variant: variant[i].clone(),
                    road: road[i].clone(),
                    tuned_on: tuned_on[i].clone(),
                    design: {
                        // The algorithm and seed columns must say what the design's name does.
                        let written = if algorithm[i].is_empty() {
                            None
                        } else {
                            Some((parse_algorithm(c, &algorithm[i])?, seed[i].max(0) as u64))
                        };
                        let d = design[i].clone();
                        if d.seeded() != written {
                            return Err(c.error(format!(
                                "row {i}: design `{d}` disagrees with its `algorithm` and `seed` columns"
                            )));
                        }
                        d
                    },
                    realisation: realisation[i],
                    metrics: metrics.get(i),
                    feasible: feasible[i],
                    improvement: per_metric_row(&imp, i),
                })
            })
            .collect()
    }
}
