//! The run options every optimizer carries ([`RunOptions`]: boundary
//! handling and parallel evaluation) and the builder methods that set them
//! on the optimizers of this crate.

use crate::BoundaryHandling;

/// How a run treats candidates and populations, whatever the algorithm:
/// how a candidate that leaves the box is brought back
/// ([`Run::repair`](crate::Run::repair)) and whether each population is
/// evaluated in parallel ([`Run::evaluate`](crate::Run::evaluate)).
///
/// The optimizers of this crate set it with their `with_boundary` and
/// `with_parallel` methods; a user's [`Step`](crate::Step) states it with
/// [`Step::options`](crate::Step::options) (default: clamp, serial).
/// Parallel evaluation never changes a result: each value lands in its own
/// slot and no random number is drawn during evaluation.
///
/// ```
/// use ddmr::metaheuristics::{BoundaryHandling, RunOptions};
/// let options = RunOptions::new().with_boundary(BoundaryHandling::Reflect).with_parallel(true);
/// assert_eq!(options.boundary(), BoundaryHandling::Reflect);
/// assert!(options.parallel());
/// assert_eq!(RunOptions::default().boundary(), BoundaryHandling::Clamp);
/// assert!(!RunOptions::default().parallel());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RunOptions {
    boundary: BoundaryHandling,
    parallel: bool,
}

impl RunOptions {
    /// The defaults: [`BoundaryHandling::Clamp`], serial evaluation.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            boundary: BoundaryHandling::Clamp,
            parallel: false,
        }
    }

    /// How candidates that leave the box are brought back.
    #[must_use]
    pub const fn with_boundary(mut self, boundary: BoundaryHandling) -> Self {
        self.boundary = boundary;
        self
    }

    /// Whether each population is evaluated in parallel with rayon. Results
    /// are bit-identical either way; without the `parallel` cargo feature,
    /// evaluation stays serial.
    #[must_use]
    pub const fn with_parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// The boundary handling.
    #[must_use]
    pub const fn boundary(&self) -> BoundaryHandling {
        self.boundary
    }

    /// Whether populations are evaluated in parallel.
    #[must_use]
    pub const fn parallel(&self) -> bool {
        self.parallel
    }
}

/// An optimizer of this crate built with given [`RunOptions`] (implemented
/// by [`option_builders`]); the registry builds its entries through it.
pub(crate) trait WithRunOptions {
    /// The optimizer with `options` in place of its own.
    #[must_use]
    fn with_run_options(self, options: RunOptions) -> Self;
}

/// Adds `with_boundary`, `with_parallel` and their getters to an optimizer
/// with an `options: RunOptions` field, and implements [`WithRunOptions`]
/// for it.
macro_rules! option_builders {
    ($t:ty) => {
        impl $crate::options::WithRunOptions for $t {
            fn with_run_options(self, options: $crate::RunOptions) -> Self {
                Self { options, ..self }
            }
        }

        impl $t {
            /// How candidates that leave the box are brought back (default: clamp).
            #[must_use]
            pub fn with_boundary(mut self, boundary: $crate::BoundaryHandling) -> Self {
                self.options = self.options.with_boundary(boundary);
                self
            }

            /// Evaluates each population in parallel with rayon (default: serial).
            /// Results are bit-identical either way. Without the `parallel`
            /// cargo feature, evaluation stays serial.
            #[must_use]
            pub fn with_parallel(mut self, parallel: bool) -> Self {
                self.options = self.options.with_parallel(parallel);
                self
            }

            /// The boundary handling in use.
            #[must_use]
            pub fn boundary(&self) -> $crate::BoundaryHandling {
                self.options.boundary()
            }

            /// Whether populations are evaluated in parallel.
            #[must_use]
            pub fn parallel(&self) -> bool {
                self.options.parallel()
            }
        }
    };
}
pub(crate) use option_builders;
