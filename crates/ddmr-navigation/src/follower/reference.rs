//! [`ReferenceFollower`]: a pid-control controller tracking the plan's
//! time-parameterised reference, front or back first.

use core::f64::consts::{FRAC_PI_2, PI};

use ddmr_kinematics::{DiffDrive, Pose2, Twist};
use ddmr_pid_control::{AntiWindup, Controller, ReferenceSample, TrackingController, TrackingGains};

use super::Follower;
use crate::error::{NavError, non_negative};
use crate::tracked::TrackedPath;

/// The default follower: a pid-control [`Controller`] tracking the
/// time-parameterised reference of the plan ([`TrackedPath::sample`]).
///
/// With the paper's [`TrackingController`] (section V.A, eq. 11 to 17) the
/// robot chases the reference point, which moves along the planned path at
/// the nominal speed and so is where the planner assumed the robot would be
/// when it checked the moving obstacles. Any other controller (e.g.
/// pid-control's `Kanayama`) plugs in through [`ReferenceFollower::new`].
/// Across replans the controller keeps its state (the integrators hold the
/// cruise speed), and the new reference is shifted ahead in time by the
/// distance the robot trailed the old one (at most one second): a new plan
/// starts at the robot's pose, and restarting the reference there would
/// make the distance loop brake at every replan. The controller is reset at
/// the start of a run.
///
/// At the end of the plan, and while a plan that waits
/// ([`TrackedPath::is_waiting`]) holds its reference at a point: once the
/// reference has stopped there and the robot is within the stop distance of
/// it, the follower stops the robot and resets the controller. (Without this, the paper's controller
/// with an integral term orbits a stationary point: the integrator holds a
/// cruise speed while the heading loop keeps turning towards the point.)
/// On a plan on its own times ([`TrackedPath::is_timed`]: straight drives,
/// turns in place and waits), a reference more than 90 degrees off the
/// robot's heading and beyond the stop distance (a corner overshot, or the
/// plan after an evasion) makes the follower turn toward it on the spot
/// (at [`ReferenceFollower::TURN_GAIN`] times the heading error) instead of
/// driving on along an arc that the plan never checked.
///
/// On a reverse segment of the plan (a Reeds-Shepp cusp of Hybrid A*, the
/// reference's signed speed below zero) the robot chases the reference with
/// its back: the controller sees the robot and the reference turned by
/// half a turn and the reference's speed negated, and its linear command
/// is negated back (the turn rate is the same in both frames). The back
/// leads only while the reference is behind the robot, so at a cusp the
/// robot drives on, front first, until the reference has come back past
/// it; after a reverse segment the back leads until the reference is in
/// front again. The controller is reset whenever the leading end changes
/// (the heading error jumps there). A plan with no reverse segment is
/// followed front first throughout, as before.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFollower<C = TrackingController> {
    controller: C,
    lead_time: f64,
    stop_distance: f64,
    /// Time shift of the current reference, seconds.
    shift: f64,
    /// The last reference position commanded.
    last_reference: Option<(f64, f64)>,
    /// Whether the back leads (the last command reversed).
    reversing: bool,
}

impl ReferenceFollower<TrackingController> {
    /// Gains `[kp1, ki1, kd1, kp2, ki2, kd2]` of [`ReferenceFollower::paper`].
    ///
    /// The paper tunes its gains for a 0.1 m/s circle and a step (Tables
    /// III, VI, VIII, e.g. HBPO `[73.0, 24.0, 0, 45.6, 0, 100]`); with
    /// `kd2 = 100` the heading loop spikes whenever the line of sight jumps,
    /// which happens at every vertex of a planned polyline. These are our
    /// own, for a 1 m/s reference along planned paths: the distance loop
    /// is a critically damped PI (`s² + kp1 s + ki1`, natural frequency
    /// 3 rad/s), so a reference that starts moving at 1 m/s is trailed by
    /// at most `1/(3e)` = 0.12 m beyond `d_o` (error `t e^(-3t)`), then by
    /// `d_o`; the heading loop is a proportional loop fast enough for the
    /// polyline's corners (deviation below 0.13 m at a right angle at 1 m/s).
    pub const DEFAULT_GAINS: [f64; 6] = [6.0, 9.0, 0.0, 10.0, 0.0, 0.0];

    /// The paper's two-loop PID tracker with [`ReferenceFollower::DEFAULT_GAINS`],
    /// the default stand-off `d_o`, clamping anti-windup, and `drive`'s
    /// wheel limit.
    ///
    /// # Errors
    /// Those of [`TrackingController::with_anti_windup`] (none for these gains).
    pub fn paper(drive: DiffDrive) -> Result<Self, NavError> {
        Self::paper_with_gains(drive, TrackingGains::from(Self::DEFAULT_GAINS))
    }

    /// The paper's tracker with other gains (e.g. one of the paper's tables).
    ///
    /// # Errors
    /// [`NavError::Control`] for a non-finite gain.
    pub fn paper_with_gains(drive: DiffDrive, gains: TrackingGains) -> Result<Self, NavError> {
        let controller = TrackingController::new(gains)?
            .with_drive(drive)
            .with_anti_windup(AntiWindup::Clamping)?;
        Ok(Self::new(controller))
    }
}

impl<C: Controller> ReferenceFollower<C> {
    /// `controller` tracking the plan's reference.
    pub fn new(controller: C) -> Self {
        Self {
            controller,
            lead_time: 0.0,
            stop_distance: Self::DEFAULT_STOP_DISTANCE,
            shift: 0.0,
            last_reference: None,
            reversing: false,
        }
    }

    /// Longest time shift of a new reference, seconds.
    pub const MAX_SHIFT: f64 = 1.0;

    /// Gain of the pull toward a held pose's heading while the plan waits
    /// or turns in place, 1/s.
    pub const TURN_GAIN: f64 = 2.0;

    /// Default stop distance at the end of the plan, metres (twice the
    /// default stand-off `d_o`).
    pub const DEFAULT_STOP_DISTANCE: f64 = 0.1;

    /// Sets the stop distance at the end of the plan, metres (default 0.1;
    /// 0 never stops).
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// negative or non-finite distance.
    pub fn with_stop_distance(mut self, distance: f64) -> Result<Self, NavError> {
        self.stop_distance = non_negative(
            "stop_distance",
            distance,
            "the stop distance must be zero or positive (metres), e.g. 0.1",
        )?;
        Ok(self)
    }

    /// The stop distance at the end of the plan, metres.
    pub fn stop_distance(&self) -> f64 {
        self.stop_distance
    }

    /// Samples the reference `lead` seconds ahead of the simulation time
    /// (default 0), to offset the controller's lag.
    ///
    /// # Errors
    /// [`NavError::Param`] for a
    /// negative or non-finite lead.
    pub fn with_lead_time(mut self, lead: f64) -> Result<Self, NavError> {
        self.lead_time = non_negative("lead_time", lead, "the lead time must be zero or positive (seconds)")?;
        Ok(self)
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The lead time, seconds.
    pub fn lead_time(&self) -> f64 {
        self.lead_time
    }
}

impl<C: Controller> Follower for ReferenceFollower<C> {
    fn command(&mut self, path: &TrackedPath, pose: &Pose2, t: f64, dt: f64) -> Twist {
        let t = t + self.shift;
        if path.is_waiting(t) {
            let r = path.sample(t);
            let held = r.pose;
            if libm::hypot(held.x - pose.x, held.y - pose.y) < self.stop_distance {
                // At the held point: turn in place with the plan (its turn
                // rate, plus a pull toward its heading), or stand still.
                self.controller.reset();
                self.last_reference = None;
                let error = ddmr_kinematics::angle_diff(held.theta, pose.theta);
                return Twist::new(0.0, r.omega + Self::TURN_GAIN * error);
            }
        }
        if t >= path.end_time() {
            let end = path.end();
            if libm::hypot(end.x - pose.x, end.y - pose.y) < self.stop_distance {
                self.controller.reset();
                self.last_reference = None;
                return Twist::new(0.0, 0.0);
            }
        }
        let r = path.sample(t + self.lead_time);
        self.last_reference = Some((r.pose.x, r.pose.y));
        let reverse = self.leads_with_back(pose, &r);
        if reverse != self.reversing {
            self.controller.reset();
            self.reversing = reverse;
        }
        // The frame the controller sees: the robot's leading end forward.
        let (pose, r) = if reverse {
            (
                flipped(pose),
                ReferenceSample {
                    pose: flipped(&r.pose),
                    v: -r.v,
                    accel: -r.accel,
                    ..r
                },
            )
        } else {
            (*pose, r)
        };
        let sign = if reverse { -1.0 } else { 1.0 };
        if path.is_timed() {
            // A plan of turns in place and straight drives: with the
            // reference behind the leading end (past a corner it overshot,
            // or after an evasion), turn toward it on the spot rather than
            // drive on in an arc that the plan never checked.
            let (dx, dy) = (r.pose.x - pose.x, r.pose.y - pose.y);
            let error = ddmr_kinematics::angle_diff(libm::atan2(dy, dx), pose.theta);
            if error.abs() > FRAC_PI_2 && libm::hypot(dx, dy) >= self.stop_distance {
                self.controller.reset();
                return Twist::new(0.0, Self::TURN_GAIN * error);
            }
        }
        let command = self.controller.command(&pose, &r, dt);
        Twist::new(sign * command.v, command.omega)
    }

    fn new_path(&mut self, path: &TrackedPath, pose: &Pose2, _t: f64) {
        // A plan on its own times (waits, turns in place) is kept on them.
        self.shift = match self.last_reference {
            Some(_) if path.is_timed() => 0.0,
            Some((x, y)) => (libm::hypot(x - pose.x, y - pose.y) / path.speed()).min(Self::MAX_SHIFT),
            None => 0.0,
        };
    }

    fn reset(&mut self) {
        self.controller.reset();
        self.shift = 0.0;
        self.last_reference = None;
        self.reversing = false;
    }

    fn name(&self) -> &str {
        "pid-reference"
    }
}

impl<C: Controller> ReferenceFollower<C> {
    /// Whether the robot at `pose` chases the reference `r` with its back:
    /// while `r` moves in reverse, or after a reverse segment until it is
    /// in front again (at rest, a robot that was reversing goes on doing
    /// so), and only while `r` lies behind the robot.
    fn leads_with_back(&self, pose: &Pose2, r: &ReferenceSample) -> bool {
        let (s, c) = libm::sincos(pose.theta);
        let ahead = c * (r.pose.x - pose.x) + s * (r.pose.y - pose.y);
        (r.v < 0.0 || self.reversing) && ahead < 0.0
    }
}

/// `pose` turned by half a turn: the frame in which the back leads.
fn flipped(pose: &Pose2) -> Pose2 {
    Pose2::new(pose.x, pose.y, pose.theta + PI)
}
