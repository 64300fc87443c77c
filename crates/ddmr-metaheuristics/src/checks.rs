//! The check of a budget's population against what an algorithm needs
//! (an optimizer's own parameters are checked by `ddmr_params::validate`).

use crate::{Budget, OptimizeError};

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
