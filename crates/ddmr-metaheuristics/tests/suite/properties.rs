//! Invariants of every optimizer over random boxes, seeds and boundary modes.

use crate::strategies;

use std::sync::atomic::{AtomicUsize, Ordering};

use ddmr_metaheuristics::{Budget, Csa, Optimizer, StopReason};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::{boundary, bounds, optimizer, pushing_objective};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Every evaluated point and the returned best lie inside the box; a full
    /// run spends exactly population * (iterations + 1) evaluations; the
    /// history is non-increasing and ends at the best value.
    #[test]
    fn runs_stay_inside_the_bounds(
        b in bounds(),
        mode in boundary(),
        kind in 0usize..6,
        seed in any::<u64>(),
        centre in -1e4f64..1e4,
    ) {
        let outside = AtomicUsize::new(0);
        let calls = AtomicUsize::new(0);
        let f = pushing_objective(centre);
        let objective = |x: &[f64]| {
            calls.fetch_add(1, Ordering::Relaxed);
            if !b.contains(x) {
                outside.fetch_add(1, Ordering::Relaxed);
            }
            f(x)
        };
        let budget = Budget::new(8, 12).expect("valid");
        let opt = optimizer(kind, mode, false);
        let r = opt.minimize(&objective, &b, &budget, &mut ChaCha8Rng::seed_from_u64(seed)).expect("valid run");
        prop_assert_eq!(outside.load(Ordering::Relaxed), 0, "{} evaluated outside the box", opt.name());
        prop_assert!(b.contains(&r.best_position), "{} best {:?}", opt.name(), r.best_position);
        prop_assert_eq!(r.evaluations, 8 * 13);
        prop_assert_eq!(calls.load(Ordering::Relaxed), 8 * 13);
        prop_assert_eq!(r.stop_reason, StopReason::Iterations);
        prop_assert_eq!(r.history.len(), 13);
        for (k, h) in r.history.iter().enumerate() {
            prop_assert_eq!(h.iteration, k);
            prop_assert_eq!(h.evaluations, 8 * (k + 1));
        }
        prop_assert!(r.history.windows(2).all(|w| w[1].best_value <= w[0].best_value));
        prop_assert_eq!(r.history.last().map(|h| h.best_value), Some(r.best_value));
        prop_assert_eq!(objective(&r.best_position), r.best_value);
    }

    /// CSA with Askarzadeh's rejection rule never evaluates outside the box
    /// and never spends more than the budget.
    #[test]
    fn csa_rejection_stays_inside_the_bounds(b in bounds(), seed in any::<u64>(), centre in -1e4f64..1e4) {
        let outside = AtomicUsize::new(0);
        let f = pushing_objective(centre);
        let objective = |x: &[f64]| {
            if !b.contains(x) {
                outside.fetch_add(1, Ordering::Relaxed);
            }
            f(x)
        };
        let budget = Budget::new(8, 12).expect("valid");
        let csa = Csa::default().with_reject_infeasible(true);
        let r = csa.minimize(&objective, &b, &budget, &mut ChaCha8Rng::seed_from_u64(seed)).expect("valid run");
        prop_assert_eq!(outside.load(Ordering::Relaxed), 0);
        prop_assert!(b.contains(&r.best_position));
        prop_assert!(r.evaluations <= 8 * 13 && r.evaluations >= 8);
    }

    /// An evaluation limit that is not a multiple of the population is met exactly.
    #[test]
    fn evaluation_limit_is_met_exactly(kind in 0usize..6, seed in any::<u64>(), limit in 10usize..120) {
        let b = ddmr_metaheuristics::TestFunction::Sphere.bounds(3).expect("valid");
        let budget = Budget::new(10, 50).expect("valid").with_max_evaluations(limit).expect("valid");
        let calls = AtomicUsize::new(0);
        let objective = |x: &[f64]| {
            calls.fetch_add(1, Ordering::Relaxed);
            ddmr_metaheuristics::functions::sphere(x)
        };
        let r = optimizer(kind, ddmr_metaheuristics::BoundaryHandling::Clamp, false)
            .minimize(&objective, &b, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
            .expect("valid run");
        prop_assert_eq!(r.evaluations, limit);
        prop_assert_eq!(calls.load(Ordering::Relaxed), limit);
        prop_assert_eq!(r.stop_reason, StopReason::MaxEvaluations);
        prop_assert!(r.best_value.is_finite());
    }
}
