//! The paper's circle reference (eq. 25).

use core::f64::consts::{FRAC_PI_2, TAU};

use ddmr_kinematics::Pose2;

use super::{Reference, ReferenceSample};
use crate::ControlError;
use crate::error::{finite, positive};

/// A circle traversed at constant angular rate:
/// `x = cx + R cos(w t)`, `y = cy + R sin(w t)`.
///
/// [`Circle::paper`] (also the `Default`) is eq. 25 of the paper:
/// centre (1, 0), radius 1 m, `w = 0.1` rad/s, so `v = 0.1` m/s and one lap
/// takes `20 pi ≈ 62.83` s, starting at (2, 0) heading +y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    center_x: f64,
    center_y: f64,
    radius: f64,
    rate: f64,
}

impl Default for Circle {
    fn default() -> Self {
        Self::paper()
    }
}

impl Circle {
    /// The paper's circle, eq. 25: `x = 1 + cos(t/10)`, `y = sin(t/10)`.
    #[must_use]
    pub const fn paper() -> Self {
        Self {
            center_x: 1.0,
            center_y: 0.0,
            radius: 1.0,
            rate: 0.1,
        }
    }

    /// A circle of `radius` metres about `(center_x, center_y)`, traversed at
    /// `rate` rad/s (positive counter-clockwise, negative clockwise).
    ///
    /// # Errors
    /// [`ControlError::Param`] for a non-finite value;
    /// [`ControlError::Param`] for a radius `<= 0` or a zero rate
    /// (reported with the rate's absolute value).
    pub fn new(center_x: f64, center_y: f64, radius: f64, rate: f64) -> Result<Self, ControlError> {
        finite("center_x", center_x)?;
        finite("center_y", center_y)?;
        positive("radius", radius, "pass the circle's radius in metres, e.g. 1.0")?;
        finite("rate", rate)?;
        positive(
            "rate",
            rate.abs(),
            "pass a non-zero angular rate in rad/s; its sign sets the direction",
        )?;
        Ok(Self {
            center_x,
            center_y,
            radius,
            rate,
        })
    }

    /// The radius in metres.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The angular rate in rad/s.
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// One lap, `2 pi / |w|` seconds.
    #[must_use]
    pub fn period(&self) -> f64 {
        TAU / self.rate.abs()
    }
}

impl Reference for Circle {
    #[inline]
    fn sample(&self, t: f64) -> ReferenceSample {
        let a = self.rate * t;
        let (s, c) = libm::sincos(a);
        ReferenceSample {
            pose: Pose2::new(
                self.center_x + self.radius * c,
                self.center_y + self.radius * s,
                a + FRAC_PI_2.copysign(self.rate),
            ),
            v: self.radius * self.rate.abs(),
            omega: self.rate,
            accel: 0.0,
            alpha: 0.0,
        }
    }

    /// One lap, `2 pi / |w|`.
    fn duration(&self) -> Option<f64> {
        Some(TAU / self.rate.abs())
    }
}
