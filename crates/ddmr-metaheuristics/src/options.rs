//! The run options every optimizer of this crate carries (boundary handling
//! and parallel evaluation) and the builder methods that set them.

use crate::BoundaryHandling;

/// Settings shared by every algorithm: boundary handling and parallel evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Common {
    pub boundary: BoundaryHandling,
    pub parallel: bool,
}

/// An optimizer's access to its [`Common`] settings (implemented by [`common_builders`]).
pub(crate) trait HasCommon {
    /// The boundary handling and parallel evaluation the optimizer's runs use.
    fn common(&self) -> Common;
}

/// Adds `with_boundary`, `with_parallel` and their getters to an optimizer
/// with a `common: Common` field, and implements [`HasCommon`] for it.
macro_rules! common_builders {
    ($t:ty) => {
        impl $crate::options::HasCommon for $t {
            fn common(&self) -> $crate::options::Common {
                self.common
            }
        }

        impl $t {
            /// How candidates that leave the box are brought back (default: clamp).
            #[must_use]
            pub fn with_boundary(mut self, boundary: $crate::BoundaryHandling) -> Self {
                self.common.boundary = boundary;
                self
            }

            /// Evaluates each population in parallel with rayon (default: serial).
            /// Results are bit-identical either way. Without the `parallel`
            /// cargo feature, evaluation stays serial.
            #[must_use]
            pub fn with_parallel(mut self, parallel: bool) -> Self {
                self.common.parallel = parallel;
                self
            }

            /// The boundary handling in use.
            #[must_use]
            pub fn boundary(&self) -> $crate::BoundaryHandling {
                self.common.boundary
            }

            /// Whether populations are evaluated in parallel.
            #[must_use]
            pub fn parallel(&self) -> bool {
                self.common.parallel
            }
        }
    };
}
pub(crate) use common_builders;
