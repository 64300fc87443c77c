//! The two worlds of the paper's section IV.D.
//!
//! Hassan, Abed and Al-Hussaibi give the map size (100 x 100), the start,
//! the obstacles' initial positions and the points they move toward, and
//! the goal points. They give no obstacle shape, size or speed, no goal
//! speed, no map resolution and no robot size; those are the fields of
//! [`PaperWorldConfig`], whose defaults are this crate's choices (recorded in
//! `docs/paper-reproduction.md`).

use crate::Point;
use crate::error::{GridError, positive};
use crate::grid::OccupancyGrid;
use crate::motion::{Goal, LinearMotion, MotionPolicy, MovingObstacle};
use crate::shape::ObstacleShape;
use crate::world::World;

/// Side of the paper's square map, metres.
pub const PAPER_MAP_SIZE: f64 = 100.0;

/// World 1 ("dynamic environment"): start.
pub const WORLD1_START: Point = Point::new(20.0, 10.0);
/// World 1: obstacles' (initial position, point moved toward).
pub const WORLD1_OBSTACLES: [(Point, Point); 3] = [
    (Point::new(40.0, 30.0), Point::new(10.0, 10.0)),
    (Point::new(80.0, 70.0), Point::new(10.0, 15.0)),
    (Point::new(50.0, 90.0), Point::new(10.0, 20.0)),
];
/// World 1: the goal points of Table I, in order.
pub const WORLD1_GOALS: [Point; 5] = [
    Point::new(95.0, 90.0),
    Point::new(80.0, 65.0),
    Point::new(55.0, 75.0),
    Point::new(70.0, 50.0),
    Point::new(60.0, 60.0),
];

/// World 2 ("dynamic environment with moving target"): start.
pub const WORLD2_START: Point = Point::new(20.0, 20.0);
/// World 2: obstacles' (initial position, point moved toward).
pub const WORLD2_OBSTACLES: [(Point, Point); 3] = [
    (Point::new(40.0, 30.0), Point::new(80.0, 40.0)),
    (Point::new(60.0, 60.0), Point::new(20.0, 50.0)),
    (Point::new(50.0, 90.0), Point::new(80.0, 80.0)),
];
/// World 2: the goals' initial positions (Table II), in order.
pub const WORLD2_GOALS: [Point; 5] = [
    Point::new(80.0, 40.0),
    Point::new(65.0, 70.0),
    Point::new(90.0, 50.0),
    Point::new(45.0, 60.0),
    Point::new(75.0, 80.0),
];
/// World 2: the point every goal moves toward.
pub const WORLD2_GOAL_TARGET: Point = Point::new(10.0, 10.0);

/// The choices the paper leaves open. `Default` gives this crate's values.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PaperWorldConfig {
    /// Cell side, metres (default 0.1: a 1000 x 1000 grid).
    pub resolution: f64,
    /// Robot radius, metres (default 0.2: the paper's robot has a 0.105 m
    /// track, so a 0.2 m disc covers its body with a margin).
    pub robot_radius: f64,
    /// Radius of obstacle 1, a disc (default 3 m).
    pub disc_radius: f64,
    /// Width and height of obstacle 2, a rectangle (default 8 x 4 m).
    pub rectangle_size: (f64, f64),
    /// Circumradius of obstacle 3, an equilateral triangle (default 4 m,
    /// side about 6.9 m).
    pub triangle_circumradius: f64,
    /// Speeds of obstacles 1, 2 and 3, m/s (default 0.5, 0.4, 0.3).
    pub obstacle_speeds: [f64; 3],
    /// What the obstacles do at their targets (default: stop).
    pub obstacle_policy: MotionPolicy,
    /// Speed of world 2's moving goals, m/s (default 0.2, a fifth of the
    /// robot's 1 m/s nominal speed, so the robot can catch it).
    pub goal_speed: f64,
    /// Goal tolerance, metres (default 0.5).
    pub goal_tolerance: f64,
}

impl Default for PaperWorldConfig {
    fn default() -> Self {
        Self {
            resolution: 0.1,
            robot_radius: 0.2,
            disc_radius: 3.0,
            rectangle_size: (8.0, 4.0),
            triangle_circumradius: 4.0,
            obstacle_speeds: [0.5, 0.4, 0.3],
            obstacle_policy: MotionPolicy::StopAtTarget,
            goal_speed: 0.2,
            goal_tolerance: 0.5,
        }
    }
}

/// A paper world with its start and goals.
#[derive(Debug, Clone)]
pub struct PaperScenario {
    /// The world (empty static map, three moving obstacles).
    pub world: World,
    /// The robot's start position.
    pub start: Point,
    /// The goals in the paper's table order.
    pub goals: Vec<Goal>,
}

impl PaperWorldConfig {
    /// The paper's defaults (same as `Default`).
    pub fn new() -> Self {
        Self::default()
    }

    /// With another cell side (validated when a world is built).
    #[must_use]
    pub fn with_resolution(mut self, resolution: f64) -> Self {
        self.resolution = resolution;
        self
    }

    /// With another robot radius.
    #[must_use]
    pub fn with_robot_radius(mut self, robot_radius: f64) -> Self {
        self.robot_radius = robot_radius;
        self
    }

    /// With another disc radius for obstacle 1.
    #[must_use]
    pub fn with_disc_radius(mut self, radius: f64) -> Self {
        self.disc_radius = radius;
        self
    }

    /// With another rectangle size for obstacle 2.
    #[must_use]
    pub fn with_rectangle_size(mut self, width: f64, height: f64) -> Self {
        self.rectangle_size = (width, height);
        self
    }

    /// With another triangle circumradius for obstacle 3.
    #[must_use]
    pub fn with_triangle_circumradius(mut self, radius: f64) -> Self {
        self.triangle_circumradius = radius;
        self
    }

    /// With other obstacle speeds.
    #[must_use]
    pub fn with_obstacle_speeds(mut self, speeds: [f64; 3]) -> Self {
        self.obstacle_speeds = speeds;
        self
    }

    /// With another end-of-path policy for the obstacles.
    #[must_use]
    pub fn with_obstacle_policy(mut self, policy: MotionPolicy) -> Self {
        self.obstacle_policy = policy;
        self
    }

    /// With another goal speed for world 2.
    #[must_use]
    pub fn with_goal_speed(mut self, speed: f64) -> Self {
        self.goal_speed = speed;
        self
    }

    /// With another goal tolerance.
    #[must_use]
    pub fn with_goal_tolerance(mut self, tolerance: f64) -> Self {
        self.goal_tolerance = tolerance;
        self
    }

    fn empty_world(&self) -> Result<World, GridError> {
        let res = positive("resolution", self.resolution, "the paper's world uses e.g. 0.1 m cells")?;
        let cells = (PAPER_MAP_SIZE / res).round();
        if !(1.0..=1e9).contains(&cells) {
            return Err(ddmr_kinematics::ParamError::new(
                "resolution",
                res,
                ddmr_kinematics::validate::Expected::InRange {
                    low: PAPER_MAP_SIZE / 1e9,
                    high: 2.0 * PAPER_MAP_SIZE,
                },
                "the resolution must give between 1 and 1e9 cells across the 100 m map",
            )
            .into());
        }
        let n = cells as usize;
        World::new(
            OccupancyGrid::new(n, n, PAPER_MAP_SIZE / cells, Point::origin())?,
            self.robot_radius,
        )
    }

    fn shapes(&self) -> Result<[ObstacleShape; 3], GridError> {
        Ok([
            ObstacleShape::disc(self.disc_radius)?,
            ObstacleShape::rectangle(self.rectangle_size.0, self.rectangle_size.1)?,
            ObstacleShape::regular_polygon(3, self.triangle_circumradius)?,
        ])
    }

    fn obstacles(&self, paths: &[(Point, Point); 3]) -> Result<Vec<MovingObstacle>, GridError> {
        let mut out = Vec::with_capacity(3);
        for ((shape, &(from, to)), &speed) in self.shapes()?.into_iter().zip(paths).zip(&self.obstacle_speeds) {
            out.push(MovingObstacle::new(shape, from, to, speed)?.with_policy(self.obstacle_policy));
        }
        Ok(out)
    }
}

/// World 1 of section IV.D: obstacles moving toward the start region,
/// fixed goals.
///
/// # Errors
/// [`GridError`] for a configuration value out of range.
pub fn paper_world_1(config: &PaperWorldConfig) -> Result<PaperScenario, GridError> {
    let world = config
        .empty_world()?
        .with_obstacles(config.obstacles(&WORLD1_OBSTACLES)?);
    let goals = WORLD1_GOALS
        .iter()
        .map(|&g| Goal::fixed(g, config.goal_tolerance))
        .collect::<Result<_, _>>()?;
    Ok(PaperScenario {
        world,
        start: WORLD1_START,
        goals,
    })
}

/// World 2 of section IV.D: obstacles moving in different directions and
/// goals moving toward (10, 10) at `config.goal_speed`.
///
/// # Errors
/// [`GridError`] for a configuration value out of range.
pub fn paper_world_2(config: &PaperWorldConfig) -> Result<PaperScenario, GridError> {
    let world = config
        .empty_world()?
        .with_obstacles(config.obstacles(&WORLD2_OBSTACLES)?);
    let goals = WORLD2_GOALS
        .iter()
        .map(|&g| {
            Goal::with_motion(
                LinearMotion::new(g, WORLD2_GOAL_TARGET, config.goal_speed)?.with_policy(MotionPolicy::StopAtTarget),
                config.goal_tolerance,
            )
        })
        .collect::<Result<_, _>>()?;
    Ok(PaperScenario {
        world,
        start: WORLD2_START,
        goals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worlds_match_the_paper() {
        let s = paper_world_1(&PaperWorldConfig::default()).unwrap();
        assert_eq!(s.world.grid().width(), 1000);
        assert_eq!(s.world.obstacles().len(), 3);
        assert_eq!(s.goals.len(), 5);
        assert!(s.world.is_free_at(s.start, 0.0));
        for g in &s.goals {
            assert!(s.world.is_free_static(g.position_at(0.0)));
        }
        assert_eq!(s.world.obstacles()[0].position_at(1e6), Point::new(10.0, 10.0));
        let s2 = paper_world_2(&PaperWorldConfig::default()).unwrap();
        assert!(s2.goals.iter().all(Goal::is_moving));
        assert_eq!(s2.goals[4].position_at(1e6), WORLD2_GOAL_TARGET);
        assert!(paper_world_2(&PaperWorldConfig::default().with_goal_speed(-1.0)).is_err());
        assert!(paper_world_1(&PaperWorldConfig::default().with_resolution(1000.0)).is_err());
    }
}
