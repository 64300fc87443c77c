//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod conformance;
mod footprint;
mod planners;
mod properties;
mod reliability;
mod rrt_star_fingerprint;
mod serde_roundtrip;
