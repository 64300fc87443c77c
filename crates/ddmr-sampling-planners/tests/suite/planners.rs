//! Behaviour tests: unreachable goals, RRT* convergence, determinism, bad
//! inputs and limits, for all three planners.

use crate::strategies;

use ddmr_kinematics::validate::{Expected, ParamError};
use std::time::Duration;

use ddmr_occupancy_grid::{MotionPolicy, Plan, PlanError, PlanRequest, Planner, Point, Pose2, StopReason, World};
use ddmr_sampling_planners::{BiRrt, BiRrtConfig, InformedRrtStar, Rrt, RrtConfig, RrtStar, RrtStarConfig};
use proptest::prelude::*;
use strategies::{Limited, Mover, StaticObstacle, world_with};

const VD: f64 = 0.05;

fn rrt(seed: u64, iterations: usize) -> Limited<Rrt> {
    Limited::new(
        Rrt::with_seed(RrtConfig::default().with_validation_distance(VD).unwrap(), seed),
        iterations,
    )
}

fn birrt(seed: u64, iterations: usize) -> Limited<BiRrt> {
    Limited::new(
        BiRrt::with_seed(BiRrtConfig::default().with_validation_distance(VD).unwrap(), seed),
        iterations,
    )
}

fn star(seed: u64, iterations: usize) -> Limited<RrtStar> {
    Limited::new(
        RrtStar::with_seed(RrtStarConfig::default().with_validation_distance(VD).unwrap(), seed),
        iterations,
    )
}

fn star_k(seed: u64, iterations: usize) -> Limited<RrtStar> {
    Limited::new(
        RrtStar::with_seed(
            RrtStarConfig::default()
                .with_validation_distance(VD)
                .unwrap()
                .with_k_nearest(true),
            seed,
        ),
        iterations,
    )
}

fn informed(seed: u64, iterations: usize) -> Limited<InformedRrtStar> {
    Limited::new(
        InformedRrtStar::with_seed(RrtStarConfig::default().with_validation_distance(VD).unwrap(), seed),
        iterations,
    )
}

fn all(seed: u64, iterations: usize) -> Vec<Box<dyn Planner>> {
    vec![
        Box::new(rrt(seed, iterations)),
        Box::new(birrt(seed, iterations)),
        Box::new(star(seed, iterations)),
        Box::new(star_k(seed, iterations)),
        Box::new(informed(seed, iterations)),
    ]
}

/// RRT* and its variants, by name, for a seed and an iteration limit.
type MakeStar = fn(u64, usize) -> Box<dyn Planner>;

const STARS: [(&str, MakeStar); 3] = [
    ("RRT*", |s, n| Box::new(star(s, n))),
    ("RRT* (k-nearest)", |s, n| Box::new(star_k(s, n))),
    ("Informed RRT*", |s, n| Box::new(informed(s, n))),
];

/// A square ring of wall around `(cx, cy)`: inner half side `inner`, wall `wall` thick.
fn ring(cx: f64, cy: f64, inner: f64, wall: f64) -> Vec<StaticObstacle> {
    let (o, s) = (inner + wall, 2.0 * (inner + wall));
    vec![
        StaticObstacle::Box(cx - o, cy - o, s, wall),
        StaticObstacle::Box(cx - o, cy + inner, s, wall),
        StaticObstacle::Box(cx - o, cy - o, wall, s),
        StaticObstacle::Box(cx + inner, cy - o, wall, s),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// With the goal walled off, every planner gives up with NoPathFound
    /// within its iteration limit.
    #[test]
    fn walled_off_goal_is_no_path(cx in 5.0f64..9.0, cy in 5.0f64..9.0, inner in 0.6f64..1.5, seed in 0u64..100) {
        let world = world_with(&ring(cx, cy, inner, 0.3), &[], 0.1);
        let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(cx, cy, 0.0));
        prop_assert_eq!(req.validate(), Ok(()));
        let limit = 600;
        for mut p in all(seed, limit) {
            match p.plan(&req) {
                Err(PlanError::NoPathFound { stats, .. }) => {
                    prop_assert!(stats.iterations <= limit, "{}: {} iterations", p.name(), stats.iterations);
                    prop_assert!(stats.nodes >= 1);
                }
                other => prop_assert!(false, "{}: expected NoPathFound, got {:?}", p.name(), other.map(|pl| pl.raw_length)),
            }
        }
    }
}

fn cluttered() -> World {
    world_with(&strategies::CLUTTER, &[], 0.15)
}

#[test]
fn rrt_star_never_gets_longer_with_more_iterations() {
    // With the same seed, a run of n iterations is the start of a run of
    // more: the best cost c_best after each limit never increases (for
    // Informed RRT*, whose samples shrink with it, too).
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    for ((name, make), seed) in STARS.iter().flat_map(|s| (0..4).map(move |seed| (s, seed))) {
        let mut last = f64::INFINITY;
        let mut lengths = Vec::new();
        for iterations in [300, 600, 900, 1200, 1800, 2400] {
            match make(seed, iterations).plan(&req) {
                Ok(plan) => {
                    assert!(
                        plan.raw_length <= last + 1e-9,
                        "{name}, seed {seed}: {lengths:?} then {}",
                        plan.raw_length
                    );
                    last = plan.raw_length;
                    lengths.push(plan.raw_length);
                }
                Err(PlanError::NoPathFound { .. }) => assert!(last.is_infinite(), "found, then lost, a path"),
                Err(e) => panic!("{e}"),
            }
        }
        assert!(last.is_finite(), "{name}, seed {seed}: no path in 2400 iterations");
    }
}

#[test]
fn rrt_star_is_monotone_with_moving_obstacles_too() {
    let movers = [Mover {
        size: 0.8,
        square: false,
        from: (2.0, 10.0),
        to: (10.0, 2.0),
        speed: 0.4,
        policy: MotionPolicy::PingPong,
    }];
    let world = world_with(&[StaticObstacle::Disc(6.0, 6.0, 1.5)], &movers, 0.15);
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    for ((name, make), seed) in STARS.iter().flat_map(|s| (0..3).map(move |seed| (s, seed))) {
        let mut last = f64::INFINITY;
        for iterations in [400, 800, 1600] {
            let plan = make(seed, iterations).plan(&req).expect("open map");
            assert!(plan.raw_length <= last + 1e-9, "{name}, seed {seed}");
            assert!(strategies::dense_free(&world, &plan.path, VD));
            last = plan.raw_length;
        }
    }
}

#[test]
fn rrt_star_approaches_the_straight_line_on_an_empty_map() {
    let world = world_with(&[], &[], 0.0);
    let req = PlanRequest::new(&world, Pose2::new(1.0, 2.0, 0.0), Pose2::new(10.0, 9.0, 0.0)).with_goal_tolerance(0.1);
    for seed in 0..3 {
        let plan = star(seed, 4000).plan(&req).unwrap();
        let end = plan.path.poses().last().unwrap();
        let straight = req.start.distance(end);
        let ratio = plan.raw_length / straight;
        assert!(
            ratio <= 1.02,
            "seed {seed}: {} m against a straight {straight} m",
            plan.raw_length
        );
        // RRT on the same seed is markedly worse: the comparison is not vacuous.
        let r = rrt(seed, 4000).plan(&req).unwrap();
        assert!(r.raw_length > plan.raw_length);
    }
}

#[test]
fn informed_sampling_shortens_paths_for_the_same_budget() {
    // A box between start and goal on an otherwise open map: once both
    // have a solution, Informed RRT* samples only where a shorter path can
    // run. Over eight seeds at 3 m connection and 2000 iterations its
    // paths are shorter on average, and all within 2 % of the shortest
    // possible length round the box's corner.
    let world = world_with(&[StaticObstacle::Box(5.0, 3.0, 2.0, 6.0)], &[], 0.15);
    let req = PlanRequest::new(&world, Pose2::new(1.0, 6.0, 0.0), Pose2::new(11.0, 6.0, 0.0))
        .with_goal_tolerance(0.05)
        .with_max_iterations(2000);
    let config = RrtStarConfig::default()
        .with_validation_distance(VD)
        .unwrap()
        .with_max_connection_distance(3.0)
        .unwrap();
    // Round the top (or bottom) corners of the box grown by the radius: a
    // lower bound (the cells inflate it a little more).
    let shortest = 2.0 * libm::hypot(3.85f64, 3.15) + 2.3;
    let (mut informed_sum, mut plain_sum) = (0.0, 0.0);
    for seed in 0..8 {
        let a = InformedRrtStar::with_seed(config, seed).plan(&req).unwrap();
        let b = RrtStar::with_seed(config, seed).plan(&req).unwrap();
        assert!(strategies::dense_free(&world, &a.path, VD));
        assert!(
            a.raw_length < 1.02 * shortest,
            "seed {seed}: {} vs {shortest}",
            a.raw_length
        );
        informed_sum += a.raw_length;
        plain_sum += b.raw_length;
    }
    assert!(informed_sum < plain_sum, "{informed_sum} vs {plain_sum}");
}

#[test]
fn rrt_star_stops_at_the_first_solution_when_asked() {
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    let req = req.with_max_iterations(3000);
    let config = RrtStarConfig::default().with_validation_distance(VD).unwrap();
    let first = RrtStar::with_seed(config.with_stop_at_first_solution(true), 5)
        .plan(&req)
        .unwrap();
    let full = RrtStar::with_seed(config, 5).plan(&req).unwrap();
    assert!(first.stats.iterations < full.stats.iterations);
    assert_eq!(full.stats.iterations, 3000);
    assert!(full.raw_length <= first.raw_length);
}

fn same_plan(a: &Plan, b: &Plan) -> bool {
    a.path == b.path
        && a.raw_length.to_bits() == b.raw_length.to_bits()
        && a.stats.iterations == b.stats.iterations
        && a.stats.nodes == b.stats.nodes
        && a.stats.nodes_goal_tree == b.stats.nodes_goal_tree
        && a.stats.tree_edges == b.stats.tree_edges
}

#[test]
fn same_seed_same_plan_different_seed_different_plan() {
    let world = world_with(
        &[StaticObstacle::Disc(6.0, 6.0, 1.5)],
        &[strategies::CROSSING_SQUARE],
        0.15,
    );
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    for (make, name) in [
        (
            Box::new(|s| Box::new(rrt(s, 5000)) as Box<dyn Planner>) as Box<dyn Fn(u64) -> Box<dyn Planner>>,
            "RRT",
        ),
        (Box::new(|s| Box::new(birrt(s, 5000)) as Box<dyn Planner>), "BiRRT"),
        (Box::new(|s| Box::new(star(s, 600)) as Box<dyn Planner>), "RRT*"),
        (
            Box::new(|s| Box::new(star_k(s, 600)) as Box<dyn Planner>),
            "RRT* (k-nearest)",
        ),
        (
            Box::new(|s| Box::new(informed(s, 1500)) as Box<dyn Planner>),
            "Informed RRT*",
        ),
    ] {
        let a = make(42).plan(&req).unwrap();
        let b = make(42).plan(&req).unwrap();
        assert!(same_plan(&a, &b), "{name}: same seed, different plans");
        let c = make(43).plan(&req).unwrap();
        assert!(!same_plan(&a, &c), "{name}: different seeds, same plan");
        assert_ne!(a.path.poses(), c.path.poses(), "{name}");
        // A planner's generator advances: planning twice gives a new plan.
        let mut p = make(42);
        let first = p.plan(&req).unwrap();
        let second = p.plan(&req).unwrap();
        assert!(same_plan(&first, &a));
        assert!(!same_plan(&first, &second), "{name}");
    }
}

#[test]
fn rng_constructor_and_seed_constructor_agree() {
    use rand::SeedableRng;
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    let config = RrtConfig::default().with_validation_distance(VD).unwrap();
    let a = Rrt::new(config, rand_chacha::ChaCha8Rng::seed_from_u64(9))
        .plan(&req)
        .unwrap();
    let b = Rrt::with_seed(config, 9).plan(&req).unwrap();
    assert!(same_plan(&a, &b));
}

#[test]
fn bad_requests_give_the_matching_error() {
    let movers = [Mover {
        size: 1.0,
        square: false,
        from: (9.0, 2.0),
        to: (9.0, 10.0),
        speed: 1.0,
        policy: MotionPolicy::StopAtTarget,
    }];
    let world = world_with(&[StaticObstacle::Box(4.0, 4.0, 2.0, 2.0)], &movers, 0.2);
    let ok = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    type Expect = fn(&PlanError) -> bool;
    let cases: Vec<(PlanRequest<'_>, Expect)> = vec![
        (PlanRequest::new(&world, Pose2::new(5.0, 5.0, 0.0), ok.goal), |e| {
            matches!(e, PlanError::StartInCollision { .. })
        }),
        // In the moving disc at t = 0, free later.
        (PlanRequest::new(&world, Pose2::new(9.0, 2.5, 0.0), ok.goal), |e| {
            matches!(e, PlanError::StartInCollision { .. })
        }),
        (PlanRequest::new(&world, ok.start, Pose2::new(5.0, 5.0, 0.0)), |e| {
            matches!(e, PlanError::GoalInCollision { .. })
        }),
        (PlanRequest::new(&world, Pose2::new(-1.0, 1.0, 0.0), ok.goal), |e| {
            matches!(e, PlanError::StartOutsideMap { .. })
        }),
        (PlanRequest::new(&world, ok.start, Pose2::new(1.0, 12.5, 0.0)), |e| {
            matches!(e, PlanError::GoalOutsideMap { .. })
        }),
        (PlanRequest::new(&world, Pose2::new(f64::NAN, 1.0, 0.0), ok.goal), |e| {
            matches!(
                e,
                PlanError::Param(ParamError {
                    name: "start.x",
                    expected: Expected::Finite,
                    ..
                })
            )
        }),
        (
            PlanRequest::new(&world, ok.start, Pose2::new(1.0, f64::INFINITY, 0.0)),
            |e| {
                matches!(
                    e,
                    PlanError::Param(ParamError {
                        name: "goal.y",
                        expected: Expected::Finite,
                        ..
                    })
                )
            },
        ),
        (ok.clone().with_goal_tolerance(f64::NAN), |e| {
            matches!(
                e,
                PlanError::Param(ParamError {
                    name: "goal_tolerance",
                    expected: Expected::Finite,
                    ..
                })
            )
        }),
        (ok.clone().with_goal_tolerance(-0.1), |e| {
            matches!(
                e,
                PlanError::Param(ParamError {
                    name: "goal_tolerance",
                    ..
                })
            )
        }),
        (ok.clone().with_nominal_speed(0.0), |e| {
            matches!(
                e,
                PlanError::Param(ParamError {
                    name: "nominal_speed",
                    ..
                })
            )
        }),
        (ok.clone().with_start_time(f64::NEG_INFINITY), |e| {
            matches!(
                e,
                PlanError::Param(ParamError {
                    name: "start_time",
                    expected: Expected::Finite,
                    ..
                })
            )
        }),
    ];
    for (req, is_expected) in &cases {
        for mut p in all(1, 1000) {
            let e = p.plan(req).map(|_| ()).unwrap_err();
            assert!(is_expected(&e), "{}: unexpected {e}", p.name());
        }
    }
    // The same start is fine once the disc has moved on.
    let later = PlanRequest::new(&world, Pose2::new(9.0, 2.5, 0.0), ok.goal).with_start_time(6.0);
    for mut p in all(1, 5000) {
        assert!(p.plan(&later).is_ok(), "{}", p.name());
    }
}

#[test]
fn start_within_tolerance_is_a_one_pose_path() {
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.3), Pose2::new(1.2, 1.1, 0.0)).with_start_time(2.0);
    for mut p in all(1, 100) {
        let plan = p.plan(&req).unwrap();
        assert_eq!(plan.path.len(), 1);
        assert_eq!(plan.path.times(), vec![2.0]);
        assert_eq!(plan.raw_length, 0.0);
        assert_eq!(plan.stats.iterations, 0);
    }
}

#[test]
fn limits_stop_the_search() {
    let world = world_with(&ring(8.0, 8.0, 1.0, 0.3), &[], 0.1);
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(8.0, 8.0, 0.0));
    // The request's iteration limit wins when it is the smaller.
    for mut p in all(3, 10_000) {
        match p.plan(&req.clone().with_max_iterations(50)) {
            Err(PlanError::NoPathFound { stats, reason }) => {
                assert_eq!(stats.iterations, 50, "{}", p.name());
                assert_eq!(reason, StopReason::IterationLimit { limit: 50 });
            }
            other => panic!("{other:?}"),
        }
    }
    // The node limit.
    let c = RrtConfig::default()
        .with_validation_distance(VD)
        .and_then(|c| c.with_max_nodes(40))
        .unwrap();
    match Rrt::with_seed(c, 3).plan(&req) {
        Err(PlanError::NoPathFound { stats, reason }) => {
            assert_eq!(stats.nodes, 40);
            assert_eq!(reason, StopReason::NodeLimit { limit: 40 });
        }
        other => panic!("{other:?}"),
    }
    let c = BiRrtConfig::default()
        .with_validation_distance(VD)
        .and_then(|c| c.with_max_nodes(40))
        .unwrap();
    assert!(matches!(
        BiRrt::with_seed(c, 3).plan(&req),
        Err(PlanError::NoPathFound { .. })
    ));
    // The wall-time limit.
    let big = RrtConfig::default()
        .with_validation_distance(VD)
        .unwrap()
        .with_max_nodes(usize::MAX)
        .unwrap();
    let timed = req
        .clone()
        .with_max_iterations(usize::MAX)
        .with_max_wall_time(Duration::from_millis(30));
    match Rrt::with_seed(big, 3).plan(&timed) {
        Err(PlanError::NoPathFound { reason, stats }) => {
            assert_eq!(reason, StopReason::TimeLimit);
            assert!(stats.wall_time >= Duration::from_millis(30));
        }
        other => panic!("{other:?}"),
    }
    let big_star = RrtStarConfig::default()
        .with_validation_distance(VD)
        .unwrap()
        .with_max_nodes(usize::MAX)
        .unwrap();
    assert!(matches!(
        RrtStar::with_seed(big_star, 3).plan(&timed),
        Err(PlanError::NoPathFound { .. })
    ));
}

#[test]
fn stats_describe_the_trees() {
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    let plan = birrt(2, 5000).plan(&req).unwrap();
    let s = &plan.stats;
    assert!(s.nodes > 1 && s.nodes_goal_tree > 1);
    assert_eq!(s.tree_edges.len(), s.nodes + s.nodes_goal_tree - 2);
    assert!(s.wall_time > Duration::ZERO);
    // Every edge is at most one connection distance long, inside the map.
    for (a, b) in &s.tree_edges {
        assert!((b - a).norm() <= 1.0 + 1e-12);
        assert!(world.contains(*a) && world.contains(*b));
    }
    // Each path point is a tree node.
    for p in plan.path.poses() {
        let q = Point::new(p.x, p.y);
        assert!(s.tree_edges.iter().any(|(a, b)| *a == q || *b == q));
    }
    let plan = rrt(2, 5000).plan(&req).unwrap();
    assert_eq!(plan.stats.nodes_goal_tree, 0);
    assert_eq!(plan.stats.tree_edges.len(), plan.stats.nodes - 1);
    assert!(plan.stats.iterations >= plan.stats.nodes - 1);
}

#[test]
fn shortcutting_shortens_and_reports_the_raw_length() {
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    for seed in 0..5 {
        let raw = rrt(seed, 5000).plan(&req).unwrap();
        let c = RrtConfig::default()
            .with_validation_distance(VD)
            .map(|c| c.with_shortcut(true))
            .unwrap();
        let short = Rrt::with_seed(c, seed).plan(&req).unwrap();
        // Same search, so the same raw path; then a shorter one.
        assert_eq!(short.raw_length.to_bits(), raw.raw_length.to_bits());
        assert_eq!(raw.path.length(), raw.raw_length);
        assert!(
            short.path.length() < 0.95 * short.raw_length,
            "{} vs {}",
            short.path.length(),
            short.raw_length
        );
        // The same end points (headings follow the new segments).
        let ends = |p: &Plan| {
            let (a, b) = (p.path.poses()[0], p.path.poses()[p.path.len() - 1]);
            (a.x, a.y, b.x, b.y)
        };
        assert_eq!(ends(&short), ends(&raw));
        assert!(strategies::dense_free(&world, &short.path, VD));
        for w in short.path.poses().windows(2) {
            assert!(w[0].distance(&w[1]) <= 1.0 + 1e-12);
        }
    }
}

#[test]
fn planner_names() {
    let names: Vec<String> = all(0, 1).iter().map(|p| p.name().to_owned()).collect();
    assert_eq!(names, ["RRT", "BiRRT", "RRT*", "RRT* (k-nearest)", "Informed RRT*"]);
    let config = RrtStarConfig::default().with_k_nearest(true);
    assert_eq!(
        InformedRrtStar::with_seed(config, 0).name(),
        "Informed RRT* (k-nearest)"
    );
}

#[test]
fn planners_can_run_on_other_threads() {
    fn send_sync<T: Send + Sync + Clone>() {}
    send_sync::<Rrt>();
    send_sync::<BiRrt>();
    send_sync::<RrtStar>();
    send_sync::<InformedRrtStar>();
    send_sync::<ddmr_sampling_planners::SegmentValidator<'static>>();
    // Plans made on several threads equal the plans made here.
    let world = cluttered();
    let req = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0));
    let here: Vec<Plan> = (0..3).map(|s| birrt(s, 5000).plan(&req).unwrap()).collect();
    let there: Vec<Plan> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..3)
            .map(|s| {
                let req = &req;
                scope.spawn(move || birrt(s, 5000).plan(req).unwrap())
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (a, b) in here.iter().zip(&there) {
        assert!(same_plan(a, b));
    }
}
