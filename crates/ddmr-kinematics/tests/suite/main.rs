//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod path_csv;
mod properties;
mod serde_roundtrip;
