//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod adversarial_inputs;
mod cost_aware;
mod footprints;
mod grid_conformance;
mod grid_planners;
mod serde_roundtrip;
mod sipp;
