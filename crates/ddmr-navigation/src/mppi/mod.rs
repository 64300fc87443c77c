//! Model-predictive path integral control (MPPI; Williams, Drews, Goldfain,
//! Rehg and Theodorou, "Information theoretic MPC for model-based
//! reinforcement learning", ICRA 2017), as Nav2's `nav2_mppi_controller`
//! arranges it: a [`Follower`] that samples thousands of control sequences
//! around its previous solution, rolls the drive out under each on
//! pid-control's lane kernel ([`RolloutStates`]), scores the rollouts with
//! [`Critic`]s (the predicted moving obstacles among them, at each state's
//! own time) and moves its sequence to their softmax-weighted mean.

use ddmr_kinematics::{DiffDrive, Pose2, Twist};
use ddmr_occupancy_grid::{MovingObstacle, Point};
use ddmr_pid_control::rollout::RolloutStates;

use crate::error::NavError;
use crate::follower::{FollowContext, Follower};
use crate::tracked::TrackedPath;

mod config;
mod critics;
mod sampling;
mod smoothing;
mod weighting;

pub use config::{MAX_MPPI_STATES, MAX_TIME_STEPS, MppiConfig};
pub use critics::{
    ConstraintCritic, CostCritic, Critic, CriticData, GoalAngleCritic, GoalCritic, MAX_WINDOW_POINTS,
    MovingObstaclesCritic, ObstaclesCritic, PathAlignCritic, PathAngleCritic, PathFollowCritic, PreferForwardCritic,
    TwirlingCritic, WINDOW_SPACING, default_critics,
};

use sampling::{Bounds, Normal};
use smoothing::HALF;

/// How far behind the robot's progress along a timed plan a wait still
/// holds it, metres: a robot that reaches a wait a little past it (its
/// projection onto the path overshoots a corner) still stops there.
pub const WAIT_SLACK: f64 = 0.2;

/// The MPPI follower. Each optimisation (every
/// [`MppiConfig::control_period`] of simulated time; in between it plays
/// its sequence at the current time):
///
/// 1. the previous sequence is shifted by the time elapsed (warm start; the
///    last twist repeated at the end), the twists it played kept as the
///    smoother's history;
/// 2. `batch_size` sequences of `time_steps` twists are sampled: the
///    sequence plus Gaussian noise of `vx_std`, `wz_std` (standard normal
///    draws from a SplitMix64 stream seeded with [`MppiConfig::seed`] at
///    every [`Follower::reset`], 16 bits a draw through a tabulated inverse
///    CDF), each twist
///    bounded to `[vx_min, vx_max]`, `|wz| <= wz_max` and the acceleration
///    limits from the previous one (from the navigator's last applied twist
///    at step 0);
/// 3. each sample is rolled out from the robot's pose with the drive's
///    wheel saturation on the exact arc, `model_dt` per step;
/// 4. the critics score the rollouts; the control-cost term
///    `gamma / std² u·(sample - u)` is added; the softmax of the costs at
///    `temperature` weighs the samples, and their weighted mean is the new
///    sequence (`iteration_count` times);
/// 5. the sequence is smoothed (Savitzky-Golay, 9 points, quadratic) and
///    bounded again; its first twist is the command.
///
/// Everything runs on one thread in a fixed order: the same seed, inputs
/// and configuration give the same commands, bit for bit, on any x86-64
/// CPU. While the plan waits ([`TrackedPath::is_waiting`]) it stops, as
/// the pure-pursuit follower does; before a wait of a timed plan begins,
/// the path window and the path critics' aim end at the wait
/// ([`TrackedPath::next_wait_arc`], up to [`WAIT_SLACK`] behind the
/// robot's progress), so the robot drives no further than where the plan
/// waits until the wait ends.
pub struct Mppi {
    config: MppiConfig,
    drive: DiffDrive,
    critics: Vec<Box<dyn Critic + Send>>,
    /// The noise stream, seeded with [`MppiConfig::seed`] at every reset.
    normal: Normal,
    bounds: Bounds,
    /// The optimised sequence.
    uv: Vec<f64>,
    uw: Vec<f64>,
    /// The last [`HALF`] twists played, oldest first.
    history: ([f64; HALF], [f64; HALF]),
    /// One step's noise draws.
    row: Vec<f64>,
    v: Vec<f64>,
    w: Vec<f64>,
    states: RolloutStates,
    costs: Vec<f64>,
    weights: Vec<f64>,
    window: Vec<Point>,
    arcs: Vec<f64>,
    /// The states' map cells ([`CriticData::map_cells`]).
    cells: Vec<u32>,
    /// The predicted obstacles of the last optimisation, growth removed
    /// unless [`MppiConfig::moving_obstacle_growth`] (the default keeps it).
    obstacles: Vec<MovingObstacle>,
    /// Time of the last optimisation.
    last_cycle: Option<f64>,
    progress: f64,
    cycles: u64,
}

impl core::fmt::Debug for Mppi {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let names: Vec<&str> = self.critics.iter().map(|c| c.name()).collect();
        f.debug_struct("Mppi")
            .field("config", &self.config)
            .field("critics", &names)
            .field("cycles", &self.cycles)
            .finish_non_exhaustive()
    }
}

impl Mppi {
    /// MPPI with `config` and its built-in critics ([`default_critics`])
    /// for `drive`.
    ///
    /// # Errors
    /// [`NavError::Param`] from [`MppiConfig::check`] (`batch_size x
    /// time_steps` too large, a control period beyond the horizon).
    pub fn new(config: MppiConfig, drive: DiffDrive) -> Result<Self, NavError> {
        Self::with_critics(config, drive, default_critics(&config))
    }

    /// MPPI with `config` and the given critics (none of the built-in ones).
    ///
    /// # Errors
    /// As [`Mppi::new`].
    pub fn with_critics(
        config: MppiConfig,
        drive: DiffDrive,
        critics: Vec<Box<dyn Critic + Send>>,
    ) -> Result<Self, NavError> {
        config.check()?;
        let (batch, steps) = (config.batch_size(), config.time_steps());
        let states = RolloutStates::new(batch, steps)?;
        let n = batch * steps;
        Ok(Self {
            config,
            drive,
            critics,
            normal: Normal::new(config.seed()),
            bounds: Bounds::new(&config),
            uv: vec![0.0; steps],
            uw: vec![0.0; steps],
            history: ([0.0; HALF], [0.0; HALF]),
            row: Vec::with_capacity(2 * batch),
            v: vec![0.0; n],
            w: vec![0.0; n],
            states,
            costs: vec![0.0; batch],
            weights: vec![0.0; batch],
            window: Vec::with_capacity(MAX_WINDOW_POINTS),
            cells: Vec::with_capacity(n),
            arcs: Vec::with_capacity(MAX_WINDOW_POINTS),
            obstacles: Vec::new(),
            last_cycle: None,
            progress: 0.0,
            cycles: 0,
        })
    }

    /// Adds a critic after the others.
    #[must_use]
    pub fn with_critic(mut self, critic: Box<dyn Critic + Send>) -> Self {
        self.critics.push(critic);
        self
    }

    /// The configuration.
    pub fn config(&self) -> &MppiConfig {
        &self.config
    }

    /// The critics, in scoring order.
    pub fn critics(&self) -> &[Box<dyn Critic + Send>] {
        &self.critics
    }

    /// The optimised sequence: linear speeds (m/s) and turn rates (rad/s),
    /// one per rollout step from the last optimisation's time.
    pub fn sequence(&self) -> (&[f64], &[f64]) {
        (&self.uv, &self.uw)
    }

    /// The last optimisation's rollouts.
    pub fn rollouts(&self) -> &RolloutStates {
        &self.states
    }

    /// The last optimisation's sampled twists (step-major, as the rollouts).
    pub fn samples(&self) -> (&[f64], &[f64]) {
        (&self.v, &self.w)
    }

    /// The last optimisation's rollout costs (critics and control cost).
    pub fn costs(&self) -> &[f64] {
        &self.costs
    }

    /// Optimisations run since the last reset.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// Shifts the sequence by `shift` steps, keeping the twists played as
    /// the smoother's history.
    fn shift(&mut self, shift: usize) {
        let n = self.uv.len();
        for k in 0..shift.min(n) {
            self.history.0.rotate_left(1);
            self.history.1.rotate_left(1);
            self.history.0[HALF - 1] = self.uv[k];
            self.history.1[HALF - 1] = self.uw[k];
        }
        if shift >= n {
            let (lv, lw) = (self.uv[n - 1], self.uw[n - 1]);
            self.uv.fill(lv);
            self.uw.fill(lw);
            return;
        }
        self.uv.rotate_left(shift);
        self.uw.rotate_left(shift);
        let (lv, lw) = (self.uv[n - 1 - shift], self.uw[n - 1 - shift]);
        self.uv[n - shift..].fill(lv);
        self.uw[n - shift..].fill(lw);
    }

    /// One optimisation from `ctx` (the sequence already shifted).
    fn optimise(&mut self, ctx: &FollowContext<'_>, map: bool) {
        let cfg = self.config;
        let here = Point::new(ctx.pose.x, ctx.pose.y);
        let path = ctx.path;
        let reach = self.progress + 2.0 * cfg.vx_max() * cfg.control_period() + 1.0;
        self.progress = path.project(here, self.progress, reach).max(self.progress);
        let span = cfg.vx_max().max(-cfg.vx_min()) * cfg.time_steps() as f64 * cfg.model_dt();
        // A timed plan's next unfinished wait ends the window and the aim.
        let wait = path.next_wait_arc(self.progress, ctx.t, WAIT_SLACK);
        let span = wait.map_or(span, |s| span.min((s - self.progress).max(0.0)));
        let aim_limit = wait.unwrap_or(path.length());
        CriticData::fill_window(path, self.progress, span, &mut self.window, &mut self.arcs);
        let std = (cfg.vx_std(), cfg.wz_std());
        let start = (ctx.twist.v, ctx.twist.omega);
        let goal_heading = path.path().poses().last().map_or(ctx.pose.theta, |p| p.theta);
        self.obstacles.clear();
        if cfg.moving_obstacle_growth() {
            self.obstacles.extend_from_slice(ctx.obstacles);
        } else {
            self.obstacles.extend(
                ctx.obstacles
                    .iter()
                    .map(|o| o.clone().with_growth(0.0, 0.0).unwrap_or_else(|_| o.clone())),
            );
        }
        let obstacles = core::mem::take(&mut self.obstacles);
        let wheels = self
            .drive
            .max_wheel_speed()
            .map(|l| (l, self.drive.wheel_radius(), self.drive.track_width()));
        for _ in 0..cfg.iteration_count() {
            sampling::sample(
                &self.bounds,
                start,
                (&self.uv, &self.uw),
                std,
                &mut self.normal,
                &mut self.row,
                &mut self.v,
                &mut self.w,
            );
            // The pose and step are validated, the lengths are the batch's.
            if self
                .states
                .simulate(&self.drive, ctx.pose, cfg.model_dt(), &self.v, &self.w)
                .is_err()
            {
                self.obstacles = obstacles;
                return;
            }
            self.costs.fill(0.0);
            CriticData::fill_map_cells(&self.states, map.then_some(ctx.map), &mut self.cells);
            let data = CriticData {
                states: &self.states,
                v: &self.v,
                omega: &self.w,
                model_dt: cfg.model_dt(),
                t: ctx.t,
                pose: *ctx.pose,
                path,
                progress: self.progress,
                path_window: &self.window,
                window_arcs: &self.arcs,
                aim_limit,
                furthest: CriticData::furthest_nearest(&self.states, &self.window),
                map_cells: &self.cells,
                map: map.then_some(ctx.map),
                obstacles: &obstacles,
                goal: ctx.goal,
                goal_heading,
                robot_radius: ctx.map.robot_radius(),
                wheels,
            };
            for critic in &self.critics {
                critic.score(&data, &mut self.costs);
            }
            weighting::add_control_cost(
                &mut self.costs,
                cfg.gamma(),
                std,
                (&self.uv, &self.uw),
                (&self.v, &self.w),
            );
            weighting::softmax(&self.costs, cfg.temperature(), &mut self.weights);
            weighting::weighted_mean(&self.weights, &self.v, &mut self.uv);
            weighting::weighted_mean(&self.weights, &self.w, &mut self.uw);
        }
        self.obstacles = obstacles;
        if cfg.smoothing() {
            smoothing::savitzky_golay(&mut self.uv, &self.history.0);
            smoothing::savitzky_golay(&mut self.uw, &self.history.1);
        }
        let mut previous = start;
        for (v, w) in self.uv.iter_mut().zip(self.uw.iter_mut()) {
            let (bv, bw) = self.bounds.apply(previous.0, previous.1, *v, *w);
            (*v, *w) = (bv, bw);
            previous = (bv, bw);
        }
        self.cycles += 1;
    }

    /// Whether an optimisation is due at `t`: none yet, a control period
    /// since the last, or a clock that went back.
    fn due(&self, t: f64) -> bool {
        self.last_cycle
            .is_none_or(|last| t - last >= self.config.control_period() - 1e-9 || t < last)
    }

    /// The command at `ctx.t`, optimising first when a control period has
    /// passed; `map` says whether `ctx.map` is a real map.
    fn step(&mut self, ctx: &FollowContext<'_>, map: bool) -> Twist {
        // A wait holds the robot once it is there (a robot behind the
        // plan's times drives on to it first: the window ends there).
        if ctx.path.is_waiting(ctx.t) && self.progress + WAIT_SLACK >= ctx.path.arc_at_time(ctx.t) {
            self.uv.fill(0.0);
            self.uw.fill(0.0);
            self.last_cycle = None;
            return Twist::new(0.0, 0.0);
        }
        let cfg = self.config;
        let due = self.due(ctx.t);
        if due {
            if let Some(last) = self.last_cycle {
                let shift = ((ctx.t - last) / cfg.model_dt()).round();
                self.shift(if shift.is_finite() && shift > 0.0 {
                    shift as usize
                } else {
                    0
                });
            }
            self.optimise(ctx, map);
            self.last_cycle = Some(ctx.t);
        }
        let last = self.last_cycle.unwrap_or(ctx.t);
        let k = ((ctx.t - last) / cfg.model_dt() + 1e-9).floor();
        let k = if k.is_finite() && k > 0.0 {
            (k as usize).min(self.uv.len() - 1)
        } else {
            0
        };
        Twist::new(self.uv[k], self.uw[k])
    }
}

impl Follower for Mppi {
    /// Without a context: no map and no moving obstacle, the goal at the
    /// plan's end (an empty one-cell map stands in for the robot radius).
    fn command(&mut self, path: &TrackedPath, pose: &Pose2, t: f64, dt: f64) -> Twist {
        let Ok(grid) = ddmr_occupancy_grid::OccupancyGrid::new(1, 1, 1.0, Point::origin()) else {
            return Twist::new(0.0, 0.0);
        };
        let Ok(map) = ddmr_occupancy_grid::World::new(grid, 0.0) else {
            return Twist::new(0.0, 0.0);
        };
        let ctx = FollowContext {
            path,
            pose,
            twist: Twist::new(self.uv[0], self.uw[0]),
            t,
            dt,
            map: &map,
            obstacles: &[],
            goal: path.end(),
        };
        self.step(&ctx, false)
    }

    fn command_with(&mut self, ctx: &FollowContext<'_>) -> Twist {
        self.step(ctx, true)
    }

    fn sees_obstacles(&self) -> bool {
        true
    }

    /// Only when an optimisation is due (between them the sequence plays on).
    fn needs_obstacles_at(&self, t: f64) -> bool {
        self.due(t)
    }

    fn new_path(&mut self, _path: &TrackedPath, _pose: &Pose2, _t: f64) {
        self.progress = 0.0;
    }

    fn reset(&mut self) {
        self.normal = Normal::new(self.config.seed());
        self.uv.fill(0.0);
        self.uw.fill(0.0);
        self.history = ([0.0; HALF], [0.0; HALF]);
        self.last_cycle = None;
        self.progress = 0.0;
        self.cycles = 0;
    }

    fn name(&self) -> &str {
        "mppi"
    }
}

#[cfg(test)]
mod tests;
