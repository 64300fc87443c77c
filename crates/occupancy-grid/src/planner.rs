//! The `Planner` trait shared by every planner, with its request, path,
//! statistics and plan types.

use std::time::Duration;

use ddmr_kinematics::{Direction, Pose2, angle_diff};

use crate::Point;
use crate::error::PlanError;
use crate::world::World;

/// A path planner: turns a [`PlanRequest`] into a [`Plan`].
///
/// Randomised planners own their `rand_chacha::ChaCha8Rng` (seeded by the
/// caller at construction), so `plan` takes `&mut self` and the same seed
/// gives the same plan.
pub trait Planner {
    /// Plans from `request.start` to `request.goal` in `request.world`.
    ///
    /// # Errors
    /// [`PlanError`]: an invalid request (see [`PlanRequest::validate`]) or
    /// [`PlanError::NoPathFound`] when the limits are reached.
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError>;

    /// A short name for tables and plots.
    fn name(&self) -> &str {
        "planner"
    }
}

/// A boxed planner plans like the planner inside, so a navigator or an
/// experiment can hold `Box<dyn Planner + Send>` chosen at run time.
impl<P: Planner + ?Sized> Planner for Box<P> {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        (**self).plan(request)
    }

    fn name(&self) -> &str {
        (**self).name()
    }
}

/// A planner borrowed mutably plans like the planner itself.
impl<P: Planner + ?Sized> Planner for &mut P {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        (**self).plan(request)
    }

    fn name(&self) -> &str {
        (**self).name()
    }
}

/// When a planner must give up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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

    /// Checks the request: every number finite, tolerances and speed in
    /// range, start and goal inside the map, the robot at the start free of
    /// static and moving obstacles at `start_time`, and at the goal free of
    /// the static map (moving obstacles are not checked at the goal, whose
    /// arrival time is unknown before planning).
    ///
    /// # Errors
    /// [`PlanError::NonFinite`], [`PlanError::InvalidParameter`],
    /// [`PlanError::StartOutsideMap`], [`PlanError::GoalOutsideMap`],
    /// [`PlanError::StartInCollision`], [`PlanError::GoalInCollision`], in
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
            if !value.is_finite() {
                return Err(PlanError::NonFinite { name, value });
            }
        }
        if self.goal_tolerance < 0.0 {
            return Err(PlanError::InvalidParameter {
                name: "goal_tolerance",
                value: self.goal_tolerance,
                reason: "must be zero or positive (metres)",
            });
        }
        if self.nominal_speed <= 0.0 {
            return Err(PlanError::InvalidParameter {
                name: "nominal_speed",
                value: self.nominal_speed,
                reason: "must be greater than zero (m/s); arrival times divide by it",
            });
        }
        if let Some(h) = self.goal_heading_tolerance {
            if !h.is_finite() {
                return Err(PlanError::NonFinite {
                    name: "goal_heading_tolerance",
                    value: h,
                });
            }
            if h < 0.0 {
                return Err(PlanError::InvalidParameter {
                    name: "goal_heading_tolerance",
                    value: h,
                    reason: "must be zero or positive (radians), or None for a free heading",
                });
            }
        }
        let (lo, hi) = self.world.bounds();
        let (s, g) = (self.start_point(), self.goal_point());
        if !self.world.contains(s) {
            return Err(PlanError::StartOutsideMap {
                x: s.x,
                y: s.y,
                min_x: lo.x,
                min_y: lo.y,
                max_x: hi.x,
                max_y: hi.y,
            });
        }
        if !self.world.contains(g) {
            return Err(PlanError::GoalOutsideMap {
                x: g.x,
                y: g.y,
                min_x: lo.x,
                min_y: lo.y,
                max_x: hi.x,
                max_y: hi.y,
            });
        }
        if !self.world.is_free_at(s, self.start_time) {
            return Err(PlanError::StartInCollision {
                x: s.x,
                y: s.y,
                t: self.start_time,
                clearance: self.world.clearance_at(s, self.start_time),
                robot_radius: self.world.robot_radius(),
            });
        }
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

/// A planned path: poses, a driving direction per segment and an arrival
/// time per pose.
///
/// Invariant (checked by [`Path::new`]): `directions.len() ==
/// poses.len() - 1` (0 for an empty path) and `times.len() == poses.len()`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Path {
    /// The poses, start first.
    pub poses: Vec<Pose2>,
    /// Direction of segment `i` (from pose `i` to pose `i + 1`).
    pub directions: Vec<Direction>,
    /// Arrival time at each pose, seconds.
    pub times: Vec<f64>,
}

impl Path {
    /// A path from its parts.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] when the lengths do not match.
    pub fn new(poses: Vec<Pose2>, directions: Vec<Direction>, times: Vec<f64>) -> Result<Self, PlanError> {
        let segments = poses.len().saturating_sub(1);
        if directions.len() != segments {
            return Err(PlanError::InvalidParameter {
                name: "directions.len()",
                value: directions.len() as f64,
                reason: "a path needs one direction per segment, poses.len() - 1",
            });
        }
        if times.len() != poses.len() {
            return Err(PlanError::InvalidParameter {
                name: "times.len()",
                value: times.len() as f64,
                reason: "a path needs one arrival time per pose",
            });
        }
        Ok(Self {
            poses,
            directions,
            times,
        })
    }

    /// A path through `poses` with the given directions, timed by arc
    /// length at `speed` m/s from `start_time`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for mismatched lengths or a speed that
    /// is not positive, [`PlanError::NonFinite`] for a non-finite time or speed.
    pub fn timed(
        poses: Vec<Pose2>,
        directions: Vec<Direction>,
        start_time: f64,
        speed: f64,
    ) -> Result<Self, PlanError> {
        check_timing(start_time, speed)?;
        let mut times = Vec::with_capacity(poses.len());
        let mut t = start_time;
        for (i, p) in poses.iter().enumerate() {
            if i > 0 {
                t += poses[i - 1].distance(p) / speed;
            }
            times.push(t);
        }
        Self::new(poses, directions, times)
    }

    /// A forward path through `points`, each pose heading along the segment
    /// leaving it (the last along the segment reaching it), timed at
    /// `speed` m/s from `start_time`. What the RRTs return.
    ///
    /// # Errors
    /// As [`Path::timed`].
    pub fn from_points(points: &[Point], start_time: f64, speed: f64) -> Result<Self, PlanError> {
        let n = points.len();
        // Heading of each non-degenerate segment; a pose takes the heading of
        // the first real segment leaving it, else of the last one reaching it.
        let seg: Vec<Option<f64>> = points
            .windows(2)
            .map(|w| {
                let d = w[1] - w[0];
                (d.x != 0.0 || d.y != 0.0).then(|| d.y.atan2(d.x))
            })
            .collect();
        let mut heading = vec![None; n];
        let mut next = None;
        for i in (0..n).rev() {
            if let Some(h) = seg.get(i).copied().flatten() {
                next = Some(h);
            }
            heading[i] = next;
        }
        let mut prev = 0.0;
        let poses = points
            .iter()
            .zip(&heading)
            .map(|(p, h)| {
                let h = h.unwrap_or(prev);
                prev = h;
                Pose2::new(p.x, p.y, h)
            })
            .collect();
        Self::timed(poses, vec![Direction::Forward; n.saturating_sub(1)], start_time, speed)
    }

    /// Number of poses.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// Whether the path has no pose.
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The positions of the poses.
    pub fn points(&self) -> Vec<Point> {
        self.poses.iter().map(|p| Point::new(p.x, p.y)).collect()
    }

    /// Total Euclidean length of the polyline through the poses, metres.
    pub fn length(&self) -> f64 {
        self.poses.windows(2).map(|w| w[0].distance(&w[1])).sum()
    }

    /// Time from the first to the last pose, seconds (0 for fewer than two poses).
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Sum of absolute heading changes between consecutive poses, radians:
    /// a smoothness figure (lower is smoother).
    pub fn heading_changes(&self) -> f64 {
        self.poses
            .windows(2)
            .map(|w| angle_diff(w[1].theta, w[0].theta).abs())
            .sum()
    }

    /// Number of direction switches (cusps) along the path.
    pub fn cusps(&self) -> usize {
        self.directions.windows(2).filter(|w| w[0] != w[1]).count()
    }

    /// Smallest [`World::clearance_at`] over the poses at their arrival
    /// times (infinite for an empty path). Resample first for a figure
    /// that covers the segments densely.
    pub fn min_clearance(&self, world: &World) -> f64 {
        self.poses
            .iter()
            .zip(&self.times)
            .map(|(p, &t)| world.clearance_at(Point::new(p.x, p.y), t))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether every segment passes [`World::segment_is_free_at`] at its times.
    pub fn is_free_in(&self, world: &World, validation_distance: f64) -> bool {
        (0..self.poses.len().saturating_sub(1)).all(|i| {
            let (a, b) = (&self.poses[i], &self.poses[i + 1]);
            world.segment_is_free_at(
                Point::new(a.x, a.y),
                self.times[i],
                Point::new(b.x, b.y),
                self.times[i + 1],
                validation_distance,
            )
        })
    }

    /// The path densified so that consecutive poses are at most `spacing`
    /// apart: every segment is split into `ceil(length / spacing)` equal
    /// parts, and every original pose (corners and cusps included) is
    /// kept, so the geometry and the length are unchanged. Positions and
    /// times are interpolated linearly, headings along the shorter arc, and
    /// each new segment keeps its original segment's direction.
    ///
    /// # Errors
    /// [`PlanError::NonFinite`] or [`PlanError::InvalidParameter`] for a
    /// spacing that is not positive and finite, or one so small relative to
    /// the path that more than 100 million poses would result.
    pub fn resample(&self, spacing: f64) -> Result<Path, PlanError> {
        if !spacing.is_finite() {
            return Err(PlanError::NonFinite {
                name: "spacing",
                value: spacing,
            });
        }
        if spacing <= 0.0 {
            return Err(PlanError::InvalidParameter {
                name: "spacing",
                value: spacing,
                reason: "the resampling spacing must be greater than zero (metres)",
            });
        }
        const MAX_POSES: f64 = 1e8;
        let parts: Vec<f64> = self
            .poses
            .windows(2)
            .map(|w| (w[0].distance(&w[1]) / spacing).ceil().max(1.0))
            .collect();
        let total: f64 = parts.iter().sum::<f64>() + 1.0;
        if total.is_nan() || total > MAX_POSES {
            return Err(PlanError::InvalidParameter {
                name: "spacing",
                value: spacing,
                reason: "too small for this path: it would create more than 1e8 poses",
            });
        }
        let Some(first) = self.poses.first() else {
            return Ok(self.clone());
        };
        let n = total as usize;
        let mut poses = Vec::with_capacity(n);
        let mut times = Vec::with_capacity(n);
        let mut directions = Vec::with_capacity(n.saturating_sub(1));
        poses.push(*first);
        times.push(self.times[0]);
        for (i, &m) in parts.iter().enumerate() {
            let m = m as usize;
            let (a, b) = (&self.poses[i], &self.poses[i + 1]);
            let (ta, tb) = (self.times[i], self.times[i + 1]);
            for k in 1..m {
                let u = k as f64 / m as f64;
                poses.push(a.lerp(b, u));
                times.push(ta + u * (tb - ta));
            }
            poses.push(*b);
            times.push(tb);
            directions.extend(std::iter::repeat_n(self.directions[i], m));
        }
        Path::new(poses, directions, times)
    }
}

fn check_timing(start_time: f64, speed: f64) -> Result<(), PlanError> {
    if !start_time.is_finite() {
        return Err(PlanError::NonFinite {
            name: "start_time",
            value: start_time,
        });
    }
    if !speed.is_finite() {
        return Err(PlanError::NonFinite {
            name: "speed",
            value: speed,
        });
    }
    if speed <= 0.0 {
        return Err(PlanError::InvalidParameter {
            name: "speed",
            value: speed,
            reason: "must be greater than zero (m/s) to turn arc length into time",
        });
    }
    Ok(())
}

/// The simplest [`Planner`]: the straight segment from start to goal,
/// checked with [`World::segment_is_free_at`] at the request's timing. A
/// baseline for experiments and a reference implementation of the trait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    validation_distance: f64,
}

impl StraightLine {
    /// A straight-line planner checking states every `validation_distance`
    /// metres (the paper uses 0.01 m in world 1 and 1 m in world 2).
    ///
    /// # Errors
    /// [`PlanError::NonFinite`] or [`PlanError::InvalidParameter`] for a
    /// validation distance that is not positive and finite.
    pub fn new(validation_distance: f64) -> Result<Self, PlanError> {
        if !validation_distance.is_finite() {
            return Err(PlanError::NonFinite {
                name: "validation_distance",
                value: validation_distance,
            });
        }
        if validation_distance <= 0.0 {
            return Err(PlanError::InvalidParameter {
                name: "validation_distance",
                value: validation_distance,
                reason: "must be greater than zero (metres between checked states)",
            });
        }
        Ok(Self { validation_distance })
    }
}

impl Planner for StraightLine {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let clock = std::time::Instant::now();
        request.validate()?;
        let (a, b) = (request.start_point(), request.goal_point());
        let t_b = request.time_at((b - a).norm());
        let mut stats = PlanStats {
            iterations: 1,
            nodes: 1,
            ..PlanStats::default()
        };
        if !request
            .world
            .segment_is_free_at(a, request.start_time, b, t_b, self.validation_distance)
        {
            return Err(PlanError::NoPathFound {
                iterations: 1,
                nodes: 1,
                wall_time: clock.elapsed(),
                reason: "the straight segment from start to goal is blocked".into(),
            });
        }
        stats.nodes = 2;
        stats.tree_edges.push((a, b));
        let path = Path::from_points(&[a, b], request.start_time, request.nominal_speed)?;
        stats.wall_time = clock.elapsed();
        Ok(Plan::new(path, stats))
    }

    fn name(&self) -> &str {
        "straight-line"
    }
}

/// What a planner reports besides the path.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct PlanStats {
    /// Iterations performed (samples drawn, or nodes expanded).
    pub iterations: usize,
    /// Nodes in the (start) search tree.
    pub nodes: usize,
    /// Nodes in the goal tree of a bidirectional planner (0 otherwise).
    pub nodes_goal_tree: usize,
    /// Wall-clock planning time.
    pub wall_time: Duration,
    /// The search tree's edges, for plotting (may be left empty).
    pub tree_edges: Vec<(Point, Point)>,
}

impl PlanStats {
    /// Empty statistics.
    pub fn new() -> Self {
        Self::default()
    }
}

/// A planner's result: the path and how it was found.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Plan {
    /// The path, after any post-processing the planner does.
    pub path: Path,
    /// Search statistics.
    pub stats: PlanStats,
    /// Length of the path before post-processing (smoothing, shortcutting), metres.
    pub raw_length: f64,
}

impl Plan {
    /// A plan whose raw length is the path's length.
    pub fn new(path: Path, stats: PlanStats) -> Self {
        let raw_length = path.length();
        Self {
            path,
            stats,
            raw_length,
        }
    }

    /// With the length measured before post-processing.
    #[must_use]
    pub fn with_raw_length(mut self, raw_length: f64) -> Self {
        self.raw_length = raw_length;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::OccupancyGrid;
    use approx::assert_abs_diff_eq;
    use core::f64::consts::FRAC_PI_2;

    fn square_path() -> Path {
        let pts = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0)];
        Path::from_points(&pts, 1.0, 0.5).unwrap()
    }

    #[test]
    fn boxed_and_borrowed_planners_delegate() {
        let grid = OccupancyGrid::new(50, 50, 0.1, Point::origin()).unwrap();
        let world = World::new(grid, 0.1).unwrap();
        let req = PlanRequest::new(&world, Pose2::new(0.5, 0.5, 0.0), Pose2::new(4.0, 3.0, 0.0));
        let mut direct = StraightLine::new(0.05).unwrap();
        let expected = direct.plan(&req).unwrap().path;
        let mut boxed: Box<dyn Planner + Send> = Box::new(StraightLine::new(0.05).unwrap());
        assert_eq!(boxed.name(), "straight-line");
        assert_eq!(boxed.plan(&req).unwrap().path, expected);
        let mut inner = StraightLine::new(0.05).unwrap();
        let mut borrowed = &mut inner;
        assert_eq!(<&mut StraightLine as Planner>::name(&borrowed), "straight-line");
        assert_eq!(
            <&mut StraightLine as Planner>::plan(&mut borrowed, &req).unwrap().path,
            expected
        );
    }

    #[test]
    fn path_figures() {
        let p = square_path();
        assert_abs_diff_eq!(p.length(), 4.0);
        assert_abs_diff_eq!(p.duration(), 8.0);
        assert_eq!(p.times, vec![1.0, 5.0, 9.0]);
        assert_abs_diff_eq!(p.poses[0].theta, 0.0);
        assert_abs_diff_eq!(p.poses[1].theta, FRAC_PI_2);
        assert_abs_diff_eq!(p.poses[2].theta, FRAC_PI_2);
        assert_abs_diff_eq!(p.heading_changes(), FRAC_PI_2);
        assert_eq!(p.cusps(), 0);
    }

    #[test]
    fn resample_keeps_length_and_ends() {
        let p = square_path();
        let r = p.resample(0.3).unwrap();
        assert_abs_diff_eq!(r.length(), 4.0, epsilon = 1e-9);
        assert_eq!(r.poses.first(), p.poses.first());
        assert_eq!(r.poses.last(), p.poses.last());
        assert_eq!(r.directions.len(), r.poses.len() - 1);
        // Each 2 m side in ceil(2 / 0.3) = 7 parts, the corner kept.
        assert_eq!(r.len(), 15);
        assert_eq!(r.poses[7], p.poses[1]);
        assert_abs_diff_eq!(r.times[7], 5.0, epsilon = 1e-12);
        for w in r.poses.windows(2) {
            assert!(w[0].distance(&w[1]) <= 0.3 + 1e-9);
        }
        assert!(matches!(
            p.resample(0.0),
            Err(PlanError::InvalidParameter { name: "spacing", .. })
        ));
        assert!(matches!(p.resample(f64::NAN), Err(PlanError::NonFinite { .. })));
    }

    #[test]
    fn resample_keeps_cusps() {
        let poses = vec![
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(1.0, 0.0, 0.0),
            Pose2::new(0.25, 0.0, 0.0),
        ];
        let p = Path::timed(poses, vec![Direction::Forward, Direction::Reverse], 0.0, 1.0).unwrap();
        let r = p.resample(0.4).unwrap();
        assert!(r.poses.iter().any(|q| (q.x - 1.0).abs() < 1e-12));
        assert_eq!(r.cusps(), 1);
        assert_abs_diff_eq!(r.length(), 1.75, epsilon = 1e-9);
    }

    #[test]
    fn path_new_checks_lengths() {
        let poses = vec![Pose2::default(); 3];
        assert!(Path::new(poses.clone(), vec![Direction::Forward; 2], vec![0.0; 3]).is_ok());
        assert!(matches!(
            Path::new(poses.clone(), vec![Direction::Forward; 3], vec![0.0; 3]),
            Err(PlanError::InvalidParameter {
                name: "directions.len()",
                ..
            })
        ));
        assert!(matches!(
            Path::new(poses, vec![Direction::Forward; 2], vec![0.0; 2]),
            Err(PlanError::InvalidParameter {
                name: "times.len()",
                ..
            })
        ));
        assert!(matches!(
            Path::from_points(&[], 0.0, 0.0),
            Err(PlanError::InvalidParameter { .. })
        ));
    }

    #[test]
    fn validate_reports_each_problem() {
        let mut g = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
        g.set_cell(5, 5, true).unwrap();
        let w = World::new(g, 0.5).unwrap();
        let ok = PlanRequest::new(&w, Pose2::new(1.5, 1.5, 0.0), Pose2::new(8.5, 8.5, 0.0));
        assert_eq!(ok.validate(), Ok(()));
        let bad = ok.clone().with_goal_tolerance(-1.0).validate();
        assert!(matches!(
            bad,
            Err(PlanError::InvalidParameter {
                name: "goal_tolerance",
                ..
            })
        ));
        let bad = ok.clone().with_nominal_speed(0.0).validate();
        assert!(matches!(
            bad,
            Err(PlanError::InvalidParameter {
                name: "nominal_speed",
                ..
            })
        ));
        let bad = ok.clone().with_start_time(f64::NAN).validate();
        assert!(matches!(bad, Err(PlanError::NonFinite { name: "start_time", .. })));
        let bad = ok.clone().with_goal_heading_tolerance(Some(-0.1)).validate();
        assert!(matches!(
            bad,
            Err(PlanError::InvalidParameter {
                name: "goal_heading_tolerance",
                ..
            })
        ));
        let mut r = ok.clone();
        r.start = Pose2::new(-1.0, 1.0, 0.0);
        assert!(matches!(r.validate(), Err(PlanError::StartOutsideMap { .. })));
        let mut r = ok.clone();
        r.goal = Pose2::new(1.0, 11.0, 0.0);
        assert!(matches!(r.validate(), Err(PlanError::GoalOutsideMap { .. })));
        let mut r = ok.clone();
        r.start = Pose2::new(5.5, 5.5, 0.0);
        assert!(matches!(r.validate(), Err(PlanError::StartInCollision { .. })));
        let mut r = ok;
        r.goal = Pose2::new(5.5, 5.5, 0.0);
        assert!(matches!(r.validate(), Err(PlanError::GoalInCollision { .. })));
    }
}
