//! Things that move: motions (straight lines, keyframe tracks), moving
//! obstacles and goals.

use std::sync::Arc;

use nalgebra::Vector2;

use crate::Point;

mod goal;
mod linear;
mod obstacle;
#[cfg(feature = "serde")]
mod serde_impl;
mod track;

pub use goal::Goal;
pub use linear::{LinearMotion, MotionPolicy};
pub use obstacle::{MovingObstacle, ObstacleAt};
pub use track::{Interpolation, Keyframe, MAX_KEYFRAMES, MAX_TRACK_COORDINATE, MAX_TRACK_TIME, Track, TrackEnd};

/// How an obstacle's reference point or a goal moves: a [`LinearMotion`]
/// (start, target, speed, end-of-path policy) or a keyframe [`Track`]. One
/// vocabulary for every query the planners and the navigator make:
/// position and velocity at a time, where the position is undefined, speed
/// bounds over a time window, jumps, and the region the motion can reach.
///
/// Built with `From` (`LinearMotion::new(..)?.into()`, `track.into()`);
/// cloning is cheap (a track is shared).
///
/// ```
/// use ddmr::occupancy_grid::{Interpolation, Keyframe, LinearMotion, Motion, Point, Track, TrackEnd};
/// # fn main() -> Result<(), ddmr::occupancy_grid::GridError> {
/// let line: Motion = LinearMotion::new(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 2.0)?.into();
/// assert_eq!(line.position_at(1.0), Point::new(2.0, 0.0));
/// let keys = vec![Keyframe::new(0.0, 0.0, 0.0), Keyframe::new(2.0, 4.0, 0.0)];
/// let track: Motion = Track::new(keys, Interpolation::Linear, TrackEnd::Stop)?.into();
/// assert_eq!(track.position_at(1.0), line.position_at(1.0));
/// assert_eq!(track.max_speed(), 2.0);
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Motion(Kind);

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Linear(LinearMotion),
    Track(Arc<Track>),
}

impl From<LinearMotion> for Motion {
    fn from(m: LinearMotion) -> Self {
        Self(Kind::Linear(m))
    }
}

impl From<Track> for Motion {
    fn from(t: Track) -> Self {
        Self(Kind::Track(Arc::new(t)))
    }
}

impl Motion {
    /// The straight-line motion, if this is one.
    pub fn as_linear(&self) -> Option<&LinearMotion> {
        match &self.0 {
            Kind::Linear(m) => Some(m),
            Kind::Track(_) => None,
        }
    }

    /// The keyframe track, if this is one.
    pub fn as_track(&self) -> Option<&Track> {
        match &self.0 {
            Kind::Track(t) => Some(t),
            Kind::Linear(_) => None,
        }
    }

    /// Position at time `t`; never NaN (see [`LinearMotion::position_at`]
    /// and [`Track::position_at`] for times with no defined position).
    #[inline]
    pub fn position_at(&self, t: f64) -> Point {
        match &self.0 {
            Kind::Linear(m) => m.position_at(t),
            Kind::Track(k) => k.position_at(t),
        }
    }

    /// Velocity at time `t`, m/s.
    pub fn velocity_at(&self, t: f64) -> Vector2<f64> {
        match &self.0 {
            Kind::Linear(m) => m.velocity_at(t),
            Kind::Track(k) => k.velocity_at(t),
        }
    }

    /// Whether the position at `t` is defined: false for NaN, and for
    /// t = +inf on a periodic motion. Queries at undefined times treat the
    /// point as anywhere on its track.
    #[inline]
    pub fn is_defined_at(&self, t: f64) -> bool {
        match &self.0 {
            Kind::Linear(m) => m.phase(t).is_some(),
            Kind::Track(k) => k.is_defined_at(t),
        }
    }

    /// An upper bound of the speed at any time, m/s (a linear motion's
    /// speed).
    pub fn max_speed(&self) -> f64 {
        match &self.0 {
            Kind::Linear(m) => m.speed(),
            Kind::Track(k) => k.max_speed(),
        }
    }

    /// An upper bound of the speed at times in `[lo, hi]` (a linear
    /// motion's speed; per segment for a track, see [`Track::speed_bound`]).
    #[inline]
    pub fn speed_bound(&self, lo: f64, hi: f64) -> f64 {
        match &self.0 {
            Kind::Linear(m) => m.speed(),
            Kind::Track(k) => k.speed_bound(lo, hi),
        }
    }

    /// Whether the position jumps somewhere in the time interval between
    /// `lo` and `hi` ([`MotionPolicy::Loop`] restarts, [`TrackEnd::Jump`]
    /// laps); the other motions are continuous.
    #[inline]
    pub fn jumps_between(&self, lo: f64, hi: f64) -> bool {
        match &self.0 {
            Kind::Linear(m) => {
                let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
                m.restarts_between(lo, hi)
            }
            Kind::Track(k) => k.jumps_between(lo, hi),
        }
    }

    /// A lower bound of the distance from `p` to every place the motion can
    /// be (exact for a linear motion: the distance to its segment).
    pub fn track_distance(&self, p: Point) -> f64 {
        match &self.0 {
            Kind::Linear(m) => m.track_distance(p),
            Kind::Track(k) => k.track_distance(p),
        }
    }

    /// A box `(min, max)` holding every position the motion takes.
    pub fn bounds(&self) -> (Point, Point) {
        match &self.0 {
            Kind::Linear(m) => {
                let (a, b) = (m.start(), m.target());
                (
                    Point::new(a.x.min(b.x), a.y.min(b.y)),
                    Point::new(a.x.max(b.x), a.y.max(b.y)),
                )
            }
            Kind::Track(k) => k.bounds(),
        }
    }

    /// A circle `(centre, radius)` holding the point at every time in
    /// `[now, now + horizon]`: for a continuous motion its position at
    /// `now` and the distance its speed bound covers in the horizon; for a
    /// motion that may jump, a circle round everywhere it can be.
    pub fn reach_circle(&self, now: f64, horizon: f64) -> (Point, f64) {
        match &self.0 {
            Kind::Linear(m) => match m.policy() {
                MotionPolicy::StopAtTarget | MotionPolicy::PingPong => (m.position_at(now), m.speed() * horizon),
                MotionPolicy::Loop => {
                    let (a, b) = (m.start(), m.target());
                    (Point::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)), 0.5 * m.length())
                }
            },
            Kind::Track(k) => {
                let end = now + horizon;
                if k.jumps_between(now, end) || !end.is_finite() {
                    let (lo, hi) = k.bounds();
                    let c = Point::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
                    (c, 0.5 * (hi - lo).norm())
                } else {
                    (k.position_at(now), k.speed_bound(now, end) * horizon)
                }
            }
        }
    }

    /// Whether the point moves at all.
    pub fn is_moving(&self) -> bool {
        match &self.0 {
            Kind::Linear(m) => m.speed() > 0.0 && m.length() > 0.0,
            Kind::Track(k) => k.is_moving(),
        }
    }
}

#[cfg(test)]
mod tests;
