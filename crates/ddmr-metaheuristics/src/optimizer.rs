//! The [`Optimizer`] trait, its result and the per-iteration [`Observer`] hook.

use std::time::Duration;

use rand_chacha::ChaCha8Rng;

use crate::{Bounds, Budget, Objective, OptimizeError};

/// A population-based minimiser over a box.
///
/// One required method, [`Optimizer::minimize_observed`]; [`Optimizer::minimize`]
/// runs without an observer. The trait is object safe, so a comparison can
/// iterate over `Vec<Box<dyn Optimizer>>` (see [`crate::registry()`] and
/// [`crate::paper_optimizers`]). The optimizers of this crate implement it
/// through one generic driver over their iteration steps (see the crate docs).
///
/// Contract of every implementation in this crate:
/// - the objective is only evaluated inside `bounds`, and the returned best
///   position lies inside them;
/// - the caller's RNG is the only source of randomness, so the same seed gives
///   the same result bit for bit, with serial or parallel evaluation;
/// - a full run costs `budget.full_evaluations()` objective calls.
///
/// ```
/// use ddmr_metaheuristics::{Bounds, Budget, Optimizer, Pso};
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
/// # fn main() -> Result<(), ddmr_metaheuristics::OptimizeError> {
/// let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
/// let bounds = Bounds::uniform(3, -5.0, 5.0)?;
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let mut best_per_iteration = Vec::new();
/// let result = Pso::default().minimize_observed(
///     &sphere,
///     &bounds,
///     &Budget::new(20, 50)?,
///     &mut rng,
///     &mut |p: &ddmr_metaheuristics::Progress<'_>| best_per_iteration.push(p.best_value),
/// )?;
/// assert_eq!(best_per_iteration.len(), 51); // the initial population and 50 iterations
/// assert!(result.best_value < 1e-3);
/// # Ok(()) }
/// ```
pub trait Optimizer {
    /// A short name for tables and plots ("PSO", "HBPO", ...).
    fn name(&self) -> &'static str {
        "optimizer"
    }

    /// Minimises `objective` over `bounds` within `budget`, drawing every
    /// random number from `rng` and calling `observer` after the initial
    /// population (iteration 0) and after every iteration.
    ///
    /// # Errors
    /// [`OptimizeError::DimensionMismatch`] when the objective states a
    /// dimension ([`Objective::dim`]) other than that of `bounds` (before
    /// any evaluation), [`OptimizeError::PopulationTooSmall`] when the
    /// algorithm needs more agents than `budget` has,
    /// [`OptimizeError::PopulationTooLarge`] when the population times the
    /// dimension of `bounds` exceeds [`Budget::MAX_POPULATION_VALUES`] (the
    /// budget and bounds themselves are validated when they are built), and
    /// [`OptimizeError::AllNonFinite`] when every value of the initial
    /// population is NaN or infinite (the observer is then never called).
    /// Non-finite values later in a run are no error: NaN counts as `+inf`.
    fn minimize_observed(
        &self,
        objective: &dyn Objective,
        bounds: &Bounds,
        budget: &Budget,
        rng: &mut ChaCha8Rng,
        observer: &mut dyn Observer,
    ) -> Result<OptimizationResult, OptimizeError>;

    /// [`Optimizer::minimize_observed`] without an observer.
    ///
    /// # Errors
    /// As [`Optimizer::minimize_observed`].
    fn minimize(
        &self,
        objective: &dyn Objective,
        bounds: &Bounds,
        budget: &Budget,
        rng: &mut ChaCha8Rng,
    ) -> Result<OptimizationResult, OptimizeError> {
        self.minimize_observed(objective, bounds, budget, rng, &mut ())
    }
}

/// Called after each iteration with the run's [`Progress`]; the hook for
/// progress bars and live convergence plots (the library itself prints nothing).
///
/// Every `FnMut(&Progress<'_>)` is an observer, and `()` is the observer that does nothing.
pub trait Observer {
    /// Receives the state after one iteration.
    fn observe(&mut self, progress: &Progress<'_>);
}

impl<F: FnMut(&Progress<'_>)> Observer for F {
    fn observe(&mut self, progress: &Progress<'_>) {
        self(progress);
    }
}

impl Observer for () {
    fn observe(&mut self, _progress: &Progress<'_>) {}
}

/// The state of a run after one iteration, as passed to an [`Observer`].
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct Progress<'a> {
    /// The optimizer's short name.
    pub algorithm: &'static str,
    /// The phase within the algorithm: its own name, or "BWOA"/"PSO" inside HBPO.
    pub phase: &'static str,
    /// Iterations done (0 after the initial population).
    pub iteration: usize,
    /// Iterations in the full budget.
    pub iterations: usize,
    /// Objective evaluations so far.
    pub evaluations: usize,
    /// Best value found so far.
    pub best_value: f64,
    /// Where it was found.
    pub best_position: &'a [f64],
}

/// One point of a convergence curve: the best value after an iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HistoryPoint {
    /// Iterations done (0 for the initial population).
    pub iteration: usize,
    /// Objective evaluations used so far.
    pub evaluations: usize,
    /// Best value found so far (non-increasing along the history).
    pub best_value: f64,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum StopReason {
    /// All iterations of the budget were done.
    Iterations,
    /// The evaluation limit was used up.
    MaxEvaluations,
    /// The best value reached the target.
    Target,
    /// The best value did not improve for the stall limit.
    Stall,
}

/// What a run found and what it cost.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OptimizationResult {
    /// The best point evaluated (inside the bounds).
    pub best_position: Vec<f64>,
    /// Its objective value (`+inf` if the objective never returned a number).
    pub best_value: f64,
    /// Best-so-far after the initial population and after each iteration.
    pub history: Vec<HistoryPoint>,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// Wall-clock time of the run.
    pub wall_time: Duration,
    /// Why the run ended.
    pub stop_reason: StopReason,
}

impl OptimizationResult {
    /// The convergence curve: best value after each history point.
    #[must_use]
    pub fn convergence(&self) -> Vec<f64> {
        self.history.iter().map(|h| h.best_value).collect()
    }

    /// Iterations done (the last history point's iteration).
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.history.last().map_or(0, |h| h.iteration)
    }
}
