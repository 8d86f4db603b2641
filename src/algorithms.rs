//! The optimisers a spec can name, each with one identity that the spec, the
//! runner, the results, the report and the figures all consult: its name in
//! specs and result columns, its label in prose, its colour and marker in
//! figures, its evaluation budget and how to run it.
//!
//! Adding an algorithm is its module in [`crate::optim`] plus one variant of
//! [`AlgorithmKind`] and of [`AlgorithmSpec`] here; every `match` that needs a
//! new arm is in this file, and the compiler names each one.

use serde::{Deserialize, Serialize};

use crate::optim::nsga2::GaParams;
use crate::optim::nsga3::Nsga3Params;
use crate::optim::random_search::RandomSearchParams;
use crate::optim::terminate::Termination;
use crate::optim::weighted_sum::WeightedSumParams;
use crate::optim::{self, Control, Problem, RunResult, Stopped};
use crate::style::{palette, Marker, Rgb};

/// Which optimiser: the typed form of the `algorithm` column of every results file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlgorithmKind {
    /// NSGA-II (Deb et al. 2002).
    Nsga2,
    /// A single-objective GA on weighted sums, one sub-population per weight vector.
    WeightedSumGa,
    /// NSGA-III (Deb & Jain 2014).
    Nsga3,
    /// Uniform random designs over the bounds: the control.
    RandomSearch,
}

/// What identifies an algorithm everywhere it appears.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Identity {
    /// Its name in specs and in the `algorithm` column (`nsga2`).
    pub name: &'static str,
    /// Its name in prose and legends (`NSGA-II`).
    pub label: &'static str,
    /// Its colour in every figure.
    pub color: Rgb,
    /// The marker of its front points.
    pub marker: Marker,
}

impl AlgorithmKind {
    /// Every algorithm, in the order figures and tables list them.
    pub const ALL: [AlgorithmKind; 4] = [
        AlgorithmKind::Nsga2,
        AlgorithmKind::WeightedSumGa,
        AlgorithmKind::Nsga3,
        AlgorithmKind::RandomSearch,
    ];

    /// Its identity.
    pub fn identity(self) -> Identity {
        match self {
            AlgorithmKind::Nsga2 => Identity {
                name: "nsga2",
                label: "NSGA-II",
                color: palette::BLUE,
                marker: Marker::Dot,
            },
            AlgorithmKind::WeightedSumGa => Identity {
                name: "weighted_sum_ga",
                label: "weighted-sum GA",
                color: palette::GREEN,
                marker: Marker::Triangle,
            },
            AlgorithmKind::Nsga3 => Identity {
                name: "nsga3",
                label: "NSGA-III",
                color: palette::PURPLE,
                marker: Marker::Diamond,
            },
            AlgorithmKind::RandomSearch => Identity {
                name: "random_search",
                label: "random search",
                color: palette::OLIVE,
                marker: Marker::SmallCross,
            },
        }
    }

    /// Whether its block takes `termination:` (a generational GA; the random
    /// search has no generations to watch).
    pub fn takes_termination(self) -> bool {
        match self {
            AlgorithmKind::Nsga2 | AlgorithmKind::WeightedSumGa | AlgorithmKind::Nsga3 => true,
            AlgorithmKind::RandomSearch => false,
        }
    }

    /// Whether it is a control the others are measured against (the random
    /// search), not an optimiser under study.
    pub fn is_control(self) -> bool {
        match self {
            AlgorithmKind::Nsga2 | AlgorithmKind::WeightedSumGa | AlgorithmKind::Nsga3 => false,
            AlgorithmKind::RandomSearch => true,
        }
    }

    /// Its name in specs and result columns.
    pub fn name(self) -> &'static str {
        self.identity().name
    }

    /// Its name in prose and legends.
    pub fn label(self) -> &'static str {
        self.identity().label
    }

    /// The algorithm a results column or spec names, if any.
    pub fn from_name(name: &str) -> Option<AlgorithmKind> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Every name, for error messages.
    pub fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|k| k.name()).collect()
    }
}

impl std::fmt::Display for AlgorithmKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One optimiser of a comparison with its parameters, as a spec writes it
/// (`- nsga2: {population: 150, generations: 200}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum AlgorithmSpec {
    /// NSGA-II.
    Nsga2(GaParams),
    /// The weighted-sum GA at the same budget.
    WeightedSumGa(WeightedSumParams),
    /// NSGA-III with Das–Dennis reference directions.
    Nsga3(Nsga3Params),
    /// Uniform random designs: the control.
    RandomSearch(RandomSearchParams),
}

impl AlgorithmSpec {
    /// Which algorithm this is.
    pub fn kind(&self) -> AlgorithmKind {
        match self {
            AlgorithmSpec::Nsga2(_) => AlgorithmKind::Nsga2,
            AlgorithmSpec::WeightedSumGa(_) => AlgorithmKind::WeightedSumGa,
            AlgorithmSpec::Nsga3(_) => AlgorithmKind::Nsga3,
            AlgorithmSpec::RandomSearch(_) => AlgorithmKind::RandomSearch,
        }
    }

    /// The name results and reports use.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// Evaluations the run will make on a problem with `n_obj` objectives.
    pub fn budget(&self, n_obj: usize) -> u64 {
        match self {
            AlgorithmSpec::Nsga2(p) => (p.population * (p.generations + 1)) as u64,
            AlgorithmSpec::Nsga3(p) => (p.population * (p.generations + 1)) as u64,
            AlgorithmSpec::WeightedSumGa(p) => {
                let k = p.weight_vectors(n_obj).len().max(1);
                ((p.population / k) * k * (p.generations + 1)) as u64
            }
            AlgorithmSpec::RandomSearch(p) => p.evaluations as u64,
        }
    }

    /// Its population and generations (for the random search: its batch and
    /// the batches after the first), what the history has a row of each.
    pub fn shape(&self) -> (usize, usize) {
        match self {
            AlgorithmSpec::Nsga2(p) => (p.population, p.generations),
            AlgorithmSpec::Nsga3(p) => (p.population, p.generations),
            AlgorithmSpec::WeightedSumGa(p) => (p.population, p.generations),
            AlgorithmSpec::RandomSearch(p) => (p.batch(), p.generations()),
        }
    }

    /// When the run may stop before its budget, if the spec says.
    pub fn termination(&self) -> Option<Termination> {
        match self {
            AlgorithmSpec::Nsga2(p) => p.termination,
            AlgorithmSpec::Nsga3(p) => p.termination,
            AlgorithmSpec::WeightedSumGa(p) => p.termination,
            AlgorithmSpec::RandomSearch(_) => None,
        }
    }

    /// Checks the parameters for a problem with `n_obj` objectives, naming the first bad one.
    pub fn validate(&self, n_obj: usize) -> Result<(), String> {
        match self {
            AlgorithmSpec::Nsga2(p) => p.validate(),
            AlgorithmSpec::WeightedSumGa(p) => p.validate(n_obj),
            AlgorithmSpec::Nsga3(p) => p.validate(n_obj),
            AlgorithmSpec::RandomSearch(p) => p.validate(),
        }
    }

    /// Runs the optimiser on `problem` from `seed`: a pure function of its arguments.
    pub fn run(
        &self,
        problem: &dyn Problem,
        seed: u64,
        control: &mut Control,
    ) -> Result<RunResult, Stopped> {
        match self {
            AlgorithmSpec::Nsga2(p) => optim::nsga2::run(problem, p, seed, control),
            AlgorithmSpec::WeightedSumGa(p) => optim::weighted_sum::run(problem, p, seed, control),
            AlgorithmSpec::Nsga3(p) => optim::nsga3::run(problem, p, seed, control),
            AlgorithmSpec::RandomSearch(p) => optim::random_search::run(problem, p, seed, control),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_algorithm_has_its_own_name_colour_and_marker() {
        let ids: Vec<Identity> = AlgorithmKind::ALL.iter().map(|k| k.identity()).collect();
        for (i, a) in ids.iter().enumerate() {
            assert_eq!(
                AlgorithmKind::from_name(a.name),
                Some(AlgorithmKind::ALL[i])
            );
            for b in &ids[i + 1..] {
                assert_ne!(a.name, b.name);
                assert_ne!(a.label, b.label);
                assert_ne!(a.color, b.color);
                assert_ne!(a.marker, b.marker);
            }
            // Baseline and published design keep colours of their own.
            assert_ne!(a.color, palette::BASELINE);
            assert_ne!(a.color, palette::PUBLISHED);
        }
        // The serde name (specs, JSON) is the identity's name.
        for k in AlgorithmKind::ALL {
            assert_eq!(
                serde_json::to_string(&k).unwrap(),
                format!("\"{}\"", k.name())
            );
        }
        assert_eq!(AlgorithmKind::from_name("moead"), None);
    }
}
