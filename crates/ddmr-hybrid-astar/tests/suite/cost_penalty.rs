//! Hybrid A* with Nav2 Smac's cost penalty: on a wall with a narrow and a
//! wide gap it keeps more clearance than without, no penalty plans the
//! same path with or without a cost layer, a bad penalty is named, and it
//! passes the conformance suite with the penalty on.

use ddmr_hybrid_astar::{HybridAStar, HybridAStarConfig, HybridAStarError};
use ddmr_kinematics::validate::ParamError;
use ddmr_occupancy_grid::testing::{ConformanceOptions, PathCheck, conformance};
use ddmr_occupancy_grid::{InflationConfig, OccupancyGrid, Path, PlanRequest, Planner, Point, Pose2, World};

/// Within Nav2's suggested range (1.7 to 6).
const PENALTY: f64 = 5.0;

/// A 30 m x 30 m map at 0.1 m: a wall across the middle (x in [14.5,
/// 15.5]) with a narrow gap at y in [5, 7] and a wide one above y = 15,
/// robot radius 0.3 m, costs inflated to 3 m with a slow decay (0.25 per
/// metre: the gap's centre line costs 211, above the analytic shot's limit
/// of 200).
fn two_gaps() -> World {
    let mut grid = OccupancyGrid::new(300, 300, 0.1, Point::origin()).expect("valid");
    grid.fill_rect(Point::new(14.5, 0.0), Point::new(15.5, 5.0), true)
        .expect("inside");
    grid.fill_rect(Point::new(14.5, 7.0), Point::new(15.5, 15.0), true)
        .expect("inside");
    let inflation = InflationConfig::new(0.3, 3.0, 0.25).expect("valid");
    World::new(grid, 0.3).expect("valid").with_inflation(&inflation)
}

fn config(penalty: f64) -> HybridAStarConfig {
    HybridAStarConfig::default()
        .with_turning_radius(1.5)
        .and_then(|c| c.with_cost_penalty(penalty))
        .expect("valid")
}

fn request(world: &World) -> PlanRequest<'_> {
    PlanRequest::new(world, Pose2::new(8.0, 6.0, 0.0), Pose2::new(22.0, 6.0, 0.0)).with_goal_tolerance(0.2)
}

/// Smallest static clearance along the path, sampled every 5 cm.
fn clearance(world: &World, path: &Path) -> f64 {
    path.resample(0.05)
        .expect("a valid spacing")
        .poses()
        .iter()
        .map(|p| world.distance_field().clearance(p.position()))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_cost_penalty_keeps_off_the_walls() {
    let world = two_gaps();
    let blind = HybridAStar::new(config(0.0))
        .plan(&request(&world))
        .expect("a path")
        .path;
    let aware = HybridAStar::new(config(PENALTY))
        .plan(&request(&world))
        .expect("a path")
        .path;
    // Through the 2 m gap the clearance is at most 1 m; over the wall's top
    // (y = 15) the cheap route keeps well away from it.
    assert!(clearance(&world, &blind) <= 1.0 + 1e-9, "{}", clearance(&world, &blind));
    assert!(clearance(&world, &aware) > 1.5, "{}", clearance(&world, &aware));
    assert!(aware.poses().iter().any(|p| p.y > 15.0));
    assert!(world.path_is_free(&aware, 0.01));
}

#[test]
fn no_penalty_plans_the_same_path_with_or_without_a_cost_layer() {
    let world = two_gaps();
    let bare = World::new(world.grid().clone(), 0.3).expect("valid");
    assert_eq!(
        config(0.0),
        HybridAStarConfig::default().with_turning_radius(1.5).expect("valid")
    );
    let a = HybridAStar::new(config(0.0))
        .plan(&request(&world))
        .expect("a path")
        .path;
    let b = HybridAStar::new(config(0.0))
        .plan(&request(&bare))
        .expect("a path")
        .path;
    assert_eq!(a, b);
}

#[test]
fn a_bad_cost_penalty_is_named() {
    for bad in [-0.5, f64::NAN, f64::NEG_INFINITY] {
        let err = HybridAStarConfig::default()
            .with_cost_penalty(bad)
            .expect_err("rejected");
        let HybridAStarError::Param(ParamError { name, value, .. }) = &err else {
            panic!("{err:?}");
        };
        assert_eq!(*name, "cost_penalty");
        assert_eq!(value.to_bits(), bad.to_bits());
        assert!(err.to_string().contains("cost_penalty"), "{err}");
    }
    assert_eq!(HybridAStarConfig::default().cost_penalty(), 0.0);
}

#[test]
fn conforms_with_the_cost_penalty_on() {
    let report = conformance(
        |_| HybridAStar::new(HybridAStarConfig::default().with_cost_penalty(2.0).expect("valid")),
        // The arcs' timing slack as for the registered planner.
        &ConformanceOptions::default()
            .with_min_solved(8)
            .with_path_check(PathCheck::default().with_curve_timing_slack(1e-3)),
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(report.planner, "Hybrid A*");
}
