//! With the `serde` feature: every setting of the optimizers' parameter
//! structs and of `Budget` is a serialised field replayed through its
//! validating setter, an invalid value is rejected with the setter's error
//! naming it, and a configured optimizer survives JSON.
#![cfg(feature = "serde")]

use ddmr_metaheuristics::{BoundaryHandling, Budget, Bwoa, Csa, Fpa, Hbpo, OptimizeError, Pso, Ssa};
use ddmr_params::testing::{SettingCase, check_settings};
use proptest::prelude::*;
use serde_json::json;

/// The `options` case every optimizer shares.
fn options() -> SettingCase {
    ("options", json!({"boundary": "Reflect", "parallel": true}), None)
}

#[test]
fn every_optimizer_setting_has_a_field_and_a_replayed_setter() {
    let csa: Vec<SettingCase> = vec![
        (
            "awareness_probability",
            json!(0.5),
            Some((json!(1.5), "awareness_probability")),
        ),
        ("flight_length", json!(2.0), Some((json!(101.0), "flight_length"))),
        ("reject_infeasible", json!(true), None),
        options(),
    ];
    check_settings(Csa::SETTINGS, &Csa::default(), &csa);
    let fpa: Vec<SettingCase> = vec![
        (
            "switch_probability",
            json!(0.5),
            Some((json!(-0.1), "switch_probability")),
        ),
        ("step_scale", json!(1.0), Some((json!(0.0), "step_scale"))),
        ("levy_index", json!(1.2), Some((json!(2.0), "levy_index"))),
        options(),
    ];
    check_settings(Fpa::SETTINGS, &Fpa::default(), &fpa);
    let ssa: Vec<SettingCase> = vec![("leaders", json!(3), Some((json!(0), "leaders"))), options()];
    check_settings(Ssa::SETTINGS, &Ssa::default(), &ssa);
    let bwoa: Vec<SettingCase> = vec![("greedy", json!(false), None), options()];
    check_settings(Bwoa::SETTINGS, &Bwoa::default(), &bwoa);
    let pso: Vec<SettingCase> = vec![
        ("inertia", json!(0.7), Some((json!(2.0), "inertia"))),
        ("cognitive", json!(1.5), Some((json!(11.0), "c1"))),
        ("social", json!(1.5), Some((json!(-1.0), "c2"))),
        ("velocity_clamp", json!(0.5), Some((json!(0.0), "velocity_clamp"))),
        ("initial_velocity", json!(0.0), Some((json!(11.0), "initial_velocity"))),
        options(),
    ];
    check_settings(Pso::SETTINGS, &Pso::default(), &pso);
    let hbpo: Vec<SettingCase> = vec![
        ("bwoa", json!({"greedy": false}), None),
        (
            "pso",
            json!({"inertia": 0.7}),
            Some((json!({"inertia": 2.0}), "inertia")),
        ),
        ("bwoa_share", json!(0.25), Some((json!(1.5), "bwoa_share"))),
        options(),
    ];
    check_settings(Hbpo::SETTINGS, &Hbpo::default(), &hbpo);
}

#[test]
fn a_configured_optimizer_survives_json() -> Result<(), Box<dyn std::error::Error>> {
    let pso = Pso::default()
        .with_inertia(0.7)?
        .with_velocity_clamp(0.2)?
        .with_boundary(BoundaryHandling::Reinitialize);
    let hbpo = Hbpo::default()
        .with_pso(pso.clone())
        .with_bwoa_share(0.3)?
        .with_parallel(true);
    let json = serde_json::to_string(&hbpo)?;
    let back: Hbpo = serde_json::from_str(&json)?;
    assert_eq!(back, hbpo);
    assert_eq!((back.pso().inertia(), back.pso().velocity_clamp()), (0.7, Some(0.2)));
    assert!(back.parallel());
    assert_eq!(
        serde_json::to_string(&Pso::default())?,
        r#"{"inertia":0.4,"cognitive":2.0,"social":2.0,"velocity_clamp":null,"initial_velocity":0.1,"options":{"boundary":"Clamp","parallel":false}}"#
    );
    Ok(())
}

#[test]
fn every_budget_setting_has_a_field_and_a_replayed_setter() {
    // Budget's setters reject with their own `OptimizeError` variants (not
    // a `ParamError` naming the setting), checked below by their messages.
    let cases: Vec<SettingCase> = vec![
        ("population", json!(20), None),
        ("iterations", json!(50), None),
        ("max_evaluations", json!(400), None),
        ("target", json!(-0.25), None),
        ("stall_limit", json!(7), None),
    ];
    check_settings(Budget::SETTINGS, &Budget::default(), &cases);
    assert_eq!(Budget::default(), Budget::PAPER);
    let cap = Budget::MAX_POPULATION_VALUES;
    for (bad, expected) in [
        (json!({"population": 0}), OptimizeError::ZeroPopulation),
        (
            json!({"population": cap + 1}),
            OptimizeError::PopulationTooLarge {
                population: cap + 1,
                dimension: 1,
                cap,
            },
        ),
        (json!({"iterations": 0}), OptimizeError::ZeroIterations),
        (
            json!({"max_evaluations": 29}),
            OptimizeError::MaxEvaluationsBelowPopulation {
                max_evaluations: 29,
                population: 30,
            },
        ),
        (
            json!({"population": 10, "max_evaluations": 9}),
            OptimizeError::MaxEvaluationsBelowPopulation {
                max_evaluations: 9,
                population: 10,
            },
        ),
        (json!({"stall_limit": 0}), OptimizeError::ZeroStallLimit),
    ] {
        let err = serde_json::from_value::<Budget>(bad.clone()).expect_err("rejected");
        assert_eq!(err.to_string(), expected.to_string(), "{bad}");
    }
    // JSON has no NaN, so the NaN target is checked on the setter alone.
    assert_eq!(Budget::default().with_target(f64::NAN), Err(OptimizeError::NanTarget));
}

/// `Budget::new` and the setters in the order the serde mirror replays
/// them, each optional rule set only when present.
fn built(
    population: usize,
    iterations: usize,
    max_evaluations: Option<usize>,
    target: Option<f64>,
    stall_limit: Option<usize>,
) -> Result<Budget, OptimizeError> {
    let mut budget = Budget::new(population, iterations)?;
    if let Some(n) = max_evaluations {
        budget = budget.with_max_evaluations(n)?;
    }
    if let Some(t) = target {
        budget = budget.with_target(t)?;
    }
    if let Some(n) = stall_limit {
        budget = budget.with_stall_limit(n)?;
    }
    Ok(budget)
}

proptest! {
    /// A budget read from JSON is the one `Budget::new` and the setters
    /// build from the same fields, or fails with the same message; a valid
    /// one serialises back to the same fields.
    #[test]
    fn a_budget_reads_as_new_and_the_setters_build_it(
        population in 0usize..40,
        iterations in 0usize..4,
        max_evaluations in proptest::option::of(0usize..60),
        target in proptest::option::of(-10.0f64..10.0),
        stall_limit in proptest::option::of(0usize..4),
    ) {
        let json = json!({
            "population": population,
            "iterations": iterations,
            "max_evaluations": max_evaluations,
            "target": target,
            "stall_limit": stall_limit,
        });
        let read = serde_json::from_value::<Budget>(json.clone()).map_err(|e| e.to_string());
        let expected = built(population, iterations, max_evaluations, target, stall_limit);
        prop_assert_eq!(&read, &expected.clone().map_err(|e| e.to_string()));
        if let Ok(budget) = expected {
            prop_assert_eq!(serde_json::to_value(budget).expect("serialises"), json);
            prop_assert_eq!(
                (budget.population(), budget.iterations(), budget.max_evaluations(), budget.target(), budget.stall_limit()),
                (population, iterations, max_evaluations, target, stall_limit)
            );
        }
    }
}

#[test]
fn a_budget_missing_fields_takes_the_papers_values() -> Result<(), serde_json::Error> {
    assert_eq!(serde_json::from_value::<Budget>(json!({}))?, Budget::PAPER);
    let read: Budget = serde_json::from_value(json!({"iterations": 5, "target": 1.0}))?;
    assert_eq!(
        (read.population(), read.iterations(), read.target()),
        (30, 5, Some(1.0))
    );
    let unknown = serde_json::from_value::<Budget>(json!({"populaton": 3}));
    assert!(unknown.is_err());
    Ok(())
}
