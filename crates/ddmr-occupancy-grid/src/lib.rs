//! The world a ddmr planner plans in, and the [`Planner`] trait.
//!
//! Section IV of Hassan, Abed and Al-Hussaibi, "Path Planning and Trajectory
//! Tracking Control for Two-Wheel Mobile Robot", plans in a 2-D binary
//! occupancy map with moving obstacles and, in its second scenario, a moving
//! goal. This crate provides:
//!
//! - [`OccupancyGrid`]: a bit-packed binary map (one bit per cell) with
//!   world/cell conversions that never wrap, cell editing, rectangle fill,
//!   shape rasterisation, point queries, MATLAB-style sampled segment checks
//!   and an exact Amanatides-Woo cell traversal;
//! - [`DistanceField`]: the exact Euclidean distance transform
//!   (Felzenszwalb-Huttenlocher), for inflation and clearance;
//! - [`ObstacleShape`], [`Motion`], [`MovingObstacle`] and [`Goal`]:
//!   parry2d-f64 shapes whose reference point follows a [`LinearMotion`]
//!   (straight line with a [`MotionPolicy`]) or a keyframe [`Track`]
//!   (linear or Catmull-Rom, stopping, jumping or closed loops), queried
//!   exactly, optionally growing with time ([`MovingObstacle::with_growth`]);
//! - [`World`]: static grid + moving obstacles + robot radius, with the
//!   space-time queries [`World::is_free_at`], [`World::clearance_at`],
//!   [`World::segment_is_free_at`] and [`World::snapshot`];
//! - [`Footprint`]: a disc or an oriented convex polygon (a rectangular
//!   robot) that a [`World`] can carry instead of its disc
//!   ([`World::from_footprint`], [`World::with_footprint`]), checked by
//!   [`World::is_pose_free_at`] through the distance field where it
//!   decides and by an exact polygon test in between, and exactly against
//!   moving obstacles;
//! - [`Costmap`]: a cost layer with the semantics of Nav2's inflation layer
//!   ([`LETHAL_OBSTACLE`], [`INSCRIBED_INFLATED_OBSTACLE`], an exponential
//!   decay by the [`InflationConfig`]'s cost scaling factor, a policy for
//!   unknown cells), computed from the exact distance field and read and
//!   written as a ROS map;
//! - the [`Planner`] trait with [`PlanRequest`], [`Path`], [`PlanStats`],
//!   [`Plan`] and [`PlanError`], shared by every planner in the workspace;
//! - map files: ROS `map_server` PGM (P5 and P2) + YAML, read and written
//!   ([`OccupancyGrid::load_ros_map`], [`OccupancyGrid::save_ros_map`]),
//!   and a `.`/`#` text format ([`OccupancyGrid::from_text`]);
//! - the paper's two worlds, [`paper_world_1`] and [`paper_world_2`].
//!
//! ```
//! use ddmr::occupancy_grid::{MovingObstacle, ObstacleShape, OccupancyGrid, Point, World};
//! # fn main() -> Result<(), ddmr::occupancy_grid::GridError> {
//! // A 10 m x 10 m map at 0.1 m with a wall, and a disc moving across it.
//! let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin())?;
//! grid.fill_rect(Point::new(4.0, 0.0), Point::new(4.5, 6.0), true)?;
//! let disc = MovingObstacle::new(ObstacleShape::disc(0.5)?, Point::new(8.0, 1.0), Point::new(8.0, 9.0), 1.0)?;
//! let world = World::new(grid, 0.2)?.with_obstacle(disc);
//! assert!(!world.is_free_at(Point::new(4.2, 3.0), 0.0)); // in the wall
//! assert!(!world.is_free_at(Point::new(8.0, 5.0), 4.0)); // the disc is there at t = 4 s
//! assert!(world.is_free_at(Point::new(8.0, 5.0), 0.0));
//! // Crossing the disc's track early (x = 8 at t = 1.75 s, disc at y = 2.75) is free, late is not.
//! assert!(world.segment_is_free_at(Point::new(1.0, 8.0), 0.0, Point::new(9.0, 8.0), 2.0, 0.01));
//! assert!(!world.segment_is_free_at(Point::new(1.0, 8.0), 0.0, Point::new(9.0, 8.0), 8.0, 0.01));
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Built on [`ddmr_kinematics`] (whose [`Path`], [`Pose2`] and
//! [`Direction`] it re-exports). Planners implementing [`Planner`]:
//! [`ddmr-grid-planners`](https://docs.rs/ddmr-grid-planners) (grid A*,
//! Theta*), [`ddmr-sampling-planners`](https://docs.rs/ddmr-sampling-planners)
//! (RRT, BiRRT, RRT*, Informed RRT*) and
//! [`ddmr-hybrid-astar`](https://docs.rs/ddmr-hybrid-astar);
//! [`ddmr-navigation`](https://docs.rs/ddmr-navigation) runs them in a
//! moving world; the facade [`ddmr`](https://docs.rs/ddmr) re-exports them
//! all.
//!
//! Cargo features: `testing` (the planner conformance suite), `serde`
//! (`Serialize`/`Deserialize` for plans, limits, settings and the world
//! description; a grid travels as a compact bit set).

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod cost;
mod distance;
mod error;
mod footprint;
mod free_positions;
mod grid;
mod mapfile;
mod motion;
mod paper;
mod planner;
#[cfg(feature = "serde")]
mod serde_raw;
#[cfg(feature = "serde")]
pub mod serde_secs;
mod shape;
#[cfg(feature = "testing")]
pub mod testing;
mod world;

pub use cost::{
    Costmap, FREE_SPACE, INSCRIBED_INFLATED_OBSTACLE, InflationConfig, LETHAL_OBSTACLE, NO_INFORMATION, UnknownCells,
};
pub use distance::{DistanceField, TOUCH_TOLERANCE};
pub use error::{GridError, PlanError};
pub use footprint::{Footprint, FootprintCheck, FootprintRule, MAX_FOOTPRINT_VERTICES};
pub use free_positions::SAMPLE_FREE_ATTEMPTS;
pub use grid::{MAX_CELLS, OccupancyGrid};
pub use mapfile::{MapError, MapMode, PgmImage, RosMapOptions, RosMapYaml};
pub use motion::{
    Goal, Interpolation, Keyframe, LinearMotion, MAX_KEYFRAMES, MAX_TRACK_COORDINATE, MAX_TRACK_TIME, Motion,
    MotionPolicy, MovingObstacle, ObstacleAt, Track, TrackEnd,
};
pub use paper::{
    PAPER_MAP_SIZE, PaperScenario, PaperWorldConfig, WORLD1_GOALS, WORLD1_OBSTACLES, WORLD1_START, WORLD2_GOAL_TARGET,
    WORLD2_GOALS, WORLD2_OBSTACLES, WORLD2_START, paper_world_1, paper_world_2,
};
pub use planner::{
    BuildPlanner, Capabilities, Plan, PlanLimits, PlanRequest, PlanStats, Planner, PlannerEntry, PlannerSettings,
    STRAIGHT_LINE, StopReason, StraightLine, find_planner,
};
pub use shape::{MAX_POLYGON_EXTENT, MAX_POLYGON_SIDES, MIN_POLYGON_AREA_RATIO, MIN_POLYGON_EXTENT, ObstacleShape};
pub use world::World;

/// Re-export of the kinematics crate's point type: a position in world
/// coordinates, metres.
pub use ddmr_kinematics::Point;

/// Re-export of the kinematics crate's pose type, used in paths and requests.
pub use ddmr_kinematics::{Direction, Path, Pose2};
/// Re-export of the parry2d-f64 version this crate uses, for
/// [`ObstacleShape::as_parry`] and custom queries.
pub use parry2d_f64 as parry;
