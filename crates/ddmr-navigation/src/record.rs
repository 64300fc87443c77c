//! What a run produces: the outcome and the record of the run.

use std::time::Duration;

use ddmr_kinematics::{Pose2, Twist};
use ddmr_occupancy_grid::{Plan, PlanError, Point};

#[cfg(feature = "serde")]
mod serde_impl;

/// How a run ended.
///
/// With the `serde` feature the planning error of [`Outcome::NoPath`] is
/// written as its message, and read back as [`PlanError::Recorded`] with
/// that message (a typed error cannot be rebuilt from its text).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Outcome {
    /// The robot came within the goal's tolerance of the goal's current
    /// position at time `t`.
    Reached {
        /// Simulated time, seconds.
        t: f64,
    },
    /// The robot disc touched a static or moving obstacle at time `t`.
    Collided {
        /// Simulated time, seconds.
        t: f64,
        /// Robot position x, metres.
        x: f64,
        /// Robot position y, metres.
        y: f64,
        /// Distance from the robot's centre to the nearest obstacle, metres
        /// (at most the robot radius).
        clearance: f64,
        /// Whether the robot was moving when hit ("robot moving": the twist
        /// applied during the last step was not zero) or stood still ("hit
        /// while stopped": an obstacle drove into it). Read as `true` from a
        /// record written without it.
        #[cfg_attr(feature = "serde", serde(default = "serde_impl::yes"))]
        moving: bool,
    },
    /// The time limit was reached at time `t` without reaching the goal.
    TimedOut {
        /// Simulated time, seconds.
        t: f64,
    },
    /// The first plan failed at time `t`, so there was nothing to follow.
    NoPath {
        /// Simulated time, seconds.
        t: f64,
        /// The planner's error.
        #[cfg_attr(
            feature = "serde",
            serde(
                serialize_with = "serde_impl::serialize_display",
                deserialize_with = "serde_impl::recorded"
            )
        )]
        error: PlanError,
    },
}

impl Outcome {
    /// The simulated time at which the run ended.
    pub fn time(&self) -> f64 {
        match self {
            Self::Reached { t } | Self::Collided { t, .. } | Self::TimedOut { t } | Self::NoPath { t, .. } => *t,
        }
    }

    /// Whether the goal was reached.
    pub fn is_reached(&self) -> bool {
        matches!(self, Self::Reached { .. })
    }

    /// Whether the run ended in a collision.
    pub fn is_collided(&self) -> bool {
        matches!(self, Self::Collided { .. })
    }

    /// For a collision, `"robot moving"` or `"hit while stopped"`
    /// (see [`Outcome::Collided`]); `None` otherwise.
    pub fn collision_kind(&self) -> Option<&'static str> {
        match self {
            Self::Collided { moving: true, .. } => Some("robot moving"),
            Self::Collided { moving: false, .. } => Some("hit while stopped"),
            _ => None,
        }
    }

    /// A short name: `"reached"`, `"collided"`, `"timed out"` or `"no path"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Reached { .. } => "reached",
            Self::Collided { .. } => "collided",
            Self::TimedOut { .. } => "timed out",
            Self::NoPath { .. } => "no path",
        }
    }
}

/// Why the navigator planned.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum ReplanReason {
    /// The first plan of the run.
    Initial,
    /// The replanning period elapsed.
    Period,
    /// The remaining path was predicted to hit a moving obstacle at time `at`
    /// (within the look-ahead horizon).
    PredictedCollision {
        /// Predicted time of the collision, seconds.
        at: f64,
    },
    /// The (predicted) goal was `distance` metres from the plan's end,
    /// more than the goal-moved tolerance.
    GoalMoved {
        /// Metres between the goal and the plan's end.
        distance: f64,
    },
    /// The reference reached the plan's end [`crate::PATH_END_GRACE`]
    /// seconds ago and the goal is still not reached.
    PathEnded,
}

/// Why the safety layer acted.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum SafetyReason {
    /// Driving on with the commanded twist for the reaction time and then
    /// braking was predicted to bring the robot (its true radius plus the
    /// layer's margin) into contact with moving obstacle `obstacle` (its
    /// index in the prediction) at time `at`.
    PredictedHit {
        /// Predicted time of contact, seconds.
        at: f64,
        /// Index of the obstacle in the predicted obstacles.
        obstacle: usize,
    },
    /// The same course was predicted to bring the robot (its true radius)
    /// into the static map, or off it, at time `at`.
    StaticMap {
        /// Predicted time of contact, seconds.
        at: f64,
    },
}

/// One intervention of the safety layer: from `t` it replaced the
/// follower's command by braking, until `until`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SafetyEvent {
    /// Simulated time at which it started braking, seconds.
    pub t: f64,
    /// Why.
    pub reason: SafetyReason,
    /// The robot's linear speed when it started braking, m/s.
    pub speed: f64,
    /// Simulated time at which it handed control back to the follower,
    /// seconds (`None` when the run ended first).
    pub until: Option<f64>,
}

/// One simulation sample: the state after a step.
///
/// With the `serde` feature a sample is written as one array, `[t, x, y,
/// theta, v, omega, clearance]` (the bulk of a record is its samples).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(into = "serde_impl::SampleRow", from = "serde_impl::SampleRow")
)]
pub struct TrajectorySample {
    /// Simulated time, seconds.
    pub t: f64,
    /// The robot's pose at `t`.
    pub pose: Pose2,
    /// The twist applied during the step that ended at `t` (after the
    /// wheel limit; zero for the first sample).
    pub twist: Twist,
    /// `World::clearance_at` of the robot's centre at `t`: the distance to
    /// the nearest static or moving obstacle, robot radius not subtracted.
    pub clearance: f64,
}

/// One successful plan.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlanRecord {
    /// Simulated time of planning, seconds (the path starts then).
    pub t: f64,
    /// Why the navigator planned.
    pub reason: ReplanReason,
    /// The robot's pose when planning (the path's start).
    pub start: Pose2,
    /// The point aimed at: the goal, or where a moving goal is predicted to
    /// be on arrival.
    pub aim: Point,
    /// The planner's result.
    pub plan: Plan,
    /// Wall-clock time of the planner call(s) that produced it (written
    /// as seconds with the `serde` feature).
    #[cfg_attr(feature = "serde", serde(with = "ddmr_occupancy_grid::serde_secs"))]
    pub wall_time: Duration,
    /// Whether it was planned with the true robot radius because the start
    /// or the aim lay within the safety margin of an obstacle.
    pub without_margin: bool,
}

/// Wall-clock time spent in the planner over a run (every call counts,
/// failed ones included). With the `serde` feature the durations are
/// written as seconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlanningTime {
    /// Number of planner calls.
    pub calls: usize,
    /// Sum over the calls.
    #[cfg_attr(feature = "serde", serde(with = "ddmr_occupancy_grid::serde_secs"))]
    pub total: Duration,
    /// Longest call.
    #[cfg_attr(feature = "serde", serde(with = "ddmr_occupancy_grid::serde_secs"))]
    pub max: Duration,
}

impl PlanningTime {
    /// Adds one call.
    pub fn add(&mut self, d: Duration) {
        self.calls += 1;
        self.total += d;
        self.max = self.max.max(d);
    }

    /// Mean per call (zero without calls).
    pub fn mean(&self) -> Duration {
        match u32::try_from(self.calls) {
            Ok(0) => Duration::ZERO,
            Ok(n) => self.total / n,
            Err(_) => self.total.div_f64(self.calls as f64),
        }
    }
}

/// Everything a run produced.
///
/// With the `serde` feature it serialises and reads back (a `NoPath`
/// outcome's error as [`PlanError::Recorded`], see [`Outcome`]): samples
/// as arrays ([`TrajectorySample`]), durations as seconds.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct NavigationRecord {
    /// How the run ended.
    pub outcome: Outcome,
    /// Simulated time at the start, seconds.
    pub start_time: f64,
    /// The robot's states: the start, then one sample per step.
    pub trajectory: Vec<TrajectorySample>,
    /// Every successful plan, in order (the first is the initial plan).
    pub plans: Vec<PlanRecord>,
    /// Number of planner calls that failed.
    pub failed_plans: usize,
    /// Every intervention of the safety layer, in order (empty when it is
    /// off or never acted; read as empty from a record written without it).
    #[cfg_attr(feature = "serde", serde(default))]
    pub safety_events: Vec<SafetyEvent>,
    /// Planning wall time over all calls.
    pub planning_time: PlanningTime,
    /// Length of the robot's trajectory (sum of the steps' chords), metres.
    pub traveled_length: f64,
    /// Smallest [`TrajectorySample::clearance`] over the trajectory, metres
    /// (infinite in an empty map; JSON writes that as `null`, read back as
    /// infinity, as a sample's clearance is).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "serde_impl::clearance"))]
    pub min_clearance: f64,
    /// The robot radius the collisions were checked with, metres.
    pub robot_radius: f64,
    /// The planner's name.
    pub planner: String,
    /// The follower's name.
    pub follower: String,
}

impl NavigationRecord {
    /// Number of plans after the initial one.
    pub fn replans(&self) -> usize {
        self.plans.len().saturating_sub(1)
    }

    /// Length of the last plan's path, metres (0 without a plan).
    pub fn final_planned_length(&self) -> f64 {
        self.plans.last().map_or(0.0, |p| p.plan.path.length())
    }

    /// Simulated seconds from the start to reaching the goal (`None` unless reached).
    pub fn time_to_goal(&self) -> Option<f64> {
        match self.outcome {
            Outcome::Reached { t } => Some(t - self.start_time),
            _ => None,
        }
    }

    /// Simulated seconds from the start to the end of the run.
    pub fn duration(&self) -> f64 {
        self.outcome.time() - self.start_time
    }

    /// The smallest gap between the robot's disc and an obstacle,
    /// `min_clearance - robot_radius`, metres (negative or zero after a collision).
    pub fn min_gap(&self) -> f64 {
        self.min_clearance - self.robot_radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planning_time_statistics() {
        let mut p = PlanningTime::default();
        assert_eq!(p.mean(), Duration::ZERO);
        p.add(Duration::from_millis(3));
        p.add(Duration::from_millis(9));
        assert_eq!(p.calls, 2);
        assert_eq!(p.total, Duration::from_millis(12));
        assert_eq!(p.max, Duration::from_millis(9));
        assert_eq!(p.mean(), Duration::from_millis(6));
    }

    #[test]
    fn outcome_names_and_times() {
        assert!(Outcome::Reached { t: 1.0 }.is_reached());
        assert_eq!(Outcome::TimedOut { t: 2.0 }.time(), 2.0);
        let c = Outcome::Collided {
            t: 3.0,
            x: 0.0,
            y: 0.0,
            clearance: 0.1,
            moving: false,
        };
        assert!(c.is_collided() && !c.is_reached());
        assert_eq!(c.name(), "collided");
        assert_eq!(c.collision_kind(), Some("hit while stopped"));
        assert_eq!(Outcome::Reached { t: 1.0 }.collision_kind(), None);
    }
}
