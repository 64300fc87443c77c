//! The settings' validation.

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
