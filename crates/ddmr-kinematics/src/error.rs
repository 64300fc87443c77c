//! The crate's error type.

use crate::validate::ParamError;

/// Why a kinematic quantity or a path was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A parameter was out of its domain (NaN, infinite, zero, negative...).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A path needs at least one pose.
    #[error("a path needs at least one pose, got none; a planner that finds nothing must return an error instead")]
    EmptyPath,
    /// A path's directions or times do not match its poses.
    #[error(
        "a path with these poses needs {expected} {what}, got {got}; pass one direction per segment and one time per pose"
    )]
    PathLengthMismatch {
        /// `"directions"` or `"times"`.
        what: &'static str,
        /// The length the poses call for.
        expected: usize,
        /// The length passed.
        got: usize,
    },
    /// A pose component is NaN or infinite.
    #[error("path pose {index} has {component} = {value}; every pose component must be finite")]
    NonFinitePose {
        /// Index of the pose.
        index: usize,
        /// `"x"`, `"y"` or `"theta"`.
        component: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A pose's arrival time is below the previous one.
    #[error("path time {index} is {value}, before the previous time {previous}; arrival times must not decrease")]
    TimesDecrease {
        /// Index of the time.
        index: usize,
        /// The previous time.
        previous: f64,
        /// The rejected time.
        value: f64,
    },
}
