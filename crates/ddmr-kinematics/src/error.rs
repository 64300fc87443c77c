//! The crate's error type.

use crate::validate::ParamError;

/// Why a kinematic quantity was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A parameter was out of its domain (NaN, infinite, zero, negative...).
    #[error(transparent)]
    Param(#[from] ParamError),
}
