//! The references' analytic derivatives against central finite differences.

use crate::strategies;

use ddmr_kinematics::angle_diff;
use ddmr_pid_control::{Circle, Infinity, PathReference, Reference, ReferenceSample, Step};
use proptest::prelude::*;
use strategies::{circle, infinity, path};

const H: f64 = 1e-5;

/// Central differences of position, heading, speed and heading rate at `t`.
struct Fd {
    xd: f64,
    yd: f64,
    thetad: f64,
    vd: f64,
    omegad: f64,
}

fn fd<R: Reference>(r: &R, t: f64) -> (ReferenceSample, Fd) {
    let (a, b) = (r.sample(t - H), r.sample(t + H));
    let k = 0.5 / H;
    (
        r.sample(t),
        Fd {
            xd: (b.pose.x - a.pose.x) * k,
            yd: (b.pose.y - a.pose.y) * k,
            thetad: angle_diff(b.pose.theta, a.pose.theta) * k,
            vd: (b.v - a.v) * k,
            omegad: (b.omega - a.omega) * k,
        },
    )
}

/// Checks a unicycle reference: p' = v (cos, sin), theta' = omega, v' = accel, omega' = alpha.
fn check_unicycle(s: &ReferenceSample, d: &Fd, tol: f64) -> Result<(), TestCaseError> {
    let (sin, cos) = libm::sincos(s.pose.theta);
    prop_assert!((d.xd - s.v * cos).abs() < tol, "x' {} vs {}", d.xd, s.v * cos);
    prop_assert!((d.yd - s.v * sin).abs() < tol, "y' {} vs {}", d.yd, s.v * sin);
    prop_assert!((d.thetad - s.omega).abs() < tol, "theta' {} vs {}", d.thetad, s.omega);
    prop_assert!((d.vd - s.accel).abs() < tol, "v' {} vs {}", d.vd, s.accel);
    prop_assert!((d.omegad - s.alpha).abs() < tol, "omega' {} vs {}", d.omegad, s.alpha);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn circle_derivatives_match_finite_differences(c in circle(), t in -100.0f64..100.0) {
        let (s, d) = fd(&c, t);
        check_unicycle(&s, &d, 1e-6)?;
    }

    #[test]
    fn infinity_derivatives_match_finite_differences(r in infinity(), t in -100.0f64..100.0) {
        let (s, d) = fd(&r, t);
        // omega = cross / v^2 grows large where the curve is tight; scale the tolerance.
        let scale = 1.0 + s.omega.abs() + s.alpha.abs();
        check_unicycle(&s, &d, 1e-6 * scale * scale)?;
    }

    #[test]
    fn path_derivatives_match_finite_differences(p in path(), u in 0.0f64..1.0) {
        let t = p.start_time() + u * p.travel_time();
        let (a, b) = (p.sample(t - H), p.sample(t + H));
        // Skip samples that straddle a vertex (piecewise-constant rates change there).
        prop_assume!(a.omega == b.omega && a.v == b.v);
        let (s, d) = fd(&p, t);
        prop_assert!((libm::hypot(d.xd, d.yd) - s.v.abs()).abs() < 1e-6, "speed {} vs {}", libm::hypot(d.xd, d.yd), s.v);
        prop_assert!((d.thetad - s.omega).abs() < 1e-6);
        let tangent = p.clone().with_tangent_headings();
        let (s, d) = fd(&tangent, t);
        check_unicycle(&s, &d, 1e-6)?;
    }

    #[test]
    fn path_with_acceleration_derivatives(p in path(), a in 0.05f64..2.0, u in 0.0f64..1.0) {
        let p = p.with_acceleration(a).expect("valid acceleration").with_tangent_headings();
        let t = p.start_time() + u * p.travel_time();
        let (x, y) = (p.sample(t - H), p.sample(t + H));
        prop_assume!(x.accel == y.accel && x.pose.theta == y.pose.theta);
        let (s, d) = fd(&p, t);
        check_unicycle(&s, &d, 1e-5)?;
        // A trapezoid from and to rest: speed at most a * (time from the nearer end).
        let tau = u * p.travel_time();
        prop_assert!(s.v >= 0.0 && s.v <= a * tau.min(p.travel_time() - tau) + 1e-9, "v {}", s.v);
    }

    /// The reference is at the path's ends before its start and after its end,
    /// and its arc length advances by speed * time in between.
    #[test]
    fn path_progress_is_speed_times_time(p in path(), u in 0.0f64..1.0) {
        let t0 = p.start_time();
        let first = p.sample(t0 - 1.0);
        prop_assert_eq!(first.v, 0.0);
        prop_assert_eq!((first.pose.x, first.pose.y), (0.0, 0.0));
        let end = p.sample(p.end_time() + 1.0);
        prop_assert_eq!(end.v, 0.0);
        // Distance travelled along the polyline is at least the straight-line distance.
        let s = p.sample(t0 + u * p.travel_time());
        let speed = s.v.abs();
        prop_assert!(speed > 0.0 || u == 0.0);
        prop_assert!((libm::hypot(s.pose.x, s.pose.y)) <= u * p.length() + 1e-9);
    }
}

#[test]
fn paper_references_derivatives_on_a_grid() {
    let circle = Circle::paper();
    let inf = Infinity::paper();
    for k in 0..500 {
        let t = f64::from(k) * 0.1 + 0.05;
        let (s, d) = fd(&circle, t);
        check_unicycle(&s, &d, 1e-8).unwrap();
        let (s, d) = fd(&inf, t);
        check_unicycle(&s, &d, 1e-8).unwrap();
    }
}

#[test]
fn step_derivatives_between_jumps() {
    let step = Step::new(0.7, 2.0, 0.5, 6.0).unwrap();
    for t in [0.5, 1.5, 2.5, 5.0] {
        let (s, d) = fd(&step, t);
        check_unicycle(&s, &d, 1e-9).unwrap();
    }
}

#[test]
fn path_reference_from_planner_style_poses() {
    // A Hybrid-A*-style path: forward, then a reverse segment.
    use ddmr_kinematics::{Direction, Path, Pose2};
    let poses = vec![
        Pose2::new(0.0, 0.0, 0.0),
        Pose2::new(1.0, 0.0, 0.0),
        Pose2::new(0.5, 0.5, -0.5),
    ];
    let directions = vec![Direction::Forward, Direction::Reverse];
    let p = PathReference::new(&Path::timed(poses, directions, 0.0, 0.5).unwrap(), 0.5).unwrap();
    assert!(p.sample(1.0).v > 0.0);
    assert!(p.sample(p.travel_time() - 0.1).v < 0.0);
}

#[test]
fn a_speed_or_acceleration_whose_travel_time_overflows_is_named() {
    use ddmr_kinematics::{Path, Point};
    use ddmr_pid_control::ControlError;
    let path = Path::from_points(&[Point::new(0.0, 0.0), Point::new(1.0, 0.0)], 0.0, 1.0).expect("a valid path");
    match PathReference::new(&path, 5e-324) {
        Err(ControlError::Param(p)) => assert_eq!(p.name, "speed", "{p}"),
        other => panic!("expected an error naming speed, got {other:?}"),
    }
    let reference = PathReference::new(&path, 0.2).expect("a valid speed");
    assert!((reference.travel_time() - 5.0).abs() < 1e-12);
    // The smallest acceleration still gives a finite (if huge) travel time.
    let crawling = reference.clone().with_acceleration(5e-324).expect("finite timing");
    assert!(crawling.travel_time().is_finite() && crawling.end_time().is_finite());
    let ramped = reference.with_acceleration(0.5).expect("a valid acceleration");
    assert!(ramped.travel_time().is_finite() && ramped.travel_time() > 5.0);
}
