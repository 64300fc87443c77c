//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod adversarial_inputs;
mod closed_loop;
mod continuous_law;
mod limits;
mod presets_and_dims;
mod properties;
mod references;
mod serde_roundtrip;
mod step_metrics;
