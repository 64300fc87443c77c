//! With the `serde` feature: the planner and smoother configurations
//! survive JSON, missing fields take the defaults, and out-of-range values
//! are rejected with the `with_*` setter's message.
#![cfg(feature = "serde")]

use ddmr_hybrid_astar::{HybridAStarConfig, MotionModel, SmootherConfig};
use ddmr_params::testing::{SettingCase as Case, check_settings};

#[test]
fn configs_round_trip() -> Result<(), Box<dyn std::error::Error>> {
    let smoother = SmootherConfig::default()
        .with_iterations(40)?
        .with_weights(0.1, 1.0, 0.5)?;
    let config = HybridAStarConfig::default()
        .with_turning_radius(1.25)?
        .with_heading_bins(36)?
        .with_primitive_length(Some(0.75))?
        .with_motion_model(MotionModel::Dubins)
        .with_clearance_cost(0.5, 2.0)?
        .with_heuristic_downsample(Some(4))?
        .with_tree_recording(true)
        .with_smoother(Some(smoother));
    let json = serde_json::to_string(&config)?;
    let back: HybridAStarConfig = serde_json::from_str(&json)?;
    assert_eq!(back, config, "{json}");
    let json = serde_json::to_string(&HybridAStarConfig::default())?;
    assert_eq!(
        serde_json::from_str::<HybridAStarConfig>(&json)?,
        HybridAStarConfig::default()
    );
    Ok(())
}

#[test]
fn missing_fields_take_the_defaults() -> Result<(), Box<dyn std::error::Error>> {
    let config: HybridAStarConfig = serde_json::from_str(r#"{"turning_radius":3.0,"smoother":{"step":0.2}}"#)?;
    let expected = HybridAStarConfig::default()
        .with_turning_radius(3.0)?
        .with_smoother(Some(SmootherConfig::default().with_step(0.2)?));
    assert_eq!(config, expected);
    Ok(())
}

#[test]
fn invalid_configs_are_rejected_with_the_setter_message() {
    let cases = [
        (
            r#"{"turning_radius":-2.0}"#,
            HybridAStarConfig::default()
                .with_turning_radius(-2.0)
                .unwrap_err()
                .to_string(),
        ),
        (
            r#"{"heading_bins":0}"#,
            HybridAStarConfig::default()
                .with_heading_bins(0)
                .unwrap_err()
                .to_string(),
        ),
        (
            r#"{"smoother":{"step":0.9}}"#,
            SmootherConfig::default().with_step(0.9).unwrap_err().to_string(),
        ),
    ];
    for (json, expected) in cases {
        let err = serde_json::from_str::<HybridAStarConfig>(json).unwrap_err().to_string();
        assert!(err.contains(&expected), "{json}: {err:?} should contain {expected:?}");
    }
}

#[test]
fn every_setting_has_a_field_a_replayed_setter_and_a_getter() {
    use serde_json::json;
    let full = HybridAStarConfig::default()
        .with_cost_penalty(1.0)
        .and_then(|c| c.with_wait_step(Some(0.5)))
        .and_then(|c| c.with_max_wait(5.0))
        .expect("valid");
    let cases: Vec<Case> = vec![
        ("turning_radius", json!(3.0), Some((json!(-1.0), "turning_radius"))),
        ("heading_bins", json!(36), Some((json!(0), "heading_bins"))),
        ("primitive_length", json!(0.5), Some((json!(-1.0), "primitive_length"))),
        ("curvatures", json!(5), Some((json!(0), "curvatures"))),
        ("position_bin_size", json!(0.5), Some((json!(0.0), "position_bin_size"))),
        ("motion_model", json!("Dubins"), None),
        ("forward_cost", json!(2.0), Some((json!(0.0), "forward_cost"))),
        ("reverse_cost", json!(2.0), Some((json!(0.0), "reverse_cost"))),
        (
            "direction_switch_cost",
            json!(1.0),
            Some((json!(-1.0), "direction_switch_cost")),
        ),
        ("steering_penalty", json!(0.1), Some((json!(-1.0), "steering_penalty"))),
        (
            "steering_change_penalty",
            json!(0.1),
            Some((json!(-1.0), "steering_change_penalty")),
        ),
        ("clearance_cost", json!(0.5), Some((json!(-1.0), "clearance_cost"))),
        (
            "clearance_distance",
            json!(2.0),
            Some((json!(0.0), "clearance_distance")),
        ),
        ("cost_penalty", json!(1.0), Some((json!(-1.0), "cost_penalty"))),
        ("heuristic_weight", json!(2.0), Some((json!(-1.0), "heuristic_weight"))),
        (
            "heuristic_downsample",
            json!(2),
            Some((json!(0), "heuristic_downsample")),
        ),
        ("analytic_expansion_interval", json!(3), None),
        (
            "analytic_expansion_radius",
            json!(1.0),
            Some((json!(-1.0), "analytic_expansion_radius")),
        ),
        (
            "analytic_expansion_max_length",
            json!(5.0),
            Some((json!(0.0), "analytic_expansion_max_length")),
        ),
        ("path_spacing", json!(0.1), Some((json!(0.0), "path_spacing"))),
        ("record_tree", json!(true), None),
        ("wait_step", json!(0.25), Some((json!(-1.0), "wait_step"))),
        ("max_wait", json!(4.0), Some((json!(-1.0), "max_wait"))),
        ("smoother", json!({}), Some((json!({"step": 0.9}), "step"))),
    ];
    check_settings(HybridAStarConfig::SETTINGS, &full, &cases);
    // The getters, one per setting (the clearance cost's two share one).
    let c: HybridAStarConfig = serde_json::from_value(json!({
        "turning_radius": 3.0, "heading_bins": 36, "primitive_length": 0.5, "curvatures": 5,
        "position_bin_size": 0.5, "motion_model": "Dubins", "forward_cost": 2.0, "reverse_cost": 2.5,
        "direction_switch_cost": 1.0, "steering_penalty": 0.1, "steering_change_penalty": 0.2,
        "clearance_cost": 0.5, "clearance_distance": 2.0, "cost_penalty": 1.5, "heuristic_weight": 2.0,
        "heuristic_downsample": 2, "analytic_expansion_interval": 3, "analytic_expansion_radius": 1.0,
        "analytic_expansion_max_length": 5.0, "path_spacing": 0.1, "record_tree": true, "smoother": {},
        "wait_step": 0.25, "max_wait": 4.0
    }))
    .expect("valid");
    assert_eq!(
        (c.turning_radius(), c.heading_bins(), c.primitive_length()),
        (3.0, 36, Some(0.5))
    );
    assert_eq!(
        (c.curvatures(), c.position_bin_size(), c.motion_model()),
        (5, Some(0.5), MotionModel::Dubins)
    );
    assert_eq!(
        (c.forward_cost(), c.reverse_cost(), c.direction_switch_cost()),
        (2.0, 2.5, 1.0)
    );
    assert_eq!(
        (c.steering_penalty(), c.steering_change_penalty(), c.clearance_cost()),
        (0.1, 0.2, (0.5, 2.0))
    );
    assert_eq!(
        (c.cost_penalty(), c.heuristic_weight(), c.heuristic_downsample()),
        (1.5, 2.0, Some(2))
    );
    assert_eq!(
        (
            c.analytic_expansion_interval(),
            c.analytic_expansion_radius(),
            c.analytic_expansion_max_length()
        ),
        (3, Some(1.0), Some(5.0))
    );
    assert_eq!(
        (c.path_spacing(), c.record_tree(), c.smoother()),
        (Some(0.1), true, Some(&SmootherConfig::default()))
    );
    assert_eq!((c.wait_step(), c.max_wait()), (Some(0.25), 4.0));

    let cases: Vec<Case> = vec![
        ("iterations", json!(5), Some((json!(0), "iterations"))),
        ("step", json!(0.2), Some((json!(0.9), "step"))),
        ("w_obstacle", json!(0.5), Some((json!(-1.0), "w_obstacle"))),
        ("w_curvature", json!(0.5), Some((json!(-1.0), "w_curvature"))),
        ("w_smooth", json!(0.5), Some((json!(-1.0), "w_smooth"))),
        ("obstacle_distance", json!(2.0), Some((json!(0.0), "obstacle_distance"))),
    ];
    check_settings(SmootherConfig::SETTINGS, &SmootherConfig::default(), &cases);
    let s: SmootherConfig = serde_json::from_value(json!({"iterations": 5, "step": 0.2, "w_obstacle": 0.3,
        "w_curvature": 0.4, "w_smooth": 0.5, "obstacle_distance": 2.0}))
    .expect("valid");
    assert_eq!(
        (s.iterations(), s.step(), s.weights(), s.obstacle_distance()),
        (5, 0.2, (0.3, 0.4, 0.5), 2.0)
    );
}
