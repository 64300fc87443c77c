//! Criterion benchmarks of the cost layer and footprint checks on a Nav2-scale
//! map: 1000 x 1000 cells at 0.05 m (50 m x 50 m) with random boxes.
//!
//! Performance targets: a rectangle pose check at most 50 ns where the
//! distance field decides, at most 500 ns where the exact test runs.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ddmr::occupancy_grid::{
    Costmap, Footprint, FootprintCheck, InflationConfig, MovingObstacle, ObstacleShape, OccupancyGrid, Point, Pose2,
    World,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// 1000 x 1000 cells at 0.05 m with 600 random 0.2-1.5 m boxes (about 10 %
/// of the cells), fixed seed.
fn cluttered_grid() -> OccupancyGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut g = OccupancyGrid::new(1000, 1000, 0.05, Point::origin()).expect("valid grid");
    for _ in 0..600 {
        let x = rng.random_range(0.0..50.0);
        let y = rng.random_range(0.0..50.0);
        let w = rng.random_range(0.2..1.5);
        let h = rng.random_range(0.2..1.5);
        g.fill_rect(Point::new(x, y), Point::new(x + w, y + h), true)
            .expect("finite corners");
    }
    g
}

/// A 0.7 m x 0.5 m rectangular robot (circumscribed radius 0.43 m, inscribed 0.25 m).
fn robot() -> Footprint {
    Footprint::rectangle(0.7, 0.5).expect("valid footprint")
}

/// 1024 random poses whose check `keep` accepts.
fn poses(world: &World, seed: u64, keep: impl Fn(FootprintCheck) -> bool) -> Vec<Pose2> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(1024);
    while out.len() < 1024 {
        let pose = Pose2::new(
            rng.random_range(0.0..50.0),
            rng.random_range(0.0..50.0),
            rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        );
        if keep(world.check_pose_static(pose)) {
            out.push(pose);
        }
    }
    out
}

fn pose_checks(c: &mut Criterion) {
    let world = World::from_footprint(cluttered_grid(), robot());
    let decided = poses(&world, 1, FootprintCheck::by_clearance);
    let exact = poses(&world, 2, |k| !k.by_clearance() && k != FootprintCheck::OutsideMap);
    let mixed = poses(&world, 3, |_| true);
    let mut g = c.benchmark_group("footprint/rectangle_pose_check");
    g.throughput(Throughput::Elements(1024));
    for (name, set) in [
        ("distance_field_decides_x1024", &decided),
        ("exact_test_runs_x1024", &exact),
        ("uniform_poses_x1024", &mixed),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| set.iter().filter(|&&p| world.is_pose_free_static(black_box(p))).count());
        });
    }
    g.bench_function("exact_test_alone_uniform_x1024", |b| {
        b.iter(|| {
            mixed
                .iter()
                .filter(|&&p| world.is_pose_free_static_exact(black_box(p)))
                .count()
        });
    });
    g.finish();

    // Against three moving rectangles, poses near them (the parry test runs).
    let obstacles = [(10.0, 10.0), (25.0, 30.0), (40.0, 15.0)].map(|(x, y)| {
        MovingObstacle::new(
            ObstacleShape::rectangle(1.0, 0.6).expect("valid shape"),
            Point::new(x, y),
            Point::new(x + 5.0, y + 2.0),
            0.5,
        )
        .expect("valid motion")
        .with_orientation(0.4)
        .expect("finite angle")
    });
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let near: Vec<(Pose2, f64, usize)> = (0..1024)
        .map(|i| {
            let k = i % 3;
            let t = rng.random_range(0.0..10.0);
            let c = obstacles[k].position_at(t);
            let pose = Pose2::new(
                c.x + rng.random_range(-1.2..1.2),
                c.y + rng.random_range(-1.2..1.2),
                rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            );
            (pose, t, k)
        })
        .collect();
    let fp = robot();
    let mut g = c.benchmark_group("footprint/moving_obstacle");
    g.throughput(Throughput::Elements(1024));
    g.bench_function("rectangle_vs_rectangle_near_x1024", |b| {
        b.iter(|| {
            near.iter()
                .filter(|&&(p, t, k)| obstacles[k].collides_with_footprint(&fp, black_box(p), t))
                .count()
        });
    });
    g.finish();
}

fn costmaps(c: &mut Criterion) {
    let grid = cluttered_grid();
    let config = InflationConfig::default()
        .with_inscribed_radius(robot().inscribed_radius())
        .expect("valid radius");
    let field = grid.distance_field();
    let mut g = c.benchmark_group("costmap");
    g.sample_size(20);
    g.bench_function("inflate_1000x1000", |b| {
        b.iter(|| Costmap::new(black_box(&grid), &config))
    });
    g.bench_function("from_distance_field_1000x1000", |b| {
        b.iter(|| Costmap::from_distance_field(black_box(&field), &config))
    });
    g.finish();
}

criterion_group!(benches, pose_checks, costmaps);
criterion_main!(benches);
