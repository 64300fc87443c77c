//! The crate's error type.

use ddmr_kinematics::validate::{self, ParamError};
use ddmr_occupancy_grid::{GridError, PlanError};
use ddmr_pid_control::ControlError;

/// Why a navigator could not be configured or a run could not start.
///
/// A run that starts but ends badly (a collision, a time-out, no path) is
/// not an error: it is an [`Outcome`](crate::Outcome) in the
/// [`NavigationRecord`](crate::NavigationRecord).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NavError {
    /// A parameter out of its domain (NaN, infinite, zero, negative, too
    /// fine...); the error names it, the value, what was expected and the fix.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The run cannot start: the planning request it implies is invalid
    /// (start outside the map or in collision, goal outside the map).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A world could not be derived (e.g. the planning radius was rejected).
    #[error("could not build the planning world: {0}")]
    Grid(#[from] GridError),
    /// A reference or controller rejected its input.
    #[error("could not build the path reference or controller: {0}")]
    Control(#[from] ControlError),
}

// The crate-internal checks return `NavError` so call sites can use `?`
// directly; the checks themselves live in `ddmr_kinematics::validate`.

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, NavError> {
    Ok(validate::finite(name, value)?)
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64, hint: &'static str) -> Result<f64, NavError> {
    Ok(validate::positive(name, value, hint)?)
}

/// Checks that `value` is finite and zero or positive.
pub(crate) fn non_negative(name: &'static str, value: f64, hint: &'static str) -> Result<f64, NavError> {
    Ok(validate::non_negative(name, value, hint)?)
}
