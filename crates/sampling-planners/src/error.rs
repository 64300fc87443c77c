//! The crate's configuration error.

/// Why a planner configuration was rejected by a builder's `build`.
///
/// Every variant names the offending field, as spelled by the builder
/// method that sets it, and the message says how to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A distance, factor, probability or count out of its domain; the
    /// error names the field as spelled by the builder method that sets it.
    #[error(transparent)]
    Param(#[from] ddmr_kinematics::ParamError),
    /// A wall-time limit of zero.
    #[error("max_wall_time must be longer than zero; pass None (no limit) or a positive duration")]
    ZeroWallTime,
}
