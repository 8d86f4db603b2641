//! suspension-lab: reproduce, check and extend a full-car passive-suspension
//! design study (a 7-DOF model optimised by NSGA-II against a weighted-sum GA).
//!
//! The data go one way: a spec ([`spec`]) becomes a plan of runs ([`runner`]);
//! each run drives an optimiser ([`optim`]) over a problem ([`problems`]) whose
//! evaluations simulate the car ([`model`]) over precomputed roads ([`road`]);
//! results are written as Parquet ([`results`]) and read back for reports and
//! drift checks ([`report`]).

#![deny(missing_docs)]

pub mod error;
pub mod model;
pub mod report;
pub mod results;
pub mod road;
pub mod runner;
pub mod spec;

pub use error::{Error, Result};
pub mod optim;
pub mod problems;
