//! The paper's two worlds (section IV.D): every planner reaches each of the
//! ten goals with no collision, for several seeds, within the time limit.
//!
//! CI runs these in debug mode, so the settings are lighter than the
//! paper's where that changes nothing the test checks: a 0.05 s simulation
//! step, and the paper's world-2 validation distance of 1 m for the RRTs in
//! both worlds (world 1's 0.01 m is what `benches/navigation.rs` uses).

use crate::strategies;

use ddmr_hybrid_astar::{HybridAStar, HybridAStarConfig};
use ddmr_kinematics::Pose2;
use ddmr_navigation::{NavConfig, NavigationRecord, Navigator, Outcome};
use ddmr_occupancy_grid::{Goal, PaperScenario, PaperWorldConfig, Planner, paper_world_1, paper_world_2};
use ddmr_sampling_planners::{BiRrt, BiRrtConfig, Rrt, RrtConfig};
use strategies::{heading, robot};

const SEEDS: u64 = 3;
/// Simulated seconds allowed per goal: the longest straight distance in
/// the two worlds is about 110 m, 110 s at the nominal 1 m/s.
const TIME_LIMIT: f64 = 300.0;
const VALIDATION_DISTANCE: f64 = 1.0;

fn config() -> NavConfig {
    NavConfig::default()
        .with_dt(0.05)
        .unwrap()
        .with_time_limit(TIME_LIMIT)
        .unwrap()
}

fn scenarios() -> [(&'static str, PaperScenario); 2] {
    let c = PaperWorldConfig::default();
    [
        ("world 1", paper_world_1(&c).unwrap()),
        ("world 2", paper_world_2(&c).unwrap()),
    ]
}

fn navigator<P: Planner>(scenario: &PaperScenario, planner: P) -> Navigator<P> {
    Navigator::new(scenario.world.clone(), robot(), planner)
        .unwrap()
        .with_config(config())
        .unwrap()
}

fn run<P: Planner>(nav: &mut Navigator<P>, scenario: &PaperScenario, goal: &Goal, planner: P) -> NavigationRecord {
    *nav.planner_mut() = planner;
    let start = Pose2::new(
        scenario.start.x,
        scenario.start.y,
        heading(scenario.start, goal.position_at(0.0)),
    );
    nav.run(start, goal).unwrap()
}

fn check(label: &str, record: &NavigationRecord) {
    assert!(
        matches!(record.outcome, Outcome::Reached { t } if t <= TIME_LIMIT),
        "{label}: {:?}",
        record.outcome
    );
    assert!(record.min_gap() > 0.0, "{label}: minimum gap {}", record.min_gap());
    assert!(!record.plans.is_empty());
}

#[test]
fn rrt_reaches_every_paper_goal() {
    let cfg = RrtConfig::default()
        .with_validation_distance(VALIDATION_DISTANCE)
        .unwrap();
    for (name, scenario) in scenarios() {
        let mut nav = navigator(&scenario, Rrt::with_seed(cfg, 0));
        for (i, goal) in scenario.goals.iter().enumerate() {
            for seed in 0..SEEDS {
                let record = run(&mut nav, &scenario, goal, Rrt::with_seed(cfg, seed));
                check(&format!("RRT, {name}, goal {}, seed {seed}", i + 1), &record);
            }
        }
    }
}

#[test]
fn birrt_reaches_every_paper_goal() {
    let cfg = BiRrtConfig::default()
        .with_validation_distance(VALIDATION_DISTANCE)
        .unwrap();
    for (name, scenario) in scenarios() {
        let mut nav = navigator(&scenario, BiRrt::with_seed(cfg, 0));
        for (i, goal) in scenario.goals.iter().enumerate() {
            for seed in 0..SEEDS {
                let record = run(&mut nav, &scenario, goal, BiRrt::with_seed(cfg, seed));
                check(&format!("BiRRT, {name}, goal {}, seed {seed}", i + 1), &record);
            }
        }
    }
}

/// Hybrid A* is deterministic: one run per goal.
#[test]
fn hybrid_astar_reaches_every_paper_goal() {
    for (name, scenario) in scenarios() {
        let mut nav = navigator(&scenario, HybridAStar::new(HybridAStarConfig::new()));
        for (i, goal) in scenario.goals.iter().enumerate() {
            let record = run(&mut nav, &scenario, goal, HybridAStar::new(HybridAStarConfig::new()));
            check(&format!("Hybrid A*, {name}, goal {}", i + 1), &record);
        }
    }
}

#[test]
fn same_seed_same_run() {
    let [(_, scenario), _] = scenarios();
    let cfg = RrtConfig::default()
        .with_validation_distance(VALIDATION_DISTANCE)
        .unwrap();
    let mut nav = navigator(&scenario, Rrt::with_seed(cfg, 0));
    let a = run(&mut nav, &scenario, &scenario.goals[0], Rrt::with_seed(cfg, 7));
    let b = run(&mut nav, &scenario, &scenario.goals[0], Rrt::with_seed(cfg, 7));
    assert_eq!(a.trajectory, b.trajectory);
    assert_eq!(a.plans.len(), b.plans.len());
    for (x, y) in a.plans.iter().zip(&b.plans) {
        assert_eq!(x.plan.path, y.plan.path);
    }
    let c = run(&mut nav, &scenario, &scenario.goals[0], Rrt::with_seed(cfg, 8));
    assert_ne!(
        a.plans[0].plan.path, c.plans[0].plan.path,
        "another seed should give another tree"
    );
}
