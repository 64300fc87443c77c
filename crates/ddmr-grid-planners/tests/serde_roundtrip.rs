//! With the `serde` feature: `GridSearchConfig` survives JSON, missing
//! fields take the defaults, and every setting is serialised and replayed
//! through its `with_*` setter.
#![cfg(feature = "serde")]

use ddmr::grid_planners::GridSearchConfig;
use ddmr_params::testing::{SettingCase, check_settings};
use serde_json::json;

#[test]
fn the_config_round_trips_and_reads_partial_records() -> Result<(), Box<dyn std::error::Error>> {
    let config = GridSearchConfig::default()
        .with_validation_distance(0.05)?
        .with_cost_penalty(2.0)?
        .with_record_tree(true);
    let json = serde_json::to_string(&config)?;
    assert_eq!(
        json,
        r#"{"validation_distance":0.05,"cost_penalty":2.0,"record_tree":true}"#
    );
    assert_eq!(serde_json::from_str::<GridSearchConfig>(&json)?, config);
    let partial: GridSearchConfig = serde_json::from_str(r#"{"cost_penalty":1.5}"#)?;
    assert_eq!(partial, GridSearchConfig::default().with_cost_penalty(1.5)?);
    assert!(serde_json::from_str::<GridSearchConfig>(r#"{"costpenalty":1.5}"#).is_err());
    Ok(())
}

#[test]
fn every_setting_has_a_field_and_a_replayed_setter() {
    let cases: Vec<SettingCase> = vec![
        (
            "validation_distance",
            json!(0.5),
            Some((json!(0.0), "validation_distance")),
        ),
        ("cost_penalty", json!(1.0), Some((json!(-1.0), "cost_penalty"))),
        ("record_tree", json!(true), None),
    ];
    check_settings(GridSearchConfig::SETTINGS, &GridSearchConfig::default(), &cases);
}
