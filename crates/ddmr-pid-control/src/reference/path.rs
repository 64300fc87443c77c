//! A reference along a polyline path at a speed profile.

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_kinematics::{Path, Pose2, normalize_angle};

use super::{Reference, ReferenceSample};
use crate::ControlError;
use crate::error::positive;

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
    /// The followed path with consecutive poses at one position merged.
    path: Path,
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
    /// A reference along `path` at `speed` m/s, leaving the first pose at
    /// the path's first time. Each segment is driven in the path's own
    /// [`Direction`](ddmr_kinematics::Direction) (reverse segments with
    /// negative `v`).
    ///
    /// # Errors
    /// [`ControlError::TooShort`] for a single pose,
    /// [`ControlError::ZeroLengthPath`] when all poses share one position,
    /// [`ControlError::Param`] naming `speed`.
    pub fn new(path: &Path, speed: f64) -> Result<Self, ControlError> {
        if path.len() < 2 {
            return Err(ControlError::TooShort {
                name: "poses",
                min: 2,
                got: path.len(),
            });
        }
        positive("speed", speed, "pass the nominal speed along the path in m/s, e.g. 0.2")?;
        let (poses, directions, times) = (path.poses(), path.directions(), path.times());
        let mut kept: Vec<Pose2> = Vec::with_capacity(poses.len());
        let mut kept_directions = Vec::with_capacity(directions.len());
        let mut kept_times = Vec::with_capacity(times.len());
        kept.push(poses[0]);
        kept_times.push(times[0]);
        for (i, p) in poses.iter().enumerate().skip(1) {
            let last = kept.len() - 1;
            if kept[last].x == p.x && kept[last].y == p.y {
                // Merge: keep the later heading so a final alignment survives.
                kept[last].theta = p.theta;
            } else {
                kept.push(*p);
                kept_directions.push(directions[i - 1]);
                kept_times.push(times[i]);
            }
        }
        if kept.len() < 2 {
            return Err(ControlError::ZeroLengthPath {
                x: poses[0].x,
                y: poses[0].y,
            });
        }
        let segments = kept
            .windows(2)
            .zip(&kept_directions)
            .map(|(w, d)| {
                let (a, b) = (w[0], w[1]);
                Segment {
                    theta0: a.theta,
                    dtheta: normalize_angle(b.theta - a.theta),
                    tangent: libm::atan2(b.y - a.y, b.x - a.x),
                    sign: d.sign(),
                }
            })
            .collect();
        let merged = Path::new(kept, kept_directions, kept_times)?;
        let profile = Profile::new(merged.length(), speed, None);
        finite_timing(&profile, merged.start_time(), "speed", speed)?;
        Ok(Self {
            start_time: merged.start_time(),
            path: merged,
            segments,
            tangent: false,
            speed,
            acceleration: None,
            profile,
        })
    }

    /// The followed path, with consecutive poses at one position merged (the
    /// later heading kept); its directions and times are the plan's.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Accelerates from rest at `acceleration` m/s² up to the nominal speed
    /// and brakes to rest at the end (a trapezoidal profile; triangular when
    /// the path is too short to reach the nominal speed).
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `acceleration`.
    pub fn with_acceleration(mut self, acceleration: f64) -> Result<Self, ControlError> {
        positive(
            "acceleration",
            acceleration,
            "pass the largest acceleration in m/s², e.g. 0.5",
        )?;
        let profile = Profile::new(self.profile.length, self.speed, Some(acceleration));
        finite_timing(&profile, self.start_time, "acceleration", acceleration)?;
        self.acceleration = Some(acceleration);
        self.profile = profile;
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

/// Whether `profile`'s travel time, and the end time from `start_time`,
/// are finite; the error names the parameter (`speed` or `acceleration`)
/// too small for the path's length.
fn finite_timing(profile: &Profile, start_time: f64, name: &'static str, value: f64) -> Result<(), ControlError> {
    if profile.total_time.is_finite() && (start_time + profile.total_time).is_finite() {
        return Ok(());
    }
    Err(ControlError::Param(ParamError::new(
        name,
        value,
        Expected::AtLeast {
            min: profile.length / f64::MAX,
        },
        "the path's travel time overflows: pass the speed in m/s (e.g. 0.2) and the acceleration in m/s² (e.g. 0.5)",
    )))
}

impl Reference for PathReference {
    fn sample(&self, t: f64) -> ReferenceSample {
        let (s, sd, sdd) = self.profile.at(t - self.start_time);
        let cumulative = self.path.arc_lengths();
        let i = self.path.segment_at(s);
        let len = cumulative[i + 1] - cumulative[i];
        let lambda = ((s - cumulative[i]) / len).clamp(0.0, 1.0);
        let (a, b) = (self.path.poses()[i], self.path.poses()[i + 1]);
        let (ax, ay, bx, by) = (a.x, a.y, b.x, b.y);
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
