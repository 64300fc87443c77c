//! A planned path made ready for following: arc lengths, projection and a
//! time-parameterised reference.

use ddmr_kinematics::Pose2;
use ddmr_occupancy_grid::{Direction, Path, Point};
use ddmr_pid_control::{ControlError, PathReference, Reference, ReferenceSample};

use crate::error::{NavError, positive};

/// A planned [`Path`] with what a follower needs: cumulative arc lengths,
/// point and direction queries by arc length, projection of the robot onto
/// the path, and a time-parameterised reference (pid-control's
/// [`PathReference`]) that leaves the first pose at the path's first time
/// and moves at the nominal speed.
///
/// The planners time their paths as `start_time + arc length /
/// nominal_speed` (the contract of `PlanRequest`), so the reference is at
/// each pose exactly at the time the planner checked it against the moving
/// obstacles.
///
/// A path with a single pose (or with all poses at one position) has no
/// reference: [`TrackedPath::sample`] then holds that pose with zero
/// velocity.
///
/// **Plans that wait.** A planner may time its path otherwise (e.g. a
/// safe-interval planner waits: two poses at one position with increasing
/// times, or turns in place: one position, two headings). A path is *timed*
/// ([`TrackedPath::is_timed`]) when one of its segments takes time without
/// moving (a wait or a turn in place), moves in no time, or moves at a
/// speed that differs from the nominal one by more than
/// [`TIMING_TOLERANCE`] (relative; beyond the clock's rounding): then the reference, the arc-time
/// conversions and the predicted-collision check follow the plan's own
/// times, piecewise linearly between poses, and during a wait (or a turn in
/// place, its heading interpolated) the reference holds the position with
/// zero speed ([`TrackedPath::is_waiting`]). Otherwise (the planners'
/// timing by arc length at the nominal speed, along their curves or their
/// chords) the reference moves at the nominal speed.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackedPath {
    path: Path,
    reference: Option<PathReference>,
    speed: f64,
    start_time: f64,
    timed: bool,
}

/// Largest relative difference between a segment's speed (its length over
/// its duration) and the nominal speed for a path to count as timed at the
/// nominal speed: 10 %, far above the difference between a curve's arc
/// length and its chords that curve-sampling planners time by, far below a
/// deliberate change of pace.
pub const TIMING_TOLERANCE: f64 = 0.1;

/// Whether `path` moves at `speed` on every segment (no wait, no jump):
/// each segment's duration times the speed is its length within
/// [`TIMING_TOLERANCE`] of it, plus a rounding allowance of a nanosecond
/// per second of clock (at least one nanosecond).
fn uniformly_timed(path: &Path, speed: f64) -> bool {
    let (times, arcs) = (path.times(), path.arc_lengths());
    (1..times.len()).all(|i| {
        let (dt, ds) = (times[i] - times[i - 1], arcs[i] - arcs[i - 1]);
        let rounding = 1e-9 * times[i].abs().max(1.0) * speed;
        (dt * speed - ds).abs() <= TIMING_TOLERANCE * ds + rounding
    })
}

impl TrackedPath {
    /// Prepares `path` for following at `speed` m/s, starting at the time
    /// of its first pose.
    ///
    /// # Errors
    /// [`NavError::Param`] for a speed that is not positive and finite, and
    /// the reference's errors ([`NavError::Control`]).
    pub fn new(path: Path, speed: f64) -> Result<Self, NavError> {
        positive(
            "speed",
            speed,
            "the speed along the path must be greater than zero (m/s)",
        )?;
        let start_time = path.start_time();
        let timed = !uniformly_timed(&path, speed);
        let reference = if path.length() > 0.0 && !timed {
            Some(PathReference::new(&path, speed)?)
        } else {
            None
        };
        Ok(Self {
            path,
            reference,
            speed,
            start_time,
            timed,
        })
    }

    /// Whether the path follows its own times rather than the nominal
    /// speed (see [`TrackedPath`]).
    pub fn is_timed(&self) -> bool {
        self.timed
    }

    /// The segment `i` and fraction `u` in `[0, 1]` of the plan at time `t`
    /// (timed paths; `None` before the first or after the last time).
    fn timed_segment(&self, t: f64) -> Option<(usize, f64)> {
        let times = self.path.times();
        let n = times.len();
        if n < 2 || t.is_nan() || t <= times[0] || t >= times[n - 1] {
            return None;
        }
        // The last i with times[i] <= t (t < times[n - 1], so i < n - 1).
        let i = times.partition_point(|&x| x <= t) - 1;
        let span = times[i + 1] - times[i];
        let u = if span > 0.0 {
            ((t - times[i]) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        Some((i, u))
    }

    /// Whether the plan waits (or turns in place) at time `t`: `t` lies in a
    /// segment between two poses at one position. Never for an untimed path.
    pub fn is_waiting(&self, t: f64) -> bool {
        if !self.timed {
            return false;
        }
        let arcs = self.path.arc_lengths();
        self.timed_segment(t).is_some_and(|(i, _)| arcs[i + 1] == arcs[i])
    }

    /// The timed reference at `t`.
    fn timed_sample(&self, t: f64) -> ReferenceSample {
        let poses = self.path.poses();
        let Some((i, u)) = self.timed_segment(t) else {
            let pose = if t > self.start_time {
                self.path.last()
            } else {
                self.path.first()
            };
            return ReferenceSample {
                pose,
                ..ReferenceSample::default()
            };
        };
        let (a, b) = (poses[i], poses[i + 1]);
        let times = self.path.times();
        let span = times[i + 1] - times[i];
        let len = a.distance(&b);
        if len == 0.0 {
            let turn = ddmr_kinematics::normalize_angle(b.theta - a.theta);
            return ReferenceSample {
                pose: Pose2::new(a.x, a.y, a.theta + u * turn),
                omega: if span > 0.0 { turn / span } else { 0.0 },
                ..ReferenceSample::default()
            };
        }
        let sign = match self.path.directions()[i] {
            Direction::Forward => 1.0,
            Direction::Reverse => -1.0,
        };
        let mut heading = libm::atan2(b.y - a.y, b.x - a.x);
        if sign < 0.0 {
            heading = ddmr_kinematics::normalize_angle(heading + core::f64::consts::PI);
        }
        ReferenceSample {
            pose: Pose2::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), heading),
            v: if span > 0.0 { sign * len / span } else { 0.0 },
            ..ReferenceSample::default()
        }
    }

    /// The position of the plan at time `t` (the first before its start,
    /// the last after its end).
    pub fn point_at_time(&self, t: f64) -> Point {
        self.point_at(self.arc_at_time(t))
    }

    /// The time at which the robot, at arc length `progress` at time `t`,
    /// is expected at the path's end: the remaining length at the speed,
    /// and for a timed path not before the plan's end.
    pub fn arrival_time(&self, progress: f64, t: f64) -> f64 {
        let own = t + (self.length() - progress) / self.speed;
        if self.timed { own.max(self.end_time()) } else { own }
    }

    /// The last time at which the plan is at arc length `s` (the end of a
    /// wait there; [`TrackedPath::time_at_arc`] for an untimed path).
    pub fn leave_time_at_arc(&self, s: f64) -> f64 {
        if !self.timed {
            return self.time_at_arc(s);
        }
        let arcs = self.path.arc_lengths();
        let s = s.clamp(0.0, self.length());
        // The last pose at or before s: at s it ends the waits there.
        let j = arcs.partition_point(|&a| a <= s).saturating_sub(1);
        if arcs[j] == s {
            return self.path.times()[j];
        }
        self.time_at_arc(s)
    }

    /// A path that holds `pose` from time `t` on.
    ///
    /// # Errors
    /// [`NavError::Control`] wrapping the path's error for a non-finite
    /// pose or time.
    pub fn hold(pose: Pose2, t: f64) -> Result<Self, NavError> {
        let path = Path::stationary(pose, t).map_err(ControlError::from)?;
        Self::new(path, 1.0)
    }

    /// The planned path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The time-parameterised reference (`None` for a path of zero length).
    pub fn reference(&self) -> Option<&PathReference> {
        self.reference.as_ref()
    }

    /// Speed along the path, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Time at the first pose, seconds.
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// Time at which the reference reaches the last pose, seconds (the
    /// last pose's time for a timed path).
    pub fn end_time(&self) -> f64 {
        if self.timed {
            return self.path.end_time();
        }
        self.start_time + self.length() / self.speed
    }

    /// Arc length of the path, metres.
    pub fn length(&self) -> f64 {
        self.path.length()
    }

    /// The first position.
    pub fn start(&self) -> Point {
        self.path.first().position()
    }

    /// The last position.
    pub fn end(&self) -> Point {
        self.path.last().position()
    }

    /// The reference state at time `t` (the first pose before the start,
    /// the last after the end, with zero velocity).
    pub fn sample(&self, t: f64) -> ReferenceSample {
        if self.timed {
            return self.timed_sample(t);
        }
        match &self.reference {
            Some(r) => r.sample(t),
            None => ReferenceSample {
                pose: self.path.first(),
                ..ReferenceSample::default()
            },
        }
    }

    /// Arc length the reference has covered at time `t`, in `[0, length]`.
    pub fn arc_at_time(&self, t: f64) -> f64 {
        if self.timed {
            let arcs = self.path.arc_lengths();
            return match self.timed_segment(t) {
                Some((i, u)) => arcs[i] + u * (arcs[i + 1] - arcs[i]),
                None if t > self.start_time => self.length(),
                None => 0.0,
            };
        }
        let s = (t - self.start_time) * self.speed;
        if s > 0.0 { s.min(self.length()) } else { 0.0 }
    }

    /// Time at which the reference passes arc length `s` (for a timed path
    /// the first time it is there).
    pub fn time_at_arc(&self, s: f64) -> f64 {
        if self.timed {
            let arcs = self.path.arc_lengths();
            let times = self.path.times();
            let s = s.clamp(0.0, self.length());
            // The first pose at or beyond s.
            let j = arcs.partition_point(|&a| a < s);
            if j == 0 {
                return times[0];
            }
            let j = j.min(arcs.len() - 1);
            let (a0, a1) = (arcs[j - 1], arcs[j]);
            let u = if a1 > a0 {
                ((s - a0) / (a1 - a0)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            return times[j - 1] + u * (times[j] - times[j - 1]);
        }
        self.start_time + s.clamp(0.0, self.length()) / self.speed
    }

    /// The arc length of the first wait of a timed plan that lies no more
    /// than `slack` metres of arc behind `progress` and that the plan has
    /// not finished by time `t` (a segment between two equal poses whose
    /// end time is after `t`); `None` for an untimed path or when no such
    /// wait is left. A follower that does not track the plan's times stays
    /// short of that arc until the wait ends, where the plan meant to let
    /// a moving obstacle pass.
    pub fn next_wait_arc(&self, progress: f64, t: f64, slack: f64) -> Option<f64> {
        if !self.timed {
            return None;
        }
        let (poses, times, arcs) = (self.path.poses(), self.path.times(), self.path.arc_lengths());
        (0..poses.len().saturating_sub(1))
            .find(|&i| poses[i] == poses[i + 1] && times[i + 1] > t && arcs[i] + slack >= progress)
            .map(|i| arcs[i])
    }

    /// Index of the segment containing arc length `s` (clamped to the path;
    /// 0 for a one-pose path): [`Path::segment_at`].
    pub fn segment_at(&self, s: f64) -> usize {
        self.path.segment_at(s)
    }

    /// The position at arc length `s` (clamped to the path): [`Path::point_at`].
    pub fn point_at(&self, s: f64) -> Point {
        self.path.point_at(s)
    }

    /// The driving direction of the segment at arc length `s` (forward for a
    /// one-pose path): [`Path::direction_at`].
    pub fn direction_at(&self, s: f64) -> Direction {
        self.path.direction_at(s)
    }

    /// The arc length in `[from, to]` (clamped to the path) of the point of
    /// the path closest to `p`; ties go to the smaller arc length:
    /// [`Path::project`].
    pub fn project(&self, p: Point, from: f64, to: f64) -> f64 {
        self.path.project(p, from, to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn l_path() -> TrackedPath {
        let pts = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(4.0, 3.0)];
        TrackedPath::new(Path::from_points(&pts, 2.0, 0.5).unwrap(), 0.5).unwrap()
    }

    /// The waits of a timed plan, from where and when they are asked for.
    #[test]
    fn the_next_wait_is_the_first_unfinished_one_ahead() {
        let at = |x: f64| Pose2::new(x, 0.0, 0.0);
        let poses = vec![at(0.0), at(1.0), at(1.0), at(3.0), at(3.0), at(4.0)];
        let dirs = vec![Direction::Forward; 5];
        let times = vec![0.0, 1.0, 2.0, 4.0, 7.0, 8.0];
        let path = TrackedPath::new(Path::new(poses, dirs, times).unwrap(), 1.0).unwrap();
        assert!(path.is_timed());
        // Ahead, not begun; begun, not ended; 0.1 m past it within the slack.
        assert_eq!(path.next_wait_arc(0.0, 0.0, 0.2), Some(1.0));
        assert_eq!(path.next_wait_arc(1.0, 1.5, 0.2), Some(1.0));
        assert_eq!(path.next_wait_arc(1.1, 1.5, 0.2), Some(1.0));
        // Past it beyond the slack, or after it ended: the next one.
        assert_eq!(path.next_wait_arc(1.3, 1.5, 0.2), Some(3.0));
        assert_eq!(path.next_wait_arc(1.0, 2.0, 0.2), Some(3.0));
        // After the last one ended: none; never for an untimed path.
        assert_eq!(path.next_wait_arc(3.0, 7.0, 0.2), None);
        assert_eq!(l_path().next_wait_arc(0.0, 0.0, 0.2), None);
    }

    #[test]
    fn arc_time_and_points() {
        let p = l_path();
        assert_abs_diff_eq!(p.length(), 7.0);
        assert_abs_diff_eq!(p.end_time(), 16.0);
        assert_abs_diff_eq!(p.arc_at_time(4.0), 1.0);
        assert_eq!(p.arc_at_time(0.0), 0.0);
        assert_eq!(p.arc_at_time(100.0), 7.0);
        assert_abs_diff_eq!(p.time_at_arc(5.0), 12.0);
        assert_eq!(p.point_at(5.0), Point::new(4.0, 1.0));
        assert_eq!(p.point_at(-1.0), Point::new(0.0, 0.0));
        assert_eq!(p.point_at(99.0), Point::new(4.0, 3.0));
        assert_eq!(p.segment_at(4.0), 1);
        // The reference is at each pose at the planner's time for it.
        for (pose, &t) in p.path().poses().iter().zip(p.path().times()) {
            let r = p.sample(t);
            assert_abs_diff_eq!(r.pose.x, pose.x, epsilon = 1e-12);
            assert_abs_diff_eq!(r.pose.y, pose.y, epsilon = 1e-12);
        }
        assert_abs_diff_eq!(p.sample(4.0).pose.x, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(p.sample(4.0).v, 0.5, epsilon = 1e-12);
    }

    #[test]
    fn projection_respects_the_window() {
        let p = l_path();
        assert_abs_diff_eq!(p.project(Point::new(1.5, -2.0), 0.0, 7.0), 1.5);
        assert_abs_diff_eq!(p.project(Point::new(6.0, 2.0), 0.0, 7.0), 6.0);
        // The corner is closest to a point outside it.
        assert_abs_diff_eq!(p.project(Point::new(5.0, -1.0), 0.0, 7.0), 4.0);
        // A window that excludes the nearest part.
        assert_abs_diff_eq!(p.project(Point::new(1.5, 0.0), 3.0, 7.0), 3.0);
        assert_abs_diff_eq!(p.project(Point::new(4.0, 3.0), 0.0, 2.0), 2.0);
        assert_abs_diff_eq!(p.project(Point::new(0.0, 0.0), 10.0, 20.0), 7.0);
    }

    #[test]
    fn one_pose_path_holds() {
        let p = TrackedPath::hold(Pose2::new(1.0, 2.0, 0.5), 3.0).unwrap();
        assert!(p.reference().is_none());
        assert_eq!(p.length(), 0.0);
        let r = p.sample(10.0);
        assert_eq!(r.pose, Pose2::new(1.0, 2.0, 0.5));
        assert_eq!(r.v, 0.0);
        assert_eq!(p.point_at(1.0), Point::new(1.0, 2.0));
        assert_eq!(p.project(Point::new(5.0, 5.0), 0.0, 1.0), 0.0);
        assert_eq!(p.direction_at(0.0), Direction::Forward);
    }

    #[test]
    fn rejects_bad_input() {
        let ok = Path::from_points(&[Point::new(0.0, 0.0), Point::new(1.0, 0.0)], 0.0, 1.0).unwrap();
        for speed in [0.0, -1.0, f64::NAN] {
            assert!(matches!(
                TrackedPath::new(ok.clone(), speed),
                Err(NavError::Param(ref e)) if e.name == "speed"
            ));
        }
        assert!(TrackedPath::hold(Pose2::new(f64::NAN, 0.0, 0.0), 0.0).is_err());
        assert!(TrackedPath::hold(Pose2::default(), f64::INFINITY).is_err());
    }
}
