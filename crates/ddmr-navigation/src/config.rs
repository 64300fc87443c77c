//! The navigator's settings: time step, speed, replanning triggers,
//! margins, prediction model and planner limits.

use ddmr_kinematics::validate;
use ddmr_occupancy_grid::PlanLimits;

use crate::error::{NavError, non_negative, positive};

#[cfg(feature = "serde")]
mod serde_raw;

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

/// The navigator's settings. `Default` gives the values documented on each
/// builder (and in `docs/paper-reproduction.md`).
///
/// Every builder that takes a number validates it and returns
/// `Result<Self, NavError>`; the error names the field.
///
/// With the `serde` feature it serialises as a flat record of its fields;
/// deserialising starts from `Default` (fields may be left out) and runs
/// every `with_*` check.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "serde_raw::NavConfigRaw"))]
pub struct NavConfig {
    pub(crate) dt: f64,
    pub(crate) nominal_speed: f64,
    pub(crate) time_limit: f64,
    pub(crate) start_time: f64,
    pub(crate) replanning: bool,
    pub(crate) replan_period: Option<f64>,
    pub(crate) horizon: f64,
    pub(crate) monitor_period: f64,
    pub(crate) min_replan_interval: f64,
    pub(crate) goal_moved_tolerance: Option<f64>,
    pub(crate) safety_margin: f64,
    pub(crate) check_spacing: f64,
    pub(crate) intercept_iterations: usize,
    pub(crate) planning_tolerance_fraction: f64,
    pub(crate) prediction: Prediction,
    pub(crate) plan_limits: PlanLimits,
}

impl Default for NavConfig {
    fn default() -> Self {
        Self {
            dt: Self::DEFAULT_DT,
            nominal_speed: Self::DEFAULT_NOMINAL_SPEED,
            time_limit: Self::DEFAULT_TIME_LIMIT,
            start_time: 0.0,
            replanning: true,
            replan_period: Some(Self::DEFAULT_REPLAN_PERIOD),
            horizon: Self::DEFAULT_HORIZON,
            monitor_period: Self::DEFAULT_MONITOR_PERIOD,
            min_replan_interval: Self::DEFAULT_MIN_REPLAN_INTERVAL,
            goal_moved_tolerance: None,
            safety_margin: Self::DEFAULT_SAFETY_MARGIN,
            check_spacing: Self::DEFAULT_CHECK_SPACING,
            intercept_iterations: Self::DEFAULT_INTERCEPT_ITERATIONS,
            planning_tolerance_fraction: Self::DEFAULT_PLANNING_TOLERANCE_FRACTION,
            prediction: Prediction::Exact,
            plan_limits: PlanLimits::default(),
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

    /// Fixed simulation step in seconds (default 0.01 s).
    ///
    /// # Errors
    /// [`NavError::Param`] for a step
    /// that is not positive and finite.
    pub fn with_dt(mut self, dt: f64) -> Result<Self, NavError> {
        self.dt = positive(
            "dt",
            dt,
            "the simulation step must be greater than zero (seconds), e.g. 0.01",
        )?;
        Ok(self)
    }

    /// Speed along the planned path in m/s (default 1 m/s). The planner
    /// times its path at this speed (`PlanRequest::nominal_speed`) and the
    /// default follower's reference moves at it.
    ///
    /// # Errors
    /// [`NavError::Param`] for a speed
    /// that is not positive and finite.
    pub fn with_nominal_speed(mut self, speed: f64) -> Result<Self, NavError> {
        self.nominal_speed = positive(
            "nominal_speed",
            speed,
            "the nominal speed must be greater than zero (m/s), e.g. 1.0",
        )?;
        Ok(self)
    }

    /// Limit on simulated time in seconds after the start (default 600 s);
    /// the run ends as timed out when it is reached.
    ///
    /// # Errors
    /// [`NavError::Param`] for a limit
    /// that is not positive and finite.
    pub fn with_time_limit(mut self, limit: f64) -> Result<Self, NavError> {
        self.time_limit = positive(
            "time_limit",
            limit,
            "the time limit must be greater than zero (simulated seconds)",
        )?;
        Ok(self)
    }

    /// Simulated time at the start, seconds (default 0; the world's motions
    /// start at t = 0). The navigator also requires the clock to resolve its
    /// steps from here to the end of the run (see
    /// [`Navigator::with_parts`](crate::Navigator::with_parts)).
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// negative or non-finite time.
    pub fn with_start_time(mut self, t: f64) -> Result<Self, NavError> {
        self.start_time = non_negative(
            "start_time",
            t,
            "the start time must be zero or positive (seconds); the world's motions start at t = 0",
        )?;
        Ok(self)
    }

    /// Switches replanning on or off (default on). Off, the robot follows
    /// its first plan to the end whatever happens.
    #[must_use]
    pub fn with_replanning(mut self, on: bool) -> Self {
        self.replanning = on;
        self
    }

    /// Period of unconditional replanning in seconds, `None` for none
    /// (default 10 s).
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// period that is not positive and finite.
    pub fn with_replan_period(mut self, period: Option<f64>) -> Result<Self, NavError> {
        self.replan_period = match period {
            Some(p) => Some(positive(
                "replan_period",
                p,
                "the replanning period must be greater than zero (seconds), or None for no periodic replanning",
            )?),
            None => None,
        };
        Ok(self)
    }

    /// How far ahead in time the remaining path is checked against the
    /// predicted obstacles, seconds (default 5 s).
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// horizon that is not positive and finite.
    pub fn with_horizon(mut self, horizon: f64) -> Result<Self, NavError> {
        self.horizon = positive(
            "horizon",
            horizon,
            "the look-ahead horizon must be greater than zero (seconds), e.g. 5",
        )?;
        Ok(self)
    }

    /// How often the replanning triggers are evaluated, seconds (default
    /// 0.1 s; rounded to a whole number of steps, at least one).
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// period that is not positive and finite.
    pub fn with_monitor_period(mut self, period: f64) -> Result<Self, NavError> {
        self.monitor_period = positive(
            "monitor_period",
            period,
            "the monitoring period must be greater than zero (seconds), e.g. 0.1",
        )?;
        Ok(self)
    }

    /// Shortest simulated time between two plans, seconds (default 0.5 s):
    /// no trigger fires sooner after the last plan, which bounds the
    /// planning effort when the world keeps invalidating plans.
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// negative or non-finite interval.
    pub fn with_min_replan_interval(mut self, interval: f64) -> Result<Self, NavError> {
        self.min_replan_interval = non_negative(
            "min_replan_interval",
            interval,
            "the minimum replanning interval must be zero or positive (seconds)",
        )?;
        Ok(self)
    }

    /// Distance in metres between the (predicted) goal and the end of the
    /// current plan beyond which the navigator replans; `None` (default)
    /// uses the goal's own tolerance.
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// tolerance that is not positive and finite.
    pub fn with_goal_moved_tolerance(mut self, tolerance: Option<f64>) -> Result<Self, NavError> {
        self.goal_moved_tolerance = match tolerance {
            Some(d) => Some(positive(
                "goal_moved_tolerance",
                d,
                "the goal-moved tolerance must be greater than zero (metres), or None for the goal's tolerance",
            )?),
            None => None,
        };
        Ok(self)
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
    pub fn with_safety_margin(mut self, margin: f64) -> Result<Self, NavError> {
        self.safety_margin = non_negative(
            "safety_margin",
            margin,
            "the safety margin must be zero or positive (metres), e.g. 0.3",
        )?;
        Ok(self)
    }

    /// Spacing in metres of the states checked along the remaining path by
    /// the predicted-collision trigger (default 0.1 m).
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// spacing that is not positive and finite.
    pub fn with_check_spacing(mut self, spacing: f64) -> Result<Self, NavError> {
        self.check_spacing = positive(
            "check_spacing",
            spacing,
            "the check spacing must be greater than zero (metres), e.g. 0.1",
        )?;
        Ok(self)
    }

    /// Number of fixed-point iterations of the arrival-time estimate when
    /// aiming at a moving goal (default 5; 0 aims at the goal's current
    /// position).
    #[must_use]
    pub fn with_intercept_iterations(mut self, iterations: usize) -> Self {
        self.intercept_iterations = iterations;
        self
    }

    /// The planner's goal tolerance as a fraction of the goal's tolerance
    /// (default 0.5), leaving room for the follower's stand-off and
    /// tracking error.
    ///
    /// # Errors
    /// [`NavError::Param`] outside (0, 1].
    pub fn with_planning_tolerance_fraction(mut self, fraction: f64) -> Result<Self, NavError> {
        positive(
            "planning_tolerance_fraction",
            fraction,
            "must be in (0, 1]: the planner must end within the goal's tolerance",
        )?;
        validate::in_range(
            "planning_tolerance_fraction",
            fraction,
            0.0,
            1.0,
            "must be in (0, 1]: the planner must end within the goal's tolerance",
        )?;
        self.planning_tolerance_fraction = fraction;
        Ok(self)
    }

    /// What the navigator assumes about future motions (default [`Prediction::Exact`]).
    #[must_use]
    pub fn with_prediction(mut self, prediction: Prediction) -> Self {
        self.prediction = prediction;
        self
    }

    /// Limits passed to the planner on every call (default: the planner's
    /// own). A wall-time limit makes runs depend on the machine's speed.
    #[must_use]
    pub fn with_plan_limits(mut self, limits: PlanLimits) -> Self {
        self.plan_limits = limits;
        self
    }

    /// The simulation step, seconds.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The nominal speed, m/s.
    pub fn nominal_speed(&self) -> f64 {
        self.nominal_speed
    }

    /// The limit on simulated time, seconds.
    pub fn time_limit(&self) -> f64 {
        self.time_limit
    }

    /// The start time, seconds.
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// Whether replanning is on.
    pub fn replanning(&self) -> bool {
        self.replanning
    }

    /// The period of unconditional replanning, seconds.
    pub fn replan_period(&self) -> Option<f64> {
        self.replan_period
    }

    /// The look-ahead horizon, seconds.
    pub fn horizon(&self) -> f64 {
        self.horizon
    }

    /// The period of the replanning checks, seconds.
    pub fn monitor_period(&self) -> f64 {
        self.monitor_period
    }

    /// The shortest time between two plans, seconds.
    pub fn min_replan_interval(&self) -> f64 {
        self.min_replan_interval
    }

    /// The goal-moved tolerance, metres (`None`: the goal's own).
    pub fn goal_moved_tolerance(&self) -> Option<f64> {
        self.goal_moved_tolerance
    }

    /// The planning safety margin, metres.
    pub fn safety_margin(&self) -> f64 {
        self.safety_margin
    }

    /// The spacing of the predicted-collision check, metres.
    pub fn check_spacing(&self) -> f64 {
        self.check_spacing
    }

    /// The number of arrival-time iterations.
    pub fn intercept_iterations(&self) -> usize {
        self.intercept_iterations
    }

    /// The planner's goal tolerance as a fraction of the goal's.
    pub fn planning_tolerance_fraction(&self) -> f64 {
        self.planning_tolerance_fraction
    }

    /// The prediction model.
    pub fn prediction(&self) -> Prediction {
        self.prediction
    }

    /// The planner limits.
    pub fn plan_limits(&self) -> PlanLimits {
        self.plan_limits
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
    use ddmr_kinematics::validate::{Expected, ParamError};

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
