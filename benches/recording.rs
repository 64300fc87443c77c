//! Writing a 100 s navigation run's recordings. Targets: the MCAP in at
//! most 50 ms and at most 5 MB; the HTML page at most 2 MB for a
//! paper-world run.
//!
//! The run: paper world 1 (100 m x 100 m at 0.1 m cells, three moving
//! discs), a straight-line plan from the paper's start, and a trajectory
//! of 100 s at the navigator's 100 Hz (10 001 samples) driving across the
//! map, recorded at the default 20 Hz (2001 frames). Before criterion
//! runs, a summary prints both files' sizes and the median of 11 writes,
//! which docs/benchmarks.md quotes.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use ddmr::kinematics::{DiffDrive, Pose2, Twist};
use ddmr::navigation::{NavConfig, NavigationRecord, Navigator, TrajectorySample};
use ddmr::occupancy_grid::{Goal, PaperWorldConfig, Point, StraightLine, World, paper_world_1};
use ddmr::recording::Recording;

/// Paper world 1 and a 100 s record in it.
fn run() -> (World, Goal, NavigationRecord) {
    let scenario = paper_world_1(&PaperWorldConfig::default()).expect("the paper's world");
    let world = scenario.world;
    let goal = Goal::fixed(Point::new(95.0, 90.0), 0.5).expect("a goal");
    let config = NavConfig::default().with_time_limit(2.0).expect("a time limit");
    let mut nav = Navigator::new(
        world.clone(),
        DiffDrive::default(),
        StraightLine::new(0.05).expect("a planner"),
    )
    .expect("a navigator")
    .with_config(config)
    .expect("a configuration");
    let mut record = nav.run(Pose2::new(20.0, 10.0, 0.8), &goal).expect("a run");
    // 100 s at 100 Hz along the diagonal at 0.75 m/s.
    record.trajectory = (0..=10_000)
        .map(|k| {
            let t = f64::from(k) * 0.01;
            TrajectorySample {
                t,
                pose: Pose2::new(20.0 + 0.53 * t, 10.0 + 0.53 * t, 0.785),
                twist: Twist::new(0.75, 0.0),
                clearance: 5.0,
            }
        })
        .collect();
    (world, goal, record)
}

/// CPU seconds this thread has used (Linux's /proc; 0 elsewhere): under a
/// loaded machine wall times overstate the cost, CPU time does not.
fn thread_cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/thread-self/stat") else {
        return 0.0;
    };
    // Fields after the command's closing parenthesis; utime and stime are the 12th and 13th.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = rest.split_whitespace().map(|x| x.parse().unwrap_or(0.0)).collect();
    f.get(11).zip(f.get(12)).map_or(0.0, |(u, s)| (u + s) / 100.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn summary() {
    let (world, goal, record) = run();
    let rec = Recording::new(&world, &record).expect("a recording").with_goal(&goal);
    let mcap = rec.mcap_bytes().expect("an MCAP");
    let html = rec.html().expect("a page");
    // (median wall ms, mean CPU ms) of 11 writes.
    let time = |f: &dyn Fn()| {
        let cpu = thread_cpu_seconds();
        let wall = median(
            (0..11)
                .map(|_| {
                    let c = Instant::now();
                    f();
                    c.elapsed().as_secs_f64() * 1e3
                })
                .collect(),
        );
        (wall, (thread_cpu_seconds() - cpu) * 1e3 / 11.0)
    };
    let (mcap_ms, mcap_cpu) = time(&|| drop(black_box(rec.mcap_bytes())));
    let (html_ms, html_cpu) = time(&|| drop(black_box(rec.html())));
    println!(
        "recording of a 100 s run at 20 Hz: MCAP {:.2} MB in {mcap_ms:.1} ms wall (median of 11; {mcap_cpu:.1} ms of CPU), \
         HTML {:.2} MB in {html_ms:.1} ms wall ({html_cpu:.1} ms of CPU)",
        mcap.len() as f64 / 1e6,
        html.len() as f64 / 1e6
    );
}

fn bench(c: &mut Criterion) {
    let (world, goal, record) = run();
    let rec = Recording::new(&world, &record).expect("a recording").with_goal(&goal);
    let mut g = c.benchmark_group("recording");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function("mcap_100s_20hz", |b| {
        b.iter(|| black_box(&rec).mcap_bytes().expect("an MCAP"))
    });
    g.bench_function("html_100s_20hz", |b| b.iter(|| black_box(&rec).html().expect("a page")));
    g.finish();
}

criterion_group!(benches, bench);

fn main() {
    summary();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
