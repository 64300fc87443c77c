//! The timed path of a SIPP plan: the start stub, the turns, waits and
//! moves of the search's chain, and the finish at the goal.

use ddmr_kinematics::{Direction, Path, Pose2, angle_diff};
use ddmr_occupancy_grid::{PlanError, PlanRequest, Point};
use ddmr_search::Node;

use super::lattice::Lattice;
use super::search::{FREE_HEADING, State};

/// The poses and times of a path under construction.
pub(super) struct Timed {
    poses: Vec<Pose2>,
    times: Vec<f64>,
}

impl Timed {
    /// A path at `pose` at time `t`.
    pub(super) fn new(pose: Pose2, t: f64, capacity: usize) -> Self {
        let mut poses = Vec::with_capacity(capacity);
        let mut times = Vec::with_capacity(capacity);
        poses.push(pose);
        times.push(t);
        Self { poses, times }
    }

    /// The last pose and its time.
    pub(super) fn end(&self) -> (Pose2, f64) {
        // Never empty: `new` pushes one pose.
        (self.poses[self.poses.len() - 1], self.times[self.times.len() - 1])
    }

    /// Appends `pose` at `t` (never before the last time); nothing when
    /// the last pose is the same at the same time.
    fn push(&mut self, pose: Pose2, t: f64) {
        let (last, at) = self.end();
        let t = t.max(at);
        if last == pose && t == at {
            return;
        }
        self.poses.push(pose);
        self.times.push(t);
    }

    /// Turns in place to `theta` at `rate`; nothing when already there.
    pub(super) fn turn_to(&mut self, theta: f64, rate: f64) {
        let (p, t) = self.end();
        let dt = angle_diff(theta, p.theta).abs() / rate;
        if dt > 0.0 {
            self.push(Pose2::new(p.x, p.y, theta), t + dt);
        }
    }

    /// Turns to face `to` and drives there straight at `speed`; nothing
    /// when already there.
    pub(super) fn drive_to(&mut self, to: Point, speed: f64, rate: f64) {
        let (p, _) = self.end();
        let d = to - p.position();
        let len = d.norm();
        if len == 0.0 {
            return;
        }
        self.turn_to(libm::atan2(d.y, d.x), rate);
        let (p, t) = self.end();
        self.push(Pose2::new(to.x, to.y, p.theta), t + len / speed);
    }

    /// Appends the chain of search states after the start state: for each,
    /// the turn in the previous cell (at the start point `start` for the
    /// start state, at the cell's centre for every other), the wait there
    /// and the move to the centre of the state's cell.
    pub(super) fn follow(&mut self, lattice: &Lattice, start: Point, chain: &[&Node<State>]) {
        for w in chain.windows(2) {
            let (from, to) = (w[0].state(), w[1].state());
            let theta = to.theta;
            let a = if from.heading == FREE_HEADING {
                start
            } else {
                lattice.centre(from.cell)
            };
            let c = lattice.centre(to.cell);
            self.push(Pose2::new(a.x, a.y, theta), to.turned);
            self.push(Pose2::new(a.x, a.y, theta), to.depart);
            self.push(Pose2::new(c.x, c.y, theta), to.t);
        }
    }

    /// The path, with the interior poses of straight runs dropped (a pose
    /// between two moves of the same heading, neither a wait nor a turn:
    /// the speed is the same on both, so the timing does not change).
    pub(super) fn into_path(self) -> Result<Path, PlanError> {
        let Self { poses, times } = self;
        let mut keep_p: Vec<Pose2> = Vec::with_capacity(poses.len());
        let mut keep_t: Vec<f64> = Vec::with_capacity(times.len());
        for i in 0..poses.len() {
            let interior = i > 0 && i + 1 < poses.len() && !keep_p.is_empty() && {
                let (a, b, c) = (keep_p[keep_p.len() - 1], poses[i], poses[i + 1]);
                let (u, v) = (b.position() - a.position(), c.position() - b.position());
                a.theta == b.theta
                    && b.theta == c.theta
                    && u.norm() > 0.0
                    && v.norm() > 0.0
                    && u.x * v.y - u.y * v.x == 0.0
                    && u.dot(&v) > 0.0
            };
            if !interior {
                keep_p.push(poses[i]);
                keep_t.push(times[i]);
            }
        }
        let directions = vec![Direction::Forward; keep_p.len() - 1];
        Ok(Path::new(keep_p, directions, keep_t)?)
    }
}

/// The finish after the last search state: to the goal itself when the
/// cell's centre is outside the tolerance, then to the goal heading when
/// the request has a heading tolerance the last pose misses. Both happen
/// in the last cell's final interval, safe until the horizon and after.
pub(super) fn finish(timed: &mut Timed, request: &PlanRequest<'_>, rate: f64) {
    let goal = request.goal_point();
    let (p, _) = timed.end();
    if (p.position() - goal).norm() > request.goal_tolerance {
        timed.drive_to(goal, request.nominal_speed, rate);
    }
    if let Some(h) = request.goal_heading_tolerance {
        let (p, _) = timed.end();
        if angle_diff(p.theta, request.goal.theta).abs() > h {
            timed.turn_to(request.goal.theta, rate);
        }
    }
}
