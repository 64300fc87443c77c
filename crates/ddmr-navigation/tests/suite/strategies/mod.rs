//! Shared test support for the navigation tests: small deterministic test
//! planners (the workspace's real planners are exercised in
//! `paper_worlds.rs`) and proptest strategies.
#![allow(dead_code)]

use std::time::Instant;

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_occupancy_grid::{
    Goal, MovingObstacle, ObstacleShape, OccupancyGrid, Path, Plan, PlanError, PlanRequest, PlanStats, Planner, Point,
    StopReason, World,
};
use proptest::prelude::*;

/// The paper's robot with wheels limited to 40 rad/s (top speed 1.32 m/s).
pub fn robot() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(40.0).expect("valid limit")
}

fn no_path(reason: StopReason, clock: Instant) -> PlanError {
    let mut stats = PlanStats::new();
    stats.iterations = 1;
    stats.nodes = 1;
    stats.wall_time = clock.elapsed();
    PlanError::no_path(reason, stats)
}

/// The straight segment from start to goal if it is free in space-time,
/// else the shortest free two-segment detour through one of a fixed set of
/// waypoints (offsets of 1 to 8 m either side of the line, a quarter, half
/// and three quarters of the way). Deterministic; enough to steer round one
/// obstacle.
#[derive(Debug, Clone, Copy)]
pub struct DetourPlanner {
    pub validation_distance: f64,
    pub detours: bool,
}

impl DetourPlanner {
    pub fn new() -> Self {
        Self {
            validation_distance: 0.05,
            detours: true,
        }
    }

    /// Only the straight segment.
    pub fn straight() -> Self {
        Self {
            validation_distance: 0.05,
            detours: false,
        }
    }
}

impl Planner for DetourPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let clock = Instant::now();
        request.validate()?;
        let (a, b) = (request.start_point(), request.goal_point());
        let timed = |pts: &[Point]| Path::from_points(pts, request.start_time, request.nominal_speed);
        let direct = timed(&[a, b])?;
        if request.world.path_is_free(&direct, self.validation_distance) {
            return Ok(Plan::new(direct, PlanStats::new()));
        }
        if !self.detours {
            return Err(no_path(StopReason::Blocked, clock));
        }
        let d = b - a;
        let len = d.norm();
        if len == 0.0 {
            return Err(no_path(StopReason::Blocked, clock));
        }
        let normal = nalgebra::Vector2::new(-d.y, d.x) / len;
        let mut best: Option<Path> = None;
        for along in [0.25, 0.5, 0.75] {
            for offset in [1.0, -1.0, 2.0, -2.0, 3.0, -3.0, 4.0, -4.0, 6.0, -6.0, 8.0, -8.0] {
                let w = a + d * along + normal * offset;
                if !request.world.contains(w) {
                    continue;
                }
                let path = timed(&[a, w, b])?;
                if best.as_ref().is_some_and(|p| p.length() <= path.length()) {
                    continue;
                }
                if request.world.path_is_free(&path, self.validation_distance) {
                    best = Some(path);
                }
            }
        }
        match best {
            Some(path) => Ok(Plan::new(path, PlanStats::new())),
            None => Err(no_path(StopReason::Exhausted, clock)),
        }
    }

    fn name(&self) -> &str {
        "detour"
    }
}

/// A planner that returns the straight segment without checking anything:
/// to test that collisions are detected.
#[derive(Debug, Clone, Copy, Default)]
pub struct BlindPlanner;

impl Planner for BlindPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let path = Path::from_points(
            &[request.start_point(), request.goal_point()],
            request.start_time,
            request.nominal_speed,
        )?;
        Ok(Plan::new(path, PlanStats::new()))
    }

    fn name(&self) -> &str {
        "blind"
    }
}

/// A planner that always fails.
#[derive(Debug, Clone, Copy, Default)]
pub struct FailingPlanner;

impl Planner for FailingPlanner {
    fn plan(&mut self, _request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        // This planner always fails.
        Err(PlanError::no_path(StopReason::Exhausted, PlanStats::new()))
    }
}

/// An empty `w` x `h` metre map at 0.1 m with a disc robot of 0.2 m.
pub fn empty_world(w: f64, h: f64) -> World {
    let grid = OccupancyGrid::new(
        (w * 10.0).round() as usize,
        (h * 10.0).round() as usize,
        0.1,
        Point::origin(),
    )
    .expect("valid grid");
    World::new(grid, 0.2).expect("valid radius")
}

/// A disc obstacle.
pub fn disc(radius: f64, from: (f64, f64), to: (f64, f64), speed: f64) -> MovingObstacle {
    MovingObstacle::new(
        ObstacleShape::disc(radius).expect("valid radius"),
        Point::new(from.0, from.1),
        Point::new(to.0, to.1),
        speed,
    )
    .expect("valid motion")
}

/// A fixed goal with tolerance 0.5 m.
pub fn fixed_goal(x: f64, y: f64) -> Goal {
    Goal::fixed(Point::new(x, y), 0.5).expect("valid goal")
}

/// The heading from `a` to `b`.
pub fn heading(a: Point, b: Point) -> f64 {
    libm::atan2(b.y - a.y, b.x - a.x)
}

/// A moving disc: (from, to, speed, radius).
pub type DiscSpec = ((f64, f64), (f64, f64), f64, f64);
/// A moving axis-aligned rectangle: (from, to, speed, (width, height)).
pub type RectSpec = ((f64, f64), (f64, f64), f64, (f64, f64));

/// One random scenario in a 20 m x 12 m map: a few occupied blocks, up to
/// two moving discs and an axis-aligned rectangle, a start and a goal.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub blocks: Vec<(f64, f64)>,
    pub discs: Vec<DiscSpec>,
    pub rect: Option<RectSpec>,
    pub start: (f64, f64),
    pub goal: (f64, f64),
}

impl Scenario {
    pub fn world(&self) -> World {
        let mut grid = OccupancyGrid::new(200, 120, 0.1, Point::origin()).expect("valid grid");
        for &(x, y) in &self.blocks {
            grid.fill_rect(Point::new(x, y), Point::new(x + 0.6, y + 0.6), true)
                .expect("in map");
        }
        let mut world = World::new(grid, 0.2).expect("valid radius");
        for &(from, to, speed, radius) in &self.discs {
            world.add_obstacle(disc(radius, from, to, speed));
        }
        if let Some((from, to, speed, (w, h))) = self.rect {
            let shape = ObstacleShape::rectangle(w, h).expect("valid sides");
            world.add_obstacle(
                MovingObstacle::new(shape, Point::new(from.0, from.1), Point::new(to.0, to.1), speed).expect("valid"),
            );
        }
        world
    }
}

fn xy(x: std::ops::Range<f64>, y: std::ops::Range<f64>) -> impl Strategy<Value = (f64, f64)> {
    (x, y)
}

/// Random scenarios whose start is free at t = 0 (blocks and obstacles
/// kept away from the start).
pub fn scenario() -> impl Strategy<Value = Scenario> {
    (
        proptest::collection::vec(xy(6.0..18.0, 1.0..11.0), 0..4),
        proptest::collection::vec(
            (
                xy(6.0..18.0, 0.0..12.0),
                xy(0.0..20.0, 0.0..12.0),
                0.0f64..1.0,
                0.3f64..1.5,
            ),
            0..3,
        ),
        proptest::option::of((
            xy(8.0..18.0, 0.0..12.0),
            xy(0.0..20.0, 0.0..12.0),
            0.0f64..0.8,
            (xy(0.5..3.0, 0.5..3.0)),
        )),
        xy(1.0..3.0, 2.0..10.0),
        xy(15.0..19.0, 1.0..11.0),
    )
        .prop_map(|(blocks, discs, rect, start, goal)| Scenario {
            blocks,
            discs,
            rect,
            start,
            goal,
        })
}

/// A random start pose for a given position.
pub fn pose_at(p: (f64, f64), theta: f64) -> Pose2 {
    Pose2::new(p.0, p.1, theta)
}
