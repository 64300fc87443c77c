//! Path followers: the [`Follower`] trait, the default time-parameterised
//! PID tracker and a pure-pursuit follower.

mod pure_pursuit;
mod reference;

use ddmr_kinematics::{Pose2, Twist};
use ddmr_occupancy_grid::{MovingObstacle, Point, World};

use crate::tracked::TrackedPath;

pub use pure_pursuit::PurePursuit;
pub use reference::ReferenceFollower;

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

#[cfg(test)]
mod tests;
