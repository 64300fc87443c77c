//! `serde` support for [`NavConfig`]: it serialises as a flat record of its
//! fields; deserialising starts from `Default` (fields may be left out) and
//! runs every `with_*` setter, so a value a setter rejects is rejected with
//! its message.

use ddmr_occupancy_grid::PlanLimits;

use super::{NavConfig, Prediction};
use crate::NavError;

/// The serialised fields of a [`NavConfig`].
#[derive(serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct NavConfigRaw {
    dt: f64,
    nominal_speed: f64,
    time_limit: f64,
    start_time: f64,
    replanning: bool,
    replan_period: Option<f64>,
    horizon: f64,
    monitor_period: f64,
    min_replan_interval: f64,
    goal_moved_tolerance: Option<f64>,
    safety_margin: f64,
    check_spacing: f64,
    intercept_iterations: usize,
    planning_tolerance_fraction: f64,
    prediction: Prediction,
    plan_limits: PlanLimits,
}

impl Default for NavConfigRaw {
    fn default() -> Self {
        let c = NavConfig::default();
        Self {
            dt: c.dt,
            nominal_speed: c.nominal_speed,
            time_limit: c.time_limit,
            start_time: c.start_time,
            replanning: c.replanning,
            replan_period: c.replan_period,
            horizon: c.horizon,
            monitor_period: c.monitor_period,
            min_replan_interval: c.min_replan_interval,
            goal_moved_tolerance: c.goal_moved_tolerance,
            safety_margin: c.safety_margin,
            check_spacing: c.check_spacing,
            intercept_iterations: c.intercept_iterations,
            planning_tolerance_fraction: c.planning_tolerance_fraction,
            prediction: c.prediction,
            plan_limits: c.plan_limits,
        }
    }
}

impl TryFrom<NavConfigRaw> for NavConfig {
    type Error = NavError;

    fn try_from(r: NavConfigRaw) -> Result<Self, Self::Error> {
        Ok(NavConfig::default()
            .with_dt(r.dt)?
            .with_nominal_speed(r.nominal_speed)?
            .with_time_limit(r.time_limit)?
            .with_start_time(r.start_time)?
            .with_replanning(r.replanning)
            .with_replan_period(r.replan_period)?
            .with_horizon(r.horizon)?
            .with_monitor_period(r.monitor_period)?
            .with_min_replan_interval(r.min_replan_interval)?
            .with_goal_moved_tolerance(r.goal_moved_tolerance)?
            .with_safety_margin(r.safety_margin)?
            .with_check_spacing(r.check_spacing)?
            .with_intercept_iterations(r.intercept_iterations)
            .with_planning_tolerance_fraction(r.planning_tolerance_fraction)?
            .with_prediction(r.prediction)
            .with_plan_limits(r.plan_limits))
    }
}
