use super::*;
use crate::ControlError;
use approx::assert_abs_diff_eq;
use core::f64::consts::{FRAC_PI_2, PI};
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_kinematics::{Direction, Path};

#[test]
fn paper_circle_matches_eq_25() {
    let c = Circle::paper();
    for t in [0.0, 1.0, 10.0, 31.4, 62.0] {
        let r = c.sample(t);
        assert_abs_diff_eq!(r.pose.x, 1.0 + libm::cos(t / 10.0), epsilon = 1e-14);
        assert_abs_diff_eq!(r.pose.y, libm::sin(t / 10.0), epsilon = 1e-14);
        assert_abs_diff_eq!(r.v, 0.1, epsilon = 1e-15);
        assert_abs_diff_eq!(r.omega, 0.1, epsilon = 1e-15);
    }
    assert_abs_diff_eq!(c.sample(0.0).pose.theta, FRAC_PI_2, epsilon = 1e-15);
    assert_abs_diff_eq!(c.duration().unwrap(), 20.0 * PI, epsilon = 1e-12);
}

#[test]
fn paper_infinity_matches_eq_26() {
    let r = Infinity::paper();
    for t in [0.0, 3.0, 12.5, 25.0, 49.0] {
        let s = r.sample(t);
        assert_abs_diff_eq!(s.pose.x, 1.75 + 1.75 * libm::sin(PI * t / 25.0), epsilon = 1e-14);
        assert_abs_diff_eq!(s.pose.y, libm::sin(2.0 * PI * t / 25.0), epsilon = 1e-14);
    }
    assert_abs_diff_eq!(r.duration().unwrap(), 50.0, epsilon = 1e-12);
    // At t = 0: velocity (1.75 pi/25, 2 pi/25).
    let s = r.sample(0.0);
    assert_abs_diff_eq!(s.v, (1.75f64.powi(2) + 4.0).sqrt() * PI / 25.0, epsilon = 1e-14);
    assert_abs_diff_eq!(s.pose.theta, libm::atan2(2.0f64, 1.75), epsilon = 1e-14);
}

#[test]
fn clockwise_circle_heading() {
    let c = Circle::new(0.0, 0.0, 2.0, -0.5).unwrap();
    let r = c.sample(0.0);
    assert_abs_diff_eq!(r.pose.theta, -FRAC_PI_2, epsilon = 1e-15);
    assert_abs_diff_eq!(r.v, 1.0, epsilon = 1e-15);
    assert_abs_diff_eq!(r.omega, -0.5, epsilon = 1e-15);
}

#[test]
fn step_jumps_at_step_time() {
    let s = Step::new(0.5, 2.0, -0.3, 5.0).unwrap().with_start(1.0, 2.0).unwrap();
    assert_eq!(s.sample(1.999).pose.y, 2.0);
    assert_abs_diff_eq!(s.sample(2.0).pose.y, 1.7, epsilon = 1e-15);
    assert_abs_diff_eq!(s.sample(4.0).pose.x, 3.0, epsilon = 1e-15);
    assert_eq!(s.sample(3.0).v, 0.5);
    let (t, y) = s.response([(1.0, Pose2::new(0.0, 2.5, 0.0)), (2.5, Pose2::new(0.0, 1.9, 0.0))]);
    assert_eq!(t, vec![0.5]);
    assert_abs_diff_eq!(y[0], -0.1, epsilon = 1e-15);
}

#[test]
fn path_reference_walks_an_l() {
    let poses = [
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(1.0, 0.0, FRAC_PI_2),
        Pose2::new(1.0, 2.0, FRAC_PI_2),
    ];
    let p = PathReference::new(&fwd(&poses, 10.0), 0.5).unwrap();
    assert_abs_diff_eq!(p.length(), 3.0, epsilon = 1e-15);
    assert_abs_diff_eq!(p.travel_time(), 6.0, epsilon = 1e-15);
    assert_abs_diff_eq!(p.end_time(), 16.0, epsilon = 1e-15);
    let before = p.sample(0.0);
    assert_eq!((before.pose.x, before.pose.y, before.v), (0.0, 0.0, 0.0));
    let mid = p.sample(11.0); // 0.5 m along the first segment
    assert_abs_diff_eq!(mid.pose.x, 0.5, epsilon = 1e-15);
    assert_abs_diff_eq!(mid.pose.theta, FRAC_PI_2 / 2.0, epsilon = 1e-15);
    assert_abs_diff_eq!(mid.v, 0.5, epsilon = 1e-15);
    assert_abs_diff_eq!(mid.omega, FRAC_PI_2 * 0.5, epsilon = 1e-15);
    let second = p.sample(14.0); // 2 m along: (1, 1)
    assert_abs_diff_eq!(second.pose.x, 1.0, epsilon = 1e-15);
    assert_abs_diff_eq!(second.pose.y, 1.0, epsilon = 1e-15);
    assert_abs_diff_eq!(second.omega, 0.0, epsilon = 1e-15);
    let end = p.sample(100.0);
    assert_eq!((end.pose.x, end.pose.y, end.v), (1.0, 2.0, 0.0));
    let tangent = p.clone().with_tangent_headings();
    assert_abs_diff_eq!(tangent.sample(11.0).pose.theta, 0.0, epsilon = 1e-15);
    assert_abs_diff_eq!(tangent.sample(11.0).omega, 0.0, epsilon = 1e-15);
}

#[test]
fn path_reference_reverse_segment_has_negative_speed() {
    // Backing up along -x while facing +x.
    let poses = vec![Pose2::new(2.0, 0.0, 0.0), Pose2::new(0.0, 0.0, 0.0)];
    let reverse = Path::timed(poses.clone(), vec![Direction::Reverse], 0.0, 1.0).unwrap();
    let p = PathReference::new(&reverse, 1.0).unwrap();
    let s = p.sample(0.5);
    assert_abs_diff_eq!(s.pose.x, 1.5, epsilon = 1e-15);
    assert_eq!(s.v, -1.0);
    assert_eq!(s.pose.theta, 0.0);
    // With tangent headings it drives forwards facing -x.
    let s = p.with_tangent_headings().sample(0.5);
    assert_eq!(s.v, 1.0);
    assert_abs_diff_eq!(s.pose.theta, PI, epsilon = 1e-15);
    // The plan's direction decides, not the headings: the same poses marked
    // forward are driven forwards (the heading then disagrees with travel).
    let p = PathReference::new(&fwd(&poses, 0.0), 1.0).unwrap();
    assert_eq!(p.sample(0.5).v, 1.0);
}

#[test]
fn path_reference_keeps_directions_and_merges_repeated_positions() {
    let a = Pose2::new(0.0, 0.0, 0.0);
    let b = Pose2::new(1.0, 0.0, 0.0);
    let b_turned = Pose2::new(1.0, 0.0, FRAC_PI_2);
    let c = Pose2::new(0.0, 0.0, FRAC_PI_2);
    let d = [Direction::Forward, Direction::Forward, Direction::Reverse];
    let path = Path::timed(vec![a, b, b_turned, c], d.to_vec(), 3.0, 1.0).unwrap();
    let r = PathReference::new(&path, 1.0).unwrap();
    assert_eq!(r.path().len(), 3);
    assert_eq!(r.path().directions(), &[Direction::Forward, Direction::Reverse]);
    assert_eq!(r.path().times(), &[3.0, 4.0, 5.0]);
    assert_eq!(r.start_time(), 3.0);
    assert_eq!(r.sample(3.5).v, 1.0);
    assert_eq!(r.sample(4.5).v, -1.0);
}

#[test]
fn trapezoid_profile() {
    // 4 m at 1 m/s with 0.5 m/s²: 2 s ramps covering 1 m each, 2 s cruise; 6 s total.
    let poses = [Pose2::new(0.0, 0.0, 0.0), Pose2::new(4.0, 0.0, 0.0)];
    let p = PathReference::new(&fwd(&poses, 0.0), 1.0)
        .unwrap()
        .with_acceleration(0.5)
        .unwrap();
    assert_abs_diff_eq!(p.travel_time(), 6.0, epsilon = 1e-12);
    let s = p.sample(1.0);
    assert_abs_diff_eq!(s.pose.x, 0.25, epsilon = 1e-12);
    assert_abs_diff_eq!(s.v, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(s.accel, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(p.sample(3.0).pose.x, 2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(p.sample(5.0).pose.x, 3.75, epsilon = 1e-12);
    assert_abs_diff_eq!(p.sample(5.0).accel, -0.5, epsilon = 1e-12);
    // Too short to reach 1 m/s: triangle with peak sqrt(a L) = sqrt(0.5).
    let short = [Pose2::new(0.0, 0.0, 0.0), Pose2::new(1.0, 0.0, 0.0)];
    let q = PathReference::new(&fwd(&short, 0.0), 1.0)
        .unwrap()
        .with_acceleration(0.5)
        .unwrap();
    assert_abs_diff_eq!(q.travel_time(), 2.0 * 0.5f64.sqrt() / 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(q.sample(q.travel_time() / 2.0).v, 0.5f64.sqrt(), epsilon = 1e-12);
}

#[test]
fn path_reference_validation() {
    let a = Pose2::new(0.0, 0.0, 0.0);
    let b = Pose2::new(1.0, 0.0, 0.0);
    assert!(matches!(
        PathReference::new(&fwd(&[a], 0.0), 1.0),
        Err(ControlError::TooShort { got: 1, .. })
    ));
    assert!(matches!(
        PathReference::new(&fwd(&[a, a, a], 0.0), 1.0),
        Err(ControlError::ZeroLengthPath { .. })
    ));
    assert!(matches!(
        PathReference::new(&fwd(&[a, b], 0.0), 0.0),
        Err(ControlError::Param(ParamError {
            name: "speed",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        PathReference::new(&fwd(&[a, b], 0.0), -1.0),
        Err(ControlError::Param(ParamError {
            name: "speed",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        PathReference::new(&fwd(&[a, b], 0.0), f64::NAN),
        Err(ControlError::Param(ParamError {
            name: "speed",
            expected: Expected::Finite,
            ..
        }))
    ));
    let p = PathReference::new(&fwd(&[a, b], 0.0), 1.0).unwrap();
    assert!(matches!(
        p.with_acceleration(0.0),
        Err(ControlError::Param(ParamError {
            name: "acceleration",
            expected: Expected::Positive,
            ..
        }))
    ));
    // Duplicates are merged, not rejected.
    let q = PathReference::new(&fwd(&[a, a, b, b], 0.0), 1.0).unwrap();
    assert_abs_diff_eq!(q.length(), 1.0, epsilon = 1e-15);
}

#[test]
fn reference_validation() {
    assert!(matches!(
        Circle::new(0.0, 0.0, 0.0, 1.0),
        Err(ControlError::Param(ParamError {
            name: "radius",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        Circle::new(0.0, 0.0, 1.0, 0.0),
        Err(ControlError::Param(ParamError {
            name: "rate",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        Circle::new(f64::NAN, 0.0, 1.0, 1.0),
        Err(ControlError::Param(ParamError {
            name: "center_x",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        Infinity::new(0.0, 0.0, -1.0, 1.0, 1.0),
        Err(ControlError::Param(ParamError {
            name: "amplitude_x",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        Infinity::new(0.0, 0.0, 1.0, 1.0, f64::NAN),
        Err(ControlError::Param(ParamError {
            name: "rate",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        Step::new(-1.0, 0.0, 1.0, 1.0),
        Err(ControlError::Param(ParamError {
            name: "speed",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        Step::new(1.0, 0.0, 0.0, 1.0),
        Err(ControlError::ZeroStep { .. })
    ));
    assert!(matches!(
        Step::new(1.0, -1.0, 1.0, 1.0),
        Err(ControlError::Param(ParamError {
            name: "step_time",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        Step::new(1.0, 0.0, 1.0, 0.0),
        Err(ControlError::Param(ParamError {
            name: "duration",
            expected: Expected::Positive,
            ..
        }))
    ));
}

/// A forward path through `poses`, timed at 1 m/s from `t0`.
fn fwd(poses: &[Pose2], t0: f64) -> Path {
    Path::timed(poses.to_vec(), vec![Direction::Forward; poses.len() - 1], t0, 1.0).unwrap()
}
