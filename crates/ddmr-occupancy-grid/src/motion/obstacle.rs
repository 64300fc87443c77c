//! A rigid moving obstacle: a shape at a fixed orientation on a motion,
//! optionally growing with time (a prediction's widening uncertainty).

use parry2d_f64::math::Rot2;

use ddmr_kinematics::validate;

use super::{LinearMotion, Motion, MotionPolicy};
use crate::error::{GridError, finite};
use crate::footprint::Footprint;
use crate::shape::{ObstacleShape, pose};
use crate::{Point, Pose2};

/// A rigid obstacle (an [`ObstacleShape`] at a fixed orientation) whose
/// reference point follows a [`Motion`]: a [`LinearMotion`] or a keyframe
/// [`Track`](crate::Track).
///
/// Its distance queries are exact (parry2d-f64 point projection), preceded
/// by a bounding-circle test that rejects far points with a few flops.
///
/// A predicted obstacle may **grow** ([`MovingObstacle::with_growth`]): at
/// time `t` it is its shape dilated by `rate * max(0, min(t, until) - since)`
/// metres (the points within that distance of the shape; `until` is
/// [`MovingObstacle::with_growth_until`], infinite unless set), and every
/// query below answers for the dilated shape.
#[derive(Debug, Clone)]
pub struct MovingObstacle {
    shape: ObstacleShape,
    motion: Motion,
    angle: f64,
    rotation: Rot2,
    bounding_radius: f64,
    growth_rate: f64,
    growth_since: f64,
    growth_until: f64,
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

    /// `shape` following an existing motion (a [`LinearMotion`], a
    /// [`Track`](crate::Track) or a [`Motion`]).
    pub fn with_motion(shape: ObstacleShape, motion: impl Into<Motion>) -> Self {
        let bounding_radius = shape.bounding_radius();
        Self {
            shape,
            motion: motion.into(),
            angle: 0.0,
            rotation: Rot2::IDENTITY,
            bounding_radius,
            growth_rate: 0.0,
            growth_since: 0.0,
            growth_until: f64::INFINITY,
        }
    }

    /// A static obstacle at `at`.
    ///
    /// # Errors
    /// [`GridError::Param`] for a non-finite coordinate.
    pub fn fixed(shape: ObstacleShape, at: Point) -> Result<Self, GridError> {
        Ok(Self::with_motion(shape, LinearMotion::fixed(at)?))
    }

    /// The same obstacle with another end-of-path policy (for a linear
    /// motion; a track keeps its own [`TrackEnd`](crate::TrackEnd)).
    #[must_use]
    pub fn with_policy(mut self, policy: MotionPolicy) -> Self {
        if let Some(m) = self.motion.as_linear() {
            self.motion = m.with_policy(policy).into();
        }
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

    /// The same obstacle growing at `rate` m/s from time `since` on: at time
    /// `t` it is its shape dilated by `rate * max(0, t - since)`. A rate of
    /// 0 removes the growth.
    ///
    /// # Errors
    /// [`GridError::Param`] for a negative or non-finite rate, or a
    /// non-finite `since`.
    pub fn with_growth(mut self, rate: f64, since: f64) -> Result<Self, GridError> {
        validate::non_negative(
            "growth rate",
            rate,
            "the growth rate is in metres per second, zero for a rigid obstacle",
        )?;
        finite("growth since", since)?;
        self.growth_rate = rate;
        self.growth_since = since;
        Ok(self)
    }

    /// The same obstacle with its growth stopped at time `until`: from then
    /// on it stays dilated by [`MovingObstacle::growth_at`]`(until)`. A
    /// prediction whose uncertainty is trusted only so far ahead stops
    /// widening there (`f64::INFINITY`, the default: it never stops).
    ///
    /// # Errors
    /// [`GridError::Param`] for a NaN or negative-infinite `until`.
    pub fn with_growth_until(mut self, until: f64) -> Result<Self, GridError> {
        if until.is_nan() || until == f64::NEG_INFINITY {
            return Err(GridError::Param(validate::ParamError::new(
                "growth until",
                until,
                validate::Expected::Finite,
                "the growth's end is a time in seconds (f64::INFINITY: growth without end)",
            )));
        }
        self.growth_until = until;
        Ok(self)
    }

    /// The shape.
    pub fn shape(&self) -> &ObstacleShape {
        &self.shape
    }

    /// The motion of the reference point.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// The fixed orientation in radians.
    pub fn orientation(&self) -> f64 {
        self.angle
    }

    /// The growth rate in m/s (0 for a rigid obstacle) and the time it
    /// starts from.
    pub fn growth(&self) -> (f64, f64) {
        (self.growth_rate, self.growth_since)
    }

    /// The time the growth stops ([`MovingObstacle::with_growth_until`];
    /// infinite unless set).
    pub fn growth_until(&self) -> f64 {
        self.growth_until
    }

    /// How far the shape is dilated at time `t`, metres (0 for a rigid
    /// obstacle; infinite at a NaN or infinite time of a growing one).
    #[inline]
    pub fn growth_at(&self, t: f64) -> f64 {
        if self.growth_rate == 0.0 {
            return 0.0;
        }
        let t = t.min(self.growth_until);
        if !t.is_finite() {
            return f64::INFINITY;
        }
        self.growth_rate * (t - self.growth_since).max(0.0)
    }

    /// An upper bound of how fast the obstacle's surface can approach a
    /// fixed point, m/s: the motion's speed bound plus the growth rate.
    pub fn speed_bound(&self) -> f64 {
        self.motion.max_speed() + self.growth_rate
    }

    /// Radius of a circle about the reference point that holds the
    /// undilated shape.
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// Position of the reference point at time `t`.
    #[inline]
    pub fn position_at(&self, t: f64) -> Point {
        self.motion.position_at(t)
    }

    /// A lower bound of the distance from `p` to the obstacle anywhere on
    /// its track, for times at which its position is undefined.
    fn track_gap(&self, p: Point, t: f64) -> f64 {
        (self.motion.track_distance(p) - self.bounding_radius - self.growth_at(t)).max(0.0)
    }

    /// The exact distance from `p` to the undilated shape at time `t`.
    #[inline]
    fn shape_distance(&self, p: Point, t: f64) -> f64 {
        self.shape
            .distance_with_pose(&pose(self.position_at(t), self.rotation), p)
    }

    /// Exact distance from `p` to the obstacle at time `t` (0 inside). At a
    /// time with no defined position (NaN, or +inf for a periodic motion;
    /// see [`Motion::is_defined_at`]) the obstacle may be anywhere on its
    /// track, and the result is a lower bound over the track.
    pub fn distance_at(&self, p: Point, t: f64) -> f64 {
        if !self.motion.is_defined_at(t) {
            return self.track_gap(p, t);
        }
        let d = self.shape_distance(p, t);
        if self.growth_rate == 0.0 {
            d
        } else {
            (d - self.growth_at(t)).max(0.0)
        }
    }

    /// Whether `p` is inside (or on) the obstacle at time `t` (at an
    /// undefined time, whether it may be).
    pub fn contains_at(&self, p: Point, t: f64) -> bool {
        if !self.motion.is_defined_at(t) {
            return self.track_gap(p, t) == 0.0;
        }
        if self.growth_rate == 0.0 {
            self.shape
                .contains_with_pose(&pose(self.position_at(t), self.rotation), p)
        } else {
            self.shape_distance(p, t) <= self.growth_at(t)
        }
    }

    /// Whether a disc of `radius` centred at `p` touches or overlaps the
    /// obstacle at time `t`: bounding-circle rejection, then an exact
    /// distance query. At a time with no defined position the disc
    /// collides when it comes within reach of the obstacle's track
    /// (conservative).
    #[inline]
    pub fn collides_with_disc(&self, p: Point, radius: f64, t: f64) -> bool {
        if !self.motion.is_defined_at(t) {
            return self.track_gap(p, t) <= radius;
        }
        self.disc_hit(self.position_at(t), self.growth_at(t), p, radius)
    }

    /// Whether a disc of `radius` at `p` touches the shape at reference
    /// point `c` dilated by `growth`: bounding-circle rejection, then the
    /// exact distance.
    #[inline]
    fn disc_hit(&self, c: Point, growth: f64, p: Point, radius: f64) -> bool {
        let radius = radius + growth;
        let reach = self.bounding_radius + radius;
        let (dx, dy) = (p.x - c.x, p.y - c.y);
        if dx * dx + dy * dy > reach * reach {
            return false;
        }
        self.shape.distance_with_pose(&pose(c, self.rotation), p) <= radius
    }

    /// The obstacle at time `t`, for many queries at that one time (a
    /// batch of rollouts that share their time steps): its position and
    /// dilation are evaluated once.
    pub fn at(&self, t: f64) -> ObstacleAt<'_> {
        ObstacleAt {
            obstacle: self,
            t,
            defined: self.motion.is_defined_at(t),
            position: self.position_at(t),
            growth: self.growth_at(t),
        }
    }

    /// [`MovingObstacle::distance_at`] and
    /// [`MovingObstacle::collides_with_disc`] of the same point and time
    /// from one distance query: `(distance, collides)`, the same two values
    /// bit for bit (for a planner that needs both at every state it checks).
    #[inline]
    pub fn distance_and_disc_hit(&self, p: Point, radius: f64, t: f64) -> (f64, bool) {
        if !self.motion.is_defined_at(t) {
            let gap = self.track_gap(p, t);
            return (gap, gap <= radius);
        }
        let c = self.position_at(t);
        let d = self.shape.distance_with_pose(&pose(c, self.rotation), p);
        let g = self.growth_at(t);
        let distance = if self.growth_rate == 0.0 { d } else { (d - g).max(0.0) };
        let radius = radius + g;
        let reach = self.bounding_radius + radius;
        let (dx, dy) = (p.x - c.x, p.y - c.y);
        // As `collides_with_disc`: outside the bounding circle plus the
        // radius is clear whatever the distance query says.
        if dx * dx + dy * dy > reach * reach {
            return (distance, false);
        }
        (distance, d <= radius)
    }

    /// Whether `footprint` at `robot` (its reference point at the pose's
    /// position, rotated by its heading; not snapped to a cell) touches or
    /// overlaps the obstacle at time `t`, exactly: bounding circles first,
    /// then the exact point distance from the reference point to the
    /// obstacle decides when it exceeds the circumscribed radius (clear) or
    /// is within the inscribed radius (collision), and otherwise a
    /// parry2d-f64 intersection test of the two shapes (a distance test
    /// against the dilation for a growing obstacle). A disc footprint
    /// gives [`MovingObstacle::collides_with_disc`]. At a time with no
    /// defined position, as that method: conservative, by the
    /// circumscribed radius.
    pub fn collides_with_footprint(&self, footprint: &Footprint, robot: Pose2, t: f64) -> bool {
        let p = robot.position();
        let r = footprint.circumscribed_radius();
        if !self.motion.is_defined_at(t) {
            return self.track_gap(p, t) <= r;
        }
        let g = self.growth_at(t);
        let c = self.position_at(t);
        let reach = self.bounding_radius + r + g;
        let (dx, dy) = (p.x - c.x, p.y - c.y);
        if dx * dx + dy * dy > reach * reach {
            return false;
        }
        let at = pose(c, self.rotation);
        let d = self.shape.distance_with_pose(&at, p);
        if d > r + g {
            return false;
        }
        if footprint.contains_reference() && d <= footprint.inscribed_radius() + g {
            return true;
        }
        let robot_pose = pose(p, Rot2::new(robot.theta));
        if g > 0.0 {
            // An unsupported pair (none among these shapes) counts as a collision.
            return parry2d_f64::query::distance(&at, self.shape.as_parry(), &robot_pose, footprint.as_parry())
                .map_or(true, |gap| gap.distance <= g);
        }
        parry2d_f64::query::intersection_test(&at, self.shape.as_parry(), &robot_pose, footprint.as_parry())
            .map_or(true, |i| i.intersecting)
    }

    /// A conservative test for a disc of `radius` moving along the segment
    /// from `a` to `b` during the time interval between `t_a` and `t_b`:
    /// `false` means the disc certainly stays clear of the obstacle, `true`
    /// that it may not. Over the interval the obstacle's reference point
    /// stays within `v * |t_b - t_a| / 2` of its mid-interval position,
    /// with `v` the motion's speed bound over the interval (for a motion
    /// that jumps inside the interval, the test gives up and returns
    /// `true`); a growing obstacle is taken at its size at the interval's end.
    pub fn may_collide_along(&self, a: Point, t_a: f64, b: Point, t_b: f64, radius: f64) -> bool {
        let (lo, hi) = if t_a <= t_b { (t_a, t_b) } else { (t_b, t_a) };
        if !(lo.is_finite() && hi.is_finite()) || self.motion.jumps_between(lo, hi) {
            return true;
        }
        let c = self.position_at(0.5 * (lo + hi));
        let reach =
            self.bounding_radius + radius + 0.5 * self.motion.speed_bound(lo, hi) * (hi - lo) + self.growth_at(hi);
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

    /// Axis-aligned bounding box `(min, max)` at time `t` (of the dilated
    /// shape for a growing obstacle).
    pub fn aabb_at(&self, t: f64) -> (Point, Point) {
        let (lo, hi) = self.shape.aabb(self.position_at(t), self.angle);
        let g = self.growth_at(t);
        if g == 0.0 {
            (lo, hi)
        } else {
            (Point::new(lo.x - g, lo.y - g), Point::new(hi.x + g, hi.y + g))
        }
    }
}

/// A [`MovingObstacle`] at one time ([`MovingObstacle::at`]): its queries
/// give the same values, bit for bit, as the obstacle's own at that time.
#[derive(Debug, Clone, Copy)]
pub struct ObstacleAt<'a> {
    obstacle: &'a MovingObstacle,
    t: f64,
    defined: bool,
    position: Point,
    growth: f64,
}

impl ObstacleAt<'_> {
    /// The time.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// [`MovingObstacle::position_at`] at this time.
    pub fn position(&self) -> Point {
        self.position
    }

    /// [`MovingObstacle::growth_at`] at this time.
    pub fn growth(&self) -> f64 {
        self.growth
    }

    /// [`MovingObstacle::collides_with_disc`] at this time.
    #[inline]
    pub fn collides_with_disc(&self, p: Point, radius: f64) -> bool {
        if !self.defined {
            return self.obstacle.track_gap(p, self.t) <= radius;
        }
        self.obstacle.disc_hit(self.position, self.growth, p, radius)
    }
}
