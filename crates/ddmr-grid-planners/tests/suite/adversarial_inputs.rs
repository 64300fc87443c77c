//! Grid A* and Theta* from adversarial numbers: the configuration's setters
//! refuse NaN, infinities and out-of-domain values by name, and a plan
//! request with any start, goal, tolerance, start time or speed returns a
//! typed error or a path whose poses and times are finite, without
//! panicking.

use std::time::Duration;

use ddmr_grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr_occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
use proptest::prelude::*;

#[path = "../../../../tests/support/adversarial_floats.rs"]
mod adversarial_floats;

/// The shared adversarial values, with ordinary ones in `0.0..8.0`.
fn nasty() -> impl Strategy<Value = f64> {
    adversarial_floats::nasty(0.0..8.0)
}

fn world() -> World {
    let mut grid = OccupancyGrid::new(32, 32, 0.25, Point::origin()).expect("valid grid");
    grid.fill_rect(Point::new(3.5, 0.0), Point::new(4.0, 6.0), true)
        .expect("inside the map");
    World::new(grid, 0.2).expect("valid radius")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn configurations_refuse_or_keep_the_value(distance in nasty(), penalty in nasty()) {
        match GridSearchConfig::default().with_validation_distance(distance) {
            Ok(c) => prop_assert!(c.validation_distance() == distance && distance.is_finite() && distance > 0.0),
            Err(e) => prop_assert!(e.to_string().contains("validation_distance"), "{e}"),
        }
        match GridSearchConfig::default().with_cost_penalty(penalty) {
            Ok(c) => prop_assert!(c.cost_penalty() == penalty && penalty.is_finite() && penalty >= 0.0),
            Err(e) => prop_assert!(e.to_string().contains("cost_penalty"), "{e}"),
        }
    }

    #[test]
    fn plans_are_refused_or_finite(
        sx in nasty(), sy in nasty(), gx in nasty(), gy in nasty(), theta in nasty(),
        tolerance in nasty(), t0 in nasty(), speed in nasty(), penalty in prop_oneof![Just(0.0), Just(2.0)],
    ) {
        let world = world();
        let config = GridSearchConfig::default().with_cost_penalty(penalty).expect("valid penalty");
        let request = PlanRequest::new(&world, Pose2::new(sx, sy, theta), Pose2::new(gx, gy, 0.0))
            .with_goal_tolerance(tolerance)
            .with_start_time(t0)
            .with_nominal_speed(speed)
            .with_max_wall_time(Duration::from_millis(200));
        let (mut astar, mut theta) = (GridAStar::new(config), ThetaStar::new(config));
        let planners: [&mut dyn Planner; 2] = [&mut astar, &mut theta];
        for planner in planners {
            if let Ok(plan) = planner.plan(&request) {
                for (pose, t) in plan.path.poses().iter().zip(plan.path.times()) {
                    prop_assert!(pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite(), "{pose:?}");
                    prop_assert!(t.is_finite(), "time {t}");
                }
            }
        }
    }
}
