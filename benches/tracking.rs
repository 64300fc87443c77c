//! Criterion benchmarks of the tracking crate: one ISE cost evaluation on the
//! paper's circle (6,283 steps) and infinity (5,000 steps), the Kanayama
//! cost, a full recorded simulation, a batch of 30 gain vectors in SIMD lanes
//! (a population; throughput is per evaluation), one HBPO 30 x 100 run, and
//! the continuous-time loop (one period, ode45's defaults and tight).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ddmr::kinematics::{DiffDrive, Integrator};
use ddmr::metaheuristics::{Bounds, Budget, Hbpo, Memo, Optimizer};
use ddmr::pid_control::{
    Circle, ContinuousConfig, Derivative, Infinity, Kanayama, KanayamaCost, KanayamaGains, SimConfig,
    TrackingController, TrackingCost, TrackingGains, simulate, simulate_continuous,
};
use ddmr::rng::{ChaCha8Rng, SeedableRng};

/// A hand-picked (not optimised) gain set that tracks both references.
const GAINS: [f64; 6] = [3.0, 1.0, 0.2, 8.0, 0.5, 0.2];

fn costs(c: &mut Criterion) {
    let robot = DiffDrive::default().with_max_wheel_speed(40.0).expect("valid limit");
    let config = SimConfig::default();
    let mut g = c.benchmark_group("tracking/cost");
    let circle = TrackingCost::new(robot, &Circle::paper(), &config).expect("valid set-up");
    g.bench_function("circle_6283_steps", |b| b.iter(|| circle.evaluate(black_box(&GAINS))));
    let infinity = TrackingCost::new(robot, &Infinity::paper(), &config).expect("valid set-up");
    g.bench_function("infinity_5000_steps", |b| {
        b.iter(|| infinity.evaluate(black_box(&GAINS)))
    });
    let euler = robot.with_integrator(Integrator::Euler);
    let circle_euler = TrackingCost::new(euler, &Circle::paper(), &config).expect("valid set-up");
    g.bench_function("circle_6283_steps_euler_plant", |b| {
        b.iter(|| circle_euler.evaluate(black_box(&GAINS)));
    });
    let kanayama = KanayamaCost::new(robot, &Circle::paper(), &config).expect("valid set-up");
    g.bench_function("kanayama_circle_6283_steps", |b| {
        b.iter(|| kanayama.evaluate(black_box(&[2.0, 25.0, 10.0])));
    });
    g.finish();

    c.bench_function("tracking/simulate_circle_with_trace", |b| {
        b.iter(|| {
            let mut ctrl = TrackingController::new(TrackingGains::from(GAINS)).expect("finite gains");
            simulate(&robot, &mut ctrl, black_box(&Circle::paper()), &config).expect("valid set-up")
        });
    });
    c.bench_function("tracking/simulate_circle_kanayama_with_trace", |b| {
        b.iter(|| {
            let mut ctrl = Kanayama::new(KanayamaGains::default()).expect("valid gains");
            simulate(&robot, &mut ctrl, black_box(&Circle::paper()), &config).expect("valid set-up")
        });
    });
}

/// 30 gain vectors around `base`, each scaled by 0.9 to 1.1 (all stable).
fn population(base: &[f64]) -> Vec<f64> {
    (0..30)
        .flat_map(|i| base.iter().map(move |g| g * (0.9 + 0.2 * f64::from(i) / 29.0)))
        .collect()
}

fn batches(c: &mut Criterion) {
    let robot = DiffDrive::default().with_max_wheel_speed(40.0).expect("valid limit");
    let config = SimConfig::default();
    let mut g = c.benchmark_group("tracking/batch30");
    g.throughput(Throughput::Elements(30));
    let pid_rows = population(&GAINS);
    let kanayama_rows = population(&[2.0, 25.0, 10.0]);
    let mut out = vec![0.0; 30];
    let circle = TrackingCost::new(robot, &Circle::paper(), &config).expect("valid set-up");
    g.bench_function("circle", |b| {
        b.iter(|| circle.evaluate_batch(black_box(&pid_rows), &mut out))
    });
    g.bench_function("circle_scalar_reference", |b| {
        b.iter(|| {
            for (row, o) in pid_rows.chunks_exact(6).zip(out.iter_mut()) {
                *o = circle.evaluate_reference(black_box(row));
            }
        });
    });
    let infinity = TrackingCost::new(robot, &Infinity::paper(), &config).expect("valid set-up");
    g.bench_function("infinity", |b| {
        b.iter(|| infinity.evaluate_batch(black_box(&pid_rows), &mut out))
    });
    let kanayama = KanayamaCost::new(robot, &Circle::paper(), &config).expect("valid set-up");
    g.bench_function("kanayama_circle", |b| {
        b.iter(|| kanayama.evaluate_batch(black_box(&kanayama_rows), &mut out));
    });
    g.finish();

    let mut g = c.benchmark_group("tracking/optimize");
    g.sample_size(10);
    let bounds = Bounds::uniform(6, 0.0, 100.0).expect("valid bounds");
    g.bench_function("hbpo_circle_30x100", |b| {
        b.iter(|| {
            Hbpo::default()
                .minimize(&circle, &bounds, &Budget::PAPER, &mut ChaCha8Rng::seed_from_u64(7))
                .expect("valid run")
        });
    });
    // The same run with each population split over the cores (one rayon
    // task per 16-lane pass: 16 + 14 rows), the same bits as the serial run.
    g.bench_function("hbpo_circle_30x100_parallel", |b| {
        b.iter(|| {
            Hbpo::default()
                .with_parallel(true)
                .minimize(&circle, &bounds, &Budget::PAPER, &mut ChaCha8Rng::seed_from_u64(7))
                .expect("valid run")
        });
    });
    // The same run through a `Memo`, as the experiments run it: repeated
    // points (candidates clamped onto the same corner) are answered from
    // memory and the new ones go to the kernel, the same bits again. A
    // fresh memo per iteration, so nothing carries over between samples.
    g.bench_function("hbpo_circle_30x100_memo", |b| {
        b.iter(|| {
            Hbpo::default()
                .minimize(
                    &Memo::new(circle.clone()),
                    &bounds,
                    &Budget::PAPER,
                    &mut ChaCha8Rng::seed_from_u64(7),
                )
                .expect("valid run")
        });
    });
    g.finish();
}

fn continuous(c: &mut Criterion) {
    let robot = DiffDrive::default().with_max_wheel_speed(40.0).expect("valid limit");
    let sim = SimConfig::default();
    // Gains that track the circle from the origin (ISE about 2; `GAINS`
    // runs away from it, ISE about 8,000, a much harder problem).
    let tracking = [2.0, 0.1, 0.05, 5.0, 0.05, 0.05];
    let pid = TrackingController::new(TrackingGains::from(tracking)).expect("finite gains");
    let mut g = c.benchmark_group("tracking/continuous");
    let setups = [
        ("circle_ode45", ContinuousConfig::default()),
        (
            "circle_ode45_ideal_derivative",
            ContinuousConfig::default()
                .with_derivative(Derivative::Ideal)
                .expect("valid"),
        ),
        (
            "circle_tight",
            ContinuousConfig::default().with_ode(ddmr::pid_control::ode::OdeOptions::tight()),
        ),
    ];
    for (name, config) in setups {
        g.bench_function(name, |b| {
            b.iter(|| simulate_continuous(&robot, &pid, black_box(&Circle::paper()), &sim, &config).expect("runs"));
        });
    }
    g.finish();
}

criterion_group!(benches, costs, batches, continuous);
criterion_main!(benches);
