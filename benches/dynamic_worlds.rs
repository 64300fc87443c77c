//! The whole navigation loop (sense, predict, replan when needed, follow,
//! safety layer) on a generated DynaBARN-style hard world (seed as the
//! dynamic-worlds example's `hard-00`), the paper's robot with wheels
//! limited to 60 rad/s and Nav2's DWB acceleration limits, observed
//! prediction without noise, nominal speed 1.5 m/s, Hybrid A* behind the
//! paper's PID tracker:
//!
//! - `replan_1hz`: replanning every 1 s and on a predicted collision (the
//!   example's set-up);
//! - `replan_10hz`: replanning every 0.1 s.
//!
//! Each iteration is one run of up to the scenario's 100 s; the target is a
//! run at least ten times faster than real time. Before criterion runs, one
//! run per set-up prints its outcome, simulated time and wall time.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group};
use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig};
use ddmr::kinematics::DiffDrive;
use ddmr::navigation::{NavConfig, Navigator, Prediction};
use ddmr::rng::{ChaCha8Rng, SeedableRng};
use ddmr::scenarios::{Difficulty, DynaBarn, Scenario};
use ddmr_experiments::dynamic::world_seed;

fn scenario() -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(world_seed(1, Difficulty::Hard, 0));
    DynaBarn::new()
        .generate(Difficulty::Hard, &mut rng)
        .and_then(|f| f.build(None))
        .expect("the generated world builds")
}

fn navigator(s: &Scenario, replan_period: f64) -> Navigator<HybridAStar> {
    let robot = DiffDrive::default().with_max_wheel_speed(60.0).expect("valid limit");
    let config = NavConfig::default()
        .with_time_limit(s.time_limit())
        .and_then(|c| c.with_nominal_speed(1.5))
        .and_then(|c| c.with_replan_period(Some(replan_period)))
        .and_then(|c| c.with_min_replan_interval(replan_period.min(0.2)))
        .and_then(|c| c.with_max_linear_accel(Some(2.5)))
        .and_then(|c| c.with_max_angular_accel(Some(3.2)))
        .expect("valid config")
        .with_prediction(Prediction::Observed);
    Navigator::new(s.world().clone(), robot, HybridAStar::new(HybridAStarConfig::new()))
        .and_then(|n| n.with_config(config))
        .expect("valid navigator")
}

fn bench(c: &mut Criterion) {
    let s = scenario();
    let mut group = c.benchmark_group("dynamic_worlds_hard_00");
    group.sample_size(10);
    for (name, period) in [("replan_1hz", 1.0), ("replan_10hz", 0.1)] {
        let mut nav = navigator(&s, period);
        let clock = Instant::now();
        let r = nav.run(s.start(), s.goal()).expect("valid run");
        let wall = clock.elapsed().as_secs_f64();
        eprintln!(
            "{name}: {} at {:.2} s simulated in {:.3} s wall ({:.0}x real time), {} plans, {} safety events",
            r.outcome.name(),
            r.outcome.time(),
            wall,
            r.outcome.time() / wall,
            r.plans.len(),
            r.safety_events.len()
        );
        group.bench_function(name, |b| {
            b.iter(|| black_box(nav.run(s.start(), s.goal()).expect("valid run").outcome.time()));
        });
    }
    group.finish();
}

criterion_group!(benches, bench);

fn main() {
    benches();
    criterion::Criterion::default().configure_from_args().final_summary();
}
