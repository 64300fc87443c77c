//! The [`Optimizer`] trait: a minimiser over a box, the one interface the
//! experiments, the registry and the Python bindings use.

use rand_chacha::ChaCha8Rng;

use crate::{Bounds, Budget, Objective, Observer, OptimizationResult, OptimizeError};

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
/// use ddmr::metaheuristics::{Bounds, Budget, Optimizer, Pso};
/// use ddmr::rng::SeedableRng;
/// use ddmr::rng::ChaCha8Rng;
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
/// let bounds = Bounds::uniform(3, -5.0, 5.0)?;
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let mut best_per_iteration = Vec::new();
/// let result = Pso::default().minimize_observed(
///     &sphere,
///     &bounds,
///     &Budget::new(20, 50)?,
///     &mut rng,
///     &mut |p: &ddmr::metaheuristics::Progress<'_>| best_per_iteration.push(p.best_value),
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
