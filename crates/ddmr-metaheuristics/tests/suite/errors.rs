//! Bad input gives a typed error whose message names the problem; bad
//! objective values never panic.

use crate::strategies;

use ddmr_metaheuristics::{
    Bounds, Budget, Bwoa, Csa, Fpa, Hbpo, MannWhitneyMethod, OptimizeError, Optimizer, Pso, Ssa, StatsError,
    StopReason, Summary, TestFunction, mann_whitney_u, mann_whitney_u_with,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::all_optimizers;

#[test]
fn invalid_bounds_are_rejected_with_the_dimension_named() {
    let e = Bounds::new(vec![0.0, 5.0], vec![1.0, 5.0]).unwrap_err();
    assert_eq!(
        e,
        OptimizeError::EmptyInterval {
            dimension: 1,
            lower: 5.0,
            upper: 5.0
        }
    );
    assert!(
        e.to_string().contains("dimension 1") && e.to_string().contains("[5, 5]"),
        "{e}"
    );
    let e = Bounds::new(vec![2.0], vec![1.0]).unwrap_err();
    assert!(matches!(e, OptimizeError::EmptyInterval { dimension: 0, .. }), "{e}");
    let e = Bounds::new(vec![0.0, f64::NAN], vec![1.0, 1.0]).unwrap_err();
    assert!(matches!(e, OptimizeError::NonFiniteBound { dimension: 1, .. }), "{e}");
    assert!(e.to_string().contains("finite"), "{e}");
    let e = Bounds::new(vec![f64::NEG_INFINITY], vec![1.0]).unwrap_err();
    assert!(matches!(e, OptimizeError::NonFiniteBound { dimension: 0, .. }));
    // Finite bounds whose width overflows.
    let e = Bounds::new(vec![-f64::MAX], vec![f64::MAX]).unwrap_err();
    assert!(matches!(e, OptimizeError::NonFiniteBound { dimension: 0, .. }));
    let e = Bounds::new(vec![0.0], vec![1.0, 2.0]).unwrap_err();
    assert_eq!(e, OptimizeError::BoundsLengthMismatch { lower: 1, upper: 2 });
    assert!(e.to_string().contains("1 lower bounds but 2 upper"), "{e}");
    let e = Bounds::new(vec![], vec![]).unwrap_err();
    assert_eq!(e, OptimizeError::EmptyBounds);
    assert!(TestFunction::Sphere.bounds(0).is_err());
}

#[test]
fn invalid_budgets_are_rejected() {
    let e = Budget::new(0, 100).unwrap_err();
    assert_eq!(e, OptimizeError::ZeroPopulation);
    assert!(e.to_string().contains("population size"), "{e}");
    let e = Budget::new(30, 0).unwrap_err();
    assert_eq!(e, OptimizeError::ZeroIterations);
    assert!(e.to_string().contains("iterations"), "{e}");
    let e = Budget::new(30, 10)
        .and_then(|b| b.with_max_evaluations(29))
        .unwrap_err();
    assert_eq!(
        e,
        OptimizeError::MaxEvaluationsBelowPopulation {
            max_evaluations: 29,
            population: 30
        }
    );
    assert!(e.to_string().contains("29") && e.to_string().contains("30"), "{e}");
    assert_eq!(
        Budget::new(3, 3).and_then(|b| b.with_target(f64::NAN)).unwrap_err(),
        OptimizeError::NanTarget
    );
    assert_eq!(
        Budget::new(3, 3).and_then(|b| b.with_stall_limit(0)).unwrap_err(),
        OptimizeError::ZeroStallLimit
    );
}

#[test]
fn populations_too_small_for_an_algorithm_are_rejected() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).expect("valid");
    let one = Budget::new(1, 5).expect("valid");
    let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    // Eq. 20 needs r1 != i and eq. 22 r1 != r2; FPA's local step two distinct flowers.
    for opt in [&Bwoa::default() as &dyn Optimizer, &Fpa::default(), &Hbpo::default()] {
        let e = opt.minimize(&sphere, &bounds, &one, &mut rng).unwrap_err();
        assert!(
            matches!(
                e,
                OptimizeError::PopulationTooSmall {
                    minimum: 2,
                    population: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains(opt.name()), "{e}");
    }
    // PSO, CSA, SSA and an all-PSO HBPO run with a single agent.
    let pso_only = Hbpo::default().with_bwoa_share(0.0).expect("valid");
    for opt in [
        &Pso::default() as &dyn Optimizer,
        &Csa::default(),
        &Ssa::default(),
        &pso_only,
    ] {
        let r = opt
            .minimize(&sphere, &bounds, &one, &mut rng)
            .expect("one agent is enough");
        assert_eq!(r.evaluations, 6);
    }
}

#[test]
fn invalid_parameters_are_rejected_with_their_names() {
    let checks: Vec<(Result<(), OptimizeError>, &str)> = vec![
        (Pso::default().with_inertia(f64::NAN).map(|_| ()), "inertia"),
        (Pso::default().with_cognitive(-1.0).map(|_| ()), "c1"),
        (Pso::default().with_social(f64::INFINITY).map(|_| ()), "c2"),
        (Pso::default().with_velocity_clamp(0.0).map(|_| ()), "velocity_clamp"),
        (
            Pso::default().with_initial_velocity(-0.1).map(|_| ()),
            "initial_velocity",
        ),
        (
            Fpa::default().with_switch_probability(1.5).map(|_| ()),
            "switch_probability",
        ),
        (Fpa::default().with_step_scale(0.0).map(|_| ()), "step_scale"),
        (Fpa::default().with_levy_index(2.0).map(|_| ()), "levy_index"),
        (
            Csa::default().with_awareness_probability(-0.2).map(|_| ()),
            "awareness_probability",
        ),
        (Csa::default().with_flight_length(f64::NAN).map(|_| ()), "flight_length"),
        (Ssa::default().with_leaders(0).map(|_| ()), "leaders"),
        (Hbpo::default().with_bwoa_share(1.01).map(|_| ()), "bwoa_share"),
    ];
    for (r, name) in checks {
        let e = r.unwrap_err();
        assert!(matches!(&e, OptimizeError::Param(p) if p.name == name), "{e}");
        assert!(e.to_string().contains(name), "{e}");
    }
    // Valid edge values are accepted.
    assert!(Fpa::default().with_switch_probability(0.0).is_ok());
    assert!(Csa::default().with_awareness_probability(1.0).is_ok());
    assert!(Ssa::default().with_leaders(1000).is_ok());
}

#[test]
fn nan_and_infinite_objectives_never_panic() {
    let bounds = Bounds::uniform(3, -2.0, 2.0).expect("valid");
    let budget = Budget::new(10, 20).expect("valid");
    let always_nan = |_: &[f64]| f64::NAN;
    // NaN in half of the box: counted as +inf, so the best lies in the other half.
    let half_nan = |x: &[f64]| {
        if x[0] < 0.0 {
            f64::NAN
        } else {
            x.iter().map(|v| v * v).sum::<f64>()
        }
    };
    let neg_inf = |x: &[f64]| if x[0] > 1.9 { f64::NEG_INFINITY } else { 1.0 };
    for opt in all_optimizers() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        // Nothing finite in the initial population: a typed error, not a meaningless result.
        let e = opt.minimize(&always_nan, &bounds, &budget, &mut rng).unwrap_err();
        assert_eq!(e, OptimizeError::AllNonFinite { evaluations: 10 }, "{}", opt.name());
        let r = opt.minimize(&half_nan, &bounds, &budget, &mut rng).expect("runs");
        assert!(
            r.best_value.is_finite() && r.best_position[0] >= 0.0,
            "{}: {r:?}",
            opt.name()
        );
        let r = opt.minimize(&neg_inf, &bounds, &budget, &mut rng).expect("runs");
        assert!(bounds.contains(&r.best_position), "{}", opt.name());
    }
}

#[test]
fn target_and_stall_limit_stop_the_run() {
    let f = TestFunction::Sphere;
    let bounds = f.bounds(2).expect("valid");
    let flat = |_: &[f64]| 1.0;
    for opt in all_optimizers() {
        let budget = Budget::new(10, 500).expect("valid").with_target(1.0).expect("valid");
        let r = opt
            .minimize(
                &|x: &[f64]| f.evaluate(x),
                &bounds,
                &budget,
                &mut ChaCha8Rng::seed_from_u64(1),
            )
            .expect("runs");
        assert_eq!(r.stop_reason, StopReason::Target, "{}", opt.name());
        assert!(r.best_value <= 1.0 && r.iterations() < 500);
        // The objective is flat: nothing improves after the initial population.
        let budget = Budget::new(10, 500).expect("valid").with_stall_limit(7).expect("valid");
        let r = opt
            .minimize(&flat, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))
            .expect("runs");
        assert_eq!(r.stop_reason, StopReason::Stall, "{}", opt.name());
        assert_eq!(r.iterations(), 7, "{}", opt.name());
        assert_eq!(r.evaluations, 80);
    }
}

#[test]
fn statistics_reject_bad_samples() {
    assert_eq!(
        Summary::of(&[]).unwrap_err(),
        StatsError::EmptySample { sample: "sample" }
    );
    let e = Summary::of(&[1.0, f64::NAN]).unwrap_err();
    assert_eq!(
        e,
        StatsError::NanValue {
            sample: "sample",
            index: 1
        }
    );
    assert!(e.to_string().contains("index 1"), "{e}");
    assert_eq!(
        mann_whitney_u(&[], &[1.0]).unwrap_err(),
        StatsError::EmptySample { sample: "a" }
    );
    assert_eq!(
        mann_whitney_u(&[1.0], &[f64::NAN]).unwrap_err(),
        StatsError::NanValue { sample: "b", index: 0 }
    );
    let e = mann_whitney_u_with(&[1.0, 2.0], &[2.0, 3.0], MannWhitneyMethod::Exact).unwrap_err();
    assert_eq!(e, StatsError::ExactWithTies { ties: 2 });
}
