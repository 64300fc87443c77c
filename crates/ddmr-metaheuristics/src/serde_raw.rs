//! Unvalidated mirrors of [`Bounds`] and [`Budget`] for `serde(try_from)`:
//! deserialising runs the constructors, so serialised data cannot build a
//! box with `lower >= upper` or a zero population.

use crate::{Bounds, Budget, OptimizeError};

/// The fields of a [`Bounds`].
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BoundsRaw {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl TryFrom<BoundsRaw> for Bounds {
    type Error = OptimizeError;

    fn try_from(raw: BoundsRaw) -> Result<Self, Self::Error> {
        Bounds::new(raw.lower, raw.upper)
    }
}

/// The fields of a [`Budget`]; the optional stop rules may be left out.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BudgetRaw {
    population: usize,
    iterations: usize,
    #[serde(default)]
    max_evaluations: Option<usize>,
    #[serde(default)]
    target: Option<f64>,
    #[serde(default)]
    stall_limit: Option<usize>,
}

impl TryFrom<BudgetRaw> for Budget {
    type Error = OptimizeError;

    fn try_from(raw: BudgetRaw) -> Result<Self, Self::Error> {
        let mut budget = Budget::new(raw.population, raw.iterations)?;
        if let Some(n) = raw.max_evaluations {
            budget = budget.with_max_evaluations(n)?;
        }
        if let Some(target) = raw.target {
            budget = budget.with_target(target)?;
        }
        if let Some(n) = raw.stall_limit {
            budget = budget.with_stall_limit(n)?;
        }
        Ok(budget)
    }
}
