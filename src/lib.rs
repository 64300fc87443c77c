//! # ddmr
//!
//! Planning and control for two-wheel differential-drive mobile robots.
//! This crate is a thin facade: it re-exports the workspace's crates under
//! short names and holds no logic of its own.
//!
//! | module | package (library name) |
//! |---|---|
//! | `ddmr::kinematics` | `ddmr-kinematics` |
//! | `ddmr::grid` | `ddmr-occupancy-grid` (`occupancy_grid`) |
//! | `ddmr::sampling` | `ddmr-sampling-planners` (`sampling_planners`) |
//! | `ddmr::hybrid_astar` | `ddmr-hybrid-astar` (`hybrid_astar`) |
//! | `ddmr::optim` | `ddmr-metaheuristics` (`metaheuristics`) |
//! | `ddmr::control` | `ddmr-pid-control` (`pid_control`) |
//! | `ddmr::navigation` | `ddmr-navigation` |
//!
//! What each crate holds is in the crate table of the
//! [README](https://github.com/ddmr-rs/ddmr#crates); how they fit together
//! (layers, the shared vocabulary, the configuration style, adding a planner
//! or an optimizer) is in
//! [docs/architecture.md](https://github.com/ddmr-rs/ddmr/blob/main/docs/architecture.md).
//!
//! The paper's experiments live in `ddmr-experiments`, which only the
//! examples use (so the facade does not pull in plotting): run
//! `cargo run --release --example paper`.
//!
//! ```
//! use ddmr::prelude::*;
//! use ddmr::kinematics::{DiffDrive, Pose2, Twist};
//! # fn main() -> Result<(), ddmr::kinematics::KinematicsError> {
//! let robot = DiffDrive::new(0.033, 0.105)?;
//! let p = robot.step(&Pose2::default(), &Twist::new(1.0, 0.0), 1.0);
//! assert!((p.x - 1.0).abs() < 1e-12);
//! # Ok(()) }
//! ```

pub use ddmr_kinematics as kinematics;
pub use ddmr_navigation as navigation;
pub use hybrid_astar;
pub use metaheuristics as optim;
pub use occupancy_grid as grid;
pub use pid_control as control;
pub use sampling_planners as sampling;

/// The README's examples, compiled and run as doc tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The narrow trait interfaces, for a glob import.
pub mod prelude {
    pub use crate::grid::Planner;
    pub use crate::kinematics::Plant;
    pub use crate::optim::Optimizer;
}
