//! The paper's 7-DOF full-car model: parameters, exact discretisation, the
//! time loop and the metrics it measures, its stationary (spectral) responses,
//! and the roads that drive it. The floor every other crate stands on: it
//! knows nothing of optimisers, specs, results files or reports.

#![deny(missing_docs)]

pub mod comfort;
pub mod discrete;
pub mod error;
pub mod metrics;
pub mod modes;
pub mod road;
pub mod seats;
pub mod simulate;
pub mod statics;
pub mod stationary;
pub mod vehicle;

pub use metrics::{needs_extended, Extended, Limits, Metric, Metrics};
pub use simulate::{isa, Isa, Simulator, Trace, LANES};
pub use vehicle::{Suspension, Vehicle};
