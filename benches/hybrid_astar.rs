//! Criterion benchmarks of the hybrid-astar crate (targets: a Reeds-Shepp
//! shortest path under 2 us, Hybrid A* on world 1 under 50 ms and 100 MB):
//! Reeds-Shepp and Dubins shortest paths per pose pair, and Hybrid A* on the
//! paper's world 1 (0.1 m cells, 1000 x 1000, robot radius 0.2 m), start
//! (20, 10, 0), goal (95, 90), goal tolerance 0.5 m, default settings
//! (R = 2 m, 72 heading bins):
//! - "frozen": the three obstacles rasterised at t = 0 into the static map,
//!   goal heading free (the paper gives none);
//! - "frozen, goal heading": the same with the goal heading fixed to pi/2
//!   within 0.1 rad, so the Reeds-Shepp heuristic is active;
//! - "frozen, smoothed": the frozen case with the default smoother;
//! - "moving": the obstacles moving, checked at the arrival times (1 m/s).
//!
//! Before criterion runs, a summary prints for each case the median planning
//! time over 21 runs (heuristic included: every run builds it afresh), the
//! expansions, the path length before and after smoothing, the bytes of the
//! planner's own tables (`HybridAStar::last_search_memory`) and the growth
//! of the process's peak resident memory during the case's first run (Linux
//! high-water mark), which is what docs/benchmarks.md quotes.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group};
use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig, SmootherConfig, dubins, reeds_shepp};
use ddmr::occupancy_grid::{PaperWorldConfig, PlanRequest, Planner, Pose2, World, paper_world_1};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A `/proc/self/status` field in kB (Linux), e.g. `VmRSS` or `VmHWM`.
fn status_kb(field: &str) -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Peak resident memory added by `f`, in MB: the kernel's high-water mark is
/// reset (`/proc/self/clear_refs`, Linux) and compared with the resident
/// size before the call. `None` where that is not available.
fn peak_rss_mb<T>(f: impl FnOnce() -> T) -> (T, Option<f64>) {
    let reset = std::fs::write("/proc/self/clear_refs", "5").is_ok();
    let before = status_kb("VmRSS");
    let out = f();
    let peak = status_kb("VmHWM");
    let mb = match (reset, before, peak) {
        #[allow(clippy::cast_precision_loss)]
        (true, Some(b), Some(p)) => Some(p.saturating_sub(b) as f64 / 1024.0),
        _ => None,
    };
    (out, mb)
}

fn worlds() -> (World, World) {
    let config = PaperWorldConfig::default();
    let scenario = paper_world_1(&config).expect("the paper's world builds");
    let frozen = World::new(scenario.world.snapshot(0.0), config.robot_radius).expect("valid radius");
    (frozen, scenario.world)
}

fn start() -> Pose2 {
    Pose2::new(20.0, 10.0, 0.0)
}

fn goal() -> Pose2 {
    // Heading free in the default cases; the shots aim along the line to the goal.
    Pose2::new(95.0, 90.0, core::f64::consts::FRAC_PI_2)
}

type Case<'a> = (&'static str, PlanRequest<'a>, HybridAStarConfig);

fn cases<'a>(frozen: &'a World, moving: &'a World) -> Vec<Case<'a>> {
    let smoothed = HybridAStarConfig::default().with_smoother(Some(SmootherConfig::default()));
    vec![
        (
            "frozen",
            PlanRequest::new(frozen, start(), goal()),
            HybridAStarConfig::default(),
        ),
        (
            "frozen, goal heading",
            PlanRequest::new(frozen, start(), goal()).with_goal_heading_tolerance(Some(0.1)),
            HybridAStarConfig::default(),
        ),
        ("frozen, smoothed", PlanRequest::new(frozen, start(), goal()), smoothed),
        (
            "moving",
            PlanRequest::new(moving, start(), goal()),
            HybridAStarConfig::default(),
        ),
    ]
}

fn summary() {
    let (frozen, moving) = worlds();
    eprintln!("Hybrid A* on the paper's world 1, start (20, 10, 0), goal (95, 90), 21 runs each:");
    eprintln!(
        "case | median time | expansions | nodes | raw length | final length | search tables | RSS growth (1st run)"
    );
    for (name, request, config) in cases(&frozen, &moving) {
        let mut planner = HybridAStar::new(config);
        let mut times = Vec::new();
        let mut last = None;
        let mut first_rss = None;
        for run in 0..21 {
            let t = Instant::now();
            let (plan, mb) = peak_rss_mb(|| planner.plan(&request));
            times.push(t.elapsed().as_secs_f64() * 1e3);
            if run == 0 {
                first_rss = mb;
            }
            last = Some(plan);
        }
        times.sort_by(f64::total_cmp);
        let tables = planner.last_search_memory().map_or(0.0, |b| b as f64 / 1e6);
        match last {
            Some(Ok(plan)) => eprintln!(
                "{name} | {:.2} ms | {} | {} | {:.3} m | {:.3} m | {tables:.1} MB | {}",
                times[10],
                plan.stats.iterations,
                plan.stats.nodes,
                plan.raw_length,
                plan.path.length(),
                first_rss.map_or_else(|| "n/a".to_string(), |m| format!("{m:.1} MB"))
            ),
            Some(Err(e)) => eprintln!("{name} | failed: {e}"),
            None => {}
        }
    }
}

/// 1000 pose pairs: half within three turning radii of each other (where the
/// CCC, CCCC and CCSC words compete), half anywhere in a 40 m box.
fn pairs(r: f64) -> Vec<(Pose2, Pose2)> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..1000)
        .map(|i| {
            let span = if i % 2 == 0 { 3.0 * r } else { 20.0 };
            let mut p = || {
                Pose2::new(
                    rng.random_range(-span..span),
                    rng.random_range(-span..span),
                    rng.random_range(-3.2..3.2),
                )
            };
            (p(), p())
        })
        .collect()
}

fn curves(c: &mut Criterion) {
    let r = 2.0;
    let pairs = pairs(r);
    let mut g = c.benchmark_group("hybrid_astar/curves_1000_pairs");
    g.bench_function("reeds_shepp_shortest_path", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|(a, q)| reeds_shepp::shortest_path(black_box(*a), black_box(*q), r).map_or(0.0, |p| p.length()))
                .sum::<f64>()
        });
    });
    g.bench_function("reeds_shepp_shortest_length", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|(a, q)| reeds_shepp::shortest_length(black_box(*a), black_box(*q), r).unwrap_or(0.0))
                .sum::<f64>()
        });
    });
    g.bench_function("dubins_shortest_path", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|(a, q)| dubins::shortest_path(black_box(*a), black_box(*q), r).map_or(0.0, |p| p.length()))
                .sum::<f64>()
        });
    });
    g.finish();
}

fn world1(c: &mut Criterion) {
    let (frozen, moving) = worlds();
    let mut g = c.benchmark_group("hybrid_astar/world1");
    g.sample_size(20);
    for (name, request, config) in cases(&frozen, &moving) {
        let mut planner = HybridAStar::new(config);
        g.bench_function(name, |b| {
            b.iter(|| planner.plan(black_box(&request)).map(|p| p.path.len()))
        });
    }
    g.finish();
}

criterion_group!(benches, curves, world1);

fn main() {
    summary();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
