//! The crate's error type.

/// Why a curve query or a planner setting was rejected.
///
/// Planning itself reports through the `Planner` trait's `PlanError`; this
/// type covers the curve functions and the planner's configuration builders.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HybridAStarError {
    /// A parameter was rejected: its name, the value, what was expected
    /// ([`Expected`](ddmr_kinematics::validate::Expected)) and how to fix it.
    #[error(transparent)]
    Param(#[from] ddmr_kinematics::ParamError),
    /// Sampling a curve at the requested spacing would produce more poses than the library allows.
    #[error("sampling a {length} m curve every {step} m gives more than {max} poses; use a larger step")]
    TooManySamples {
        /// The curve's length in metres.
        length: f64,
        /// The requested spacing in metres.
        step: f64,
        /// The largest number of poses one call may return.
        max: usize,
    },
}
