//! Sampling-based path planners for a differential-drive robot: RRT, BiRRT
//! (RRT-Connect), RRT* and Informed RRT*, behind the workspace's
//! [`Planner`](ddmr_occupancy_grid::Planner) trait and aware of moving obstacles.
//!
//! Section IV of Hassan, Abed and Al-Hussaibi, "Path Planning and Trajectory
//! Tracking Control for Two-Wheel Mobile Robot", plans with MATLAB's
//! `plannerRRT` and `plannerBiRRT` (IV.A, IV.B) in two 100 m x 100 m worlds
//! with moving obstacles, using a 1 m connection distance and 0.01 m or 1 m
//! validation distance (IV.D). This crate provides:
//!
//! - [`Rrt`]: LaValle's RRT with goal bias (MATLAB `plannerRRT`, OMPL `RRT`);
//! - [`BiRrt`]: RRT-Connect of Kuffner and LaValle, with the greedy connect
//!   heuristic on or off (MATLAB `plannerBiRRT`, OMPL `RRTConnect`);
//! - [`RrtStar`]: Karaman and Frazzoli's RRT* with choose-parent and rewiring
//!   in the shrinking radius (or among the k nearest nodes), which the paper
//!   does not have;
//! - [`InformedRrtStar`]: Gammell, Srinivasa and Barfoot's Informed RRT*,
//!   RRT* sampling only the ellipse that can hold a shorter path once it has
//!   one;
//! - configurations with MATLAB's parameter names, validated field by field
//!   by fallible `with_*` methods ([`RrtConfig`], [`BiRrtConfig`],
//!   [`RrtStarConfig`], [`ConfigError`]); iteration and wall-time limits
//!   come from the request's [`PlanLimits`](ddmr_occupancy_grid::PlanLimits);
//! - [`SegmentValidator`]: edge checks that give exactly the answer of
//!   [`World::segment_is_free_at`](ddmr_occupancy_grid::World::segment_is_free_at)
//!   while skipping the states a distance bound proves free.
//!
//! Every planner owns a caller-seeded `rand_chacha::ChaCha8Rng`: the same
//! seed gives the same plan, bit for bit (leave the wall-time limit off for
//! that). The nearest node to a sample comes from a k-d tree (kiddo); RRT*'s
//! neighbourhoods (radius or k nearest) from uniform buckets that adapt to
//! the tree's size and clustering (exact answers, ties broken by node
//! index, so they never depend on the bucket layout). Each
//! node carries its arrival time, `start_time + path length / nominal_speed`,
//! and edges are validated in space-time, so plans avoid where the moving
//! obstacles will be. Plans report the raw length (what the paper compares)
//! separately from the length after optional greedy shortcutting, and fill
//! in [`PlanStats`](ddmr_occupancy_grid::PlanStats) with iterations, nodes per
//! tree, wall time and every tree edge (as MATLAB's `TreeData`).
//!
//! **Footprints.** In a world with a polygon
//! [`Footprint`](ddmr_occupancy_grid::Footprint)
//! ([`World::with_footprint`](ddmr_occupancy_grid::World::with_footprint), e.g.
//! a rectangular robot) the planners still plan positions, and each pose
//! heads along its segment, so they check the footprint as the robot would
//! drive the path: along every edge at the edge's heading (the states of
//! [`World::segment_pose_free_at`](ddmr_occupancy_grid::World::segment_pose_free_at)),
//! and turning in place at every vertex from the incoming to the outgoing
//! heading ([`World::turn_is_free_at`](ddmr_occupancy_grid::World::turn_is_free_at);
//! at the start from the start pose's heading; none at the goal, whose
//! heading the planners ignore), against the static map and the moving
//! obstacles (exactly, as
//! [`World::is_pose_free_at`](ddmr_occupancy_grid::World::is_pose_free_at)).
//! Turns take no time in the arrival-time model. A returned path therefore
//! passes [`World::path_footprint_is_free`](ddmr_occupancy_grid::World::path_footprint_is_free)
//! at the validation distance. A disc footprint needs no turn checks (a
//! disc is the same at every heading).
//!
//! ```
//! use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
//! use ddmr::sampling_planners::{BiRrt, BiRrtConfig, RrtStar, RrtStarConfig};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // A 10 m x 10 m map at 0.1 m with a box in the middle, a 0.2 m robot.
//! let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin())?;
//! grid.fill_rect(Point::new(4.0, 3.0), Point::new(6.0, 7.0), true)?;
//! let world = World::new(grid, 0.2)?;
//! let request = PlanRequest::new(&world, Pose2::new(1.0, 5.0, 0.0), Pose2::new(9.0, 5.0, 0.0));
//!
//! let config = BiRrtConfig::default().with_max_connection_distance(1.0)?.with_validation_distance(0.01)?;
//! let plan = BiRrt::with_seed(config, 42).plan(&request)?;
//! assert!(world.path_is_free(&plan.path, 0.01));
//! assert!(plan.raw_length > 8.0);
//!
//! // RRT* with shortcutting, for a shorter path.
//! // Limits belong to the request: 1500 iterations for this query.
//! let config = RrtStarConfig::default().with_shortcut(true);
//! let better = RrtStar::with_seed(config, 42).plan(&request.with_max_iterations(1500))?;
//! assert!(better.path.length() <= better.raw_length);
//! assert!(world.path_is_free(&better.path, 0.01));
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Uses [`ddmr_occupancy_grid`] (the [`Planner`](ddmr_occupancy_grid::Planner) trait,
//! [`World`](ddmr_occupancy_grid::World)) and [`ddmr_kinematics`] (the returned
//! [`Path`](ddmr_kinematics::Path)). The other planner family is
//! [`ddmr-hybrid-astar`](https://docs.rs/ddmr-hybrid-astar);
//! [`ddmr-navigation`](https://docs.rs/ddmr-navigation) replans with either;
//! the facade [`ddmr`](https://docs.rs/ddmr) re-exports them all.
//!
//! Cargo feature `serde`: `Serialize`/`Deserialize` for the configurations.

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// The constructors and getters every planner of this crate has: a
/// configuration and a caller-seeded generator.
macro_rules! seeded_planner {
    ($planner:ident, $config:ty) => {
        impl $planner {
            /// A planner drawing from `rng`.
            pub fn new(config: $config, rng: ChaCha8Rng) -> Self {
                Self { config, rng }
            }

            /// A planner drawing from `ChaCha8Rng::seed_from_u64(seed)`.
            pub fn with_seed(config: $config, seed: u64) -> Self {
                Self::new(config, <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed))
            }

            /// The configuration.
            pub fn config(&self) -> &$config {
                &self.config
            }

            /// The random number generator, in its current state.
            pub fn rng(&self) -> &ChaCha8Rng {
                &self.rng
            }
        }
    };
}

mod birrt;
mod config;
mod error;
mod informed;
mod query;
mod registry;
mod rrt;
mod rrt_star;
mod segment;
mod tree;

pub use birrt::BiRrt;
pub use config::{BiRrtConfig, DEFAULT_MAX_ITERATIONS, RrtConfig, RrtStarConfig};
pub use error::ConfigError;
pub use informed::InformedRrtStar;
pub use registry::PLANNERS;
pub use rrt::Rrt;
pub use rrt_star::RrtStar;
pub use segment::SegmentValidator;
