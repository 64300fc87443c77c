//! Grid A* and Theta* (each without and with Nav2's cost penalty 2) over
//! many random start/goal pairs on Nav2's planner-benchmark map
//! `100by100_15` and the real maps in `../shared/maps/` (TurtleBot3 world,
//! Nav2's depot, warehouse and sandbox), robot radius 0.3 m. Targets: grid A*
//! worst pair 20 ms and median 5 ms; Theta* median 20 ms and worst 60 ms;
//! with the cost penalty, Theta* median 50 ms.
//!
//! Pairs: from seed 7 on each map, free positions at least a quarter of the
//! map's diagonal apart (of the free area's, on a map mostly unknown), kept
//! when grid A* connects them (`PAIRS` per map).
//! Before criterion runs, a summary prints per map and planner the median,
//! 90th percentile and worst over the pairs of the per-pair median of three
//! plans, with the median expansions; `DDMR_GRID_PAIRS_CSV=FILE` also writes
//! every pair's time and length (to compare two builds' lengths). Criterion
//! then times each planner cycling through the first ten pairs of each map.
//!
//! `DDMR_GRID_PAIRS_MAPS=100by100,depot` keeps only the maps whose names
//! contain one of the comma-separated words; a map not found is skipped
//! with a notice.

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use criterion::Criterion;
use ddmr::grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr::metaheuristics::{Summary, quantile};
use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, RosMapOptions, World};
use ddmr::rng::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

const PAIRS: usize = 40;
const RUNS: usize = 3;
const ROBOT_RADIUS: f64 = 0.3;
const SEED: u64 = 7;
const COST_PENALTY: f64 = 2.0;

/// The maps: a name and the path below `../shared/maps/`.
const MAPS: [(&str, &str); 5] = [
    ("100by100_15", "nav2/100by100_15.yaml"),
    ("turtlebot3_world", "turtlebot3_world/map.yaml"),
    ("depot", "nav2/depot.yaml"),
    ("warehouse", "nav2/warehouse.yaml"),
    ("tb3_sandbox", "nav2/tb3_sandbox.yaml"),
];

/// The planners: a name and a builder.
type Build = fn() -> Box<dyn Planner>;

fn costly() -> GridSearchConfig {
    GridSearchConfig::default()
        .with_cost_penalty(COST_PENALTY)
        .expect("a valid penalty")
}

const PLANNERS: [(&str, Build); 4] = [
    ("grid A*", || Box::new(GridAStar::new(GridSearchConfig::default()))),
    ("grid A*, cost penalty 2", || Box::new(GridAStar::new(costly()))),
    ("Theta*", || Box::new(ThetaStar::new(GridSearchConfig::default()))),
    ("Theta*, cost penalty 2", || Box::new(ThetaStar::new(costly()))),
];

fn maps() -> Vec<(&'static str, World)> {
    let keep = std::env::var("DDMR_GRID_PAIRS_MAPS").ok();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/maps");
    MAPS.iter()
        .filter(|(name, _)| {
            keep.as_ref()
                .is_none_or(|k| k.split(',').any(|w| !w.is_empty() && name.contains(w)))
        })
        .filter_map(|&(name, file)| {
            let path = root.join(file);
            if !path.exists() {
                eprintln!("grid_pairs: {} not found; {name} skipped", path.display());
                return None;
            }
            let grid = OccupancyGrid::load_ros_map(&path, RosMapOptions::default()).expect("the map reads");
            let world = World::new(grid, ROBOT_RADIUS).expect("a valid radius");
            // Derive the default cost layer now, outside the timed plans.
            let _ = world.costmap();
            Some((name, world))
        })
        .collect()
}

fn request(world: &World, (s, g): (Point, Point)) -> PlanRequest<'_> {
    PlanRequest::new(world, Pose2::new(s.x, s.y, 0.0), Pose2::new(g.x, g.y, 0.0))
}

/// Up to `PAIRS` free pairs a quarter of the diagonal apart that grid A*
/// connects, from [`SEED`] (at most 50 draws a pair).
fn pairs(world: &World) -> Vec<(Point, Point)> {
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let (lo, hi) = world.bounds();
    let mut free = || {
        (0..10_000).find_map(|_| {
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            world.is_free_static(p).then_some(p)
        })
    };
    // A quarter of the map's diagonal, or of the free area's (the box of
    // 200 free draws) when that is less than half the map's: a SLAM map
    // is mostly unknown space round a small known area.
    // (Drawn from a generator of their own, so the pairs' draws stay those
    // of the seed.)
    let mut other = ChaCha8Rng::seed_from_u64(SEED + 1);
    let sample: Vec<Point> = (0..200_000)
        .map(|_| Point::new(other.random_range(lo.x..hi.x), other.random_range(lo.y..hi.y)))
        .filter(|&p| world.is_free_static(p))
        .take(200)
        .collect();
    let (mut a, mut b) = (hi, lo);
    for p in &sample {
        (a.x, a.y, b.x, b.y) = (a.x.min(p.x), a.y.min(p.y), b.x.max(p.x), b.y.max(p.y));
    }
    let (map_diagonal, free_diagonal) = ((hi - lo).norm(), (b - a).norm());
    let separation = if free_diagonal < map_diagonal / 2.0 {
        free_diagonal
    } else {
        map_diagonal
    } / 4.0;
    let mut out = Vec::new();
    for _ in 0..PAIRS * 50 {
        if out.len() == PAIRS {
            break;
        }
        let (Some(s), Some(g)) = (free(), free()) else { break };
        let mut astar = GridAStar::new(GridSearchConfig::default());
        if (g - s).norm() >= separation && astar.plan(&request(world, (s, g))).is_ok() {
            out.push((s, g));
        }
    }
    out
}

/// The `q` quantile of `v` in milliseconds (NaN for none).
fn ms(v: &[f64], q: f64) -> f64 {
    quantile(v, q).unwrap_or(f64::NAN) * 1e3
}

fn summary(maps: &[(&str, World)], pairs: &[Vec<(Point, Point)>]) {
    let mut csv = String::from("map,planner,pair,seconds,length,expansions\n");
    eprintln!("| map | pairs | planner | median | 90th | worst | median expansions | failures |");
    eprintln!("|---|---|---|---|---|---|---|---|");
    for ((map, world), pairs) in maps.iter().zip(pairs) {
        for (name, build) in PLANNERS {
            let (mut times, mut expansions, mut failures) = (Vec::new(), Vec::new(), 0);
            for (k, &pair) in pairs.iter().enumerate() {
                let req = request(world, pair);
                let mut t = Vec::new();
                let mut last = None;
                for _ in 0..RUNS {
                    let mut p = build();
                    let clock = Instant::now();
                    let plan = p.plan(&req);
                    t.push(clock.elapsed().as_secs_f64());
                    last = Some(plan);
                }
                let time = Summary::of_finite(&t).map_or(f64::NAN, |s| s.median);
                times.push(time);
                match last {
                    Some(Ok(plan)) => {
                        assert!(world.path_is_free(&plan.path, 0.01), "{name}: a path in collision");
                        expansions.push(plan.stats.iterations as f64);
                        let _ = writeln!(
                            csv,
                            "{map},{name},{k},{time},{},{}",
                            plan.path.length(),
                            plan.stats.iterations
                        );
                    }
                    _ => failures += 1,
                }
            }
            let exp = quantile(&expansions, 0.5).unwrap_or(f64::NAN);
            eprintln!(
                "| {map} | {} | {name} | {:.2} ms | {:.2} ms | {:.2} ms | {exp:.0} | {failures} |",
                pairs.len(),
                ms(&times, 0.5),
                ms(&times, 0.9),
                ms(&times, 1.0),
            );
        }
    }
    if let Some(path) = std::env::var_os("DDMR_GRID_PAIRS_CSV") {
        std::fs::write(&path, csv).expect("the CSV file writes");
    }
}

fn bench(c: &mut Criterion, maps: &[(&str, World)], pairs: &[Vec<(Point, Point)>]) {
    for ((map, world), pairs) in maps.iter().zip(pairs) {
        let mut group = c.benchmark_group(format!("grid_pairs/{map}"));
        group.sample_size(10);
        let requests: Vec<PlanRequest<'_>> = pairs.iter().take(10).map(|&p| request(world, p)).collect();
        if requests.is_empty() {
            continue;
        }
        for (name, build) in PLANNERS {
            let mut k = 0;
            group.bench_function(format!("{name}/pairs 0..{}", requests.len()), |b| {
                b.iter(|| {
                    k = (k + 1) % requests.len();
                    let mut p = build();
                    black_box(p.plan(black_box(&requests[k])).map(|plan| plan.path.length()))
                });
            });
        }
        group.finish();
    }
}

fn main() {
    let maps = maps();
    let pairs: Vec<_> = maps.iter().map(|(_, w)| pairs(w)).collect();
    summary(&maps, &pairs);
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c, &maps, &pairs);
    c.final_summary();
}
