//! A parameterised step reference.

use ddmr_kinematics::Pose2;

use super::{Reference, ReferenceSample};
use crate::ControlError;
use crate::error::{finite, non_negative, positive};

/// A step reference: a point that advances along +x at constant `speed`
/// from `(x0, y0)` and jumps sideways by `height` at `step_time`:
///
/// `x(t) = x0 + speed t`, `y(t) = y0 + (t >= step_time ? height : 0)`,
/// heading 0, `v = speed`, `omega = 0`.
///
/// The paper shows a step response (Fig. 11, 13, Table IV) without defining
/// its reference; this is our definition (documented in
/// `docs/paper-reproduction.md`). The lateral position of the robot,
/// `y - y0` from `step_time` on, is the step response whose rise time,
/// overshoot, settling time and steady-state error
/// [`step_metrics`](crate::step_metrics) measures ([`Step::response`]).
/// With `speed = 0` it is a plain set-point jump. The jump itself is a
/// discontinuity of the position; the analytic `v` and `omega` describe the
/// motion between jumps.
///
/// Default: from (0, 0) at 1 m/s, a 1 m step at t = 1 s, 10 s long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    x0: f64,
    y0: f64,
    speed: f64,
    step_time: f64,
    height: f64,
    duration: f64,
}

impl Default for Step {
    fn default() -> Self {
        Self {
            x0: 0.0,
            y0: 0.0,
            speed: 1.0,
            step_time: 1.0,
            height: 1.0,
            duration: 10.0,
        }
    }
}

impl Step {
    /// A step of `height` metres (either sign, not zero) at `step_time`
    /// seconds, on a reference moving at `speed` m/s (zero or positive)
    /// from the origin; the run lasts `duration` seconds.
    ///
    /// # Errors
    /// [`ControlError::Param`] for a non-finite value,
    /// [`ControlError::Param`] for a negative speed or step time,
    /// [`ControlError::ZeroStep`] for a zero height,
    /// [`ControlError::Param`] for a duration `<= 0`.
    pub fn new(speed: f64, step_time: f64, height: f64, duration: f64) -> Result<Self, ControlError> {
        non_negative(
            "speed",
            speed,
            "pass the reference's forward speed in m/s, 0 for a set-point jump",
        )?;
        non_negative(
            "step_time",
            step_time,
            "pass the time of the jump in seconds, 0 or later",
        )?;
        finite("height", height)?;
        if height == 0.0 {
            return Err(ControlError::ZeroStep { target: height });
        }
        positive("duration", duration, "pass the run's length in seconds, e.g. 10")?;
        Ok(Self {
            x0: 0.0,
            y0: 0.0,
            speed,
            step_time,
            height,
            duration,
        })
    }

    /// Moves the reference's start to `(x0, y0)`.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `x0` or `y0`.
    pub fn with_start(mut self, x0: f64, y0: f64) -> Result<Self, ControlError> {
        self.x0 = finite("x0", x0)?;
        self.y0 = finite("y0", y0)?;
        Ok(self)
    }

    /// The time of the jump, seconds.
    #[must_use]
    pub fn step_time(&self) -> f64 {
        self.step_time
    }

    /// The size of the jump, metres.
    #[must_use]
    pub fn height(&self) -> f64 {
        self.height
    }

    /// The reference's forward speed, m/s.
    #[must_use]
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The robot's step response from a sequence of `(t, pose)` samples:
    /// the times (relative to the jump) and lateral offsets `y - y0` of the
    /// samples at or after `step_time`, ready for
    /// [`step_metrics`](crate::step_metrics) with initial value 0 and target
    /// [`Step::height`].
    pub fn response<I>(&self, samples: I) -> (Vec<f64>, Vec<f64>)
    where
        I: IntoIterator<Item = (f64, Pose2)>,
    {
        samples
            .into_iter()
            .filter(|(t, _)| *t >= self.step_time)
            .map(|(t, p)| (t - self.step_time, p.y - self.y0))
            .unzip()
    }
}

impl Reference for Step {
    fn sample(&self, t: f64) -> ReferenceSample {
        let lateral = if t >= self.step_time { self.height } else { 0.0 };
        ReferenceSample {
            pose: Pose2::new(self.x0 + self.speed * t, self.y0 + lateral, 0.0),
            v: self.speed,
            omega: 0.0,
            accel: 0.0,
            alpha: 0.0,
        }
    }

    fn duration(&self) -> Option<f64> {
        Some(self.duration)
    }
}
