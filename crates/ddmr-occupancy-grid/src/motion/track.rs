//! Timed keyframe tracks: positions given at times, interpolated linearly or
//! by a Catmull-Rom spline, stopping at the end or looping.

use nalgebra::Vector2;

use crate::Point;
use crate::error::GridError;

/// The most keyframes a [`Track`] accepts (far more than any animation needs;
/// it bounds the memory a track file can ask for).
pub const MAX_KEYFRAMES: usize = 1 << 20;

/// The largest magnitude of a keyframe time or a time offset, seconds (about
/// 31,700 years): differences of such times stay exact enough to interpolate.
pub const MAX_TRACK_TIME: f64 = 1e12;

/// The largest magnitude of a keyframe coordinate, metres.
pub const MAX_TRACK_COORDINATE: f64 = 1e12;

/// How a [`Track`] moves between two keyframes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Interpolation {
    /// Straight lines at constant speed between keyframes.
    Linear,
    /// A cubic Hermite (Catmull-Rom, tension 0) curve, as Gazebo's pose
    /// animations interpolate keyframes (its spline follows OGRE's
    /// `SimpleSpline`): within a segment the curve parameter is linear in
    /// time; the tangent at keyframe `i` is half the difference of its
    /// neighbours, `(p[i+1] - p[i-1]) / 2`, and at the ends of an open track
    /// half the one-sided difference, `(p[1] - p[0]) / 2` and
    /// `(p[n-1] - p[n-2]) / 2`; a [`TrackEnd::Closed`] track wraps round
    /// instead, `(p[1] - p[n-2]) / 2` at both ends. The curve passes through
    /// every keyframe at its time. Default.
    #[default]
    CatmullRom,
}

/// What a [`Track`] does after its last keyframe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum TrackEnd {
    /// Stay at the last keyframe. Default.
    #[default]
    Stop,
    /// Start again from the first keyframe, jumping there (the lap lasts
    /// from the first keyframe's time to the last's).
    Jump,
    /// A closed loop: the last keyframe repeats the first one's position,
    /// the spline's tangents wrap round, and the motion goes on without a
    /// jump (the lap lasts from the first keyframe's time to the last's).
    Closed,
}

/// One keyframe: the position `(x, y)` in metres at time `t` in seconds.
/// Serialised as the array `[t, x, y]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(from = "[f64; 3]", into = "[f64; 3]"))]
pub struct Keyframe {
    /// Time, seconds (on the track's clock; see [`Track::with_time_offset`]).
    pub t: f64,
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
}

impl Keyframe {
    /// The keyframe `(t, x, y)`.
    pub const fn new(t: f64, x: f64, y: f64) -> Self {
        Self { t, x, y }
    }

    fn point(&self) -> Point {
        Point::new(self.x, self.y)
    }
}

impl From<[f64; 3]> for Keyframe {
    fn from([t, x, y]: [f64; 3]) -> Self {
        Self { t, x, y }
    }
}

impl From<Keyframe> for [f64; 3] {
    fn from(k: Keyframe) -> Self {
        [k.t, k.x, k.y]
    }
}

impl From<(f64, f64, f64)> for Keyframe {
    fn from((t, x, y): (f64, f64, f64)) -> Self {
        Self { t, x, y }
    }
}

/// One piece of a track between keyframes `i` and `i + 1`, as a cubic
/// Bézier curve in its parameter `s = (tau - t0) / (t1 - t0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t0: f64,
    inv_dt: f64,
    /// Control points; a linear segment has `b1 = b0`, `b2 = b3`, unused.
    b: [Point; 4],
    linear: bool,
    /// An upper bound of the speed on the segment, m/s (exact for linear).
    speed: f64,
    /// A circle holding the whole segment (the control points' hull).
    centre: Point,
    radius: f64,
}

impl Segment {
    fn new(k0: &Keyframe, k1: &Keyframe, m0: Vector2<f64>, m1: Vector2<f64>, linear: bool) -> Self {
        let (p0, p1) = (k0.point(), k1.point());
        let inv_dt = 1.0 / (k1.t - k0.t);
        let b = if linear {
            [p0, p0, p1, p1]
        } else {
            [p0, p0 + m0 / 3.0, p1 - m1 / 3.0, p1]
        };
        // The derivative d p / d s is a quadratic Bézier curve with control
        // points 3 (b[k+1] - b[k]); its norm is at most the largest of theirs.
        let speed = if linear {
            (p1 - p0).norm() * inv_dt
        } else {
            let d = [b[1] - b[0], b[2] - b[1], b[3] - b[2]];
            3.0 * d.iter().map(|v| v.norm()).fold(0.0, f64::max) * inv_dt
        };
        let (lo, hi) = bounds(&b);
        let centre = Point::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
        let radius = b.iter().map(|q| (q - centre).norm()).fold(0.0, f64::max);
        Self {
            t0: k0.t,
            inv_dt,
            b,
            linear,
            speed,
            centre,
            radius,
        }
    }

    /// Position and velocity at track time `tau` (clamped to the segment).
    #[inline]
    fn eval(&self, tau: f64) -> (Point, Vector2<f64>) {
        let s = ((tau - self.t0) * self.inv_dt).clamp(0.0, 1.0);
        let [b0, b1, b2, b3] = self.b;
        if self.linear {
            let d = b3 - b0;
            return (b0 + d * s, d * self.inv_dt);
        }
        let u = 1.0 - s;
        let p = b0.coords * (u * u * u)
            + b1.coords * (3.0 * u * u * s)
            + b2.coords * (3.0 * u * s * s)
            + b3.coords * (s * s * s);
        let v = ((b1 - b0) * (u * u) + (b2 - b1) * (2.0 * u * s) + (b3 - b2) * (s * s)) * (3.0 * self.inv_dt);
        (Point::from(p), v)
    }
}

fn bounds(points: &[Point]) -> (Point, Point) {
    points.iter().fold(
        (
            Point::new(f64::INFINITY, f64::INFINITY),
            Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), p| {
            (
                Point::new(lo.x.min(p.x), lo.y.min(p.y)),
                Point::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        },
    )
}

fn invalid(index: usize, value: f64, reason: &'static str) -> GridError {
    GridError::InvalidTrack { index, value, reason }
}

/// A point moving through timed keyframes `[(t, x, y), ...]`: at the first
/// keyframe until its time, then along the [`Interpolation`] between
/// keyframes, and after the last as its [`TrackEnd`] says. Position and
/// velocity are closed forms (a cubic per segment).
///
/// The track's clock reads `t + time_offset` at world time `t`
/// ([`Track::with_time_offset`]; default 0).
///
/// ```
/// use ddmr::occupancy_grid::{Interpolation, Keyframe, Point, Track, TrackEnd};
/// # fn main() -> Result<(), ddmr::occupancy_grid::GridError> {
/// // A square lap of 4 s, closed, with straight sides.
/// let keys = [(0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (2.0, 1.0, 1.0), (3.0, 0.0, 1.0), (4.0, 0.0, 0.0)];
/// let track = Track::new(keys.map(Keyframe::from).to_vec(), Interpolation::Linear, TrackEnd::Closed)?;
/// assert_eq!(track.position_at(1.5), Point::new(1.0, 0.5));
/// assert_eq!(track.position_at(5.5), Point::new(1.0, 0.5)); // one lap later
/// assert_eq!(track.velocity_at(1.5).y, 1.0);
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    keyframes: Vec<Keyframe>,
    interpolation: Interpolation,
    end: TrackEnd,
    time_offset: f64,
    segments: Vec<Segment>,
    max_speed: f64,
    bounds: (Point, Point),
}

impl Track {
    /// A track through `keyframes`.
    ///
    /// # Errors
    /// [`GridError::InvalidTrack`] naming the keyframe for: no keyframe or
    /// more than [`MAX_KEYFRAMES`]; a NaN or infinite time or coordinate, or
    /// one beyond [`MAX_TRACK_TIME`] / [`MAX_TRACK_COORDINATE`]; times that
    /// do not increase strictly; a looping track ([`TrackEnd::Jump`],
    /// [`TrackEnd::Closed`]) with a single keyframe (a lap of zero length);
    /// a closed track whose last position differs from its first; keyframes
    /// so close in time that a segment's speed is not finite.
    pub fn new(keyframes: Vec<Keyframe>, interpolation: Interpolation, end: TrackEnd) -> Result<Self, GridError> {
        let n = keyframes.len();
        if n == 0 {
            return Err(invalid(
                0,
                0.0,
                "a track needs at least one keyframe; give [t, x, y] triples",
            ));
        }
        if n > MAX_KEYFRAMES {
            return Err(invalid(
                0,
                n as f64,
                "too many keyframes; a track accepts at most MAX_KEYFRAMES (1,048,576)",
            ));
        }
        for (i, k) in keyframes.iter().enumerate() {
            for v in [k.t, k.x, k.y] {
                if !v.is_finite() {
                    return Err(invalid(i, v, "times and coordinates must be finite numbers"));
                }
            }
            if k.t.abs() > MAX_TRACK_TIME {
                return Err(invalid(i, k.t, "keyframe times must be within 1e12 s of zero"));
            }
            if k.x.abs() > MAX_TRACK_COORDINATE || k.y.abs() > MAX_TRACK_COORDINATE {
                let v = if k.x.abs() > MAX_TRACK_COORDINATE { k.x } else { k.y };
                return Err(invalid(i, v, "keyframe coordinates must be within 1e12 m of zero"));
            }
            if i > 0 && k.t <= keyframes[i - 1].t {
                return Err(invalid(
                    i,
                    k.t,
                    "keyframe times must increase strictly; sort the keyframes by time and drop repeated times",
                ));
            }
        }
        if end != TrackEnd::Stop && n < 2 {
            return Err(invalid(
                0,
                keyframes[0].t,
                "a looping track needs at least two keyframes (a lap of zero length cannot repeat); use TrackEnd::Stop for a fixed point",
            ));
        }
        let (first, last) = (keyframes[0].point(), keyframes[n - 1].point());
        if end == TrackEnd::Closed && first != last {
            let v = if first.x != last.x { last.x } else { last.y };
            return Err(invalid(
                n - 1,
                v,
                "a closed track ends where it starts: repeat the first keyframe's position as the last keyframe, or use TrackEnd::Jump",
            ));
        }
        let p = |i: usize| keyframes[i].point();
        let tangent = |i: usize| -> Vector2<f64> {
            if n < 2 {
                Vector2::zeros()
            } else if end == TrackEnd::Closed && (i == 0 || i == n - 1) {
                (p(1) - p(n - 2)) * 0.5
            } else if i == 0 {
                (p(1) - p(0)) * 0.5
            } else if i == n - 1 {
                (p(n - 1) - p(n - 2)) * 0.5
            } else {
                (p(i + 1) - p(i - 1)) * 0.5
            }
        };
        let linear = interpolation == Interpolation::Linear;
        let segments: Vec<Segment> = (0..n - 1)
            .map(|i| Segment::new(&keyframes[i], &keyframes[i + 1], tangent(i), tangent(i + 1), linear))
            .collect();
        let mut max_speed: f64 = 0.0;
        for (i, s) in segments.iter().enumerate() {
            if !s.speed.is_finite() {
                return Err(invalid(
                    i + 1,
                    keyframes[i + 1].t,
                    "this keyframe is so close in time to the one before that the speed between them is not finite; space the times further apart",
                ));
            }
            max_speed = max_speed.max(s.speed);
        }
        let mut corners: Vec<Point> = segments.iter().flat_map(|s| s.b).collect();
        corners.push(first);
        let bounds = bounds(&corners);
        Ok(Self {
            keyframes,
            interpolation,
            end,
            time_offset: 0.0,
            segments,
            max_speed,
            bounds,
        })
    }

    /// The same track with its clock reading `t + offset` at world time `t`
    /// (a positive offset starts the obstacle further along its track).
    ///
    /// # Errors
    /// [`GridError::InvalidTrack`] for a non-finite offset or one beyond
    /// [`MAX_TRACK_TIME`].
    pub fn with_time_offset(mut self, offset: f64) -> Result<Self, GridError> {
        if !offset.is_finite() || offset.abs() > MAX_TRACK_TIME {
            return Err(invalid(
                0,
                offset,
                "the time offset must be a finite number of seconds within 1e12 s",
            ));
        }
        self.time_offset = offset;
        Ok(self)
    }

    /// The keyframes.
    pub fn keyframes(&self) -> &[Keyframe] {
        &self.keyframes
    }

    /// The interpolation between keyframes.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// What happens after the last keyframe.
    pub fn end(&self) -> TrackEnd {
        self.end
    }

    /// The offset of the track's clock, seconds.
    pub fn time_offset(&self) -> f64 {
        self.time_offset
    }

    /// Duration of one lap (last keyframe's time minus the first's).
    pub fn lap_time(&self) -> f64 {
        self.keyframes[self.keyframes.len() - 1].t - self.keyframes[0].t
    }

    /// An upper bound of the speed anywhere on the track, m/s (the exact
    /// maximum for linear interpolation).
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// A box `(min, max)` holding every position the track takes.
    pub fn bounds(&self) -> (Point, Point) {
        self.bounds
    }

    fn is_looping(&self) -> bool {
        self.end != TrackEnd::Stop
    }

    /// The track time at world time `t`, folded into `[first, last]`;
    /// `None` where the position is undefined (NaN, and +inf on a loop).
    #[inline]
    fn local(&self, t: f64) -> Option<f64> {
        if t.is_nan() {
            return None;
        }
        let tau = t + self.time_offset;
        let (a, b) = (self.keyframes[0].t, self.keyframes[self.keyframes.len() - 1].t);
        if tau <= a {
            return Some(a);
        }
        if !self.is_looping() {
            return Some(tau.min(b));
        }
        if !tau.is_finite() {
            return None;
        }
        Some(a + (tau - a) % (b - a))
    }

    /// The segment holding track time `tau` (in `[first, last]`).
    #[inline]
    fn segment(&self, tau: f64) -> Option<&Segment> {
        let i = self.keyframes.partition_point(|k| k.t <= tau);
        self.segments
            .get(i.saturating_sub(1).min(self.segments.len().saturating_sub(1)))
    }

    /// Whether the position at `t` is defined (not NaN; not +inf on a loop).
    pub fn is_defined_at(&self, t: f64) -> bool {
        self.local(t).is_some()
    }

    /// Position at world time `t`. Never NaN: where the position is
    /// undefined ([`Track::is_defined_at`]) it is the first keyframe.
    #[inline]
    pub fn position_at(&self, t: f64) -> Point {
        let first = self.keyframes[0].point();
        match self.local(t) {
            Some(tau) => self.segment(tau).map_or(first, |s| s.eval(tau).0),
            None => first,
        }
    }

    /// Velocity at world time `t`, m/s (zero before the first keyframe,
    /// after the last of a stopping track, and where the position is
    /// undefined).
    pub fn velocity_at(&self, t: f64) -> Vector2<f64> {
        let tau = t + self.time_offset;
        let (a, b) = (self.keyframes[0].t, self.keyframes[self.keyframes.len() - 1].t);
        if tau.is_nan() || tau < a || (!self.is_looping() && tau >= b) {
            return Vector2::zeros();
        }
        match self.local(t) {
            Some(tau) => self.segment(tau).map_or(Vector2::zeros(), |s| s.eval(tau).1),
            None => Vector2::zeros(),
        }
    }

    /// Whether a [`TrackEnd::Jump`] track whose last position differs from
    /// its first restarts somewhere in `[lo, hi]` (with a margin of 1e-9
    /// laps for rounding; `true` for non-finite times).
    pub fn jumps_between(&self, lo: f64, hi: f64) -> bool {
        let n = self.keyframes.len();
        if self.end != TrackEnd::Jump || self.keyframes[0].point() == self.keyframes[n - 1].point() {
            return false;
        }
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        let (a, lap) = (self.keyframes[0].t, self.lap_time());
        let laps = |t: f64| ((t + self.time_offset - a) / lap).max(0.0);
        let (l, h) = (laps(lo), laps(hi));
        !(l.is_finite() && h.is_finite()) || (l - 1e-9).floor() != (h + 1e-9).floor()
    }

    /// An upper bound of the speed at world times in `[lo, hi]`: the
    /// largest speed bound of the segments the window touches (0 while the
    /// track waits at an end, [`Track::max_speed`] for non-finite times or
    /// a window of a lap or more).
    pub fn speed_bound(&self, lo: f64, hi: f64) -> f64 {
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        if self.segments.is_empty() {
            return 0.0;
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return self.max_speed;
        }
        let (a, b) = (self.keyframes[0].t, self.keyframes[self.keyframes.len() - 1].t);
        // A margin against rounding at segment boundaries.
        let pad = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
        let (tau_lo, tau_hi) = (lo + self.time_offset - pad, hi + self.time_offset + pad);
        if tau_hi <= a {
            return 0.0;
        }
        let tau_lo = tau_lo.max(a);
        let index = |tau: f64| self.keyframes.partition_point(|k| k.t <= tau).saturating_sub(1);
        let over = |i: usize, j: usize| {
            self.segments[i.min(self.segments.len() - 1)..=j.min(self.segments.len() - 1)]
                .iter()
                .map(|s| s.speed)
                .fold(0.0, f64::max)
        };
        if !self.is_looping() {
            if tau_lo >= b {
                return 0.0;
            }
            return over(index(tau_lo), index(tau_hi.min(b)));
        }
        let lap = b - a;
        if tau_hi - tau_lo >= lap {
            return self.max_speed;
        }
        let start = a + (tau_lo - a) % lap;
        let stop = start + (tau_hi - tau_lo);
        if stop <= b {
            over(index(start), index(stop))
        } else {
            over(index(start), self.segments.len() - 1).max(over(0, index(stop - lap)))
        }
    }

    /// A lower bound of the distance from `p` to every place the track
    /// can be (its segments' bounding circles).
    pub fn track_distance(&self, p: Point) -> f64 {
        if self.segments.is_empty() {
            return (p - self.keyframes[0].point()).norm();
        }
        self.segments
            .iter()
            .map(|s| ((p - s.centre).norm() - s.radius).max(0.0))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether the point moves at all (some keyframe differs from the first).
    pub fn is_moving(&self) -> bool {
        let first = self.keyframes[0].point();
        self.keyframes.iter().any(|k| k.point() != first)
    }
}
