//! The crate's integration tests as one test binary: one module per
//! area, one link and one build of the test dependencies for all.

mod common;

mod errors;
mod frames;
mod html;
mod mcap_read;
mod sizes;
