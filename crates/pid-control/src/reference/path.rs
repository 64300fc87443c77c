//! A reference along a polyline path at a speed profile.

use ddmr_kinematics::{Pose2, normalize_angle};

use super::{Reference, ReferenceSample};
use crate::ControlError;
use crate::error::{finite, positive};

/// A reference that moves along a polyline of poses at a speed profile, so
/// that a planned path can be tracked.
///
/// The reference starts at the first pose at `start_time`, travels the
/// polyline's arc length at the nominal speed (optionally with a
/// trapezoidal profile, [`PathReference::with_acceleration`]) and stays at
/// the last pose afterwards (and at the first pose before `start_time`),
/// with zero velocity.
///
/// Headings: by default the heading turns linearly (shortest way) from one
/// pose's heading to the next along each segment, and a segment whose
/// direction of travel points against those headings (a reverse segment of a
/// Reeds-Shepp or Hybrid A* path) is driven backwards, with negative `v`.
/// [`PathReference::with_tangent_headings`] ignores the given headings and
/// uses each segment's direction instead (the heading then jumps at the
/// vertices). Consecutive poses at the same position are merged, so a turn
/// on the spot is not represented; split such a plan into several
/// references.
#[derive(Debug, Clone, PartialEq)]
pub struct PathReference {
    points: Vec<(f64, f64)>,
    cumulative: Vec<f64>,
    /// Per segment: heading at its start, heading change along it, direction sign.
    segments: Vec<Segment>,
    tangent: bool,
    speed: f64,
    acceleration: Option<f64>,
    start_time: f64,
    profile: Profile,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    theta0: f64,
    dtheta: f64,
    tangent: f64,
    sign: f64,
}

/// A speed profile over arc length `length`: accelerate at `a` to `peak`,
/// cruise, brake at `a`; `a = inf` is a constant speed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Profile {
    length: f64,
    accel: f64,
    peak: f64,
    ramp_time: f64,
    ramp_length: f64,
    total_time: f64,
}

impl Profile {
    fn new(length: f64, speed: f64, accel: Option<f64>) -> Self {
        match accel {
            None => Self {
                length,
                accel: f64::INFINITY,
                peak: speed,
                ramp_time: 0.0,
                ramp_length: 0.0,
                total_time: length / speed,
            },
            Some(a) => {
                let full_ramp = speed * speed / (2.0 * a);
                let peak = if 2.0 * full_ramp > length {
                    (a * length).sqrt()
                } else {
                    speed
                };
                let ramp_time = peak / a;
                let ramp_length = 0.5 * peak * ramp_time;
                Self {
                    length,
                    accel: a,
                    peak,
                    ramp_time,
                    ramp_length,
                    total_time: 2.0 * ramp_time + (length - 2.0 * ramp_length) / peak,
                }
            }
        }
    }

    /// Arc length, speed and acceleration `tau` seconds after the start.
    fn at(&self, tau: f64) -> (f64, f64, f64) {
        if tau <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if tau >= self.total_time {
            return (self.length, 0.0, 0.0);
        }
        let a = self.accel;
        if tau < self.ramp_time {
            return (0.5 * a * tau * tau, a * tau, a);
        }
        let remaining = self.total_time - tau;
        if remaining < self.ramp_time {
            return (self.length - 0.5 * a * remaining * remaining, a * remaining, -a);
        }
        (
            (self.ramp_length + self.peak * (tau - self.ramp_time)).min(self.length),
            self.peak,
            0.0,
        )
    }
}

impl PathReference {
    /// A reference along `poses` at `speed` m/s, leaving the first pose at
    /// `start_time` seconds.
    ///
    /// # Errors
    /// [`ControlError::TooShort`] for fewer than two poses,
    /// [`ControlError::NonFinite`] naming `poses` for a non-finite pose,
    /// [`ControlError::ZeroLengthPath`] when all poses share one position,
    /// [`ControlError::NonFinite`]/[`ControlError::NotPositive`] naming
    /// `speed`, [`ControlError::NonFinite`] naming `start_time`.
    pub fn new(poses: &[Pose2], speed: f64, start_time: f64) -> Result<Self, ControlError> {
        if poses.len() < 2 {
            return Err(ControlError::TooShort {
                name: "poses",
                min: 2,
                got: poses.len(),
            });
        }
        if let Some(bad) = poses.iter().find(|p| !p.is_finite()) {
            let value = [bad.x, bad.y, bad.theta]
                .into_iter()
                .find(|v| !v.is_finite())
                .unwrap_or(f64::NAN);
            return Err(ControlError::NonFinite { name: "poses", value });
        }
        positive("speed", speed, "pass the nominal speed along the path in m/s, e.g. 0.2")?;
        finite("start_time", start_time)?;
        let mut kept: Vec<Pose2> = Vec::with_capacity(poses.len());
        for p in poses {
            match kept.last() {
                Some(q) if q.x == p.x && q.y == p.y => {
                    // Merge: keep the later heading so a final alignment survives.
                    if let Some(last) = kept.last_mut() {
                        last.theta = p.theta;
                    }
                }
                _ => kept.push(*p),
            }
        }
        if kept.len() < 2 {
            return Err(ControlError::ZeroLengthPath {
                x: poses[0].x,
                y: poses[0].y,
            });
        }
        let mut cumulative = Vec::with_capacity(kept.len());
        let mut segments = Vec::with_capacity(kept.len() - 1);
        let mut s = 0.0;
        cumulative.push(0.0);
        for w in kept.windows(2) {
            let (a, b) = (w[0], w[1]);
            s += a.distance(&b);
            cumulative.push(s);
            let tangent = (b.y - a.y).atan2(b.x - a.x);
            // Forward when the travel direction agrees with the headings on average.
            let agreement = (tangent - a.theta).cos() + (tangent - b.theta).cos();
            segments.push(Segment {
                theta0: a.theta,
                dtheta: normalize_angle(b.theta - a.theta),
                tangent,
                sign: if agreement >= 0.0 { 1.0 } else { -1.0 },
            });
        }
        let profile = Profile::new(s, speed, None);
        Ok(Self {
            points: kept.iter().map(|p| (p.x, p.y)).collect(),
            cumulative,
            segments,
            tangent: false,
            speed,
            acceleration: None,
            start_time,
            profile,
        })
    }

    /// Accelerates from rest at `acceleration` m/s² up to the nominal speed
    /// and brakes to rest at the end (a trapezoidal profile; triangular when
    /// the path is too short to reach the nominal speed).
    ///
    /// # Errors
    /// [`ControlError::NonFinite`]/[`ControlError::NotPositive`] naming `acceleration`.
    pub fn with_acceleration(mut self, acceleration: f64) -> Result<Self, ControlError> {
        positive(
            "acceleration",
            acceleration,
            "pass the largest acceleration in m/s², e.g. 0.5",
        )?;
        self.acceleration = Some(acceleration);
        self.profile = Profile::new(self.profile.length, self.speed, self.acceleration);
        Ok(self)
    }

    /// Uses each segment's direction of travel as the heading (always
    /// driving forwards), ignoring the poses' headings.
    #[must_use]
    pub fn with_tangent_headings(mut self) -> Self {
        self.tangent = true;
        self
    }

    /// Total arc length of the polyline, metres.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.profile.length
    }

    /// Time from start to end, seconds.
    #[must_use]
    pub fn travel_time(&self) -> f64 {
        self.profile.total_time
    }

    /// The time at which the reference reaches the last pose.
    #[must_use]
    pub fn end_time(&self) -> f64 {
        self.start_time + self.profile.total_time
    }
}

impl Reference for PathReference {
    fn sample(&self, t: f64) -> ReferenceSample {
        let (s, sd, sdd) = self.profile.at(t - self.start_time);
        // Segment i spans cumulative[i]..cumulative[i + 1].
        let last = self.segments.len() - 1;
        let i = self.cumulative.partition_point(|&c| c <= s).saturating_sub(1).min(last);
        let len = self.cumulative[i + 1] - self.cumulative[i];
        let lambda = ((s - self.cumulative[i]) / len).clamp(0.0, 1.0);
        let (ax, ay) = self.points[i];
        let (bx, by) = self.points[i + 1];
        let seg = self.segments[i];
        let (theta, sign, dtheta_ds) = if self.tangent {
            (seg.tangent, 1.0, 0.0)
        } else {
            (seg.theta0 + lambda * seg.dtheta, seg.sign, seg.dtheta / len)
        };
        ReferenceSample {
            pose: Pose2::new(ax + lambda * (bx - ax), ay + lambda * (by - ay), theta),
            v: sign * sd,
            omega: dtheta_ds * sd,
            accel: sign * sdd,
            alpha: dtheta_ds * sdd,
        }
    }

    fn duration(&self) -> Option<f64> {
        Some(self.profile.total_time)
    }

    fn start_time(&self) -> f64 {
        self.start_time
    }
}
