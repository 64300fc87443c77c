//! The registry lists exactly the paper's six optimizers, each under a
//! unique name that is also the name it reports, and every registered
//! optimizer runs on a sphere and stays within the bounds.

use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};

use ddmr_metaheuristics::{
    BoundaryHandling, Bounds, Budget, Bwoa, Csa, Fpa, Hbpo, Optimizer, Progress, Pso, RunOptions, Ssa, by_name,
    paper_optimizers, registry,
};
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

/// The optimizer built by hand with `options`, for each registered name.
fn by_hand(name: &str, options: RunOptions) -> Box<dyn Optimizer> {
    let (b, p) = (options.boundary(), options.parallel());
    match name {
        "PSO" => Box::new(Pso::default().with_boundary(b).with_parallel(p)),
        "FPA" => Box::new(Fpa::default().with_boundary(b).with_parallel(p)),
        "CSA" => Box::new(Csa::default().with_boundary(b).with_parallel(p)),
        "SSA" => Box::new(Ssa::default().with_boundary(b).with_parallel(p)),
        "BWOA" => Box::new(Bwoa::default().with_boundary(b).with_parallel(p)),
        "HBPO" => Box::new(Hbpo::default().with_boundary(b).with_parallel(p)),
        other => panic!("no hand-built {other}"),
    }
}

#[test]
fn an_entry_built_with_run_options_is_the_optimizer_with_those_options() {
    // A sphere centred near a corner, so candidates leave the box and the
    // boundary handling shapes the run.
    let objective = |x: &[f64]| x.iter().map(|v| (v - 0.95) * (v - 0.95)).sum::<f64>();
    let bounds = Bounds::uniform(3, -1.0, 1.0).expect("valid bounds");
    let budget = Budget::new(12, 15).expect("valid budget");
    let run = |o: &dyn Optimizer| {
        let r = o
            .minimize(&objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(4))
            .expect("runs");
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        (bits(&r.convergence()), bits(&r.best_position), r.evaluations)
    };
    for entry in registry() {
        for boundary in [BoundaryHandling::Reflect, BoundaryHandling::Reinitialize] {
            let options = RunOptions::new().with_boundary(boundary).with_parallel(true);
            let from_registry = run(entry.optimizer_with(options).as_ref());
            let name = entry.name;
            assert_eq!(
                from_registry,
                run(by_hand(name, options).as_ref()),
                "{name} {boundary:?}"
            );
        }
        let default = run(entry.optimizer_with(RunOptions::default()).as_ref());
        assert_eq!(default, run(entry.optimizer().as_ref()), "{}", entry.name);
        // The options are used: reflecting instead of clamping changes the run.
        let reflect = RunOptions::new().with_boundary(BoundaryHandling::Reflect);
        assert_ne!(default, run(entry.optimizer_with(reflect).as_ref()), "{}", entry.name);
    }
}
