//! What Reeds-Shepp and Dubins curves share: segments (a left arc, a straight
//! line or a right arc, driven forward or in reverse), moving a pose along
//! them, and sampling a chain of segments.

use ddmr_kinematics::{Direction, Pose2, normalize_angle};

mod path;

pub(crate) use path::Chain;
pub use path::CurvePath;

/// The largest number of poses one sampling call returns; a smaller step is
/// rejected with [`HybridAStarError::TooManySamples`](crate::HybridAStarError::TooManySamples) rather than exhausting
/// memory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Below this (in units of the turning radius) a computed segment length of
/// the wrong sign counts as rounding noise around zero.
pub(crate) const SIGN_EPS: f64 = 1e-10;

/// The steering of one segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// An arc of the turning radius, turning counter-clockwise when driven forward.
    Left,
    /// A straight line.
    Straight,
    /// An arc of the turning radius, turning clockwise when driven forward.
    Right,
}

impl SegmentKind {
    /// +1 for [`Left`](Self::Left), 0 for [`Straight`](Self::Straight), -1 for [`Right`](Self::Right):
    /// the sign of the heading change per metre driven forward.
    #[must_use]
    pub fn steer(self) -> f64 {
        match self {
            Self::Left => 1.0,
            Self::Straight => 0.0,
            Self::Right => -1.0,
        }
    }

    /// The letter used in path words: `L`, `S` or `R`.
    #[must_use]
    pub fn letter(self) -> char {
        match self {
            Self::Left => 'L',
            Self::Straight => 'S',
            Self::Right => 'R',
        }
    }

    /// The mirror image (left and right swapped).
    #[must_use]
    pub(crate) fn reflected(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Straight => Self::Straight,
            Self::Right => Self::Left,
        }
    }
}

/// One piece of a curve: a steering, a direction and a length in metres
/// (finite and never negative, checked by [`Segment::new`]; the fields are
/// private so that every segment keeps it).
///
/// ```
/// use ddmr::hybrid_astar::{Direction, Segment, SegmentKind};
/// let seg = Segment::new(SegmentKind::Left, Direction::Reverse, 1.5)?;
/// assert_eq!(seg.signed_length(), -1.5);
/// assert!(Segment::new(SegmentKind::Left, Direction::Forward, f64::NAN).is_err());
/// assert!(Segment::new(SegmentKind::Left, Direction::Forward, -1.0).is_err());
/// # Ok::<(), ddmr::hybrid_astar::HybridAStarError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    kind: SegmentKind,
    direction: Direction,
    length: f64,
}

impl Segment {
    /// A segment of `length` metres with steering `kind`, driven in `direction`.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`](crate::HybridAStarError::Param) naming
    /// `length` when it is not finite or is negative.
    pub fn new(kind: SegmentKind, direction: Direction, length: f64) -> Result<Self, crate::HybridAStarError> {
        let length = ddmr_kinematics::validate::non_negative(
            "length",
            length,
            "a segment's arc length is a finite number of metres, zero or more",
        )?;
        Ok(Self::from_parts(kind, direction, length))
    }

    /// A segment from parts the caller has already checked: `length` finite
    /// and non-negative (the curve solvers' scaled lengths, the planner's
    /// validated primitive length, chords between finite points).
    #[inline]
    pub(crate) const fn from_parts(kind: SegmentKind, direction: Direction, length: f64) -> Self {
        Self {
            kind,
            direction,
            length,
        }
    }

    /// Left arc, straight line or right arc.
    #[must_use]
    pub fn kind(&self) -> SegmentKind {
        self.kind
    }

    /// Forward or reverse.
    #[must_use]
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// Arc length in metres, finite and at least zero.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The distance travelled with its direction's sign: negative in reverse.
    #[must_use]
    pub fn signed_length(&self) -> f64 {
        self.direction.sign() * self.length
    }

    /// The signed heading change over the whole segment for a given turning radius (radians).
    #[must_use]
    pub fn heading_change(&self, turning_radius: f64) -> f64 {
        self.kind.steer() * self.signed_length() / turning_radius
    }

    /// The pose reached from `from` after driving `s` metres of this segment
    /// (`s` is clamped into `[0, length]`, so `-inf` is the start and
    /// `+inf` the end) on arcs of `turning_radius` metres.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`](crate::HybridAStarError::Param) naming
    /// `s` when it is NaN, or `turning_radius` when it is not finite and
    /// positive.
    pub fn advance(&self, from: Pose2, s: f64, turning_radius: f64) -> Result<Pose2, crate::HybridAStarError> {
        if s.is_nan() {
            ddmr_kinematics::validate::finite("s", s)?;
        }
        ddmr_kinematics::validate::positive(
            "turning_radius",
            turning_radius,
            "the turning radius is a positive number of metres",
        )?;
        Ok(self.advance_unchecked(from, s, turning_radius))
    }

    /// [`Segment::advance`] with a radius the caller has checked (a
    /// curve's own, validated when it was built) and `s` not NaN.
    pub(crate) fn advance_unchecked(&self, from: Pose2, s: f64, turning_radius: f64) -> Pose2 {
        let d = self.direction.sign() * s.clamp(0.0, self.length);
        advance_signed(from, self.kind, d, turning_radius)
    }
}

/// Drives `d` metres (negative: in reverse) with steering `kind` from `from`.
///
/// Arcs use the exact chord: the position moves by `2 R sin(phi / 2)` along
/// the mid-arc heading, where `phi = d / R` is the heading change.
#[inline]
pub(crate) fn advance_signed(from: Pose2, kind: SegmentKind, d: f64, turning_radius: f64) -> Pose2 {
    match kind {
        SegmentKind::Straight => {
            let (s, c) = libm::sincos(from.theta);
            Pose2 {
                x: from.x + d * c,
                y: from.y + d * s,
                theta: from.theta,
            }
        }
        SegmentKind::Left | SegmentKind::Right => {
            let phi = kind.steer() * d / turning_radius;
            let chord = 2.0 * turning_radius * libm::sin(0.5 * phi) * kind.steer();
            let (s, c) = libm::sincos(from.theta + 0.5 * phi);
            Pose2 {
                x: from.x + chord * c,
                y: from.y + chord * s,
                theta: normalize_angle(from.theta + phi),
            }
        }
    }
}

/// A stretch of uniformly spaced samples along one segment: the pose after
/// `k` steps is `start` driven `k * step` metres (the last one exactly
/// `length`). Collision checks and the returned paths use the same runs, so
/// they see the same poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Run {
    pub start: Pose2,
    pub kind: SegmentKind,
    pub direction: Direction,
    pub length: f64,
    pub step: f64,
    pub count: usize,
    /// Arc length from the beginning of the whole sequence to `start`.
    pub s0: f64,
    pub radius: f64,
}

impl Run {
    /// A run over `length` metres with at most `spacing` between samples (at least one step).
    pub fn new(start: Pose2, segment: &Segment, spacing: f64, s0: f64, radius: f64) -> Self {
        let n = (segment.length / spacing).ceil();
        // A finite, non-negative, bounded count (callers cap the sample total).
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let count = (n as usize).max(1);
        #[allow(clippy::cast_precision_loss)]
        let step = segment.length / count as f64;
        Self {
            start,
            kind: segment.kind,
            direction: segment.direction,
            length: segment.length,
            step,
            count,
            s0,
            radius,
        }
    }

    /// Distance from the run's start after `k` steps.
    #[inline]
    pub fn offset(&self, k: usize) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        if k >= self.count {
            self.length
        } else {
            self.step * k as f64
        }
    }

    /// The pose after `k` steps.
    #[inline]
    pub fn pose(&self, k: usize) -> Pose2 {
        advance_signed(
            self.start,
            self.kind,
            self.direction.sign() * self.offset(k),
            self.radius,
        )
    }

    /// The pose at the end of the run.
    #[inline]
    pub fn end(&self) -> Pose2 {
        self.pose(self.count)
    }
}

/// One pose of a sampled curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSample {
    /// The pose.
    pub pose: Pose2,
    /// Arc length from the curve's start to this pose, metres.
    pub distance: f64,
    /// The direction of the segment that arrives at this pose (for the first
    /// sample: of the first segment).
    pub direction: Direction,
    /// The steering of that segment.
    pub kind: SegmentKind,
}

/// The largest distance between the two poses, in turning radii, that the
/// curve functions accept: beyond it (a radius like `1e-300`, or poses near
/// `f64::MAX` apart) the unit-radius formulas would overflow, so the
/// functions answer `None` (or nothing) as for invalid input.
pub const MAX_UNIT_DISTANCE: f64 = 1e100;

/// The longest curve, in metres, the curve functions return: a longer one
/// (a huge radius) is answered `None`, as its length and sampling would
/// overflow.
pub const MAX_CURVE_LENGTH: f64 = f64::MAX / 16.0;

/// The unit-radius problem `(x, y, phi)` from `start` to `goal` (see
/// [`normalised_goal`]); `None` for the input every curve function rejects:
/// a non-finite pose component, a radius that is not finite and positive,
/// or poses more than [`MAX_UNIT_DISTANCE`] turning radii apart (including
/// a distance that overflows).
pub(crate) fn unit_problem(start: &Pose2, goal: &Pose2, turning_radius: f64) -> Option<(f64, f64, f64)> {
    if !(start.is_finite() && goal.is_finite() && turning_radius.is_finite() && turning_radius > 0.0) {
        return None;
    }
    let (x, y, phi) = normalised_goal(start, goal, turning_radius);
    // False for NaN or infinite coordinates.
    (libm::hypot(x, y) <= MAX_UNIT_DISTANCE).then_some((x, y, phi))
}

/// The length in metres of a curve of `unit` turning radii, if at most
/// [`MAX_CURVE_LENGTH`]: the one check the length and path functions share,
/// so they agree on which input they answer.
pub(crate) fn scaled_length(unit: f64, turning_radius: f64) -> Option<f64> {
    let length = unit * turning_radius;
    (length <= MAX_CURVE_LENGTH).then_some(length)
}

/// The goal expressed in the start's frame and divided by the turning radius:
/// `(x, y, phi)` of the unit-radius problem from the origin.
#[inline]
pub(crate) fn normalised_goal(start: &Pose2, goal: &Pose2, turning_radius: f64) -> (f64, f64, f64) {
    let (s, c) = libm::sincos(start.theta);
    let dx = goal.x - start.x;
    let dy = goal.y - start.y;
    let x = (c * dx + s * dy) / turning_radius;
    let y = (-s * dx + c * dy) / turning_radius;
    (x, y, normalize_angle(goal.theta - start.theta))
}

/// Polar coordinates `(r, theta)` of `(x, y)`.
#[inline]
pub(crate) fn polar(x: f64, y: f64) -> (f64, f64) {
    (libm::hypot(x, y), libm::atan2(y, x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use core::f64::consts::PI;

    #[test]
    fn left_quarter_circle() {
        // A quarter of a circle of radius 2.
        let seg = Segment::new(SegmentKind::Left, Direction::Forward, PI).expect("valid length");
        let p = seg.advance(Pose2::default(), seg.length, 2.0).unwrap();
        assert_abs_diff_eq!(p.x, 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.y, 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.theta, PI / 2.0, epsilon = 1e-12);
    }

    #[test]
    fn right_arc_in_reverse() {
        // Backing up on a right arc of radius 1 for a quarter turn from the origin
        // ends behind the robot, to its right, heading turned counter-clockwise.
        let seg = Segment::new(SegmentKind::Right, Direction::Reverse, PI / 2.0).expect("valid length");
        let p = seg.advance(Pose2::default(), seg.length, 1.0).unwrap();
        assert_abs_diff_eq!(p.x, -1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.y, -1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.theta, PI / 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(seg.heading_change(1.0), PI / 2.0, epsilon = 1e-12);
    }

    #[test]
    fn straight_in_reverse() {
        let seg = Segment::new(SegmentKind::Straight, Direction::Reverse, 3.0).expect("valid length");
        let p = seg.advance(Pose2::new(1.0, 1.0, PI / 2.0), 2.0, 1.0).unwrap();
        assert_abs_diff_eq!(p.x, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.y, -1.0, epsilon = 1e-12);
    }

    #[test]
    fn normalised_goal_is_in_start_frame() {
        let (x, y, phi) = normalised_goal(&Pose2::new(1.0, 1.0, PI / 2.0), &Pose2::new(1.0, 5.0, PI), 2.0);
        assert_abs_diff_eq!(x, 2.0, epsilon = 1e-12);
        assert_abs_diff_eq!(y, 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(phi, PI / 2.0, epsilon = 1e-12);
    }
}
