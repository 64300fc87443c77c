//! The paper's infinity (figure-of-eight) reference (eq. 26).

use core::f64::consts::{PI, TAU};

use ddmr_kinematics::Pose2;

use super::{Reference, ReferenceSample};
use crate::ControlError;
use crate::error::{finite, positive};

/// A figure-of-eight (Lissajous 1:2) curve:
/// `x = cx + ax sin(w t)`, `y = cy + ay sin(2 w t)`.
///
/// [`Infinity::paper`] (also the `Default`) is eq. 26 of the paper:
/// `x = 1.75 + 1.75 sin(pi t / 25)`, `y = sin(2 pi t / 25)`, period 50 s.
/// The speed never vanishes (where `cos(w t) = 0`, `cos(2 w t) = -1`), so
/// the heading and curvature are defined everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Infinity {
    center_x: f64,
    center_y: f64,
    amplitude_x: f64,
    amplitude_y: f64,
    rate: f64,
}

impl Default for Infinity {
    fn default() -> Self {
        Self::paper()
    }
}

impl Infinity {
    /// The paper's infinity path, eq. 26.
    #[must_use]
    pub const fn paper() -> Self {
        Self {
            center_x: 1.75,
            center_y: 0.0,
            amplitude_x: 1.75,
            amplitude_y: 1.0,
            rate: PI / 25.0,
        }
    }

    /// A figure of eight about `(center_x, center_y)` with half-widths
    /// `amplitude_x`, `amplitude_y` (metres) and base rate `rate` rad/s
    /// (period `2 pi / |rate|`; a negative rate runs it backwards).
    ///
    /// # Errors
    /// [`ControlError::Param`] for a non-finite value,
    /// [`ControlError::Param`] for an amplitude `<= 0` or a zero rate.
    pub fn new(
        center_x: f64,
        center_y: f64,
        amplitude_x: f64,
        amplitude_y: f64,
        rate: f64,
    ) -> Result<Self, ControlError> {
        finite("center_x", center_x)?;
        finite("center_y", center_y)?;
        positive("amplitude_x", amplitude_x, "pass the half-width along x in metres")?;
        positive("amplitude_y", amplitude_y, "pass the half-height along y in metres")?;
        finite("rate", rate)?;
        positive(
            "rate",
            rate.abs(),
            "pass a non-zero rate in rad/s (the period is 2 pi / |rate|)",
        )?;
        Ok(Self {
            center_x,
            center_y,
            amplitude_x,
            amplitude_y,
            rate,
        })
    }

    /// One period, `2 pi / |w|` seconds.
    #[must_use]
    pub fn period(&self) -> f64 {
        TAU / self.rate.abs()
    }
}

impl Reference for Infinity {
    fn sample(&self, t: f64) -> ReferenceSample {
        let w = self.rate;
        let (ax, ay) = (self.amplitude_x, self.amplitude_y);
        let (s1, c1) = libm::sincos(w * t);
        let (s2, c2) = libm::sincos(2.0 * w * t);
        let x = self.center_x + ax * s1;
        let y = self.center_y + ay * s2;
        // Derivatives of the position up to third order.
        let xd = ax * w * c1;
        let yd = 2.0 * ay * w * c2;
        let xdd = -ax * w * w * s1;
        let ydd = -4.0 * ay * w * w * s2;
        let xddd = -ax * w * w * w * c1;
        let yddd = -8.0 * ay * w * w * w * c2;
        let v2 = xd * xd + yd * yd;
        let v = v2.sqrt();
        let cross = xd * ydd - yd * xdd;
        let omega = cross / v2;
        let dv2 = 2.0 * (xd * xdd + yd * ydd);
        // d/dt (xd ydd - yd xdd) = xd yddd - yd xddd (the xdd ydd terms cancel).
        let dcross = xd * yddd - yd * xddd;
        ReferenceSample {
            pose: Pose2::new(x, y, libm::atan2(yd, xd)),
            v,
            omega,
            accel: 0.5 * dv2 / v,
            alpha: (dcross * v2 - cross * dv2) / (v2 * v2),
        }
    }

    /// One period, `2 pi / |w|`.
    fn duration(&self) -> Option<f64> {
        Some(TAU / self.rate.abs())
    }
}
