//! The closed loop of `ddmr-navigation` on the paper's world 1 (performance
//! target: a full Hybrid A* run in under 1 s): start (20, 10), goal (95, 90), the three obstacles
//! moving, the default navigator (1 m/s, 0.01 s steps, replanning every
//! 10 s and on predicted collisions, 0.3 m safety margin, the paper's PID
//! tracker), the paper's robot with wheels limited to 40 rad/s.
//!
//! - `hybrid_astar`: a full run with the default Hybrid A* (target < 1 s);
//! - `rrt`, `birrt`: the same with the paper's 1 m connection distance and
//!   0.01 m validation distance, seeds 0..10 in turn;
//! - `simulation_only`: the Hybrid A* run's first plan replayed with
//!   replanning off, for the cost of stepping, checking and recording alone.
//!
//! Before criterion runs, one run per planner prints its outcome and
//! figures to stderr.

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig};
use ddmr::kinematics::DiffDrive;
use ddmr::navigation::{NavConfig, NavigationRecord, Navigator};
use ddmr::occupancy_grid::{
    Goal, PaperScenario, PaperWorldConfig, Plan, PlanError, PlanRequest, Planner, Pose2, paper_world_1,
};
use ddmr::sampling_planners::{BiRrt, BiRrtConfig, Rrt, RrtConfig};

const SEEDS: u64 = 10;

fn scenario() -> (PaperScenario, Goal, Pose2) {
    let s = paper_world_1(&PaperWorldConfig::default()).expect("the paper's world builds");
    let goal = s.goals[0].clone();
    let g = goal.position_at(0.0);
    assert_eq!((g.x, g.y), (95.0, 90.0));
    let start = Pose2::new(s.start.x, s.start.y, libm::atan2(g.y - s.start.y, g.x - s.start.x));
    (s, goal, start)
}

fn robot() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(40.0).expect("valid limit")
}

fn navigator<P: Planner>(s: &PaperScenario, planner: P) -> Navigator<P> {
    Navigator::new(s.world.clone(), robot(), planner)
        .expect("valid navigator")
        .with_config(NavConfig::default())
        .expect("valid config")
}

fn rrt(seed: u64) -> Rrt {
    Rrt::with_seed(
        RrtConfig::default().with_validation_distance(0.01).expect("valid"),
        seed,
    )
}

fn birrt(seed: u64) -> BiRrt {
    BiRrt::with_seed(
        BiRrtConfig::default().with_validation_distance(0.01).expect("valid"),
        seed,
    )
}

/// Returns one stored plan, whatever the request.
struct Replay(Plan);

impl Planner for Replay {
    fn plan(&mut self, _request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        Ok(self.0.clone())
    }

    fn name(&self) -> &str {
        "replay"
    }
}

fn describe(name: &str, r: &NavigationRecord) {
    eprintln!(
        "| {name} | {} at {:.2} s | {:.1} m | {:.1} m | {} | {} calls, total {:.1?}, mean {:.2?}, max {:.2?} | {:.2} m | {} |",
        r.outcome.name(),
        r.outcome.time(),
        r.traveled_length,
        r.final_planned_length(),
        r.replans(),
        r.planning_time.calls,
        r.planning_time.total,
        r.planning_time.mean(),
        r.planning_time.max,
        r.min_gap(),
        r.trajectory.len(),
    );
}

/// Prints one run per planner; returns the Hybrid A* run's first plan.
fn summary(s: &PaperScenario, goal: &Goal, start: Pose2) -> Plan {
    eprintln!("| planner | outcome | traveled | final plan | replans | planning wall time | min gap | samples |");
    eprintln!("|---|---|---|---|---|---|---|---|");
    let r = navigator(s, HybridAStar::new(HybridAStarConfig::new()))
        .run(start, goal)
        .expect("valid run");
    describe("Hybrid A*", &r);
    let first = r.plans[0].plan.clone();
    let r = navigator(s, rrt(0)).run(start, goal).expect("valid run");
    describe("RRT (seed 0)", &r);
    let r = navigator(s, birrt(0)).run(start, goal).expect("valid run");
    describe("BiRRT (seed 0)", &r);
    let r = replay(s, &first).run(start, goal).expect("valid run");
    describe("Hybrid A*'s first plan, no replanning", &r);
    first
}

fn replay(s: &PaperScenario, plan: &Plan) -> Navigator<Replay> {
    navigator(s, Replay(plan.clone()))
        .with_config(NavConfig::default().with_replanning(false))
        .expect("valid config")
}

fn bench(c: &mut Criterion) {
    let (s, goal, start) = scenario();
    let first = summary(&s, &goal, start);
    let mut group = c.benchmark_group("navigation_world1_95_90");
    group.sample_size(10);
    let mut nav = navigator(&s, HybridAStar::new(HybridAStarConfig::new()));
    group.bench_function("hybrid_astar", |b| {
        b.iter(|| black_box(nav.run(black_box(start), &goal).expect("valid run").outcome.time()));
    });
    let mut nav = navigator(&s, rrt(0));
    let mut seed = 0;
    group.bench_function("rrt/seeds 0..10", |b| {
        b.iter(|| {
            seed = (seed + 1) % SEEDS;
            *nav.planner_mut() = rrt(seed);
            black_box(nav.run(black_box(start), &goal).expect("valid run").outcome.time())
        });
    });
    let mut nav = navigator(&s, birrt(0));
    group.bench_function("birrt/seeds 0..10", |b| {
        b.iter(|| {
            seed = (seed + 1) % SEEDS;
            *nav.planner_mut() = birrt(seed);
            black_box(nav.run(black_box(start), &goal).expect("valid run").outcome.time())
        });
    });
    let mut nav = replay(&s, &first);
    group.bench_function("simulation_only", |b| {
        b.iter(|| black_box(nav.run(black_box(start), &goal).expect("valid run").outcome.time()));
    });
    group.finish();
}

criterion_group!(benches, bench);

fn main() {
    benches();
    criterion::Criterion::default().configure_from_args().final_summary();
}
