//! Results on disk, typed. Each file of `results/<name>/` has one row type
//! here, with its column names and its write and read side by side; the runner
//! produces rows, and the report and `check` read them back through
//! [`Results::load`], never by column name. A results file with a missing or
//! mistyped column is an error naming the file and the column.
//!
//! Polars stays at the file boundary ([`table`]); folders are swapped in whole
//! ([`staging`]), so a failed or interrupted run never leaves half-written
//! files in place of good ones.

pub mod codec;
pub mod columns;
pub mod comparisons;
pub mod designs;
pub mod fronts;
pub mod generalisation;
pub mod generations;
pub mod key;
pub mod knees;
pub mod linearised;
pub mod manifest;
pub mod population;
pub mod reference;
pub mod responses;
pub mod scenarios;
pub mod selected;
pub mod shards;
pub mod table;
pub mod timeseries;
pub mod tolerance;
pub mod values;
pub mod verdict_set;

use std::path::{Path, PathBuf};

pub use crate::identity::DesignId;
pub use crate::staging::Staging;
pub use comparisons::ComparisonRow;
pub use designs::DesignRow;
pub use fronts::FrontRow;
pub use generalisation::GeneralisationRow;
pub use generations::GenerationRow;
pub use key::{RunGroup, RunKey};
pub use knees::KneeRow;
pub use linearised::LinearisedRow;
pub use manifest::{Manifest, RunTiming};
pub use population::PopulationRow;
pub use reference::ReferenceRow;
pub use responses::{ResponseRow, SpeedClassRow};
pub use scenarios::ScenarioRow;
pub use selected::SelectedRow;
pub use table::{Columns, Table, Values};
pub use timeseries::TraceRecord;
pub use tolerance::ToleranceRow;
pub use values::Scores;
pub use verdict_set::VerdictSetRow;

use crate::error::{Error, Result};

/// A results file's row type: its file name, and how one record becomes rows
/// of the table and the table becomes records again. Every row type but the
/// grouped time series is declared by [`record!`](crate::record), which
/// generates all three from one line per field.
pub trait Record: Sized {
    /// The file's name within `results/<name>/`.
    const FILE: &'static str;
    /// The file's columns in order, declared once: `docs/results.md` is
    /// printed from them and every file a run writes is held against them
    /// (tested).
    fn columns() -> Vec<columns::Column>;
    /// Appends this record's row (or rows) to the table being built.
    fn write(&self, b: &mut table::Builder);
    /// Reads every record of a file; a missing or mistyped column is an error.
    fn read(c: &Columns) -> Result<Vec<Self>>;
}

/// Every column of `R`'s file, in order.
pub fn columns_of<R: Record>() -> Vec<columns::Column> {
    R::columns()
}

/// Every results file's name with its declared columns, in the order
/// `docs/results.md` documents them: the one list the documentation and its
/// test are printed from.
pub fn declared() -> Vec<(&'static str, Vec<columns::Column>)> {
    vec![
        (FrontRow::FILE, columns_of::<FrontRow>()),
        (GenerationRow::FILE, columns_of::<GenerationRow>()),
        (ReferenceRow::FILE, columns_of::<ReferenceRow>()),
        (SelectedRow::FILE, columns_of::<SelectedRow>()),
        (GeneralisationRow::FILE, columns_of::<GeneralisationRow>()),
        (VerdictSetRow::FILE, columns_of::<VerdictSetRow>()),
        (KneeRow::FILE, columns_of::<KneeRow>()),
        (ToleranceRow::FILE, columns_of::<ToleranceRow>()),
        (ScenarioRow::FILE, columns_of::<ScenarioRow>()),
        (ResponseRow::FILE, columns_of::<ResponseRow>()),
        (SpeedClassRow::FILE, columns_of::<SpeedClassRow>()),
        (ComparisonRow::FILE, columns_of::<ComparisonRow>()),
        (DesignRow::FILE, columns_of::<DesignRow>()),
        (LinearisedRow::FILE, columns_of::<LinearisedRow>()),
        (TraceRecord::FILE, columns_of::<TraceRecord>()),
        (PopulationRow::FILE, columns_of::<PopulationRow>()),
    ]
}

/// Writes records as `dir/<FILE>`; returns the file name.
pub fn write<R: Record>(dir: &Path, rows: &[R]) -> Result<String> {
    let mut b = table::Builder::default();
    for r in rows {
        r.write(&mut b);
    }
    b.finish().write_parquet(&dir.join(R::FILE))?;
    Ok(R::FILE.to_string())
}

/// Reads every record of `dir/<FILE>`.
pub fn read<R: Record>(dir: &Path) -> Result<Vec<R>> {
    R::read(&Columns::read(&dir.join(R::FILE))?)
}

/// The rows of `R`'s file in `dir` where `listed`, none otherwise.
fn read_if<R: Record>(dir: &Path, listed: bool) -> Result<Vec<R>> {
    if listed {
        read(dir)
    } else {
        Ok(Vec::new())
    }
}

/// Everything a run wrote for one experiment, typed: what the report and
/// `check` read.
#[derive(Debug, Clone)]
pub struct Results {
    /// `results/<name>/`.
    pub dir: PathBuf,
    /// The manifest.
    pub manifest: Manifest,
    /// Final fronts.
    pub fronts: Vec<FrontRow>,
    /// Per-generation history.
    pub generations: Vec<GenerationRow>,
    /// The selected design of each run.
    pub selected: Vec<SelectedRow>,
    /// The baseline and named designs (car problems; empty otherwise).
    pub designs: Vec<DesignRow>,
    /// Time histories (car problems; empty otherwise).
    pub timeseries: Vec<TraceRecord>,
    /// The designs on fresh road realisations (empty without `validation:`).
    pub generalisation: Vec<GeneralisationRow>,
    /// The verdict's common evaluation set (empty where no variant runs loads
    /// or speeds, or the main variant does not validate).
    pub verdict_set: Vec<GeneralisationRow>,
    /// Each run's two knee designs on the verdict's evaluation set (empty
    /// where the main variant does not validate).
    pub knees: Vec<KneeRow>,
    /// The verdict candidates' tolerance draws and rounded designs (empty
    /// without `tolerances:` and `round:`).
    pub tolerance: Vec<ToleranceRow>,
    /// A nonlinear car's designs under it and under its linearisation
    /// (empty for a linear car).
    pub linearised: Vec<LinearisedRow>,
    /// Every pair of algorithms compared (empty where one algorithm ran).
    pub comparisons: Vec<ComparisonRow>,
    /// Gains against frequency of the baseline, the named and the selected
    /// designs (car problems; empty otherwise).
    pub responses: Vec<ResponseRow>,
    /// Expected improvements over speed × ISO class (car problems).
    pub speed_class: Vec<SpeedClassRow>,
    /// The reference fronts (empty where no variant has `reference:`).
    pub reference: Vec<ReferenceRow>,
    /// The designs in each scenario (empty where no variant has `scenarios:`).
    pub scenarios: Vec<ScenarioRow>,
    /// Wall time of each run.
    pub timings: Vec<RunTiming>,
}

impl Results {
    /// Reads `results/<name>/`: every file its manifest lists must be there and
    /// readable, or the error names it. `run_hint` is the command that makes them.
    pub fn load(root: &Path, name: &str, run_hint: &str) -> Result<Results> {
        Self::load_dir(&root.join(name), run_hint)
    }

    /// The same from the folder itself (a staged folder before it is swapped in).
    pub fn load_dir(dir: &Path, run_hint: &str) -> Result<Results> {
        let dir = dir.to_path_buf();
        let manifest_path = dir.join(manifest::MANIFEST);
        if !manifest_path.exists() {
            return Err(Error::input(
                &dir,
                None,
                format!("no results here: run `{run_hint}` first"),
            ));
        }
        let manifest = Manifest::read(&manifest_path)?;
        // Every folder holds these: a manifest that does not list one cannot
        // vouch for the file that is there.
        for f in [
            FrontRow::FILE,
            GenerationRow::FILE,
            SelectedRow::FILE,
            manifest::TIMINGS,
        ] {
            if !manifest.files.iter().any(|x| x == f) {
                return Err(Error::input(
                    &manifest_path,
                    None,
                    format!("damaged: it does not list `{f}`, which every run writes; rerun `{run_hint} --force`"),
                ));
            }
        }
        for f in &manifest.files {
            if !dir.join(f).exists() {
                return Err(Error::input(
                    dir.join(f),
                    None,
                    format!("listed in the manifest but missing: rerun `{run_hint} --force`"),
                ));
            }
        }
        if let Some(f) = manifest.damaged(&dir).first() {
            return Err(Error::input(
                dir.join(f),
                None,
                format!(
                    "damaged: its SHA-256 is not the one the manifest recorded; rerun `{run_hint}`"
                ),
            ));
        }
        // Files a spec may not write (a benchmark's, or one only some variants
        // ask for) are read where the manifest lists them, empty otherwise.
        let optional = |f: &str| manifest.files.iter().any(|x| x == f);
        Ok(Results {
            fronts: read(&dir)?,
            generations: read(&dir)?,
            selected: read(&dir)?,
            designs: read_if(&dir, optional(DesignRow::FILE))?,
            timeseries: read_if(&dir, optional(TraceRecord::FILE))?,
            generalisation: read_if(&dir, optional(GeneralisationRow::FILE))?,
            verdict_set: read_if::<VerdictSetRow>(&dir, optional(VerdictSetRow::FILE))?
                .into_iter()
                .map(|r| r.0)
                .collect(),
            knees: read_if(&dir, optional(KneeRow::FILE))?,
            tolerance: read_if(&dir, optional(ToleranceRow::FILE))?,
            linearised: read_if(&dir, optional(LinearisedRow::FILE))?,
            responses: read_if(&dir, optional(ResponseRow::FILE))?,
            speed_class: read_if(&dir, optional(SpeedClassRow::FILE))?,
            comparisons: read_if(&dir, optional(ComparisonRow::FILE))?,
            reference: read_if(&dir, optional(ReferenceRow::FILE))?,
            scenarios: read_if(&dir, optional(ScenarioRow::FILE))?,
            timings: manifest::read_timings(&dir.join(manifest::TIMINGS))?,
            manifest,
            dir,
        })
    }

    /// The row of one design of a variant on a road set.
    pub fn design(&self, variant: &str, road: &str, design: &DesignId) -> Option<&DesignRow> {
        self.designs
            .iter()
            .find(|d| d.variant == variant && d.road == road && &d.design == design)
    }

    /// The selected designs of one group, in seed order as written.
    pub fn selected_of<'a>(&'a self, g: &'a RunGroup) -> impl Iterator<Item = &'a SelectedRow> {
        self.selected.iter().filter(move |r| &r.key.group == g)
    }

    /// The front points of one group (every seed).
    pub fn fronts_of<'a>(&'a self, g: &'a RunGroup) -> impl Iterator<Item = &'a FrontRow> {
        self.fronts.iter().filter(move |r| &r.key.group == g)
    }

    /// The generation rows of one group (every seed).
    pub fn generations_of<'a>(
        &'a self,
        g: &'a RunGroup,
    ) -> impl Iterator<Item = &'a GenerationRow> {
        self.generations.iter().filter(move |r| &r.key.group == g)
    }

    /// Every group, in order of first appearance in `generations.parquet`.
    pub fn groups(&self) -> Vec<RunGroup> {
        crate::stats::distinct(self.generations.iter().map(|r| &r.key.group))
            .into_iter()
            .cloned()
            .collect()
    }

    /// The time history of one design on a road set, if it was recorded.
    pub fn trace(&self, road: &str, design: &DesignId) -> Option<&TraceRecord> {
        self.timeseries
            .iter()
            .find(|t| t.road == road && &t.design == design)
    }
}
