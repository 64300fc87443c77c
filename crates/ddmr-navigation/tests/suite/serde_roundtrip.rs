//! With the `serde` feature: the navigator's configuration, plan records
//! and whole navigation records survive JSON, a configuration a setter
//! would reject is rejected with the setter's message, and outcomes
//! serialise with their error message and read it back.
#![cfg(feature = "serde")]

use crate::strategies;

use std::time::Duration;

use ddmr_kinematics::{Pose2, Twist};
use ddmr_navigation::{NavConfig, Outcome, PlanRecord, PlanningTime, Prediction, ReplanReason, TrajectorySample};
use ddmr_occupancy_grid::{Path, Plan, PlanError, PlanLimits, PlanStats, Point};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(&back, value, "{json}");
}

#[test]
fn nav_config_round_trips() -> Result<(), Box<dyn std::error::Error>> {
    let config = NavConfig::default()
        .with_dt(0.02)?
        .with_replan_period(None)?
        .with_goal_moved_tolerance(Some(0.4))?
        .with_prediction(Prediction::ConstantVelocity)
        .with_plan_limits(PlanLimits::new().with_max_wall_time(Duration::from_millis(50)));
    round_trip(&config);
    round_trip(&NavConfig::default());
    let partial: NavConfig = serde_json::from_str(r#"{"nominal_speed":0.5,"prediction":"Static"}"#)?;
    assert_eq!(
        partial,
        NavConfig::default()
            .with_nominal_speed(0.5)?
            .with_prediction(Prediction::Static)
    );
    Ok(())
}

#[test]
fn invalid_nav_configs_are_rejected_with_the_setter_message() {
    let cases = [
        (
            r#"{"dt":-0.01}"#,
            NavConfig::default().with_dt(-0.01).unwrap_err().to_string(),
        ),
        (
            r#"{"replan_period":0.0}"#,
            NavConfig::default()
                .with_replan_period(Some(0.0))
                .unwrap_err()
                .to_string(),
        ),
    ];
    for (json, expected) in cases {
        let err = serde_json::from_str::<NavConfig>(json).unwrap_err().to_string();
        assert!(err.contains(&expected), "{json}: {err:?} should contain {expected:?}");
    }
}

#[test]
fn records_round_trip() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::from_points(&[Point::new(0.0, 0.0), Point::new(1.0, 1.0)], 2.0, 1.0)?;
    round_trip(&PlanRecord {
        t: 2.0,
        reason: ReplanReason::PredictedCollision { at: 3.5 },
        start: Pose2::new(0.0, 0.0, 0.3),
        aim: Point::new(1.0, 1.0),
        plan: Plan::new(path, PlanStats::new()),
        wall_time: Duration::from_micros(250),
        without_margin: true,
    });
    round_trip(&TrajectorySample {
        t: 0.5,
        pose: Pose2::new(1.0, 2.0, 0.1),
        twist: Twist::new(0.4, -0.2),
        clearance: 0.75,
    });
    let mut time = PlanningTime::default();
    time.add(Duration::from_millis(3));
    round_trip(&time);
    Ok(())
}

#[test]
fn outcomes_serialise_with_the_error_message() {
    let error = PlanError::GoalOutsideMap {
        x: 50.0,
        y: 1.0,
        min_x: 0.0,
        min_y: 0.0,
        max_x: 10.0,
        max_y: 10.0,
    };
    let json = serde_json::to_value(Outcome::NoPath {
        t: 1.0,
        error: error.clone(),
    })
    .unwrap();
    assert_eq!(json["NoPath"]["error"], serde_json::Value::String(error.to_string()));
    let json = serde_json::to_value(Outcome::Reached { t: 9.5 }).unwrap();
    assert_eq!(json, serde_json::json!({"Reached": {"t": 9.5}}));
    // Read back, the error is its message.
    let text = serde_json::to_string(&Outcome::NoPath {
        t: 1.0,
        error: error.clone(),
    })
    .unwrap();
    let back: Outcome = serde_json::from_str(&text).unwrap();
    let recorded = PlanError::Recorded {
        message: error.to_string(),
    };
    assert_eq!(
        back,
        Outcome::NoPath {
            t: 1.0,
            error: recorded
        }
    );
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
}

#[test]
fn samples_are_arrays_and_durations_seconds() {
    let sample = TrajectorySample {
        t: 0.5,
        pose: Pose2::new(1.0, 2.0, 0.25),
        twist: Twist::new(0.4, -0.2),
        clearance: f64::INFINITY,
    };
    assert_eq!(
        serde_json::to_string(&sample).unwrap(),
        "[0.5,1.0,2.0,0.25,0.4,-0.2,null]"
    );
    // An infinite clearance (an empty map) is written as null and read back.
    round_trip(&sample);
    let mut time = PlanningTime::default();
    time.add(Duration::from_micros(1500));
    time.add(Duration::from_micros(250));
    assert_eq!(
        serde_json::to_value(time).unwrap(),
        serde_json::json!({"calls": 2, "total": 0.00175, "max": 0.0015})
    );
    let err = serde_json::from_str::<PlanningTime>(r#"{"calls":1,"total":-0.5,"max":0.0}"#).unwrap_err();
    assert!(err.to_string().contains("-0.5"), "{err}");
}

/// A whole run of the paper's world 1 (the first goal, BiRRT) survives
/// JSON: every sample, plan, path, statistic and duration reads back equal.
#[test]
fn a_paper_world_record_round_trips() -> Result<(), Box<dyn std::error::Error>> {
    use ddmr_navigation::{NavigationRecord, Navigator};
    use ddmr_occupancy_grid::{PaperWorldConfig, paper_world_1};
    use ddmr_sampling_planners::{BiRrt, BiRrtConfig};

    let scenario = paper_world_1(&PaperWorldConfig::default())?;
    let planner = BiRrt::with_seed(BiRrtConfig::default().with_validation_distance(1.0)?, 3);
    let config = NavConfig::default().with_dt(0.05)?.with_time_limit(300.0)?;
    let mut nav = Navigator::new(scenario.world.clone(), strategies::robot(), planner)?.with_config(config)?;
    let goal = &scenario.goals[0];
    let heading = strategies::heading(scenario.start, goal.position_at(0.0));
    let record = nav.run(Pose2::new(scenario.start.x, scenario.start.y, heading), goal)?;
    assert!(
        record.outcome.is_reached() && record.trajectory.len() > 100,
        "{:?}",
        record.outcome
    );
    assert!(record.plans.iter().all(|p| !p.plan.stats.tree_edges.is_empty()));
    let json = serde_json::to_string(&record)?;
    let back: NavigationRecord = serde_json::from_str(&json)?;
    assert_eq!(back, record);
    assert_eq!(serde_json::to_string(&back)?, json);
    // In an empty map every clearance is infinite, written as null.
    let planner = BiRrt::with_seed(BiRrtConfig::default(), 1);
    let mut nav =
        Navigator::new(strategies::empty_world(10.0, 6.0), strategies::robot(), planner)?.with_config(config)?;
    let record = nav.run(Pose2::new(1.0, 3.0, 0.0), &strategies::fixed_goal(8.0, 3.0))?;
    assert!(record.outcome.is_reached() && record.min_clearance == f64::INFINITY);
    let back: NavigationRecord = serde_json::from_str(&serde_json::to_string(&record)?)?;
    assert_eq!(back, record);
    Ok(())
}

/// The sensing, safety and acceleration settings, the safety layer's
/// events and the collision's moving flag survive JSON; a record written
/// without the newer fields reads back with their defaults.
#[test]
fn sensing_and_safety_fields_round_trip() -> Result<(), Box<dyn std::error::Error>> {
    use ddmr_navigation::{NavigationRecord, Navigator, SafetyEvent, SafetyReason};
    let config = NavConfig::default()
        .with_prediction(Prediction::Observed)
        .with_sensing_period(0.2)?
        .with_sensing_range(Some(8.0))?
        .with_sensing_noise(0.03)?
        .with_sensing_seed(u64::MAX)
        .with_process_noise(0.5)?
        .with_track_timeout(2.0)?
        .with_growth_sigmas(3.0)?
        .with_growth_floor(0.1)?
        .with_growth_horizon(Some(1.5))?
        .with_turn_prediction(false)
        .with_safety_layer(false)
        .with_safety_reaction_time(0.3)?
        .with_safety_stop_margin(0.07)?
        .with_safety_prediction(Some(Prediction::ConstantVelocity))
        .with_max_linear_accel(Some(1.5))?
        .with_max_angular_accel(Some(4.0))?;
    round_trip(&config);
    let event = SafetyEvent {
        t: 1.5,
        reason: SafetyReason::PredictedHit { at: 1.6, obstacle: 2 },
        speed: 0.9,
        until: Some(2.0),
    };
    round_trip(&event);
    round_trip(&SafetyEvent { until: None, ..event });
    let hit = Outcome::Collided {
        t: 3.0,
        x: 1.0,
        y: 2.0,
        clearance: 0.1,
        moving: false,
    };
    round_trip(&hit);
    let old: Outcome = serde_json::from_str(r#"{"Collided":{"t":3.0,"x":1.0,"y":2.0,"clearance":0.1}}"#)?;
    assert_eq!(
        old,
        Outcome::Collided {
            t: 3.0,
            x: 1.0,
            y: 2.0,
            clearance: 0.1,
            moving: true,
        }
    );
    // A whole record with safety events and a hit while stopped.
    let world = strategies::empty_world(40.0, 10.0).with_obstacle(strategies::disc(0.5, (30.0, 5.0), (0.0, 5.0), 1.0));
    let config = NavConfig::default()
        .with_prediction(Prediction::Static)
        .with_replanning(false)
        .with_safety_prediction(Some(Prediction::Observed))
        .with_safety_evasion_horizon(None)?
        .with_time_limit(40.0)?;
    let mut nav =
        Navigator::new(world, strategies::robot(), strategies::DetourPlanner::straight())?.with_config(config)?;
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &strategies::fixed_goal(18.0, 5.0))?;
    assert!(!record.safety_events.is_empty());
    assert_eq!(record.outcome.collision_kind(), Some("hit while stopped"));
    let json = serde_json::to_string(&record)?;
    let back: NavigationRecord = serde_json::from_str(&json)?;
    assert_eq!(back, record);
    // Without the newer fields: no safety events, a moving collision.
    let mut value: serde_json::Value = serde_json::from_str(&json)?;
    value.as_object_mut().unwrap().remove("safety_events");
    value["outcome"]["Collided"].as_object_mut().unwrap().remove("moving");
    let old: NavigationRecord = serde_json::from_value(value)?;
    assert!(old.safety_events.is_empty() && old.outcome.collision_kind() == Some("robot moving"));
    Ok(())
}

#[test]
fn every_nav_setting_has_a_field_and_a_replayed_setter() {
    use ddmr_params::testing::{SettingCase, check_settings};
    use serde_json::json;
    let cases: Vec<SettingCase> = vec![
        ("dt", json!(0.02), Some((json!(0.0), "dt"))),
        ("nominal_speed", json!(2.0), Some((json!(-1.0), "nominal_speed"))),
        ("time_limit", json!(60.0), Some((json!(0.0), "time_limit"))),
        ("start_time", json!(1.0), Some((json!(-1.0), "start_time"))),
        ("replanning", json!(false), None),
        ("replan_period", json!(null), Some((json!(0.0), "replan_period"))),
        ("horizon", json!(2.0), Some((json!(0.0), "horizon"))),
        ("monitor_period", json!(0.2), Some((json!(0.0), "monitor_period"))),
        (
            "min_replan_interval",
            json!(1.0),
            Some((json!(-1.0), "min_replan_interval")),
        ),
        (
            "replan_improvement",
            json!(1.0),
            Some((json!(-1.0), "replan_improvement")),
        ),
        (
            "goal_moved_tolerance",
            json!(0.5),
            Some((json!(0.0), "goal_moved_tolerance")),
        ),
        ("safety_margin", json!(0.1), Some((json!(-0.1), "safety_margin"))),
        ("check_spacing", json!(0.2), Some((json!(0.0), "check_spacing"))),
        ("intercept_iterations", json!(2), None),
        (
            "planning_tolerance_fraction",
            json!(1.0),
            Some((json!(1.5), "planning_tolerance_fraction")),
        ),
        ("prediction", json!("Static"), None),
        ("sensing_period", json!(0.2), Some((json!(0.0), "sensing_period"))),
        ("sensing_range", json!(12.0), Some((json!(-1.0), "sensing_range"))),
        ("sensing_noise", json!(0.1), Some((json!(-0.1), "sensing_noise"))),
        ("sensing_seed", json!(42), None),
        ("process_noise", json!(0.5), Some((json!(0.0), "process_noise"))),
        ("track_timeout", json!(2.0), Some((json!(0.0), "track_timeout"))),
        ("growth_sigmas", json!(3.0), Some((json!(-1.0), "growth_sigmas"))),
        ("growth_floor", json!(0.1), Some((json!(-1.0), "growth_floor"))),
        ("growth_horizon", json!(2.0), Some((json!(0.0), "growth_horizon"))),
        ("turn_prediction", json!(false), None),
        ("safety_layer", json!(false), None),
        (
            "safety_evasion_horizon",
            json!(1.5),
            Some((json!(-1.0), "safety_evasion_horizon")),
        ),
        (
            "safety_reaction_time",
            json!(0.2),
            Some((json!(-1.0), "safety_reaction_time")),
        ),
        (
            "safety_stop_margin",
            json!(0.1),
            Some((json!(-1.0), "safety_stop_margin")),
        ),
        ("safety_prediction", json!("Observed"), None),
        ("max_linear_accel", json!(1.5), Some((json!(0.0), "max_linear_accel"))),
        ("max_angular_accel", json!(3.0), Some((json!(0.0), "max_angular_accel"))),
        (
            "plan_limits",
            json!({"max_iterations": 10, "max_wall_time": null}),
            None,
        ),
    ];
    check_settings(NavConfig::SETTINGS, &NavConfig::default(), &cases);
}
