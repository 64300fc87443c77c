//! With the `serde` feature: gains, options, samples, metrics and
//! `SimConfig` survive JSON, and a `SimConfig` a setter would reject is
//! rejected with the setter's message.
#![cfg(feature = "serde")]

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::{AntiWindup, DerivativeOn, KanayamaGains, PidGains, SimConfig, StepMetrics, TrackingGains};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(&back, value, "{json}");
}

#[test]
fn gains_and_options_round_trip() {
    round_trip(&PidGains::new(1.5, 0.25, -3.0));
    round_trip(&TrackingGains::paper_hbpo_circle());
    round_trip(&KanayamaGains::default());
    round_trip(&AntiWindup::BackCalculation { tracking_gain: 0.5 });
    round_trip(&AntiWindup::Clamping);
    round_trip(&DerivativeOn::Measurement);
    round_trip(&StepMetrics {
        rise_time: Some(0.4),
        overshoot_percent: 3.5,
        settling_time: None,
        steady_state_error: 1e-3,
        peak: 1.035,
        peak_time: 0.9,
    });
}

#[test]
fn sim_config_round_trips_and_defaults_missing_fields() -> Result<(), Box<dyn std::error::Error>> {
    let config = SimConfig::default()
        .with_dt(0.005)?
        .with_duration(12.0)?
        .with_start_time(-1.0)?
        .with_initial_pose(Pose2::new(1.0, 2.0, 0.5))?
        .with_standoff(0.1)?
        .with_wheel_model(DiffDrive::new(0.05, 0.3)?.with_max_wheel_speed(20.0)?)
        .with_divergence_distance(50.0)?;
    round_trip(&config);
    round_trip(&SimConfig::default());
    let partial: SimConfig = serde_json::from_str(r#"{"dt":0.02}"#)?;
    assert_eq!(partial, SimConfig::default().with_dt(0.02)?);
    Ok(())
}

#[test]
fn invalid_sim_configs_are_rejected_with_the_setter_message() {
    let cases = [
        (
            r#"{"dt":0.0}"#,
            SimConfig::default().with_dt(0.0).unwrap_err().to_string(),
        ),
        (
            r#"{"duration":-5.0}"#,
            SimConfig::default().with_duration(-5.0).unwrap_err().to_string(),
        ),
        (
            r#"{"wheel_model":{"wheel_radius":-0.1,"track_width":0.1}}"#,
            DiffDrive::new(-0.1, 0.1).unwrap_err().to_string(),
        ),
    ];
    for (json, expected) in cases {
        let err = serde_json::from_str::<SimConfig>(json).unwrap_err().to_string();
        assert!(err.contains(&expected), "{json}: {err:?} should contain {expected:?}");
    }
}

#[test]
fn every_ode_setting_has_a_field_and_a_replayed_setter() {
    use ddmr_params::testing::{SettingCase, check_settings};
    use ddmr_pid_control::ode::OdeOptions;
    use serde_json::json;
    let cases: Vec<SettingCase> = vec![
        ("rel_tol", json!(1e-6), Some((json!(1.0), "rel_tol"))),
        ("abs_tol", json!(1e-9), Some((json!(0.0), "abs_tol"))),
        ("max_step", json!(0.01), Some((json!(0.0), "max_step"))),
        ("initial_step", json!(1e-3), Some((json!(-1.0), "initial_step"))),
        ("max_steps", json!(1000), Some((json!(0), "max_steps"))),
    ];
    check_settings(OdeOptions::SETTINGS, &OdeOptions::default(), &cases);
    assert_eq!(OdeOptions::default(), OdeOptions::ode45());
    let tight: OdeOptions = serde_json::from_str(&serde_json::to_string(&OdeOptions::tight()).unwrap()).unwrap();
    assert_eq!(tight, OdeOptions::tight());
    assert_eq!(
        serde_json::to_string(&OdeOptions::ode45()).unwrap(),
        r#"{"rel_tol":0.001,"abs_tol":1e-6,"max_step":null,"initial_step":null,"max_steps":10000000}"#
    );
}

#[test]
fn every_continuous_setting_has_a_field_and_a_replayed_setter() {
    use ddmr_params::testing::{SettingCase, check_settings};
    use ddmr_pid_control::ContinuousConfig;
    use serde_json::json;
    let cases: Vec<SettingCase> = vec![
        (
            "ode",
            json!({"rel_tol": 1e-10, "abs_tol": 1e-10}),
            Some((json!({"rel_tol": 2.0}), "rel_tol")),
        ),
        (
            "derivative",
            json!("Ideal"),
            Some((json!({"Filtered": {"n": 0.0, "start_at_error": false}}), "n")),
        ),
        ("heading", json!("Unwrapped"), None),
    ];
    check_settings(ContinuousConfig::SETTINGS, &ContinuousConfig::default(), &cases);
}

#[test]
fn every_sim_setting_has_a_field_and_a_replayed_setter() -> Result<(), Box<dyn std::error::Error>> {
    use ddmr_params::testing::{SettingCase, check_settings};
    use serde_json::json;
    let cases: Vec<SettingCase> = vec![
        ("dt", json!(0.02), Some((json!(0.0), "dt"))),
        ("duration", json!(3.0), Some((json!(-1.0), "duration"))),
        ("start_time", json!(1.0), None),
        ("initial", json!({"x": 1.0, "y": 0.0, "theta": 0.0}), None),
        ("standoff", json!(0.1), Some((json!(-0.1), "standoff"))),
        ("wheel_model", json!({"wheel_radius": 0.05, "track_width": 0.3}), None),
        (
            "divergence_distance",
            json!(5.0),
            Some((json!(0.0), "divergence_distance")),
        ),
    ];
    check_settings(SimConfig::SETTINGS, &SimConfig::default(), &cases);
    let c: SimConfig = serde_json::from_value(json!({"duration": 3.0, "start_time": 1.0}))?;
    assert_eq!((c.duration(), c.start_time()), (Some(3.0), Some(1.0)));
    assert_eq!(
        (c.dt(), c.initial_pose(), c.standoff(), c.wheel_model()),
        (0.01, Pose2::default(), None, None)
    );
    Ok(())
}
