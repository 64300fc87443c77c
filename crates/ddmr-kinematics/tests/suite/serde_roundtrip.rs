//! With the `serde` feature: values survive JSON unchanged, and JSON for a
//! validated type that breaks its invariants is rejected with the
//! constructor's message.
#![cfg(feature = "serde")]

use ddmr_kinematics::{
    DiffDrive, Direction, Integrator, KinematicsError, Path, Pose2, Twist, WheelSpeeds, WheelVelocities,
};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(&back, value, "{json}");
}

fn rejected<T: DeserializeOwned + std::fmt::Debug>(json: &str, expected: &str) {
    let err = serde_json::from_str::<T>(json).expect_err(json).to_string();
    assert!(err.contains(expected), "{err:?} should contain {expected:?}");
}

#[test]
fn plain_types_round_trip() {
    round_trip(&Pose2::new(1.5, -2.25, 3.0));
    round_trip(&Twist::new(0.5, -0.1));
    round_trip(&WheelSpeeds::new(3.0, -4.0));
    round_trip(&WheelVelocities { right: 0.1, left: 0.2 });
    round_trip(&Direction::Reverse);
    round_trip(&Integrator::Rk4);
}

#[test]
fn diff_drive_round_trips_and_defaults_optional_fields() {
    let robot = DiffDrive::new(0.05, 0.3)
        .unwrap()
        .with_max_wheel_speed(12.5)
        .unwrap()
        .with_integrator(Integrator::Euler);
    round_trip(&robot);
    round_trip(&DiffDrive::default());
    let minimal: DiffDrive = serde_json::from_str(r#"{"wheel_radius":0.033,"track_width":0.105}"#).unwrap();
    assert_eq!(minimal, DiffDrive::default());
}

#[test]
fn every_diff_drive_setting_has_a_field_and_a_replayed_setter() {
    use ddmr_params::testing::{SettingCase, check_settings};
    use serde_json::json;
    let cases: Vec<SettingCase> = vec![
        ("wheel_radius", json!(0.05), Some((json!(0.0), "wheel_radius"))),
        ("track_width", json!(0.3), Some((json!(-1.0), "track_width"))),
        ("max_wheel_speed", json!(12.5), Some((json!(0.0), "max_wheel_speed"))),
        ("integrator", json!("Rk4"), None),
    ];
    check_settings(DiffDrive::SETTINGS, &DiffDrive::default(), &cases);
    assert_eq!(
        serde_json::to_string(&DiffDrive::default()).unwrap(),
        r#"{"wheel_radius":0.033,"track_width":0.105,"max_wheel_speed":null,"integrator":"Exact"}"#
    );
}

#[test]
fn invalid_diff_drive_is_rejected_with_the_constructor_message() {
    let expected = DiffDrive::new(-0.1, 0.3).unwrap_err().to_string();
    rejected::<DiffDrive>(r#"{"wheel_radius":-0.1,"track_width":0.3}"#, &expected);
    let expected = DiffDrive::default().with_max_wheel_speed(0.0).unwrap_err().to_string();
    rejected::<DiffDrive>(
        r#"{"wheel_radius":0.033,"track_width":0.105,"max_wheel_speed":0.0}"#,
        &expected,
    );
    rejected::<DiffDrive>(
        r#"{"wheel_radius":0.033,"track_width":0.105,"wheels":2}"#,
        "unknown field",
    );
}

#[test]
fn path_round_trips_with_its_arc_lengths() {
    let poses = vec![
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(1.0, 0.0, 0.0),
        Pose2::new(0.5, 0.5, 1.0),
    ];
    let path = Path::new(poses, vec![Direction::Forward, Direction::Reverse], vec![0.0, 1.0, 2.5]).unwrap();
    let json = serde_json::to_string(&path).unwrap();
    assert!(!json.contains("cumulative"), "{json}");
    let back: Path = serde_json::from_str(&json).unwrap();
    assert_eq!(back, path);
    assert_eq!(back.arc_lengths(), path.arc_lengths());
}

#[test]
fn invalid_paths_are_rejected_with_the_constructor_message() {
    let pose = r#"{"x":0.0,"y":0.0,"theta":0.0}"#;
    let decreasing = format!(r#"{{"poses":[{pose},{pose}],"directions":["Forward"],"times":[1.0,0.5]}}"#);
    let expected = KinematicsError::TimesDecrease {
        index: 1,
        previous: 1.0,
        value: 0.5,
    }
    .to_string();
    rejected::<Path>(&decreasing, &expected);
    rejected::<Path>(
        r#"{"poses":[],"directions":[],"times":[]}"#,
        &KinematicsError::EmptyPath.to_string(),
    );
    let mismatch = format!(r#"{{"poses":[{pose},{pose}],"directions":[],"times":[0.0,1.0]}}"#);
    rejected::<Path>(&mismatch, "needs 1 directions, got 0");
}
