//! With the `serde` feature: planner configurations survive JSON, missing
//! fields take the defaults, and out-of-range values are rejected with the
//! `with_*` setter's message.
#![cfg(feature = "serde")]

use ddmr_sampling_planners::{BiRrtConfig, RrtConfig, RrtStarConfig};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(&back, value, "{json}");
}

#[test]
fn configs_round_trip() -> Result<(), Box<dyn std::error::Error>> {
    round_trip(
        &RrtConfig::default()
            .with_goal_bias(0.2)?
            .with_max_nodes(77)?
            .with_shortcut(true),
    );
    round_trip(
        &BiRrtConfig::default()
            .with_validation_distance(0.5)?
            .with_connect_heuristic(false),
    );
    round_trip(
        &RrtStarConfig::default()
            .with_rewire_factor(2.5)?
            .with_max_connection_distance(3.0)?
            .with_stop_at_first_solution(true)
            .with_k_nearest(true),
    );
    Ok(())
}

#[test]
fn missing_fields_take_the_defaults() -> Result<(), Box<dyn std::error::Error>> {
    let config: RrtConfig = serde_json::from_str(r#"{"goal_bias":0.3}"#)?;
    assert_eq!(config, RrtConfig::default().with_goal_bias(0.3)?);
    let config: RrtStarConfig = serde_json::from_str("{}")?;
    assert_eq!(config, RrtStarConfig::default());
    Ok(())
}

#[test]
fn invalid_configs_are_rejected_with_the_setter_message() {
    let expected = RrtConfig::default().with_goal_bias(1.5).unwrap_err().to_string();
    let err = serde_json::from_str::<RrtConfig>(r#"{"goal_bias":1.5}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains(&expected), "{err}");
    let expected = BiRrtConfig::default().with_max_nodes(0).unwrap_err().to_string();
    let err = serde_json::from_str::<BiRrtConfig>(r#"{"max_nodes":0}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains(&expected), "{err}");
    let expected = RrtStarConfig::default()
        .with_rewire_factor(-1.0)
        .unwrap_err()
        .to_string();
    let err = serde_json::from_str::<RrtStarConfig>(r#"{"rewire_factor":-1.0}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains(&expected), "{err}");
    let err = serde_json::from_str::<RrtConfig>(r#"{"goalbias":0.1}"#)
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field"), "{err}");
}

/// The four settings every planner shares, as `check_settings` cases.
fn common_cases() -> Vec<ddmr_params::testing::SettingCase> {
    use serde_json::json;
    vec![
        (
            "max_connection_distance",
            json!(2.0),
            Some((json!(0.0), "max_connection_distance")),
        ),
        (
            "validation_distance",
            json!(0.5),
            Some((json!(-1.0), "validation_distance")),
        ),
        ("max_nodes", json!(5), Some((json!(0), "max_nodes"))),
        ("shortcut", json!(true), None),
    ]
}

#[test]
fn every_setting_has_a_field_and_a_replayed_setter() {
    use ddmr_params::testing::check_settings;
    use serde_json::json;
    let mut cases = common_cases();
    cases.push(("goal_bias", json!(0.5), Some((json!(1.5), "goal_bias"))));
    check_settings(RrtConfig::SETTINGS, &RrtConfig::default(), &cases);
    let mut cases = common_cases();
    cases.push(("connect_heuristic", json!(false), None));
    check_settings(BiRrtConfig::SETTINGS, &BiRrtConfig::default(), &cases);
    let mut cases = common_cases();
    cases.extend([
        ("goal_bias", json!(0.5), Some((json!(-0.5), "goal_bias"))),
        ("rewire_factor", json!(2.0), Some((json!(0.0), "rewire_factor"))),
        ("stop_at_first_solution", json!(true), None),
        ("k_nearest", json!(true), None),
    ]);
    check_settings(RrtStarConfig::SETTINGS, &RrtStarConfig::default(), &cases);
}
