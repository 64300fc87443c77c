//! The grid searches registered in [`GRID_PLANNERS`] pass the workspace's
//! planner conformance suite as complete, deterministic planners that avoid
//! moving obstacles. SIPP's paths wait and turn in place, so their times
//! are not those of arc length at the nominal speed: its dense check
//! leaves that timing rule out. Its states are cells times headings times
//! safe intervals, and the turns it times make the detour world take about
//! 20 000 expansions, so it gets ten times the iterations and time.

use ddmr_grid_planners::PLANNERS as GRID_PLANNERS;
use std::time::Duration;

use ddmr_occupancy_grid::testing::{ConformanceOptions, PathCheck, conformance};
use ddmr_occupancy_grid::{FootprintRule, PlanLimits, PlannerSettings};

#[test]
fn every_grid_planner_conforms() {
    let settings = PlannerSettings::default()
        .with_validation_distance(0.02)
        .expect("valid settings");
    for entry in GRID_PLANNERS {
        let mut options = ConformanceOptions::default().with_min_solved(8);
        if entry.id == "SIPP" {
            options = options
                .with_path_check(PathCheck::default().with_arc_length_timing(false))
                .with_limits(
                    PlanLimits::new()
                        .with_max_iterations(200_000)
                        .with_max_wall_time(Duration::from_secs(20)),
                );
        }
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            &options,
        )
        .unwrap_or_else(|e| panic!("{}: {e:?}", entry.id));
        assert_eq!(report.planner, entry.label);
    }
}

/// Grid A* and Theta* under the exact footprint rule
/// ([`FootprintRule::CellSquares`]): the random worlds' discs are held to
/// the occupied cells' squares with no tolerance, at every sampled point
/// of every path.
#[test]
fn grid_searches_conform_under_the_exact_rule() {
    let settings = PlannerSettings::default()
        .with_validation_distance(0.02)
        .expect("valid settings");
    for entry in GRID_PLANNERS.iter().filter(|e| e.id != "SIPP") {
        let options = ConformanceOptions::default()
            .with_min_solved(6)
            .with_footprint_rule(FootprintRule::CellSquares);
        let report = conformance(
            |seed| (entry.build)(&settings, seed).expect("the registry builds"),
            &options,
        )
        .unwrap_or_else(|e| panic!("{} under the exact rule: {e:?}", entry.id));
        assert_eq!(report.planner, entry.label);
    }
}
