//! Shared proptest strategies for the hybrid-astar property tests.
#![allow(dead_code)]

use ddmr_kinematics::Pose2;
use proptest::prelude::*;

/// A pose in a 40 m box with any heading.
pub fn pose() -> impl Strategy<Value = Pose2> {
    (-20.0f64..20.0, -20.0f64..20.0, -4.0f64..4.0).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// A pose within a few turning radii of the origin, where the short words
/// (CCC, CCCC, CCSC) are the shortest; with exact zeros and quarter turns mixed in.
pub fn near_pose() -> impl Strategy<Value = Pose2> {
    let coord = prop_oneof![Just(0.0), -4.0f64..4.0];
    let heading = prop_oneof![
        Just(0.0),
        Just(core::f64::consts::FRAC_PI_2),
        Just(core::f64::consts::PI),
        -4.0f64..4.0
    ];
    (coord.clone(), coord, heading).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// A pair of poses, mostly close together (relative to a unit radius), sometimes far apart.
pub fn pose_pair() -> impl Strategy<Value = (Pose2, Pose2)> {
    prop_oneof![
        3 => (near_pose(), near_pose()),
        1 => (pose(), pose()),
    ]
}

/// A turning radius between 0.2 m and 5 m.
pub fn radius() -> impl Strategy<Value = f64> {
    0.2f64..5.0
}

/// A rigid motion of the plane: translation and rotation.
pub fn rigid_motion() -> impl Strategy<Value = Pose2> {
    (-50.0f64..50.0, -50.0f64..50.0, -4.0f64..4.0).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}

/// An axis-aligned box obstacle: lower-left corner and size, metres.
#[derive(Debug, Clone, Copy)]
pub struct Block {
    /// Lower-left x.
    pub x: f64,
    /// Lower-left y.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

/// Up to `n` boxes inside a `size` x `size` map, each 0.3 to 3 m a side.
pub fn blocks(n: usize, size: f64) -> impl Strategy<Value = Vec<Block>> {
    proptest::collection::vec(
        (0.0..size, 0.0..size, 0.3f64..3.0, 0.3f64..3.0).prop_map(|(x, y, w, h)| Block { x, y, w, h }),
        0..=n,
    )
}

/// A position and heading in the interior of a `size` x `size` map.
pub fn interior_pose(size: f64) -> impl Strategy<Value = Pose2> {
    (1.0..size - 1.0, 1.0..size - 1.0, -3.1f64..3.1).prop_map(|(x, y, t)| Pose2::new(x, y, t))
}
