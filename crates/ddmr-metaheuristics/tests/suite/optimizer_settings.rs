//! With the `serde` feature: every setting of the optimizers' parameter
//! structs is a serialised field replayed through its validating setter,
//! an invalid value is rejected with the setter's error naming it, and a
//! configured optimizer survives JSON.
#![cfg(feature = "serde")]

use ddmr_metaheuristics::{BoundaryHandling, Bwoa, Csa, Fpa, Hbpo, Pso, Ssa};
use ddmr_params::testing::{SettingCase, check_settings};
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
