//! The grid searches registered in [`GRID_PLANNERS`] pass the workspace's
//! planner conformance suite as complete, deterministic planners that avoid
//! moving obstacles.

use ddmr_grid_planners::PLANNERS as GRID_PLANNERS;
use ddmr_occupancy_grid::PlannerSettings;
use ddmr_occupancy_grid::testing::{ConformanceOptions, conformance};

#[test]
fn every_grid_planner_conforms() {
    let settings = PlannerSettings::default()
        .with_validation_distance(0.02)
        .expect("valid settings");
    for entry in GRID_PLANNERS {
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            &ConformanceOptions::default().with_min_solved(8),
        )
        .unwrap_or_else(|e| panic!("{}: {e:?}", entry.id));
        assert_eq!(report.planner, entry.label);
    }
}
