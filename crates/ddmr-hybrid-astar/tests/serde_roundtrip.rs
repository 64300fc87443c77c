//! With the `serde` feature: the planner and smoother configurations
//! survive JSON, missing fields take the defaults, and out-of-range values
//! are rejected with the `with_*` setter's message.
#![cfg(feature = "serde")]

use ddmr_hybrid_astar::{HybridAStarConfig, MotionModel, SmootherConfig};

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
