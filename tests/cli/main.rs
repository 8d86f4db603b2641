//! The tool's tests above the model: the command line end to end, the
//! optimisers on known fronts, the report, sharded runs and the seeded fuzz
//! test, as modules of one test binary so that the tool is linked once. The
//! model's own tests live in `crates/suspension-model/tests`; the Slurm
//! job-array test is `tests/slurm.rs`.

#[path = "../common/mod.rs"]
mod common;

mod budgets;
mod columns;
mod commands;
mod docs;
mod extended;
mod fuzz;
mod hostile;
mod optimisers;
mod reference_front;
mod report;
mod scenarios;
mod shards;
mod snapshot;
mod spec_roads;
mod stationary;
mod verdict;
