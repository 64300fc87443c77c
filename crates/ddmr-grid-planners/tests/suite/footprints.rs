//! Grid A* and Theta* with a polygon footprint: a rectangle passes a door
//! its circumscribed disc does not fit, under both footprint rules, and the
//! path passes the suite's dense footprint check; where the rectangle
//! cannot follow the inscribed disc's path the planners fall back to the
//! circumscribed disc's.

use ddmr_grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr_occupancy_grid::testing::{PathCheck, check_path};
use ddmr_occupancy_grid::{
    Footprint, FootprintRule, OccupancyGrid, PlanError, PlanRequest, Planner, Point, Pose2, World,
};

/// A 10 m x 6 m map at 0.05 m cells, split by a wall at x in [4.5, 5.5)
/// with a door 0.5 m wide across y in [2.75, 3.25).
fn door_world(rule: FootprintRule) -> World {
    let mut grid = OccupancyGrid::new(200, 120, 0.05, Point::origin()).expect("valid grid");
    grid.fill_rect(Point::new(4.5, 0.0), Point::new(5.5, 2.75), true)
        .expect("inside");
    grid.fill_rect(Point::new(4.5, 3.25), Point::new(5.5, 6.0), true)
        .expect("inside");
    World::from_footprint(grid, Footprint::rectangle(0.8, 0.3).expect("valid")).with_footprint_rule(rule)
}

fn planners() -> [Box<dyn Planner>; 2] {
    [
        Box::new(GridAStar::new(GridSearchConfig::default())),
        Box::new(ThetaStar::new(GridSearchConfig::default())),
    ]
}

#[test]
fn a_rectangle_passes_a_door_its_circumscribed_disc_does_not() {
    for rule in [FootprintRule::CellCentres, FootprintRule::CellSquares] {
        let world = door_world(rule);
        // The circumscribed disc (radius 0.425 m) cannot pass the 0.5 m door.
        assert!(!world.is_free_static(Point::new(5.0, 3.025)));
        // Start and goal on the door's centre row (cell centres at y = 3.025).
        let request = PlanRequest::new(&world, Pose2::new(1.0, 3.025, 0.0), Pose2::new(9.0, 3.025, 0.0));
        for mut planner in planners() {
            let plan = planner
                .plan(&request)
                .unwrap_or_else(|e| panic!("{} under {rule:?}: {e}", planner.name()));
            let check = PathCheck::default().with_footprint_spacing(0.005);
            let violations = check_path(&request, &plan.path, &check);
            assert!(
                violations.is_empty(),
                "{} under {rule:?}: {violations:?}",
                planner.name()
            );
            // Through the door: within a cell of the straight 8 m.
            assert!(
                plan.path.length() < 8.0 + 0.1,
                "{}: {}",
                planner.name(),
                plan.path.length()
            );
        }
    }
}

#[test]
fn a_path_turning_at_the_door_passes_the_footprint_check_or_is_refused() {
    // The goal just past the door and 1.5 m up: the inscribed disc's path
    // turns inside the door or right after it, where the rectangle may not
    // fit, and the circumscribed disc has no way through; whatever comes
    // back must pass the dense footprint check.
    let world = door_world(FootprintRule::CellSquares);
    let request = PlanRequest::new(&world, Pose2::new(1.0, 3.025, 0.0), Pose2::new(5.8, 4.6, 0.0));
    for mut planner in planners() {
        match planner.plan(&request) {
            Err(PlanError::NoPathFound { .. }) => {}
            Ok(plan) => {
                let violations = check_path(
                    &request,
                    &plan.path,
                    &PathCheck::default().with_footprint_spacing(0.005),
                );
                assert!(violations.is_empty(), "{}: {violations:?}", planner.name());
            }
            Err(e) => panic!("{}: {e}", planner.name()),
        }
    }
}
