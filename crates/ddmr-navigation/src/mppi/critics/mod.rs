//! Critics: each scores every rollout of a batch and adds to its cost.
//!
//! [`Critic`] has one required method over the whole batch, so a critic
//! can run its loops over the rollouts (the step-major layout of
//! [`RolloutStates`] puts one step of every rollout side by side). The
//! built-in critics ([`default_critics`]) are those of Nav2's MPPI
//! controller that apply to a differential-drive robot, plus one Nav2
//! cannot have: the predicted moving obstacles at each state's own time.

use ddmr_kinematics::Pose2;
use ddmr_occupancy_grid::{MovingObstacle, Point, World};
use ddmr_pid_control::rollout::RolloutStates;

use super::config::MppiConfig;

/// Most points of [`CriticData::path_window`].
pub const MAX_WINDOW_POINTS: usize = 64;

/// Spacing of [`CriticData::path_window`]'s points, metres (at least; wider
/// when the stretch needs more than [`MAX_WINDOW_POINTS`]).
pub const WINDOW_SPACING: f64 = 0.2;
use crate::tracked::TrackedPath;

mod goal;
mod motion;
mod obstacles;
mod path;

pub use goal::{GoalAngleCritic, GoalCritic};
pub use motion::{ConstraintCritic, PreferForwardCritic, TwirlingCritic};
pub use obstacles::{CostCritic, MovingObstaclesCritic, ObstaclesCritic};
pub use path::{PathAlignCritic, PathAngleCritic, PathFollowCritic};

/// What the critics see in one cycle: the batch (states and the twists
/// that produced them, step-major `[k * batch + i]`), the robot, the plan
/// and the world as the navigator predicts it.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct CriticData<'a> {
    /// The rollouts' states after each step.
    pub states: &'a RolloutStates,
    /// The sampled linear speeds, m/s (before the drive's wheel saturation).
    pub v: &'a [f64],
    /// The sampled turn rates, rad/s.
    pub omega: &'a [f64],
    /// Duration of a rollout step, seconds.
    pub model_dt: f64,
    /// Simulated time at the rollouts' start; state `k` is at `t + (k + 1) model_dt`.
    pub t: f64,
    /// The robot's pose at the start.
    pub pose: Pose2,
    /// The plan.
    pub path: &'a TrackedPath,
    /// The robot's progress along the plan (arc length of its projection), metres.
    pub progress: f64,
    /// The stretch of plan ahead of the robot the path critics measure
    /// against: points at most [`WINDOW_SPACING`] metres of arc apart (at
    /// most [`MAX_WINDOW_POINTS`]) from the robot's progress to as far as
    /// the fastest rollout could drive (the plan's end at most).
    pub path_window: &'a [Point],
    /// The arc length of each point of `path_window`, metres.
    pub window_arcs: &'a [f64],
    /// The largest arc length the path critics aim at, metres: the plan's
    /// length, or for a timed plan the next wait it has not finished
    /// ([`TrackedPath::next_wait_arc`]), so the robot does not drive past
    /// where the plan waits before the wait ends.
    pub aim_limit: f64,
    /// The index in `path_window` of the furthest point that a rollout's
    /// last state is nearest to ([`CriticData::furthest_nearest`]), where
    /// the path critics aim.
    pub furthest: usize,
    /// Each state's cell in `map`'s distance field (row-major index,
    /// `u32::MAX` outside the map; [`CriticData::fill_map_cells`]), shared
    /// by the map critics; empty without a map (the critics then look the
    /// states up themselves).
    pub map_cells: &'a [u32],
    /// The static map (distance field and cost layer); `None` when the
    /// follower was called without one ([`Follower::command`](crate::Follower::command)).
    pub map: Option<&'a World>,
    /// The predicted moving obstacles, to be queried at times `>= t`.
    pub obstacles: &'a [MovingObstacle],
    /// The goal's predicted position.
    pub goal: Point,
    /// The heading wanted at the goal (the plan's last heading), radians.
    pub goal_heading: f64,
    /// The robot's radius (true, no margin), metres.
    pub robot_radius: f64,
    /// The drive's wheel-speed limit, rad/s, and its wheel radius and track
    /// width, metres (`None` without a limit).
    pub wheels: Option<(f64, f64, f64)>,
}

impl CriticData<'_> {
    /// Rollouts in the batch.
    pub fn batch(&self) -> usize {
        self.states.batch()
    }

    /// Steps per rollout.
    pub fn steps(&self) -> usize {
        self.states.steps()
    }

    /// The window of `path` from `progress` over `span` metres of arc
    /// (see [`CriticData::path_window`]) into `points` and `arcs`.
    pub fn fill_window(path: &TrackedPath, progress: f64, span: f64, points: &mut Vec<Point>, arcs: &mut Vec<f64>) {
        points.clear();
        arcs.clear();
        let span = span.clamp(0.0, (path.length() - progress).max(0.0));
        let n = ((span / WINDOW_SPACING).ceil() as usize).clamp(1, MAX_WINDOW_POINTS - 1);
        for j in 0..=n {
            let s = progress + span * j as f64 / n as f64;
            points.push(path.point_at(s));
            arcs.push(s);
        }
    }

    /// The largest index, over the rollouts of `states`, of the point of
    /// `window` nearest to the rollout's last state (the first of equally
    /// near ones; 0 for an empty window): [`CriticData::furthest`].
    pub fn furthest_nearest(states: &RolloutStates, window: &[Point]) -> usize {
        path::furthest_nearest(states, window)
    }

    /// Each state of `states` in `map`'s distance field into `cells`
    /// ([`CriticData::map_cells`]): its row-major index, or `u32::MAX`
    /// outside the map, by the field's own arithmetic; left empty without a
    /// map or for a map of `u32::MAX` cells or more.
    pub fn fill_map_cells(states: &RolloutStates, map: Option<&World>, cells: &mut Vec<u32>) {
        obstacles::fill_map_cells(states, map, cells);
    }

    /// Whether the robot is within `d` metres of the goal.
    pub fn near_goal(&self, d: f64) -> bool {
        libm::hypot(self.pose.x - self.goal.x, self.pose.y - self.goal.y) <= d
    }
}

/// Scores a batch of rollouts: adds each rollout's cost to `costs[i]`
/// (one entry per rollout). Costs are finite and non-negative.
pub trait Critic {
    /// Adds every rollout's cost to `costs`.
    fn score(&self, data: &CriticData<'_>, costs: &mut [f64]);

    /// A short name for logs and tables.
    fn name(&self) -> &str {
        "critic"
    }
}

/// The built-in critics with `cfg`'s weights, those with weight zero left
/// out: constraint, obstacles (distance field), cost layer, moving
/// obstacles, goal, goal angle, path align, path follow, path angle,
/// prefer forward, twirling.
pub fn default_critics(cfg: &MppiConfig) -> Vec<Box<dyn Critic + Send>> {
    let mut out: Vec<Box<dyn Critic + Send>> = Vec::new();
    let mut push = |w: f64, c: Box<dyn Critic + Send>| {
        if w > 0.0 {
            out.push(c);
        }
    };
    push(
        cfg.constraint_weight(),
        Box::new(ConstraintCritic::new(cfg.constraint_weight())),
    );
    push(
        cfg.critical_weight().max(cfg.collision_cost()),
        Box::new(ObstaclesCritic::new(
            cfg.critical_weight(),
            cfg.collision_margin_distance(),
            cfg.collision_cost(),
        )),
    );
    push(
        cfg.cost_weight(),
        Box::new(CostCritic::new(cfg.cost_weight(), cfg.collision_cost())),
    );
    push(
        cfg.moving_obstacle_weight().max(cfg.collision_cost()),
        Box::new(MovingObstaclesCritic::new(
            cfg.moving_obstacle_weight(),
            cfg.moving_obstacle_margin(),
            cfg.collision_cost(),
        )),
    );
    push(
        cfg.goal_weight(),
        Box::new(GoalCritic::new(cfg.goal_weight(), cfg.threshold_to_consider())),
    );
    push(
        cfg.goal_angle_weight(),
        Box::new(GoalAngleCritic::new(
            cfg.goal_angle_weight(),
            cfg.threshold_to_consider(),
        )),
    );
    push(
        cfg.path_align_weight(),
        Box::new(PathAlignCritic::new(
            cfg.path_align_weight(),
            cfg.trajectory_point_step(),
            cfg.threshold_to_consider(),
        )),
    );
    push(
        cfg.path_follow_weight(),
        Box::new(PathFollowCritic::new(
            cfg.path_follow_weight(),
            cfg.offset_from_furthest(),
            cfg.threshold_to_consider(),
        )),
    );
    push(
        cfg.path_angle_weight(),
        Box::new(PathAngleCritic::new(
            cfg.path_angle_weight(),
            cfg.offset_from_furthest(),
            cfg.max_angle_to_furthest(),
            cfg.trajectory_point_step(),
            cfg.threshold_to_consider(),
        )),
    );
    push(
        cfg.prefer_forward_weight(),
        Box::new(PreferForwardCritic::new(cfg.prefer_forward_weight())),
    );
    push(
        cfg.twirling_weight(),
        Box::new(TwirlingCritic::new(cfg.twirling_weight())),
    );
    out
}

#[cfg(test)]
mod brute;
#[cfg(test)]
mod tests;
