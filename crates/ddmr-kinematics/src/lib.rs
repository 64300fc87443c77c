//! Kinematics of a two-wheel differential-drive mobile robot (DDMR).
//!
//! This crate implements section III of Hassan, Abed and Al-Hussaibi, "Path
//! Planning and Trajectory Tracking Control for Two-Wheel Mobile Robot"
//! (equations 1 to 10):
//!
//! - [`Pose2`], [`Twist`], [`WheelSpeeds`] and [`WheelVelocities`], with
//!   angles normalised into (-pi, pi] by [`normalize_angle`];
//! - [`DiffDrive`]: wheel radius r and track width D (validated), forward
//!   kinematics [`DiffDrive::to_twist`] (eq. 5/9), inverse kinematics
//!   [`DiffDrive::to_wheels`] (eq. 10), curvature-preserving wheel
//!   saturation [`DiffDrive::saturate`];
//! - the [`Plant`] trait that controllers drive, implemented by
//!   [`DiffDrive`] with state [`Pose2`] and input [`Twist`];
//! - integrators: explicit Euler, RK4 and the exact arc ([`Integrator`]);
//! - the nonholonomic constraint of eq. 2 as [`nonholonomic_residual`];
//! - the workspace's vocabulary: [`Point`], [`Direction`], the
//!   time-parameterised [`Path`] (the one arc-length implementation) and the
//!   parameter checks of [`validate`] with their [`ParamError`];
//! - [`Path::to_csv`] and [`Path::from_csv`] (errors: [`PathCsvError`]);
//! - with the `serde` feature, `Serialize`/`Deserialize` for the data types;
//!   [`Path`] and [`DiffDrive`] run their constructors' checks when
//!   deserialised.
//!
//! ```
//! use ddmr::kinematics::{DiffDrive, Plant, Pose2, Twist};
//! # fn main() -> Result<(), ddmr::kinematics::KinematicsError> {
//! // The paper's robot, wheels limited to 30 rad/s.
//! let robot = DiffDrive::default().with_max_wheel_speed(30.0)?;
//! // Drive a circle of radius 1 m at 0.5 m/s for one period.
//! let twist = Twist::new(0.5, 0.5);
//! let period = 2.0 * std::f64::consts::PI / twist.omega;
//! let steps = 1000;
//! let path = robot.rollout(&Pose2::default(), &twist, period / steps as f64, steps)?;
//! let end = path.last().unwrap();
//! assert!(end.distance(&Pose2::default()) < 1e-9);
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! The layer-0 vocabulary of the [`ddmr`](https://docs.rs/ddmr) family:
//! [`ddmr-occupancy-grid`](https://docs.rs/ddmr-occupancy-grid) (worlds,
//! the `Planner` trait) re-exports [`Path`], [`Pose2`] and [`Direction`];
//! the planners [`ddmr-sampling-planners`](https://docs.rs/ddmr-sampling-planners)
//! and [`ddmr-hybrid-astar`](https://docs.rs/ddmr-hybrid-astar) return
//! [`Path`]s; [`ddmr-pid-control`](https://docs.rs/ddmr-pid-control) drives
//! a [`Plant`] such as [`DiffDrive`]; [`ddmr-navigation`](https://docs.rs/ddmr-navigation)
//! plans and follows in a moving world.

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod direction;
mod drive;
mod error;
mod integrate;
mod path;
mod path_csv;
mod plant;
mod pose;
#[cfg(feature = "serde")]
mod serde_raw;
/// Parameter validation shared by every ddmr crate: [`ddmr_params::validate`],
/// re-exported under its old path.
#[doc(inline)]
pub use ddmr_params::validate;

pub use ddmr_params::ParamError;
pub use direction::Direction;
pub use drive::{DiffDrive, Twist, WheelSpeeds, WheelVelocities};
pub use error::KinematicsError;
pub use integrate::{Integrator, integrate_euler, integrate_exact, integrate_rk4, nonholonomic_residual};
pub use path::{MAX_RESAMPLED_POSES, Path};
pub use path_csv::{PATH_CSV_HEADER, PathCsvError};
pub use plant::{MAX_ROLLOUT_STEPS, Plant};
pub use pose::{Pose2, angle_diff, normalize_angle};

/// A position in the plane, metres (world coordinates).
pub type Point = nalgebra::Point2<f64>;
