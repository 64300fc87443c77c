//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod adversarial_inputs;
mod conformance;
mod costmap;
mod errors;
mod footprints;
mod free_positions;
mod grid_properties;
mod map_files;
mod map_safety;
mod reliability;
mod serde_roundtrip;
mod tracks;
mod world_properties;
