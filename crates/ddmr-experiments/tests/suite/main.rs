//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod animated_runs;
mod report;
mod shard;
mod tuning_objective;
