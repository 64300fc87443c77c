//! Where the robot should go: a fixed or moving point and a tolerance.

use super::{LinearMotion, Motion, MotionPolicy};
use crate::Point;
use crate::error::{GridError, positive};

/// Where the planner should go: a fixed or moving point and a tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    motion: Motion,
    tolerance: f64,
}

impl Goal {
    /// A goal that stays at `at`, reached within `tolerance` metres.
    ///
    /// # Errors
    /// [`GridError::Param`] for a bad coordinate, [`GridError::Param`]
    /// for a tolerance that is not positive.
    pub fn fixed(at: Point, tolerance: f64) -> Result<Self, GridError> {
        Self::with_motion(LinearMotion::fixed(at)?, tolerance)
    }

    /// A goal moving from `start` toward `target` at `speed` m/s, stopping there.
    ///
    /// # Errors
    /// As [`LinearMotion::new`] and [`Goal::fixed`].
    pub fn moving(start: Point, target: Point, speed: f64, tolerance: f64) -> Result<Self, GridError> {
        Self::with_motion(LinearMotion::new(start, target, speed)?, tolerance)
    }

    /// A goal following an existing motion (a [`LinearMotion`], a
    /// [`Track`](crate::Track) or a [`Motion`]).
    ///
    /// # Errors
    /// [`GridError::Param`] for the tolerance.
    pub fn with_motion(motion: impl Into<Motion>, tolerance: f64) -> Result<Self, GridError> {
        positive(
            "tolerance",
            tolerance,
            "the goal tolerance is a distance in metres, e.g. 0.5",
        )?;
        Ok(Self {
            motion: motion.into(),
            tolerance,
        })
    }

    /// The same goal with another end-of-path policy (for a linear motion;
    /// a track keeps its own [`TrackEnd`](crate::TrackEnd)).
    #[must_use]
    pub fn with_policy(mut self, policy: MotionPolicy) -> Self {
        if let Some(m) = self.motion.as_linear() {
            self.motion = m.with_policy(policy).into();
        }
        self
    }

    /// Position at time `t`.
    #[inline]
    pub fn position_at(&self, t: f64) -> Point {
        self.motion.position_at(t)
    }

    /// Reach tolerance in metres.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Whether the goal moves at all.
    pub fn is_moving(&self) -> bool {
        self.motion.is_moving()
    }

    /// The goal's motion.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// Whether `p` is within the tolerance of the goal at time `t`.
    pub fn is_reached(&self, p: Point, t: f64) -> bool {
        (p - self.position_at(t)).norm() <= self.tolerance
    }
}
