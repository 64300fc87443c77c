//! Things that move: straight-line motions, moving obstacles and goals.

use nalgebra::Vector2;
use parry2d_f64::math::Rot2;

use ddmr_kinematics::validate;

use crate::error::{GridError, finite, non_negative, positive};
use crate::footprint::Footprint;
use crate::shape::{ObstacleShape, pose};
use crate::{Point, Pose2};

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
    fn phase(&self, t: f64) -> Option<(f64, bool)> {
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
    /// gives the start too; the collision queries of [`MovingObstacle`]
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
    fn track_distance(&self, p: Point) -> f64 {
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

/// A rigid obstacle (an [`ObstacleShape`] at a fixed orientation) whose
/// reference point follows a [`LinearMotion`].
///
/// Its distance queries are exact (parry2d-f64 point projection), preceded
/// by a bounding-circle test that rejects far points with a few flops.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::MovingObstacleRaw"))]
pub struct MovingObstacle {
    shape: ObstacleShape,
    motion: LinearMotion,
    angle: f64,
    #[cfg_attr(feature = "serde", serde(skip))]
    rotation: Rot2,
    #[cfg_attr(feature = "serde", serde(skip))]
    bounding_radius: f64,
}

impl MovingObstacle {
    /// `shape` moving from `start` toward `target` at `speed` m/s, stopping
    /// at the target, unrotated.
    ///
    /// # Errors
    /// As [`LinearMotion::new`].
    pub fn new(shape: ObstacleShape, start: Point, target: Point, speed: f64) -> Result<Self, GridError> {
        Ok(Self::with_motion(shape, LinearMotion::new(start, target, speed)?))
    }

    /// `shape` following an existing motion.
    pub fn with_motion(shape: ObstacleShape, motion: LinearMotion) -> Self {
        let bounding_radius = shape.bounding_radius();
        Self {
            shape,
            motion,
            angle: 0.0,
            rotation: Rot2::IDENTITY,
            bounding_radius,
        }
    }

    /// A static obstacle at `at`.
    ///
    /// # Errors
    /// [`GridError::Param`] for a non-finite coordinate.
    pub fn fixed(shape: ObstacleShape, at: Point) -> Result<Self, GridError> {
        Ok(Self::with_motion(shape, LinearMotion::fixed(at)?))
    }

    /// The same obstacle with another end-of-path policy.
    #[must_use]
    pub fn with_policy(mut self, policy: MotionPolicy) -> Self {
        self.motion = self.motion.with_policy(policy);
        self
    }

    /// The same obstacle rotated by `angle` radians about its reference point.
    ///
    /// # Errors
    /// [`GridError::Param`] for a NaN/infinite angle.
    pub fn with_orientation(mut self, angle: f64) -> Result<Self, GridError> {
        finite("angle", angle)?;
        self.angle = angle;
        self.rotation = Rot2::new(angle);
        Ok(self)
    }

    /// The shape.
    pub fn shape(&self) -> &ObstacleShape {
        &self.shape
    }

    /// The motion of the reference point.
    pub fn motion(&self) -> &LinearMotion {
        &self.motion
    }

    /// The fixed orientation in radians.
    pub fn orientation(&self) -> f64 {
        self.angle
    }

    /// Position of the reference point at time `t`.
    #[inline]
    pub fn position_at(&self, t: f64) -> Point {
        self.motion.position_at(t)
    }

    /// A lower bound of the distance from `p` to the obstacle anywhere on
    /// its track, for times at which its position is undefined.
    fn track_gap(&self, p: Point) -> f64 {
        (self.motion.track_distance(p) - self.bounding_radius).max(0.0)
    }

    /// Exact distance from `p` to the obstacle at time `t` (0 inside). At a
    /// time with no defined position (NaN, or +inf for a periodic motion;
    /// see [`LinearMotion::position_at`]) the obstacle may be anywhere on
    /// its track, and the result is a lower bound over the track.
    pub fn distance_at(&self, p: Point, t: f64) -> f64 {
        if self.motion.phase(t).is_none() {
            return self.track_gap(p);
        }
        self.shape
            .distance_with_pose(&pose(self.position_at(t), self.rotation), p)
    }

    /// Whether `p` is inside (or on) the obstacle at time `t` (at an
    /// undefined time, whether it may be).
    pub fn contains_at(&self, p: Point, t: f64) -> bool {
        if self.motion.phase(t).is_none() {
            return self.track_gap(p) == 0.0;
        }
        self.shape
            .contains_with_pose(&pose(self.position_at(t), self.rotation), p)
    }

    /// Whether a disc of `radius` centred at `p` touches or overlaps the
    /// obstacle at time `t`: bounding-circle rejection, then an exact
    /// distance query. At a time with no defined position the disc
    /// collides when it comes within reach of the obstacle's track
    /// (conservative).
    #[inline]
    pub fn collides_with_disc(&self, p: Point, radius: f64, t: f64) -> bool {
        if self.motion.phase(t).is_none() {
            return self.track_gap(p) <= radius;
        }
        let c = self.position_at(t);
        let reach = self.bounding_radius + radius;
        let (dx, dy) = (p.x - c.x, p.y - c.y);
        if dx * dx + dy * dy > reach * reach {
            return false;
        }
        self.shape.distance_with_pose(&pose(c, self.rotation), p) <= radius
    }

    /// [`MovingObstacle::distance_at`] and
    /// [`MovingObstacle::collides_with_disc`] of the same point and time
    /// from one distance query: `(distance, collides)`, the same two values
    /// bit for bit (for a planner that needs both at every state it checks).
    #[inline]
    pub fn distance_and_disc_hit(&self, p: Point, radius: f64, t: f64) -> (f64, bool) {
        if self.motion.phase(t).is_none() {
            let gap = self.track_gap(p);
            return (gap, gap <= radius);
        }
        let c = self.position_at(t);
        let distance = self.shape.distance_with_pose(&pose(c, self.rotation), p);
        let reach = self.bounding_radius + radius;
        let (dx, dy) = (p.x - c.x, p.y - c.y);
        // As `collides_with_disc`: outside the bounding circle plus the
        // radius is clear whatever the distance query says.
        if dx * dx + dy * dy > reach * reach {
            return (distance, false);
        }
        (distance, distance <= radius)
    }

    /// Whether `footprint` at `robot` (its reference point at the pose's
    /// position, rotated by its heading; not snapped to a cell) touches or
    /// overlaps the obstacle at time `t`, exactly: bounding circles first,
    /// then the exact point distance from the reference point to the
    /// obstacle decides when it exceeds the circumscribed radius (clear) or
    /// is within the inscribed radius (collision), and otherwise a
    /// parry2d-f64 intersection test of the two shapes. A disc footprint
    /// gives [`MovingObstacle::collides_with_disc`]. At a time with no
    /// defined position, as that method: conservative, by the
    /// circumscribed radius.
    pub fn collides_with_footprint(&self, footprint: &Footprint, robot: Pose2, t: f64) -> bool {
        let p = robot.position();
        let r = footprint.circumscribed_radius();
        if self.motion.phase(t).is_none() {
            return self.track_gap(p) <= r;
        }
        let c = self.position_at(t);
        let reach = self.bounding_radius + r;
        let (dx, dy) = (p.x - c.x, p.y - c.y);
        if dx * dx + dy * dy > reach * reach {
            return false;
        }
        let at = pose(c, self.rotation);
        let d = self.shape.distance_with_pose(&at, p);
        if d > r {
            return false;
        }
        if footprint.contains_reference() && d <= footprint.inscribed_radius() {
            return true;
        }
        let robot_pose = pose(p, Rot2::new(robot.theta));
        // An unsupported pair (none among these shapes) counts as a collision.
        parry2d_f64::query::intersection_test(&at, self.shape.as_parry(), &robot_pose, footprint.as_parry())
            .map_or(true, |i| i.intersecting)
    }

    /// A conservative test for a disc of `radius` moving along the segment
    /// from `a` to `b` during the time interval between `t_a` and `t_b`:
    /// `false` means the disc certainly stays clear of the obstacle, `true`
    /// that it may not. Over the interval the obstacle's reference point
    /// stays within `speed * |t_b - t_a| / 2` of its mid-interval position
    /// (for a [`MotionPolicy::Loop`] that restarts inside the interval, the
    /// test gives up and returns `true`).
    pub fn may_collide_along(&self, a: Point, t_a: f64, b: Point, t_b: f64, radius: f64) -> bool {
        let (lo, hi) = if t_a <= t_b { (t_a, t_b) } else { (t_b, t_a) };
        if !(lo.is_finite() && hi.is_finite()) || self.motion.restarts_between(lo, hi) {
            return true;
        }
        let c = self.position_at(0.5 * (lo + hi));
        let reach = self.bounding_radius + radius + 0.5 * self.motion.speed() * (hi - lo);
        let (ab, ac) = (b - a, c - a);
        let len2 = ab.norm_squared();
        let u = if len2 > 0.0 {
            (ac.dot(&ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        // NaN distances (non-finite points) compare false: "may collide".
        (ac - ab * u).norm_squared().partial_cmp(&(reach * reach)) != Some(core::cmp::Ordering::Greater)
    }

    /// Axis-aligned bounding box `(min, max)` at time `t`.
    pub fn aabb_at(&self, t: f64) -> (Point, Point) {
        self.shape.aabb(self.position_at(t), self.angle)
    }
}

/// Where the planner should go: a fixed or moving point and a tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::GoalRaw"))]
pub struct Goal {
    motion: LinearMotion,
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

    /// A goal following an existing motion.
    ///
    /// # Errors
    /// [`GridError::Param`] for the tolerance.
    pub fn with_motion(motion: LinearMotion, tolerance: f64) -> Result<Self, GridError> {
        positive(
            "tolerance",
            tolerance,
            "the goal tolerance is a distance in metres, e.g. 0.5",
        )?;
        Ok(Self { motion, tolerance })
    }

    /// The same goal with another end-of-path policy.
    #[must_use]
    pub fn with_policy(mut self, policy: MotionPolicy) -> Self {
        self.motion = self.motion.with_policy(policy);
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
        self.motion.speed() > 0.0 && self.motion.length() > 0.0
    }

    /// The goal's motion.
    pub fn motion(&self) -> &LinearMotion {
        &self.motion
    }

    /// Whether `p` is within the tolerance of the goal at time `t`.
    pub fn is_reached(&self, p: Point, t: f64) -> bool {
        (p - self.position_at(t)).norm() <= self.tolerance
    }
}

#[cfg(test)]
mod tests;
