//! Every registered planner of this crate passes the workspace's planner
//! conformance suite (occupancy-grid's `testing` feature): random worlds with
//! moving obstacles checked by an independent dense collision check, a
//! walled-off goal, invalid requests, limits and determinism per seed.

use ddmr_occupancy_grid::testing::{ConformanceOptions, conformance};
use ddmr_occupancy_grid::{Footprint, FootprintRule, PlannerSettings};
use ddmr_sampling_planners::PLANNERS;

/// The planners' settings: 0.02 m validation, 1 m connection distance.
fn settings() -> PlannerSettings {
    PlannerSettings::default()
        .with_validation_distance(0.02)
        .and_then(|s| s.with_max_connection_distance(1.0))
        .expect("valid settings")
}

#[test]
fn every_registered_planner_conforms() {
    let settings = settings();
    for entry in PLANNERS {
        // Sampling planners are probabilistically complete, not complete:
        // the detour world may stay unsolved within the suite's limits.
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            &ConformanceOptions::default().with_min_solved(8),
        )
        .unwrap_or_else(|e| panic!("{}: {e:?}", entry.id));
        assert_eq!(report.planner, entry.label);
    }
}

/// The same with a rectangular robot (0.6 m x 0.3 m) in the random worlds:
/// every path is checked pose by pose for the rectangle, along the segments
/// and turning at the vertices, at the planners' validation distance.
#[test]
fn every_registered_planner_conforms_with_a_rectangle() {
    let settings = settings();
    let rectangle = Footprint::rectangle(0.6, 0.3).expect("valid rectangle");
    for entry in PLANNERS {
        let mut options = ConformanceOptions::default()
            .with_min_solved(6)
            .with_footprint(rectangle.clone());
        options.path_check = options.path_check.with_footprint_spacing(0.02);
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            &options,
        )
        .unwrap_or_else(|e| panic!("{} with a rectangle: {e:?}", entry.id));
        assert_eq!(report.planner, entry.label);
    }
}

/// The rectangle under the exact footprint rule
/// ([`FootprintRule::CellSquares`]): every path is checked at 5 mm, a
/// quarter of the validation distance, and no checked pose may overlap an
/// occupied cell's square (no tolerance), since the planners check the
/// footprint swept along each segment and through each turn. RRT and
/// BiRRT: every planner validates through the same
/// [`SegmentValidator`](ddmr_sampling_planners::SegmentValidator), and the
/// anytime RRT* variants, which run to the suite's limits, would triple
/// the test's time in CI for no other code.
#[test]
fn the_planners_conform_with_a_rectangle_under_the_exact_rule() {
    let settings = settings();
    let rectangle = Footprint::rectangle(0.6, 0.3).expect("valid rectangle");
    for entry in PLANNERS.iter().filter(|e| ["Rrt", "BiRrt"].contains(&e.id)) {
        let mut options = ConformanceOptions::default()
            .with_random_worlds(8)
            .with_min_solved(3)
            .with_footprint(rectangle.clone())
            .with_footprint_rule(FootprintRule::CellSquares);
        options.path_check = options.path_check.with_footprint_spacing(0.005);
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            &options,
        )
        .unwrap_or_else(|e| panic!("{} with a rectangle, exact rule: {e:?}", entry.id));
        assert_eq!(report.planner, entry.label);
    }
}
