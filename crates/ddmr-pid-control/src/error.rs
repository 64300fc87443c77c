//! The crate's error type.

use ddmr_kinematics::validate::{self, ParamError};

/// Why a controller, reference, simulation or metric input was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A parameter out of its domain (NaN, infinite, zero, negative...).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A path that breaks [`Path`](ddmr_kinematics::Path)'s invariants, or
    /// another kinematic quantity rejected by ddmr-kinematics.
    #[error(transparent)]
    Kinematics(#[from] ddmr_kinematics::KinematicsError),
    /// A lower bound was not strictly below its upper bound (or one was NaN).
    #[error("{name}: the lower bound {low} must be below the upper bound {high}; swap them or widen the range")]
    EmptyRange {
        /// The parameter's name.
        name: &'static str,
        /// The rejected lower bound.
        low: f64,
        /// The rejected upper bound.
        high: f64,
    },
    /// A slice had the wrong number of elements.
    #[error("{name} needs {expected} values, got {got}; {hint}")]
    WrongLength {
        /// The parameter's name.
        name: &'static str,
        /// The number of values required.
        expected: usize,
        /// The number of values passed.
        got: usize,
        /// How to fix it.
        hint: &'static str,
    },
    /// Two slices that must have the same length did not.
    #[error("{first} has {first_len} samples but {second} has {second_len}; pass one value per sample time")]
    LengthMismatch {
        /// Name of the first slice.
        first: &'static str,
        /// Its length.
        first_len: usize,
        /// Name of the second slice.
        second: &'static str,
        /// Its length.
        second_len: usize,
    },
    /// Too few samples or poses to compute the requested quantity.
    #[error("{name} needs at least {min} entries, got {got}; pass at least {min} (e.g. a path of two or more poses)")]
    TooShort {
        /// The parameter's name.
        name: &'static str,
        /// The minimum number of entries.
        min: usize,
        /// The number of entries passed.
        got: usize,
    },
    /// Sample times were not strictly increasing.
    #[error("times must increase strictly, but times[{index}] = {value} does not exceed the previous sample")]
    NotIncreasing {
        /// Index of the first offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A polyline path has zero total length (all its poses share one position).
    #[error(
        "the path's poses all lie at ({x}, {y}), so it has no length to move along; pass at least two distinct positions"
    )]
    ZeroLengthPath {
        /// x of the single position.
        x: f64,
        /// y of the single position.
        y: f64,
    },
    /// A step response whose target equals its initial value has no scale.
    #[error("the step's target {target} equals its initial value; a step needs a non-zero amplitude")]
    ZeroStep {
        /// The rejected target.
        target: f64,
    },
    /// The duration divided by the time step gives more steps than a run allows.
    #[error("a run of {steps} steps is too long (at most 1e9); use a larger dt or a shorter duration")]
    TooManySteps {
        /// The number of steps requested.
        steps: f64,
    },
    /// A run would hold more samples in memory than
    /// [`MAX_TRACE_SAMPLES`](crate::MAX_TRACE_SAMPLES) allows.
    #[error(
        "a run of {samples} samples exceeds the memory cap of {max} recorded samples (MAX_TRACE_SAMPLES); use a larger dt or a shorter duration"
    )]
    TooManySamples {
        /// The number of samples the run needs (steps + 1).
        samples: usize,
        /// The cap, [`MAX_TRACE_SAMPLES`](crate::MAX_TRACE_SAMPLES).
        max: usize,
    },
    /// The memory for a run's samples could not be allocated.
    #[error("could not allocate memory for a run of {samples} samples; use a larger dt or a shorter duration")]
    OutOfMemory {
        /// The number of samples the run needs (steps + 1).
        samples: usize,
    },
    /// A reference without a natural duration was simulated without one.
    #[error("the reference has no natural duration (period or end time); set one with SimConfig::with_duration")]
    NoDuration,
    /// The adaptive solver's step fell below the smallest step it can take
    /// at `t` (16 ulps of `t`, as MATLAB's ode45) without meeting the
    /// tolerances.
    #[error(
        "the ODE solver cannot meet its tolerances at t = {t} s (step {step} s is the smallest it can take); the system is stiff or discontinuous there: loosen rel_tol/abs_tol or check the model"
    )]
    StepSizeUnderflow {
        /// Where the solver stopped, seconds.
        t: f64,
        /// The step it would have needed to take, seconds.
        step: f64,
    },
    /// The adaptive solver took more steps than its cap.
    #[error(
        "the ODE solver took {steps} steps and stopped at t = {t} s before the end; raise OdeOptions::with_max_steps or loosen the tolerances"
    )]
    TooManyOdeSteps {
        /// The cap that was reached.
        steps: usize,
        /// Where the solver stopped, seconds.
        t: f64,
    },
    /// The ideal (unfiltered) derivative's algebraic loop has no solution:
    /// the commanded speeds enter their own derivatives, with a factor
    /// `1 + kd1 cos(e_theta)` (or `1 + kd2`) that vanished, or, under the
    /// wheel limit, no wheel speeds on the limit are consistent with the
    /// command they produce (`factor` is then NaN).
    #[error(
        "the ideal-derivative loop has no solution at t = {t} s (factor {factor}); use a filtered derivative (finite N) or smaller derivative gains"
    )]
    AlgebraicLoop {
        /// Where, seconds.
        t: f64,
        /// The vanishing factor, or NaN for the saturated loop.
        factor: f64,
    },
}

// The crate-internal checks return `ControlError` so call sites can use
// `?` directly; the checks themselves live in `ddmr_kinematics::validate`.

/// `Ok(value)` when finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, ControlError> {
    Ok(validate::finite(name, value)?)
}

/// `Ok(value)` when finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64, hint: &'static str) -> Result<f64, ControlError> {
    Ok(validate::positive(name, value, hint)?)
}

/// `Ok(value)` when finite and zero or positive.
pub(crate) fn non_negative(name: &'static str, value: f64, hint: &'static str) -> Result<f64, ControlError> {
    Ok(validate::non_negative(name, value, hint)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_kinematics::validate::Expected;

    #[test]
    fn helpers_classify_values() {
        assert_eq!(finite("a", 1.0), Ok(1.0));
        assert!(matches!(
            finite("a", f64::NAN),
            Err(ControlError::Param(ParamError {
                name: "a",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            positive("b", 0.0, ""),
            Err(ControlError::Param(ParamError {
                name: "b",
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            positive("b", f64::INFINITY, ""),
            Err(ControlError::Param(ParamError {
                expected: Expected::Finite,
                ..
            }))
        ));
        assert_eq!(non_negative("c", 0.0, ""), Ok(0.0));
        assert!(matches!(
            non_negative("c", -1e-300, ""),
            Err(ControlError::Param(ParamError {
                name: "c",
                expected: Expected::NonNegative,
                ..
            }))
        ));
    }

    #[test]
    fn messages_name_the_value_and_fix() {
        let e = positive("dt", -0.5, "use a sample period such as 0.01 s").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("dt") && msg.contains("-0.5") && msg.contains("0.01 s"),
            "{msg}"
        );
    }
}
