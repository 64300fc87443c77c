//! Extreme inputs: each gets a typed error or a correct answer within the
//! wall-time limit, never a panic, an overflow or a wrong answer.

use std::time::{Duration, Instant};

use ddmr_hybrid_astar::{
    Direction, HybridAStar, HybridAStarConfig, HybridAStarError, Segment, SegmentKind, SmootherConfig, dubins,
    reeds_shepp,
};
use ddmr_kinematics::ParamError;
use ddmr_occupancy_grid::{OccupancyGrid, PlanError, PlanRequest, Planner, Point, Pose2, StopReason, World};

/// Slack over a wall-time limit for a loaded CI machine: far below the
/// seconds the phases would take without looking at the clock.
const SLACK: Duration = Duration::from_millis(250);

/// The obstacle heuristic's Dijkstra over a 4096 x 4096 map at full
/// resolution takes seconds (1.6 - 3.8 s in release, about 13 s in a debug
/// build): it stops at the deadline.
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
    eprintln!("heuristic phase: limit {limit:?}, returned after {elapsed:?}");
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

/// A 2048 x 2048 map at 1 m (full-resolution heuristic grid) with the goal
/// walled off: the heuristic's grids alone take tens of milliseconds to
/// fill, and are filled a chunk at a time between looks at the clock.
#[test]
fn heuristic_grids_are_filled_within_the_time_limit() {
    let mut g = OccupancyGrid::new(2048, 2048, 1.0, Point::origin()).expect("valid grid");
    for (a, b) in [
        ((1400.0, 1400.0), (1600.0, 1405.0)),
        ((1400.0, 1595.0), (1600.0, 1600.0)),
        ((1400.0, 1400.0), (1405.0, 1600.0)),
        ((1595.0, 1400.0), (1600.0, 1600.0)),
    ] {
        g.fill_rect(Point::new(a.0, a.1), Point::new(b.0, b.1), true)
            .expect("in the map");
    }
    let world = World::new(g, 0.3).expect("valid radius");
    for ms in [5, 20, 40] {
        let limit = Duration::from_millis(ms);
        let request = PlanRequest::new(&world, Pose2::new(10.0, 10.0, 0.0), Pose2::new(1500.0, 1500.0, 0.0))
            .with_max_wall_time(limit);
        let t = Instant::now();
        let result = HybridAStar::new(HybridAStarConfig::default()).plan(&request);
        let elapsed = t.elapsed();
        assert!(elapsed < limit + SLACK, "limit {limit:?}, took {elapsed:?}");
        assert!(matches!(result, Err(PlanError::NoPathFound { .. })), "{result:?}");
    }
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

/// The smoother returns the search's (valid, unsmoothed) path once the
/// deadline has passed instead of running all its sweeps.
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
    eprintln!("smoother phase: limit {limit:?}, returned after {elapsed:?}");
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

/// The name of the parameter a planning error blames, if it is a parameter error.
fn blamed(result: &Result<ddmr_occupancy_grid::Plan, PlanError>) -> Option<&'static str> {
    match result {
        Err(PlanError::Param(ParamError { name, .. })) => Some(name),
        _ => None,
    }
}

fn small_world() -> World {
    let g = OccupancyGrid::new(200, 100, 0.1, Point::origin()).expect("valid grid");
    World::new(g, 0.2).expect("valid radius")
}

/// A position bin of 1e-300 m overflowed the bin index (debug) or silently
/// answered "explored every reachable state" after 12 expansions (release).
#[test]
fn tiny_position_bin_is_rejected() {
    let world = small_world();
    let request = PlanRequest::new(&world, Pose2::new(3.0, 5.0, 0.0), Pose2::new(17.0, 5.0, 0.0));
    for bin in [1e-300, 1e-9] {
        let config = HybridAStarConfig::default()
            .with_position_bin_size(Some(bin))
            .expect("positive");
        let mut planner = HybridAStar::new(config);
        assert!(planner.position_bin_for(0.1).is_err(), "{bin}");
        let result = planner.plan(&request);
        assert_eq!(blamed(&result), Some("position_bin_size"), "{bin}: {result:?}");
    }
    // A bin of a few hundredths of a cell still plans.
    let config = HybridAStarConfig::default()
        .with_position_bin_size(Some(0.001))
        .expect("positive");
    assert!(HybridAStar::new(config).position_bin_for(0.1).is_ok());
}

/// Too few heading bins blame `heading_bins`, not `turning_radius`.
#[test]
fn too_few_heading_bins_are_blamed() {
    let world = small_world();
    let request = PlanRequest::new(&world, Pose2::new(3.0, 5.0, 0.0), Pose2::new(17.0, 5.0, 0.0));
    for bins in [1, 2, 3] {
        let config = HybridAStarConfig::default().with_heading_bins(bins).expect("in range");
        let result = HybridAStar::new(config).plan(&request);
        assert_eq!(blamed(&result), Some("heading_bins"), "{bins}: {result:?}");
    }
}

/// Radii so small or large that the curves overflow (1e-300 among them):
/// `shortest_length` and `shortest_path` agree on whether there is a curve,
/// and every length returned is finite.
#[test]
fn curve_functions_agree_on_overflowing_radii() {
    let a = Pose2::new(0.0, 0.0, 0.0);
    let b = Pose2::new(3.0, 4.0, 1.0);
    for r in [1e-300, 1e-200, f64::MIN_POSITIVE, 1e300, f64::MAX] {
        let (rs_len, rs_path) = (
            reeds_shepp::shortest_length(a, b, r),
            reeds_shepp::shortest_path(a, b, r),
        );
        assert_eq!(rs_len.is_some(), rs_path.is_some(), "Reeds-Shepp {r}: {rs_len:?}");
        let (db_len, db_path) = (dubins::shortest_length(a, b, r), dubins::shortest_path(a, b, r));
        assert_eq!(db_len.is_some(), db_path.is_some(), "Dubins {r}: {db_len:?}");
        for len in [rs_len, db_len, rs_path.map(|p| p.length()), db_path.map(|p| p.length())]
            .into_iter()
            .flatten()
        {
            assert!(len.is_finite(), "{r}: {len}");
        }
    }
    assert!(reeds_shepp::shortest_length(a, b, 1e-300).is_none());
    assert!(dubins::shortest_path(a, b, 1e-300).is_none());
}

/// Between (-MAX, -MAX) and (MAX, MAX) the distance overflows; Dubins
/// returned a path of length 0.
#[test]
fn overflowing_distance_is_rejected() {
    let a = Pose2::new(-f64::MAX, -f64::MAX, 0.0);
    let b = Pose2::new(f64::MAX, f64::MAX, 0.0);
    assert!(dubins::shortest_path(a, b, 1.0).is_none());
    assert!(dubins::shortest_length(a, b, 1.0).is_none());
    assert!(reeds_shepp::shortest_path(a, b, 1.0).is_none());
    assert!(reeds_shepp::shortest_length(a, b, 1.0).is_none());
    assert!(reeds_shepp::all_paths(a, b, 1.0).is_empty());
}

/// A segment of length NaN or -1 would panic in `f64::clamp` when advanced:
/// the fields are private and the constructor rejects such lengths.
#[test]
fn segment_lengths_are_checked() {
    for length in [f64::NAN, -1.0, f64::INFINITY, f64::NEG_INFINITY] {
        let result = Segment::new(SegmentKind::Left, Direction::Forward, length);
        assert!(
            matches!(result, Err(HybridAStarError::Param(ParamError { name: "length", .. }))),
            "{length}: {result:?}"
        );
    }
    let seg = Segment::new(SegmentKind::Right, Direction::Reverse, 2.0).expect("valid");
    assert_eq!(
        (seg.kind(), seg.direction(), seg.length()),
        (SegmentKind::Right, Direction::Reverse, 2.0)
    );
    let name = |r: Result<Pose2, HybridAStarError>| match r {
        Err(HybridAStarError::Param(p)) => p.name,
        other => panic!("expected a parameter error, got {other:?}"),
    };
    assert_eq!(name(seg.advance(Pose2::default(), f64::NAN, 1.0)), "s");
    for radius in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(name(seg.advance(Pose2::default(), 1.0, radius)), "turning_radius");
    }
    // s is clamped: before the start is the start, past the end the end.
    let start = Pose2::new(1.0, 2.0, 0.3);
    assert_eq!(seg.advance(start, -1.0, 1.0).unwrap(), start);
    let end = seg.advance(start, 2.0, 1.0).unwrap();
    assert_eq!(seg.advance(start, f64::INFINITY, 1.0).unwrap(), end);
    // Two metres right in reverse on a unit circle: the heading turns by +2 rad.
    assert!(
        (ddmr_kinematics::normalize_angle(end.theta - start.theta) - 2.0).abs() < 1e-12,
        "{end:?}"
    );
}
