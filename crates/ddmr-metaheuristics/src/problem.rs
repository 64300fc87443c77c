//! What an optimizer is asked: an [`Objective`], a search box ([`Bounds`]), a
//! [`Budget`] and how to bring stray candidates back into the box
//! ([`BoundaryHandling`]).

use crate::{Batch, OptimizeError};

/// A function to minimise over a box.
///
/// Every `Fn(&[f64]) -> f64 + Sync` is an objective (blanket impl), so a
/// closure over a simulation works. `Sync` lets the optimizers evaluate a
/// population in parallel. A NaN value is treated as `+inf` (the candidate
/// is never preferred); the objective is never called with a point outside
/// the bounds.
///
/// An objective that knows how many parameters it takes says so through
/// [`Objective::dim`] (a closure can be given one with [`WithDim`]); the
/// optimizers of this crate then reject bounds of another dimension with
/// [`OptimizeError::DimensionMismatch`] before evaluating anything, instead
/// of running on a cost that is `+inf` everywhere.
///
/// ```
/// use ddmr::metaheuristics::Objective;
/// let f = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
/// assert_eq!(f.evaluate(&[1.0, 2.0]), 5.0);
/// assert_eq!(f.dim(), None); // a closure takes any dimension
/// ```
pub trait Objective: Sync {
    /// The objective's value at `x` (one entry per dimension of the bounds).
    fn evaluate(&self, x: &[f64]) -> f64;

    /// The number of parameters the objective takes, if it has a fixed one
    /// (default: `None`, any dimension). When it is `Some(d)`, the
    /// optimizers of this crate require `bounds.dim() == d`.
    fn dim(&self) -> Option<usize> {
        None
    }

    /// The values of a whole population: point `i` of `batch` into
    /// `out[i]` (`out.len() == batch.len()` when an optimizer calls it).
    ///
    /// Every optimizer of this crate evaluates each iteration's candidates
    /// through this one call. The default evaluates the points one by one
    /// with [`Objective::evaluate`] ([`evaluate_each`](crate::evaluate_each):
    /// with rayon when [`Batch::parallel`] is set and the `parallel` feature
    /// is on), so results do not change for an objective that does not
    /// override it. Override it when several points are cheaper together
    /// (SIMD lanes, a batched simulator); an override must give each point
    /// the value [`Objective::evaluate`] would give it, whatever the batch
    /// size, the point's position in the batch or the thread count, or runs
    /// stop being reproducible.
    ///
    /// ```
    /// use ddmr::metaheuristics::{Batch, Objective};
    /// struct Sphere;
    /// impl Objective for Sphere {
    ///     fn evaluate(&self, x: &[f64]) -> f64 {
    ///         x.iter().map(|v| v * v).sum()
    ///     }
    ///     fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
    ///         // e.g. a vectorised loop; here the plain one.
    ///         for (x, f) in batch.rows().zip(out.iter_mut()) {
    ///             *f = self.evaluate(x);
    ///         }
    ///     }
    /// }
    /// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
    /// let mut out = [0.0; 2];
    /// Sphere.evaluate_batch(Batch::new(&[1.0, 2.0, 3.0, 4.0], 2)?, &mut out);
    /// assert_eq!(out, [5.0, 25.0]);
    /// # Ok(()) }
    /// ```
    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        crate::evaluate_each(self, batch, out);
    }
}

/// A closure with a stated dimension: an [`Objective`] whose
/// [`Objective::dim`] is `Some(dim)`.
///
/// ```
/// use ddmr::metaheuristics::{Bounds, Budget, Objective, OptimizeError, Optimizer, Pso, WithDim};
/// use ddmr::rng::SeedableRng;
/// use ddmr::rng::ChaCha8Rng;
/// # fn main() -> Result<(), OptimizeError> {
/// let f = WithDim::new(2, |x: &[f64]| x[0] * x[0] + x[1] * x[1]);
/// assert_eq!(f.dim(), Some(2));
/// let bounds = Bounds::uniform(3, -1.0, 1.0)?;
/// let e = Pso::default().minimize(&f, &bounds, &Budget::new(10, 5)?, &mut ChaCha8Rng::seed_from_u64(1));
/// assert_eq!(e.unwrap_err(), OptimizeError::DimensionMismatch { objective: 2, bounds: 3 });
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WithDim<F> {
    dim: usize,
    f: F,
}

impl<F> WithDim<F> {
    /// `f`, stated to take `dim` parameters.
    pub const fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }

    /// The wrapped function.
    pub fn inner(&self) -> &F {
        &self.f
    }
}

impl<F> Objective for WithDim<F>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    #[inline]
    fn evaluate(&self, x: &[f64]) -> f64 {
        (self.f)(x)
    }

    fn dim(&self) -> Option<usize> {
        Some(self.dim)
    }
}

impl<F> Objective for F
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    #[inline]
    fn evaluate(&self, x: &[f64]) -> f64 {
        self(x)
    }
}

/// A validated search box: per dimension a finite lower bound strictly below
/// a finite upper bound.
///
/// ```
/// use ddmr::metaheuristics::Bounds;
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let b = Bounds::new(vec![0.0, -1.0], vec![100.0, 1.0])?;
/// assert_eq!(b.dim(), 2);
/// assert!(b.contains(&[50.0, 0.0]));
/// assert!(Bounds::new(vec![1.0], vec![1.0]).is_err());
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::BoundsRaw"))]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Bounds {
    /// A box from its lower and upper corners.
    ///
    /// # Errors
    /// [`OptimizeError::EmptyBounds`], [`OptimizeError::BoundsLengthMismatch`],
    /// [`OptimizeError::NonFiniteBound`] or [`OptimizeError::EmptyInterval`]
    /// (lower not strictly below upper), naming the dimension.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, OptimizeError> {
        if lower.len() != upper.len() {
            return Err(OptimizeError::BoundsLengthMismatch {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        if lower.is_empty() {
            return Err(OptimizeError::EmptyBounds);
        }
        for (dimension, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if !lo.is_finite() || !hi.is_finite() {
                return Err(OptimizeError::NonFiniteBound {
                    dimension,
                    lower: lo,
                    upper: hi,
                });
            }
            if lo >= hi {
                return Err(OptimizeError::EmptyInterval {
                    dimension,
                    lower: lo,
                    upper: hi,
                });
            }
            // The width must be finite too, or sampling `lo + (hi - lo) u` overflows.
            if !(hi - lo).is_finite() {
                return Err(OptimizeError::NonFiniteBound {
                    dimension,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        Ok(Self { lower, upper })
    }

    /// The same interval `[lower, upper]` in each of `dim` dimensions.
    ///
    /// # Errors
    /// As [`Bounds::new`].
    pub fn uniform(dim: usize, lower: f64, upper: f64) -> Result<Self, OptimizeError> {
        Self::new(vec![lower; dim], vec![upper; dim])
    }

    /// Number of dimensions.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// The lower corner.
    #[must_use]
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// The upper corner.
    #[must_use]
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Whether `x` has one coordinate per dimension, each inside its closed interval.
    #[must_use]
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (lo, hi))| lo <= v && v <= hi)
    }
}

/// How a candidate that left the box is brought back before it is evaluated.
///
/// Applied coordinate by coordinate after every position update, in every
/// algorithm. NaN coordinates (which a degenerate update could produce) go
/// to the interval's midpoint in every mode, infinite ones to the nearer bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum BoundaryHandling {
    /// Clip to the nearer bound (the default; what the published PSO, FPA, SSA
    /// and BWOA codes do).
    #[default]
    Clamp,
    /// Mirror at the bounds, repeatedly if needed (so a point that overshoots
    /// by more than the interval's width still lands inside). Overflow-free:
    /// for bounds near the float range (where twice the width overflows) it
    /// works in half units, and the result is always finite and inside.
    Reflect,
    /// Draw the coordinate anew, uniformly in its interval.
    Reinitialize,
}

ddmr_params::settings! {
    /// How long a run may go on: population size, iterations and optional early stops.
    ///
    /// A full run evaluates the initial population and then `population` points
    /// per iteration: `population * (iterations + 1)` evaluations in all, for
    /// every optimizer in this crate (HBPO included). It stops earlier at the
    /// first of: the best value reaching the target, the evaluation limit being
    /// used up, or the best value not improving for `stall_limit` iterations.
    ///
    /// Declared with [`ddmr_params::settings!`] ([`SETTINGS`](Self::SETTINGS)
    /// lists the settings); `Default` is [`Budget::PAPER`]. With the `serde`
    /// feature it serialises as its five fields in this order and
    /// deserialises through [`Budget::new`] and the setters (a missing field
    /// takes the paper's value, so `{}` is [`Budget::PAPER`]).
    ///
    /// ```
    /// use ddmr::metaheuristics::Budget;
    /// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
    /// let b = Budget::new(30, 100)?.with_target(1e-8)?.with_stall_limit(20)?;
    /// assert_eq!(b.full_evaluations(), 3030);
    /// assert_eq!(Budget::PAPER.full_evaluations(), 3030);
    /// assert_eq!(Budget::default(), Budget::PAPER);
    /// assert!(Budget::new(0, 100).is_err());
    /// # Ok(()) }
    /// ```
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Budget {
        type Error = OptimizeError;
        type Mirror = BudgetRaw;

        population: usize = Budget::PAPER.population => {
            get "Number of search agents.";
            replay try sized(population, iterations, max_evaluations);
        }
        iterations: usize = Budget::PAPER.iterations => {
            get "Number of iterations after the initial population.";
            by sized;
        }
        max_evaluations: Option<usize> = Budget::PAPER.max_evaluations => {
            get "The evaluation limit, if any.";
            by sized;
        }
        /// Stops as soon as the best value is at or below `target`.
        ///
        /// # Errors
        /// [`OptimizeError::NanTarget`]. Infinite targets are accepted (`-inf`
        /// never stops the run).
        target: Option<f64> = Budget::PAPER.target => {
            get "The target value, if any.";
            set some with_target(target: f64) = not_nan_target(target);
        }
        /// Stops when the best value has not strictly improved for `iterations` consecutive iterations.
        ///
        /// # Errors
        /// [`OptimizeError::ZeroStallLimit`].
        stall_limit: Option<usize> = Budget::PAPER.stall_limit => {
            get "The stall limit in iterations, if any.";
            set some with_stall_limit(iterations: usize) = nonzero_stall_limit(iterations);
        }
    }
}

impl Budget {
    /// The paper's budget (section V.D, after its ref. \[40\]): 30 search
    /// agents, 100 iterations, no early stop; also `Budget::default()`.
    /// (A `const` is written out: `settings!` writes `Default`, which is not
    /// `const`.)
    pub const PAPER: Self = Self {
        population: 30,
        iterations: 100,
        max_evaluations: None,
        target: None,
        stall_limit: None,
    };

    /// The most coordinates a population may hold: `population x dimension
    /// <= 2^24` (16,777,216 values, 128 MiB per population-sized buffer; an
    /// algorithm keeps up to five such buffers). [`Budget::new`] rejects a
    /// larger population outright, and every optimizer of this crate rejects
    /// a budget whose population times the bounds' dimension exceeds it,
    /// with [`OptimizeError::PopulationTooLarge`], before allocating anything.
    pub const MAX_POPULATION_VALUES: usize = 1 << 24;

    /// A budget of `population` agents and `iterations` iterations, without early stops.
    ///
    /// Any iteration count is accepted (up to `usize::MAX`): nothing is
    /// allocated by it up front, and an evaluation limit, a target or a stall
    /// limit may end the run long before.
    ///
    /// # Errors
    /// [`OptimizeError::ZeroPopulation`], [`OptimizeError::ZeroIterations`],
    /// or [`OptimizeError::PopulationTooLarge`] when `population` exceeds
    /// [`Budget::MAX_POPULATION_VALUES`] (in one dimension already).
    pub fn new(population: usize, iterations: usize) -> Result<Self, OptimizeError> {
        Self::PAPER.sized(population, iterations, None)
    }

    /// Stops once `max_evaluations` objective calls have been made. The last
    /// iteration may then evaluate only part of its population (the first
    /// agents in index order); the others count as `+inf` and are never used.
    ///
    /// # Errors
    /// [`OptimizeError::MaxEvaluationsBelowPopulation`] when the limit cannot
    /// pay for the initial population.
    pub fn with_max_evaluations(mut self, max_evaluations: usize) -> Result<Self, OptimizeError> {
        self.max_evaluations = Some(at_least_population(max_evaluations, self.population)?);
        Ok(self)
    }

    /// The population, the iterations and the evaluation limit, checked in
    /// that order (the limit against the population); the stop rules are kept.
    fn sized(
        mut self,
        population: usize,
        iterations: usize,
        max_evaluations: Option<usize>,
    ) -> Result<Self, OptimizeError> {
        if population == 0 {
            return Err(OptimizeError::ZeroPopulation);
        }
        check_population_size(population, 1)?;
        if iterations == 0 {
            return Err(OptimizeError::ZeroIterations);
        }
        self.population = population;
        self.iterations = iterations;
        self.max_evaluations = None;
        match max_evaluations {
            Some(limit) => self.with_max_evaluations(limit),
            None => Ok(self),
        }
    }

    /// Evaluations of a run that is not stopped early:
    /// `population * (iterations + 1)`, capped by the evaluation limit.
    ///
    /// The product saturates: a budget whose full run would make more than
    /// `usize::MAX` evaluations (e.g. `usize::MAX` iterations) reports
    /// `usize::MAX` (or its evaluation limit, if lower); it never overflows.
    #[must_use]
    pub fn full_evaluations(&self) -> usize {
        let full = self.population.saturating_mul(self.iterations.saturating_add(1));
        self.max_evaluations.map_or(full, |m| m.min(full))
    }
}

/// `max_evaluations` if it pays for the initial `population`.
fn at_least_population(max_evaluations: usize, population: usize) -> Result<usize, OptimizeError> {
    if max_evaluations < population {
        Err(OptimizeError::MaxEvaluationsBelowPopulation {
            max_evaluations,
            population,
        })
    } else {
        Ok(max_evaluations)
    }
}

/// `target` unless it is NaN.
fn not_nan_target(target: f64) -> Result<f64, OptimizeError> {
    if target.is_nan() {
        Err(OptimizeError::NanTarget)
    } else {
        Ok(target)
    }
}

/// `iterations` unless it is zero.
fn nonzero_stall_limit(iterations: usize) -> Result<usize, OptimizeError> {
    if iterations == 0 {
        Err(OptimizeError::ZeroStallLimit)
    } else {
        Ok(iterations)
    }
}

/// Checks that `population` agents in `dimension` dimensions fit under
/// [`Budget::MAX_POPULATION_VALUES`], with checked multiplication.
pub(crate) fn check_population_size(population: usize, dimension: usize) -> Result<(), OptimizeError> {
    match population.checked_mul(dimension) {
        Some(values) if values <= Budget::MAX_POPULATION_VALUES => Ok(()),
        _ => Err(OptimizeError::PopulationTooLarge {
            population,
            dimension,
            cap: Budget::MAX_POPULATION_VALUES,
        }),
    }
}
