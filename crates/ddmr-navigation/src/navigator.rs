//! The closed loop: plan, follow, monitor, replan.

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_occupancy_grid::{PlanError, Planner, Point, World};
use ddmr_pid_control::check_time_interval;

use std::borrow::Cow;

use ddmr_occupancy_grid::{Goal, MovingObstacle};

use crate::config::{NavConfig, Prediction};
use crate::error::NavError;
use crate::follower::{Follower, ReferenceFollower};
use crate::observe::Tracker;
use crate::predict::{predicted_goal, predicted_obstacles};
use crate::record::{Outcome, PlanRecord, PlanningTime, ReplanReason, SafetyEvent, TrajectorySample};

mod collision;
mod evasion;
mod replan;
mod run;
mod safety;

pub use collision::{MAX_CHECKS, predicted_collision};
pub use safety::MAX_SAFETY_SAMPLES;

/// Seconds after the reference reached the end of its plan, with the goal
/// not reached, before the navigator replans ([`ReplanReason::PathEnded`]).
pub const PATH_END_GRACE: f64 = 2.0;

/// Bounds of the detour factor (planned length over straight distance)
/// used to estimate arrival times at a moving goal.
const DETOUR_RANGE: (f64, f64) = (1.0, 3.0);

/// Factors on the detour estimate of the successive interception aims.
const AIM_DETOURS: [f64; 3] = [1.0, 1.5, 2.25];

/// What happened during a run, reported to an [`Observer`] as it happens.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum Event<'a> {
    /// A plan succeeded and is now followed.
    Planned(&'a PlanRecord),
    /// A planner call failed; the previous plan (if any) is kept.
    PlanFailed {
        /// Simulated time, seconds.
        t: f64,
        /// Why the navigator planned.
        reason: ReplanReason,
        /// The planner's error.
        error: &'a PlanError,
    },
    /// The safety layer started braking (the event's `until` is still `None`).
    Safety(&'a SafetyEvent),
    /// One simulation step ended (also sent once for the start state).
    Step(&'a TrajectorySample),
    /// The run ended.
    Finished(&'a Outcome),
}

/// Receives the [`Event`]s of a run (progress bars, live plots, logs); the
/// navigator itself never prints.
///
/// Implemented for every `FnMut(&Event<'_>)` closure.
pub trait Observer {
    /// Called for every event, in order.
    fn on_event(&mut self, event: &Event<'_>);
}

impl<F: FnMut(&Event<'_>)> Observer for F {
    fn on_event(&mut self, event: &Event<'_>) {
        self(event);
    }
}

/// The static map alone (no moving obstacles), with the robot grown by the
/// safety margin and as it is: the bases of the predicted worlds.
#[derive(Debug, Clone)]
struct StaticWorlds {
    inflated: World,
    exact: World,
}

/// Drives a differential-drive robot through a dynamic [`World`] to a
/// (possibly moving) [`Goal`](ddmr_occupancy_grid::Goal): it plans with any [`Planner`], follows the
/// plan with a [`Follower`], checks the remaining plan against the
/// predicted obstacles, replans when needed, and aims a moving goal where
/// it will be on arrival.
///
/// A run ([`Navigator::run`]) is a fixed-step simulation from the
/// configured start time:
///
/// 1. the first plan starts at the robot's pose and the start time; if it
///    fails the run ends as [`Outcome::NoPath`];
/// 2. every step the follower's twist, limited by the acceleration limits
///    ([`NavConfig::max_linear_accel`], [`NavConfig::max_angular_accel`];
///    none by default) and by the drive's wheels, and checked by the
///    safety layer (below), moves the robot by its kinematics ([`Plant::step`](ddmr_kinematics::Plant::step)); the obstacles and the
///    goal are where their motions put them at the new time;
/// 3. after every step the robot disc is checked against the static map and
///    every moving obstacle with the true radius ([`World::is_free_at`]);
///    a collision, or leaving the map, ends the run as
///    [`Outcome::Collided`]; coming within the goal's tolerance of the
///    goal's current position ends it as [`Outcome::Reached`]; the time
///    limit ends it as [`Outcome::TimedOut`];
/// 4. every monitoring period (if replanning is on, and at least the
///    minimum replanning interval after the last plan) the navigator
///    replans from the robot's current pose and time when (a) the
///    replanning period has elapsed, (b) the remaining path, timed both by
///    the plan and from the robot's actual progress at the nominal speed,
///    comes within the look-ahead horizon closer to a predicted moving
///    obstacle than the plan's radius minus half the safety margin, (c) the
///    goal predicted at the arrival time is farther than the goal-moved
///    tolerance from the plan's end, or (d) the plan ended
///    [`PATH_END_GRACE`] seconds ago without reaching the goal. A failed
///    replan keeps the current plan.
///
/// Under [`Prediction::Observed`](crate::Prediction::Observed) the
/// navigator observes the obstacles and the goal every sensing period from
/// the start time on ([`Tracker`](crate::Tracker)) and plans, monitors and
/// aims with the estimates; a first plan that fails (from one observation
/// the estimates are at their widest) holds the robot at its start until a
/// replan succeeds.
///
/// **The safety layer** ([`NavConfig::safety_layer`], on by default) runs
/// every step: it simulates the twist about to be applied, held for the
/// reaction time (at least one step) and then braked to rest within the
/// acceleration limits (at once without them), against the obstacles as
/// the safety prediction sees them now ([`NavConfig::safety_prediction`]),
/// with the true robot radius plus [`NavConfig::safety_stop_margin`]. If a
/// simulated state touches an obstacle, the robot brakes instead (from the
/// last applied twist, within the limits), until the check passes again;
/// each such intervention is a [`SafetyEvent`](crate::SafetyEvent) in the
/// record. It never steers, and an obstacle that drives into the stopped
/// robot is recorded as a collision "hit while stopped". Off, or when it
/// never acts, the run is the same as without it, bit for bit.
///
/// Planning takes no simulated time (its wall time is recorded). Plans are
/// made for a robot of radius `robot radius + safety margin`; when the
/// start or the aim lies within the margin of an obstacle the navigator
/// plans again with the true radius. With a deterministic planner (or a
/// randomised one seeded by the caller) and no wall-time limit, a run is
/// deterministic: the same inputs give the same record, bit for bit.
#[derive(Debug, Clone)]
pub struct Navigator<P, F = ReferenceFollower> {
    world: World,
    planning_world: World,
    static_worlds: Option<StaticWorlds>,
    drive: DiffDrive,
    planner: P,
    follower: F,
    config: NavConfig,
}

impl<P: Planner> Navigator<P> {
    /// A navigator with the default follower (the paper's PID tracker,
    /// [`ReferenceFollower::paper`], with `drive`'s wheel limit) and the
    /// default [`NavConfig`].
    ///
    /// # Errors
    /// As [`Navigator::with_parts`].
    pub fn new(world: World, drive: DiffDrive, planner: P) -> Result<Self, NavError> {
        let follower = ReferenceFollower::paper(drive)?;
        Self::with_parts(world, drive, planner, follower, NavConfig::default())
    }
}

impl<P: Planner, F: Follower> Navigator<P, F> {
    /// A navigator from all its parts.
    ///
    /// # Errors
    /// [`NavError::Param`] when the nominal speed is not below
    /// the drive's top speed (wheel radius times wheel-speed limit), the
    /// time limit holds more than [`MAX_STEPS`] steps, or the clock stops
    /// resolving a step somewhere in the run (naming `start_time`,
    /// `time_limit` or `horizon`; the rule is pid-control's
    /// [`STEP_RESOLUTION`](ddmr_pid_control::STEP_RESOLUTION): every time `t`
    /// from the start to the end of the run, plus the horizon when
    /// replanning, satisfies `|t| <= `[`max_resolved_time`](ddmr_pid_control::max_resolved_time)`(dt)`
    /// for the simulation step `dt` and, when replanning, for the
    /// predicted-collision check's `check_spacing / nominal_speed`), and
    /// [`NavError::Grid`] when the planning radius is rejected.
    pub fn with_parts(
        world: World,
        drive: DiffDrive,
        planner: P,
        follower: F,
        config: NavConfig,
    ) -> Result<Self, NavError> {
        check_config(&drive, &config)?;
        let planning_world = world.clone().with_padding(config.safety_margin)?;
        Ok(Self {
            world,
            planning_world,
            static_worlds: None,
            drive,
            planner,
            follower,
            config,
        })
    }

    /// The same navigator with another follower.
    #[must_use]
    pub fn with_follower<G: Follower>(self, follower: G) -> Navigator<P, G> {
        Navigator {
            world: self.world,
            planning_world: self.planning_world,
            static_worlds: self.static_worlds,
            drive: self.drive,
            planner: self.planner,
            follower,
            config: self.config,
        }
    }

    /// The same navigator with another configuration.
    ///
    /// # Errors
    /// As [`Navigator::with_parts`].
    pub fn with_config(mut self, config: NavConfig) -> Result<Self, NavError> {
        check_config(&self.drive, &config)?;
        if config.safety_margin != self.config.safety_margin {
            self.planning_world = self.world.clone().with_padding(config.safety_margin)?;
            self.static_worlds = None;
        }
        self.config = config;
        Ok(self)
    }

    /// The simulated world (true obstacles, true robot radius).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world the planner gets under [`Prediction::Exact`](crate::Prediction::Exact): the true
    /// obstacles and the robot grown by the safety margin
    /// ([`World::with_padding`]: a disc's radius plus the margin, a
    /// footprint padded by it).
    pub fn planning_world(&self) -> &World {
        &self.planning_world
    }

    /// The robot.
    pub fn drive(&self) -> &DiffDrive {
        &self.drive
    }

    /// The configuration.
    pub fn config(&self) -> &NavConfig {
        &self.config
    }

    /// The planner.
    pub fn planner(&self) -> &P {
        &self.planner
    }

    /// The planner, mutably (e.g. to reseed it between runs).
    pub fn planner_mut(&mut self) -> &mut P {
        &mut self.planner
    }

    /// The follower.
    pub fn follower(&self) -> &F {
        &self.follower
    }

    /// The follower, mutably.
    pub fn follower_mut(&mut self) -> &mut F {
        &mut self.follower
    }

    /// Takes the navigator apart into its planner and follower.
    pub fn into_parts(self) -> (P, F) {
        (self.planner, self.follower)
    }
}

/// The mutable state of one run.
struct RunState {
    trajectory: Vec<TrajectorySample>,
    plans: Vec<PlanRecord>,
    failed: usize,
    timing: PlanningTime,
    traveled: f64,
    min_clearance: f64,
    /// Planned length over straight distance of the last plan.
    detour: f64,
    /// Robot radius the current plan was made with.
    plan_radius: f64,
    /// The observations' estimates (under `Prediction::Observed`).
    tracker: Option<Tracker>,
    /// The safety layer's interventions.
    safety: Vec<SafetyEvent>,
    /// Whether the safety layer is braking.
    braking: bool,
    /// The evasive manoeuvre in force and the time it is re-evaluated.
    evasion: Option<(evasion::Plan, f64)>,
}

impl RunState {
    fn new(plan_radius: f64) -> Self {
        Self {
            trajectory: Vec::new(),
            plans: Vec::new(),
            failed: 0,
            timing: PlanningTime::default(),
            traveled: 0.0,
            min_clearance: f64::INFINITY,
            detour: 1.0,
            plan_radius,
            tracker: None,
            safety: Vec::new(),
            braking: false,
            evasion: None,
        }
    }

    fn push<O: Observer + ?Sized>(&mut self, sample: TrajectorySample, observer: &mut O) {
        if let Some(last) = self.trajectory.last() {
            self.traveled += last.pose.distance(&sample.pose);
        }
        self.min_clearance = self.min_clearance.min(sample.clearance);
        observer.on_event(&Event::Step(&sample));
        self.trajectory.push(sample);
    }
}

impl<P, F> Navigator<P, F> {
    /// The obstacles as `model` predicts them from time `now` (the run's
    /// estimates under [`Prediction::Observed`]).
    fn predictions(&self, tracker: Option<&Tracker>, model: Prediction, now: f64) -> Cow<'_, [MovingObstacle]> {
        match (model, tracker) {
            (Prediction::Observed, Some(tracker)) => Cow::Owned(tracker.predicted_obstacles(&self.world, now)),
            _ => predicted_obstacles(&self.world, model, now),
        }
    }

    /// Where the planning prediction expects `goal` at time `t`, seen from `now`.
    fn goal_at(&self, tracker: Option<&Tracker>, goal: &Goal, now: f64, t: f64) -> Point {
        match (self.config.prediction, tracker) {
            (Prediction::Observed, Some(tracker)) => tracker.predicted_goal(goal, now, t),
            (model, _) => predicted_goal(goal, model, now, t),
        }
    }
}

/// Most simulation steps a run may take (`time_limit / dt`): the record
/// keeps a trajectory sample per step (64 bytes each), so a run at the cap
/// holds 640 MB of them (a day and more of simulated time at the default
/// 0.01 s step).
pub const MAX_STEPS: f64 = 1e7;

fn check_config(drive: &DiffDrive, config: &NavConfig) -> Result<(), NavError> {
    check_count(
        "check_spacing",
        config.nominal_speed,
        config.horizon,
        config.check_spacing,
    )?;
    check_clock(config)?;
    if config.time_limit / config.dt > MAX_STEPS {
        return Err(ParamError::new(
            "time_limit",
            config.time_limit,
            Expected::AtMost {
                max: MAX_STEPS * config.dt,
            },
            "time_limit / dt exceeds 1e7 steps (the trajectory records every step); raise dt or lower the time limit",
        )
        .into());
    }
    if let Some(limit) = drive.max_wheel_speed() {
        let top = limit * drive.wheel_radius();
        if config.nominal_speed >= top {
            return Err(ParamError::new(
                "nominal_speed",
                config.nominal_speed,
                Expected::AtMost { max: top },
                "it must stay below the drive's top speed (wheel radius x wheel-speed limit) to leave room for steering; lower it or raise the wheel limit",
            )
            .into());
        }
    }
    Ok(())
}

/// The clock resolves the simulation step over the whole run, and (with
/// replanning on) the time between the predicted-collision check's states
/// (`check_spacing / nominal_speed`) up to the horizon past the run's end:
/// pid-control's [`check_time_interval`].
///
/// The run lasts the time limit's whole steps (their count capped at
/// `usize::MAX`); an error naming `time_limit` carries the limit as given.
fn check_clock(config: &NavConfig) -> Result<(), NavError> {
    let t0 = config.start_time;
    let run = config.steps() as f64 * config.dt;
    let given = |mut e: ParamError| {
        if e.name == "time_limit" {
            e.value = config.time_limit;
        }
        e
    };
    check_time_interval("start_time", t0, "time_limit", run, config.dt).map_err(given)?;
    if config.replanning {
        let dt = config.check_spacing / config.nominal_speed;
        check_time_interval("start_time", t0, "time_limit", run, dt).map_err(given)?;
        check_time_interval("start_time", t0 + run, "horizon", config.horizon, dt)?;
    }
    Ok(())
}

fn check_count(name: &'static str, speed: f64, horizon: f64, spacing: f64) -> Result<(), NavError> {
    if speed * horizon / spacing > MAX_CHECKS {
        return Err(ParamError::new(
            name,
            spacing,
            Expected::AtLeast {
                min: speed * horizon / MAX_CHECKS,
            },
            "too fine for the horizon: speed x horizon / spacing exceeds 1e7 checked states",
        )
        .into());
    }
    Ok(())
}

fn point(pose: &Pose2) -> Point {
    Point::new(pose.x, pose.y)
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() { x } else { 0.0 }
}

#[cfg(test)]
mod tests;
