//! Shared proptest strategies and helpers for the sampling-planner tests.
#![allow(dead_code)]

use ddmr_occupancy_grid::{MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, Path, Point, Pose2, World};
use proptest::prelude::*;

/// Side of the random square maps, metres.
pub const SIDE: f64 = 12.0;
/// Cell size of the random maps, metres.
pub const RESOLUTION: f64 = 0.1;
/// Start time of the random scenarios' requests, seconds.
pub const START_TIME: f64 = 0.5;

/// A static obstacle: a disc `(cx, cy, r)` or a box `(x0, y0, w, h)`.
#[derive(Debug, Clone, Copy)]
pub enum StaticObstacle {
    /// Centre and radius.
    Disc(f64, f64, f64),
    /// Lower-left corner and size.
    Box(f64, f64, f64, f64),
}

/// One moving obstacle's description.
#[derive(Debug, Clone, Copy)]
pub struct Mover {
    /// Disc radius (or half side of a square).
    pub size: f64,
    /// A square rather than a disc.
    pub square: bool,
    /// Start of the motion.
    pub from: (f64, f64),
    /// Target of the motion.
    pub to: (f64, f64),
    /// Speed, m/s.
    pub speed: f64,
    /// End-of-path policy.
    pub policy: MotionPolicy,
}

/// A random world with a start and a goal in free space.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The world.
    pub world: World,
    /// Start position (free of everything at [`START_TIME`]).
    pub start: Point,
    /// Goal position (free of the static map).
    pub goal: Point,
}

impl Scenario {
    /// The start as a pose.
    pub fn start_pose(&self) -> Pose2 {
        Pose2::new(self.start.x, self.start.y, 0.0)
    }

    /// The goal as a pose.
    pub fn goal_pose(&self) -> Pose2 {
        Pose2::new(self.goal.x, self.goal.y, 0.0)
    }
}

fn static_obstacle() -> impl Strategy<Value = StaticObstacle> {
    prop_oneof![
        (0.0..SIDE, 0.0..SIDE, 0.2f64..1.5).prop_map(|(x, y, r)| StaticObstacle::Disc(x, y, r)),
        (0.0..SIDE, 0.0..SIDE, 0.1f64..4.0, 0.1f64..4.0).prop_map(|(x, y, w, h)| StaticObstacle::Box(x, y, w, h)),
    ]
}

fn policy() -> impl Strategy<Value = MotionPolicy> {
    prop_oneof![
        Just(MotionPolicy::StopAtTarget),
        Just(MotionPolicy::PingPong),
        Just(MotionPolicy::Loop)
    ]
}

fn mover() -> impl Strategy<Value = Mover> {
    (
        0.3f64..1.2,
        any::<bool>(),
        (0.0..SIDE, 0.0..SIDE),
        (0.0..SIDE, 0.0..SIDE),
        0.1f64..1.5,
        policy(),
    )
        .prop_map(|(size, square, from, to, speed, policy)| Mover {
            size,
            square,
            from,
            to,
            speed,
            policy,
        })
}

/// The static grid with the given obstacles rasterised.
pub fn grid_with(obstacles: &[StaticObstacle]) -> OccupancyGrid {
    let n = (SIDE / RESOLUTION).round() as usize;
    let mut g = OccupancyGrid::new(n, n, RESOLUTION, Point::origin()).expect("valid grid");
    for o in obstacles {
        match *o {
            StaticObstacle::Disc(x, y, r) => {
                let shape = ObstacleShape::disc(r).expect("positive radius");
                g.rasterise(&shape, Point::new(x, y), 0.0, true).expect("finite pose");
            }
            StaticObstacle::Box(x, y, w, h) => {
                g.fill_rect(Point::new(x, y), Point::new(x + w, y + h), true)
                    .expect("finite corners");
            }
        }
    }
    g
}

/// The moving obstacle described by `m`.
pub fn moving_obstacle(m: &Mover) -> MovingObstacle {
    let shape = if m.square {
        ObstacleShape::rectangle(2.0 * m.size, 2.0 * m.size).expect("positive size")
    } else {
        ObstacleShape::disc(m.size).expect("positive radius")
    };
    MovingObstacle::new(
        shape,
        Point::new(m.from.0, m.from.1),
        Point::new(m.to.0, m.to.1),
        m.speed,
    )
    .expect("finite motion")
    .with_policy(m.policy)
}

/// A world from its parts.
pub fn world_with(obstacles: &[StaticObstacle], movers: &[Mover], robot_radius: f64) -> World {
    World::new(grid_with(obstacles), robot_radius)
        .expect("valid radius")
        .with_obstacles(movers.iter().map(moving_obstacle))
}

/// Random worlds: up to 6 static discs and boxes, up to `max_movers` moving
/// obstacles, a robot radius up to 0.3 m, and a start and goal picked from
/// candidate points as the first free ones (start free of everything at
/// [`START_TIME`], goal free of the static map, at least 1 m apart).
pub fn scenario(max_movers: usize) -> impl Strategy<Value = Scenario> {
    (
        prop::collection::vec(static_obstacle(), 0..=6),
        prop::collection::vec(mover(), 0..=max_movers),
        0.0f64..0.3,
        prop::collection::vec((0.2..SIDE - 0.2, 0.2..SIDE - 0.2), 12),
    )
        .prop_filter_map("no free start and goal", |(obstacles, movers, radius, candidates)| {
            let world = world_with(&obstacles, &movers, radius);
            let pts: Vec<Point> = candidates.iter().map(|&(x, y)| Point::new(x, y)).collect();
            let start = *pts.iter().find(|p| world.is_free_at(**p, START_TIME))?;
            let goal = *pts
                .iter()
                .rev()
                .find(|p| world.is_free_static(**p) && (**p - start).norm() >= 1.0)?;
            Some(Scenario { world, start, goal })
        })
}

/// An independent dense check of a timed path: every segment sampled at
/// spacing at most `spacing` (both ends included; the states MATLAB's
/// validator and [`World::segment_is_free_at`] check), each sample at its
/// linearly interpolated time must pass [`World::is_free_at`].
pub fn dense_free(world: &World, path: &Path, spacing: f64) -> bool {
    path.poses().windows(2).zip(path.times().windows(2)).all(|(p, t)| {
        let (a, b) = (Point::new(p[0].x, p[0].y), Point::new(p[1].x, p[1].y));
        let len = (b - a).norm();
        let n = ((len / spacing).ceil() as usize).max(1);
        let inv_n = 1.0 / n as f64;
        (0..=n).all(|i| {
            let s = i as f64 * inv_n;
            world.is_free_at(a + (b - a) * s, t[0] + (t[1] - t[0]) * s)
        })
    })
}

/// A planner with a default iteration limit for requests that set none (or
/// a larger one): the tests' stand-in for a configured limit (limits live in
/// the request alone).
pub struct Limited<P> {
    inner: P,
    max_iterations: usize,
}

impl<P> Limited<P> {
    /// `inner` limited to `max_iterations` per plan.
    pub fn new(inner: P, max_iterations: usize) -> Self {
        Self { inner, max_iterations }
    }
}

impl<P: ddmr_occupancy_grid::Planner> ddmr_occupancy_grid::Planner for Limited<P> {
    fn plan(
        &mut self,
        request: &ddmr_occupancy_grid::PlanRequest<'_>,
    ) -> Result<ddmr_occupancy_grid::Plan, ddmr_occupancy_grid::PlanError> {
        let n = request
            .limits
            .max_iterations
            .map_or(self.max_iterations, |n| n.min(self.max_iterations));
        self.inner.plan(&request.clone().with_max_iterations(n))
    }

    fn name(&self) -> &str {
        self.inner.name()
    }
}

/// The static obstacles of the behaviour tests' cluttered 12 m map.
pub const CLUTTER: [StaticObstacle; 4] = [
    StaticObstacle::Disc(4.0, 4.0, 1.2),
    StaticObstacle::Box(6.0, 1.0, 1.0, 6.0),
    StaticObstacle::Disc(8.5, 9.0, 1.0),
    StaticObstacle::Box(2.0, 7.0, 3.0, 0.8),
];

/// A 1 m square crossing the map's diagonal from (10, 2) to (2, 10) at
/// 0.5 m/s, looping.
pub const CROSSING_SQUARE: Mover = Mover {
    size: 1.0,
    square: true,
    from: (10.0, 2.0),
    to: (2.0, 10.0),
    speed: 0.5,
    policy: MotionPolicy::Loop,
};
