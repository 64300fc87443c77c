//! With the `serde` feature: bounds, budgets, results and statistics
//! survive JSON, and bounds or budgets their constructors would reject are
//! rejected with the constructor's message.
#![cfg(feature = "serde")]

use std::time::Duration;

use ddmr_metaheuristics::{
    BoundaryHandling, Bounds, Budget, HistoryPoint, OptimizationResult, RunOptions, StopReason, Summary, TestFunction,
    mann_whitney_u,
};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(&back, value, "{json}");
}

fn rejected<T: DeserializeOwned + std::fmt::Debug>(json: &str, expected: &str) {
    let err = serde_json::from_str::<T>(json).expect_err(json).to_string();
    assert!(err.contains(expected), "{err:?} should contain {expected:?}");
}

#[test]
fn problem_types_round_trip() -> Result<(), Box<dyn std::error::Error>> {
    round_trip(&Bounds::new(vec![-1.0, 0.0, 2.5], vec![1.0, 100.0, 3.0])?);
    round_trip(&Budget::PAPER);
    round_trip(
        &Budget::new(20, 50)?
            .with_max_evaluations(400)?
            .with_target(1e-8)?
            .with_stall_limit(7)?,
    );
    round_trip(&BoundaryHandling::Reflect);
    round_trip(
        &RunOptions::new()
            .with_boundary(BoundaryHandling::Reinitialize)
            .with_parallel(true),
    );
    round_trip(&TestFunction::Rastrigin);
    let minimal: Budget = serde_json::from_str(r#"{"population":30,"iterations":100}"#)?;
    assert_eq!(minimal, Budget::PAPER);
    Ok(())
}

#[test]
fn a_budget_serialises_as_its_fields_in_order() -> Result<(), Box<dyn std::error::Error>> {
    assert_eq!(
        serde_json::to_string(&Budget::PAPER)?,
        r#"{"population":30,"iterations":100,"max_evaluations":null,"target":null,"stall_limit":null}"#
    );
    let full = Budget::new(20, 50)?
        .with_max_evaluations(400)?
        .with_target(-0.25)?
        .with_stall_limit(7)?;
    assert_eq!(
        serde_json::to_string(&full)?,
        r#"{"population":20,"iterations":50,"max_evaluations":400,"target":-0.25,"stall_limit":7}"#
    );
    Ok(())
}

#[test]
fn results_and_statistics_round_trip() -> Result<(), Box<dyn std::error::Error>> {
    let result = OptimizationResult {
        best_position: vec![0.125, -3.0],
        best_value: 1.5e-3,
        history: vec![
            HistoryPoint {
                iteration: 0,
                evaluations: 10,
                best_value: 4.0,
            },
            HistoryPoint {
                iteration: 1,
                evaluations: 20,
                best_value: 1.5e-3,
            },
        ],
        evaluations: 20,
        wall_time: Duration::from_nanos(123_456_789),
        stop_reason: StopReason::Stall,
    };
    round_trip(&result);
    round_trip(&Summary::of(&[3.0, 1.0, 4.0, 1.0, 5.0])?);
    round_trip(&mann_whitney_u(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.5])?);
    Ok(())
}

#[test]
fn invalid_bounds_and_budgets_are_rejected_with_the_constructor_message() {
    let expected = Bounds::new(vec![0.0, 2.0], vec![1.0, 2.0]).unwrap_err().to_string();
    rejected::<Bounds>(r#"{"lower":[0.0,2.0],"upper":[1.0,2.0]}"#, &expected);
    let expected = Bounds::new(vec![0.0], vec![1.0, 2.0]).unwrap_err().to_string();
    rejected::<Bounds>(r#"{"lower":[0.0],"upper":[1.0,2.0]}"#, &expected);
    let expected = Budget::new(0, 10).unwrap_err().to_string();
    rejected::<Budget>(r#"{"population":0,"iterations":10}"#, &expected);
    let expected = Budget::new(30, 10)
        .unwrap()
        .with_max_evaluations(5)
        .unwrap_err()
        .to_string();
    rejected::<Budget>(r#"{"population":30,"iterations":10,"max_evaluations":5}"#, &expected);
}
