//! Problems the optimisers solve: the full car, and benchmark problems with
//! known Pareto fronts that validate the optimisers.

pub mod benchmark;
pub mod full_car;

pub use benchmark::Benchmark;
pub use full_car::{Excitation, FullCar, Grouping};
