//! Shared proptest strategies for the pid-control integration tests.
#![allow(dead_code)]

use ddmr_kinematics::Pose2;
use ddmr_pid_control::{Circle, Infinity, PathReference};
use proptest::prelude::*;

/// A pose in a 20 m box with any heading.
pub fn pose() -> impl Strategy<Value = Pose2> {
    (-10.0f64..10.0, -10.0f64..10.0, -4.0f64..4.0).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// A pose near the origin (within 3 m), for goals and start poses.
pub fn near_pose() -> impl Strategy<Value = Pose2> {
    (-3.0f64..3.0, -3.0f64..3.0, -4.0f64..4.0).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// Six PID gains in the paper's search box [0, 100].
pub fn gains6() -> impl Strategy<Value = [f64; 6]> {
    proptest::array::uniform6(0.0f64..100.0)
}

/// PID gains of any sign, as an optimiser exploring a wide box might pass.
pub fn wild_gains6() -> impl Strategy<Value = [f64; 6]> {
    proptest::array::uniform6(prop_oneof![Just(0.0), -1e6f64..1e6, -1e3f64..1e3])
}

/// A circle of radius 0.2 to 5 m at 0.01 to 1 rad/s, either direction.
pub fn circle() -> impl Strategy<Value = Circle> {
    (-5.0f64..5.0, -5.0f64..5.0, 0.2f64..5.0, 0.01f64..1.0, any::<bool>())
        .prop_map(|(x, y, r, w, cw)| Circle::new(x, y, r, if cw { -w } else { w }).expect("valid circle"))
}

/// A figure of eight with 0.2 to 5 m amplitudes and a 5 to 200 s period.
pub fn infinity() -> impl Strategy<Value = Infinity> {
    (-5.0f64..5.0, -5.0f64..5.0, 0.2f64..5.0, 0.2f64..5.0, 0.03f64..1.2)
        .prop_map(|(x, y, ax, ay, w)| Infinity::new(x, y, ax, ay, w).expect("valid infinity"))
}

/// A polyline of 2 to 8 poses with segments at least 0.1 m long, at 0.1 to 2 m/s.
pub fn path() -> impl Strategy<Value = PathReference> {
    (
        proptest::collection::vec((0.1f64..3.0, -3.0f64..3.0, -4.0f64..4.0), 1..8),
        0.1f64..2.0,
        -5.0f64..5.0,
    )
        .prop_map(|(steps, speed, t0)| {
            let mut poses = vec![Pose2::new(0.0, 0.0, 0.0)];
            let mut heading = 0.0f64;
            for (len, turn, theta) in steps {
                heading += turn;
                let last = *poses.last().expect("non-empty");
                poses.push(Pose2::new(
                    last.x + len * libm::cos(heading),
                    last.y + len * libm::sin(heading),
                    theta,
                ));
            }
            let directions = vec![ddmr_kinematics::Direction::Forward; poses.len() - 1];
            let path = ddmr_kinematics::Path::timed(poses, directions, t0, speed).expect("valid path");
            PathReference::new(&path, speed).expect("valid path")
        })
}
