//! The experiment spec, resolved once: the YAML schema with its defaults
//! ([`schema`]), layering of `extends`, `--set` and variants, validation with
//! errors that name the file, the field (with line and column where known) and
//! what was expected, and the resolved [`Experiment`] that the runner, the
//! analysis, the report and `check` read. Nothing after [`Experiment::load`]
//! reads the raw YAML or validates again.

mod layering;
pub mod limits;
mod locate;
mod resolved;
pub mod scenarios;
pub mod schema;
#[cfg(test)]
mod tests;
mod validate;
mod warnings;

pub use warnings::Warning;

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

pub use layering::apply_override;
pub use resolved::{CarSetup, CarVariant, NamedDesign, RoadKind, RoadSet, Setup, Variant};
pub use scenarios::{Condition, Scenarios, ScenariosSpec};
pub use schema::{
    AlgorithmSpec, Bounds, PaperTable, ProblemKind, ReportOptions, Simulation, SlurmSpec, Spec,
    Targets, Validation,
};

/// A loaded experiment: where it came from, what it is called and its
/// resolved variants, the first of which is the main one.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The spec file.
    pub path: PathBuf,
    /// Its name: results go to `results/<name>/`, the report to `reports/<name>/`.
    pub name: String,
    /// What the experiment is for (may be empty).
    pub description: String,
    /// The published study's table, when the spec compares with one.
    pub paper: Option<PaperTable>,
    /// How `slurm` writes its job scripts, when the spec says.
    pub slurm: Option<SlurmSpec>,
    /// The committed expectations `check` reads.
    expectations: PathBuf,
    /// True when the spec declares `variants:`.
    declared: bool,
    /// The spec as written resolved as one variant (`base`): every road set
    /// it declares, whatever its variants select; what `evaluate` simulates.
    pub base: Variant,
    /// The variants to run, in the spec's order; never empty.
    pub variants: Vec<Variant>,
    /// The road set the report's time histories show: `report.road`, or the
    /// main variant's first road set; `None` for a benchmark.
    pub shown_road: Option<String>,
    /// The verdict's practical margin, % (`verdict.margin`, default 0.5).
    pub verdict_margin: f64,
    /// The tolerances the verdict's candidates are drawn within, when given.
    pub tolerances: Option<schema::Tolerances>,
    /// The catalogue steps the verdict's candidates are rounded to, when given.
    pub round: Option<schema::Rounding>,
    /// The conditions the verdict evaluates every candidate under, when a
    /// variant runs several loads or speeds or `verdict.on` names one.
    pub evaluation: Option<Evaluation>,
    /// `verdict.on` as written, which the results depend on.
    verdict_on: Option<String>,
}

/// The loads and speeds of the verdict's common evaluation set: the variant
/// `verdict.on` names, the one variant with several, or the union of all
/// that have several ([`Scenarios::union`]).
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The variant whose objectives, constraints and keys the set is
    /// evaluated with: the one named, or the first of the union.
    pub variant: usize,
    /// The variants whose conditions it joins, in the spec's order.
    pub of: Vec<String>,
    /// That variant's car with the set's scenarios.
    pub car: CarSetup,
}

impl Evaluation {
    /// The set's name in results and reports: the variant's, or the
    /// union's variants joined by ` + `.
    pub fn name(&self) -> String {
        self.of.join(" + ")
    }
}

impl Experiment {
    /// Loads, overrides, validates and resolves a spec file.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Experiment> {
        let text = layering::read_text(path)?;
        Self::from_text(path, &text, overrides)
    }

    /// The same from the file's text (`path` names it in errors and anchors relative paths).
    pub fn from_text(path: &Path, text: &str, overrides: &[String]) -> Result<Experiment> {
        let mut sources = layering::Sources::default();
        let (value, spec) = layering::layered(path, text, overrides, &mut sources)?;
        validate::spec(&spec, &sources)?;
        let declared = !spec.variants.is_empty();
        let mut variants = Vec::new();
        for (name, vspec) in layering::variants(path, &value, &spec, &sources)? {
            if declared {
                validate::spec(&vspec, &sources).map_err(|e| match e {
                    Error::Input {
                        file,
                        field: f,
                        message,
                    } => Error::Input {
                        file,
                        field: Some(format!("variants.{name} → {}", f.unwrap_or_default())),
                        message,
                    },
                    other => other,
                })?;
            }
            variants.push(Variant::resolve(name, vspec, path)?);
        }
        validate::experiment(&spec, &variants, &sources)?;
        let shown_road = variants[0].car().map(|c| {
            spec.report
                .road
                .clone()
                .unwrap_or_else(|| c.roads[0].name().to_string())
        });
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let expectations = match &spec.expectations {
            Some(p) => base_dir.join(p),
            None => base_dir.join(format!("{}.expected.yaml", spec.name)),
        };
        Ok(Experiment {
            path: path.to_path_buf(),
            name: spec.name.clone(),
            description: spec.description.clone(),
            paper: spec.paper.clone(),
            verdict_margin: spec.verdict.clone().unwrap_or_default().margin,
            evaluation: evaluation(path, spec.verdict.as_ref(), &variants)?,
            verdict_on: spec.verdict.as_ref().and_then(|v| v.on.clone()),
            tolerances: spec.tolerances,
            round: spec.round,
            slurm: spec.slurm.clone(),
            expectations,
            declared,
            base: Variant::resolve("base".into(), spec, path)?,
            variants,
            shown_road,
        })
    }

    /// The verdict's evaluation conditions as a variant with its car, when
    /// there are any.
    pub fn evaluation(&self) -> Option<CarVariant<'_>> {
        self.evaluation.as_ref().map(|e| CarVariant {
            variant: &self.variants[e.variant],
            car: &e.car,
        })
    }

    /// Checks that the experiment can be run, not only evaluated: an error
    /// names the first variant without an algorithm.
    pub fn runnable(&self) -> Result<()> {
        validate::runnable(&self.path, self.declares_variants(), &self.variants)
    }

    /// The main variant: the first, whose vehicle, objectives and designs the
    /// report's model figures and summary describe.
    pub fn main(&self) -> &Variant {
        &self.variants[0]
    }

    /// True when every variant is a car problem (the report is a car report).
    pub fn is_car(&self) -> bool {
        self.variants.iter().all(|v| v.car().is_some())
    }

    /// True when the spec declares `variants:` (errors then name the variant).
    pub fn declares_variants(&self) -> bool {
        self.declared
    }

    /// The expectations file `check` reads: `expectations:`, or
    /// `<name>.expected.yaml` beside the spec.
    pub fn expectations_path(&self) -> &Path {
        &self.expectations
    }

    /// The folder relative paths in the spec are taken from.
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// SHA-256 of the resolved variants, the road files they read and whether
    /// every evaluated design is kept: what decides whether saved results are current.
    pub fn hash(&self, history: bool) -> Result<String> {
        use sha2::{Digest, Sha256};
        let mut h = Sha256::new();
        let json = serde_json::to_string(&self.variants).map_err(|e| {
            Error::input(
                &self.path,
                None,
                format!("the spec cannot be recorded: {e}"),
            )
        })?;
        h.update(json.as_bytes());
        h.update([history as u8]);
        // `verdict.on` chooses what the evaluation set simulates (the rest of
        // `verdict:` only how the report decides); absent, nothing is added,
        // so results written before it stay current.
        if let Some(on) = &self.verdict_on {
            h.update(format!("verdict.on={on}").as_bytes());
        }
        for v in &self.variants {
            for r in v.car().map_or(&[][..], |c| &c.roads[..]) {
                if let Some(f) = &r.description.file {
                    let p = self.base_dir().join(f);
                    h.update(crate::road::file::read_bytes(
                        &p,
                        crate::road::file::MAX_BYTES,
                        "CSV `x,left,right`",
                    )?);
                }
            }
        }
        Ok(format!("{:x}", h.finalize()))
    }
}

/// The verdict's evaluation conditions ([`Evaluation`]): `verdict.on`'s
/// variant (an error names the key when it is not a car variant of the
/// spec), else the variants with several loads or speeds, joined.
fn evaluation(
    path: &Path,
    verdict: Option<&schema::VerdictOptions>,
    variants: &[Variant],
) -> Result<Option<Evaluation>> {
    if let Some(name) = verdict.and_then(|v| v.on.as_ref()) {
        let cars: Vec<&str> = variants
            .iter()
            .filter(|v| v.car().is_some())
            .map(|v| v.name.as_str())
            .collect();
        let Some((i, car)) = variants
            .iter()
            .enumerate()
            .find_map(|(i, v)| v.car().filter(|_| &v.name == name).map(|c| (i, c)))
        else {
            return Err(Error::input(
                path,
                Some("verdict.on"),
                format!(
                    "expected the name of a car variant ({}), got `{name}`",
                    cars.iter()
                        .map(|c| format!("`{c}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        };
        return Ok(Some(Evaluation {
            variant: i,
            of: vec![name.clone()],
            car: car.clone(),
        }));
    }
    let many: Vec<(usize, &CarSetup)> = variants
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.car().map(|c| (i, c)))
        .filter(|(_, c)| c.scenarios.loads.len() > 1 || c.scenarios.speeds.len() > 1)
        .collect();
    let Some(&(first, car)) = many.first() else {
        return Ok(None);
    };
    let of: Vec<(&str, &Scenarios)> = many
        .iter()
        .map(|(i, c)| (variants[*i].name.as_str(), &c.scenarios))
        .collect();
    let mut car = car.clone();
    if many.len() > 1 {
        car.scenarios = Scenarios::union(&of);
    }
    Ok(Some(Evaluation {
        variant: first,
        of: of.iter().map(|o| o.0.to_string()).collect(),
        car,
    }))
}
