//! SIPP across a crowded arena. Performance target: median plan at most
//! 5 ms on one core.
//!
//! A 20 m x 20 m arena (corners (-10, -10) and (10, 10)) at 0.05 m cells,
//! walled round, a robot of radius 0.25 m at 1 m/s, 24 moving discs of
//! radius 0.5 m on straight tracks inside it, half ping-pong and half
//! looping, at 0.5-1.9 m/s (seeded with ChaCha8), none starting within 2 m
//! of the robot's start or goal. The robot crosses the arena from (9, 0) to
//! (-9, 0), default [`SippConfig`] (30 s horizon sampled every 0.1 s, 0.2 m lattice
//! cells).
//!
//! Before criterion runs, a summary prints the median of 21 plans and the
//! plan's arrival time, expansions and nodes, which is what
//! docs/benchmarks.md quotes.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use ddmr::grid_planners::{Sipp, SippConfig};
use ddmr::occupancy_grid::{
    MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, PlanRequest, Planner, Point, Pose2, World,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const START: (f64, f64) = (9.0, 0.0);
const GOAL: (f64, f64) = (-9.0, 0.0);

/// The arena with its 24 discs.
fn arena() -> World {
    let mut grid = OccupancyGrid::new(400, 400, 0.05, Point::new(-10.0, -10.0)).expect("valid grid");
    for (a, b) in [
        ((-10.0, -10.0), (10.0, -9.9)),
        ((-10.0, 9.9), (10.0, 10.0)),
        ((-10.0, -10.0), (-9.9, 10.0)),
        ((9.9, -10.0), (10.0, 10.0)),
    ] {
        grid.fill_rect(Point::new(a.0, a.1), Point::new(b.0, b.1), true)
            .expect("inside the map");
    }
    let mut world = World::new(grid, 0.25).expect("valid radius");
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    let (start, goal) = (Point::new(START.0, START.1), Point::new(GOAL.0, GOAL.1));
    let mut placed = 0;
    while placed < 24 {
        let mut pick = || Point::new(rng.random_range(-9.0..9.0), rng.random_range(-9.0..9.0));
        let (from, to) = (pick(), pick());
        if (from - start).norm() < 2.0 || (from - goal).norm() < 2.0 || (to - from).norm() < 2.0 {
            continue;
        }
        let policy = if placed % 2 == 0 {
            MotionPolicy::PingPong
        } else {
            MotionPolicy::Loop
        };
        let speed = rng.random_range(0.5..1.9);
        let disc = ObstacleShape::disc(0.5).expect("valid radius");
        let o = MovingObstacle::new(disc, from, to, speed)
            .expect("valid motion")
            .with_policy(policy);
        world.add_obstacle(o);
        placed += 1;
    }
    world
}

fn request(world: &World) -> PlanRequest<'_> {
    PlanRequest::new(
        world,
        Pose2::new(START.0, START.1, std::f64::consts::PI),
        Pose2::new(GOAL.0, GOAL.1, 0.0),
    )
}

/// The median of 21 plans, printed with the plan's figures.
fn summary() {
    let world = arena();
    let request = request(&world);
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..21 {
        let mut sipp = Sipp::new(SippConfig::default());
        let t = Instant::now();
        let plan = sipp.plan(&request).expect("the arena is crossable");
        times.push(t.elapsed());
        last = Some(plan);
    }
    times.sort();
    let plan = last.expect("21 plans");
    println!(
        "sipp/arena_24_discs: median {:.3} ms over 21 plans; arrival {:.2} s, length {:.2} m, {} expansions, {} nodes",
        times[10].as_secs_f64() * 1e3,
        plan.path.end_time(),
        plan.path.length(),
        plan.stats.iterations,
        plan.stats.nodes
    );
}

fn bench(c: &mut Criterion) {
    let world = arena();
    let request = request(&world);
    let mut g = c.benchmark_group("sipp");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function("arena_24_discs", |b| {
        b.iter(|| {
            Sipp::new(SippConfig::default())
                .plan(black_box(&request))
                .expect("a plan")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);

fn main() {
    summary();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
