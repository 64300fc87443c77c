//! [`PurePursuit`]: steering along the arc through a look-ahead point.

use core::f64::consts::PI;

use ddmr_kinematics::{DiffDrive, Pose2, Twist};
use ddmr_occupancy_grid::Direction;

use super::Follower;
use crate::error::{NavError, positive};
use crate::tracked::TrackedPath;

/// Pure pursuit (Coulter, "Implementation of the Pure Pursuit Path
/// Tracking Algorithm", CMU-RI-TR-92-01, 1992): steer along the arc through
/// the point of the path one look-ahead distance beyond the robot's
/// projection onto it, at a constant speed.
///
/// It follows the geometry only and ignores the plan's timing, so it does
/// not keep the schedule the planner checked against moving obstacles
/// (the navigator's predicted-collision trigger covers that), except that
/// it stops while the plan's time says wait ([`TrackedPath::is_waiting`]). On a reverse
/// segment it pursues with the robot's back. When the look-ahead point is
/// behind the driving direction it turns on the spot. It slows down
/// linearly over the last look-ahead distance and stops within 1 cm of the
/// path's end.
#[derive(Debug, Clone, PartialEq)]
pub struct PurePursuit {
    lookahead: f64,
    speed: Option<f64>,
    turn_rate: f64,
    drive: DiffDrive,
    progress: f64,
}

impl PurePursuit {
    /// Default look-ahead distance, metres.
    pub const DEFAULT_LOOKAHEAD: f64 = 0.5;
    /// Default rate of a turn on the spot, rad/s.
    pub const DEFAULT_TURN_RATE: f64 = 2.0;
    /// Distance to the path's end below which the follower stops, metres.
    pub const STOP_DISTANCE: f64 = 0.01;

    /// Pure pursuit with `lookahead` metres, the path's own speed, and
    /// `drive`'s wheel limit.
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// look-ahead that is not positive and finite.
    pub fn new(lookahead: f64, drive: DiffDrive) -> Result<Self, NavError> {
        Ok(Self {
            lookahead: positive(
                "lookahead",
                lookahead,
                "the look-ahead distance must be greater than zero (metres), e.g. 0.5",
            )?,
            speed: None,
            turn_rate: Self::DEFAULT_TURN_RATE,
            drive,
            progress: 0.0,
        })
    }

    /// Drives at `speed` m/s instead of the path's nominal speed.
    ///
    /// # Errors
    /// [`NavError::Param`] for a speed
    /// that is not positive and finite.
    pub fn with_speed(mut self, speed: f64) -> Result<Self, NavError> {
        self.speed = Some(positive(
            "speed",
            speed,
            "the pursuit speed must be greater than zero (m/s)",
        )?);
        Ok(self)
    }

    /// The rate of a turn on the spot, rad/s (default 2).
    ///
    /// # Errors
    /// [`NavError::Param`] for a rate
    /// that is not positive and finite.
    pub fn with_turn_rate(mut self, rate: f64) -> Result<Self, NavError> {
        self.turn_rate = positive("turn_rate", rate, "the turn rate must be greater than zero (rad/s)")?;
        Ok(self)
    }

    /// The look-ahead distance, metres.
    pub fn lookahead(&self) -> f64 {
        self.lookahead
    }

    /// Arc length of the robot's last projection onto the path, metres.
    pub fn progress(&self) -> f64 {
        self.progress
    }
}

impl Follower for PurePursuit {
    fn command(&mut self, path: &TrackedPath, pose: &Pose2, t: f64, dt: f64) -> Twist {
        if path.is_waiting(t) {
            return Twist::new(0.0, 0.0);
        }
        let here = ddmr_occupancy_grid::Point::new(pose.x, pose.y);
        let speed = self.speed.unwrap_or(path.speed());
        // Progress only moves forward, by at most what a fast robot could cover.
        let reach = self.progress + 2.0 * self.lookahead + 4.0 * speed * dt;
        self.progress = path.project(here, self.progress, reach).max(self.progress);
        let end = path.end();
        let to_end = (end - here).norm();
        if to_end < Self::STOP_DISTANCE && self.progress >= path.length() - self.lookahead {
            return Twist::new(0.0, 0.0);
        }
        let target = path.point_at(self.progress + self.lookahead);
        let sign = match path.direction_at(self.progress) {
            Direction::Forward => 1.0,
            Direction::Reverse => -1.0,
        };
        // Pursue with the front (forward) or with the back (reverse).
        let heading = if sign > 0.0 { pose.theta } else { pose.theta + PI };
        let (s, c) = libm::sincos(heading);
        let (dx, dy) = (target.x - here.x, target.y - here.y);
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        let d2 = lx * lx + ly * ly;
        if d2 < 1e-18 {
            return Twist::new(0.0, 0.0);
        }
        if lx < 0.0 {
            let turn = if ly >= 0.0 { self.turn_rate } else { -self.turn_rate };
            return self.drive.saturate_twist(Twist::new(0.0, turn));
        }
        let u = speed * (to_end / self.lookahead).min(1.0);
        let curvature = 2.0 * ly / d2;
        self.drive.saturate_twist(Twist::new(sign * u, curvature * u))
    }

    fn new_path(&mut self, _path: &TrackedPath, _pose: &Pose2, _t: f64) {
        self.progress = 0.0;
    }

    fn reset(&mut self) {
        self.progress = 0.0;
    }

    fn name(&self) -> &str {
        "pure-pursuit"
    }
}
