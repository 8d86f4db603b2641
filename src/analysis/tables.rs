//! Table 1 of every road set, the selected designs of every run group, the
//! named designs' improvements and the ablation's final hypervolumes: the
//! numbers the report's tables and `check` state, computed once.

use crate::model::{Metric, Suspension};
use crate::optim::select::improvement;
use crate::results::{DesignId, DesignRow, Results, RunGroup};
use crate::spec::Experiment;

use super::summary::{distinct, Stat};

/// The selected designs of one run group over its seeds.
#[derive(Debug, Clone)]
pub struct SelectedStats {
    /// The group.
    pub group: RunGroup,
    /// Runs in the group, and how many found a feasible design to select.
    pub feasible: Stat,
    /// Per metric of [`Metric::ALL`]: the selected designs' values, and their
    /// improvements over the baseline in %.
    pub metrics: Vec<(Metric, Stat, Stat)>,
    /// Per design variable, by name: the selected values.
    pub variables: Vec<(String, Stat)>,
}

impl SelectedStats {
    /// The value and improvement statistics of one metric.
    pub fn metric(&self, m: Metric) -> (Stat, Stat) {
        self.metrics
            .iter()
            .find(|x| x.0 == m)
            .map(|x| (x.1, x.2))
            .unwrap_or((Stat::of(&[]), Stat::of(&[])))
    }
}

/// Table 1 of one road set: the baseline, the published design and each
/// algorithm's selected designs, on the first variant that runs the road set.
#[derive(Debug, Clone)]
pub struct RoadTable {
    /// The road set.
    pub road: String,
    /// The variant whose runs fill the table.
    pub variant: String,
    /// The baseline on this road set.
    pub baseline: Option<DesignRow>,
    /// The published design on this road set.
    pub published: Option<DesignRow>,
    /// The other named designs (`designs:` but the published one) on this road set.
    pub named: Vec<DesignRow>,
    /// Each algorithm's selected designs, in the order the spec lists them.
    pub selected: Vec<SelectedStats>,
    /// The peak factor when the road set is stationary (expected values, peaks
    /// as that many standard deviations); `None` for a sampled road set.
    pub peak_factor: Option<f64>,
}

impl RoadTable {
    /// A named design's (the published one's or another's) improvement of one
    /// metric over the baseline.
    pub fn named_improvement(&self, name: &str, m: Metric) -> f64 {
        let row = self
            .published
            .iter()
            .chain(&self.named)
            .find(|d| d.design.named() == Some(name));
        match (&self.baseline, row) {
            (Some(b), Some(p)) => improvement(m.of(&b.metrics), m.of(&p.metrics)),
            _ => f64::NAN,
        }
    }

    /// The published design's improvement of one metric over the baseline.
    pub fn published_improvement(&self, m: Metric) -> f64 {
        match (&self.baseline, &self.published) {
            (Some(b), Some(p)) => improvement(m.of(&b.metrics), m.of(&p.metrics)),
            _ => f64::NAN,
        }
    }
}

/// One row of the ablation: the final hypervolumes of a run group.
#[derive(Debug, Clone)]
pub struct AblationRow {
    /// The group.
    pub group: RunGroup,
    /// The final hypervolume of each seed, in seed order.
    pub finals: Vec<f64>,
    /// Evaluations of one run (the first seed's; see [`AblationRow::used`]
    /// where runs stop at their own generation).
    pub evaluations: u64,
    /// The evaluations the spec gave each run (0 where the spec no longer
    /// names the group's algorithm).
    pub budget: u64,
    /// The rule that may have stopped runs before their budget.
    pub termination: Option<crate::optim::terminate::Termination>,
    /// Each seed's last generation, in seed order.
    pub stopped_at: Vec<usize>,
    /// Each seed's evaluations, in seed order.
    pub used: Vec<u64>,
    /// Mean number of points in a run's front.
    pub front_size: f64,
    /// Wall time per run in s (differs between runs of the same spec).
    pub wall_time: Stat,
}

/// A named design's improvement over the baseline on one road set: what the
/// model alone says, no optimiser involved.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignImprovement {
    /// The road set.
    pub road: String,
    /// The design.
    pub design: DesignId,
    /// The metric.
    pub metric: Metric,
    /// `100·(baseline − design)/baseline`.
    pub value: f64,
}

/// The published design, as the spec names it.
#[derive(Debug, Clone, PartialEq)]
pub struct Published {
    /// Its key in `designs:`.
    pub name: String,
    /// Its springs and dampers.
    pub suspension: Suspension,
}

impl AblationRow {
    /// Mean and standard deviation of the final hypervolumes.
    pub fn stat(&self) -> Stat {
        Stat::of(&self.finals)
    }

    /// Each seed's evaluations as a share of the budget (empty without a budget).
    pub fn shares(&self) -> Vec<f64> {
        if self.budget == 0 {
            return Vec::new();
        }
        self.used
            .iter()
            .map(|&u| u as f64 / self.budget as f64)
            .collect()
    }
}

/// The selected designs of every group, in the order the runs were written.
pub fn selected_stats(res: &Results) -> Vec<SelectedStats> {
    let groups = distinct(res.selected.iter().map(|r| r.key.group.clone()));
    groups
        .iter()
        .map(|g| {
            let rows: Vec<_> = res.selected_of(g).collect();
            let feasible: Vec<f64> = rows
                .iter()
                .map(|r| if r.feasible { 1.0 } else { f64::NAN })
                .collect();
            let metrics = if g.is_car() {
                Metric::ALL
                    .iter()
                    .map(|&m| {
                        let v: Vec<f64> = rows
                            .iter()
                            .map(|r| r.scores.metrics().map(|x| m.of(x)).unwrap_or(f64::NAN))
                            .collect();
                        let i: Vec<f64> = rows.iter().map(|r| r.improvement_of(m)).collect();
                        (m, Stat::of(&v), Stat::of(&i))
                    })
                    .collect()
            } else {
                Vec::new()
            };
            let n_var = rows.first().map(|r| r.variables.len()).unwrap_or(0);
            let variables = g
                .variable_names(n_var)
                .into_iter()
                .enumerate()
                .map(|(k, name)| {
                    let v: Vec<f64> = rows
                        .iter()
                        .map(|r| r.variables.get(k).copied().unwrap_or(f64::NAN))
                        .collect();
                    (name, Stat::of(&v))
                })
                .collect();
            SelectedStats {
                group: g.clone(),
                feasible: Stat::of(&feasible),
                metrics,
                variables,
            }
        })
        .collect()
}

/// Table 1 of every road set a car variant runs, each from the first
/// variant that runs it.
pub fn road_tables(
    exp: &Experiment,
    res: &Results,
    selected: &[SelectedStats],
    published: Option<&Published>,
) -> Vec<RoadTable> {
    let mut roads: Vec<RoadTable> = Vec::new();
    if exp.main().car().is_some() {
        for v in &exp.variants {
            for road in distinct(
                res.selected
                    .iter()
                    .filter(|r| r.key.group.variant == v.name)
                    .map(|r| r.key.group.road.clone()),
            ) {
                if roads.iter().any(|t| t.road == road) {
                    continue;
                }
                roads.push(RoadTable {
                    baseline: res.design(&v.name, &road, &DesignId::Baseline).cloned(),
                    published: published
                        .and_then(|p| res.design(&v.name, &road, &DesignId::Named(p.name.clone())))
                        .cloned(),
                    named: v
                        .car()
                        .map(|c| c.designs.as_slice())
                        .unwrap_or_default()
                        .iter()
                        .filter(|d| published.map(|p| p.name != d.name).unwrap_or(true))
                        .filter_map(|d| {
                            res.design(&v.name, &road, &DesignId::Named(d.name.clone()))
                                .cloned()
                        })
                        .collect(),
                    selected: selected
                        .iter()
                        .filter(|s| s.group.variant == v.name && s.group.road == road)
                        .cloned()
                        .collect(),
                    variant: v.name.clone(),
                    peak_factor: v
                        .car()
                        .and_then(|c| c.road(&road))
                        .and_then(|r| r.peak_factor()),
                    road,
                });
            }
        }
    }
    roads
}

/// Every named design's improvement on every road set (first variant that has it).
pub fn design_improvements(
    exp: &Experiment,
    res: &Results,
    objectives: &[Metric],
) -> Vec<DesignImprovement> {
    let mut design_improvements = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for v in &exp.variants {
        for road in distinct(
            res.designs
                .iter()
                .filter(|d| d.variant == v.name)
                .map(|d| d.road.clone()),
        ) {
            if seen.contains(&road) {
                continue;
            }
            seen.push(road.clone());
            let Some(b) = res.design(&v.name, &road, &DesignId::Baseline) else {
                continue;
            };
            for d in res
                .designs
                .iter()
                .filter(|d| d.variant == v.name && d.road == road && !d.design.is_baseline())
            {
                for &m in objectives {
                    design_improvements.push(DesignImprovement {
                        road: road.clone(),
                        design: d.design.clone(),
                        metric: m,
                        value: improvement(m.of(&b.metrics), m.of(&d.metrics)),
                    });
                }
            }
        }
    }
    design_improvements
}

pub use crate::results::generations::final_generations;

/// The ablation: the final hypervolume of every run of every group, with
/// where each run stopped against the budget its spec gave it.
pub fn ablation(exp: &Experiment, res: &Results) -> Vec<AblationRow> {
    res.groups()
        .into_iter()
        .map(|g| {
            let finals = final_generations(res.generations_of(&g));
            let hv: Vec<f64> = finals.values().map(|r| r.hypervolume).collect();
            let evaluations = finals.values().next().map(|r| r.evaluations).unwrap_or(0);
            let spec = exp
                .variants
                .iter()
                .find(|v| v.name == g.variant)
                .and_then(|v| v.algorithm(g.algorithm).map(|a| (v, a)));
            let budget = spec.map_or(0, |(v, a)| a.budget(v.n_obj()));
            let termination = spec.and_then(|(_, a)| a.termination());
            let front_size = res.fronts_of(&g).count() as f64 / hv.len().max(1) as f64;
            let wall: Vec<f64> = res
                .timings
                .iter()
                .filter(|t| {
                    t.variant == g.variant && t.algorithm == g.algorithm && t.road == g.road
                })
                .map(|t| t.wall_time_s)
                .collect();
            AblationRow {
                stopped_at: finals.values().map(|r| r.generation).collect(),
                used: finals.values().map(|r| r.evaluations).collect(),
                finals: hv,
                evaluations,
                budget,
                termination,
                front_size,
                wall_time: Stat::of(&wall),
                group: g,
            }
        })
        .collect()
}

/// One variant's selected designs as their design variables, for the table
/// of selected designs: each run group's values over seeds, and the
/// published design's where it is written in this variant's grouping.
#[derive(Debug, Clone)]
pub struct VariablesTable {
    /// The variant.
    pub variant: String,
    /// Its grouping's name (`front_rear`, `front_rear+anti_roll_bar`, …).
    pub grouping: String,
    /// The design variables' names, in the grouping's order.
    pub variables: Vec<String>,
    /// Each run group: road sets in order, then algorithms in order, as the
    /// runs were written.
    pub rows: Vec<VariablesRow>,
    /// The published design's variables, where this grouping is the simplest
    /// that writes it.
    pub published: Option<Vec<f64>>,
}

/// One run group's selected designs as their variables.
#[derive(Debug, Clone)]
pub struct VariablesRow {
    /// The algorithm.
    pub algorithm: crate::algorithms::AlgorithmKind,
    /// The road set it ran on.
    pub road: String,
    /// Seeds whose front had a feasible design (`k`) of the seeds run (`n`).
    pub feasible: Stat,
    /// Each variable's selected values over those seeds.
    pub values: Vec<Stat>,
}

/// The selected designs of every car variant that selected any, as their
/// variables.
pub fn variables_tables(
    exp: &Experiment,
    selected: &[SelectedStats],
    published: Option<&Published>,
) -> Vec<VariablesTable> {
    let mut tables = Vec::new();
    for v in &exp.variants {
        let groups: Vec<_> = selected
            .iter()
            .filter(|s| s.group.variant == v.name)
            .collect();
        let Some(grouping) = v.grouping().filter(|_| !groups.is_empty()) else {
            continue;
        };
        let mut rows = Vec::new();
        for road in distinct(groups.iter().map(|s| s.group.road.as_str())) {
            for s in groups.iter().filter(|s| s.group.road == road) {
                rows.push(VariablesRow {
                    algorithm: s.group.algorithm,
                    road: road.to_string(),
                    feasible: s.feasible,
                    values: s.variables.iter().map(|(_, st)| *st).collect(),
                });
            }
        }
        let published = published
            .filter(|p| crate::problems::Grouping::native(&p.suspension) == grouping)
            .and_then(|p| grouping.variables_of(&p.suspension));
        tables.push(VariablesTable {
            variant: v.name.clone(),
            grouping: grouping.name(),
            variables: grouping.variables(),
            rows,
            published,
        });
    }
    tables
}
