//! With the `serde` feature: `GridSearchConfig` and `SippConfig` survive JSON, missing
//! fields take the defaults, and every setting is serialised and replayed
//! through its `with_*` setter.
#![cfg(feature = "serde")]

use ddmr::grid_planners::{GridSearchConfig, SippConfig};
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

#[test]
fn the_sipp_config_round_trips_and_replays_every_setting() -> Result<(), Box<dyn std::error::Error>> {
    let config = SippConfig::default()
        .with_horizon(20.0)?
        .with_time_step(0.05)?
        .with_cell_size(0.3)?
        .with_max_turn_rate(2.0)?
        .with_max_expansions(1000)?
        .with_goal_hold(None)?
        .with_record_tree(true);
    let json = serde_json::to_string(&config)?;
    assert_eq!(
        json,
        r#"{"horizon":20.0,"time_step":0.05,"cell_size":0.3,"max_turn_rate":2.0,"max_expansions":1000,"goal_hold":null,"record_tree":true}"#
    );
    assert_eq!(serde_json::from_str::<SippConfig>(&json)?, config);
    let cases: Vec<SettingCase> = vec![
        ("horizon", json!(10.0), Some((json!(0.0), "horizon"))),
        ("time_step", json!(0.2), Some((json!(-1.0), "time_step"))),
        ("cell_size", json!(0.4), Some((json!(0.0), "cell_size"))),
        ("max_turn_rate", json!(0.5), Some((json!(0.0), "max_turn_rate"))),
        ("max_expansions", json!(10), Some((json!(0), "max_expansions"))),
        ("goal_hold", json!(5.0), Some((json!(0.0), "goal_hold"))),
        ("record_tree", json!(true), None),
    ];
    check_settings(SippConfig::SETTINGS, &SippConfig::default(), &cases);
    Ok(())
}
