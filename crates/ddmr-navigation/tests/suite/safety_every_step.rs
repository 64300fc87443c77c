//! The safety layer checks every twist applied: a follower whose command
//! changes between steps cannot slip an unchecked one past it.

use crate::strategies;

use ddmr_kinematics::{Pose2, Twist};
use ddmr_navigation::{Follower, NavConfig, Navigator, TrackedPath};
use ddmr_occupancy_grid::{OccupancyGrid, Path, Plan, PlanError, PlanRequest, PlanStats, Planner, Point, World};
use strategies::{fixed_goal, robot};

/// A straight line to the goal, through whatever is in the way.
struct Blind;

impl Planner for Blind {
    fn plan(&mut self, r: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let points = [r.start_point(), r.goal_point()];
        let path = Path::from_points(&points, r.start_time, r.nominal_speed).expect("finite");
        Ok(Plan::new(path, PlanStats::new()))
    }
}

/// Turns on the spot on every fifth step (left, then right five steps
/// later, so its heading does not drift), and drives straight at 1.5 m/s
/// on the others: a check that sampled only every fifth step would see
/// only turns in place, clear of everything.
struct Sly {
    dt: f64,
}

impl Follower for Sly {
    fn command(&mut self, _path: &TrackedPath, _pose: &Pose2, t: f64, _dt: f64) -> Twist {
        let k = (t / self.dt).round() as u64;
        match k % 10 {
            0 => Twist::new(0.0, 6.0),
            5 => Twist::new(0.0, -6.0),
            _ => Twist::new(1.5, 0.0),
        }
    }
}

/// A 10 m x 10 m map with a wall at x in [5, 5.5]; the robot (radius 0.2)
/// at (2, 5) facing it, the goal beyond it.
fn walled() -> World {
    let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin()).expect("valid");
    grid.fill_rect(Point::new(5.0, 0.0), Point::new(5.5, 10.0), true)
        .expect("inside the map");
    World::new(grid, 0.2).expect("valid radius")
}

#[test]
fn a_command_that_changes_every_step_is_checked_every_step() {
    let config = NavConfig::default()
        .with_replanning(false)
        .with_time_limit(15.0)
        .expect("valid");
    let dt = config.dt();
    let run = |config: NavConfig| {
        Navigator::with_parts(walled(), robot(), Blind, Sly { dt }, config)
            .expect("valid")
            .run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(8.0, 5.0))
            .expect("runs")
    };
    // Without the layer the robot drives into the wall.
    let blind = run(config.with_safety_layer(false));
    assert!(blind.outcome.is_collided(), "{:?}", blind.outcome);
    // With it, never: it stops short of the wall and stays clear.
    let guarded = run(config);
    assert!(!guarded.outcome.is_collided(), "{:?}", guarded.outcome);
    assert!(!guarded.safety_events.is_empty());
    let nearest = guarded.trajectory.iter().map(|s| s.pose.x).fold(f64::MIN, f64::max);
    assert!(nearest < 5.0 - 0.2, "the robot's centre reached x = {nearest}");
}
