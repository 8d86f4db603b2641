//! The one budget-and-operators block every GA here is configured by: the
//! population, the generations and the variation operators, beside the keys
//! an algorithm adds of its own (NSGA-III's partitions, the weighted sum's
//! weights). Written flat in a spec (`{population: 150, generations: 200,
//! partitions: 12}`); an unknown key is an error that names it and lists the
//! keys the algorithm takes.

use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::{Map, Value};

use super::operators::Variation;
use super::terminate::Termination;

/// The budget keys every GA takes.
const BUDGET_KEYS: [&str; 3] = ["population", "generations", "termination"];

/// The operator keys every GA takes.
const OPERATOR_KEYS: [&str; 4] = [
    "crossover_eta",
    "crossover_prob",
    "mutation_eta",
    "mutation_prob",
];

/// An algorithm's own keys beside the shared block, and its default operators.
pub trait OwnKeys: Serialize + DeserializeOwned + Default + Clone + PartialEq {
    /// The names of its own keys, as a spec writes them.
    const KEYS: &'static [&'static str];

    /// Its default operators (pymoo's for the algorithm).
    fn default_variation() -> Variation {
        Variation::default()
    }
}

/// A GA's budget and operators, with the algorithm's own keys `X`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaSettings<X> {
    /// Population size.
    pub population: usize,
    /// Number of generations after the initial population.
    pub generations: usize,
    /// When the run may stop before its budget; none: at the budget.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub termination: Option<Termination>,
    /// The algorithm's own keys.
    #[serde(flatten)]
    pub own: X,
    /// SBX and polynomial-mutation parameters.
    #[serde(flatten)]
    pub variation: Variation,
}

impl<X: OwnKeys> GaSettings<X> {
    /// This budget with the algorithm's defaults for everything else.
    pub fn new(population: usize, generations: usize) -> Self {
        GaSettings {
            population,
            generations,
            termination: None,
            own: X::default(),
            variation: X::default_variation(),
        }
    }
}

impl<X> GaSettings<X> {
    /// The operator parameters.
    pub fn variation(&self) -> Variation {
        self.variation
    }

    /// Checks the budget and the operator values, naming the first bad one.
    pub fn validate_budget(&self) -> Result<(), String> {
        if self.population < 4 {
            return Err(format!(
                "population: expected at least 4, got {}",
                self.population
            ));
        }
        if let Some(t) = &self.termination {
            t.validate(self.generations)?;
        }
        let v = &self.variation;
        for (name, x) in [
            ("crossover_eta", v.crossover_eta),
            ("mutation_eta", v.mutation_eta),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!("{name}: expected a non-negative number, got {x}"));
            }
        }
        for (name, x) in [
            ("crossover_prob", Some(v.crossover_prob)),
            ("mutation_prob", v.mutation_prob),
        ] {
            if let Some(x) = x {
                if !(0.0..=1.0).contains(&x) {
                    return Err(format!(
                        "{name}: expected a probability from 0 to 1, got {x}"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The operator keys as written, each optional.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Operators {
    crossover_eta: Option<f64>,
    crossover_prob: Option<f64>,
    mutation_eta: Option<f64>,
    mutation_prob: Option<f64>,
}

/// The budget keys as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Budget {
    population: usize,
    generations: usize,
    termination: Option<Termination>,
}

/// One part of the keys, read as `T`; an error names the key it is about.
fn part<T: DeserializeOwned, E: serde::de::Error>(keys: Map<String, Value>) -> Result<T, E> {
    serde_path_to_error::deserialize(Value::Object(keys)).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path == "." || path == "?" {
            E::custom(inner)
        } else {
            E::custom(format!("{path}: {inner}"))
        }
    })
}

impl<'de, X: OwnKeys> Deserialize<'de> for GaSettings<X> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let map = Map::<String, Value>::deserialize(d)?;
        let (mut budget, mut own, mut ops) = (Map::new(), Map::new(), Map::new());
        for (k, v) in map {
            let to = if BUDGET_KEYS.contains(&k.as_str()) {
                &mut budget
            } else if X::KEYS.contains(&k.as_str()) {
                &mut own
            } else if OPERATOR_KEYS.contains(&k.as_str()) {
                &mut ops
            } else {
                // The error wants a static list; it is built only on this path.
                let all: Vec<&'static str> = BUDGET_KEYS
                    .iter()
                    .chain(X::KEYS)
                    .chain(OPERATOR_KEYS.iter())
                    .copied()
                    .collect();
                return Err(D::Error::unknown_field(
                    &k,
                    Box::leak(all.into_boxed_slice()),
                ));
            };
            to.insert(k, v);
        }
        let b: Budget = part(budget)?;
        let own: X = part(own)?;
        let o: Operators = part(ops)?;
        let dv = X::default_variation();
        Ok(GaSettings {
            population: b.population,
            generations: b.generations,
            termination: b.termination,
            own,
            variation: Variation {
                crossover_eta: o.crossover_eta.unwrap_or(dv.crossover_eta),
                crossover_prob: o.crossover_prob.unwrap_or(dv.crossover_prob),
                mutation_eta: o.mutation_eta.unwrap_or(dv.mutation_eta),
                mutation_prob: o.mutation_prob.or(dv.mutation_prob),
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::nsga3::Nsga3Params;
    use crate::weighted_sum::WeightedSumParams;

    #[test]
    fn one_block_reads_flat_keys_with_each_algorithms_defaults_and_names_unknown_ones() {
        let p: Nsga3Params =
            serde_json::from_str(r#"{"population": 92, "generations": 5, "partitions": 12}"#)
                .unwrap();
        assert_eq!(
            (p.population, p.generations, p.own.partitions),
            (92, 5, Some(12))
        );
        // NSGA-III's own operator defaults; the weighted sum's are pymoo's.
        assert_eq!(
            (p.variation.crossover_eta, p.variation.crossover_prob),
            (30.0, 1.0)
        );
        let w: WeightedSumParams =
            serde_json::from_str(r#"{"population": 90, "generations": 5, "mutation_eta": 7}"#)
                .unwrap();
        assert_eq!(
            (w.variation.crossover_eta, w.variation.mutation_eta),
            (15.0, 7.0)
        );
        // Written back flat, in the spec's order, without unset options.
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            r#"{"population":92,"generations":5,"partitions":12,"crossover_eta":30.0,"crossover_prob":1.0,"mutation_eta":20.0}"#
        );
        let e = serde_json::from_str::<WeightedSumParams>(
            r#"{"population": 90, "generations": 5, "partitions": 3}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("unknown field `partitions`") && e.contains("divisions"),
            "{e}"
        );
        let e = serde_json::from_str::<Nsga3Params>(r#"{"generations": 5}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("population"), "{e}");
    }
}
