//! Informed RRT*, grid A*, Theta* and Hybrid A*, without and with a cost
//! penalty, on Nav2's planner-benchmark map `100by100_15` (targets, median
//! over the pairs: grid A* 20 ms, Theta* 30 ms within 1 % of the shortest
//! path, Informed RRT* within 2 % in 50 ms, Hybrid A* 5 ms, 15 ms with the
//! cost penalty): 2000 x 2000 cells at 0.05 m, about 15 % random rectangles,
//! robot radius 0.3 m. The cost-aware entries read the world's default cost
//! layer (`World::costmap`: Nav2's inflation defaults, inflation radius
//! 0.55 m, cost scaling factor 10, inscribed radius 0.3 m), computed once
//! before timing.
//!
//! `DDMR_NAV2_PLANNERS=Hybrid,Theta` keeps only the planners whose names
//! contain one of the comma-separated words.
//!
//! The map is read from `../shared/maps/nav2/100by100_15.yaml` beside the
//! workspace, or from the file `DDMR_NAV2_MAP` names; without it the bench
//! prints a notice and measures nothing.
//!
//! Ten start/goal pairs, drawn from a fixed seed among the free positions
//! at least 30 m apart. Each path's length is divided by the shortest
//! possible length ([`examples/support/shortest_path.rs`]: the exact shortest path
//! through the free cells, by A* on the visibility graph of the blocked
//! region's corners). Before criterion runs, a summary prints per planner
//! the median over the pairs of the per-pair median planning time and
//! length ratio (five runs per pair: five seeds for the sampling planners),
//! and the worst pair's, which is what docs/benchmarks.md quotes; also the
//! median over the pairs of each pair's fastest run, which for the
//! deterministic planners is the figure least inflated by a loaded machine.

#[path = "../examples/support/shortest_path.rs"]
mod shortest_path;

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use criterion::Criterion;
use ddmr::grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig};
use ddmr::metaheuristics::Summary;
use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, RosMapOptions, World};
use ddmr::rng::ChaCha8Rng;
use ddmr::sampling_planners::{InformedRrtStar, RrtStar, RrtStarConfig};
use rand::{RngExt, SeedableRng};
use shortest_path::Corners;

const PAIRS: usize = 10;
const RUNS: u64 = 5;
const ROBOT_RADIUS: f64 = 0.3;
const MIN_SEPARATION: f64 = 30.0;
const GOAL_TOLERANCE: f64 = 0.05;

fn map_path() -> PathBuf {
    std::env::var_os("DDMR_NAV2_MAP").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/nav2/100by100_15.yaml"),
        PathBuf::from,
    )
}

fn load_world() -> Option<World> {
    let path = map_path();
    if !path.exists() {
        eprintln!(
            "nav2_planners: {} not found (set DDMR_NAV2_MAP); nothing measured",
            path.display()
        );
        return None;
    }
    let grid = OccupancyGrid::load_ros_map(&path, RosMapOptions::default()).expect("the Nav2 map reads");
    let world = World::new(grid, ROBOT_RADIUS).expect("a valid radius");
    // Derive the default cost layer now, outside the timed plans.
    let _ = world.costmap();
    Some(world)
}

/// `PAIRS` free start/goal pairs at least `MIN_SEPARATION` apart, from seed 16.
fn pairs(world: &World) -> Vec<(Point, Point)> {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let (lo, hi) = world.bounds();
    let mut free = || loop {
        let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
        if world.is_free_static(p) {
            return p;
        }
    };
    let mut out = Vec::new();
    while out.len() < PAIRS {
        let (s, g) = (free(), free());
        if (g - s).norm() >= MIN_SEPARATION {
            out.push((s, g));
        }
    }
    out
}

fn request(world: &World, (s, g): (Point, Point)) -> PlanRequest<'_> {
    let heading = libm::atan2(g.y - s.y, g.x - s.x);
    PlanRequest::new(world, Pose2::new(s.x, s.y, heading), Pose2::new(g.x, g.y, heading))
        .with_goal_tolerance(GOAL_TOLERANCE)
}

/// A sampling planner's set-up: Informed or plain RRT*, k-nearest or
/// radius, connection distance (m), iterations per plan.
#[derive(Clone, Copy)]
struct Star {
    informed: bool,
    k_nearest: bool,
    connection: f64,
    iterations: usize,
}

/// The sampling planners measured: Informed RRT* and RRT* at the
/// experiments' RRT* set-up (5 m, 3000 iterations), each radius and
/// k-nearest, then both at the paper's 1 m connection distance.
const STARS: [Star; 6] = [
    Star::new(true, false, 5.0, 3000),
    Star::new(true, true, 5.0, 3000),
    Star::new(false, false, 5.0, 3000),
    Star::new(false, true, 5.0, 3000),
    Star::new(true, false, 1.0, 10_000),
    Star::new(false, false, 1.0, 10_000),
];

impl Star {
    const fn new(informed: bool, k_nearest: bool, connection: f64, iterations: usize) -> Self {
        Self {
            informed,
            k_nearest,
            connection,
            iterations,
        }
    }

    fn name(&self) -> String {
        format!(
            "{}{} ({} m, {} it.)",
            if self.informed { "Informed RRT*" } else { "RRT*" },
            if self.k_nearest { ", k-nearest" } else { "" },
            self.connection,
            self.iterations
        )
    }

    fn build(&self, seed: u64) -> Box<dyn Planner> {
        let config = RrtStarConfig::default()
            .with_max_connection_distance(self.connection)
            .and_then(|c| c.with_validation_distance(0.01))
            .expect("valid")
            .with_k_nearest(self.k_nearest);
        if self.informed {
            Box::new(InformedRrtStar::with_seed(config, seed))
        } else {
            Box::new(RrtStar::with_seed(config, seed))
        }
    }
}

/// A planner to measure: its name, how to build it from a seed, its
/// iteration limit.
struct Entry {
    name: String,
    build: Box<dyn Fn(u64) -> Box<dyn Planner>>,
    iterations: Option<usize>,
}

/// The cost penalty of the cost-aware entries: Nav2 Smac's default.
const COST_PENALTY: f64 = 2.0;

fn costly() -> GridSearchConfig {
    GridSearchConfig::default()
        .with_cost_penalty(COST_PENALTY)
        .expect("a valid penalty")
}

fn hybrid(cost_penalty: f64) -> HybridAStarConfig {
    HybridAStarConfig::default()
        .with_cost_penalty(cost_penalty)
        .expect("a valid penalty")
}

/// Grid A*, Theta*, Hybrid A* (each without, then with the cost penalty),
/// then [`STARS`]; only those `DDMR_NAV2_PLANNERS` names, if set.
fn planners() -> Vec<Entry> {
    let grid = |name: &str, build: fn() -> Box<dyn Planner>| Entry {
        name: name.to_owned(),
        build: Box::new(move |_| build()),
        iterations: None,
    };
    let mut out = vec![
        grid("grid A*", || Box::new(GridAStar::new(GridSearchConfig::default()))),
        grid("grid A*, cost penalty 2", || Box::new(GridAStar::new(costly()))),
        grid("Theta*", || Box::new(ThetaStar::new(GridSearchConfig::default()))),
        grid("Theta*, cost penalty 2", || Box::new(ThetaStar::new(costly()))),
        grid("Hybrid A*", || Box::new(HybridAStar::new(hybrid(0.0)))),
        grid("Hybrid A*, cost penalty 2", || {
            Box::new(HybridAStar::new(hybrid(COST_PENALTY)))
        }),
    ];
    out.extend(STARS.iter().map(|&star| Entry {
        name: star.name(),
        build: Box::new(move |seed| star.build(seed)),
        iterations: Some(star.iterations),
    }));
    if let Ok(keep) = std::env::var("DDMR_NAV2_PLANNERS") {
        out.retain(|e| keep.split(',').any(|w| !w.is_empty() && e.name.contains(w)));
    }
    out
}

/// The median of `v` (NaN for none).
fn median(v: &[f64]) -> f64 {
    Summary::of_finite(v).map_or(f64::NAN, |s| s.median)
}

/// The largest of `v` (NaN for none).
fn largest(v: &[f64]) -> f64 {
    Summary::of_finite(v).map_or(f64::NAN, |s| s.worst)
}

/// The shortest possible length of each pair, with Theta*'s as the bound.
fn references(world: &World, pairs: &[(Point, Point)]) -> Vec<f64> {
    let clock = Instant::now();
    let corners = Corners::new(world);
    eprintln!(
        "nav2_planners: {} corners of the inflated map, found in {:.2?}",
        corners.len(),
        clock.elapsed()
    );
    pairs
        .iter()
        .enumerate()
        .map(|(i, &pair)| {
            let clock = Instant::now();
            let theta = ThetaStar::new(GridSearchConfig::default())
                .plan(&request(world, pair))
                .expect("Theta* finds every pair");
            let best = corners
                .shortest(pair.0, pair.1, theta.path.length())
                .expect("a path no longer than Theta*'s");
            eprintln!(
                "pair {i}: ({:.2}, {:.2}) -> ({:.2}, {:.2}), straight {:.2} m, shortest {best:.3} m ({:.2?})",
                pair.0.x,
                pair.0.y,
                pair.1.x,
                pair.1.y,
                (pair.1 - pair.0).norm(),
                clock.elapsed()
            );
            best
        })
        .collect()
}

/// Median-over-pairs summary, printed to stderr.
fn summary(world: &World, pairs: &[(Point, Point)], best: &[f64]) {
    eprintln!(
        "| planner | median time | median fastest run | slowest pair | median length / shortest | worst pair | failures |"
    );
    eprintln!("|---|---|---|---|---|---|---|");
    for Entry {
        name,
        build,
        iterations,
    } in planners()
    {
        let (mut times, mut fastest, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        let mut failures = 0;
        for (&pair, &shortest) in pairs.iter().zip(best) {
            let mut req = request(world, pair);
            req.limits.max_iterations = iterations;
            let (mut t, mut r) = (Vec::new(), Vec::new());
            for seed in 0..RUNS {
                let mut p = build(seed);
                let clock = Instant::now();
                let plan = p.plan(&req);
                t.push(clock.elapsed().as_secs_f64());
                match plan {
                    Ok(plan) => {
                        assert!(world.path_is_free(&plan.path, 0.01), "{name}: a path in collision");
                        r.push(plan.path.length() / shortest);
                    }
                    Err(_) => failures += 1,
                }
            }
            times.push(median(&t));
            fastest.push(t.iter().copied().fold(f64::INFINITY, f64::min));
            ratios.push(median(&r));
        }
        let (t, slowest) = (median(&times) * 1e3, largest(&times) * 1e3);
        let quickest = median(&fastest) * 1e3;
        let (r, worst) = (median(&ratios), largest(&ratios));
        eprintln!("| {name} | {t:.1} ms | {quickest:.1} ms | {slowest:.1} ms | {r:.4} | {worst:.4} | {failures} |");
    }
}

fn bench(c: &mut Criterion, world: &World, pairs: &[(Point, Point)]) {
    let mut group = c.benchmark_group("nav2_100by100_15");
    group.sample_size(10);
    for Entry {
        name,
        build,
        iterations,
    } in planners()
        .into_iter()
        .filter(|e| e.iterations.is_none() || e.name.starts_with("Informed RRT* (5"))
    {
        let requests: Vec<PlanRequest<'_>> = pairs
            .iter()
            .map(|&p| {
                let mut r = request(world, p);
                r.limits.max_iterations = iterations;
                r
            })
            .collect();
        let mut k = 0;
        group.bench_function(format!("{name}/pairs 0..{PAIRS}"), |b| {
            b.iter(|| {
                k = (k + 1) % requests.len();
                let mut p = build(k as u64);
                black_box(p.plan(black_box(&requests[k])).map(|plan| plan.path.length()))
            });
        });
    }
    group.finish();
}

fn main() {
    let Some(world) = load_world() else { return };
    let pairs = pairs(&world);
    let best = references(&world, &pairs);
    summary(&world, &pairs, &best);
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c, &world, &pairs);
    c.final_summary();
}
