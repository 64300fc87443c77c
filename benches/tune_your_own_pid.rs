//! Criterion benchmarks of `examples/tune_your_own_pid.rs`: one evaluation
//! of its user-written cost (the ISE of a 5 s unit step response of a
//! mass-spring-damper with a lagging actuator under PID, 500 steps) and one
//! PSO run of 30 x 60 on it (1,830 evaluations, serial evaluation).
//!
//! The plant and the cost are the example's own, from
//! `examples/support/spring_pid.rs`.
//!
//! Run with `cargo bench --bench tune_your_own_pid`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ddmr::metaheuristics::{Bounds, Budget, WithDim, by_name};
use ddmr::prelude::*;

#[path = "../examples/support/spring_pid.rs"]
mod spring_pid;
use spring_pid::{MassSpringDamper, step_response_ise};

const PLANT: MassSpringDamper = MassSpringDamper {
    mass: 1.0,
    damping: 0.5,
    stiffness: 2.0,
    actuator_lag: 0.2,
};

fn cost(c: &mut Criterion) {
    c.bench_function("tune_your_own_pid/cost_500_steps", |b| {
        b.iter(|| step_response_ise(&PLANT, black_box(&[10.0, 5.0, 3.0])))
    });
}

fn pso_run(c: &mut Criterion) {
    let cost = WithDim::new(3, |gains: &[f64]| step_response_ise(&PLANT, gains));
    let bounds = Bounds::new(vec![0.0, 0.0, 0.0], vec![100.0, 50.0, 20.0]).expect("valid bounds");
    let budget = Budget::new(30, 60).expect("valid budget");
    let pso = by_name("PSO").expect("PSO is registered").optimizer();
    let mut g = c.benchmark_group("tune_your_own_pid");
    g.sample_size(20);
    g.bench_function("pso_30x60", |b| {
        let mut seed = 0u64;
        b.iter(|| {
            seed += 1;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let r = pso.minimize(&cost, &bounds, &budget, &mut rng).expect("valid run");
            black_box(r.best_value)
        });
    });
    g.finish();
}

criterion_group!(benches, cost, pso_run);
criterion_main!(benches);
