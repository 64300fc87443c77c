//! Property tests over random worlds: every returned path is valid under an
//! independent dense check, and the fast edge validator agrees with the
//! world's dense one.

use crate::strategies;

use ddmr_occupancy_grid::{Plan, PlanError, PlanRequest, Planner, Point, Pose2, World};
use ddmr_sampling_planners::{BiRrt, BiRrtConfig, Rrt, RrtConfig, RrtStar, RrtStarConfig, SegmentValidator};
use proptest::prelude::*;
use strategies::{Limited, SIDE, Scenario, dense_free, scenario};

const VD: f64 = 0.05;

/// Checks everything a returned path must satisfy: it starts at the start,
/// ends within the goal tolerance, has no segment longer than the
/// connection distance, carries nominal-speed times and is collision-free.
fn check_plan(sc: &Scenario, req: &PlanRequest<'_>, plan: &Plan, max_connection: f64) -> Result<(), TestCaseError> {
    let path = &plan.path;
    prop_assert!(!path.is_empty());
    let first = path.poses()[0];
    prop_assert_eq!(
        (first.x, first.y),
        (sc.start.x, sc.start.y),
        "path must start at the start"
    );
    let last = path.poses()[path.len() - 1];
    prop_assert!(
        last.distance(&req.goal) <= req.goal_tolerance + 1e-12,
        "path ends {} m from the goal",
        last.distance(&req.goal)
    );
    for w in path.poses().windows(2) {
        prop_assert!(
            w[0].distance(&w[1]) <= max_connection * (1.0 + 1e-12),
            "segment longer than the connection distance"
        );
    }
    prop_assert_eq!(path.times().len(), path.len());
    prop_assert_eq!(path.times()[0], req.start_time);
    let mut arc = 0.0;
    for i in 1..path.len() {
        arc += path.poses()[i - 1].distance(&path.poses()[i]);
        prop_assert!((path.times()[i] - (req.start_time + arc / req.nominal_speed)).abs() < 1e-9);
    }
    prop_assert!(dense_free(&sc.world, path, VD), "the dense check finds a collision");
    prop_assert!(
        sc.world.path_is_free(path, VD),
        "World::segment_is_free_at finds a collision"
    );
    prop_assert!(plan.path.length() <= plan.raw_length + 1e-9);
    prop_assert!(plan.stats.iterations >= 1 || path.len() == 1);
    prop_assert_eq!(
        plan.stats.tree_edges.len(),
        plan.stats.nodes - 1 + plan.stats.nodes_goal_tree.saturating_sub(1)
    );
    Ok(())
}

fn request(sc: &Scenario) -> PlanRequest<'_> {
    PlanRequest::new(&sc.world, sc.start_pose(), sc.goal_pose())
        .with_goal_tolerance(0.3)
        .with_nominal_speed(0.8)
        .with_start_time(strategies::START_TIME)
}

fn outcome(result: Result<Plan, PlanError>) -> Result<Option<Plan>, TestCaseError> {
    match result {
        Ok(plan) => Ok(Some(plan)),
        Err(PlanError::NoPathFound { .. }) => Ok(None),
        Err(e) => Err(TestCaseError::fail(format!("unexpected error {e}"))),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn rrt_paths_are_valid(sc in scenario(3), seed in 0u64..1000, shortcut in any::<bool>()) {
        let config = RrtConfig::default().with_validation_distance(VD).unwrap().with_shortcut(shortcut);
        let req = request(&sc).with_max_iterations(3000);
        if let Some(plan) = outcome(Rrt::with_seed(config, seed).plan(&req))? {
            check_plan(&sc, &req, &plan, 1.0)?;
        }
    }

    #[test]
    fn birrt_paths_are_valid(sc in scenario(3), seed in 0u64..1000, connect in any::<bool>(), shortcut in any::<bool>()) {
        let config = BiRrtConfig::default()
            .with_validation_distance(VD)
            .unwrap()
            .with_max_connection_distance(0.7)
            .unwrap()
            .with_connect_heuristic(connect)
            .with_shortcut(shortcut);
        let req = request(&sc).with_max_iterations(3000);
        if let Some(plan) = outcome(BiRrt::with_seed(config, seed).plan(&req))? {
            check_plan(&sc, &req, &plan, 0.7)?;
            // The goal tree's root is the goal itself.
            let last = plan.path.poses()[plan.path.len() - 1];
            prop_assert!(last.distance(&req.goal) == 0.0 || plan.path.len() == 1);
        }
    }

    #[test]
    fn rrt_star_paths_are_valid(sc in scenario(2), seed in 0u64..1000) {
        let config = RrtStarConfig::default().with_validation_distance(VD).unwrap();
        let req = request(&sc).with_max_iterations(800);
        if let Some(plan) = outcome(RrtStar::with_seed(config, seed).plan(&req))? {
            check_plan(&sc, &req, &plan, 1.0)?;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The fast validator returns exactly what the world's dense check does.
    #[test]
    fn validator_agrees_with_the_world(
        sc in scenario(3),
        segments in prop::collection::vec(
            ((-0.5..SIDE + 0.5, -0.5..SIDE + 0.5), (0.0f64..2.0 * std::f64::consts::PI), 0.0f64..6.0, 0.0f64..30.0, 0.0f64..8.0, 0.003f64..0.4),
            24,
        ),
    ) {
        let v = SegmentValidator::new(&sc.world);
        for ((x, y), angle, len, t_a, dt, vd) in segments {
            let a = Point::new(x, y);
            let b = Point::new(x + len * libm::cos(angle), y + len * libm::sin(angle));
            let want = sc.world.segment_is_free_at(a, t_a, b, t_a + dt, vd);
            prop_assert_eq!(v.is_free_at(a, t_a, b, t_a + dt, vd), want, "{:?} -> {:?} at {}..{} vd {}", a, b, t_a, t_a + dt, vd);
            // The static and moving halves combine to the whole.
            let halves = v.is_free_static(a, b, vd) && v.is_free_moving(a, t_a, b, t_a + dt, vd);
            prop_assert_eq!(halves, want);
            // Free of the moving obstacles at any times means free at these.
            if v.is_free_moving_always(a, b, vd) {
                prop_assert!(v.is_free_moving(a, t_a, b, t_a + dt, vd));
                prop_assert!(!v.is_free_static(a, b, vd) || want);
            }
        }
    }
}

/// Segments that graze obstacles are where skipping could go wrong: run the
/// comparison on many short segments hugging a wall and a moving disc.
#[test]
fn validator_agrees_on_grazing_segments() {
    let sc_world = strategies::world_with(
        &[strategies::StaticObstacle::Box(5.0, 0.0, 0.35, 8.0)],
        &[strategies::Mover {
            size: 0.8,
            square: false,
            from: (2.0, 2.0),
            to: (2.0, 10.0),
            speed: 1.0,
            policy: ddmr_occupancy_grid::MotionPolicy::Loop,
        }],
        0.25,
    );
    let v = SegmentValidator::new(&sc_world);
    let mut disagreements = 0;
    let mut blocked = 0;
    let total = 4000;
    for k in 0..total {
        let f = k as f64 / total as f64;
        // Vertical segments sweeping across the wall's inflated edge ...
        let x = 4.4 + 0.4 * f;
        let a = Point::new(x, 1.0 + 6.0 * f);
        let b = Point::new(x + 0.01 * (k % 7) as f64, 9.0);
        let want = sc_world.segment_is_free_at(a, 0.0, b, 3.0, 0.01);
        disagreements += usize::from(v.is_free_at(a, 0.0, b, 3.0, 0.01) != want);
        blocked += usize::from(!want);
        // ... and horizontal ones crossing the looping disc's lane at varied times.
        let a = Point::new(0.2, 1.0 + 8.0 * f);
        let b = Point::new(3.8, 1.0 + 8.0 * f);
        let t = 20.0 * f;
        let want = sc_world.segment_is_free_at(a, t, b, t + 2.0, 0.02);
        disagreements += usize::from(v.is_free_at(a, t, b, t + 2.0, 0.02) != want);
        blocked += usize::from(!want);
    }
    assert_eq!(disagreements, 0);
    // Both outcomes occur, so the comparison is not vacuous.
    assert!(
        blocked > total / 10 && blocked < 2 * total - total / 10,
        "blocked {blocked}"
    );
}

/// [`SegmentValidator::is_free_moving_always`] never calls an edge free
/// that the full check rejects at some times: random segments around the
/// tracks of a disc and a square of each motion policy, each checked at many
/// time windows (forward, backward, before the motions start, long after,
/// across restarts, NaN), against both the validator and the world's dense
/// check of the moving obstacles.
#[test]
fn free_at_any_time_implies_free_at_every_time() {
    use ddmr_occupancy_grid::MotionPolicy;
    use rand::{RngExt, SeedableRng};
    let movers: Vec<strategies::Mover> = [MotionPolicy::StopAtTarget, MotionPolicy::PingPong, MotionPolicy::Loop]
        .into_iter()
        .enumerate()
        .flat_map(|(k, policy)| {
            let y = 2.0 + 3.5 * k as f64;
            [false, true].map(|square| strategies::Mover {
                size: if square { 0.4 } else { 0.6 },
                square,
                from: (1.0 + 5.0 * f64::from(u8::from(square)), y),
                to: (4.5 + 5.0 * f64::from(u8::from(square)), y + 1.0),
                speed: 0.8,
                policy,
            })
        })
        .collect();
    let world = strategies::world_with(&[], &movers, 0.2);
    let v = SegmentValidator::new(&world);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
    let (mut always, mut blocked) = (0, 0);
    for _ in 0..4000 {
        let a = Point::new(rng.random_range(0.0..SIDE), rng.random_range(0.0..SIDE));
        let angle = rng.random_range(0.0..2.0 * std::f64::consts::PI);
        let len = rng.random_range(0.0..3.0);
        let b = Point::new(a.x + len * libm::cos(angle), a.y + len * libm::sin(angle));
        let vd = rng.random_range(0.01..0.5);
        let free_always = v.is_free_moving_always(a, b, vd);
        always += usize::from(free_always);
        for _ in 0..8 {
            let t_a = rng.random_range(-5.0..40.0);
            let t_b = t_a + rng.random_range(-3.0..10.0);
            for (t_a, t_b) in [(t_a, t_b), (t_b, t_a), (1e7 + t_a, 1e7 + t_b), (f64::NAN, t_b)] {
                let free = v.is_free_moving(a, t_a, b, t_b, vd);
                blocked += usize::from(!free);
                assert!(!free_always || free, "{a:?} -> {b:?} at {t_a}..{t_b} vd {vd}");
                // The world's dense check agrees where the static map is clear.
                if free_always && v.is_free_static(a, b, vd) {
                    assert!(world.segment_is_free_at(a, t_a, b, t_b, vd));
                }
            }
        }
    }
    // Both answers occur, and the full check does reject some windows.
    assert!(always > 400 && always < 3600, "always {always}");
    assert!(blocked > 1000, "blocked {blocked}");
}

/// The planners find paths in most random worlds (the property tests above
/// would pass vacuously otherwise).
#[test]
fn planners_usually_succeed_on_random_worlds() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = scenario(2);
    let mut ok = [0usize; 3];
    let n = 30;
    for seed in 0..n {
        let sc = strategy.new_tree(&mut runner).unwrap().current();
        let req = request(&sc);
        let rrt = RrtConfig::default().with_validation_distance(VD).unwrap();
        let bi = BiRrtConfig::default().with_validation_distance(VD).unwrap();
        let star = RrtStarConfig::default().with_validation_distance(VD).unwrap();
        let (req4000, req800) = (
            req.clone().with_max_iterations(4000),
            req.clone().with_max_iterations(800),
        );
        ok[0] += usize::from(Rrt::with_seed(rrt, seed).plan(&req4000).is_ok());
        ok[1] += usize::from(BiRrt::with_seed(bi, seed).plan(&req4000).is_ok());
        ok[2] += usize::from(RrtStar::with_seed(star, seed).plan(&req800).is_ok());
    }
    // Some random worlds have the goal sealed off; most do not.
    for (name, k) in ["RRT", "BiRRT", "RRT*"].iter().zip(ok) {
        assert!(k as f64 >= 0.6 * n as f64, "{name} succeeded in only {k} of {n} worlds");
    }
}

/// A corridor too narrow to pass a disc sweeping down it toward the robot:
/// a plan that ignores time exists (and hits the disc), but the time-aware
/// planners, which cannot wait, must all report that there is no path.
#[test]
fn no_timed_path_through_an_oncoming_obstacle() {
    let walls = [
        strategies::StaticObstacle::Box(0.0, 0.0, 12.0, 4.0),
        strategies::StaticObstacle::Box(0.0, 6.0, 12.0, 6.0),
    ];
    let disc = strategies::Mover {
        size: 0.6,
        square: false,
        from: (11.0, 5.0),
        to: (1.0, 5.0),
        speed: 0.5,
        policy: ddmr_occupancy_grid::MotionPolicy::PingPong,
    };
    let world = strategies::world_with(&walls, &[disc], 0.2);
    let req = PlanRequest::new(&world, Pose2::new(0.5, 5.0, 0.0), Pose2::new(11.5, 5.0, 0.0));
    let frozen_free = World::new(world.grid().clone(), 0.2).unwrap();
    let static_plan = BiRrt::with_seed(BiRrtConfig::default().with_validation_distance(0.02).unwrap(), 1)
        .plan(&PlanRequest::new(&frozen_free, req.start, req.goal))
        .unwrap();
    assert!(
        !world.path_is_free(&static_plan.path, 0.02),
        "the time-blind plan should hit the disc"
    );
    let limit = 1500;
    let results = [
        Rrt::with_seed(RrtConfig::default().with_validation_distance(0.02).unwrap(), 1)
            .plan(&req.clone().with_max_iterations(limit)),
        BiRrt::with_seed(BiRrtConfig::default().with_validation_distance(0.02).unwrap(), 1)
            .plan(&req.clone().with_max_iterations(limit)),
        RrtStar::with_seed(RrtStarConfig::default().with_validation_distance(0.02).unwrap(), 1)
            .plan(&req.clone().with_max_iterations(limit)),
    ];
    for r in results {
        assert!(
            matches!(&r, Err(PlanError::NoPathFound { stats, .. }) if stats.iterations <= limit),
            "{r:?}"
        );
    }
}

/// A disc crossing the straight line from start to goal just when the robot
/// would get there: the straight path collides in time, and every planner's
/// path is free at its own arrival times.
#[test]
fn time_aware_plans_dodge_a_crossing_obstacle() {
    // Robot from (1, 6) to (11, 6) at 1 m/s reaches x = 6 at t = 5 s; the
    // disc moves down x = 6 from y = 11 at 1 m/s, so it is at y = 6 at t = 5 s.
    let disc = strategies::Mover {
        size: 1.5,
        square: true,
        from: (6.0, 11.0),
        to: (6.0, -4.0),
        speed: 1.0,
        policy: ddmr_occupancy_grid::MotionPolicy::StopAtTarget,
    };
    let world = strategies::world_with(&[], &[disc], 0.2);
    let (a, b) = (Point::new(1.0, 6.0), Point::new(11.0, 6.0));
    assert!(
        !world.segment_is_free_at(a, 0.0, b, 10.0, 0.02),
        "the straight path must collide in time"
    );
    let req = PlanRequest::new(&world, Pose2::new(1.0, 6.0, 0.0), Pose2::new(11.0, 6.0, 0.0)).with_goal_tolerance(0.2);
    for seed in 0..4 {
        let mut planners: Vec<Box<dyn Planner>> = vec![
            Box::new(Rrt::with_seed(
                RrtConfig::default()
                    .with_validation_distance(0.02)
                    .map(|c| c.with_shortcut(true))
                    .unwrap(),
                seed,
            )),
            Box::new(BiRrt::with_seed(
                BiRrtConfig::default()
                    .with_validation_distance(0.02)
                    .map(|c| c.with_shortcut(true))
                    .unwrap(),
                seed,
            )),
            Box::new(Limited::new(
                RrtStar::with_seed(RrtStarConfig::default().with_validation_distance(0.02).unwrap(), seed),
                1500,
            )),
        ];
        for p in &mut planners {
            let plan = p.plan(&req).unwrap_or_else(|e| panic!("{} seed {seed}: {e}", p.name()));
            assert!(dense_free(&world, &plan.path, 0.02), "{} seed {seed}", p.name());
            assert!(world.path_is_free(&plan.path, 0.02));
        }
    }
}
