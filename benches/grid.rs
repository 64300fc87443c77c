//! Criterion benchmarks of the occupancy-grid crate on the paper's world
//! size: a 1000 x 1000-cell grid (100 m at 0.1 m).
//!
//! Performance targets: point query < 5 ns, distance transform < 30 ms,
//! a 1 m segment at validation distance 0.01 m < 1 us, `is_free_at` with
//! three moving obstacles < 100 ns.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ddmr::occupancy_grid::{OccupancyGrid, PaperWorldConfig, Point, World, paper_world_1};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The paper's map size with static clutter: 400 random 0.5-3 m boxes
/// (about 10 % of the cells occupied), fixed seed.
fn cluttered_grid() -> OccupancyGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut g = OccupancyGrid::new(1000, 1000, 0.1, Point::origin()).expect("valid grid");
    for _ in 0..400 {
        let x = rng.random_range(0.0..100.0);
        let y = rng.random_range(0.0..100.0);
        let w = rng.random_range(0.5..3.0);
        let h = rng.random_range(0.5..3.0);
        g.fill_rect(Point::new(x, y), Point::new(x + w, y + h), true)
            .expect("finite corners");
    }
    g
}

fn random_points(n: usize, seed: u64) -> Vec<Point> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| Point::new(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)))
        .collect()
}

fn point_queries(c: &mut Criterion) {
    let grid = cluttered_grid();
    let pts = random_points(4096, 1);
    let mut g = c.benchmark_group("grid/point");
    g.throughput(Throughput::Elements(pts.len() as u64));
    g.bench_function("is_free_x4096", |b| {
        b.iter(|| pts.iter().filter(|&&p| grid.is_free(black_box(p))).count());
    });
    let field = grid.distance_field();
    g.bench_function("clearance_x4096", |b| {
        b.iter(|| pts.iter().map(|&p| field.clearance(black_box(p))).sum::<f64>());
    });
    g.finish();
}

fn distance_transform(c: &mut Criterion) {
    let grid = cluttered_grid();
    let mut g = c.benchmark_group("grid/edt");
    g.sample_size(20);
    g.bench_function("felzenszwalb_1000x1000", |b| {
        b.iter(|| black_box(&grid).distance_field())
    });
    g.bench_function("inflate_0.3m_1000x1000", |b| b.iter(|| black_box(&grid).inflate(0.3)));
    g.finish();
}

fn segments(c: &mut Criterion) {
    // Free 1 m segments, so every state is visited (the worst case).
    let grid = OccupancyGrid::new(1000, 1000, 0.1, Point::origin()).expect("valid grid");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let segs: Vec<(Point, Point)> = (0..256)
        .map(|_| {
            let a = Point::new(rng.random_range(1.0..99.0), rng.random_range(1.0..99.0));
            let th: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            (a, Point::new(a.x + libm::cos(th), a.y + libm::sin(th)))
        })
        .collect();
    let mut g = c.benchmark_group("grid/segment_1m");
    g.throughput(Throughput::Elements(segs.len() as u64));
    g.bench_function("sampled_0.01m_x256", |b| {
        b.iter(|| {
            segs.iter()
                .filter(|(a, e)| grid.segment_is_free(black_box(*a), black_box(*e), 0.01))
                .count()
        });
    });
    // The same segments among 400 random boxes (about 10 % of the cells):
    // a mix of free ones and blocked ones, which are sampled until the first
    // occupied state.
    let clutter = cluttered_grid();
    g.bench_function("sampled_0.01m_cluttered_x256", |b| {
        b.iter(|| {
            segs.iter()
                .filter(|(a, e)| clutter.segment_is_free(black_box(*a), black_box(*e), 0.01))
                .count()
        });
    });
    g.bench_function("exact_amanatides_woo_x256", |b| {
        b.iter(|| {
            segs.iter()
                .filter(|(a, e)| grid.segment_is_free_exact(black_box(*a), black_box(*e)))
                .count()
        });
    });
    let scen = paper_world_1(&PaperWorldConfig::default()).expect("paper world");
    // Space-time segments far from the obstacles' sweeps (all states checked).
    let shift = |p: Point| Point::new(88.0 + 0.1 * p.x, 1.0 + 0.1 * p.y);
    let far: Vec<(Point, Point)> = segs
        .iter()
        .map(|&(a, e)| (shift(a), Point::new(shift(a).x + (e.x - a.x), shift(a).y + (e.y - a.y))))
        .collect();
    g.bench_function("world_at_0.01m_three_obstacles_x256", |b| {
        b.iter(|| {
            far.iter()
                .filter(|(a, e)| {
                    scen.world
                        .segment_is_free_at(black_box(*a), 0.0, black_box(*e), 1.0, 0.01)
                })
                .count()
        });
    });
    g.finish();
}

fn world_queries(c: &mut Criterion) {
    let scen = paper_world_1(&PaperWorldConfig::default()).expect("paper world");
    let world: &World = &scen.world;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let anywhere: Vec<(Point, f64)> = random_points(4096, 2)
        .into_iter()
        .map(|p| (p, rng.random_range(0.0..100.0)))
        .collect();
    // Points within 6 m of an obstacle's reference point at that time, so the
    // exact parry query runs for most of them.
    let near: Vec<(Point, f64)> = (0..4096)
        .map(|i| {
            let t = rng.random_range(0.0..100.0);
            let o = &world.obstacles()[i % 3];
            let c = o.position_at(t);
            (
                Point::new(c.x + rng.random_range(-6.0..6.0), c.y + rng.random_range(-6.0..6.0)),
                t,
            )
        })
        .collect();
    let mut g = c.benchmark_group("grid/world");
    g.throughput(Throughput::Elements(4096));
    g.bench_function("is_free_at_three_obstacles_uniform_x4096", |b| {
        b.iter(|| {
            anywhere
                .iter()
                .filter(|&&(p, t)| world.is_free_at(black_box(p), black_box(t)))
                .count()
        });
    });
    g.bench_function("is_free_at_three_obstacles_near_x4096", |b| {
        b.iter(|| {
            near.iter()
                .filter(|&&(p, t)| world.is_free_at(black_box(p), black_box(t)))
                .count()
        });
    });
    g.bench_function("clearance_at_three_obstacles_near_x4096", |b| {
        b.iter(|| {
            near.iter()
                .map(|&(p, t)| world.clearance_at(black_box(p), black_box(t)))
                .sum::<f64>()
        });
    });
    g.finish();
}

criterion_group!(benches, point_queries, distance_transform, segments, world_queries);
criterion_main!(benches);
