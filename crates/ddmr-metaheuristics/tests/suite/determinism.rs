//! Reproducibility: same seed, same run; serial and parallel evaluation agree
//! bit for bit; HBPO at its extreme splits is exactly BWOA or PSO.

use crate::strategies;

use ddmr_metaheuristics::{
    BoundaryHandling, Budget, Bwoa, Csa, Hbpo, OptimizationResult, Optimizer, Progress, Pso, TestFunction,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::{NAMES, optimizer};

fn run(opt: &dyn Optimizer, f: TestFunction, dim: usize, budget: &Budget, seed: u64) -> OptimizationResult {
    let bounds = f.bounds(dim).expect("valid");
    opt.minimize(
        &|x: &[f64]| f.evaluate(x),
        &bounds,
        budget,
        &mut ChaCha8Rng::seed_from_u64(seed),
    )
    .expect("valid run")
}

/// Everything but the wall time.
fn same(a: &OptimizationResult, b: &OptimizationResult) -> bool {
    a.best_position == b.best_position
        && a.best_value.to_bits() == b.best_value.to_bits()
        && a.history == b.history
        && a.evaluations == b.evaluations
        && a.stop_reason == b.stop_reason
}

#[test]
fn same_seed_same_run_and_other_seed_other_run() {
    let budget = Budget::new(20, 40).expect("valid");
    for (kind, name) in NAMES.iter().enumerate() {
        for mode in [
            BoundaryHandling::Clamp,
            BoundaryHandling::Reflect,
            BoundaryHandling::Reinitialize,
        ] {
            let opt = optimizer(kind, mode, false);
            let a = run(opt.as_ref(), TestFunction::Rastrigin, 4, &budget, 99);
            let b = run(opt.as_ref(), TestFunction::Rastrigin, 4, &budget, 99);
            let c = run(opt.as_ref(), TestFunction::Rastrigin, 4, &budget, 100);
            assert!(same(&a, &b), "{} {mode:?} not reproducible", name);
            assert!(
                a.best_position != c.best_position,
                "{} {mode:?}: seeds 99 and 100 agree",
                name
            );
        }
    }
}

#[test]
fn parallel_and_serial_evaluation_agree_bit_for_bit() {
    let budget = Budget::new(24, 30).expect("valid");
    for (kind, name) in NAMES.iter().enumerate() {
        for mode in [BoundaryHandling::Clamp, BoundaryHandling::Reinitialize] {
            let serial = run(
                optimizer(kind, mode, false).as_ref(),
                TestFunction::Ackley,
                5,
                &budget,
                7,
            );
            let parallel = run(
                optimizer(kind, mode, true).as_ref(),
                TestFunction::Ackley,
                5,
                &budget,
                7,
            );
            assert!(same(&serial, &parallel), "{} {mode:?}: parallel differs", name);
        }
    }
}

#[test]
fn csa_rejection_is_the_same_in_parallel() {
    let budget = Budget::new(24, 30).expect("valid");
    let csa = Csa::default().with_reject_infeasible(true);
    let serial = run(&csa, TestFunction::Schwefel226, 3, &budget, 5);
    let parallel = run(
        &csa.clone().with_parallel(true),
        TestFunction::Schwefel226,
        3,
        &budget,
        5,
    );
    assert!(same(&serial, &parallel));
    // Rejected moves are not evaluated.
    assert!(serial.evaluations < budget.full_evaluations(), "{}", serial.evaluations);
}

#[test]
fn hbpo_with_all_of_its_budget_in_bwoa_is_bwoa() {
    let budget = Budget::new(15, 60).expect("valid");
    let hbpo = Hbpo::default().with_bwoa_share(1.0).expect("valid");
    for seed in 0..5 {
        let a = run(&hbpo, TestFunction::Griewank, 3, &budget, seed);
        let b = run(&Bwoa::default(), TestFunction::Griewank, 3, &budget, seed);
        assert!(same(&a, &b), "seed {seed}");
    }
}

#[test]
fn hbpo_with_none_of_its_budget_in_bwoa_is_pso() {
    let budget = Budget::new(15, 60).expect("valid");
    let hbpo = Hbpo::default().with_bwoa_share(0.0).expect("valid");
    for seed in 0..5 {
        let a = run(&hbpo, TestFunction::Rosenbrock, 3, &budget, seed);
        let b = run(&Pso::default(), TestFunction::Rosenbrock, 3, &budget, seed);
        assert!(same(&a, &b), "seed {seed}");
    }
}

#[test]
fn hbpo_default_splits_the_budget_in_half_and_hands_over_to_pso() {
    let f = TestFunction::Sphere;
    let bounds = f.bounds(4).expect("valid");
    let budget = Budget::new(10, 41).expect("valid");
    let hbpo = Hbpo::default();
    assert_eq!(hbpo.bwoa_iterations(41), 21); // round(20.5) rounds half away from zero
    let mut phases = Vec::new();
    let r = hbpo
        .minimize_observed(
            &|x: &[f64]| f.evaluate(x),
            &bounds,
            &budget,
            &mut ChaCha8Rng::seed_from_u64(3),
            &mut |p: &Progress<'_>| phases.push((p.iteration, p.phase, p.evaluations)),
        )
        .expect("valid run");
    assert_eq!(phases.len(), 42);
    assert!(phases[..=21].iter().all(|p| p.1 == "BWOA"));
    assert!(phases[22..].iter().all(|p| p.1 == "PSO"));
    assert!(phases.iter().enumerate().all(|(k, p)| p.0 == k && p.2 == 10 * (k + 1)));
    // The same total as every other optimizer.
    assert_eq!(r.evaluations, budget.full_evaluations());
    // After the hand-over the first 21 iterations are BWOA's own run.
    let bwoa = run(&Bwoa::default(), f, 4, &Budget::new(10, 21).expect("valid"), 3);
    assert_eq!(&r.history[..22], &bwoa.history[..]);
}

#[test]
fn the_observer_sees_every_history_point() {
    let f = TestFunction::Rastrigin;
    let bounds = f.bounds(3).expect("valid");
    let budget = Budget::new(12, 25).expect("valid");
    for (kind, name) in NAMES.iter().enumerate() {
        let mut seen = Vec::new();
        let r = optimizer(kind, BoundaryHandling::Clamp, false)
            .minimize_observed(
                &|x: &[f64]| f.evaluate(x),
                &bounds,
                &budget,
                &mut ChaCha8Rng::seed_from_u64(2),
                &mut |p: &Progress<'_>| {
                    assert_eq!(p.algorithm, *name);
                    assert_eq!(p.iterations, 25);
                    assert_eq!(f.evaluate(p.best_position), p.best_value);
                    seen.push((p.iteration, p.evaluations, p.best_value));
                },
            )
            .expect("valid run");
        let history: Vec<_> = r
            .history
            .iter()
            .map(|h| (h.iteration, h.evaluations, h.best_value))
            .collect();
        assert_eq!(seen, history, "{name}");
    }
}
