//! The closed loop for a two-wheel differential-drive robot in a dynamic
//! world: plan with any [`Planner`](ddmr_occupancy_grid::Planner), follow the path
//! with the paper's PID tracker, replan, and intercept a moving goal.
//!
//! Section IV.D of Hassan, Abed and Al-Hussaibi, "Path Planning and
//! Trajectory Tracking Control for Two-Wheel Mobile Robot", plans paths
//! among three moving obstacles, in its second world toward a moving goal;
//! its section V tracks references with a two-loop PID. This crate joins the
//! two halves: the planned path is what the controller tracks.
//!
//! - [`Navigator`]: a fixed-step simulation over a `World`, a
//!   [`DiffDrive`](ddmr_kinematics::DiffDrive), any planner and a
//!   [`Follower`]; it replans at a period, when the remaining path is
//!   predicted to collide within a look-ahead horizon, and when the goal
//!   has moved away from the plan's end; it aims a moving goal where it
//!   will be on arrival ([`intercept`]); a collision ends the run as
//!   [`Outcome::Collided`];
//! - [`NavConfig`] with [`Prediction`]: what the navigator assumes about
//!   the obstacles' and goal's future motion (exact, constant velocity,
//!   frozen, or observed: noisy, range-limited position measurements at a
//!   sensing rate, filtered by a constant-velocity Kalman filter per
//!   obstacle, [`Tracker`], and predicted with radii that grow with the
//!   look-ahead time);
//! - a safety layer (on by default): between replans, every step, the
//!   commanded twist is checked by a braking simulation against the
//!   current prediction, and the robot brakes (within optional acceleration
//!   limits) when it would be hit within its stopping distance; the record
//!   lists its interventions ([`SafetyEvent`]) and a collision says whether
//!   the robot was moving or was hit while stopped;
//! - plans that wait (e.g. a safe-interval planner's): a path whose times
//!   are not its arc lengths at the nominal speed is followed on its own
//!   times ([`TrackedPath::is_timed`]), the robot standing still during a
//!   wait;
//! - followers: [`ReferenceFollower`] (default: pid-control's
//!   `TrackingController` chasing the plan's time-parameterised
//!   [`TrackedPath`] reference), [`PurePursuit`] and [`Mppi`], a
//!   model-predictive controller after Nav2's MPPI whose [`Critic`]s see the
//!   predicted moving obstacles at each rollout state's own time (through
//!   [`Follower::command_with`] and its [`FollowContext`]); the registry
//!   [`FOLLOWERS`] names them for the experiments and Python;
//! - [`NavigationRecord`]: outcome, trajectory, every plan, traveled and
//!   planned lengths, time to the goal, replans, planning wall time and
//!   minimum clearance; [`Observer`] receives the [`Event`]s of a run.
//!
//! A disc crosses the robot's line after the robot has passed (the
//! straight-line planner below checks its line in space-time):
//!
//! ```
//! use ddmr::kinematics::{DiffDrive, Pose2};
//! use ddmr::navigation::Navigator;
//! use ddmr::occupancy_grid::{
//!     Goal, MovingObstacle, ObstacleShape, OccupancyGrid, Path, Plan, PlanError, PlanRequest, PlanStats, Planner,
//!     Point, StopReason, World,
//! };
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! struct Straight;
//! impl Planner for Straight {
//!     fn plan(&mut self, r: &PlanRequest<'_>) -> Result<Plan, PlanError> {
//!         r.validate()?;
//!         let path = Path::from_points(&[r.start_point(), r.goal_point()], r.start_time, r.nominal_speed)?;
//!         if !r.world.path_is_free(&path, 0.05) {
//!             return Err(PlanError::no_path(StopReason::Blocked, PlanStats::new()));
//!         }
//!         Ok(Plan::new(path, PlanStats::new()))
//!     }
//! }
//! // 20 m x 10 m; a 1 m disc moving down across x = 10 at 0.25 m/s.
//! let grid = OccupancyGrid::new(200, 100, 0.1, Point::origin())?;
//! let disc = MovingObstacle::new(ObstacleShape::disc(1.0)?, Point::new(10.0, 9.0), Point::new(10.0, 0.0), 0.25)?;
//! let world = World::new(grid, 0.2)?.with_obstacle(disc);
//! // The paper's robot with wheels limited to 40 rad/s (top speed 1.32 m/s).
//! let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
//! let mut nav = Navigator::new(world, robot, Straight)?;
//! let goal = Goal::fixed(Point::new(18.0, 5.0), 0.5)?;
//! let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &goal)?;
//! assert!(record.outcome.is_reached(), "{:?}", record.outcome);
//! // 16 m at the nominal 1 m/s, less the goal tolerance, plus the start-up lag.
//! let t = record.time_to_goal().unwrap();
//! assert!(t > 15.0 && t < 16.5, "{t}");
//! assert!(record.min_gap() > 0.5);
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Plans with any [`Planner`](ddmr_occupancy_grid::Planner) of
//! [`ddmr_occupancy_grid`] (e.g. [`ddmr-sampling-planners`](https://docs.rs/ddmr-sampling-planners)
//! or [`ddmr-hybrid-astar`](https://docs.rs/ddmr-hybrid-astar)), follows the
//! path with the controllers of [`ddmr_pid_control`], and drives a
//! [`DiffDrive`](ddmr_kinematics::DiffDrive) of [`ddmr_kinematics`]; the
//! facade [`ddmr`](https://docs.rs/ddmr) re-exports them all.
//!
//! Cargo feature `serde`: `Serialize`/`Deserialize` for [`NavConfig`] and
//! the plan records; `Serialize` for [`Outcome`] and [`NavigationRecord`].

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod config;
mod error;
mod follower;
mod mppi;
mod navigator;
mod observe;
mod predict;
mod record;
mod registry;
mod tracked;

pub use config::{NavConfig, Prediction};
pub use error::NavError;
pub use follower::{FollowContext, Follower, PurePursuit, ReferenceFollower};
pub use mppi::{
    ConstraintCritic, CostCritic, Critic, CriticData, GoalAngleCritic, GoalCritic, MAX_MPPI_STATES, MAX_TIME_STEPS,
    MAX_WINDOW_POINTS, MovingObstaclesCritic, Mppi, MppiConfig, ObstaclesCritic, PathAlignCritic, PathAngleCritic,
    PathFollowCritic, PreferForwardCritic, TwirlingCritic, WAIT_SLACK, WINDOW_SPACING, default_critics,
};
pub use navigator::{
    Event, MAX_CHECKS, MAX_SAFETY_SAMPLES, MAX_STEPS, Navigator, Observer, PATH_END_GRACE, predicted_collision,
};
pub use observe::{
    Estimate, INITIAL_VELOCITY_STD, MAX_TURN_RATE, MIN_MEASUREMENT_STD, MIN_TURN_SPEED, Tracker, TurnRate,
};
pub use predict::{MAX_INTERCEPT_ITERATIONS, intercept, predicted_goal, predicted_obstacles};
pub use record::{
    NavigationRecord, Outcome, PlanRecord, PlanningTime, ReplanReason, SafetyEvent, SafetyReason, TrajectorySample,
};
pub use registry::{
    BuildFollower, FOLLOWERS, FollowerEntry, MPPI, MPPI_SPEED_FRACTION, PID, PURE_PURSUIT, find_follower, mppi_config,
};
pub use tracked::{TIMING_TOLERANCE, TrackedPath};
