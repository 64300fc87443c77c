//! The registry lists exactly the paper's six optimizers, each under a
//! unique name that is also the name it reports, and every registered
//! optimizer runs on a sphere and stays within the bounds.

use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};

use ddmr_metaheuristics::{Bounds, Budget, Progress, by_name, paper_optimizers, registry};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn the_registry_lists_the_six_paper_algorithms_under_unique_names() {
    let names: Vec<&str> = registry().iter().map(|e| e.name).collect();
    assert_eq!(names, ["PSO", "FPA", "CSA", "SSA", "BWOA", "HBPO"]);
    let unique: HashSet<&str> = names.iter().copied().collect();
    assert_eq!(unique.len(), names.len(), "duplicate names in {names:?}");
    for entry in registry() {
        assert_eq!(entry.optimizer().name(), entry.name);
        assert!(!entry.summary.is_empty(), "{}", entry.name);
        let found = by_name(entry.name).expect("registered name is found");
        assert_eq!(found.name, entry.name);
    }
    let built: Vec<&str> = paper_optimizers().iter().map(|o| o.name()).collect();
    assert_eq!(built, names);
    assert!(by_name("hbpo").is_none(), "lookup is case-sensitive");
    assert!(by_name("").is_none());
    assert!(by_name("GA").is_none());
}

#[test]
fn every_registered_optimizer_minimises_a_sphere_within_the_bounds() {
    // A box that does not contain the origin's neighbourhood symmetrically.
    let bounds = Bounds::new(vec![-3.0, -1.0, 0.5], vec![5.0, 2.0, 4.0]).expect("valid");
    let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    let budget = Budget::new(12, 40).expect("valid");
    for entry in registry() {
        let optimizer = entry.optimizer();
        let evaluated_outside = AtomicUsize::new(0);
        let mut outside = 0usize;
        let mut observed = 0usize;
        let result = optimizer
            .minimize_observed(
                &|x: &[f64]| {
                    if !bounds.contains(x) {
                        evaluated_outside.fetch_add(1, Ordering::Relaxed);
                    }
                    sphere(x)
                },
                &bounds,
                &budget,
                &mut ChaCha8Rng::seed_from_u64(21),
                &mut |p: &Progress<'_>| {
                    observed += 1;
                    if !bounds.contains(p.best_position) {
                        outside += 1;
                    }
                    assert_eq!(p.algorithm, entry.name);
                },
            )
            .unwrap_or_else(|e| panic!("{}: {e}", entry.name));
        assert_eq!(
            evaluated_outside.into_inner(),
            0,
            "{}: evaluated outside the box",
            entry.name
        );
        assert_eq!(outside, 0, "{}: best position left the box", entry.name);
        assert_eq!(observed, 41, "{}", entry.name);
        assert!(bounds.contains(&result.best_position), "{}", entry.name);
        assert_eq!(result.evaluations, budget.full_evaluations(), "{}", entry.name);
        // The optimum of the sphere over this box is 0.5^2 at (0, 0, 0.5).
        assert!(result.best_value >= 0.25, "{}: {}", entry.name, result.best_value);
        let initial = result.history[0].best_value;
        assert!(result.best_value <= initial, "{}", entry.name);
        assert!(result.best_value < 3.0, "{}: {}", entry.name, result.best_value);
    }
}
