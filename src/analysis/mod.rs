//! Every number a report, a figure or `check` shows, computed once from the
//! typed results ([`crate::results::Results`]) and the resolved experiment:
//! Table 1 and the selected designs ([`tables`]), the out-of-sample
//! statistics ([`out_of_sample`]), the tuned pairs ([`tuned`]), the
//! algorithm comparisons with their rank tests ([`comparisons`]), what the
//! model alone says ([`model`]) and the data of every figure ([`figures`]).
//! The report renders these values and nothing else.

pub mod compared;
pub mod decision;
pub mod engineering;
pub mod equivalence;
pub mod figures;
pub mod header;
pub mod linearised;
pub mod manufacture;
pub mod model;
pub mod out_of_sample;
pub mod reference;
pub mod robust;
pub mod summary;
pub mod tables;
pub mod tuned;
pub mod verdict;
pub mod warnings;

use crate::algorithms::AlgorithmKind;
use crate::model::{Metric, Suspension};
use std::path::Path;

use crate::results::Results;
use crate::spec::{Experiment, PaperTable};

pub use compared::Compared;
pub use out_of_sample::{Holdout, OutOfSample, Subject};
pub use summary::{bootstrap_interval, Stat};
pub use tables::{AblationRow, DesignImprovement, Published, RoadTable, SelectedStats};
pub use tuned::{TunedMetric, TunedPair};

use out_of_sample::out_of_sample;
use tuned::tuned_pairs;

/// Reads `results/<name>/` of an experiment, with a hint of the command that
/// writes it; results made from another spec (or the same with other `--set`
/// overrides) are an error naming both hashes.
pub fn load(exp: &Experiment, results_root: &Path) -> crate::Result<Results> {
    load_dir(exp, &results_root.join(&exp.name))
}

/// The same from a results folder itself (a staged one before it is swapped in).
pub fn load_dir(exp: &Experiment, dir: &Path) -> crate::Result<Results> {
    let hint = format!("suspension-lab run {}", exp.path.display());
    let res = Results::load_dir(dir, &hint)?;
    let want = exp.hash(res.manifest.history())?;
    let got = &res.manifest.spec_hash;
    if *got != want {
        return Err(crate::Error::input(
            dir,
            None,
            format!(
                "made from another spec (hash {}), not this one (hash {}): rerun `{hint}` with the same --set overrides first",
                crate::error::short_hash(got),
                crate::error::short_hash(&want)
            ),
        ));
    }
    let (always, may) = files_of(exp);
    let listed = &res.manifest.files;
    let manifest = dir.join(crate::results::manifest::MANIFEST);
    if let Some(f) = always.iter().find(|f| !listed.iter().any(|x| x == *f)) {
        return Err(crate::Error::input(
            &manifest,
            None,
            format!(
                "damaged: it does not list `{f}`, which this spec writes; rerun `{hint} --force`"
            ),
        ));
    }
    let history = <crate::results::PopulationRow as crate::results::Record>::FILE;
    if let Some(f) = listed
        .iter()
        .find(|f| !always.contains(&f.as_str()) && !may.contains(&f.as_str()) && *f != history)
    {
        return Err(crate::Error::input(
            &manifest,
            None,
            format!(
                "damaged: it lists `{}`, which this spec does not write; rerun `{hint} --force`",
                crate::error::token(f)
            ),
        ));
    }
    Ok(res)
}

/// The files a results folder of this spec holds: those every run of it
/// writes, and those it writes where its data give rows (a comparison where
/// two algorithms ran, a reference front where a design was feasible).
pub fn files_of(exp: &Experiment) -> (Vec<&'static str>, Vec<&'static str>) {
    use crate::results::{
        manifest::TIMINGS, ComparisonRow, DesignRow, FrontRow, GeneralisationRow, GenerationRow,
        Record, ReferenceRow, ResponseRow, ScenarioRow, SelectedRow, SpeedClassRow, TraceRecord,
    };
    let mut always = vec![
        FrontRow::FILE,
        GenerationRow::FILE,
        SelectedRow::FILE,
        TIMINGS,
    ];
    let mut may = Vec::new();
    if exp.variants.iter().any(|v| v.car().is_some()) {
        always.extend([TraceRecord::FILE, DesignRow::FILE]);
        if exp.main().car().is_some() {
            always.extend([ResponseRow::FILE, SpeedClassRow::FILE]);
        }
    }
    if exp.variants.iter().any(|v| v.algorithms.len() > 1) {
        may.push(ComparisonRow::FILE);
    }
    if exp.variants.iter().any(|v| v.validation.is_some()) {
        may.push(GeneralisationRow::FILE);
    }
    if exp.main().validation.is_some() && exp.is_car() {
        may.push(crate::results::KneeRow::FILE);
    }
    if exp.main().validation.is_some() && exp.evaluation.is_some() {
        may.push(crate::results::VerdictSetRow::FILE);
    }
    if (exp.tolerances.is_some() || exp.round.is_some()) && exp.main().validation.is_some() {
        may.push(crate::results::ToleranceRow::FILE);
    }
    if exp
        .variants
        .iter()
        .any(|v| v.car().is_some_and(|c| c.scenarios.is_many()))
    {
        may.push(ScenarioRow::FILE);
    }
    if exp.variants.iter().any(|v| v.reference.is_some()) {
        may.push(ReferenceRow::FILE);
    }
    // A nonlinear car (or a design with its own split dampers) is checked
    // against its linearisation.
    if exp.variants.iter().any(|v| {
        v.car().is_some_and(|c| {
            c.grouping.rebound_ratio
                || c.evaluated()
                    .iter()
                    .any(|(_, d)| c.vehicle.nonlinear_for(d))
        })
    }) {
        may.push(crate::results::LinearisedRow::FILE);
    }
    (always, may)
}

/// Everything the report and `check` say about one experiment.
#[derive(Debug, Clone)]
pub struct Study {
    /// The objectives of the main (first) variant.
    pub objectives: Vec<Metric>,
    /// Table 1's metrics: the objectives, then the peaks the limits bound.
    pub table_metrics: Vec<Metric>,
    /// The published study, when the spec gives one.
    pub paper: Option<PaperTable>,
    /// The published design, when the spec names one.
    pub published: Option<Published>,
    /// The baseline design.
    pub baseline: Option<Suspension>,
    /// Table 1 of every road set (car problems).
    pub roads: Vec<RoadTable>,
    /// The selected designs of every run group.
    pub selected: Vec<SelectedStats>,
    /// The ablation, one row per run group.
    pub ablation: Vec<AblationRow>,
    /// The ablation rows whose hypervolumes compare: a variant tuned to
    /// scenarios measures another objective (its statistic, against the
    /// baseline's), so it stands in the promise against delivery instead.
    pub compared_ablation: Vec<AblationRow>,
    /// Every named design's improvement on every road set (car problems).
    pub design_improvements: Vec<DesignImprovement>,
    /// Out of sample, per Table-1 road set: the published design and each
    /// algorithm's selected designs (empty without `validation:`).
    pub out_of_sample: Vec<OutOfSample>,
    /// Per Table-1 road set, in `roads`' order: the out-of-sample entries its
    /// summary line states ([`out_of_sample::held_for`]).
    pub held: Vec<Vec<OutOfSample>>,
    /// Designs tuned to a road set against designs tuned to another (the
    /// expectation) on the same fresh realisations.
    pub tuned: Vec<TunedPair>,
    /// The stationary road sets (expected values, no sample to tune to).
    pub stationary: Vec<String>,
    /// What the linear model says of the model designs, no road sample.
    pub model: model::ModelStudy,
    /// The ride and wheel-hop modes and static deflections of the baseline,
    /// the named designs and each algorithm's median-seed selected design.
    pub modes: Vec<engineering::DesignModes>,
    /// The spec gives engineering `targets:` (the per-axle table checks them).
    pub targets: bool,
    /// The design the report opens with and how it holds (car experiments).
    pub verdict: Option<verdict::Verdict>,
    /// Build or keep the baseline: the candidates on one evaluation set and
    /// the study's warnings (car studies).
    pub decision: Option<decision::Decision>,
    /// The Pareto projections of every Table-1 road set.
    pub pareto: Vec<figures::Pareto>,
    /// The convergence of every Table-1 road set (car) or benchmark variant.
    pub convergence: Vec<figures::Convergence>,
    /// Every benchmark variant against its true front.
    pub benchmarks: Vec<figures::BenchmarkStudy>,
    /// Every reference front and each algorithm's distance to it.
    pub references: Vec<reference::ReferenceStudy>,
    /// Promise against delivery where variants tune to different scenarios.
    pub robustness: Vec<robust::Robustness>,
    /// The variants tuned to more than one scenario.
    pub scenario_variants: Vec<String>,
    /// The report's title and the run's provenance.
    pub header: header::Header,
    /// The gains by load and speed of each variant tuned to several.
    pub conditions: Vec<robust::ConditionTable>,
    /// Every algorithm comparison with what it decides, in the file's order.
    pub compared: Vec<Compared>,
    /// The fewest seeds a comparison had and the smallest p-value they allow.
    pub fewest_seeds: Option<(usize, f64)>,
    /// What the modes, frequency responses and per-axle quantities leave
    /// out of the main variant's car, in words, where they leave anything
    /// (its nonlinear elements, its seats' own masses).
    pub linearised: Option<String>,
    /// True when the main variant's tyres are one-sided: a wheel that lifts
    /// is off the road, not pulled down by a linear tyre.
    pub one_sided: bool,
    /// The time histories the report draws, on the road set it shows.
    pub time: Option<figures::TimeHistories>,
    /// What a linear model misjudges of the main variant's car, where it
    /// has a nonlinear element.
    pub linear_check: Option<linearised::LinearCheck>,
    /// Each variant's selected designs as their design variables.
    pub variables: Vec<tables::VariablesTable>,
    /// The experiment as resolved: the typed setup whose names, limits,
    /// scenarios and selection rule the report states (never the raw spec).
    pub experiment: Experiment,
}

/// What the linear tools (modes, frequency responses, per-axle quantities)
/// leave out of a car, in words, or `None` when they hold all of it.
fn linearised(v: &crate::model::Vehicle) -> Option<String> {
    let mut parts = Vec::new();
    if v.nonlinear().is_some() {
        parts.push(if v.dampers.knee.is_some() || v.rebound_stops.is_some() {
            "the linearised car: the design's mean damping, linear in velocity, two-sided tyres and no travel stops (the time histories and every metric are the nonlinear car's)"
        } else {
            "the linearised car: the design's mean damping, two-sided tyres and no bump stops (the time histories and every metric are the nonlinear car's)"
        });
    }
    if v.seats.has_dofs() {
        parts.push(
            "the car without its seats' own masses, which the time histories and every metric hold",
        );
    }
    (!parts.is_empty()).then(|| {
        format!(
            "The modes, frequency responses and per-axle ride quantities are those of {}.",
            parts.join("; and of ")
        )
    })
}

impl Study {
    /// Computes the study from an experiment's results.
    pub fn of(exp: &Experiment, res: &Results) -> Study {
        let objectives = exp.main().objectives.clone();
        let mut table_metrics = objectives.clone();
        for m in [
            Metric::MaxSuspensionTravel,
            Metric::MaxRoll,
            Metric::MaxPitch,
        ] {
            if !table_metrics.contains(&m) {
                table_metrics.push(m);
            }
        }
        let setup = exp.main().car();
        let published = setup.and_then(|c| c.published.as_ref()).map(|d| Published {
            name: d.name.clone(),
            suspension: d.suspension,
        });
        let baseline = setup.map(|c| c.baseline);
        let selected = tables::selected_stats(res);
        let roads = tables::road_tables(exp, res, &selected, published.as_ref());
        let design_improvements = tables::design_improvements(exp, res, &objectives);
        let ablation = tables::ablation(exp, res);

        // Variants whose designs were tuned to many scenarios: their promise is
        // the selected designs' statistic, not realisation 0 of the validation.
        let many: Vec<String> = exp
            .variants
            .iter()
            .filter(|v| v.car().is_some_and(|c| c.scenarios.is_many()))
            .map(|v| v.name.clone())
            .collect();
        let out_of_sample = out_of_sample(
            &res.generalisation,
            &roads,
            published.as_ref(),
            &objectives,
            &many,
        );
        let scenario_variants = many;
        let stationary: Vec<String> = exp
            .base
            .car()
            .map(|c| c.roads.as_slice())
            .unwrap_or_default()
            .iter()
            .filter(|r| r.stationary().is_some())
            .map(|r| r.name().to_string())
            .collect();
        let tuned = tuned_pairs(&out_of_sample, &stationary);
        let decision = decision::decide(exp, res);
        let pareto = roads
            .iter()
            .filter_map(|t| {
                figures::Pareto::of(
                    res,
                    &objectives,
                    &selected,
                    published.as_ref(),
                    decision.as_ref().and_then(|d| d.built()),
                    &t.variant,
                    &t.road,
                )
            })
            .collect();
        let benchmarks = figures::BenchmarkStudy::all(exp, res, &ablation);
        let time = figures::TimeHistories::of(exp, res, &roads, published.as_ref());
        let variables = tables::variables_tables(exp, &selected, published.as_ref());
        let convergence = if exp.is_car() {
            roads
                .iter()
                .map(|t| figures::Convergence::of(res, &t.variant, &t.road))
                .collect()
        } else {
            benchmarks
                .iter()
                .map(|b| figures::Convergence::of(res, &b.variant, crate::results::key::NONE))
                .collect()
        };
        let modes = engineering::design_modes(exp, res);
        let compared = Compared::all(res);
        let held = roads
            .iter()
            .map(|t| {
                out_of_sample::held_for(&out_of_sample, t)
                    .into_iter()
                    .cloned()
                    .collect()
            })
            .collect();
        let compared_ablation = ablation
            .iter()
            .filter(|r| !scenario_variants.contains(&r.group.variant))
            .cloned()
            .collect();
        Study {
            linear_check: linearised::LinearCheck::of(exp, res),
            time,
            variables,
            experiment: exp.clone(),
            fewest_seeds: compared::fewest_seeds(&compared),
            linearised: exp.main().car().and_then(|c| linearised(&c.vehicle)),
            one_sided: exp.main().car().is_some_and(|c| {
                c.vehicle.tyres.contact == crate::model::vehicle::Contact::OneSided
            }),
            conditions: robust::condition_tables(exp, res),
            header: header::Header::of(exp, res),
            compared,
            verdict: verdict::verdict(exp, res, &modes, decision.as_ref()),
            decision,
            modes,
            targets: exp
                .main()
                .car()
                .is_some_and(|c| c.targets != crate::spec::Targets::default()),
            references: reference::ReferenceStudy::all(res, &ablation, exp),
            robustness: robust::robustness(exp, res, &objectives),
            scenario_variants,
            pareto,
            convergence,
            benchmarks,
            out_of_sample,
            held,
            tuned,
            stationary,
            objectives,
            table_metrics,
            paper: exp.paper.clone(),
            published,
            baseline,
            roads,
            selected,
            compared_ablation,
            ablation,
            design_improvements,
            model: model::ModelStudy::of(exp, res),
        }
    }

    /// Loads an experiment's results folder and computes its study; a car
    /// experiment without `designs.parquet` is an error naming it.
    pub fn load(exp: &Experiment, results: &std::path::Path) -> crate::Result<Study> {
        let res = load_dir(exp, results)?;
        if exp.is_car() && res.designs.is_empty() {
            return Err(crate::Error::input(
                &res.dir,
                None,
                "designs.parquet is missing: rerun with --force",
            ));
        }
        Ok(Study::of(exp, &res))
    }

    /// The ablation row of a group, if it ran.
    pub fn ablation_of(&self, variant: &str, road: &str, a: AlgorithmKind) -> Option<&AblationRow> {
        self.ablation
            .iter()
            .find(|r| r.group.variant == variant && r.group.road == road && r.group.algorithm == a)
    }
}
