//! Reproducers for inputs that used to panic, overflow, give wrong answers
//! or overrun the wall-time limit.

use std::time::{Duration, Instant};

use hybrid_astar::{HybridAStar, HybridAStarConfig, SmootherConfig};
use occupancy_grid::{OccupancyGrid, PlanError, PlanRequest, Planner, Point, Pose2, StopReason, World};

/// Slack over a wall-time limit for a loaded CI machine: far below the
/// seconds the unbounded phases took before they looked at the clock.
const SLACK: Duration = Duration::from_millis(250);

/// The obstacle heuristic's Dijkstra over a 4096 x 4096 map at full
/// resolution took about 13 s in a debug build (1.6 - 3.8 s in release)
/// whatever the limit; it now stops at the deadline.
#[test]
fn heuristic_construction_honours_the_time_limit() {
    let g = OccupancyGrid::new(4096, 4096, 0.1, Point::origin()).expect("valid grid");
    let world = World::new(g, 0.2).expect("valid radius");
    let config = HybridAStarConfig::default()
        .with_heuristic_downsample(Some(1))
        .expect("valid");
    let limit = Duration::from_millis(1);
    let request =
        PlanRequest::new(&world, Pose2::new(5.0, 5.0, 0.0), Pose2::new(400.0, 400.0, 0.0)).with_max_wall_time(limit);
    let t = Instant::now();
    let result = HybridAStar::new(config).plan(&request);
    let elapsed = t.elapsed();
    assert!(elapsed < limit + SLACK, "took {elapsed:?}");
    assert!(
        matches!(
            result,
            Err(PlanError::NoPathFound {
                reason: StopReason::TimeLimit,
                ..
            })
        ),
        "{result:?}"
    );
}

/// A 60 m x 20 m map with five staggered walls: a path whose smoothing
/// took about 1.5 s in a debug build, after a search of about 0.1 s.
fn slalom() -> World {
    let mut g = OccupancyGrid::new(600, 200, 0.1, Point::origin()).expect("valid grid");
    for k in 0..5 {
        let x = 8.0 + 10.0 * f64::from(k);
        let (y0, y1) = if k % 2 == 0 { (0.0, 13.0) } else { (7.0, 19.99) };
        g.fill_rect(Point::new(x, y0), Point::new(x + 1.0, y1), true)
            .expect("inside the map");
    }
    World::new(g, 0.2).expect("valid radius")
}

/// The smoother ran all its sweeps past the deadline; it now returns the
/// search's (valid, unsmoothed) path once the deadline has passed.
#[test]
fn smoother_honours_the_time_limit() {
    let world = slalom();
    let smoother = SmootherConfig::default().with_iterations(10_000).expect("valid");
    let config = HybridAStarConfig::default().with_smoother(Some(smoother));
    let limit = Duration::from_millis(300);
    let request = PlanRequest::new(&world, Pose2::new(3.0, 3.0, 0.0), Pose2::new(57.0, 17.0, 0.0))
        .with_goal_tolerance(0.5)
        .with_max_wall_time(limit);
    let t = Instant::now();
    let result = HybridAStar::new(config).plan(&request);
    let elapsed = t.elapsed();
    assert!(elapsed < limit + SLACK, "took {elapsed:?}");
    // On a heavily loaded machine the search itself may run out of time.
    match result {
        Ok(plan) => assert!(request.is_goal_reached(&plan.path.last())),
        Err(PlanError::NoPathFound {
            reason: StopReason::TimeLimit,
            ..
        }) => {}
        Err(e) => panic!("{e}"),
    }
}
