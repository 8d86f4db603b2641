//! `generalisation.parquet`: the designs simulated on fresh realisations of
//! each road set (`validation: {realisations: R}`), realisation r drawing
//! every random segment's phases from the stream of (its seed, r) (r = 0: the
//! road as written).

use crate::algorithms::AlgorithmKind;
use crate::error::Result;
use crate::model::{Metric, Metrics};

use super::codec::{Cell, Part};
use super::columns::{is_improvement, is_metric, Column, Kind};
use super::key::{col, parse_algorithm};
use super::table::{Builder, Columns};
use super::values::{Improvements, MetricsPart};
use super::DesignId;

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

crate::record! {
    GeneralisationRow => "generalisation.parquet";
    [variant] = cell(col::VARIANT, "", "`road`: the road set validated on"),
    [road] = cell(col::ROAD, "", "`road`: the road set validated on"),
    [tuned_on] = cell(cols::TUNED_ON, "", "the road set the selected design was optimised on (`road` itself, or for instance a stationary road set); `road` for the baseline and named designs"),
    [design] = part(SeededDesign, (), &[
        Column::named(&[col::DESIGN], Kind::Str, "", "`baseline`, a `designs:` name, or `<variant>/<algorithm>/seed<seed>`"),
        Column::named(&[col::ALGORITHM], Kind::Str, "", "a selected design's run; `\"\"` for the others"),
        Column::named(&[col::SEED], Kind::I64, "", "a selected design's run; −1 for the others"),
    ]),
    [realisation] = cell(cols::REALISATION, "", "r"),
    [metrics] = part(MetricsPart, (), &[Column::family("metrics", is_metric, Kind::F64, "", "as in `fronts.parquet`")]),
    [feasible] = cell(col::FEASIBLE, "", ""),
    [improvement] = part(Improvements, (), &[Column::family("`J1_improvement`, … (every metric)", is_improvement, Kind::F64, "%", "against the baseline on the same realisation")]),
}

/// A design with the run that selected it: its `design` cell, then its
/// algorithm (`""` for the baseline and a named design) and seed (−1), which
/// must say what the design's name does.
pub struct SeededDesign;

impl Part for SeededDesign {
    type Value = DesignId;
    type Ctx = ();
    type Reader<'c> = (Vec<DesignId>, &'c [String], &'c [i64]);
    fn put(d: &DesignId, b: &mut Builder, _: ()) {
        let seeded = d.seeded();
        b.s(col::DESIGN, &d.to_string());
        b.s(col::ALGORITHM, seeded.map(|s| s.0.name()).unwrap_or(""));
        b.i(col::SEED, seeded.map(|s| s.1 as i64).unwrap_or(-1));
    }
    fn reader(c: &Columns) -> Result<Self::Reader<'_>> {
        Ok((
            Cell::column(c, col::DESIGN)?,
            c.str(col::ALGORITHM)?,
            c.i64(col::SEED)?,
        ))
    }
    fn get<'c>(r: &mut Self::Reader<'c>, c: &'c Columns, i: usize, _: ()) -> Result<DesignId> {
        let (design, algorithm, seed) = r;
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
        Ok(d)
    }
}
