//! One MPPI control cycle (`ddmr::navigation::Mppi`), every built-in critic
//! on (targets on one core: batch 1000 x 56 steps at most 1 ms, 2000 x 56
//! at most 2 ms):
//!
//! - `dynabarn_hard/1000x56`, `dynabarn_hard/2000x56`: a hard DynaBARN
//!   world (seed 1; 20 to 24 discs at 1.5 to 1.9 m/s), the robot at its
//!   start facing the goal along a straight plan, the discs' true motions
//!   as the prediction;
//! - `nav2_map/1000x56`: Nav2's planner-benchmark map `100by100_15`
//!   (2000 x 2000 cells at 0.05 m, read from `../shared/maps/nav2/` beside
//!   the workspace or from `DDMR_NAV2_MAP`; skipped without it), a straight
//!   10 m plan from a free position, no moving obstacle.
//!
//! Each iteration advances the time by one control period, so every call
//! runs one full optimisation (sampling, rollouts, critics, weighting,
//! smoothing).

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group};
use ddmr::kinematics::{DiffDrive, Pose2, Twist};
use ddmr::navigation::{FollowContext, Follower, Mppi, MppiConfig, TrackedPath};
use ddmr::occupancy_grid::{MovingObstacle, OccupancyGrid, Path, Point, RosMapOptions, World};
use ddmr::scenarios::{Difficulty, DynaBarn};
use rand::SeedableRng;

fn drive() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(60.0).expect("valid limit")
}

fn mppi(batch: usize) -> Mppi {
    let cfg = MppiConfig::default()
        .with_batch_size(batch)
        .and_then(|c| c.with_vx_max(1.5))
        .expect("valid settings");
    Mppi::new(cfg, drive()).expect("valid MPPI")
}

/// Runs cycles of `m` from `pose` along `path` in `map` among `obstacles`.
fn bench_cycles(
    c: &mut Criterion,
    name: &str,
    mut m: Mppi,
    path: &TrackedPath,
    pose: Pose2,
    map: &World,
    obstacles: &[MovingObstacle],
) {
    let period = m.config().control_period();
    let mut t = 0.0;
    m.reset();
    c.bench_function(name, |b| {
        b.iter(|| {
            let ctx = FollowContext {
                path,
                pose: &pose,
                twist: Twist::new(0.5, 0.0),
                t,
                dt: 0.01,
                map,
                obstacles,
                goal: path.end(),
            };
            t += period;
            if t > 1e6 {
                m.reset();
                t = 0.0;
            }
            black_box(m.command_with(black_box(&ctx)))
        });
    });
}

fn straight(from: Point, to: Point) -> TrackedPath {
    let path = Path::from_points(&[from, to], 0.0, 1.5).expect("a valid path");
    TrackedPath::new(path, 1.5).expect("a valid plan")
}

fn dynabarn(c: &mut Criterion) {
    let mut rng = ddmr::rng::ChaCha8Rng::seed_from_u64(1);
    let file = DynaBarn::new()
        .generate(Difficulty::Hard, &mut rng)
        .expect("the generator builds");
    let scenario = file.build(None).expect("the world builds");
    let world = scenario.world();
    let map = world.clone().without_obstacles();
    let _ = map.costmap();
    let start = scenario.start();
    let goal = scenario.goal().position_at(0.0);
    let path = straight(start.position(), goal);
    let heading = libm::atan2(goal.y - start.y, goal.x - start.x);
    let pose = Pose2::new(start.x, start.y, heading);
    for batch in [1000, 2000] {
        let name = format!("mppi/dynabarn_hard/{batch}x56");
        bench_cycles(c, &name, mppi(batch), &path, pose, &map, world.obstacles());
    }
}

fn nav2_map(c: &mut Criterion) {
    let path = std::env::var_os("DDMR_NAV2_MAP").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/maps/nav2/100by100_15.yaml"),
        PathBuf::from,
    );
    if !path.exists() {
        eprintln!(
            "mppi: {} not found (set DDMR_NAV2_MAP); nav2_map skipped",
            path.display()
        );
        return;
    }
    let grid = OccupancyGrid::load_ros_map(&path, RosMapOptions::default()).expect("the Nav2 map reads");
    let map = World::new(grid, 0.3).expect("a valid radius");
    let _ = map.costmap();
    // The first free position on a scan of the map's middle row, and a plan 10 m along +x.
    let (lo, hi) = map.bounds();
    let y = 0.5 * (lo.y + hi.y);
    let mut x = lo.x + 1.0;
    while !(map.is_free_static(Point::new(x, y)) && map.is_free_static(Point::new(x + 10.0, y))) && x < hi.x - 11.0 {
        x += 0.05;
    }
    let plan = straight(Point::new(x, y), Point::new(x + 10.0, y));
    bench_cycles(
        c,
        "mppi/nav2_map/1000x56",
        mppi(1000),
        &plan,
        Pose2::new(x, y, 0.0),
        &map,
        &[],
    );
}

criterion_group!(benches, dynabarn, nav2_map);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
