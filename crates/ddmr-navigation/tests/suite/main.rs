//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod adversarial;
mod mppi_settings;
mod paper_worlds;
mod properties;
mod replanning;
mod safety_every_step;
mod scenarios;
mod sensing_safety;
mod serde_roundtrip;
mod time_resolution;
mod waits;
