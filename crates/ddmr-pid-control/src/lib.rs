//! PID and feedforward trajectory tracking for two-wheel differential-drive
//! robots.
//!
//! This crate implements section V of Hassan, Abed and Al-Hussaibi, "Path
//! Planning and Trajectory Tracking Control for Two-Wheel Mobile Robot"
//! (equations 11 to 17 and 23 to 26), and a standard baseline beyond it:
//!
//! - [`Pid`]: a discrete PID with output limits, anti-windup (clamping or
//!   back-calculation), derivative on error or on measurement, a first-order
//!   derivative filter and reset;
//! - references behind the [`Reference`] trait, with analytic velocities:
//!   the paper's [`Circle`] (eq. 25) and [`Infinity`] (eq. 26), a
//!   parameterised [`Step`], and [`PathReference`] along a planned polyline;
//! - controllers behind the [`Controller`] trait: the paper's two-loop
//!   [`TrackingController`] (eq. 14 to 17, [`paper_errors`]) and
//!   [`Kanayama`]'s feedforward tracker (1990);
//! - [`simulate_continuous`], the paper's loop in continuous time (ode45),
//!   and [`simulate_continuous_law`], any memoryless [`ControlLaw`] (such
//!   as [`Kanayama`]) there;
//! - [`simulate`], a closed loop generic over
//!   [`Plant`](ddmr_kinematics::Plant) that records a [`Trace`], and the
//!   allocation-free optimiser objectives [`TrackingCost`] (the ISE of
//!   eq. 24 from six gains) and [`KanayamaCost`];
//! - metrics: [`ise`], [`iae`], [`itae`], [`TrackingMetrics`] (mean and RMS
//!   errors) and [`step_metrics`] (rise time, overshoot, settling time,
//!   steady-state error);
//! - [`rollout::RolloutStates`]: open-loop rollouts of a drive under
//!   batches of control sequences on the same lane kernel (the model of a
//!   sampling-based predictive controller).
//!
//! Tracking the paper's circle with the paper's controller:
//!
//! ```
//! use ddmr::kinematics::{DiffDrive, Pose2};
//! use ddmr::pid_control::{Circle, SimConfig, TrackingController, TrackingGains, simulate};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // The paper's robot (r = 0.033 m, D = 0.105 m), wheels limited to 40 rad/s.
//! let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
//! let mut controller = TrackingController::new(TrackingGains::from([2.0, 0.5, 0.0, 6.0, 0.0, 0.1]))?;
//! let circle = Circle::paper(); // eq. 25: one lap in 62.8 s
//! let config = SimConfig::default().with_initial_pose(Pose2::new(1.8, 0.0, 1.5))?;
//! let trace = simulate(&robot, &mut controller, &circle, &config)?;
//! // Leave out the first quarter lap, then the robot trails the point by about d_o.
//! let m = trace.metrics_from(circle.period() / 4.0);
//! assert!(m.mean_position_error < controller.standoff() + 0.05);
//! assert!(trace.samples().iter().all(|s| s.wheels.max_abs() <= 40.0 + 1e-9));
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Drives any [`Plant`](ddmr_kinematics::Plant) of [`ddmr_kinematics`]
//! (the paper's [`DiffDrive`](ddmr_kinematics::DiffDrive)) and tracks a
//! [`Path`](ddmr_kinematics::Path) through [`PathReference`]. Its gains are
//! tuned by the optimizers of
//! [`ddmr-metaheuristics`](https://docs.rs/ddmr-metaheuristics) (in
//! [`ddmr-experiments`](https://docs.rs/ddmr-experiments)), and
//! [`ddmr-navigation`](https://docs.rs/ddmr-navigation) uses its
//! controllers to follow planned paths; the facade
//! [`ddmr`](https://docs.rs/ddmr) re-exports them all.
//!
//! Cargo feature `serde`: `Serialize`/`Deserialize` for gains, options,
//! samples, metrics and [`SimConfig`].

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod continuous;
mod controller;
mod error;
mod lanes;
mod metrics;
pub mod ode;
mod pid;
mod reference;
pub mod rollout;
mod sim;

pub use continuous::{
    ContinuousConfig, ContinuousRun, DEFAULT_FILTER_COEFFICIENT, Derivative, HeadingError, SolverStats,
    simulate_continuous, simulate_continuous_law,
};
pub use controller::{
    COMMAND_CAP, ControlLaw, Controller, DEFAULT_STANDOFF, Kanayama, KanayamaGains, LINE_OF_SIGHT_MIN_DISTANCE,
    TrackingController, TrackingGains, TrackingOutput, paper_errors,
};
pub use error::ControlError;
pub use metrics::{ErrorSample, SETTLING_BAND, StepMetrics, TrackingMetrics, iae, ise, itae, step_metrics};
pub use pid::{AntiWindup, DerivativeOn, Pid, PidGains};
pub use reference::{Circle, Infinity, PathReference, Reference, ReferenceSample, Step};
pub use sim::{
    DEFAULT_DIVERGENCE_DISTANCE, DEFAULT_DT, DIVERGED_COST, KanayamaCost, MAX_TRACE_SAMPLES, STEP_RESOLUTION,
    SimConfig, Trace, TraceSample, TrackingCost, check_time_interval, max_resolved_time, simulate,
};
