//! Path followers: the [`Follower`] trait, the default time-parameterised
//! PID tracker and a pure-pursuit follower.

use core::f64::consts::{FRAC_PI_2, PI};

use ddmr_kinematics::{DiffDrive, Pose2, Twist};
use ddmr_occupancy_grid::{Direction, MovingObstacle, Point, World};
use ddmr_pid_control::{AntiWindup, Controller, ReferenceSample, TrackingController, TrackingGains};

use crate::error::{NavError, non_negative, positive};
use crate::tracked::TrackedPath;

/// What the navigator knows at one step, for a follower that looks beyond
/// the plan ([`Follower::command_with`]).
#[derive(Debug, Clone, Copy)]
pub struct FollowContext<'a> {
    /// The plan being followed.
    pub path: &'a TrackedPath,
    /// The robot's pose.
    pub pose: &'a Pose2,
    /// The twist applied during the previous step (zero at the start).
    pub twist: Twist,
    /// Simulated time, seconds.
    pub t: f64,
    /// The simulation step, seconds.
    pub dt: f64,
    /// The static map with the true robot radius and no moving obstacle:
    /// its distance field ([`World::distance_field`]) and cost layer
    /// ([`World::costmap`]).
    pub map: &'a World,
    /// The moving obstacles as the navigator predicts them from `t` (its
    /// planning prediction, [`NavConfig::prediction`](crate::NavConfig::prediction)), to be queried at
    /// times `>= t`; empty unless the follower asks for them
    /// ([`Follower::sees_obstacles`]).
    pub obstacles: &'a [MovingObstacle],
    /// Where the navigator predicts the goal now.
    pub goal: Point,
}

/// Turns the current plan and the robot's pose into a body twist, once per
/// simulation step.
///
/// One required method, [`Follower::command`]; the navigator calls
/// [`Follower::command_with`], which by default calls it with the
/// context's plan, pose and times, so a follower that only needs those
/// implements `command` alone. The navigator calls [`Follower::reset`] at the
/// start of every run and [`Follower::new_path`] after every successful
/// plan (the default implementations do nothing). The navigator applies
/// the drive's wheel limit to the returned twist and replaces non-finite
/// components by zero.
pub trait Follower {
    /// The twist to apply from time `t` for `dt` seconds.
    fn command(&mut self, path: &TrackedPath, pose: &Pose2, t: f64, dt: f64) -> Twist;

    /// The twist to apply from `ctx.t` for `ctx.dt` seconds, seeing what
    /// the navigator knows (the map, the predicted obstacles, the goal).
    /// By default [`Follower::command`] of the context's plan, pose and times.
    fn command_with(&mut self, ctx: &FollowContext<'_>) -> Twist {
        self.command(ctx.path, ctx.pose, ctx.t, ctx.dt)
    }

    /// Whether [`Follower::command_with`] reads the predicted moving
    /// obstacles (default false: the navigator then passes none and skips
    /// predicting them every step).
    fn sees_obstacles(&self) -> bool {
        false
    }

    /// Whether the call of [`Follower::command_with`] at time `t` reads the
    /// predicted moving obstacles (default [`Follower::sees_obstacles`]); a
    /// follower that reads them only now and then saves the navigator the
    /// prediction in between.
    fn needs_obstacles_at(&self, t: f64) -> bool {
        let _ = t;
        self.sees_obstacles()
    }

    /// A new plan replaces the current one at time `t`.
    fn new_path(&mut self, path: &TrackedPath, pose: &Pose2, t: f64) {
        let _ = (path, pose, t);
    }

    /// Forgets all internal state (called at the start of a run).
    fn reset(&mut self) {}

    /// A short name for tables and plots.
    fn name(&self) -> &str {
        "follower"
    }
}

impl<F: Follower + ?Sized> Follower for Box<F> {
    fn command(&mut self, path: &TrackedPath, pose: &Pose2, t: f64, dt: f64) -> Twist {
        (**self).command(path, pose, t, dt)
    }
    fn command_with(&mut self, ctx: &FollowContext<'_>) -> Twist {
        (**self).command_with(ctx)
    }
    fn sees_obstacles(&self) -> bool {
        (**self).sees_obstacles()
    }
    fn needs_obstacles_at(&self, t: f64) -> bool {
        (**self).needs_obstacles_at(t)
    }
    fn new_path(&mut self, path: &TrackedPath, pose: &Pose2, t: f64) {
        (**self).new_path(path, pose, t);
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn name(&self) -> &str {
        (**self).name()
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ddmr_kinematics::Plant;
    use ddmr_kinematics::validate::{Expected, ParamError};
    use ddmr_occupancy_grid::{Path, Point};

    fn straight(len: f64) -> TrackedPath {
        TrackedPath::new(
            Path::from_points(&[Point::new(0.0, 0.0), Point::new(len, 0.0)], 0.0, 1.0).unwrap(),
            1.0,
        )
        .unwrap()
    }

    #[test]
    fn pure_pursuit_curvature_is_the_arc_through_the_target() {
        // Robot 0.3 m left of a straight path along x, facing +x: the target
        // is at (0.4, -0.3) in the robot frame (d = 0.5), curvature 2 y / d².
        let path = straight(10.0);
        let mut pp = PurePursuit::new(0.4, DiffDrive::default()).unwrap();
        let tw = pp.command(&path, &Pose2::new(0.0, 0.3, 0.0), 0.0, 0.01);
        assert_abs_diff_eq!(tw.v, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(tw.omega, 2.0 * -0.3 / 0.25, epsilon = 1e-12);
    }

    #[test]
    fn pure_pursuit_turns_on_the_spot_when_the_target_is_behind() {
        let path = straight(10.0);
        let mut pp = PurePursuit::new(0.5, DiffDrive::default()).unwrap();
        let tw = pp.command(&path, &Pose2::new(0.0, 0.0, PI - 0.1), 0.0, 0.01);
        assert_eq!(tw.v, 0.0);
        assert!(tw.omega < 0.0, "{tw:?}"); // the target is to the right
    }

    #[test]
    fn pure_pursuit_reverses_on_reverse_segments() {
        let poses = vec![Pose2::new(2.0, 0.0, 0.0), Pose2::new(0.0, 0.0, 0.0)];
        let path = TrackedPath::new(Path::timed(poses, vec![Direction::Reverse], 0.0, 1.0).unwrap(), 1.0).unwrap();
        let mut pp = PurePursuit::new(0.5, DiffDrive::default()).unwrap();
        let tw = pp.command(&path, &Pose2::new(2.0, 0.0, 0.0), 0.0, 0.01);
        assert!(tw.v < 0.0 && tw.omega.abs() < 1e-12, "{tw:?}");
    }

    /// A plan with two cusps along a line, the robot facing -x throughout
    /// (back 1 m in reverse, 2 m forward, 1 m in reverse): the PID follower
    /// drives each leg with the end the plan leads with, so it never turns
    /// round (a follower that chases with its front turns half a turn at
    /// the start and at each cusp), reaches both cusps and stops at the end.
    #[test]
    fn reference_follower_reverses_on_reverse_segments() {
        let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
        let poses = [
            (0.0, Direction::Reverse),
            (1.0, Direction::Forward),
            (-1.0, Direction::Reverse),
            (0.0, Direction::Forward),
        ]
        .map(|(x, d)| (Pose2::new(x, 0.0, PI), d));
        let path = Path::timed(
            poses.iter().map(|p| p.0).collect(),
            poses[..3].iter().map(|p| p.1).collect(),
            0.0,
            0.5,
        )
        .unwrap();
        let path = TrackedPath::new(path, 0.5).unwrap();
        assert!(!path.is_timed());
        let mut f = ReferenceFollower::paper(drive).unwrap();
        f.reset();
        let mut pose = Pose2::new(0.0, 0.0, PI);
        f.new_path(&path, &pose, 0.0);
        let dt = 0.01;
        let (mut turn, mut lo, mut hi) = (0.0_f64, 0.0_f64, 0.0_f64);
        for k in 0..1500 {
            let tw = f.command(&path, &pose, f64::from(k) * dt, dt);
            pose = drive.step(&pose, &tw, dt);
            turn = turn.max(ddmr_kinematics::angle_diff(pose.theta, PI).abs());
            (lo, hi) = (lo.min(pose.x), hi.max(pose.x));
        }
        assert!(turn < 0.2, "turned {turn} rad off -x");
        assert!(hi > 0.85 && lo < -0.85, "reached x in [{lo}, {hi}]");
        assert!(libm::hypot(pose.x, pose.y) < 0.1, "ended at {pose:?}");
        let tw = f.command(&path, &pose, 15.0, dt);
        assert_eq!((tw.v, tw.omega), (0.0, 0.0));
    }

    #[test]
    fn followers_converge_on_a_straight_path() {
        let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
        let path = straight(20.0);
        let mut followers: Vec<Box<dyn Follower>> = vec![
            Box::new(ReferenceFollower::paper(drive).unwrap()),
            Box::new(PurePursuit::new(0.5, drive).unwrap()),
        ];
        for f in &mut followers {
            f.reset();
            let mut pose = Pose2::new(0.0, 0.2, 0.3);
            f.new_path(&path, &pose, 0.0);
            let dt = 0.01;
            for k in 0..2500 {
                let tw = f.command(&path, &pose, f64::from(k) * dt, dt);
                pose = drive.step(&pose, &tw, dt);
            }
            // At rest near the end of the path.
            assert!(pose.y.abs() < 0.01, "{}: {pose:?}", f.name());
            assert!((pose.x - 20.0).abs() < 0.1, "{}: {pose:?}", f.name());
            let tw = f.command(&path, &pose, 25.0, dt);
            assert_eq!((tw.v, tw.omega), (0.0, 0.0), "{}", f.name());
        }
    }

    /// The distance loop of the default gains: a robot aligned with a
    /// straight reference that starts at 1 m/s trails it by `d_o + t e^(-3t)`
    /// (the critically damped PI), at most `d_o + 1/(3e)`, then by `d_o`.
    #[test]
    fn default_gains_lag_and_corner_deviation() {
        let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
        let path = straight(30.0);
        let mut f = ReferenceFollower::paper(drive).unwrap();
        // Start at the stand-off behind the reference, where e_d = 0.
        let mut pose = Pose2::new(-ddmr_pid_control::DEFAULT_STANDOFF, 0.0, 0.0);
        let dt = 0.001;
        let mut worst: f64 = 0.0;
        for k in 0..10_000 {
            let t = f64::from(k) * dt;
            pose = drive.step(&pose, &f.command(&path, &pose, t, dt), dt);
            let lag = path.sample(t + dt).pose.x - pose.x - ddmr_pid_control::DEFAULT_STANDOFF;
            let ideal = (t + dt) * libm::exp(-3.0 * (t + dt));
            assert!((lag - ideal).abs() < 0.005, "t = {t}: lag {lag}, PI model {ideal}");
            worst = worst.max(lag);
        }
        assert_abs_diff_eq!(worst, 1.0 / (3.0 * core::f64::consts::E), epsilon = 0.003);
        // A right-angle corner at 1 m/s: the robot cuts it by less than 0.13 m.
        let pts = [Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(10.0, 10.0)];
        let path = TrackedPath::new(Path::from_points(&pts, 0.0, 1.0).unwrap(), 1.0).unwrap();
        f.reset();
        let mut pose = Pose2::new(0.0, 0.0, 0.0);
        let mut deviation: f64 = 0.0;
        for k in 0..2500 {
            let t = f64::from(k) * 0.01;
            pose = drive.step(&pose, &f.command(&path, &pose, t, 0.01), 0.01);
            let here = Point::new(pose.x, pose.y);
            let s = path.project(here, 0.0, path.length());
            deviation = deviation.max((path.point_at(s) - here).norm());
        }
        assert!(deviation < 0.13 && deviation > 0.01, "{deviation}");
    }

    #[test]
    fn validation() {
        let d = DiffDrive::default();
        assert!(matches!(
            PurePursuit::new(0.0, d),
            Err(NavError::Param(ParamError { name: "lookahead", .. }))
        ));
        assert!(matches!(
            PurePursuit::new(0.5, d).unwrap().with_speed(f64::NAN),
            Err(NavError::Param(ParamError {
                name: "speed",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            PurePursuit::new(0.5, d).unwrap().with_turn_rate(-1.0),
            Err(NavError::Param(ParamError { name: "turn_rate", .. }))
        ));
        assert!(matches!(
            ReferenceFollower::paper(d).unwrap().with_lead_time(-1.0),
            Err(NavError::Param(ParamError { name: "lead_time", .. }))
        ));
        assert!(matches!(
            ReferenceFollower::paper_with_gains(d, TrackingGains::from([f64::NAN; 6])),
            Err(NavError::Control(_))
        ));
    }
}
