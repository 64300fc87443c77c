//! The crate's configuration error.

/// Why a planner configuration value was rejected by its `with_*` method.
///
/// Every variant names the offending field, as spelled by the method that
/// sets it, and the message says how to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A distance, factor, probability or count out of its domain; the
    /// error names the field as spelled by the method that sets it.
    #[error(transparent)]
    Param(#[from] ddmr_kinematics::ParamError),
}
