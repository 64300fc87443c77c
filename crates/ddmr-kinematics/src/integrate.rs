//! Integration of the unicycle model (paper eq. 3/4) over one time step.

use crate::{DiffDrive, Pose2, Twist};

/// How [`Plant::step`](crate::Plant::step) advances a pose over one step of
/// constant body twist.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Integrator {
    /// Explicit (forward) Euler: first order, drifts off circles.
    Euler,
    /// Classical fourth-order Runge-Kutta.
    Rk4,
    /// Closed-form arc for constant `v` and `omega` (the default): exact up
    /// to rounding for any step length.
    #[default]
    Exact,
}

impl Integrator {
    /// Advances `pose` by `dt` seconds at constant `twist`.
    #[must_use]
    pub fn step(self, pose: &Pose2, twist: Twist, dt: f64) -> Pose2 {
        match self {
            Integrator::Euler => integrate_euler(pose, twist, dt),
            Integrator::Rk4 => integrate_rk4(pose, twist, dt),
            Integrator::Exact => integrate_exact(pose, twist, dt),
        }
    }
}

/// One explicit Euler step of eq. 4.
#[must_use]
pub fn integrate_euler(pose: &Pose2, twist: Twist, dt: f64) -> Pose2 {
    let [dx, dy, dth] = DiffDrive::pose_derivative(pose, twist);
    Pose2::new(pose.x + dx * dt, pose.y + dy * dt, pose.theta + dth * dt)
}

/// One classical RK4 step of eq. 4 (the heading is integrated unwrapped
/// within the step and wrapped once at the end).
#[must_use]
pub fn integrate_rk4(pose: &Pose2, twist: Twist, dt: f64) -> Pose2 {
    let f = |theta: f64| {
        let (s, c) = libm::sincos(theta);
        (twist.v * c, twist.v * s)
    };
    let th = pose.theta;
    let w = twist.omega;
    let (k1x, k1y) = f(th);
    let (k2x, k2y) = f(th + 0.5 * dt * w);
    let (k3x, k3y) = (k2x, k2y); // theta' = omega does not depend on the state
    let (k4x, k4y) = f(th + dt * w);
    Pose2::new(
        pose.x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        pose.y + dt / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y),
        th + w * dt,
    )
}

/// `sin(u) / u`. For `|u| < 0.5` (every step of a robot turning below
/// 100 rad/s at dt = 0.01 s) its Taylor series to `u^12`, whose truncation
/// error is below `0.5^14 / 15! ≈ 5e-17`: no tiny number is divided, and no
/// libm call is made in the common case.
#[must_use]
fn sinc(u: f64) -> f64 {
    if u.abs() < 0.5 {
        let x = u * u;
        // Horner form of sum_k (-x)^k / (2k + 1)!, k = 0..=6.
        1.0 - x / 6.0 * (1.0 - x / 20.0 * (1.0 - x / 42.0 * (1.0 - x / 72.0 * (1.0 - x / 110.0 * (1.0 - x / 156.0)))))
    } else {
        libm::sin(u) / u
    }
}

/// Exact integration of eq. 3 for constant `v` and `omega` over `dt`.
///
/// The robot moves on a circular arc whose chord has length
/// `v dt sinc(phi/2)` and points along the mid-step heading
/// `theta + phi/2`, with `phi = omega dt`. Written this way the straight-line
/// limit (`omega -> 0`) needs no division by a small `omega`.
#[must_use]
pub fn integrate_exact(pose: &Pose2, twist: Twist, dt: f64) -> Pose2 {
    let phi = twist.omega * dt;
    let chord = twist.v * dt * sinc(0.5 * phi);
    let (s, c) = libm::sincos(pose.theta + 0.5 * phi);
    Pose2::new(pose.x + chord * c, pose.y + chord * s, pose.theta + phi)
}

/// Residual of the nonholonomic constraint, paper eq. 2:
/// `y' cos(theta) - x' sin(theta)`, zero when the velocity `(x', y')` points
/// along the heading `theta` (no sideways slip).
#[must_use]
pub fn nonholonomic_residual(theta: f64, x_dot: f64, y_dot: f64) -> f64 {
    y_dot * libm::cos(theta) - x_dot * libm::sin(theta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use core::f64::consts::PI;

    #[test]
    fn exact_quarter_circle() {
        // v = 1, omega = 1 -> radius 1; after pi/2 s from the origin facing +x: (1, 1, pi/2).
        let p = integrate_exact(&Pose2::default(), Twist::new(1.0, 1.0), PI / 2.0);
        assert_abs_diff_eq!(p.x, 1.0, epsilon = 1e-14);
        assert_abs_diff_eq!(p.y, 1.0, epsilon = 1e-14);
        assert_abs_diff_eq!(p.theta, PI / 2.0, epsilon = 1e-14);
    }

    #[test]
    fn exact_full_circle_returns_home() {
        let p = integrate_exact(&Pose2::new(2.0, 3.0, 0.4), Twist::new(0.5, 0.25), 2.0 * PI / 0.25);
        assert_abs_diff_eq!(p.x, 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.y, 3.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.theta, 0.4, epsilon = 1e-12);
    }

    #[test]
    fn exact_straight_line_limit() {
        let p = integrate_exact(&Pose2::new(0.0, 0.0, PI / 4.0), Twist::new(2.0, 1e-300), 1.5);
        assert_abs_diff_eq!(p.x, 3.0 / 2f64.sqrt(), epsilon = 1e-14);
        assert_abs_diff_eq!(p.y, 3.0 / 2f64.sqrt(), epsilon = 1e-14);
        // tiny but non-zero omega agrees with the trigonometric formula
        let w = 1e-5;
        let q = integrate_exact(&Pose2::default(), Twist::new(1.0, w), 1.0);
        assert_abs_diff_eq!(q.x, libm::sin(w) / w, epsilon = 1e-15);
        // (1 - cos w)/w written without cancellation: 2 sin^2(w/2)/w
        assert_abs_diff_eq!(q.y, 2.0 * libm::sin(0.5 * w).powi(2) / w, epsilon = 1e-15);
    }

    #[test]
    fn turn_on_the_spot_keeps_position() {
        for integ in [Integrator::Euler, Integrator::Rk4, Integrator::Exact] {
            let p = integ.step(&Pose2::new(1.0, 2.0, 0.0), Twist::new(0.0, 2.0), 0.5);
            assert_eq!((p.x, p.y), (1.0, 2.0));
            assert_abs_diff_eq!(p.theta, 1.0, epsilon = 1e-15);
        }
    }

    #[test]
    fn sinc_series_matches_libm() {
        // Across the series' range and just beyond its switch point.
        for k in -600..=600 {
            let u = f64::from(k) * 1e-3;
            let reference = if u == 0.0 { 1.0 } else { libm::sin(u) / u };
            assert!(
                (sinc(u) - reference).abs() < 2e-16,
                "u = {u}: {} vs {reference}",
                sinc(u)
            );
        }
        assert_eq!(sinc(0.0), 1.0);
    }

    #[test]
    fn euler_hand_value() {
        let p = integrate_euler(&Pose2::new(0.0, 0.0, PI / 2.0), Twist::new(2.0, 1.0), 0.1);
        assert_abs_diff_eq!(p.x, 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(p.y, 0.2, epsilon = 1e-15);
        assert_abs_diff_eq!(p.theta, PI / 2.0 + 0.1, epsilon = 1e-15);
    }

    #[test]
    fn rk4_is_fourth_order() {
        // Halving dt should cut the one-step error by about 2^5 = 32 (local error O(dt^5)).
        let tw = Twist::new(1.0, 2.0);
        let err = |dt: f64| {
            let a = integrate_rk4(&Pose2::default(), tw, dt);
            let b = integrate_exact(&Pose2::default(), tw, dt);
            a.distance(&b)
        };
        let ratio = err(0.2) / err(0.1);
        assert!((24.0..40.0).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn residual_hand_values() {
        assert_abs_diff_eq!(nonholonomic_residual(0.0, 1.0, 0.0), 0.0);
        assert_abs_diff_eq!(nonholonomic_residual(0.0, 0.0, 1.0), 1.0);
        assert_abs_diff_eq!(nonholonomic_residual(PI / 2.0, 1.0, 0.0), -1.0, epsilon = 1e-15);
    }
}
