//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod strategies;

mod adversarial_inputs;
mod batch;
mod convergence;
mod determinism;
mod errors;
mod limits;
mod objective_checks;
mod observer_stop;
mod optimizer_settings;
mod properties;
mod pso_bounds;
mod pso_reinitialize;
mod registry;
mod regression;
mod serde_roundtrip;
mod statistics;
mod user_step;
