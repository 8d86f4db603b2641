//! The parts of a row that differ by problem: a design's variables (named by
//! its grouping, or `x1`, `x2`, … for a benchmark) and what it scored (every car
//! metric, or a benchmark's `f1`, `f2`, …).

use crate::error::Result;
use crate::model::{Metric, Metrics};
use crate::problems::Grouping;

use super::table::{Builder, Columns};

/// What one design scored.
#[derive(Debug, Clone, PartialEq)]
pub enum Scores {
    /// Every metric of a car design on its road set (NaN where it has none).
    Car(Metrics),
    /// A benchmark's objective values.
    Benchmark(Vec<f64>),
}

impl Scores {
    /// The values of the given objectives: car metrics by name, or every
    /// benchmark objective.
    pub fn objectives(&self, car_objectives: &[Metric]) -> Vec<f64> {
        match self {
            Scores::Car(m) => car_objectives.iter().map(|o| o.of(m)).collect(),
            Scores::Benchmark(f) => f.clone(),
        }
    }

    /// The car metrics, if this is a car design.
    pub fn metrics(&self) -> Option<&Metrics> {
        match self {
            Scores::Car(m) => Some(m),
            Scores::Benchmark(_) => None,
        }
    }

    /// Writes the scores' columns of the current row.
    pub fn write(&self, b: &mut Builder) {
        match self {
            Scores::Car(m) => write_metrics(b, m),
            Scores::Benchmark(f) => {
                for (k, v) in f.iter().enumerate() {
                    b.f(&format!("f{}", k + 1), *v);
                }
            }
        }
    }
}

/// Writes every car metric, in [`Metric::ALL`]'s order: the eight every
/// simulation measures always, an extended one where it was measured (its
/// column is there only when a row has it, NaN in the others).
pub fn write_metrics(b: &mut Builder, m: &Metrics) {
    write_per_metric(b, &m.values(), |m| m.name().to_string());
}

/// Writes one value per metric under the column `name(metric)`, as
/// [`write_metrics`] does (an extended metric's only where it is not NaN).
pub fn write_per_metric(
    b: &mut Builder,
    values: &[f64; Metric::COUNT],
    name: impl Fn(Metric) -> String,
) {
    for (metric, v) in Metric::ALL.into_iter().zip(values) {
        if !(metric.is_extended() && v.is_nan()) {
            b.f(&name(metric), *v);
        }
    }
}

/// One column per metric named `name(metric)`: the eight every simulation
/// measures are required, an extended one is `None` where the file has none.
pub fn per_metric_columns(
    cols: &Columns,
    name: impl Fn(Metric) -> String,
) -> Result<Vec<Option<&[f64]>>> {
    Metric::ALL
        .iter()
        .map(|m| {
            if m.is_extended() {
                cols.f64_opt(&name(*m))
            } else {
                cols.f64(&name(*m)).map(Some)
            }
        })
        .collect()
}

/// Row `i` of [`per_metric_columns`]' columns (NaN where a column is absent).
pub fn per_metric_row(columns: &[Option<&[f64]>], i: usize) -> [f64; Metric::COUNT] {
    std::array::from_fn(|k| columns[k].map_or(f64::NAN, |c| c[i]))
}

/// Columns named `<prefix>1`, `<prefix>2`, … as long as they continue.
fn numbered<'a>(cols: &'a Columns, prefix: &str) -> Result<Vec<&'a [f64]>> {
    let mut out = Vec::new();
    while cols
        .table
        .get(&format!("{prefix}{}", out.len() + 1))
        .is_some()
    {
        out.push(cols.f64(&format!("{prefix}{}", out.len() + 1))?);
    }
    Ok(out)
}

/// Row `i` of numbered columns, without the NaN padding of shorter problems.
fn numbered_row(columns: &[&[f64]], i: usize) -> Vec<f64> {
    let mut v: Vec<f64> = columns.iter().map(|c| c[i]).collect();
    while v.last().is_some_and(|x| x.is_nan()) {
        v.pop();
    }
    v
}

/// The metric columns of a file, fetched once.
pub struct MetricColumns<'a>(Vec<Option<&'a [f64]>>);

impl<'a> MetricColumns<'a> {
    /// Fetches every car metric column; a missing one of the eight every
    /// simulation measures is an error naming it (an extended one reads NaN).
    pub fn new(cols: &'a Columns) -> Result<Self> {
        Ok(MetricColumns(per_metric_columns(cols, |m| {
            m.name().to_string()
        })?))
    }

    /// The metrics of row `i`.
    pub fn get(&self, i: usize) -> Metrics {
        Metrics::from_values(per_metric_row(&self.0, i))
    }
}

/// Reads variables and scores of the rows of one file, whatever problem each row is of.
pub struct DesignColumns<'a> {
    cols: &'a Columns,
    xs: Vec<&'a [f64]>,
    fs: Vec<&'a [f64]>,
    metrics: Option<MetricColumns<'a>>,
}

impl<'a> DesignColumns<'a> {
    /// Fetches the columns lazily needed by car and benchmark rows.
    pub fn new(cols: &'a Columns) -> Result<Self> {
        Ok(DesignColumns {
            cols,
            xs: numbered(cols, "x")?,
            fs: numbered(cols, "f")?,
            metrics: None,
        })
    }

    /// The variables of row `i` of a design of `grouping` (a benchmark's: `None`).
    pub fn variables_of(&self, grouping: Option<Grouping>, i: usize) -> Result<Vec<f64>> {
        match grouping {
            Some(g) => g
                .variables()
                .iter()
                .map(|n| Ok(self.cols.f64(n)?[i]))
                .collect(),
            None => Ok(numbered_row(&self.xs, i)),
        }
    }

    /// The scores of row `i`: every car metric when `car`, else a benchmark's objectives.
    pub fn scores_of(&mut self, car: bool, i: usize) -> Result<Scores> {
        if car {
            if self.metrics.is_none() {
                self.metrics = Some(MetricColumns::new(self.cols)?);
            }
            Ok(Scores::Car(self.metrics.as_ref().expect("just set").get(i)))
        } else {
            if self.fs.is_empty() {
                return Err(self.cols.error(
                    "column `f1` is missing (expected f64): a benchmark row needs its objectives",
                ));
            }
            Ok(Scores::Benchmark(numbered_row(&self.fs, i)))
        }
    }
}

/// Every car metric as a part of a row, one column each (an extended one
/// only where measured).
pub struct MetricsPart;

impl super::codec::Part for MetricsPart {
    type Value = Metrics;
    type Ctx = ();
    type Reader<'c> = MetricColumns<'c>;
    fn put(v: &Metrics, b: &mut Builder, _: ()) {
        write_metrics(b, v);
    }
    fn reader(c: &Columns) -> Result<MetricColumns<'_>> {
        MetricColumns::new(c)
    }
    fn get<'c>(r: &mut MetricColumns<'c>, _: &'c Columns, i: usize, _: ()) -> Result<Metrics> {
        Ok(r.get(i))
    }
}

/// A design's variables as a part of a row, named by the row's grouping
/// (`x1`, `x2`, … for a benchmark, whose grouping is `None`).
pub struct Variables;

impl super::codec::Part for Variables {
    type Value = Vec<f64>;
    type Ctx = Option<Grouping>;
    type Reader<'c> = DesignColumns<'c>;
    fn put(v: &Vec<f64>, b: &mut Builder, grouping: Option<Grouping>) {
        for (name, x) in super::key::variable_names(grouping, v.len()).iter().zip(v) {
            b.f(name, *x);
        }
    }
    fn reader(c: &Columns) -> Result<DesignColumns<'_>> {
        DesignColumns::new(c)
    }
    fn get<'c>(
        r: &mut DesignColumns<'c>,
        _: &'c Columns,
        i: usize,
        grouping: Option<Grouping>,
    ) -> Result<Vec<f64>> {
        r.variables_of(grouping, i)
    }
}

/// What a design scored as a part of a row: every car metric where the
/// row is a car's (the ctx), else the benchmark's `f1`, `f2`, ….
pub struct ScoresPart;

impl super::codec::Part for ScoresPart {
    type Value = Scores;
    type Ctx = bool;
    type Reader<'c> = DesignColumns<'c>;
    fn put(v: &Scores, b: &mut Builder, _: bool) {
        v.write(b);
    }
    fn reader(c: &Columns) -> Result<DesignColumns<'_>> {
        DesignColumns::new(c)
    }
    fn get<'c>(r: &mut DesignColumns<'c>, _: &'c Columns, i: usize, car: bool) -> Result<Scores> {
        r.scores_of(car, i)
    }
}

/// Every metric's improvement over the baseline as a part of a row
/// (`J1_improvement`, …; an extended metric's only where measured).
pub struct Improvements;

impl super::codec::Part for Improvements {
    type Value = [f64; Metric::COUNT];
    type Ctx = ();
    type Reader<'c> = Vec<Option<&'c [f64]>>;
    fn put(v: &[f64; Metric::COUNT], b: &mut Builder, _: ()) {
        write_per_metric(b, v, super::selected::improvement_column);
    }
    fn reader(c: &Columns) -> Result<Vec<Option<&[f64]>>> {
        per_metric_columns(c, super::selected::improvement_column)
    }
    fn get<'c>(
        r: &mut Vec<Option<&'c [f64]>>,
        _: &'c Columns,
        i: usize,
        _: (),
    ) -> Result<[f64; Metric::COUNT]> {
        Ok(per_metric_row(r, i))
    }
}

/// The improvements of a car row only (the ctx says whether it is one),
/// fetched on the file's first car row: a benchmark's selected design has none.
pub struct CarImprovements;

impl super::codec::Part for CarImprovements {
    type Value = Option<[f64; Metric::COUNT]>;
    type Ctx = bool;
    type Reader<'c> = Option<Vec<Option<&'c [f64]>>>;
    fn put(v: &Option<[f64; Metric::COUNT]>, b: &mut Builder, _: bool) {
        if let Some(imp) = v {
            write_per_metric(b, imp, super::selected::improvement_column);
        }
    }
    fn reader(_: &Columns) -> Result<Option<Vec<Option<&[f64]>>>> {
        Ok(None)
    }
    fn get<'c>(
        r: &mut Option<Vec<Option<&'c [f64]>>>,
        c: &'c Columns,
        i: usize,
        car: bool,
    ) -> Result<Option<[f64; Metric::COUNT]>> {
        if !car {
            return Ok(None);
        }
        if r.is_none() {
            *r = Some(per_metric_columns(c, super::selected::improvement_column)?);
        }
        Ok(r.as_ref().map(|cols| per_metric_row(cols, i)))
    }
}
