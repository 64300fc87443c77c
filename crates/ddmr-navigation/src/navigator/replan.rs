//! Replanning: when to replan, and planning to the aims of a moving goal.

use std::time::{Duration, Instant};

use ddmr_kinematics::Pose2;
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{Goal, MovingObstacle, PlanError, PlanRequest, Planner, Point, World};

use super::{
    AIM_DETOURS, DETOUR_RANGE, Event, Navigator, Observer, PATH_END_GRACE, RunState, point, predicted_collision,
};
use crate::config::Prediction;
use crate::follower::Follower;
use crate::predict::intercept_with;
use crate::record::{PlanRecord, ReplanReason};
use crate::tracked::TrackedPath;

impl<P: Planner, F: Follower> Navigator<P, F> {
    /// The replanning trigger that fires at time `t`, if any.
    pub(super) fn trigger(
        &self,
        active: &TrackedPath,
        progress: f64,
        t: f64,
        goal: &Goal,
        last_plan: f64,
        run: &RunState,
    ) -> Option<ReplanReason> {
        let cfg = &self.config;
        let since = t - last_plan;
        // The slack absorbs the rounding of t = t0 + k dt.
        const SLACK: f64 = 1e-9;
        if since + SLACK < cfg.min_replan_interval {
            return None;
        }
        let period = cfg.replan_period.is_some_and(|period| since + SLACK >= period);
        if period && cfg.replan_improvement.is_none() {
            return Some(ReplanReason::Period);
        }
        // A plan that must improve on the current one: only when the
        // current one is still valid (else the reason it is not).
        self.invalid(active, progress, t, goal, run)
            .or(period.then_some(ReplanReason::Period))
    }

    /// Why the plan `active` no longer holds at `t`, if it does not: a
    /// predicted collision, a goal that moved away from its end, or its end
    /// passed.
    fn invalid(
        &self,
        active: &TrackedPath,
        progress: f64,
        t: f64,
        goal: &Goal,
        run: &RunState,
    ) -> Option<ReplanReason> {
        let (plan_radius, tracker) = (run.plan_radius, run.tracker.as_ref());
        let cfg = &self.config;
        let obstacles = self.predictions(tracker, cfg.prediction, t);
        let radius = (plan_radius - 0.5 * cfg.safety_margin).max(self.world.robot_radius());
        // The arguments were validated with the configuration.
        let hit = predicted_collision(active, progress, t, radius, &obstacles, cfg.horizon, cfg.check_spacing);
        if let Ok(Some(at)) = hit {
            return Some(ReplanReason::PredictedCollision { at });
        }
        let tolerance = cfg.goal_moved_tolerance.unwrap_or(goal.tolerance());
        let arrival = active.arrival_time(progress, t);
        let distance = (self.goal_at(tracker, goal, t, arrival) - active.end()).norm();
        if distance > tolerance {
            return Some(ReplanReason::GoalMoved { distance });
        }
        if t >= active.end_time() + PATH_END_GRACE {
            return Some(ReplanReason::PathEnded);
        }
        None
    }

    /// Plans from `pose` at time `t`, records the result and returns the path to follow;
    /// `None` when `replace_before` is given and the new plan would not
    /// arrive before it (the current plan is kept, nothing is recorded).
    ///
    /// Aims, in order until one succeeds: the interception point with the
    /// last plan's detour factor, with that factor times 1.5 and 2.25
    /// (later arrivals), and the goal's current position (duplicates within
    /// the planning tolerance skipped; a fixed goal has one aim). Each aim
    /// is planned with the safety margin, and again with the true radius
    /// when the planner finds the start or the aim in collision.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn plan<O: Observer + ?Sized>(
        &mut self,
        reason: ReplanReason,
        pose: Pose2,
        t: f64,
        goal: &Goal,
        replace_before: Option<f64>,
        run: &mut RunState,
        observer: &mut O,
    ) -> Result<Option<TrackedPath>, PlanError> {
        let cfg = self.config;
        let speed = cfg.nominal_speed;
        let here = point(&pose);
        let tolerance = goal.tolerance() * cfg.planning_tolerance_fraction;
        let mut aims: Vec<Point> = Vec::with_capacity(4);
        let tracker = run.tracker.as_ref();
        let predict = |at: f64| self.goal_at(tracker, goal, t, at);
        for factor in AIM_DETOURS {
            let effective = speed / (run.detour * factor);
            aims.push(intercept_with(
                &self.world,
                &predict,
                here,
                t,
                effective,
                cfg.intercept_iterations,
            ));
        }
        aims.push(intercept_with(&self.world, &predict, here, t, speed, 0));
        let mut kept: Vec<Point> = Vec::with_capacity(aims.len());
        for a in aims {
            if kept.iter().all(|k| (k - a).norm() > tolerance) {
                kept.push(a);
            }
        }
        let predicted: Option<Vec<MovingObstacle>> = match cfg.prediction {
            Prediction::Exact => None,
            p => Some(self.predictions(tracker, p, t).into_owned()),
        };
        // The predicted worlds, built on first use.
        let mut predicted_worlds: [Option<World>; 2] = [None, None];
        let mut wall = Duration::ZERO;
        let mut error = None;
        'aims: for aim in kept {
            let d = aim - here;
            let heading = if d.norm() > 1e-9 {
                libm::atan2(d.y, d.x)
            } else {
                pose.theta
            };
            let goal_pose = Pose2::new(aim.x, aim.y, heading);
            for without_margin in [false, true] {
                let world: &World = match (&predicted, &self.static_worlds) {
                    (Some(obstacles), Some(base)) => {
                        let slot = &mut predicted_worlds[usize::from(without_margin)];
                        slot.get_or_insert_with(|| {
                            let base = if without_margin { &base.exact } else { &base.inflated };
                            base.clone().with_obstacles(obstacles.iter().cloned())
                        })
                    }
                    _ if without_margin => &self.world,
                    _ => &self.planning_world,
                };
                let request = PlanRequest::new(world, pose, goal_pose)
                    .with_start_time(t)
                    .with_nominal_speed(speed)
                    .with_goal_tolerance(tolerance)
                    .with_limits(cfg.plan_limits);
                let clock = Instant::now();
                let result = self.planner.plan(&request);
                let elapsed = clock.elapsed();
                run.timing.add(elapsed);
                wall += elapsed;
                match result {
                    Ok(plan) => match TrackedPath::new(plan.path.clone(), speed) {
                        Ok(path) if replace_before.is_some_and(|limit| path.arrival_time(0.0, t) >= limit) => {
                            return Ok(None);
                        }
                        Ok(path) => {
                            let straight = (path.end() - path.start()).norm();
                            if straight > 1e-6 {
                                run.detour = (path.length() / straight).clamp(DETOUR_RANGE.0, DETOUR_RANGE.1);
                            }
                            run.plan_radius = world.robot_radius();
                            let record = PlanRecord {
                                t,
                                reason,
                                start: pose,
                                aim,
                                plan,
                                wall_time: wall,
                                without_margin,
                            };
                            observer.on_event(&Event::Planned(&record));
                            run.plans.push(record);
                            return Ok(Some(path));
                        }
                        Err(_) => {
                            error = Some(
                                ParamError::new(
                                    "plan.path",
                                    plan.path.length(),
                                    Expected::Finite,
                                    "the planner returned a path that cannot be followed",
                                )
                                .into(),
                            );
                            break 'aims;
                        }
                    },
                    Err(PlanError::StartInCollision { .. } | PlanError::GoalInCollision { .. }) if !without_margin => {}
                    Err(e) => {
                        error = Some(e);
                        break;
                    }
                }
            }
        }
        let error = error.unwrap_or_else(|| {
            ParamError::new(
                "goal tolerance",
                goal.tolerance(),
                Expected::Positive,
                "no aim point to plan to",
            )
            .into()
        });
        run.failed += 1;
        observer.on_event(&Event::PlanFailed {
            t,
            reason,
            error: &error,
        });
        Err(error)
    }
}
