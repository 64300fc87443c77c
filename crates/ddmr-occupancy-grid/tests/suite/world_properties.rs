//! Property tests of moving things and the world's space-time queries,
//! against independent geometry.

use crate::strategies;

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{
    MotionPolicy, MovingObstacle, OccupancyGrid, PaperWorldConfig, PlanError, PlanRequest, Planner, Point, Pose2,
    StopReason, StraightLine, World, paper_world_1, paper_world_2,
};
use proptest::prelude::*;
use strategies::{ShapeSpec, at, brute_distance, fraction_pair, motion, point, shape_spec, small_grid};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Positions never jump (except a Loop's restart), never exceed the
    /// speed, stay on the segment and reach the target at distance / speed.
    #[test]
    fn motion_is_continuous_and_arrives_on_time(m in motion(), t in 0.0f64..200.0, dt in 1e-6f64..0.5) {
        let (p, q) = (m.position_at(t), m.position_at(t + dt));
        let tol = 1e-9 * (1.0 + m.length());
        let restarted = m.policy() == MotionPolicy::Loop && (m.speed() * t / m.length()).floor() != (m.speed() * (t + dt) / m.length()).floor();
        if !restarted {
            prop_assert!((q - p).norm() <= m.speed() * dt + tol, "moved {} in {dt} s at {} m/s", (q - p).norm(), m.speed());
        }
        // On the segment from start to target.
        let d = (p - m.start()).norm() + (m.target() - p).norm();
        prop_assert!((d - m.length()).abs() <= tol);
        // Arrival.
        let arrival = m.length() / m.speed();
        prop_assert!((m.arrival_time() - arrival).abs() <= 1e-12 * arrival.max(1.0));
        if m.policy() == MotionPolicy::Loop {
            // A loop restarts at the start at the arrival instant; it reaches
            // the target as t approaches arrival from below.
            let before = arrival * (1.0 - 1e-12);
            prop_assert!((m.position_at(before) - m.target()).norm() <= tol + m.speed() * arrival * 1e-12);
            let at_arrival = m.position_at(arrival);
            prop_assert!((at_arrival - m.start()).norm() <= tol || (at_arrival - m.target()).norm() <= tol);
        } else {
            prop_assert!((m.position_at(arrival) - m.target()).norm() <= tol);
        }
        if t < arrival {
            prop_assert!(((p - m.start()).norm() - m.speed() * t).abs() <= tol);
        } else if m.policy() == MotionPolicy::StopAtTarget {
            prop_assert_eq!(p, m.target());
        }
    }

    /// Exact obstacle distances equal an independent computation.
    #[test]
    fn obstacle_distance_matches_independent_geometry(
        spec in shape_spec(), m in motion(), angle in -4.0f64..4.0, p in point(), t in 0.0f64..100.0
    ) {
        let o = MovingObstacle::with_motion(spec.build(), m).with_orientation(angle).unwrap();
        let c = m.position_at(t);
        let want = spec.distance(c, angle, p);
        let got = o.distance_at(p, t);
        prop_assert!((got - want).abs() <= 1e-9 * (1.0 + want), "{got} vs {want}");
        prop_assert!((p - c).norm() - o.shape().bounding_radius() <= got + 1e-9);
        for r in [0.0, 0.3, 1.0] {
            if (want - r).abs() > 1e-9 {
                prop_assert_eq!(o.collides_with_disc(p, r, t), want <= r);
            }
        }
    }

    /// is_free_at and clearance_at equal brute force over the static cells
    /// and independent obstacle distances.
    #[test]
    fn world_point_queries_match_brute_force(
        grid in small_grid(),
        r_cells in 0.0f64..2.0,
        specs in proptest::collection::vec((shape_spec(), fraction_pair(0.0, 1.0), fraction_pair(0.0, 1.0), 0.1f64..3.0), 0..4),
        f in fraction_pair(-0.1, 1.1),
        t in 0.0f64..30.0,
    ) {
        let r = r_cells * grid.resolution();
        let scale = grid.resolution() * 0.05;
        let obstacles: Vec<(ShapeSpec, MovingObstacle)> = specs
            .into_iter()
            .map(|(s, fa, fb, v)| {
                let spec = s.scaled(scale);
                let o = MovingObstacle::new(spec.build(), at(&grid, fa), at(&grid, fb), v * grid.resolution()).unwrap();
                (spec, o)
            })
            .collect();
        let world = World::new(grid.clone(), r).unwrap().with_obstacles(obstacles.iter().map(|(_, o)| o.clone()));
        let p = at(&grid, f);
        let static_clear = grid.world_to_cell(p).map(|(ix, iy)| brute_distance(&grid, ix, iy));
        let moving: Vec<f64> = obstacles.iter().map(|(s, o)| s.distance(o.position_at(t), 0.0, p)).collect();
        let want_free = static_clear.is_some_and(|d| d > r) && moving.iter().all(|&d| d > r);
        let borderline = static_clear.is_some_and(|d| (d - r).abs() < 1e-9) || moving.iter().any(|&d| (d - r).abs() < 1e-9);
        if !borderline {
            prop_assert_eq!(world.is_free_at(p, t), want_free);
        }
        let want_clear = moving.iter().copied().fold(static_clear.unwrap_or(0.0), f64::min);
        let got = world.clearance_at(p, t);
        prop_assert!(got == want_clear || (got - want_clear).abs() <= 1e-9 * (1.0 + want_clear), "{got} vs {want_clear}");
    }

    /// segment_is_free_at is the conjunction of is_free_at over the states
    /// at the validation spacing, at interpolated times.
    #[test]
    fn segment_check_is_conjunction_of_states(
        spec in shape_spec(), m in motion(), a in point(), b in point(), ta in 0.0f64..50.0, dur in 0.0f64..50.0, vd in 0.2f64..5.0
    ) {
        let grid = OccupancyGrid::new(100, 100, 1.0, Point::new(-50.0, -50.0)).unwrap();
        let world = World::new(grid, 0.5).unwrap().with_obstacle(MovingObstacle::with_motion(spec.build(), m));
        let n = ((b - a).norm() / vd).ceil().max(1.0) as usize;
        let want = (0..=n).all(|i| {
            let s = i as f64 / n as f64;
            world.is_free_at(a + (b - a) * s, ta + dur * s)
        });
        prop_assert_eq!(world.segment_is_free_at(a, ta, b, ta + dur, vd), want);
    }

    /// The swept-circle reject is conservative: when it rules an obstacle
    /// out, no state along the segment at any spacing touches it.
    #[test]
    fn swept_reject_is_conservative(
        spec in shape_spec(), m in motion(), a in point(), b in point(), ta in 0.0f64..60.0, dur in -20.0f64..20.0, r in 0.0f64..2.0
    ) {
        let o = MovingObstacle::with_motion(spec.build(), m);
        if !o.may_collide_along(a, ta, b, ta + dur, r) {
            for i in 0..=400 {
                let s = f64::from(i) / 400.0;
                let (p, t) = (a + (b - a) * s, ta + dur * s);
                prop_assert!(!o.collides_with_disc(p, r, t), "state {} at t = {} collides", p, t);
            }
        }
    }

    /// A snapshot marks exactly the static cells plus the cells whose
    /// centres are inside an obstacle at that time.
    #[test]
    fn snapshot_rasterises_obstacles_at_t(grid in small_grid(), spec in shape_spec(), fa in fraction_pair(0.0, 1.0), fb in fraction_pair(0.0, 1.0), angle in -3.0f64..3.0, t in 0.0f64..20.0) {
        let spec = spec.scaled(grid.resolution() * 2.0);
        let o = MovingObstacle::new(spec.build(), at(&grid, fa), at(&grid, fb), grid.resolution())
            .unwrap()
            .with_orientation(angle)
            .unwrap();
        let c = o.position_at(t);
        let world = World::new(grid.clone(), 0.0).unwrap().with_obstacle(o);
        let snap = world.snapshot(t);
        for iy in 0..grid.height() {
            for ix in 0..grid.width() {
                let centre = grid.cell_center(ix, iy).unwrap();
                let d = spec.distance(c, angle, centre);
                let inside = d == 0.0;
                // Centres within rounding of the boundary may go either way.
                let probe = |dx: f64, dy: f64| spec.distance(c, angle, centre + nalgebra::Vector2::new(dx, dy)) > 0.0;
                let near_edge = (d > 0.0 && d < 1e-9)
                    || (inside && (probe(1e-9, 0.0) || probe(-1e-9, 0.0) || probe(0.0, 1e-9) || probe(0.0, -1e-9)));
                if !near_edge {
                    let want = grid.is_occupied_cell(ix, iy) || inside;
                    prop_assert_eq!(snap.is_occupied_cell(ix, iy), want, "cell ({}, {})", ix, iy);
                }
            }
        }
    }
}

#[test]
fn paper_worlds_have_the_papers_layout() {
    let cfg = PaperWorldConfig::default();
    let w1 = paper_world_1(&cfg).unwrap();
    let (lo, hi) = w1.world.bounds();
    assert_eq!((lo, hi), (Point::new(0.0, 0.0), Point::new(100.0, 100.0)));
    assert_eq!(w1.world.grid().width(), 1000);
    assert_eq!(w1.world.obstacles()[1].position_at(0.0), Point::new(80.0, 70.0));
    let kinds: Vec<_> = w1.world.obstacles().iter().map(|o| o.shape().kind_name()).collect();
    assert_eq!(kinds, ["disc", "rectangle", "polygon"]);
    // Obstacle 1 moves (40, 30) -> (10, 10), 36.06 m, at 0.5 m/s.
    let o = &w1.world.obstacles()[0];
    let arrive = (Point::new(10.0, 10.0) - Point::new(40.0, 30.0)).norm() / 0.5;
    assert!((o.motion().as_linear().unwrap().arrival_time() - arrive).abs() < 1e-9);
    let w2 = paper_world_2(&cfg).unwrap();
    assert_eq!(w2.start, Point::new(20.0, 20.0));
    let g = &w2.goals[4];
    assert_eq!(g.position_at(0.0), Point::new(75.0, 80.0));
    let after_10s = g.position_at(10.0);
    assert!(((after_10s - Point::new(75.0, 80.0)).norm() - 2.0).abs() < 1e-9);
}

#[test]
fn straight_line_planner_plans_or_reports_no_path() {
    let scen = paper_world_1(&PaperWorldConfig::default()).unwrap();
    let world = &scen.world;
    let mut planner: Box<dyn Planner> = Box::new(StraightLine::new(0.1).unwrap());
    assert_eq!(planner.name(), "straight-line");
    // From the start straight up: free of obstacles.
    let req = PlanRequest::new(world, Pose2::new(20.0, 10.0, 0.0), Pose2::new(20.0, 2.0, 0.0));
    let plan = planner.plan(&req).unwrap();
    assert!((plan.path.length() - 8.0).abs() < 1e-12);
    assert_eq!(plan.path.times(), &[0.0, 8.0]);
    assert!(world.path_is_free(&plan.path, 0.1));
    // Straight through obstacle 1's start position at t = 0.
    let req = PlanRequest::new(world, Pose2::new(30.0, 30.0, 0.0), Pose2::new(50.0, 30.0, 0.0));
    match planner.plan(&req) {
        Err(PlanError::NoPathFound { reason, stats }) => {
            assert_eq!(reason, StopReason::Blocked);
            assert_eq!((stats.iterations, stats.nodes), (1, 1));
        }
        other => panic!("expected NoPathFound, got {other:?}"),
    }
    // The same segment much later, after obstacle 1 has left: free.
    let req = req.with_start_time(200.0);
    assert!(planner.plan(&req).is_ok());
    assert!(matches!(
        StraightLine::new(0.0),
        Err(PlanError::Param(ParamError { .. }))
    ));
    assert!(matches!(
        StraightLine::new(f64::NAN),
        Err(PlanError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
}

#[test]
fn min_clearance_of_a_path_near_an_obstacle() {
    let scen = paper_world_1(&PaperWorldConfig::default()).unwrap();
    // Obstacle 1 is a 3 m disc at (40, 30) at t = 0.
    let path =
        ddmr_occupancy_grid::Path::from_points(&[Point::new(40.0, 40.0), Point::new(40.0, 35.0)], 0.0, 1.0).unwrap();
    // At t = 5 s, the disc has moved 2.5 m toward (10, 10).
    let c = scen.world.obstacles()[0].position_at(5.0);
    let want =
        ((Point::new(40.0, 35.0) - c).norm() - 3.0).min((Point::new(40.0, 40.0) - Point::new(40.0, 30.0)).norm() - 3.0);
    assert!((scen.world.path_clearance(&path) - want).abs() < 1e-9);
}
