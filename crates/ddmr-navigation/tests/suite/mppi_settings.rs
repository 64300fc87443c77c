//! With the `serde` feature: every setting of [`MppiConfig`] is a
//! serialised field whose value is replayed through its validating setter,
//! and an invalid value is rejected with the setter's error naming it.
#![cfg(feature = "serde")]

use ddmr_navigation::MppiConfig;
use ddmr_params::testing::{SettingCase, check_settings};
use serde_json::json;

#[test]
fn every_mppi_setting_has_a_field_and_a_replayed_setter() {
    let weight = |name: &'static str| -> SettingCase { (name, json!(1.5), Some((json!(-1.0), name))) };
    let positive = |name: &'static str, valid: f64| -> SettingCase { (name, json!(valid), Some((json!(0.0), name))) };
    let distance = |name: &'static str, valid: f64| -> SettingCase { (name, json!(valid), Some((json!(-0.1), name))) };
    let cases: Vec<SettingCase> = vec![
        ("batch_size", json!(500), Some((json!(0), "batch_size"))),
        ("time_steps", json!(40), Some((json!(10_001), "time_steps"))),
        positive("model_dt", 0.1),
        positive("control_period", 0.1),
        ("iteration_count", json!(2), Some((json!(101), "iteration_count"))),
        positive("temperature", 0.5),
        distance("gamma", 0.02),
        distance("vx_std", 0.3),
        distance("wz_std", 0.5),
        positive("vx_max", 1.0),
        ("vx_min", json!(-0.2), Some((json!(0.5), "vx_min"))),
        positive("wz_max", 1.0),
        positive("ax_max", 2.0),
        positive("ax_brake", 2.0),
        positive("az_max", 2.0),
        ("seed", json!(7), None),
        ("smoothing", json!(false), None),
        weight("constraint_weight"),
        weight("collision_cost"),
        weight("critical_weight"),
        distance("collision_margin_distance", 0.2),
        weight("cost_weight"),
        weight("moving_obstacle_weight"),
        distance("moving_obstacle_margin", 0.4),
        ("moving_obstacle_growth", json!(false), None),
        weight("path_follow_weight"),
        distance("offset_from_furthest", 0.5),
        weight("path_align_weight"),
        (
            "trajectory_point_step",
            json!(2),
            Some((json!(0), "trajectory_point_step")),
        ),
        weight("path_angle_weight"),
        distance("max_angle_to_furthest", 0.5),
        weight("goal_weight"),
        weight("goal_angle_weight"),
        distance("threshold_to_consider", 1.0),
        weight("prefer_forward_weight"),
        weight("twirling_weight"),
    ];
    check_settings(MppiConfig::SETTINGS, &MppiConfig::default(), &cases);
}

#[test]
fn a_setter_error_keeps_its_name_and_hint() {
    let e = MppiConfig::default().with_gamma(-1.0).unwrap_err().to_string();
    assert_eq!(
        e,
        "gamma must be zero or positive, got -1; gamma must be zero or positive, e.g. 0.015"
    );
    let e = MppiConfig::default().with_vx_min(0.5).unwrap_err().to_string();
    assert_eq!(
        e,
        "vx_min must be at most 0, got 0.5; the reverse limit must be zero or negative (m/s), e.g. -0.35"
    );
    let e = MppiConfig::default().with_time_steps(0).unwrap_err().to_string();
    assert_eq!(
        e,
        "time_steps must be at least 1, got 0; a count must be at least 1 and within its cap"
    );
}
