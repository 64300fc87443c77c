//! A run shared by the tests: a 20 m x 10 m map with a wall piece, a disc
//! crossing the robot's line, a straight-line planner replanning every 2 s.

#![allow(dead_code)]

use ddmr::kinematics::{DiffDrive, Pose2};
use ddmr::navigation::{NavConfig, NavigationRecord, Navigator, Prediction};
use ddmr::occupancy_grid::{Goal, MovingObstacle, ObstacleShape, OccupancyGrid, Point, StraightLine, World};

pub struct Run {
    pub world: World,
    pub goal: Goal,
    pub record: NavigationRecord,
}

pub fn run() -> Run {
    let mut grid = OccupancyGrid::new(200, 100, 0.1, Point::origin()).unwrap();
    for iy in 0..20 {
        grid.set_cell(100, iy, true).unwrap();
    }
    let disc = MovingObstacle::new(
        ObstacleShape::disc(1.0).unwrap(),
        Point::new(10.0, 9.0),
        Point::new(10.0, 0.0),
        0.25,
    )
    .unwrap();
    let world = World::new(grid, 0.2).unwrap().with_obstacle(disc);
    let robot = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let config = NavConfig::default()
        .with_prediction(Prediction::ConstantVelocity)
        .with_replan_period(Some(2.0))
        .unwrap();
    let mut nav = Navigator::new(world.clone(), robot, StraightLine::new(0.05).unwrap())
        .unwrap()
        .with_config(config)
        .unwrap();
    let goal = Goal::fixed(Point::new(18.0, 5.0), 0.5).unwrap();
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &goal).unwrap();
    Run { world, goal, record }
}
