//! Sampling planners on the paper's world 1. Performance targets: RRT under
//! 2 ms and BiRRT under 0.3 ms with the obstacles frozen, twice that with
//! them moving.
//!
//! Start (20, 10), goal (95, 90), 1 m connection distance, 0.01 m validation
//! distance, 0.1 m cells, goal tolerance 0.5 m, seeds 0..20:
//! - "frozen": the three obstacles rasterised at t = 0 into a static map;
//! - "moving": the obstacles moving, edges validated in space-time.
//!
//! Before criterion runs, a summary prints for each planner the median over
//! the 20 seeds of the per-seed median planning time (11 runs each) and the
//! median raw path length, which is what docs/benchmarks.md quotes.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use ddmr::occupancy_grid::{PaperWorldConfig, PlanRequest, Planner, Pose2, World, paper_world_1};
use ddmr::sampling_planners::{BiRrt, BiRrtConfig, Rrt, RrtConfig, RrtStar, RrtStarConfig};

const SEEDS: u64 = 20;

fn worlds() -> (World, World) {
    let config = PaperWorldConfig::default();
    let scenario = paper_world_1(&config).expect("the paper's world builds");
    let frozen = World::new(scenario.world.snapshot(0.0), config.robot_radius).expect("valid radius");
    (frozen, scenario.world)
}

fn request(world: &World) -> PlanRequest<'_> {
    PlanRequest::new(world, Pose2::new(20.0, 10.0, 0.0), Pose2::new(95.0, 90.0, 0.0))
}

fn rrt_config() -> RrtConfig {
    RrtConfig::default().with_validation_distance(0.01).expect("valid")
}

fn birrt_config() -> BiRrtConfig {
    BiRrtConfig::default().with_validation_distance(0.01).expect("valid")
}

fn star_config(max_connection_distance: f64) -> RrtStarConfig {
    RrtStarConfig::default()
        .with_max_connection_distance(max_connection_distance)
        .and_then(|c| c.with_validation_distance(0.01))
        .expect("valid")
}

type MakePlanner = fn(u64) -> Box<dyn Planner>;

/// (name, constructor, iteration limit per plan; `None` = the planner's default).
fn planners() -> Vec<(&'static str, MakePlanner, Option<usize>)> {
    vec![
        ("RRT", |seed| Box::new(Rrt::with_seed(rrt_config(), seed)), None),
        ("BiRRT", |seed| Box::new(BiRrt::with_seed(birrt_config(), seed)), None),
        (
            "RRT (shortcut)",
            |seed| Box::new(Rrt::with_seed(rrt_config().with_shortcut(true), seed)),
            None,
        ),
        (
            "BiRRT (shortcut)",
            |seed| Box::new(BiRrt::with_seed(birrt_config().with_shortcut(true), seed)),
            None,
        ),
        (
            "RRT* (1 m, 5000 it.)",
            |seed| Box::new(RrtStar::with_seed(star_config(1.0), seed)),
            Some(5000),
        ),
        (
            "RRT* (5 m, 5000 it.)",
            |seed| Box::new(RrtStar::with_seed(star_config(5.0), seed)),
            Some(5000),
        ),
    ]
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median-of-seeds summary, printed to stderr.
fn summary() {
    let (frozen, moving) = worlds();
    eprintln!(
        "| planner | world 1 | median time | mean time | slowest seed | median raw length | median final length | failures |"
    );
    eprintln!("|---|---|---|---|---|---|---|---|");
    for (name, make, iterations) in planners() {
        let reps = if name.starts_with("RRT*") { 3 } else { 11 };
        for (label, world) in [("frozen", &frozen), ("moving", &moving)] {
            let mut req = request(world);
            req.limits.max_iterations = iterations;
            let (mut times, mut raw, mut fin) = (Vec::new(), Vec::new(), Vec::new());
            let mut failures = 0;
            for seed in 0..SEEDS {
                let mut per_seed = Vec::new();
                for _ in 0..reps {
                    let mut p = make(seed);
                    let t0 = Instant::now();
                    let plan = p.plan(&req);
                    per_seed.push(t0.elapsed().as_secs_f64());
                    match plan {
                        Ok(plan) if per_seed.len() == 1 => {
                            raw.push(plan.raw_length);
                            fin.push(plan.path.length());
                        }
                        Ok(_) => {}
                        Err(_) => failures += 1,
                    }
                }
                times.push(median(&mut per_seed));
            }
            let mean = Duration::from_secs_f64(times.iter().sum::<f64>() / times.len() as f64);
            let t = Duration::from_secs_f64(median(&mut times));
            let max = Duration::from_secs_f64(times[times.len() - 1]);
            eprintln!(
                "| {name} | {label} | {t:.2?} | {mean:.2?} | {max:.2?} | {:.1} m | {:.1} m | {} |",
                median(&mut raw),
                median(&mut fin),
                failures / reps
            );
        }
    }
}

fn bench(c: &mut Criterion) {
    let (frozen, moving) = worlds();
    let mut group = c.benchmark_group("planners_world1");
    for (name, make, _) in planners().into_iter().take(2) {
        for (label, world) in [("frozen", &frozen), ("moving", &moving)] {
            let req = request(world);
            let mut seed = 0;
            group.bench_function(format!("{name}/{label}/seeds 0..20"), |b| {
                b.iter(|| {
                    seed = (seed + 1) % SEEDS;
                    let mut p = make(seed);
                    black_box(p.plan(black_box(&req)).map(|plan| plan.raw_length))
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);

fn main() {
    summary();
    benches();
    criterion::Criterion::default().configure_from_args().final_summary();
}
