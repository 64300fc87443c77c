//! The followers against closed forms and driven runs.
use core::f64::consts::PI;

use super::*;
use crate::error::NavError;
use approx::assert_abs_diff_eq;
use ddmr_kinematics::DiffDrive;
use ddmr_kinematics::Plant;
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::Direction;
use ddmr_occupancy_grid::{Path, Point};
use ddmr_pid_control::TrackingGains;

fn straight(len: f64) -> TrackedPath {
    TrackedPath::new(
        Path::from_points(&[Point::new(0.0, 0.0), Point::new(len, 0.0)], 0.0, 1.0).unwrap(),
        1.0,
    )
    .unwrap()
}

#[test]
fn pure_pursuit_curvature_is_the_arc_through_the_target() {
    // Robot 0.3 m left of a straight path along x, facing +x: the target
    // is at (0.4, -0.3) in the robot frame (d = 0.5), curvature 2 y / d².
    let path = straight(10.0);
    let mut pp = PurePursuit::new(0.4, DiffDrive::default()).unwrap();
    let tw = pp.command(&path, &Pose2::new(0.0, 0.3, 0.0), 0.0, 0.01);
    assert_abs_diff_eq!(tw.v, 1.0, epsilon = 1e-12);
    assert_abs_diff_eq!(tw.omega, 2.0 * -0.3 / 0.25, epsilon = 1e-12);
}

#[test]
fn pure_pursuit_turns_on_the_spot_when_the_target_is_behind() {
    let path = straight(10.0);
    let mut pp = PurePursuit::new(0.5, DiffDrive::default()).unwrap();
    let tw = pp.command(&path, &Pose2::new(0.0, 0.0, PI - 0.1), 0.0, 0.01);
    assert_eq!(tw.v, 0.0);
    assert!(tw.omega < 0.0, "{tw:?}"); // the target is to the right
}

#[test]
fn pure_pursuit_reverses_on_reverse_segments() {
    let poses = vec![Pose2::new(2.0, 0.0, 0.0), Pose2::new(0.0, 0.0, 0.0)];
    let path = TrackedPath::new(Path::timed(poses, vec![Direction::Reverse], 0.0, 1.0).unwrap(), 1.0).unwrap();
    let mut pp = PurePursuit::new(0.5, DiffDrive::default()).unwrap();
    let tw = pp.command(&path, &Pose2::new(2.0, 0.0, 0.0), 0.0, 0.01);
    assert!(tw.v < 0.0 && tw.omega.abs() < 1e-12, "{tw:?}");
}

/// A plan with two cusps along a line, the robot facing -x throughout
/// (back 1 m in reverse, 2 m forward, 1 m in reverse): the PID follower
/// drives each leg with the end the plan leads with, so it never turns
/// round (a follower that chases with its front turns half a turn at
/// the start and at each cusp), reaches both cusps and stops at the end.
#[test]
fn reference_follower_reverses_on_reverse_segments() {
    let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let poses = [
        (0.0, Direction::Reverse),
        (1.0, Direction::Forward),
        (-1.0, Direction::Reverse),
        (0.0, Direction::Forward),
    ]
    .map(|(x, d)| (Pose2::new(x, 0.0, PI), d));
    let path = Path::timed(
        poses.iter().map(|p| p.0).collect(),
        poses[..3].iter().map(|p| p.1).collect(),
        0.0,
        0.5,
    )
    .unwrap();
    let path = TrackedPath::new(path, 0.5).unwrap();
    assert!(!path.is_timed());
    let mut f = ReferenceFollower::paper(drive).unwrap();
    f.reset();
    let mut pose = Pose2::new(0.0, 0.0, PI);
    f.new_path(&path, &pose, 0.0);
    let dt = 0.01;
    let (mut turn, mut lo, mut hi) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..1500 {
        let tw = f.command(&path, &pose, f64::from(k) * dt, dt);
        pose = drive.step(&pose, &tw, dt);
        turn = turn.max(ddmr_kinematics::angle_diff(pose.theta, PI).abs());
        (lo, hi) = (lo.min(pose.x), hi.max(pose.x));
    }
    assert!(turn < 0.2, "turned {turn} rad off -x");
    assert!(hi > 0.85 && lo < -0.85, "reached x in [{lo}, {hi}]");
    assert!(libm::hypot(pose.x, pose.y) < 0.1, "ended at {pose:?}");
    let tw = f.command(&path, &pose, 15.0, dt);
    assert_eq!((tw.v, tw.omega), (0.0, 0.0));
}

#[test]
fn followers_converge_on_a_straight_path() {
    let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let path = straight(20.0);
    let mut followers: Vec<Box<dyn Follower>> = vec![
        Box::new(ReferenceFollower::paper(drive).unwrap()),
        Box::new(PurePursuit::new(0.5, drive).unwrap()),
    ];
    for f in &mut followers {
        f.reset();
        let mut pose = Pose2::new(0.0, 0.2, 0.3);
        f.new_path(&path, &pose, 0.0);
        let dt = 0.01;
        for k in 0..2500 {
            let tw = f.command(&path, &pose, f64::from(k) * dt, dt);
            pose = drive.step(&pose, &tw, dt);
        }
        // At rest near the end of the path.
        assert!(pose.y.abs() < 0.01, "{}: {pose:?}", f.name());
        assert!((pose.x - 20.0).abs() < 0.1, "{}: {pose:?}", f.name());
        let tw = f.command(&path, &pose, 25.0, dt);
        assert_eq!((tw.v, tw.omega), (0.0, 0.0), "{}", f.name());
    }
}

/// The distance loop of the default gains: a robot aligned with a
/// straight reference that starts at 1 m/s trails it by `d_o + t e^(-3t)`
/// (the critically damped PI), at most `d_o + 1/(3e)`, then by `d_o`.
#[test]
fn default_gains_lag_and_corner_deviation() {
    let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let path = straight(30.0);
    let mut f = ReferenceFollower::paper(drive).unwrap();
    // Start at the stand-off behind the reference, where e_d = 0.
    let mut pose = Pose2::new(-ddmr_pid_control::DEFAULT_STANDOFF, 0.0, 0.0);
    let dt = 0.001;
    let mut worst: f64 = 0.0;
    for k in 0..10_000 {
        let t = f64::from(k) * dt;
        pose = drive.step(&pose, &f.command(&path, &pose, t, dt), dt);
        let lag = path.sample(t + dt).pose.x - pose.x - ddmr_pid_control::DEFAULT_STANDOFF;
        let ideal = (t + dt) * libm::exp(-3.0 * (t + dt));
        assert!((lag - ideal).abs() < 0.005, "t = {t}: lag {lag}, PI model {ideal}");
        worst = worst.max(lag);
    }
    assert_abs_diff_eq!(worst, 1.0 / (3.0 * core::f64::consts::E), epsilon = 0.003);
    // A right-angle corner at 1 m/s: the robot cuts it by less than 0.13 m.
    let pts = [Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(10.0, 10.0)];
    let path = TrackedPath::new(Path::from_points(&pts, 0.0, 1.0).unwrap(), 1.0).unwrap();
    f.reset();
    let mut pose = Pose2::new(0.0, 0.0, 0.0);
    let mut deviation: f64 = 0.0;
    for k in 0..2500 {
        let t = f64::from(k) * 0.01;
        pose = drive.step(&pose, &f.command(&path, &pose, t, 0.01), 0.01);
        let here = Point::new(pose.x, pose.y);
        let s = path.project(here, 0.0, path.length());
        deviation = deviation.max((path.point_at(s) - here).norm());
    }
    assert!(deviation < 0.13 && deviation > 0.01, "{deviation}");
}

#[test]
fn validation() {
    let d = DiffDrive::default();
    assert!(matches!(
        PurePursuit::new(0.0, d),
        Err(NavError::Param(ParamError { name: "lookahead", .. }))
    ));
    assert!(matches!(
        PurePursuit::new(0.5, d).unwrap().with_speed(f64::NAN),
        Err(NavError::Param(ParamError {
            name: "speed",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        PurePursuit::new(0.5, d).unwrap().with_turn_rate(-1.0),
        Err(NavError::Param(ParamError { name: "turn_rate", .. }))
    ));
    assert!(matches!(
        ReferenceFollower::paper(d).unwrap().with_lead_time(-1.0),
        Err(NavError::Param(ParamError { name: "lead_time", .. }))
    ));
    assert!(matches!(
        ReferenceFollower::paper_with_gains(d, TrackingGains::from([f64::NAN; 6])),
        Err(NavError::Control(_))
    ));
}
