//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod conformance;
mod cost_penalty;
mod curves;
mod planner;
mod reliability;
mod serde_roundtrip;
mod waits;
