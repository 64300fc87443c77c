//! The navigator's settings: time step, speed, replanning triggers,
//! margins, prediction model and planner limits.

use ddmr_occupancy_grid::PlanLimits;
use ddmr_params::validate::{self, optional};

use crate::error::{NavError, non_negative, positive};

/// What the navigator believes about the future motion of the moving
/// obstacles and of the goal, when it plans and when it checks the
/// remaining path. The simulated world itself always moves by its true
/// motions, and collisions are always checked against the truth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Prediction {
    /// The true motions are known (the paper's setting: every obstacle's
    /// start, target and speed are given). Default.
    #[default]
    Exact,
    /// Every obstacle and the goal keep their current velocity forever
    /// (what a robot that measures positions and velocities can assume).
    ConstantVelocity,
    /// Obstacles and goal stay where they are now (a planner on a frozen
    /// snapshot of the world).
    Static,
}

ddmr_params::settings! {
    /// The navigator's settings. `Default` gives the values documented on each
    /// builder (and in `docs/paper-reproduction.md`).
    ///
    /// Every builder that takes a number validates it and returns
    /// `Result<Self, NavError>`; the error names the field.
    ///
    /// Declared with [`ddmr_params::settings!`] ([`SETTINGS`](Self::SETTINGS)
    /// lists the settings). With the `serde` feature it serialises as a flat
    /// record of its fields; deserialising starts from `Default` (fields may be
    /// left out) and runs every `with_*` setter.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct NavConfig {
        type Error = NavError;
        type Mirror = NavConfigRaw;

        /// Fixed simulation step in seconds (default 0.01 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a step
        /// that is not positive and finite.
        dt: f64 = NavConfig::DEFAULT_DT => {
            get "The simulation step, seconds.";
            set with_dt(dt) = positive(
                "dt",
                dt,
                "the simulation step must be greater than zero (seconds), e.g. 0.01",
            );
        }
        /// Speed along the planned path in m/s (default 1 m/s). The planner
        /// times its path at this speed (`PlanRequest::nominal_speed`) and the
        /// default follower's reference moves at it.
        ///
        /// # Errors
        /// [`NavError::Param`] for a speed
        /// that is not positive and finite.
        nominal_speed: f64 = NavConfig::DEFAULT_NOMINAL_SPEED => {
            get "The nominal speed, m/s.";
            set with_nominal_speed(speed) = positive(
                "nominal_speed",
                speed,
                "the nominal speed must be greater than zero (m/s), e.g. 1.0",
            );
        }
        /// Limit on simulated time in seconds after the start (default 600 s);
        /// the run ends as timed out when it is reached.
        ///
        /// # Errors
        /// [`NavError::Param`] for a limit
        /// that is not positive and finite.
        time_limit: f64 = NavConfig::DEFAULT_TIME_LIMIT => {
            get "The limit on simulated time, seconds.";
            set with_time_limit(limit) = positive(
                "time_limit",
                limit,
                "the time limit must be greater than zero (simulated seconds)",
            );
        }
        /// Simulated time at the start, seconds (default 0; the world's motions
        /// start at t = 0). The navigator also requires the clock to resolve its
        /// steps from here to the end of the run (see
        /// [`Navigator::with_parts`](crate::Navigator::with_parts)).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite time.
        start_time: f64 = 0.0 => {
            get "The start time, seconds.";
            set with_start_time(t) = non_negative(
                "start_time",
                t,
                "the start time must be zero or positive (seconds); the world's motions start at t = 0",
            );
        }
        /// Switches replanning on or off (default on). Off, the robot follows
        /// its first plan to the end whatever happens.
        replanning: bool = true => {
            get "Whether replanning is on.";
            set with_replanning(on);
        }
        /// Period of unconditional replanning in seconds, `None` for none
        /// (default 10 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// period that is not positive and finite.
        replan_period: Option<f64> = Some(NavConfig::DEFAULT_REPLAN_PERIOD) => {
            get "The period of unconditional replanning, seconds.";
            set with_replan_period(period) = optional(period, |v| {
                validate::positive(
                    "replan_period",
                    v,
                    "the replanning period must be greater than zero (seconds), or None for no periodic replanning",
                )
            });
        }
        /// How far ahead in time the remaining path is checked against the
        /// predicted obstacles, seconds (default 5 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// horizon that is not positive and finite.
        horizon: f64 = NavConfig::DEFAULT_HORIZON => {
            get "The look-ahead horizon, seconds.";
            set with_horizon(horizon) = positive(
                "horizon",
                horizon,
                "the look-ahead horizon must be greater than zero (seconds), e.g. 5",
            );
        }
        /// How often the replanning triggers are evaluated, seconds (default
        /// 0.1 s; rounded to a whole number of steps, at least one).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// period that is not positive and finite.
        monitor_period: f64 = NavConfig::DEFAULT_MONITOR_PERIOD => {
            get "The period of the replanning checks, seconds.";
            set with_monitor_period(period) = positive(
                "monitor_period",
                period,
                "the monitoring period must be greater than zero (seconds), e.g. 0.1",
            );
        }
        /// Shortest simulated time between two plans, seconds (default 0.5 s):
        /// no trigger fires sooner after the last plan, which bounds the
        /// planning effort when the world keeps invalidating plans.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite interval.
        min_replan_interval: f64 = NavConfig::DEFAULT_MIN_REPLAN_INTERVAL => {
            get "The shortest time between two plans, seconds.";
            set with_min_replan_interval(interval) = non_negative(
                "min_replan_interval",
                interval,
                "the minimum replanning interval must be zero or positive (seconds)",
            );
        }
        /// Distance in metres between the (predicted) goal and the end of the
        /// current plan beyond which the navigator replans; `None` (default)
        /// uses the goal's own tolerance.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// tolerance that is not positive and finite.
        goal_moved_tolerance: Option<f64> = None => {
            get "The goal-moved tolerance, metres (`None`: the goal's own).";
            set with_goal_moved_tolerance(tolerance) = optional(tolerance, |v| {
                validate::positive(
                    "goal_moved_tolerance",
                    v,
                    "the goal-moved tolerance must be greater than zero (metres), or None for the goal's tolerance",
                )
            });
        }
        /// Extra clearance in metres added to the robot when planning (default
        /// 0.3 m; a disc's radius grows by it, a polygon footprint is padded by
        /// it on every side, [`World::with_padding`](ddmr_occupancy_grid::World::with_padding)),
        /// so that tracking errors do not turn a grazing plan
        /// into a collision. Collisions are always checked with the true
        /// radius; the predicted-collision check uses the plan's radius minus
        /// half the margin.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite margin.
        safety_margin: f64 = NavConfig::DEFAULT_SAFETY_MARGIN => {
            get "The planning safety margin, metres.";
            set with_safety_margin(margin) = non_negative(
                "safety_margin",
                margin,
                "the safety margin must be zero or positive (metres), e.g. 0.3",
            );
        }
        /// Spacing in metres of the states checked along the remaining path by
        /// the predicted-collision trigger (default 0.1 m).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// spacing that is not positive and finite.
        check_spacing: f64 = NavConfig::DEFAULT_CHECK_SPACING => {
            get "The spacing of the predicted-collision check, metres.";
            set with_check_spacing(spacing) = positive(
                "check_spacing",
                spacing,
                "the check spacing must be greater than zero (metres), e.g. 0.1",
            );
        }
        /// Number of fixed-point iterations of the arrival-time estimate when
        /// aiming at a moving goal (default 5; 0 aims at the goal's current
        /// position).
        intercept_iterations: usize = NavConfig::DEFAULT_INTERCEPT_ITERATIONS => {
            get "The number of arrival-time iterations.";
            set with_intercept_iterations(iterations);
        }
        /// The planner's goal tolerance as a fraction of the goal's tolerance
        /// (default 0.5), leaving room for the follower's stand-off and
        /// tracking error.
        ///
        /// # Errors
        /// [`NavError::Param`] outside (0, 1].
        planning_tolerance_fraction: f64 = NavConfig::DEFAULT_PLANNING_TOLERANCE_FRACTION => {
            get "The planner's goal tolerance as a fraction of the goal's.";
            set with_planning_tolerance_fraction(fraction) = validate::positive(
                "planning_tolerance_fraction",
                fraction,
                "must be in (0, 1]: the planner must end within the goal's tolerance",
            )
            .and_then(|f| {
                validate::in_range(
                    "planning_tolerance_fraction",
                    f,
                    0.0,
                    1.0,
                    "must be in (0, 1]: the planner must end within the goal's tolerance",
                )
            });
        }
        /// What the navigator assumes about future motions (default [`Prediction::Exact`]).
        prediction: Prediction = Prediction::Exact => {
            get "The prediction model.";
            set with_prediction(prediction);
        }
        /// Limits passed to the planner on every call (default: the planner's
        /// own). A wall-time limit makes runs depend on the machine's speed.
        plan_limits: PlanLimits = PlanLimits::default() => {
            get "The planner limits.";
            set with_plan_limits(limits);
        }
    }
}

impl NavConfig {
    /// Default simulation step, seconds (pid-control's default step).
    pub const DEFAULT_DT: f64 = 0.01;
    /// Default nominal speed along the path, m/s: the paper's mean linear
    /// velocity (section V.D, Fig. 15a).
    pub const DEFAULT_NOMINAL_SPEED: f64 = 1.0;
    /// Default limit on simulated time, seconds.
    pub const DEFAULT_TIME_LIMIT: f64 = 600.0;
    /// Default period of unconditional replanning, seconds.
    pub const DEFAULT_REPLAN_PERIOD: f64 = 10.0;
    /// Default look-ahead horizon of the predicted-collision check, seconds.
    pub const DEFAULT_HORIZON: f64 = 5.0;
    /// Default period of the replanning checks, seconds.
    pub const DEFAULT_MONITOR_PERIOD: f64 = 0.1;
    /// Default shortest time between two plans, seconds.
    pub const DEFAULT_MIN_REPLAN_INTERVAL: f64 = 0.5;
    /// Default safety margin added to the robot radius when planning, metres.
    pub const DEFAULT_SAFETY_MARGIN: f64 = 0.3;
    /// Default spacing of the states checked along the remaining path, metres.
    pub const DEFAULT_CHECK_SPACING: f64 = 0.1;
    /// Default number of fixed-point iterations of the arrival-time estimate.
    pub const DEFAULT_INTERCEPT_ITERATIONS: usize = 5;
    /// Default planner goal tolerance, as a fraction of the goal's tolerance.
    pub const DEFAULT_PLANNING_TOLERANCE_FRACTION: f64 = 0.5;

    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of whole steps in the time limit (at least one).
    pub(crate) fn steps(&self) -> usize {
        // The small slack keeps 1.0 / 0.1 = 9.999... + rounding from adding a step.
        let n = (self.time_limit / self.dt - 1e-9).ceil();
        if n >= 1.0 { n.min(usize::MAX as f64) as usize } else { 1 }
    }

    /// The monitoring period in whole steps (at least one).
    pub(crate) fn monitor_steps(&self) -> usize {
        let n = (self.monitor_period / self.dt).round();
        if n >= 1.0 { n.min(usize::MAX as f64) as usize } else { 1 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_params::{Expected, ParamError};

    #[test]
    fn builders_validate_and_name_the_field() {
        let c = NavConfig::default();
        assert!(matches!(
            c.with_dt(0.0),
            Err(NavError::Param(ParamError { name: "dt", .. }))
        ));
        assert!(matches!(
            c.with_dt(f64::NAN),
            Err(NavError::Param(ParamError {
                name: "dt",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            c.with_nominal_speed(-1.0),
            Err(NavError::Param(ParamError {
                name: "nominal_speed",
                ..
            }))
        ));
        assert!(matches!(
            c.with_time_limit(f64::INFINITY),
            Err(NavError::Param(ParamError {
                name: "time_limit",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            c.with_start_time(-1.0),
            Err(NavError::Param(ParamError { name: "start_time", .. }))
        ));
        assert!(matches!(
            c.with_replan_period(Some(0.0)),
            Err(NavError::Param(ParamError {
                name: "replan_period",
                ..
            }))
        ));
        assert_eq!(c.with_replan_period(None).unwrap().replan_period(), None);
        assert!(matches!(
            c.with_horizon(-2.0),
            Err(NavError::Param(ParamError { name: "horizon", .. }))
        ));
        assert!(matches!(
            c.with_monitor_period(0.0),
            Err(NavError::Param(ParamError {
                name: "monitor_period",
                ..
            }))
        ));
        assert!(matches!(
            c.with_min_replan_interval(f64::NAN),
            Err(NavError::Param(ParamError {
                name: "min_replan_interval",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            c.with_goal_moved_tolerance(Some(0.0)),
            Err(NavError::Param(ParamError {
                name: "goal_moved_tolerance",
                ..
            }))
        ));
        assert!(matches!(
            c.with_safety_margin(-0.1),
            Err(NavError::Param(ParamError {
                name: "safety_margin",
                ..
            }))
        ));
        assert!(matches!(
            c.with_check_spacing(0.0),
            Err(NavError::Param(ParamError {
                name: "check_spacing",
                ..
            }))
        ));
        for bad in [0.0, 1.5, -0.5] {
            assert!(matches!(
                c.with_planning_tolerance_fraction(bad),
                Err(NavError::Param(ParamError {
                    name: "planning_tolerance_fraction",
                    ..
                }))
            ));
        }
        assert!(c.with_planning_tolerance_fraction(1.0).is_ok());
    }

    #[test]
    fn step_counts() {
        let c = NavConfig::default()
            .with_dt(0.01)
            .unwrap()
            .with_time_limit(1.0)
            .unwrap();
        assert_eq!(c.steps(), 100);
        assert_eq!(c.monitor_steps(), 10);
        let c = c.with_monitor_period(0.001).unwrap();
        assert_eq!(c.monitor_steps(), 1);
        let c = c.with_time_limit(0.001).unwrap();
        assert_eq!(c.steps(), 1);
    }
}
