//! [`PlanRequest`] and [`PlanLimits`]: one planning query.

use std::time::Duration;

use ddmr_kinematics::{Pose2, angle_diff, validate};

use crate::Point;
use crate::error::PlanError;
use crate::footprint::FootprintRule;
use crate::world::World;

/// When a planner must give up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct PlanLimits {
    /// Maximum iterations (samples for RRTs, expansions for A*); `None` =
    /// the planner's own default.
    pub max_iterations: Option<usize>,
    /// Maximum wall-clock time; `None` = unlimited.
    pub max_wall_time: Option<Duration>,
}

impl PlanLimits {
    /// No limits beyond each planner's own defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// With an iteration limit.
    #[must_use]
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = Some(n);
        self
    }

    /// With a wall-time limit.
    #[must_use]
    pub fn with_max_wall_time(mut self, d: Duration) -> Self {
        self.max_wall_time = Some(d);
        self
    }
}

/// One planning query. Build it with [`PlanRequest::new`] and the `with_*`
/// builders; planners call [`PlanRequest::validate`] first.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct PlanRequest<'a> {
    /// The world to plan in.
    pub world: &'a World,
    /// Start pose.
    pub start: Pose2,
    /// Goal pose; its heading is used by planners that care (Hybrid A*)
    /// and ignored by the RRTs.
    pub goal: Pose2,
    /// Position tolerance at the goal, metres (default 0.5).
    pub goal_tolerance: f64,
    /// Heading tolerance at the goal, radians; `None` = heading free (default).
    pub goal_heading_tolerance: Option<f64>,
    /// Time at the start pose, seconds (default 0). Arrival times along the
    /// path are `start_time + arc length / nominal_speed`.
    pub start_time: f64,
    /// Speed used to turn arc length into arrival times against moving
    /// obstacles, m/s (default 1, the paper's mean linear velocity in its Fig. 15).
    pub nominal_speed: f64,
    /// Iteration and wall-time limits.
    pub limits: PlanLimits,
}

impl<'a> PlanRequest<'a> {
    /// Default goal tolerance, metres.
    pub const DEFAULT_GOAL_TOLERANCE: f64 = 0.5;
    /// Default nominal speed, m/s.
    pub const DEFAULT_NOMINAL_SPEED: f64 = 1.0;

    /// A request with the defaults documented on each field.
    pub fn new(world: &'a World, start: Pose2, goal: Pose2) -> Self {
        Self {
            world,
            start,
            goal,
            goal_tolerance: Self::DEFAULT_GOAL_TOLERANCE,
            goal_heading_tolerance: None,
            start_time: 0.0,
            nominal_speed: Self::DEFAULT_NOMINAL_SPEED,
            limits: PlanLimits::default(),
        }
    }

    /// With a goal position tolerance in metres.
    #[must_use]
    pub fn with_goal_tolerance(mut self, tolerance: f64) -> Self {
        self.goal_tolerance = tolerance;
        self
    }

    /// With a goal heading tolerance in radians (`None` = heading free).
    #[must_use]
    pub fn with_goal_heading_tolerance(mut self, tolerance: Option<f64>) -> Self {
        self.goal_heading_tolerance = tolerance;
        self
    }

    /// With a start time in seconds.
    #[must_use]
    pub fn with_start_time(mut self, t: f64) -> Self {
        self.start_time = t;
        self
    }

    /// With a nominal speed in m/s.
    #[must_use]
    pub fn with_nominal_speed(mut self, speed: f64) -> Self {
        self.nominal_speed = speed;
        self
    }

    /// With limits.
    #[must_use]
    pub fn with_limits(mut self, limits: PlanLimits) -> Self {
        self.limits = limits;
        self
    }

    /// With an iteration limit.
    #[must_use]
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.limits.max_iterations = Some(n);
        self
    }

    /// With a wall-time limit.
    #[must_use]
    pub fn with_max_wall_time(mut self, d: Duration) -> Self {
        self.limits.max_wall_time = Some(d);
        self
    }

    /// The start position.
    pub fn start_point(&self) -> Point {
        Point::new(self.start.x, self.start.y)
    }

    /// The goal position.
    pub fn goal_point(&self) -> Point {
        Point::new(self.goal.x, self.goal.y)
    }

    /// Arrival time after travelling `arc_length` metres from the start.
    pub fn time_at(&self, arc_length: f64) -> f64 {
        self.start_time + arc_length / self.nominal_speed
    }

    /// Whether `pose` satisfies the goal's position (and, if set, heading) tolerance.
    pub fn is_goal_reached(&self, pose: &Pose2) -> bool {
        let pos_ok = pose.distance(&self.goal) <= self.goal_tolerance;
        match self.goal_heading_tolerance {
            Some(h) => pos_ok && angle_diff(pose.theta, self.goal.theta).abs() <= h,
            None => pos_ok,
        }
    }

    /// Whether the footprint fits the static map at the goal at some
    /// heading: the goal's own first, then every degree (within the goal's
    /// heading tolerance, when one is set).
    fn goal_fits_at_some_heading(&self) -> bool {
        let goal = self.goal;
        let tolerance = self.goal_heading_tolerance.unwrap_or(std::f64::consts::PI);
        (0..=360u32).any(|k| {
            // 0, +1, -1, +2, -2, ... degrees from the goal's heading.
            let step = f64::from(k.div_ceil(2)).to_radians();
            let d = if k % 2 == 1 { step } else { -step };
            d.abs() <= tolerance
                && self
                    .world
                    .is_pose_free_static(Pose2::new(goal.x, goal.y, goal.theta + d))
        })
    }

    /// Checks the request: every number finite, tolerances and speed in
    /// range (the speed large enough that arrival times over the map's
    /// diagonal are finite), start and goal inside the map, the robot at the start free of
    /// static and moving obstacles at `start_time`, and at the goal free of
    /// the static map (moving obstacles are not checked at the goal, whose
    /// arrival time is unknown before planning). Under the default
    /// [`FootprintRule::CellCentres`] start and goal are checked with the
    /// footprint's circumscribed disc; under [`FootprintRule::CellSquares`]
    /// the footprint itself is, at the start pose and at the goal at some
    /// heading (the goal's, else every degree within its heading tolerance).
    ///
    /// # Errors
    /// [`PlanError::Param`] naming the field,
    /// [`PlanError::StartOutsideMap`], [`PlanError::StartInCollision`],
    /// [`PlanError::GoalOutsideMap`], [`PlanError::GoalInCollision`], in
    /// that order of checking.
    pub fn validate(&self) -> Result<(), PlanError> {
        let numbers = [
            ("start.x", self.start.x),
            ("start.y", self.start.y),
            ("start.theta", self.start.theta),
            ("goal.x", self.goal.x),
            ("goal.y", self.goal.y),
            ("goal.theta", self.goal.theta),
            ("goal_tolerance", self.goal_tolerance),
            ("start_time", self.start_time),
            ("nominal_speed", self.nominal_speed),
        ];
        for (name, value) in numbers {
            validate::finite(name, value)?;
        }
        validate::non_negative(
            "goal_tolerance",
            self.goal_tolerance,
            "pass the goal position tolerance in metres",
        )?;
        validate::positive(
            "nominal_speed",
            self.nominal_speed,
            "pass the speed in m/s that turns arc length into arrival times",
        )?;
        // Arrival times along a path as long as the map's diagonal must
        // stay finite (a path with infinite times is no path).
        let (lo, hi) = self.world.bounds();
        let diagonal = (hi - lo).norm();
        if !self.time_at(diagonal).is_finite() {
            return Err(validate::ParamError::new(
                "nominal_speed",
                self.nominal_speed,
                validate::Expected::AtLeast {
                    min: diagonal / (f64::MAX - self.start_time.abs()),
                },
                "the speed is so small that arrival times over the map's diagonal overflow; pass a realistic speed in m/s",
            )
            .into());
        }
        if let Some(h) = self.goal_heading_tolerance {
            validate::non_negative(
                "goal_heading_tolerance",
                h,
                "pass the heading tolerance in radians, or None for a free heading",
            )?;
        }
        let (s, g) = (self.start_point(), self.goal_point());
        if self.world.footprint_rule() == FootprintRule::CellSquares {
            self.world.check_start_pose(self.start, self.start_time)?;
            self.world.check_goal_inside(g)?;
            if !self.goal_fits_at_some_heading() {
                return Err(PlanError::GoalInCollision {
                    x: g.x,
                    y: g.y,
                    clearance: self.world.distance_field().clearance(g),
                    robot_radius: self.world.robot_radius(),
                });
            }
            return Ok(());
        }
        self.world.check_start(s, self.start_time)?;
        self.world.check_goal_inside(g)?;
        if !self.world.is_free_static(g) {
            return Err(PlanError::GoalInCollision {
                x: g.x,
                y: g.y,
                clearance: self.world.distance_field().clearance(g),
                robot_radius: self.world.robot_radius(),
            });
        }
        Ok(())
    }
}
