//! The Rust side of "the same seed gives the same result from Python".
//!
//! Computes, with the Rust crates directly (not through the bindings),
//! the plans, curves, optimizer runs, costs and a simulation that
//! `tests/test_reproducibility.py` repeats through the Python package, and
//! checks them against `tests/data/golden.json`, which the Python test
//! reads. A change in any Rust result fails here first; after an intended
//! change, rewrite the file with `DDMR_BLESS=1 cargo test -p ddmr-python`.

use std::path::PathBuf;

use ddmr_hybrid_astar::{HybridAStar, HybridAStarConfig, dubins, reeds_shepp};
use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_metaheuristics::{Bounds, Budget, Optimizer, TestFunction, WithDim, by_name, registry};
use ddmr_occupancy_grid::{
    MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, Plan, PlanRequest, Planner, PlannerSettings, Point,
    World, find_planner,
};
use ddmr_pid_control::{Circle, KanayamaCost, SimConfig, TrackingController, TrackingCost, TrackingGains, simulate};
use ddmr_sampling_planners::{BiRrt, BiRrtConfig, Rrt, RrtConfig, RrtStar, RrtStarConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// The world of every planning case (built the same way in the Python test).
fn world() -> World {
    let mut grid = OccupancyGrid::new(200, 200, 0.1, Point::origin()).expect("grid");
    grid.fill_rect(Point::new(9.5, 0.0), Point::new(10.5, 14.0), true)
        .expect("wall");
    let disc = MovingObstacle::new(
        ObstacleShape::disc(0.8).expect("disc"),
        Point::new(15.0, 2.0),
        Point::new(15.0, 18.0),
        0.5,
    )
    .expect("obstacle")
    .with_policy(MotionPolicy::PingPong);
    World::new(grid, 0.3).expect("world").with_obstacle(disc)
}

fn plan_json(plan: &Plan) -> Value {
    let poses: Vec<[f64; 3]> = plan.path.poses().iter().map(|p| [p.x, p.y, p.theta]).collect();
    json!({
        "length": plan.path.length(),
        "raw_length": plan.raw_length,
        "iterations": plan.stats.iterations,
        "nodes": plan.stats.nodes,
        "nodes_goal_tree": plan.stats.nodes_goal_tree,
        "poses": poses,
        "times": plan.path.times(),
    })
}

fn plans() -> Value {
    let world = world();
    let request = PlanRequest::new(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(18.0, 18.0, 0.0));
    let run = |planner: &mut dyn Planner, max_iterations: Option<usize>| {
        let request = match max_iterations {
            Some(n) => request.clone().with_max_iterations(n),
            None => request.clone(),
        };
        plan_json(&planner.plan(&request).expect("plan"))
    };
    let rrt = run(&mut Rrt::with_seed(RrtConfig::default(), 7), Some(20_000));
    let birrt = run(
        &mut BiRrt::with_seed(BiRrtConfig::default().with_shortcut(true), 42),
        None,
    );
    let rrt_star = run(&mut RrtStar::with_seed(RrtStarConfig::default(), 3), Some(1500));
    let hybrid = run(
        &mut HybridAStar::new(HybridAStarConfig::default().with_turning_radius(1.0).expect("radius")),
        None,
    );
    let settings = PlannerSettings::default()
        .with_validation_distance(0.05)
        .expect("distance");
    let registries = [ddmr_sampling_planners::PLANNERS, ddmr_hybrid_astar::PLANNERS];
    let entry = find_planner(&registries, "BiRrt").expect("registered");
    let mut registered = (entry.build)(&settings, 5).expect("build");
    let registry_birrt = run(&mut registered, None);
    json!({
        "rrt": rrt,
        "birrt": birrt,
        "rrt_star": rrt_star,
        "hybrid_astar": hybrid,
        "registry_birrt": registry_birrt,
    })
}

/// The curve cases: `(start, goal, radius)`.
const CURVES: [([f64; 3], [f64; 3], f64); 4] = [
    ([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], 1.0),
    ([1.0, 2.0, 0.5], [-3.0, 4.0, -2.0], 1.5),
    ([0.0, 0.0, 0.0], [4.0, 0.0, 3.0], 0.7),
    ([-2.0, 1.0, 2.0], [5.0, -6.0, 0.1], 2.0),
];

fn curves() -> Value {
    let cases: Vec<Value> = CURVES
        .iter()
        .map(|&(s, g, r)| {
            let (s, g) = (Pose2::new(s[0], s[1], s[2]), Pose2::new(g[0], g[1], g[2]));
            let rs = reeds_shepp::shortest_path(s, g, r).expect("valid");
            let db = dubins::shortest_path(s, g, r).expect("valid");
            json!({
                "reeds_shepp_length": rs.length(),
                "reeds_shepp_word": rs.word().name(),
                "dubins_length": db.length(),
                "dubins_word": db.word().name(),
            })
        })
        .collect();
    Value::Array(cases)
}

/// A weighted, shifted sphere, evaluated in this order in the Python test.
fn shifted(x: &[f64]) -> f64 {
    let mut s = 0.0;
    for (i, &v) in x.iter().enumerate() {
        let w = i as f64 + 1.0;
        let d = v - w * 0.25;
        s += d * d * w;
    }
    s
}

fn optimizers() -> Value {
    let bounds = Bounds::uniform(4, -5.0, 5.0).expect("bounds");
    let budget = Budget::new(15, 30).expect("budget");
    let objective = WithDim::new(4, shifted);
    let mut out = serde_json::Map::new();
    for entry in registry() {
        let result = entry
            .optimizer()
            .minimize(&objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(11))
            .expect("run");
        out.insert(
            entry.name.to_owned(),
            json!({
                "best_value": result.best_value,
                "best_position": result.best_position,
                "evaluations": result.evaluations,
                "convergence": result.convergence(),
            }),
        );
    }
    let f = TestFunction::Rastrigin;
    let rastrigin = by_name("PSO")
        .expect("PSO")
        .optimizer()
        .minimize(
            &WithDim::new(3, |x: &[f64]| f.evaluate(x)),
            &f.bounds(3).expect("bounds"),
            &Budget::new(20, 40).expect("budget"),
            &mut ChaCha8Rng::seed_from_u64(5),
        )
        .expect("run");
    json!({
        "shifted_sphere": out,
        "rastrigin_pso": {"best_value": rastrigin.best_value, "best_position": rastrigin.best_position},
    })
}

fn tracking() -> Value {
    let robot = DiffDrive::default().with_max_wheel_speed(40.0).expect("robot");
    let config = SimConfig::default().with_duration(10.0).expect("config");
    let cost = TrackingCost::new(robot, &Circle::paper(), &config).expect("cost");
    let gains = [
        [5.0, 0.0, 0.0, 10.0, 0.0, 0.0],
        [2.0, 0.5, 0.0, 6.0, 0.0, 0.1],
        [17.1237, 58.1017, 71.6045, 28.426, 0.0, 82.329],
    ];
    let costs: Vec<f64> = gains.iter().map(|g| cost.evaluate(g)).collect();
    let bounds = Bounds::uniform(6, 0.0, 20.0).expect("bounds");
    let budget = Budget::new(10, 5).expect("budget");
    let hbpo = ddmr_metaheuristics::Hbpo::default()
        .minimize(&cost, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))
        .expect("run");
    let kanayama = KanayamaCost::new(robot, &Circle::paper(), &config).expect("cost");

    let mut controller = TrackingController::new(TrackingGains::from([2.0, 0.5, 0.0, 6.0, 0.0, 0.1])).expect("ctrl");
    let sim = SimConfig::default()
        .with_initial_pose(Pose2::new(1.8, 0.0, 1.5))
        .expect("config")
        .with_wheel_model(robot);
    let trace = simulate(&robot, &mut controller, &Circle::paper(), &sim).expect("simulate");
    let last = trace.last().expect("samples");
    json!({
        "gains": gains,
        "costs": costs,
        "hbpo": {"best_value": hbpo.best_value, "best_position": hbpo.best_position, "evaluations": hbpo.evaluations},
        "kanayama_default": kanayama.evaluate(&[2.0, 25.0, 10.0]),
        "simulate": {
            "samples": trace.samples().len(),
            "ise": trace.metrics().ise,
            "last_pose": [last.pose.x, last.pose.y, last.pose.theta],
        },
    })
}

fn golden() -> Value {
    json!({
        "plans": plans(),
        "curves": curves(),
        "optimizers": optimizers(),
        "tracking": tracking(),
    })
}

#[test]
fn python_reproduces_these_rust_results() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/golden.json");
    let value = golden();
    let text = serde_json::to_string_pretty(&value).expect("json") + "\n";
    if std::env::var_os("DDMR_BLESS").is_some() {
        std::fs::write(&path, &text).expect("write golden.json");
        return;
    }
    let stored = std::fs::read_to_string(&path).expect("tests/data/golden.json exists (DDMR_BLESS=1 writes it)");
    let stored: Value = serde_json::from_str(&stored).expect("golden.json is JSON");
    assert!(
        stored == value,
        "the Rust results differ from tests/data/golden.json, which the Python tests compare against; \
         after an intended change run `DDMR_BLESS=1 cargo test -p ddmr-python` and commit the file"
    );
}
