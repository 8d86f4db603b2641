//! suspension-lab: reproduce, check and extend a full-car passive-suspension
//! design study (a 7-DOF model optimised by NSGA-II against a weighted-sum GA).
//!
//! The data go one way: a spec ([`spec`]) becomes a plan of runs ([`runner`]);
//! each run drives an optimiser ([`optim`], named through [`algorithms`]) over a
//! problem ([`problems`]) whose evaluations simulate the car ([`model`]) over
//! precomputed roads ([`road`]); the runner produces the typed rows of every
//! results file ([`results`]), which the report and the drift check read back
//! ([`report`]) without knowing the runner.

#![deny(missing_docs)]

pub mod algorithms;
pub mod analysis;
pub mod check;
pub mod identity;
pub mod problems;
pub mod report;
pub mod results;
pub mod runner;
pub mod spec;
pub mod staging;
pub mod style;

/// The car, its time loop and its roads: the `suspension-model` crate.
pub use suspension_model as model;
/// The error every floor reports, re-exported from `suspension-model`.
pub use suspension_model::error;
/// Road profiles and the wheel inputs they give, from `suspension-model`.
pub use suspension_model::road;
/// The optimisers, Pareto tools and hypervolume: the `suspension-optim` crate.
pub use suspension_optim as optim;
/// Rank tests and effect sizes, from `suspension-optim`.
pub use suspension_optim::stats;

pub use error::{Error, Result};
