//! [`Path`]: the one time-parameterised path of the workspace.
//!
//! Planners return it, tracking references are built from it and navigation
//! follows it. It owns the only arc-length bookkeeping (cumulative lengths,
//! segment lookup, interpolation, projection) so every consumer agrees on
//! where the path is at arc length `s`.

use crate::validate::{self, ParamError};
use crate::{Direction, KinematicsError, Point, Pose2, angle_diff};

/// The largest number of poses [`Path::resample`] creates.
pub const MAX_RESAMPLED_POSES: usize = 100_000_000;

/// A path: poses, a driving [`Direction`] per segment and an arrival time per
/// pose.
///
/// Invariants, checked by every constructor and kept by the private fields:
/// at least one pose; every pose and time finite; times never decrease;
/// `directions().len() == len() - 1`; `times().len() == len()`.
///
/// ```
/// use ddmr::kinematics::{Direction, Path, Point};
/// # fn main() -> Result<(), ddmr::kinematics::KinematicsError> {
/// // An L-shaped path timed at 0.5 m/s from t = 2 s.
/// let pts = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 3.0)];
/// let path = Path::from_points(&pts, 2.0, 0.5)?;
/// assert_eq!(path.length(), 7.0);
/// assert_eq!(path.end_time(), 16.0);
/// assert_eq!(path.point_at(5.0), Point::new(4.0, 1.0));
/// assert_eq!(path.direction_at(5.0), Direction::Forward);
/// # Ok(()) }
/// ```
///
/// With the `serde` feature a path serialises as `{poses, directions,
/// times}` and deserialising runs [`Path::new`], so invalid data is
/// rejected with the constructor's message. [`Path::to_csv`] and
/// [`Path::from_csv`] write and read it as CSV.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::PathRaw"))]
pub struct Path {
    poses: Vec<Pose2>,
    directions: Vec<Direction>,
    times: Vec<f64>,
    /// Arc length from the first pose to each pose, metres.
    #[cfg_attr(feature = "serde", serde(skip))]
    cumulative: Vec<f64>,
}

impl Path {
    /// A path from its parts.
    ///
    /// # Errors
    /// [`KinematicsError::EmptyPath`] for no pose,
    /// [`KinematicsError::PathLengthMismatch`] when `directions` or `times`
    /// does not match `poses`, [`KinematicsError::NonFinitePose`] and
    /// [`KinematicsError::Param`] (naming `times`) for non-finite values,
    /// [`KinematicsError::TimesDecrease`] for a time below its predecessor.
    pub fn new(poses: Vec<Pose2>, directions: Vec<Direction>, times: Vec<f64>) -> Result<Self, KinematicsError> {
        if poses.is_empty() {
            return Err(KinematicsError::EmptyPath);
        }
        if directions.len() != poses.len() - 1 {
            return Err(KinematicsError::PathLengthMismatch {
                what: "directions",
                expected: poses.len() - 1,
                got: directions.len(),
            });
        }
        if times.len() != poses.len() {
            return Err(KinematicsError::PathLengthMismatch {
                what: "times",
                expected: poses.len(),
                got: times.len(),
            });
        }
        for (index, p) in poses.iter().enumerate() {
            for (component, value) in [("x", p.x), ("y", p.y), ("theta", p.theta)] {
                if !value.is_finite() {
                    return Err(KinematicsError::NonFinitePose {
                        index,
                        component,
                        value,
                    });
                }
            }
        }
        for (index, &t) in times.iter().enumerate() {
            validate::finite("times", t)?;
            if index > 0 && t < times[index - 1] {
                return Err(KinematicsError::TimesDecrease {
                    index,
                    previous: times[index - 1],
                    value: t,
                });
            }
        }
        let mut cumulative = Vec::with_capacity(poses.len());
        let mut s = 0.0;
        cumulative.push(0.0);
        for w in poses.windows(2) {
            s += w[0].distance(&w[1]);
            cumulative.push(s);
        }
        if !s.is_finite() {
            // Finite poses can still be 1e308 apart.
            return Err(ParamError::new(
                "path length",
                s,
                validate::Expected::Finite,
                "keep the poses within about 1e300 m of each other",
            )
            .into());
        }
        Ok(Self {
            poses,
            directions,
            times,
            cumulative,
        })
    }

    /// A path holding one pose at time `t` (a robot that stays put).
    ///
    /// # Errors
    /// As [`Path::new`] for a non-finite pose or time.
    pub fn stationary(pose: Pose2, t: f64) -> Result<Self, KinematicsError> {
        Self::new(vec![pose], Vec::new(), vec![t])
    }

    /// A path through `poses` with the given directions, timed by arc
    /// length at `speed` m/s from `start_time`.
    ///
    /// # Errors
    /// [`KinematicsError::Param`] naming `start_time` or `speed` (finite;
    /// speed greater than zero), then as [`Path::new`].
    pub fn timed(
        poses: Vec<Pose2>,
        directions: Vec<Direction>,
        start_time: f64,
        speed: f64,
    ) -> Result<Self, KinematicsError> {
        validate::finite("start_time", start_time)?;
        validate::positive("speed", speed, "pass the speed in m/s that turns arc length into time")?;
        let mut times = Vec::with_capacity(poses.len());
        let mut t = start_time;
        for (i, p) in poses.iter().enumerate() {
            if i > 0 {
                t += poses[i - 1].distance(p) / speed;
            }
            times.push(t);
        }
        Self::new(poses, directions, times)
    }

    /// A forward path through `points`, each pose heading along the segment
    /// leaving it (the last along the segment reaching it), timed at
    /// `speed` m/s from `start_time`. What the RRTs return.
    ///
    /// # Errors
    /// As [`Path::timed`].
    pub fn from_points(points: &[Point], start_time: f64, speed: f64) -> Result<Self, KinematicsError> {
        let n = points.len();
        // Heading of each non-degenerate segment; a pose takes the heading of
        // the first real segment leaving it, else of the last one reaching it.
        let seg: Vec<Option<f64>> = points
            .windows(2)
            .map(|w| {
                let d = w[1] - w[0];
                (d.x != 0.0 || d.y != 0.0).then(|| libm::atan2(d.y, d.x))
            })
            .collect();
        let mut heading = vec![None; n];
        let mut next = None;
        for i in (0..n).rev() {
            if let Some(h) = seg.get(i).copied().flatten() {
                next = Some(h);
            }
            heading[i] = next;
        }
        let mut prev = 0.0;
        let poses = points
            .iter()
            .zip(&heading)
            .map(|(p, h)| {
                let h = h.unwrap_or(prev);
                prev = h;
                Pose2::new(p.x, p.y, h)
            })
            .collect();
        Self::timed(poses, vec![Direction::Forward; n.saturating_sub(1)], start_time, speed)
    }

    /// The poses, start first.
    pub fn poses(&self) -> &[Pose2] {
        &self.poses
    }

    /// Direction of segment `i` (from pose `i` to pose `i + 1`).
    pub fn directions(&self) -> &[Direction] {
        &self.directions
    }

    /// Arrival time at each pose, seconds.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Arc length from the first pose to each pose, metres (starts at 0).
    pub fn arc_lengths(&self) -> &[f64] {
        &self.cumulative
    }

    /// The parts `(poses, directions, times)`, for building a changed path.
    pub fn into_parts(self) -> (Vec<Pose2>, Vec<Direction>, Vec<f64>) {
        (self.poses, self.directions, self.times)
    }

    /// Bytes this path holds on the heap (its vectors' capacities), for
    /// planners' memory accounting.
    pub fn heap_bytes(&self) -> usize {
        use core::mem::size_of;
        self.poses.capacity() * size_of::<Pose2>()
            + self.directions.capacity() * size_of::<Direction>()
            + (self.times.capacity() + self.cumulative.capacity()) * size_of::<f64>()
    }

    /// Number of poses (at least 1).
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// Always `false`: a path has at least one pose.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of segments, `len() - 1`.
    pub fn segment_count(&self) -> usize {
        self.directions.len()
    }

    /// The first pose.
    pub fn first(&self) -> Pose2 {
        self.poses[0]
    }

    /// The last pose.
    pub fn last(&self) -> Pose2 {
        self.poses[self.poses.len() - 1]
    }

    /// Arrival time at the first pose, seconds.
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// Arrival time at the last pose, seconds.
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// The positions of the poses.
    pub fn points(&self) -> Vec<Point> {
        self.poses.iter().map(Pose2::position).collect()
    }

    /// Total Euclidean length of the polyline through the poses, metres.
    pub fn length(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// Time from the first to the last pose, seconds.
    pub fn duration(&self) -> f64 {
        self.end_time() - self.start_time()
    }

    /// Sum of absolute heading changes between consecutive poses, radians:
    /// a smoothness figure (lower is smoother).
    pub fn heading_changes(&self) -> f64 {
        self.poses
            .windows(2)
            .map(|w| angle_diff(w[1].theta, w[0].theta).abs())
            .sum()
    }

    /// Number of direction switches (cusps) along the path.
    pub fn cusps(&self) -> usize {
        self.directions.windows(2).filter(|w| w[0] != w[1]).count()
    }

    /// The segment containing arc length `s`: the last `i` with
    /// `arc_lengths()[i] <= s`, clamped to `0..segment_count()` (0 for a
    /// single pose).
    pub fn segment_at(&self, s: f64) -> usize {
        let segments = self.segment_count();
        if segments == 0 {
            return 0;
        }
        self.cumulative
            .partition_point(|&c| c <= s)
            .saturating_sub(1)
            .min(segments - 1)
    }

    /// The fraction `u` in `[0, 1]` of segment `i` at arc length `s` (0 on a
    /// zero-length segment).
    fn fraction(&self, i: usize, s: f64) -> f64 {
        let len = self.cumulative[i + 1] - self.cumulative[i];
        if len > 0.0 {
            ((s - self.cumulative[i]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// The position at arc length `s`, clamped to the path.
    pub fn point_at(&self, s: f64) -> Point {
        if self.poses.len() < 2 {
            return self.first().position();
        }
        let i = self.segment_at(s);
        let (a, b) = (self.poses[i], self.poses[i + 1]);
        let u = self.fraction(i, s);
        Point::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y))
    }

    /// The direction driven at arc length `s` (forward for a single pose).
    pub fn direction_at(&self, s: f64) -> Direction {
        self.directions.get(self.segment_at(s)).copied().unwrap_or_default()
    }

    /// The arc length in `[from, to]` (clamped to the path) of the point of
    /// the path nearest to `p`; the earliest such point on ties.
    pub fn project(&self, p: Point, from: f64, to: f64) -> f64 {
        let len = self.length();
        let lo = if from > 0.0 { from.min(len) } else { 0.0 };
        let hi = if to < len { to.max(lo) } else { len };
        if self.poses.len() < 2 || hi <= lo {
            return lo;
        }
        let (first, last) = (self.segment_at(lo), self.segment_at(hi));
        let mut best = (f64::INFINITY, lo);
        for i in first..=last {
            let (c0, c1) = (self.cumulative[i], self.cumulative[i + 1]);
            let seg = c1 - c0;
            let (a, b) = (self.poses[i], self.poses[i + 1]);
            let s = if seg > 0.0 {
                let (dx, dy) = (b.x - a.x, b.y - a.y);
                let u = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (seg * seg);
                (c0 + u.clamp(0.0, 1.0) * seg).clamp(lo, hi)
            } else {
                c0.clamp(lo, hi)
            };
            let q = self.point_at(s);
            let d = (q - p).norm_squared();
            if d < best.0 {
                best = (d, s);
            }
        }
        best.1
    }

    /// The path densified so that consecutive poses are at most `spacing`
    /// apart: every segment is split into `ceil(length / spacing)` equal
    /// parts, and every original pose (corners and cusps included) is
    /// kept, so the geometry and the length are unchanged. Positions and
    /// times are interpolated linearly, headings along the shorter arc, and
    /// each new segment keeps its original segment's direction.
    ///
    /// # Errors
    /// [`KinematicsError::Param`] naming `spacing` when it is not positive
    /// and finite, or so small relative to the path that more than
    /// [`MAX_RESAMPLED_POSES`] poses would result.
    pub fn resample(&self, spacing: f64) -> Result<Path, KinematicsError> {
        validate::positive("spacing", spacing, "pass the largest pose spacing in metres")?;
        #[allow(clippy::cast_precision_loss)] // 1e8 is exact in f64
        let max = MAX_RESAMPLED_POSES as f64;
        let parts: Vec<f64> = self
            .poses
            .windows(2)
            .map(|w| (w[0].distance(&w[1]) / spacing).ceil().max(1.0))
            .collect();
        let total: f64 = parts.iter().sum::<f64>() + 1.0;
        if total.is_nan() || total > max {
            // Each segment takes at most `d / spacing + 1` parts, so any
            // spacing of at least `length / (max - poses)` fits: the
            // smallest one named is one that works, above the one refused.
            #[allow(clippy::cast_precision_loss)] // pose counts are far below 2^53
            let room = max - self.poses.len() as f64;
            let min = if room > 0.0 {
                self.length() / room
            } else {
                f64::INFINITY
            };
            return Err(ParamError::new(
                "spacing",
                spacing,
                validate::Expected::AtLeast { min },
                "the resampled path would have more than 1e8 poses; use a larger spacing",
            )
            .into());
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 1 <= total <= 1e8
        let n = total as usize;
        let mut poses = Vec::with_capacity(n);
        let mut times = Vec::with_capacity(n);
        let mut directions = Vec::with_capacity(n - 1);
        poses.push(self.poses[0]);
        times.push(self.times[0]);
        for (i, &m) in parts.iter().enumerate() {
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 1 <= m <= 1e8
            let m = m as usize;
            let (a, b) = (&self.poses[i], &self.poses[i + 1]);
            let (ta, tb) = (self.times[i], self.times[i + 1]);
            for k in 1..m {
                #[allow(clippy::cast_precision_loss)] // k, m <= 1e8
                let u = k as f64 / m as f64;
                poses.push(a.lerp(b, u));
                times.push(ta + u * (tb - ta));
            }
            poses.push(*b);
            times.push(tb);
            directions.extend(std::iter::repeat_n(self.directions[i], m));
        }
        Path::new(poses, directions, times)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_path() -> Path {
        let pts = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 3.0)];
        Path::from_points(&pts, 2.0, 0.5).unwrap()
    }

    #[test]
    fn constructor_rejects_each_broken_invariant() {
        let p = Pose2::new(0.0, 0.0, 0.0);
        assert_eq!(Path::new(vec![], vec![], vec![]), Err(KinematicsError::EmptyPath));
        assert!(matches!(
            Path::new(vec![p, p], vec![], vec![0.0, 1.0]),
            Err(KinematicsError::PathLengthMismatch {
                what: "directions",
                expected: 1,
                got: 0
            })
        ));
        assert!(matches!(
            Path::new(vec![p, p], vec![Direction::Forward], vec![0.0]),
            Err(KinematicsError::PathLengthMismatch { what: "times", .. })
        ));
        assert!(matches!(
            Path::new(
                vec![p, Pose2::new(f64::NAN, 0.0, 0.0)],
                vec![Direction::Forward],
                vec![0.0, 1.0]
            ),
            Err(KinematicsError::NonFinitePose {
                index: 1,
                component: "x",
                ..
            })
        ));
        assert!(matches!(
            Path::new(vec![p, p], vec![Direction::Forward], vec![1.0, 0.5]),
            Err(KinematicsError::TimesDecrease { index: 1, .. })
        ));
        assert!(matches!(
            Path::new(vec![p], vec![], vec![f64::INFINITY]),
            Err(KinematicsError::Param(ParamError { name: "times", .. }))
        ));
        let far = Pose2::new(1e308, 0.0, 0.0);
        let near = Pose2::new(-1e308, 0.0, 0.0);
        assert!(Path::new(vec![near, far], vec![Direction::Forward], vec![0.0, 1.0]).is_err());
    }

    #[test]
    fn timing_and_lookup_on_an_l() {
        let p = l_path();
        assert_eq!(p.arc_lengths(), &[0.0, 4.0, 7.0]);
        assert_eq!(p.times(), &[2.0, 10.0, 16.0]);
        assert_eq!(p.segment_at(-1.0), 0);
        assert_eq!(p.segment_at(4.0), 1);
        assert_eq!(p.segment_at(99.0), 1);
        assert_eq!(p.point_at(-3.0), Point::new(0.0, 0.0));
        assert_eq!(p.point_at(2.0), Point::new(2.0, 0.0));
        assert_eq!(p.point_at(1e9), Point::new(4.0, 3.0));
        assert_eq!(p.poses()[0].theta, 0.0);
        assert_eq!(p.last().theta, core::f64::consts::FRAC_PI_2);
        assert_eq!(p.duration(), 14.0);
    }

    #[test]
    fn projection_finds_the_nearest_point_in_a_window() {
        let p = l_path();
        assert_eq!(p.project(Point::new(2.0, 1.0), 0.0, 7.0), 2.0);
        assert_eq!(p.project(Point::new(5.0, 2.0), 0.0, 7.0), 6.0);
        // The window excludes the second leg.
        assert_eq!(p.project(Point::new(5.0, 2.0), 0.0, 3.0), 3.0);
        assert_eq!(
            Path::stationary(Pose2::default(), 0.0)
                .unwrap()
                .project(Point::new(1.0, 1.0), 0.0, 1.0),
            0.0
        );
    }

    #[test]
    fn resample_keeps_vertices_length_and_directions() {
        let p = l_path();
        let r = p.resample(0.3).unwrap();
        assert_eq!(r.len(), 1 + 14 + 10);
        assert!((r.length() - 7.0).abs() < 1e-12);
        assert!(r.poses().iter().any(|q| q.x == 4.0 && q.y == 0.0));
        assert_eq!(r.times()[r.len() - 1], 16.0);
        assert!(p.resample(0.0).is_err());
        assert!(p.resample(f64::NAN).is_err());
        assert!(p.resample(1e-300).is_err());
    }

    #[test]
    fn cusps_count_direction_switches() {
        let q = |x| Pose2::new(x, 0.0, 0.0);
        let d = [
            Direction::Forward,
            Direction::Reverse,
            Direction::Reverse,
            Direction::Forward,
        ];
        let p = Path::timed(vec![q(0.0), q(1.0), q(0.5), q(0.0), q(2.0)], d.to_vec(), 0.0, 1.0).unwrap();
        assert_eq!(p.cusps(), 2);
        assert_eq!(p.direction_at(1.2), Direction::Reverse);
    }
}
