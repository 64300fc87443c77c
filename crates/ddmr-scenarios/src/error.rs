//! Why a scenario could not be read, built or generated.

use ddmr_occupancy_grid::{GridError, MapError};
use ddmr_params::validate::ParamError;

/// Why a scenario file could not be read or built, or a world not generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The JSON is malformed, has an unknown field, lacks a required one, or
    /// holds a value its type rejects (serde's message names the line and
    /// column, and the constructor's reason).
    #[error("scenario JSON: {message}")]
    Json {
        /// serde_json's message, with line and column.
        message: String,
    },
    /// Reading or writing a scenario file failed.
    #[error("cannot {action} {path}: {message}")]
    Io {
        /// `"read"` or `"write"`.
        action: &'static str,
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A value out of its domain (NaN, infinite, zero, negative, too large).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The grid, an obstacle or the goal could not be built.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// The scenario's ROS map could not be read.
    #[error(transparent)]
    Map(#[from] MapError),
    /// The file's parts do not fit together.
    #[error("scenario: {field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: &'static str,
        /// What is wrong and how to fix it.
        reason: &'static str,
    },
}

impl From<serde_json::Error> for ScenarioError {
    fn from(e: serde_json::Error) -> Self {
        Self::Json { message: e.to_string() }
    }
}
