//! Shared proptest strategies for the kinematics property tests.
#![allow(dead_code)]

use ddmr_kinematics::{DiffDrive, Pose2, Twist, WheelSpeeds};
use proptest::prelude::*;

/// A robot with a plausible wheel radius and track width (1 cm to 1 m).
pub fn diff_drive() -> impl Strategy<Value = DiffDrive> {
    (0.01f64..0.5, 0.05f64..1.0).prop_map(|(r, d)| DiffDrive::new(r, d).expect("valid sizes"))
}

/// Wheel speeds in ±100 rad/s.
pub fn wheel_speeds() -> impl Strategy<Value = WheelSpeeds> {
    (-100.0f64..100.0, -100.0f64..100.0).prop_map(|(r, l)| WheelSpeeds::new(r, l))
}

/// A body twist in ±3 m/s, ±5 rad/s, including exact zeros for omega.
pub fn twist() -> impl Strategy<Value = Twist> {
    (-3.0f64..3.0, prop_oneof![Just(0.0), -5.0f64..5.0]).prop_map(|(v, w)| Twist::new(v, w))
}

/// A pose in a 200 m box with any heading.
pub fn pose() -> impl Strategy<Value = Pose2> {
    (-100.0f64..100.0, -100.0f64..100.0, -10.0f64..10.0).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}
