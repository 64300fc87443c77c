//! The checks of an optimizer's parameters and of a budget's population
//! against what an algorithm needs, each naming the bad value in its error.

use crate::{Budget, OptimizeError};

/// Checks that a parameter is finite and inside `[lo, hi]` (`open_lo`: strictly above `lo`).
pub(crate) fn check_param(
    algorithm: &'static str,
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    open_lo: bool,
    expected: &'static str,
) -> Result<f64, OptimizeError> {
    let above = if open_lo { value > lo } else { value >= lo };
    if value.is_finite() && above && value <= hi {
        Ok(value)
    } else {
        Err(OptimizeError::InvalidParameter {
            algorithm,
            name,
            value,
            expected,
        })
    }
}

/// Rejects a population smaller than `minimum`.
pub(crate) fn check_population(algorithm: &'static str, budget: &Budget, minimum: usize) -> Result<(), OptimizeError> {
    if budget.population() < minimum {
        Err(OptimizeError::PopulationTooSmall {
            algorithm,
            minimum,
            population: budget.population(),
        })
    } else {
        Ok(())
    }
}
