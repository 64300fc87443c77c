//! # ddmr
//!
//! Planning and control for two-wheel differential-drive mobile robots.
//! This crate is a thin facade: it re-exports the workspace's crates under
//! short names and holds no logic of its own.
//!
//! Each module is one crate of the workspace under its own name without the
//! `ddmr_` prefix: `ddmr::occupancy_grid` is the crate `ddmr-occupancy-grid`
//! (library `ddmr_occupancy_grid`), and so on.
//!
//! | module | crate | what it holds |
//! |---|---|---|
//! | [`params`] | `ddmr-params` | parameter validation ([`ParamError`](crate::params::ParamError), [`validate`](crate::params::validate)) and [`settings!`](crate::params::settings), which declares a configuration once |
//! | [`kinematics`] | `ddmr-kinematics` | poses, [`Path`](crate::kinematics::Path), [`DiffDrive`](crate::kinematics::DiffDrive), the [`Plant`](crate::kinematics::Plant) trait, parameter validation |
//! | [`occupancy_grid`] | `ddmr-occupancy-grid` | occupancy grids, moving obstacles, [`World`](crate::occupancy_grid::World), costs, footprints, map files, the [`Planner`](crate::occupancy_grid::Planner) trait |
//! | [`search`] | `ddmr-search` | the generic best-first (A*) search core the grid planners and Hybrid A* run on |
//! | [`grid_planners`] | `ddmr-grid-planners` | [`GridAStar`](crate::grid_planners::GridAStar) and [`ThetaStar`](crate::grid_planners::ThetaStar) |
//! | [`sampling_planners`] | `ddmr-sampling-planners` | [`Rrt`](crate::sampling_planners::Rrt), [`BiRrt`](crate::sampling_planners::BiRrt), [`RrtStar`](crate::sampling_planners::RrtStar), [`InformedRrtStar`](crate::sampling_planners::InformedRrtStar) |
//! | [`hybrid_astar`] | `ddmr-hybrid-astar` | [`HybridAStar`](crate::hybrid_astar::HybridAStar), Reeds-Shepp and Dubins curves |
//! | [`metaheuristics`] | `ddmr-metaheuristics` | the [`Optimizer`](crate::metaheuristics::Optimizer) trait, PSO, HBPO and others, statistics |
//! | [`pid_control`] | `ddmr-pid-control` | [`Pid`](crate::pid_control::Pid), the paper's [`TrackingController`](crate::pid_control::TrackingController), references, simulation |
//! | [`planners`] | `ddmr-planners` | every planner above behind one registry ([`planners()`](crate::planners::planners), [`find`](crate::planners::find)) |
//! | [`scenarios`] | `ddmr-scenarios` | the JSON world format ([`Scenario`](crate::scenarios::Scenario)) and the DynaBARN-style generator ([`DynaBarn`](crate::scenarios::DynaBarn)) |
//! | [`navigation`] | `ddmr-navigation` | the [`Navigator`](crate::navigation::Navigator): plan, follow, replan, intercept |
//! | [`recording`] | `ddmr-recording` | a run as an MCAP file in Foxglove's schemas and as an animated HTML page ([`Recording`](crate::recording::Recording)) |
//!
//! Each module re-exports its crate as it is (not inlined), so its pages
//! are the crate's own, where signatures read in the workspace's
//! vocabulary (`Point`, not nalgebra's `OPoint<f64, Const<2>>`). Every doc
//! example in the workspace imports through the facade (`use
//! ddmr::occupancy_grid::...`), so it compiles as pasted into a crate that
//! depends on `ddmr`.
//!
//! What each crate holds is in the crate table of the
//! [README](https://github.com/ddmr-rs/ddmr#crates); how they fit together
//! (layers, the shared vocabulary, the configuration style, adding a planner
//! or an optimizer) is in
//! [docs/architecture.md](https://github.com/ddmr-rs/ddmr/blob/main/docs/architecture.md).
//!
//! Randomised code never seeds itself: planners own a [`rng::ChaCha8Rng`]
//! and optimizers borrow one. `ddmr::rng` (and [`prelude`]) re-export it
//! with [`rng::SeedableRng`], the matching versions of `rand_chacha` and
//! `rand`, so seeding needs no extra dependency:
//!
//! ```
//! use ddmr::prelude::*;
//! use ddmr::occupancy_grid::{OccupancyGrid, Point, World};
//! use ddmr::metaheuristics::{Bounds, Budget, Pso};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let world = World::new(OccupancyGrid::new(20, 20, 0.5, Point::origin())?, 0.3)?;
//! let start = world.sample_free(&mut ChaCha8Rng::seed_from_u64(1), 0.0).ok_or("no free point")?;
//! assert!(world.is_free_at(start, 0.0));
//!
//! let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
//! let bounds = Bounds::uniform(2, -1.0, 1.0)?;
//! let mut rng = ChaCha8Rng::seed_from_u64(7);
//! let best = Pso::default().minimize(&sphere, &bounds, &Budget::new(20, 30)?, &mut rng)?;
//! assert!(best.best_value < 1e-3);
//! # Ok(()) }
//! ```
//!
//! Cargo feature `parallel` (on by default) passes through to
//! `ddmr-metaheuristics/parallel`: optimizers built `with_parallel(true)`
//! evaluate a population with rayon (bit-identical results either way).
//! Cargo feature `serde` (off by default) turns on every crate's `serde`
//! feature: `Serialize`/`Deserialize` for poses, paths, plans, planner and
//! controller configurations, gains, world descriptions and optimizer
//! results, where deserialising a validated type runs its constructor's
//! checks.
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

#[doc(no_inline)]
pub use ddmr_grid_planners as grid_planners;
#[doc(no_inline)]
pub use ddmr_hybrid_astar as hybrid_astar;
#[doc(no_inline)]
pub use ddmr_kinematics as kinematics;
#[doc(no_inline)]
pub use ddmr_metaheuristics as metaheuristics;
#[doc(no_inline)]
pub use ddmr_navigation as navigation;
#[doc(no_inline)]
pub use ddmr_occupancy_grid as occupancy_grid;
#[doc(no_inline)]
pub use ddmr_params as params;
#[doc(no_inline)]
pub use ddmr_pid_control as pid_control;
#[doc(no_inline)]
pub use ddmr_planners as planners;
#[doc(no_inline)]
pub use ddmr_recording as recording;
#[doc(no_inline)]
pub use ddmr_sampling_planners as sampling_planners;
#[doc(no_inline)]
pub use ddmr_scenarios as scenarios;
#[doc(no_inline)]
pub use ddmr_search as search;

/// The README's examples, compiled and run as doc tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The CPU-independent math functions (`sin`, `cos`, `atan2`, `exp`,
/// `hypot`, ...) the workspace computes with: a pure-Rust port of musl's
/// libm, the same bits on every x86-64 CPU, where the standard library's
/// `f64` methods call the platform's C library. A user-written plant,
/// cost or optimizer that should be reproducible everywhere uses them too.
pub use libm;

/// The random number generator every randomised part of ddmr takes, the
/// trait that seeds it (`ChaCha8Rng::seed_from_u64(seed)`) and the one that
/// draws from it (`rng.random_range(a..b)`, for a user-written optimizer),
/// from the versions of `rand_chacha` and `rand` the workspace uses.
pub mod rng {
    pub use rand::{RngExt, SeedableRng};
    pub use rand_chacha::ChaCha8Rng;
}

/// The narrow trait interfaces and the seeded RNG, for a glob import.
pub mod prelude {
    pub use crate::kinematics::Plant;
    pub use crate::metaheuristics::Optimizer;
    pub use crate::occupancy_grid::Planner;
    pub use crate::rng::{ChaCha8Rng, SeedableRng};
}
