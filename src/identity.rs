//! The names every floor above the model shares: who a design is (the
//! baseline, a named design of the spec, or an algorithm's selected design,
//! with one text form the results files write and parse back), where a
//! reference front's points came from, and the road name of a problem
//! without roads. The results files store them; the runner, the analysis
//! and the report name designs by them without reading a file.

use std::fmt;
use std::str::FromStr;

use crate::algorithms::AlgorithmKind;

/// The road-set name of a problem without roads (a benchmark), in the run
/// key and the reference fronts.
pub const NO_ROAD: &str = "none";

/// The text form of [`ReferenceSource::Grid`].
pub const GRID_SOURCE: &str = "grid";

/// Where a reference front's point came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ReferenceSource {
    /// The grid over the bounds and its refinement.
    Grid,
    /// A run's final front.
    Algorithm(AlgorithmKind),
}

impl ReferenceSource {
    /// Its `source` cell.
    pub fn name(self) -> &'static str {
        match self {
            ReferenceSource::Grid => GRID_SOURCE,
            ReferenceSource::Algorithm(a) => a.name(),
        }
    }
}

/// The text form of [`DesignId::Baseline`].
const BASELINE: &str = "baseline";

/// A design's identity.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum DesignId {
    /// The design improvements are measured against (`baseline`).
    Baseline,
    /// A key of the spec's `designs:`.
    Named(String),
    /// A selected design of a variant's algorithm: one seed's
    /// (`variant/algorithm/seedN`), or the one the report shows for the
    /// algorithm, its median seed (`variant/algorithm`).
    Selected {
        /// The variant.
        variant: String,
        /// The algorithm.
        algorithm: AlgorithmKind,
        /// The seed; `None` for the algorithm's representative design.
        seed: Option<u64>,
    },
}

impl DesignId {
    /// A selected design of one seed.
    pub fn seed(variant: &str, algorithm: AlgorithmKind, seed: u64) -> DesignId {
        DesignId::Selected {
            variant: variant.to_string(),
            algorithm,
            seed: Some(seed),
        }
    }

    /// An algorithm's representative selected design (its median seed).
    pub fn representative(variant: &str, algorithm: AlgorithmKind) -> DesignId {
        DesignId::Selected {
            variant: variant.to_string(),
            algorithm,
            seed: None,
        }
    }

    /// True for the baseline.
    pub fn is_baseline(&self) -> bool {
        matches!(self, DesignId::Baseline)
    }

    /// The name of a named design; `None` for the others.
    pub fn named(&self) -> Option<&str> {
        match self {
            DesignId::Named(n) => Some(n),
            _ => None,
        }
    }

    /// The algorithm and seed of one seed's selected design; `None` for the
    /// others (an algorithm's representative design names no seed).
    pub fn seeded(&self) -> Option<(AlgorithmKind, u64)> {
        match self {
            DesignId::Selected {
                algorithm,
                seed: Some(s),
                ..
            } => Some((*algorithm, *s)),
            _ => None,
        }
    }

    /// Whether `name` may name a design of `designs:` (no clash with the
    /// baseline's or a selected design's text form).
    pub fn valid_name(name: &str) -> bool {
        name != BASELINE && !name.is_empty() && !name.contains('/')
    }
}

impl fmt::Display for DesignId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignId::Baseline => f.write_str(BASELINE),
            DesignId::Named(n) => f.write_str(n),
            DesignId::Selected {
                variant,
                algorithm,
                seed: None,
            } => write!(f, "{variant}/{}", algorithm.name()),
            DesignId::Selected {
                variant,
                algorithm,
                seed: Some(s),
            } => write!(f, "{variant}/{}/seed{s}", algorithm.name()),
        }
    }
}

impl FromStr for DesignId {
    type Err = String;

    fn from_str(s: &str) -> Result<DesignId, String> {
        if s == BASELINE {
            return Ok(DesignId::Baseline);
        }
        let parts: Vec<&str> = s.split('/').collect();
        let bad = || {
            format!(
                "expected `baseline`, a design's name, `variant/algorithm` or \
                 `variant/algorithm/seedN`, got `{s}`"
            )
        };
        match parts.as_slice() {
            [name] if !name.is_empty() => Ok(DesignId::Named(name.to_string())),
            [variant, algorithm, rest @ ..] if rest.len() <= 1 && !variant.is_empty() => {
                let algorithm = AlgorithmKind::from_name(algorithm).ok_or_else(bad)?;
                let seed = match rest {
                    [] => None,
                    [s] => Some(
                        s.strip_prefix("seed")
                            .and_then(|n| n.parse().ok())
                            .ok_or_else(bad)?,
                    ),
                    _ => unreachable!("at most one part after the algorithm"),
                };
                Ok(DesignId::Selected {
                    variant: variant.to_string(),
                    algorithm,
                    seed,
                })
            }
            _ => Err(bad()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::AlgorithmKind;

    #[test]
    fn every_identity_reads_back_from_its_text() {
        let ids = [
            DesignId::Baseline,
            DesignId::Named("paper_optimized".into()),
            DesignId::representative("front_rear", AlgorithmKind::Nsga3),
            DesignId::seed("front_rear", AlgorithmKind::WeightedSumGa, 17),
        ];
        let texts = [
            "baseline",
            "paper_optimized",
            "front_rear/nsga3",
            "front_rear/weighted_sum_ga/seed17",
        ];
        for (id, text) in ids.iter().zip(texts) {
            assert_eq!(id.to_string(), text);
            assert_eq!(text.parse::<DesignId>().unwrap(), *id);
        }
        for bad in [
            "",
            "v/moead",
            "v/nsga2/seed",
            "v/nsga2/7",
            "a/nsga2/seed1/x",
            "/nsga2",
        ] {
            assert!(bad.parse::<DesignId>().is_err(), "{bad}");
        }
        assert_eq!(ids[3].seeded(), Some((AlgorithmKind::WeightedSumGa, 17)));
        assert_eq!((ids[0].seeded(), ids[2].seeded()), (None, None));
        assert!(!DesignId::valid_name("baseline") && !DesignId::valid_name("a/b"));
        assert!(DesignId::valid_name("sport"));
    }
}
