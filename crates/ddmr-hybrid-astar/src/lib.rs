//! Reeds-Shepp and Dubins curves and a Hybrid A* planner for a
//! differential-drive robot, after section IV.C of Hassan, Abed and
//! Al-Hussaibi, "Path Planning and Trajectory Tracking Control for Two-Wheel
//! Mobile Robot", which plans with MATLAB's `plannerHybridAStar`.
//!
//! - [`reeds_shepp`]: the 48 Reeds-Shepp words, the shortest path between two
//!   poses, its length, segments and sampling;
//! - [`dubins`]: the six forward-only Dubins words with the same API;
//! - [`curve`]: the segment types both share, and [`CurvePath`], the path
//!   type of both with its accessors and sampling;
//! - [`HybridAStar`]: the Hybrid A* search of Dolgov, Thrun, Montemerlo and
//!   Diebel (2008, 2010) behind the workspace's
//!   [`Planner`](ddmr_occupancy_grid::Planner) trait, configured by
//!   [`HybridAStarConfig`], with the optional smoother of [`SmootherConfig`].
//!
//! The DDMR can turn on the spot, but Hybrid A* plans with a minimum turning
//! radius `R` (default 2 m), as MATLAB does; the returned path's directions
//! say where it drives in reverse.
//!
//! ```
//! use ddmr::kinematics::Pose2;
//! use ddmr::hybrid_astar::{dubins, reeds_shepp};
//! # fn main() -> Result<(), ddmr::hybrid_astar::HybridAStarError> {
//! let start = Pose2::new(0.0, 0.0, 0.0);
//! let goal = Pose2::new(-2.0, 3.0, 1.0);
//! let rs = reeds_shepp::shortest_path(start, goal, 1.0).expect("valid input");
//! let db = dubins::shortest_path(start, goal, 1.0).expect("valid input");
//! // Allowing reverse never makes the shortest path longer.
//! assert!(rs.length() <= db.length() + 1e-9);
//! let poses = rs.sample(0.1)?;
//! assert_eq!(poses.first(), Some(&start));
//! assert_eq!(poses.last(), Some(&goal));
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Uses [`ddmr_occupancy_grid`] (the [`Planner`](ddmr_occupancy_grid::Planner) trait,
//! [`World`](ddmr_occupancy_grid::World)) and [`ddmr_kinematics`] (the returned
//! [`Path`](ddmr_kinematics::Path)). The sampling planners are in
//! [`ddmr-sampling-planners`](https://docs.rs/ddmr-sampling-planners);
//! [`ddmr-navigation`](https://docs.rs/ddmr-navigation) replans with either;
//! the facade [`ddmr`](https://docs.rs/ddmr) re-exports them all.
//!
//! Cargo feature `serde`: `Serialize`/`Deserialize` for the configurations.

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod collision;
mod config;
pub mod curve;
pub mod dubins;
mod error;
mod heuristic;
mod planner;
pub mod reeds_shepp;
mod registry;
mod smoother;

pub use config::{HybridAStarConfig, MotionModel, SmootherConfig};
pub use curve::{CurvePath, CurveSample, Segment, SegmentKind};
/// Re-export of the workspace's driving direction (forward or reverse), the
/// direction of every curve segment.
pub use ddmr_kinematics::Direction;
pub use error::HybridAStarError;
pub use planner::HybridAStar;
pub use registry::PLANNERS;

/// Expansions per plan when the request's
/// [`PlanLimits`](ddmr_occupancy_grid::PlanLimits) sets none: about 50 MB of
/// search state at most. Limits belong to the request, not the configuration.
pub const DEFAULT_MAX_EXPANSIONS: usize = 200_000;
