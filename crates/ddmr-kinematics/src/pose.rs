//! Planar poses and angle normalisation.

use core::f64::consts::{PI, TAU};

use crate::{KinematicsError, Point, validate};

/// Wraps an angle into the half-open interval (-pi, pi].
///
/// Works for any finite input, including huge angles such as `1e300`, by
/// reducing with [`f64::rem_euclid`] before shifting. A non-finite input
/// (NaN or infinity) has no meaningful wrapped value and returns NaN.
///
/// ```
/// use ddmr::kinematics::normalize_angle;
/// use core::f64::consts::PI;
/// assert_eq!(normalize_angle(-PI), PI);
/// assert!((normalize_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// ```
#[must_use]
#[inline]
pub fn normalize_angle(angle: f64) -> f64 {
    // Fast paths for the common cases: already wrapped, or one turn off.
    if angle > -PI && angle <= PI {
        return angle;
    }
    let once = if angle > PI { angle - TAU } else { angle + TAU };
    if once > -PI && once <= PI {
        return once;
    }
    if !angle.is_finite() {
        return f64::NAN;
    }
    // rem_euclid lands in [0, TAU]; the upper end can be hit by rounding.
    let a = angle.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

/// Signed smallest difference `a - b` between two angles, in (-pi, pi].
#[must_use]
pub fn angle_diff(a: f64, b: f64) -> f64 {
    normalize_angle(a - b)
}

/// A pose in the plane: position `(x, y)` in metres and heading `theta` in
/// radians, measured counter-clockwise from the world x axis.
///
/// [`Pose2::new`] normalises `theta` into (-pi, pi]; the fields are public so
/// that hot loops can read them directly, and code that writes `theta` by
/// hand should pass it through [`normalize_angle`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose2 {
    /// x position in metres.
    pub x: f64,
    /// y position in metres.
    pub y: f64,
    /// Heading in radians, in (-pi, pi].
    pub theta: f64,
}

impl Pose2 {
    /// A pose with `theta` normalised into (-pi, pi]. No validation: use
    /// [`Pose2::try_new`] for values that come from a user.
    #[must_use]
    #[inline]
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        Self {
            x,
            y,
            theta: normalize_angle(theta),
        }
    }

    /// A validated pose: every component must be finite.
    ///
    /// # Errors
    /// [`KinematicsError::Param`] naming the first non-finite component.
    pub fn try_new(x: f64, y: f64, theta: f64) -> Result<Self, KinematicsError> {
        let x = validate::finite("x", x)?;
        let y = validate::finite("y", y)?;
        let theta = validate::finite("theta", theta)?;
        Ok(Self::new(x, y, theta))
    }

    /// The position `(x, y)` as a [`Point`].
    #[must_use]
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// True when every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// Euclidean distance between the positions of two poses (headings ignored).
    #[must_use]
    pub fn distance(&self, other: &Pose2) -> f64 {
        libm::hypot(other.x - self.x, other.y - self.y)
    }

    /// Composition `self ∘ other`: `other` is expressed in the frame of `self`.
    #[must_use]
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let (s, c) = libm::sincos(self.theta);
        Pose2::new(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            self.theta + other.theta,
        )
    }

    /// The inverse transform, so that `p.compose(&p.inverse())` is the identity.
    #[must_use]
    pub fn inverse(&self) -> Pose2 {
        let (s, c) = libm::sincos(self.theta);
        Pose2::new(-(c * self.x + s * self.y), s * self.x - c * self.y, -self.theta)
    }

    /// `other` expressed in the frame of `self` (`self.inverse() ∘ other`).
    ///
    /// The x component is the error along the heading of `self`, y the
    /// lateral error, theta the heading error: the robot-frame tracking errors
    /// of Kanayama et al. (1990) when `self` is the robot and `other` the
    /// reference.
    #[must_use]
    pub fn relative(&self, other: &Pose2) -> Pose2 {
        let (s, c) = libm::sincos(self.theta);
        let dx = other.x - self.x;
        let dy = other.y - self.y;
        Pose2::new(c * dx + s * dy, -s * dx + c * dy, other.theta - self.theta)
    }

    /// Linear interpolation of position and shortest-arc interpolation of
    /// heading; `s = 0` gives `self`, `s = 1` gives `other`.
    #[must_use]
    pub fn lerp(&self, other: &Pose2, s: f64) -> Pose2 {
        Pose2::new(
            self.x + s * (other.x - self.x),
            self.y + s * (other.y - self.y),
            self.theta + s * angle_diff(other.theta, self.theta),
        )
    }
}

impl From<Pose2> for nalgebra::Isometry2<f64> {
    fn from(p: Pose2) -> Self {
        nalgebra::Isometry2::new(nalgebra::Vector2::new(p.x, p.y), p.theta)
    }
}

impl From<nalgebra::Isometry2<f64>> for Pose2 {
    fn from(iso: nalgebra::Isometry2<f64>) -> Self {
        Pose2::new(iso.translation.vector.x, iso.translation.vector.y, iso.rotation.angle())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::{Expected, ParamError};
    use approx::assert_abs_diff_eq;

    #[test]
    fn normalize_known_values() {
        assert_eq!(normalize_angle(0.0), 0.0);
        assert_eq!(normalize_angle(PI), PI);
        assert_eq!(normalize_angle(-PI), PI);
        assert_abs_diff_eq!(normalize_angle(TAU + 0.5), 0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(normalize_angle(-TAU - 0.5), -0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(normalize_angle(3.0 * PI), PI, epsilon = 1e-12);
        assert!(normalize_angle(f64::NAN).is_nan());
        assert!(normalize_angle(f64::INFINITY).is_nan());
    }

    #[test]
    fn compose_inverse_is_identity() {
        let p = Pose2::new(1.5, -2.0, 0.7);
        let id = p.compose(&p.inverse());
        assert_abs_diff_eq!(id.x, 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(id.y, 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(id.theta, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn relative_gives_robot_frame_errors() {
        // Robot at origin facing +y; reference 1 m ahead of it and 2 m to its right.
        let robot = Pose2::new(0.0, 0.0, PI / 2.0);
        let reference = Pose2::new(2.0, 1.0, PI / 2.0);
        let e = robot.relative(&reference);
        assert_abs_diff_eq!(e.x, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(e.y, -2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(e.theta, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn try_new_rejects_non_finite() {
        assert!(matches!(
            Pose2::try_new(f64::NAN, 0.0, 0.0),
            Err(KinematicsError::Param(ParamError {
                name: "x",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            Pose2::try_new(0.0, f64::INFINITY, 0.0),
            Err(KinematicsError::Param(ParamError {
                name: "y",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            Pose2::try_new(0.0, 0.0, f64::NEG_INFINITY),
            Err(KinematicsError::Param(ParamError {
                name: "theta",
                expected: Expected::Finite,
                ..
            }))
        ));
    }

    #[test]
    fn lerp_takes_short_way_round() {
        let a = Pose2::new(0.0, 0.0, PI - 0.1);
        let b = Pose2::new(2.0, 0.0, -PI + 0.1);
        let m = a.lerp(&b, 0.5);
        assert_abs_diff_eq!(m.x, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(m.theta.abs(), PI, epsilon = 1e-12);
    }

    #[test]
    fn isometry_round_trip() {
        let p = Pose2::new(3.0, -1.0, -2.5);
        let q: Pose2 = nalgebra::Isometry2::from(p).into();
        assert_abs_diff_eq!(q.x, p.x, epsilon = 1e-12);
        assert_abs_diff_eq!(q.y, p.y, epsilon = 1e-12);
        assert_abs_diff_eq!(q.theta, p.theta, epsilon = 1e-12);
    }
}
