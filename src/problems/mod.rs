//! Problems the optimisers solve: the full car, and benchmark problems with
//! known Pareto fronts that validate the optimisers.

pub mod benchmark;
pub mod full_car;
pub mod scenarios;

pub use benchmark::Benchmark;
pub use full_car::{Case, Excitation, FullCar, Grouping, Pairs, BAR_VARIABLES, REBOUND_VARIABLES};
pub use scenarios::{Aggregate, Feasibility, Statistic};
