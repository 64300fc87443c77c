//! The navigator against planners that misbehave (occupancy-grid's
//! `testing::MisbehavingPlanner`): single-pose and zero-length paths, a
//! 1e6 m jump, a path that ignores the goal, one through a wall, no path at
//! all, wrong timing. Every run must end (no panic, no hang) with an outcome
//! that is true of the recorded trajectory.

use crate::strategies;

use ddmr_kinematics::Pose2;
use ddmr_navigation::{NavConfig, Navigator, Outcome};
use ddmr_occupancy_grid::testing::{MisbehavingPlanner, Misbehaviour};
use ddmr_occupancy_grid::{Point, World};
use strategies::{empty_world, fixed_goal, robot};

/// A 20 x 10 m world with a wall across the straight line from start to goal.
fn walled() -> World {
    let world = empty_world(20.0, 10.0);
    let mut grid = world.grid().clone();
    grid.fill_rect(Point::new(9.5, 3.0), Point::new(10.5, 7.0), true)
        .expect("inside the map");
    World::new(grid, world.robot_radius()).expect("valid radius")
}

#[test]
fn every_misbehaviour_ends_with_a_truthful_outcome() {
    let start = Pose2::new(2.0, 5.0, 0.0);
    let goal = fixed_goal(18.0, 5.0);
    let config = NavConfig::default().with_time_limit(40.0).expect("valid limit");
    for m in Misbehaviour::ALL {
        let world = walled();
        let mut nav = Navigator::new(world.clone(), robot(), MisbehavingPlanner::new(m))
            .and_then(|n| n.with_config(config))
            .expect("valid set-up");
        let record = nav.run(start, &goal).unwrap_or_else(|e| panic!("{m:?}: {e}"));
        let last = record.trajectory.last().expect("a trajectory");
        match &record.outcome {
            Outcome::Reached { .. } => {
                assert!(last.pose.distance(&Pose2::new(18.0, 5.0, 0.0)) <= 0.5 + 1e-9, "{m:?}");
                assert!(record.min_gap() >= 0.0, "{m:?} reached through a wall");
            }
            Outcome::Collided { x, y, t, .. } => {
                assert!(
                    !world.is_free_at(Point::new(*x, *y), *t),
                    "{m:?}: reported collision in free space"
                );
            }
            Outcome::TimedOut { t } => assert!(*t >= 40.0 - 1e-9, "{m:?}"),
            Outcome::NoPath { .. } => assert_eq!(m, Misbehaviour::NoPathFound, "{m:?}"),
            other => panic!("{m:?}: unexpected outcome {other:?}"),
        }
        // The wall is never crossed without a reported collision.
        if !record.outcome.is_collided() {
            assert!(
                record
                    .trajectory
                    .iter()
                    .all(|s| world.is_free_at(s.pose.position(), s.t)),
                "{m:?}"
            );
        }
    }
}
