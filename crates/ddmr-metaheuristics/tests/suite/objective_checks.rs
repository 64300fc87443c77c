//! The driver's checks on the objective: a stated dimension must match the
//! bounds (checked before any evaluation), and an initial population with no
//! finite value is an error.

use crate::strategies;

use std::sync::atomic::{AtomicUsize, Ordering};

use ddmr_metaheuristics::{Bounds, Budget, Objective, OptimizeError, WithDim};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::all_optimizers;

/// An objective of fixed dimension that counts its calls.
struct Counting {
    dim: usize,
    calls: AtomicUsize,
}

impl Objective for Counting {
    fn evaluate(&self, x: &[f64]) -> f64 {
        self.calls.fetch_add(1, Ordering::Relaxed);
        x.iter().map(|v| v * v).sum()
    }

    fn dim(&self) -> Option<usize> {
        Some(self.dim)
    }
}

#[test]
fn a_stated_dimension_other_than_the_bounds_is_rejected_before_any_evaluation() {
    let bounds = Bounds::uniform(5, -1.0, 1.0).expect("valid");
    let budget = Budget::new(10, 5).expect("valid");
    for opt in all_optimizers() {
        let objective = Counting {
            dim: 6,
            calls: AtomicUsize::new(0),
        };
        let e = opt
            .minimize(&objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))
            .unwrap_err();
        assert_eq!(
            e,
            OptimizeError::DimensionMismatch {
                objective: 6,
                bounds: 5
            },
            "{}",
            opt.name()
        );
        assert_eq!(objective.calls.load(Ordering::Relaxed), 0, "{}", opt.name());
        let msg = e.to_string();
        assert!(msg.contains('6') && msg.contains('5'), "{msg}");
    }
}

#[test]
fn a_matching_or_unstated_dimension_runs_and_gives_the_same_result() {
    let bounds = Bounds::uniform(3, -1.0, 1.0).expect("valid");
    let budget = Budget::new(10, 5).expect("valid");
    let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    for opt in all_optimizers() {
        let stated = WithDim::new(3, sphere);
        let a = opt
            .minimize(&stated, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(2))
            .expect("runs");
        let b = opt
            .minimize(&sphere, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(2))
            .expect("runs");
        assert_eq!(a.best_value.to_bits(), b.best_value.to_bits(), "{}", opt.name());
        assert_eq!(a.best_position, b.best_position, "{}", opt.name());
    }
}

#[test]
fn an_objective_that_is_never_finite_is_an_error() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).expect("valid");
    let budget = Budget::new(12, 5).expect("valid");
    let nan = |_: &[f64]| f64::NAN;
    let inf = |_: &[f64]| f64::INFINITY;
    let neg_inf = |_: &[f64]| f64::NEG_INFINITY;
    let objectives: [&dyn Objective; 3] = [&nan, &inf, &neg_inf];
    for opt in all_optimizers() {
        for objective in objectives {
            let e = opt
                .minimize(objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(3))
                .unwrap_err();
            assert_eq!(e, OptimizeError::AllNonFinite { evaluations: 12 }, "{}", opt.name());
            assert!(e.to_string().contains("12 evaluations"), "{e}");
        }
    }
}

#[test]
fn one_finite_value_in_the_initial_population_is_enough() {
    let bounds = Bounds::uniform(1, 0.0, 1.0).expect("valid");
    let budget = Budget::new(30, 3).expect("valid");
    // Finite on a tenth of the box: with 30 agents some land there for this seed.
    let sparse = |x: &[f64]| if x[0] < 0.1 { x[0] } else { f64::INFINITY };
    for opt in all_optimizers() {
        let r = opt
            .minimize(&sparse, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(4))
            .expect("runs");
        assert!(r.best_value.is_finite() && r.best_value < 0.1, "{}: {r:?}", opt.name());
    }
}
