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
pub mod error;
pub mod model;
pub mod report;
pub mod results;
pub mod road;
pub mod runner;
pub mod spec;
pub mod stats;
pub mod style;

pub use error::{Error, Result};
pub mod optim;
pub mod problems;
