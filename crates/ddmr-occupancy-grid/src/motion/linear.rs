//! Straight-line motion: start, target, speed and an end-of-path policy.

use nalgebra::Vector2;

use ddmr_kinematics::validate;

use crate::Point;
use crate::error::{GridError, finite, non_negative};

/// What a [`LinearMotion`] does once it reaches its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum MotionPolicy {
    /// Stop at the target and stay there (the paper's "moving toward").
    #[default]
    StopAtTarget,
    /// Turn round and go back to the start, forever (continuous in t).
    PingPong,
    /// Jump back to the start and move toward the target again, forever
    /// (the position is discontinuous at each restart).
    Loop,
}

/// A point moving from `start` toward `target` at a constant `speed`
/// (m/s), starting at t = 0. Times before 0 (and NaN) give the start.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::LinearMotionRaw"))]
pub struct LinearMotion {
    start: Point,
    target: Point,
    speed: f64,
    policy: MotionPolicy,
    #[cfg_attr(feature = "serde", serde(skip))]
    length: f64,
}

impl LinearMotion {
    /// A motion from `start` toward `target` at `speed` m/s, stopping there.
    ///
    /// # Errors
    /// [`GridError::Param`] for a non-finite coordinate or speed, a
    /// negative speed, a start-target distance whose double overflows, or a
    /// speed so large that `length / speed` underflows to zero.
    pub fn new(start: Point, target: Point, speed: f64) -> Result<Self, GridError> {
        finite("start x", start.x)?;
        finite("start y", start.y)?;
        finite("target x", target.x)?;
        finite("target y", target.y)?;
        non_negative(
            "speed",
            speed,
            "the speed is in metres per second; use 0 for a fixed point",
        )?;
        let length = (target - start).norm();
        finite("distance from start to target", length)?;
        // Twice the length is a ping-pong lap; it must be finite too (today
        // nalgebra's norm overflows first, near 1.3e154, so this is a guard).
        if !(2.0 * length).is_finite() {
            return Err(validate::ParamError::new(
                "distance from start to target",
                length,
                validate::Expected::AtMost { max: f64::MAX / 2.0 },
                "a ping-pong lap is twice the distance and must be finite; give start and target in metres at a physical scale",
            )
            .into());
        }
        if length > 0.0 && speed > 0.0 && length / speed == 0.0 {
            return Err(validate::ParamError::new(
                "speed",
                speed,
                validate::Expected::AtMost {
                    max: length / f64::MIN_POSITIVE,
                },
                "the speed is so large that one lap takes no representable time; pass a speed in metres per second",
            )
            .into());
        }
        Ok(Self {
            start,
            target,
            speed,
            policy: MotionPolicy::StopAtTarget,
            length,
        })
    }

    /// A point that never moves.
    ///
    /// # Errors
    /// [`GridError::Param`] for a non-finite coordinate.
    pub fn fixed(at: Point) -> Result<Self, GridError> {
        Self::new(at, at, 0.0)
    }

    /// The same motion with another end-of-path policy.
    #[must_use]
    pub fn with_policy(mut self, policy: MotionPolicy) -> Self {
        self.policy = policy;
        self
    }

    /// Where the motion starts (t = 0).
    pub fn start(&self) -> Point {
        self.start
    }

    /// Where the motion is heading.
    pub fn target(&self) -> Point {
        self.target
    }

    /// Speed in m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The end-of-path policy.
    pub fn policy(&self) -> MotionPolicy {
        self.policy
    }

    /// Distance from start to target in metres.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Time of first arrival at the target, `length / speed` (0 for a fixed
    /// point, infinite for a zero speed with a distinct target).
    pub fn arrival_time(&self) -> f64 {
        if self.length == 0.0 {
            0.0
        } else {
            self.length / self.speed
        }
    }

    /// Distance along the segment at time `t`, in [0, length], and whether
    /// the motion is heading toward the target; `None` when the position is
    /// undefined: NaN times of a moving motion, and t = +inf for the
    /// periodic policies.
    #[inline]
    pub(super) fn phase(&self, t: f64) -> Option<(f64, bool)> {
        let l = self.length;
        if l == 0.0 || self.speed == 0.0 {
            return Some((0.0, true));
        }
        if t.is_nan() {
            return None;
        }
        if t <= 0.0 {
            return Some((0.0, true));
        }
        let s = self.speed * t;
        let period = match self.policy {
            // `s` is infinite when `t` is or the product overflows: arrived.
            MotionPolicy::StopAtTarget => return Some(if s < l { (s, true) } else { (l, false) }),
            MotionPolicy::PingPong => 2.0 * l,
            MotionPolicy::Loop => l,
        };
        let m = if s.is_finite() {
            s % period
        } else if t.is_finite() {
            // speed * t overflows: reduce t modulo the lap time (positive,
            // as the constructor checked) before multiplying.
            (self.speed * (t % (period / self.speed))).min(period)
        } else {
            return None;
        };
        Some(match self.policy {
            MotionPolicy::PingPong if m > l => (2.0 * l - m, false),
            MotionPolicy::PingPong => (m, m < l),
            _ => (m, true),
        })
    }

    /// Position at time `t` seconds. Never NaN: times before 0 and NaN give
    /// the start, and a periodic motion at t = +inf (no defined position)
    /// gives the start too; the collision queries of [`MovingObstacle`](crate::MovingObstacle)
    /// treat those undefined times as "anywhere on the track".
    #[inline]
    pub fn position_at(&self, t: f64) -> Point {
        let u = self.phase(t).map_or(0.0, |(u, _)| u);
        if u == 0.0 {
            self.start
        } else if u >= self.length {
            self.target
        } else {
            self.start + (self.target - self.start) * (u / self.length)
        }
    }

    /// Distance from `p` to the segment from start to target (every place
    /// the motion can be).
    pub(super) fn track_distance(&self, p: Point) -> f64 {
        let (ab, ap) = (self.target - self.start, p - self.start);
        let u = if self.length > 0.0 {
            (ap.dot(&ab) / (self.length * self.length)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (ap - ab * u).norm()
    }

    /// Whether a [`MotionPolicy::Loop`] motion jumps back to its start
    /// somewhere in the time interval `(lo, hi]` (always false for the other
    /// policies, whose positions are continuous).
    pub fn restarts_between(&self, lo: f64, hi: f64) -> bool {
        if self.policy != MotionPolicy::Loop || self.length == 0.0 || self.speed == 0.0 {
            return false;
        }
        let lap = |t: f64| (self.speed * t.max(0.0) / self.length).floor();
        lap(lo) != lap(hi)
    }

    /// Velocity at time `t` (zero once stopped, before t = 0, and where the
    /// position is undefined; see [`LinearMotion::position_at`]).
    pub fn velocity_at(&self, t: f64) -> Vector2<f64> {
        if t.is_nan() || t < 0.0 || self.length == 0.0 || self.speed == 0.0 {
            return Vector2::zeros();
        }
        let dir = (self.target - self.start) / self.length * self.speed;
        match (self.policy, self.phase(t)) {
            (MotionPolicy::StopAtTarget, Some((_, toward))) => {
                if toward {
                    dir
                } else {
                    Vector2::zeros()
                }
            }
            (_, Some((_, toward))) => {
                if toward {
                    dir
                } else {
                    -dir
                }
            }
            (_, None) => Vector2::zeros(),
        }
    }
}
