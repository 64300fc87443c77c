//! Population-level evaluation: every optimizer hands each iteration to
//! `Objective::evaluate_batch` in one call, and an objective that overrides
//! it (here: evaluating the rows in reverse order, as a vectorised cost may
//! reorder its work) gets runs bit-identical to the per-point default.

use std::sync::Mutex;

use ddmr_metaheuristics::{Batch, Budget, Objective, OptimizationResult, Optimizer, TestFunction, registry};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Rastrigin with a batch override that records every batch's size.
struct Recording {
    f: TestFunction,
    sizes: Mutex<Vec<usize>>,
}

impl Objective for Recording {
    fn evaluate(&self, x: &[f64]) -> f64 {
        self.f.evaluate(x)
    }

    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        self.sizes.lock().expect("not poisoned").push(batch.len());
        assert_eq!(out.len(), batch.len(), "the engine passes one slot per point");
        for i in (0..batch.len()).rev() {
            out[i] = self.f.evaluate(batch.row(i).expect("row exists"));
        }
    }
}

fn same(a: &OptimizationResult, b: &OptimizationResult) -> bool {
    a.best_position == b.best_position
        && a.best_value.to_bits() == b.best_value.to_bits()
        && a.history == b.history
        && a.evaluations == b.evaluations
        && a.stop_reason == b.stop_reason
}

#[test]
fn an_overriding_objective_gets_the_same_runs_in_whole_batches() {
    let f = TestFunction::Rastrigin;
    let bounds = f.bounds(5).expect("valid");
    // An evaluation limit that ends mid-iteration: the last batch is partial.
    let budget = Budget::new(12, 30)
        .expect("valid")
        .with_max_evaluations(200)
        .expect("valid");
    for entry in registry() {
        let optimizer = entry.optimizer();
        for seed in 0..3 {
            let plain = optimizer
                .minimize(
                    &|x: &[f64]| f.evaluate(x),
                    &bounds,
                    &budget,
                    &mut ChaCha8Rng::seed_from_u64(seed),
                )
                .expect("valid run");
            let recording = Recording {
                f,
                sizes: Mutex::new(Vec::new()),
            };
            let batched = optimizer
                .minimize(&recording, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
                .expect("valid run");
            assert!(same(&plain, &batched), "{} seed {seed}", entry.name);
            let sizes = recording.sizes.into_inner().expect("not poisoned");
            // Every evaluation went through a batch, one call per iteration at most.
            assert_eq!(sizes.iter().sum::<usize>(), batched.evaluations, "{}", entry.name);
            assert_eq!(sizes[0], 12, "{}: the initial population is one batch", entry.name);
            assert!(
                sizes.iter().all(|&s| (1..=12).contains(&s)),
                "{}: {sizes:?}",
                entry.name
            );
            assert!(sizes.len() <= batched.history.len(), "{}", entry.name);
        }
    }
}

#[test]
fn a_batch_override_sees_the_parallel_request() {
    struct Flag(Mutex<Vec<bool>>);
    impl Objective for Flag {
        fn evaluate(&self, x: &[f64]) -> f64 {
            x.iter().sum()
        }
        fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
            self.0.lock().expect("not poisoned").push(batch.parallel());
            ddmr_metaheuristics::evaluate_each(self, batch, out);
        }
    }
    let bounds = ddmr_metaheuristics::Bounds::uniform(2, -1.0, 1.0).expect("valid");
    let budget = Budget::new(5, 3).expect("valid");
    for parallel in [false, true] {
        let flag = Flag(Mutex::new(Vec::new()));
        ddmr_metaheuristics::Pso::default()
            .with_parallel(parallel)
            .minimize(&flag, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))
            .expect("valid run");
        let seen = flag.0.into_inner().expect("not poisoned");
        assert_eq!(seen.len(), 4);
        assert!(seen.iter().all(|&p| p == parallel));
    }
}

/// A `Memo` answers repeated points from memory; for a deterministic
/// objective every optimizer's run is the same, bit for bit, with or
/// without it, and with a memo shared by earlier runs. The optimum lies
/// outside the bounds, so candidates pile onto the clamped corner and
/// repeat.
#[test]
fn a_memo_gives_every_optimizer_the_same_runs() {
    use ddmr_metaheuristics::Memo;
    let beyond = |x: &[f64]| x.iter().map(|v| (v - 10.0) * (v - 10.0)).sum::<f64>();
    let bounds = ddmr_metaheuristics::Bounds::uniform(4, -5.0, 5.0).expect("valid");
    let budget = Budget::new(10, 40).expect("valid");
    let shared = Memo::new(beyond);
    let (mut repeats, mut own_misses) = (0, 0);
    for entry in registry() {
        let optimizer = entry.optimizer();
        for seed in 0..3 {
            let plain = optimizer
                .minimize(&beyond, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
                .expect("valid run");
            let own = Memo::new(beyond);
            let memoised = optimizer
                .minimize(&own, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
                .expect("valid run");
            assert!(same(&plain, &memoised), "{} seed {seed}", entry.name);
            assert_eq!(own.hits() + own.misses(), plain.evaluations as u64, "{}", entry.name);
            repeats += own.hits();
            own_misses += own.misses();
            let reused = optimizer
                .minimize(&shared, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
                .expect("valid run");
            assert!(same(&plain, &reused), "{} seed {seed}, shared memo", entry.name);
        }
    }
    assert!(repeats > 0, "the clamped corner repeats");
    // Runs that share a memo reuse each other's points (the corner, at
    // least): fewer evaluations than the runs with a memo each.
    assert!(shared.misses() < own_misses, "{} of {own_misses}", shared.misses());
}
