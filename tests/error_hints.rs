//! Every error reaches a caller's `Box<dyn std::error::Error>` with its fix:
//! the hint is part of `Display`, not only of `Debug`.

use std::error::Error;

use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig};
use ddmr::kinematics::DiffDrive;
use ddmr::navigation::NavConfig;
use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Point, Pose2, World};
use ddmr::prelude::*;
use ddmr::sampling_planners::{Rrt, RrtConfig};

fn boxed<T, E: Error + 'static>(result: Result<T, E>) -> Box<dyn Error> {
    match result {
        Ok(_) => panic!("expected an error"),
        Err(e) => Box::new(e),
    }
}

fn world() -> World {
    World::new(OccupancyGrid::new(20, 20, 0.5, Point::origin()).unwrap(), 0.2).unwrap()
}

#[test]
fn planning_errors_carry_their_fix_through_box_dyn_error() {
    let world = world();
    let off_map = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(50.0, 1.0, 0.0));
    let mut rrt = Rrt::with_seed(RrtConfig::default(), 1);
    let err = boxed(rrt.plan(&off_map));
    let text = err.to_string();
    assert!(
        text.contains("(50, 1)") && text.contains("move the goal inside the map"),
        "{text}"
    );

    // A wall across the map: the goal cannot be reached.
    let mut grid = OccupancyGrid::new(20, 20, 0.5, Point::origin()).unwrap();
    for iy in 0..20 {
        grid.set_cell(10, iy, true).unwrap();
    }
    let walled = World::new(grid, 0.2).unwrap();
    let blocked =
        PlanRequest::new(&walled, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 9.0, 0.0)).with_max_iterations(50);
    let mut planner = HybridAStar::new(HybridAStarConfig::default());
    let text = boxed(planner.plan(&blocked)).to_string();
    assert!(
        text.starts_with("no path found") && text.contains("raise the limits"),
        "{text}"
    );
}

#[test]
fn parameter_errors_carry_their_hint_through_every_wrapper() {
    let cases: [(Box<dyn Error>, &str); 4] = [
        (boxed(DiffDrive::new(-0.1, 0.1)), "pass the wheel radius in metres"),
        (boxed(RrtConfig::default().with_goal_bias(2.0)), "it is a probability"),
        (
            boxed(HybridAStarConfig::default().with_turning_radius(0.0)),
            "the minimum turning radius is in metres",
        ),
        (
            boxed(NavConfig::default().with_dt(0.0)),
            "the simulation step must be greater than zero",
        ),
    ];
    for (err, hint) in cases {
        let text = err.to_string();
        assert!(text.contains(hint), "{text:?} should contain {hint:?}");
    }
}
