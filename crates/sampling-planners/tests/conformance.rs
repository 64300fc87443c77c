//! Every registered planner of this crate passes the workspace's planner
//! conformance suite (occupancy-grid's `testing` feature): random worlds with
//! moving obstacles checked by an independent dense collision check, a
//! walled-off goal, invalid requests, limits and determinism per seed.

use occupancy_grid::PlannerSettings;
use occupancy_grid::testing::{ConformanceOptions, conformance};
use sampling_planners::PLANNERS;

#[test]
fn every_registered_planner_conforms() {
    let settings = PlannerSettings::default()
        .with_validation_distance(0.02)
        .and_then(|s| s.with_max_connection_distance(1.0))
        .expect("valid settings");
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
