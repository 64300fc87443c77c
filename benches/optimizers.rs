//! Criterion benchmarks of the metaheuristics: the overhead per objective
//! evaluation of each optimizer on the 6-D sphere with the paper's budget
//! (30 agents x 100 iterations = 3,030 evaluations, serial evaluation). The
//! throughput criterion prints is per evaluation and includes the sphere
//! itself (a few ns).
//!
//! Two groups: `optim/...` measures wall-clock time as usual; `optim_cpu/...`
//! measures the benchmark thread's CPU time (Linux: `/proc/thread-self/schedstat`),
//! which excludes the time the thread waits for a core on a shared, loaded
//! machine. The kernel updates that counter at scheduler ticks (every few
//! ms), so the CPU group uses flat sampling with few, long samples.
//!
//! One HBPO run of 30 x 100 on the pid-control tracking cost is in
//! `benches/tracking.rs` (`tracking/optimize`).

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use ddmr::metaheuristics::{Budget, TestFunction, functions::sphere, paper_optimizers};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn overhead_per_evaluation<M: Measurement>(c: &mut Criterion<M>, group: &str, flat: bool) {
    let bounds = TestFunction::Sphere.bounds(6).expect("valid bounds");
    let budget = Budget::new(30, 100).expect("valid budget");
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(budget.full_evaluations() as u64));
    if flat {
        g.sampling_mode(SamplingMode::Flat).sample_size(10);
    }
    for optimizer in paper_optimizers() {
        g.bench_function(optimizer.name(), |b| {
            let mut seed = 0u64;
            b.iter(|| {
                seed += 1;
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let r = optimizer
                    .minimize(&|x: &[f64]| sphere(black_box(x)), &bounds, &budget, &mut rng)
                    .expect("valid run");
                black_box(r.best_value)
            });
        });
    }
    g.finish();
}

fn wall(c: &mut Criterion) {
    overhead_per_evaluation(c, "optim/sphere6_30x100", false);
}

fn cpu(c: &mut Criterion<ThreadCpuTime>) {
    overhead_per_evaluation(c, "optim_cpu/sphere6_30x100", true);
}

/// CPU time of the calling thread in nanoseconds (0 where `/proc` is not available).
fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(0)
}

/// Criterion measurement of the benchmark thread's CPU time.
#[derive(Default)]
struct ThreadCpuTime;

static WALL: WallTime = WallTime;

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = Duration;

    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> Duration {
        Duration::from_nanos(thread_cpu_ns().saturating_sub(start))
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, value: &Duration) -> f64 {
        value.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        WALL.formatter()
    }
}

criterion_group!(benches, wall);
criterion_group! {
    name = cpu_benches;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = cpu
}
criterion_main!(benches, cpu_benches);
