//! The paper's 7-DOF full-car model: parameters, exact discretisation, the
//! time loop and the metrics it measures.

pub mod comfort;
pub mod discrete;
pub mod metrics;
pub mod modes;
pub mod simulate;
pub mod stationary;
pub mod vehicle;

pub use metrics::{Limits, Metric, Metrics};
pub use simulate::{isa, Isa, Simulator, Trace, LANES};
pub use vehicle::{Suspension, Vehicle};
