//! Hybrid A* on random worlds, checked independently of the planner's own
//! collision code, plus limits, determinism, bad input, reverse driving,
//! moving obstacles and the smoother.

use crate::strategies;

use core::f64::consts::PI;
use std::time::Duration;

use ddmr_hybrid_astar::{HybridAStar, HybridAStarConfig, HybridAStarError, MotionModel, SmootherConfig};
use ddmr_kinematics::validate::Expected;
use ddmr_kinematics::{ParamError, Pose2, angle_diff};
use ddmr_occupancy_grid::{
    Direction, MovingObstacle, ObstacleShape, OccupancyGrid, Path, PlanError, PlanRequest, Planner, Point, World,
};
use proptest::prelude::*;
use strategies::{Block, blocks, interior_pose};

const SIZE: f64 = 20.0;
const RES: f64 = 0.1;

fn world_with(blocks: &[Block], robot_radius: f64) -> World {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let cells = (SIZE / RES).round() as usize;
    let mut g = OccupancyGrid::new(cells, cells, RES, Point::origin()).expect("valid grid");
    for b in blocks {
        let hi = Point::new((b.x + b.w).min(SIZE - 1e-9), (b.y + b.h).min(SIZE - 1e-9));
        g.fill_rect(Point::new(b.x, b.y), hi, true).expect("inside the map");
    }
    World::new(g, robot_radius).expect("valid radius")
}

/// The independent check: every chord between consecutive poses passes the
/// world's own space-time segment test at a tenth of a cell.
fn dense_free(path: &Path, world: &World) -> Result<(), String> {
    for i in 0..path.poses().len().saturating_sub(1) {
        let (a, b) = (path.poses()[i], path.poses()[i + 1]);
        let ok = world.segment_is_free_at(
            Point::new(a.x, a.y),
            path.times()[i],
            Point::new(b.x, b.y),
            path.times()[i + 1],
            RES / 10.0,
        );
        if !ok {
            return Err(format!(
                "segment {i} from {a:?} to {b:?} at t {} collides",
                path.times()[i]
            ));
        }
    }
    Ok(())
}

/// Curvature, heading continuity and heading-direction agreement between consecutive poses.
fn kinematic_errors(path: &Path, turning_radius: f64) -> Result<(), String> {
    for i in 0..path.poses().len().saturating_sub(1) {
        let (a, b) = (path.poses()[i], path.poses()[i + 1]);
        let d = a.distance(&b);
        let dth = angle_diff(b.theta, a.theta).abs();
        // The heading turns by at most as much as on a circle of radius R
        // with the same chord: 2 asin(d / 2R), i.e. curvature at most 1 / R.
        if dth > 2.0 * libm::asin((0.5 * d / turning_radius).min(1.0)) + 1e-9 {
            return Err(format!("pose {i}: turns {dth} over {d} m with R {turning_radius}"));
        }
        // The chord leaves along the mean heading (reversed in reverse gear).
        if d > 1e-9 {
            let chord = libm::atan2(b.y - a.y, b.x - a.x);
            let mean = a.theta + 0.5 * angle_diff(b.theta, a.theta);
            let along = match path.directions()[i] {
                Direction::Forward => mean,
                Direction::Reverse => mean + PI,
            };
            let off = angle_diff(chord, along).abs();
            if off > libm::asin((0.5 * d / turning_radius).min(1.0)) + 1e-6 {
                return Err(format!(
                    "pose {i}: chord {chord} but heading {along} ({:?})",
                    path.directions()[i]
                ));
            }
        }
    }
    Ok(())
}

fn request<'a>(world: &'a World, start: Pose2, goal: Pose2) -> PlanRequest<'a> {
    PlanRequest::new(world, start, goal)
        .with_goal_tolerance(0.3)
        .with_goal_heading_tolerance(Some(0.2))
        .with_max_iterations(20_000)
}

fn planner(r: f64) -> HybridAStar {
    HybridAStar::new(
        HybridAStarConfig::default()
            .with_turning_radius(r)
            .expect("valid radius"),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn paths_on_random_worlds_are_valid(
        obstacles in blocks(10, SIZE),
        start in interior_pose(SIZE),
        goal in interior_pose(SIZE),
        r in 0.6f64..2.5,
        robot in 0.1f64..0.4,
        smooth in any::<bool>(),
        dubins in any::<bool>(),
        free_heading in any::<bool>(),
    ) {
        let world = world_with(&obstacles, robot);
        let mut req = request(&world, start, goal);
        if free_heading {
            req = req.with_goal_heading_tolerance(None);
        }
        prop_assume!(req.validate().is_ok());
        let mut config = HybridAStarConfig::default().with_turning_radius(r).expect("valid");
        if smooth {
            config = config.with_smoother(Some(SmootherConfig::default()));
        }
        if dubins {
            config = config.with_motion_model(MotionModel::Dubins);
        }
        let mut p = HybridAStar::new(config);
        match p.plan(&req) {
            Ok(plan) => {
                let path = &plan.path;
                prop_assert_eq!(path.poses()[0], start);
                prop_assert_eq!(path.directions().len(), path.poses().len() - 1);
                prop_assert!(req.is_goal_reached(path.poses().last().expect("non-empty")));
                if let Err(e) = dense_free(path, &world) { return Err(TestCaseError::fail(e)); }
                if let Err(e) = kinematic_errors(path, r) { return Err(TestCaseError::fail(e)); }
                for w in path.times().windows(2) {
                    prop_assert!(w[1] >= w[0]);
                }
                if dubins {
                    prop_assert!(path.directions().iter().all(|&d| d == Direction::Forward));
                }
                prop_assert!(plan.stats.iterations <= 20_000);
            }
            Err(PlanError::NoPathFound { stats, .. }) => prop_assert!(stats.iterations <= 20_000),
            Err(e) => return Err(TestCaseError::fail(format!("unexpected error {e}"))),
        }
    }
}

/// A case the property test once found: the smoother moved a vertex next to
/// a cusp so that a reverse chord pointed along the heading.
#[test]
fn smoothing_next_to_a_cusp_keeps_the_gear() {
    let world = world_with(
        &[
            Block {
                x: 9.519_557_251_172_43,
                y: 10.624_007_892_626_759,
                w: 0.3,
                h: 2.206_526_767_433_395,
            },
            Block {
                x: 8.449_706_512_501_98,
                y: 7.946_881_604_141_816,
                w: 0.3,
                h: 1.873_186_216_712_088_7,
            },
        ],
        0.25,
    );
    let start = Pose2::new(1.0, 13.617_698_890_225_12, 0.0);
    let goal = Pose2::new(14.941_438_997_750_13, 9.292_010_089_659_739, 2.893_018_182_169_818_4);
    let req = request(&world, start, goal);
    let config = HybridAStarConfig::default()
        .with_turning_radius(0.8)
        .expect("valid")
        .with_smoother(Some(SmootherConfig::default()));
    let plan = HybridAStar::new(config).plan(&req).expect("a path exists");
    dense_free(&plan.path, &world).expect("collision-free");
    kinematic_errors(&plan.path, 0.8).expect("drivable");
}

#[test]
fn same_request_gives_the_same_path() {
    let world = world_with(
        &[
            Block {
                x: 6.0,
                y: 0.0,
                w: 1.0,
                h: 12.0,
            },
            Block {
                x: 12.0,
                y: 8.0,
                w: 1.0,
                h: 12.0,
            },
        ],
        0.25,
    );
    let req = request(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(17.0, 17.0, PI / 2.0));
    let mut p = planner(1.0);
    let a = p.plan(&req).expect("a path exists");
    let b = p.plan(&req).expect("a path exists");
    let c = planner(1.0).plan(&req).expect("a path exists");
    assert_eq!(a.path, b.path);
    assert_eq!(a.path, c.path);
    assert_eq!(a.stats.iterations, c.stats.iterations);
    dense_free(&a.path, &world).expect("collision-free");
    kinematic_errors(&a.path, 1.0).expect("drivable");
}

#[test]
fn walled_off_goal_fails_within_the_limit() {
    // The goal sits in a closed box: the 2-D heuristic sees it cannot be reached.
    let world = world_with(
        &[
            Block {
                x: 12.0,
                y: 12.0,
                w: 6.0,
                h: 0.5,
            },
            Block {
                x: 12.0,
                y: 17.5,
                w: 6.0,
                h: 0.5,
            },
            Block {
                x: 12.0,
                y: 12.0,
                w: 0.5,
                h: 6.0,
            },
            Block {
                x: 17.5,
                y: 12.0,
                w: 0.5,
                h: 6.0,
            },
        ],
        0.25,
    );
    let req = request(&world, Pose2::new(3.0, 3.0, 0.0), Pose2::new(15.0, 15.0, 0.0)).with_max_iterations(500);
    match planner(1.0).plan(&req) {
        Err(PlanError::NoPathFound { stats, .. }) => assert!(stats.iterations <= 500),
        other => panic!("expected NoPathFound, got {other:?}"),
    }
}

#[test]
fn kinematically_unreachable_goal_stops_at_the_expansion_limit() {
    // A 1.2 m wide dead end, goal facing out of it: reachable in 2-D, but a
    // forward-only car of radius 2 cannot turn round inside.
    let world = world_with(
        &[
            Block {
                x: 5.0,
                y: 9.0,
                w: 12.0,
                h: 0.5,
            },
            Block {
                x: 5.0,
                y: 10.7,
                w: 12.0,
                h: 0.5,
            },
            Block {
                x: 16.5,
                y: 9.0,
                w: 0.5,
                h: 2.2,
            },
        ],
        0.2,
    );
    let config = HybridAStarConfig::default()
        .with_motion_model(MotionModel::Dubins)
        .with_turning_radius(2.0)
        .expect("valid");
    let req = PlanRequest::new(&world, Pose2::new(8.0, 10.1, 0.0), Pose2::new(14.0, 10.1, PI))
        .with_goal_tolerance(0.3)
        .with_goal_heading_tolerance(Some(0.2))
        .with_max_iterations(3000);
    match HybridAStar::new(config).plan(&req) {
        Err(PlanError::NoPathFound { stats, .. }) => assert!(stats.iterations <= 3000),
        other => panic!("expected NoPathFound, got {other:?}"),
    }
    // The wall-time limit stops it too.
    let req = req
        .with_max_iterations(usize::MAX)
        .with_max_wall_time(Duration::from_millis(1));
    let config = HybridAStarConfig::default()
        .with_motion_model(MotionModel::Dubins)
        .with_turning_radius(2.0)
        .expect("valid");
    assert!(matches!(
        HybridAStar::new(config).plan(&req),
        Err(PlanError::NoPathFound { .. })
    ));
}

#[test]
fn goal_straight_behind_is_reached_in_reverse() {
    let world = world_with(&[], 0.2);
    let req = request(&world, Pose2::new(10.0, 10.0, 0.0), Pose2::new(8.5, 10.0, 0.0));
    let plan = planner(2.0).plan(&req).expect("a path exists");
    assert!(plan.path.directions().iter().all(|&d| d == Direction::Reverse));
    assert!((plan.path.length() - 1.5).abs() < 0.31);
    kinematic_errors(&plan.path, 2.0).expect("drivable");
    // Forward only, the same goal needs a loop.
    let config = HybridAStarConfig::default().with_motion_model(MotionModel::Dubins);
    let plan = HybridAStar::new(config).plan(&req).expect("a path exists");
    assert!(plan.path.directions().iter().all(|&d| d == Direction::Forward));
    assert!(plan.path.length() > 2.0 * PI);
    dense_free(&plan.path, &world).expect("collision-free");
}

#[test]
fn moving_obstacle_is_avoided_at_arrival_times() {
    // A large disc sweeps down across the straight line to the goal; the robot
    // at 1 m/s would meet it there, so the path must bend or go round.
    let world = world_with(&[], 0.2).with_obstacle(
        MovingObstacle::new(
            ObstacleShape::disc(1.5).expect("valid"),
            Point::new(10.0, 19.0),
            Point::new(10.0, 1.0),
            1.0,
        )
        .expect("valid"),
    );
    let start = Pose2::new(2.0, 10.0, 0.0);
    let goal = Pose2::new(18.0, 10.0, 0.0);
    let req = request(&world, start, goal);
    let plan = planner(1.5).plan(&req).expect("a path exists");
    dense_free(&plan.path, &world).expect("collision-free in space-time");
    kinematic_errors(&plan.path, 1.5).expect("drivable");
    // The straight line would have collided.
    let straight = Path::timed(vec![start, goal], vec![Direction::Forward], 0.0, 1.0).expect("valid");
    assert!(!world.path_is_free(&straight, RES / 10.0));
    // With the obstacle long gone (late start), the straight line is taken.
    let late = request(&world, start, goal).with_start_time(100.0);
    let plan = planner(1.5).plan(&late).expect("a path exists");
    assert!(plan.path.length() < 16.0 + 1e-6);
    assert!((plan.path.times()[0] - 100.0).abs() < 1e-12);
}

/// Sum of squared second differences of the positions: the smoothness term
/// of Dolgov et al.'s objective.
fn roughness(path: &Path) -> f64 {
    path.poses()
        .windows(3)
        .map(|w| {
            let (ax, ay) = (w[2].x - 2.0 * w[1].x + w[0].x, w[2].y - 2.0 * w[1].y + w[0].y);
            ax * ax + ay * ay
        })
        .sum()
}

#[test]
fn smoother_keeps_validity_and_reports_both_lengths() {
    let world = world_with(
        &[
            Block {
                x: 6.0,
                y: 0.0,
                w: 1.0,
                h: 11.0,
            },
            Block {
                x: 12.0,
                y: 9.0,
                w: 1.0,
                h: 11.0,
            },
        ],
        0.25,
    );
    let req = request(&world, Pose2::new(2.0, 2.0, PI / 2.0), Pose2::new(17.0, 17.0, PI / 2.0));
    let raw = planner(1.0).plan(&req).expect("a path exists");
    for weights in [(0.0, 2.0, 1.0), (0.2, 2.0, 1.0), (5.0, 0.0, 0.0)] {
        let smoother = SmootherConfig::default()
            .with_weights(weights.0, weights.1, weights.2)
            .expect("valid weights");
        let config = HybridAStarConfig::default()
            .with_turning_radius(1.0)
            .expect("valid")
            .with_smoother(Some(smoother));
        let smooth = HybridAStar::new(config).plan(&req).expect("a path exists");
        // raw_length is the search's path in both cases.
        assert!((smooth.raw_length - raw.path.length()).abs() < 1e-9);
        assert!((raw.raw_length - raw.path.length()).abs() < 1e-9);
        dense_free(&smooth.path, &world).expect("collision-free");
        kinematic_errors(&smooth.path, 1.0).expect("within the curvature bound");
        assert_eq!(smooth.path.poses().first(), raw.path.poses().first());
        assert_eq!(smooth.path.poses().last(), raw.path.poses().last());
        assert_eq!(smooth.path.directions(), raw.path.directions());
        assert_ne!(smooth.path.poses(), raw.path.poses(), "weights {weights:?}");
        if weights.0 == 0.0 {
            // Without the obstacle term the smoother only lowers its smoothness term.
            assert!(roughness(&smooth.path) < roughness(&raw.path), "weights {weights:?}");
        } else if weights.2 == 0.0 {
            // The obstacle term alone only pushes the path away from obstacles.
            assert!(world.path_clearance(&smooth.path) >= world.path_clearance(&raw.path) - 1e-9);
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let c = HybridAStarConfig::default();
    assert!(matches!(
        c.clone().with_turning_radius(0.0),
        Err(HybridAStarError::Param(ParamError {
            name: "turning_radius",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(c.clone().with_turning_radius(-1.0).is_err());
    assert!(matches!(
        c.clone().with_turning_radius(f64::NAN),
        Err(HybridAStarError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        c.clone().with_heading_bins(0),
        Err(HybridAStarError::Param(ParamError {
            name: "heading_bins",
            expected: Expected::InRange { .. },
            ..
        }))
    ));
    assert!(c.clone().with_curvatures(0).is_err());
    assert!(c.clone().with_primitive_length(Some(0.0)).is_err());
    assert!(c.clone().with_primitive_length(Some(f64::INFINITY)).is_err());
    assert!(c.clone().with_reverse_cost(0.0).is_err());
    assert!(matches!(
        c.clone().with_steering_penalty(-0.1),
        Err(HybridAStarError::Param(ParamError {
            name: "steering_penalty",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        c.clone().with_curvatures(64),
        Err(HybridAStarError::Param(ParamError {
            expected: Expected::InRange { low: 1.0, high: 63.0 },
            ..
        }))
    ));
    assert!(c.clone().with_curvatures(63).is_ok() && c.clone().with_heading_bins(1 << 16).is_ok());
    assert!(c.clone().with_heading_bins(usize::MAX).is_err());
    assert!(c.clone().with_heuristic_weight(f64::NAN).is_err());
    assert!(c.clone().with_path_spacing(Some(-1.0)).is_err());
    assert!(matches!(
        SmootherConfig::default().with_step(0.0),
        Err(HybridAStarError::Param(ParamError {
            name: "step",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        SmootherConfig::default().with_step(0.9),
        Err(HybridAStarError::Param(ParamError {
            name: "step",
            expected: Expected::AtMost { max: 0.5 },
            ..
        }))
    ));
    assert!(SmootherConfig::default().with_step(0.5).is_ok());

    let world = world_with(&[], 0.2);
    // A primitive too short to leave a 0.1 m cell.
    let short = HybridAStarConfig::default()
        .with_primitive_length(Some(0.05))
        .expect("positive");
    let req = request(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(8.0, 8.0, 0.0));
    assert!(matches!(
        HybridAStar::new(short).plan(&req),
        Err(PlanError::Param(ParamError {
            name: "primitive_length",
            ..
        }))
    ));
    // Longer than a quarter circle.
    let long = HybridAStarConfig::default()
        .with_primitive_length(Some(4.0))
        .expect("positive");
    assert!(matches!(
        HybridAStar::new(long).plan(&req),
        Err(PlanError::Param(ParamError {
            name: "primitive_length",
            ..
        }))
    ));
    // A path spacing that would split a primitive into millions of poses.
    let fine = HybridAStarConfig::default()
        .with_path_spacing(Some(1e-9))
        .expect("positive");
    assert!(matches!(
        HybridAStar::new(fine).plan(&req),
        Err(PlanError::Param(ParamError {
            name: "path_spacing",
            ..
        }))
    ));
    // A turning radius too small for the cells.
    let tiny = HybridAStarConfig::default()
        .with_turning_radius(0.05)
        .expect("positive");
    assert!(matches!(
        HybridAStar::new(tiny).plan(&req),
        Err(PlanError::Param(ParamError {
            name: "turning_radius",
            ..
        }))
    ));
    // NaN and out-of-map poses.
    let mut p = planner(1.0);
    let nan = request(
        &world,
        Pose2 {
            x: f64::NAN,
            y: 1.0,
            theta: 0.0,
        },
        Pose2::new(8.0, 8.0, 0.0),
    );
    assert!(matches!(
        p.plan(&nan),
        Err(PlanError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    let nan = request(
        &world,
        Pose2::new(2.0, 2.0, 0.0),
        Pose2 {
            x: 8.0,
            y: 8.0,
            theta: f64::NAN,
        },
    );
    assert!(matches!(
        p.plan(&nan),
        Err(PlanError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    let out = request(&world, Pose2::new(-2.0, 2.0, 0.0), Pose2::new(8.0, 8.0, 0.0));
    assert!(matches!(p.plan(&out), Err(PlanError::StartOutsideMap { .. })));
    assert_eq!(p.name(), "Hybrid A*");
}

#[test]
fn start_at_goal_is_a_one_pose_path() {
    let world = world_with(&[], 0.2);
    let s = Pose2::new(5.0, 5.0, 1.0);
    let plan = planner(1.0).plan(&request(&world, s, s)).expect("trivial");
    assert_eq!(plan.path.poses(), vec![s]);
    assert!(plan.path.directions().is_empty());
    assert_eq!(plan.path.times(), vec![0.0]);
}

#[test]
fn tree_edges_are_recorded_on_request() {
    let world = world_with(
        &[Block {
            x: 9.0,
            y: 0.0,
            w: 1.0,
            h: 15.0,
        }],
        0.2,
    );
    let req = request(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(17.0, 2.0, 0.0));
    let config = HybridAStarConfig::default()
        .with_turning_radius(1.0)
        .expect("valid")
        .with_tree_recording(true);
    let plan = HybridAStar::new(config).plan(&req).expect("a path exists");
    assert_eq!(plan.stats.tree_edges.len(), plan.stats.nodes - 1);
    assert!(
        planner(1.0)
            .plan(&req)
            .expect("a path exists")
            .stats
            .tree_edges
            .is_empty()
    );
}

#[test]
fn search_memory_is_reported() {
    let world = world_with(
        &[Block {
            x: 9.0,
            y: 0.0,
            w: 1.0,
            h: 15.0,
        }],
        0.2,
    );
    let req = request(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(17.0, 2.0, 0.0));
    let mut p = planner(1.0);
    assert_eq!(p.last_search_memory(), None);
    let plan = p.plan(&req).expect("a path exists");
    let bytes = p.last_search_memory().expect("set by the search");
    // A node holds a pose, two costs, a parent and flags: at least 48 bytes.
    assert!(
        bytes >= plan.stats.nodes * 48,
        "{bytes} bytes for {} nodes",
        plan.stats.nodes
    );
    // The 200 x 200 map's 2-D heuristic alone is a few hundred kB; all of it stays far below 100 MB.
    assert!(bytes < 100_000_000);
}
