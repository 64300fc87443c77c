//! Property tests for the kinematics of paper section III.

use crate::strategies;

use core::f64::consts::PI;

use ddmr_kinematics::{
    DiffDrive, Integrator, Plant, Pose2, integrate_exact, integrate_rk4, nonholonomic_residual, normalize_angle,
};
use proptest::prelude::*;
use strategies::{diff_drive, pose, twist, wheel_speeds};

proptest! {
    #[test]
    fn wheels_twist_wheels_round_trip(robot in diff_drive(), w in wheel_speeds()) {
        let back = robot.to_wheels(robot.to_twist(w));
        let scale = w.max_abs().max(1e-300);
        prop_assert!((back.right - w.right).abs() <= 1e-12 * scale, "{back:?} vs {w:?}");
        prop_assert!((back.left - w.left).abs() <= 1e-12 * scale, "{back:?} vs {w:?}");
    }

    #[test]
    fn exact_matches_fine_rk4(p in pose(), tw in twist(), dt in 0.001f64..2.0) {
        let exact = integrate_exact(&p, tw, dt);
        let n = 2000;
        let mut q = p;
        for _ in 0..n {
            q = integrate_rk4(&q, tw, dt / f64::from(n));
        }
        prop_assert!((exact.x - q.x).abs() < 1e-9, "x {} vs {}", exact.x, q.x);
        prop_assert!((exact.y - q.y).abs() < 1e-9, "y {} vs {}", exact.y, q.y);
        prop_assert!(ddmr_kinematics::angle_diff(exact.theta, q.theta).abs() < 1e-9);
    }

    /// Along an exactly integrated trajectory, the chord of every step points
    /// along the mid-step heading, so eq. 2 holds for the average velocity
    /// taken at that heading; an integrator that moved along the start or end
    /// heading would fail this whenever omega != 0.
    #[test]
    fn trajectory_satisfies_nonholonomic_constraint(
        robot in diff_drive(),
        start in pose(),
        inputs in proptest::collection::vec(twist(), 1..50),
        dt in 0.001f64..0.5,
    ) {
        let mut p = start;
        for tw in &inputs {
            let q = robot.step(&p, tw, dt);
            let mid = p.theta + 0.5 * tw.omega * dt;
            let r = nonholonomic_residual(mid, (q.x - p.x) / dt, (q.y - p.y) / dt);
            prop_assert!(r.abs() < 1e-9, "residual {r}");
            p = q;
        }
    }

    #[test]
    fn saturation_within_limit_and_keeps_curvature(
        robot in diff_drive(), limit in 0.1f64..50.0, w in wheel_speeds()
    ) {
        let robot = robot.with_max_wheel_speed(limit).unwrap();
        let s = robot.saturate(w);
        prop_assert!(s.max_abs() <= limit * (1.0 + 1e-12));
        // same direction in wheel space: cross product zero, dot product positive
        let cross = s.right * w.left - s.left * w.right;
        prop_assert!(cross.abs() <= 1e-9 * w.max_abs().powi(2).max(1.0));
        prop_assert!(s.right * w.right + s.left * w.left >= 0.0);
        // v/omega kept
        let (a, b) = (robot.to_twist(w), robot.to_twist(s));
        prop_assert!((a.v * b.omega - a.omega * b.v).abs() <= 1e-9 * (a.v.abs() + a.omega.abs()).powi(2).max(1e-12));
        if w.max_abs() <= limit {
            prop_assert_eq!(s, w);
        }
    }

    #[test]
    fn normalize_lands_in_half_open_interval(a in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO) {
        let n = normalize_angle(a);
        prop_assert!(n > -PI && n <= PI, "{a} -> {n}");
        // same angle: sin and cos agree (only meaningful where a is not huge)
        if a.abs() < 1e6 {
            prop_assert!((libm::sin(n) - libm::sin(a)).abs() < 1e-9 && (libm::cos(n) - libm::cos(a)).abs() < 1e-9);
        }
    }

    #[test]
    fn all_integrators_agree_for_tiny_steps(p in pose(), tw in twist()) {
        let dt = 1e-4;
        let e = Integrator::Exact.step(&p, tw, dt);
        for integ in [Integrator::Euler, Integrator::Rk4] {
            let q = integ.step(&p, tw, dt);
            prop_assert!(e.distance(&q) < 1e-6);
        }
    }

    #[test]
    fn rollout_has_steps_plus_one_states(p in pose(), tw in twist(), n in 0usize..20) {
        let robot = DiffDrive::default();
        let states = robot.rollout(&p, &tw, 0.01, n).expect("n is below the cap");
        prop_assert_eq!(states.len(), n + 1);
        prop_assert_eq!(states[0], p);
    }
}

#[test]
fn normalize_huge_and_boundary_angles() {
    for a in [1e300, -1e300, f64::MAX, f64::MIN, 1e17, -PI, PI, 3.0 * PI, -3.0 * PI] {
        let n = normalize_angle(a);
        assert!(n > -PI && n <= PI, "{a} -> {n}");
    }
    let p = Pose2::new(0.0, 0.0, -PI);
    assert_eq!(p.theta, PI);
}

proptest! {
    /// A refused resampling spacing names a spacing above it that fits:
    /// `length / (1e8 - poses)`, where at most 1e8 resampled poses result
    /// (each segment takes at most `d / spacing + 1` parts).
    #[test]
    fn a_refused_spacing_names_one_that_fits(length in 1e-3f64..1e3, spacing_exp in -12i32..-7) {
        use ddmr_kinematics::{KinematicsError, Path, Point, validate::Expected};
        let path = Path::from_points(&[Point::new(0.0, 0.0), Point::new(length, 0.0), Point::new(length, length)], 0.0, 1.0).unwrap();
        let spacing = 10f64.powi(spacing_exp) * length;
        if let Err(KinematicsError::Param(p)) = path.resample(spacing) {
            let Expected::AtLeast { min } = p.expected else { panic!("{p}") };
            prop_assert!(min > spacing, "{p}");
            let parts: f64 = [length, length].iter().map(|d| (d / min).ceil()).sum::<f64>() + 1.0;
            prop_assert!(parts <= 1e8, "{p}: {parts} poses");
        }
    }
}
