//! Sizes at the limits: budgets far beyond what a run can reach, populations
//! too large to hold, bounds near the float range, Mann-Whitney samples too
//! large for the exact method. Nothing may panic, abort or hang, and no NaN
//! or infinite coordinate may reach the objective.

use crate::strategies;

use std::sync::atomic::{AtomicUsize, Ordering};

use ddmr_metaheuristics::{
    BoundaryHandling, Bounds, Budget, MANN_WHITNEY_EXACT_MAX, MannWhitneyMethod, OptimizeError, Optimizer, Pso,
    StatsError, mann_whitney_u_with,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::{all_optimizers, optimizer};

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// An evaluation limit of 100 with 10^12 iterations: the run stops after
/// 100 evaluations, so it must not reserve a history for 10^12 iterations
/// (24 TB; the allocation failure aborted the process).
#[test]
fn a_huge_iteration_count_with_an_evaluation_limit_runs() {
    let bounds = Bounds::uniform(2, -5.0, 5.0).expect("valid");
    for iterations in [1_000_000_000_000, usize::MAX] {
        let budget = Budget::new(10, iterations)
            .and_then(|b| b.with_max_evaluations(100))
            .expect("valid");
        for opt in all_optimizers() {
            let r = opt
                .minimize(&sphere, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))
                .expect("valid run");
            assert_eq!(r.evaluations, 100, "{}", opt.name());
            assert_eq!(r.history.len(), 10, "{}", opt.name());
        }
    }
}

/// A population of 2^40 (or usize::MAX) cannot be held: a typed error, no
/// abort on a 16 TB allocation, no overflow of population x dimension.
#[test]
fn a_population_too_large_to_hold_is_rejected() {
    let bounds = Bounds::uniform(2, -5.0, 5.0).expect("valid");
    for population in [1usize << 40, usize::MAX / 2 + 1, usize::MAX] {
        let r = Budget::new(population, 1)
            .and_then(|b| Pso::default().minimize(&sphere, &bounds, &b, &mut ChaCha8Rng::seed_from_u64(1)));
        assert!(r.is_err(), "population {population} accepted");
        let e = r.unwrap_err();
        assert_eq!(
            e,
            OptimizeError::PopulationTooLarge {
                population,
                dimension: 1,
                cap: Budget::MAX_POPULATION_VALUES
            }
        );
        assert!(e.to_string().contains(&population.to_string()), "{e}");
        assert!(e.to_string().contains("MAX_POPULATION_VALUES"), "{e}");
    }
    // At the cap in one dimension the budget is valid; the optimizer rejects
    // it for more dimensions (population x dimension over the cap), for
    // every optimizer, before allocating or evaluating anything.
    let population = Budget::MAX_POPULATION_VALUES;
    let budget = Budget::new(population, 1).expect("at the cap");
    let calls = AtomicUsize::new(0);
    let counted = |x: &[f64]| {
        calls.fetch_add(1, Ordering::Relaxed);
        sphere(x)
    };
    for opt in all_optimizers() {
        let e = opt
            .minimize(&counted, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))
            .unwrap_err();
        assert_eq!(
            e,
            OptimizeError::PopulationTooLarge {
                population,
                dimension: 2,
                cap: Budget::MAX_POPULATION_VALUES
            },
            "{}",
            opt.name()
        );
    }
    assert_eq!(calls.load(Ordering::Relaxed), 0);
}

/// The full evaluation count saturates instead of overflowing.
#[test]
fn full_evaluations_saturate() {
    let b = Budget::new(1 << 20, usize::MAX).expect("valid");
    assert_eq!(b.full_evaluations(), usize::MAX);
    let b = b.with_max_evaluations(usize::MAX).expect("valid");
    assert_eq!(b.full_evaluations(), usize::MAX);
    let b = Budget::new(1 << 20, usize::MAX / 2).expect("valid");
    assert_eq!(b.full_evaluations(), usize::MAX);
}

/// Bounds near the float range, where `2 (hi - lo)` overflows (a naive
/// reflection would hand NaN to the objective). Every coordinate the
/// objective sees must be finite and inside, in every boundary mode and
/// for every optimizer, also with a linear objective that pushes out of the box.
#[test]
fn bounds_near_the_float_range_give_finite_coordinates() {
    let boxes = [
        Bounds::uniform(3, -5e307, 5e307).expect("valid"),
        Bounds::uniform(3, -8.9e307, 8.9e307).expect("valid"),
        Bounds::uniform(3, 1e308, 1.7e308).expect("valid"),
        Bounds::uniform(3, -f64::MAX, -1e308).expect("valid"),
    ];
    for bounds in &boxes {
        for mode in [
            BoundaryHandling::Clamp,
            BoundaryHandling::Reflect,
            BoundaryHandling::Reinitialize,
        ] {
            for kind in 0..6 {
                for sign in [1.0, -1.0] {
                    let bad = AtomicUsize::new(0);
                    // Linear (a quarter of the sum keeps it finite): the minimum is at a corner.
                    let objective = |x: &[f64]| {
                        if !x.iter().all(|v| v.is_finite()) || !bounds.contains(x) {
                            bad.fetch_add(1, Ordering::Relaxed);
                        }
                        sign * x.iter().map(|v| v / 4.0).sum::<f64>()
                    };
                    let opt = optimizer(kind, mode, false);
                    let budget = Budget::new(8, 15).expect("valid");
                    let r = opt
                        .minimize(&objective, bounds, &budget, &mut ChaCha8Rng::seed_from_u64(kind as u64))
                        .expect("valid run");
                    assert_eq!(
                        bad.load(Ordering::Relaxed),
                        0,
                        "{} with {mode:?} on {:?} evaluated a non-finite or outside point",
                        opt.name(),
                        bounds.lower()
                    );
                    assert!(bounds.contains(&r.best_position));
                }
            }
        }
    }
}

/// Untied samples of `n` values each, interleaved so that U is mid-range.
fn untied(n: usize) -> (Vec<f64>, Vec<f64>) {
    let a = (0..n).map(|i| (2 * i) as f64).collect();
    let b = (0..n).map(|i| (2 * i + 1) as f64).collect();
    (a, b)
}

/// The exact Mann-Whitney method has a size limit (it took 2.5-3 s at
/// 1000 + 1000 values in release builds and did not finish at 20,000 + 20,000).
#[test]
fn the_exact_mann_whitney_method_has_a_size_limit() {
    let (a, b) = untied(400);
    let e = mann_whitney_u_with(&a, &b, MannWhitneyMethod::Exact).unwrap_err();
    assert_eq!(
        e,
        StatsError::ExactTooLarge {
            na: 400,
            nb: 400,
            cap: MANN_WHITNEY_EXACT_MAX
        }
    );
    assert!(
        e.to_string().contains("400 x 400") && e.to_string().contains("10000"),
        "{e}"
    );
    // Just beyond the limit, either way round, and far beyond it.
    let (a, b) = untied(101);
    assert!(mann_whitney_u_with(&a, &b[..100], MannWhitneyMethod::Exact).is_err());
    assert!(mann_whitney_u_with(&b[..100], &a, MannWhitneyMethod::Exact).is_err());
    let (a, b) = untied(20_000);
    assert!(matches!(
        mann_whitney_u_with(&a, &b, MannWhitneyMethod::Exact),
        Err(StatsError::ExactTooLarge { .. })
    ));
    // The other methods take any size.
    let t = mann_whitney_u_with(&a, &b, MannWhitneyMethod::Auto).expect("asymptotic");
    assert_eq!(t.method, MannWhitneyMethod::Asymptotic);
    // At the limit the exact method answers, and agrees with the normal
    // approximation to within its error at this size.
    let (a, b) = untied(100);
    let exact = mann_whitney_u_with(&a, &b, MannWhitneyMethod::Exact).expect("at the limit");
    let normal = mann_whitney_u_with(&a, &b, MannWhitneyMethod::Asymptotic).expect("valid");
    assert_eq!(exact.method, MannWhitneyMethod::Exact);
    assert!((exact.p_value - normal.p_value).abs() < 2e-3, "{exact:?} vs {normal:?}");
    let long: Vec<f64> = (0..10_000).map(|i| f64::from(i) + 0.5).collect();
    assert!(mann_whitney_u_with(&[3.0], &long, MannWhitneyMethod::Exact).is_ok());
    assert!(mann_whitney_u_with(&[3.0, 4.0], &long, MannWhitneyMethod::Exact).is_err());
}
