//! Hybrid A* passes the workspace's planner conformance suite
//! (occupancy-grid's `testing` feature) as a deterministic planner. With
//! waits its times are arc length over the speed plus the waits, so the
//! arc-length timing check is off for that entry.

use ddmr_hybrid_astar::PLANNERS;
use ddmr_occupancy_grid::testing::{ConformanceOptions, PathCheck, conformance};
use ddmr_occupancy_grid::{FootprintRule, PlannerSettings};

#[test]
fn every_registered_planner_conforms() {
    let settings = PlannerSettings::default()
        .with_validation_distance(0.02)
        .and_then(|s| s.with_max_connection_distance(1.0))
        .expect("valid settings");
    for entry in PLANNERS {
        let waits = entry.id == "HybridAStarWait";
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            // Poses sampled from arcs are timed by the arcs' length, which
            // exceeds a chord by theta^2 / 24 for a piece turning theta: 1e-4
            // for the default 0.1 m pieces at R = 2 m; 1e-3 allows R >= 0.65 m.
            &ConformanceOptions::default().with_min_solved(8).with_path_check(
                PathCheck::default()
                    .with_curve_timing_slack(1e-3)
                    .with_arc_length_timing(!waits),
            ),
        )
        .unwrap_or_else(|e| panic!("{}: {e:?}", entry.id));
        assert_eq!(report.planner, if waits { "Hybrid A* (waits)" } else { "Hybrid A*" });
    }
}

/// Hybrid A* under the exact footprint rule
/// ([`FootprintRule::CellSquares`]): the random worlds' discs are checked
/// with no tolerance against the occupied cells' squares, and the
/// narrow-start world (a rectangle that fits where its disc does not) must
/// be solved.
#[test]
fn hybrid_astar_conforms_under_the_exact_rule() {
    let settings = PlannerSettings::default()
        .with_validation_distance(0.02)
        .and_then(|s| s.with_max_connection_distance(1.0))
        .expect("valid settings");
    let entry = PLANNERS.iter().find(|e| e.id == "HybridAStar").expect("registered");
    let report = conformance(
        |seed| (entry.build)(&settings, seed).expect("the registry builds"),
        &ConformanceOptions::default()
            .with_random_worlds(8)
            .with_min_solved(4)
            .with_footprint_rule(FootprintRule::CellSquares)
            .with_path_check(PathCheck::default().with_curve_timing_slack(1e-3)),
    )
    .unwrap_or_else(|e| panic!("{}: {e:?}", entry.id));
    assert_eq!(report.planner, "Hybrid A*");
    assert!(
        report
            .scenarios
            .iter()
            .any(|s| s.scenario == "narrow-start" && s.solved == 1)
    );
}
