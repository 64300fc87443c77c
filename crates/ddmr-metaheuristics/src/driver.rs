//! The step interface every algorithm of this crate implements, and the one
//! generic driver that turns a step into an [`Optimizer`].
//!
//! In the spirit of argmin's `Solver::init` / `next_iter`: an algorithm says
//! how to build its state from the initial population ([`Step::init`]) and
//! how to advance that state by one iteration ([`Step::step`]); it keeps only
//! its own update equations. Everything else is the driver's
//! ([`impl Optimizer for S: Step`](Optimizer)): the dimension and population
//! checks, the check that the initial population has a finite value, the
//! [`Run`] with its evaluation count, best-so-far, history and observer
//! calls, the stop rules of the [`Budget`](crate::Budget) (iterations,
//! evaluation limit, target, stall limit), the stop reason and the result.
//!
//! A hybrid composes steps: [`crate::Hbpo`] holds the state of a
//! [`crate::Bwoa`] step, then hands its population over to the state of a
//! [`crate::Pso`] step, and delegates each iteration to the one in force.
//!
//! The contract that keeps runs reproducible (see [`crate::run`]): a step
//! draws every random number of an iteration from `rng` (including those of
//! [`Run::repair`]), then evaluates the whole population once through
//! [`Run::evaluate`] or [`Run::evaluate_selected`], which consume no random
//! numbers. A step never calls [`Run::end_iteration`] or [`Run::finish`]:
//! the driver does, after [`Step::init`] and after every [`Step::step`].

use rand_chacha::ChaCha8Rng;

use crate::checks::check_population;
use crate::options::HasCommon;
use crate::problem::check_population_size;
use crate::run::Run;
use crate::{Bounds, Budget, Objective, Observer, OptimizationResult, OptimizeError, Optimizer};

/// One iteration-based population algorithm, as the generic driver runs it.
///
/// Implementing it (and [`Default`], for the registry; [`HasCommon`] comes
/// with the `common_builders!` macro) is all a new optimizer of this crate
/// needs: `Optimizer` comes from the blanket implementation below.
/// Crate-internal, because [`Run`] is.
pub(crate) trait Step: HasCommon {
    /// The algorithm's short name ("PSO", ...), [`Optimizer::name`] and
    /// [`crate::Progress::algorithm`].
    const NAME: &'static str;

    /// What the algorithm carries from one iteration to the next
    /// (population, fitness, memories, scratch buffers).
    type State;

    /// The smallest population the algorithm works with for `budget`
    /// (checked before anything is drawn).
    fn min_population(&self, _budget: &Budget) -> usize {
        1
    }

    /// Draws and evaluates the initial population (iteration 0) and builds
    /// the state from it.
    fn init(&self, run: &mut Run<'_>, rng: &mut ChaCha8Rng) -> Self::State;

    /// Advances `state` by one iteration, [`Run::iteration`] (1 for the
    /// first one after the initial population): computes and repairs every
    /// candidate, evaluates them once, and applies the selection.
    fn step(&self, state: &mut Self::State, run: &mut Run<'_>, rng: &mut ChaCha8Rng);

    /// The phase reported to the observer for the iteration `state` has
    /// just completed: the algorithm's name, or a component's in a hybrid.
    fn phase(&self, _state: &Self::State) -> &'static str {
        Self::NAME
    }
}

/// The generic driver: every crate-internal `Step` is an [`Optimizer`]. It owns
/// the population check, the budget and stop rules, the history, the
/// observer calls and the result; the step only moves the population.
impl<S: Step> Optimizer for S {
    fn name(&self) -> &'static str {
        S::NAME
    }

    fn minimize_observed(
        &self,
        objective: &dyn Objective,
        bounds: &Bounds,
        budget: &Budget,
        rng: &mut ChaCha8Rng,
        observer: &mut dyn Observer,
    ) -> Result<OptimizationResult, OptimizeError> {
        if let Some(d) = objective.dim()
            && d != bounds.dim()
        {
            return Err(OptimizeError::DimensionMismatch {
                objective: d,
                bounds: bounds.dim(),
            });
        }
        check_population(S::NAME, budget, self.min_population(budget))?;
        check_population_size(budget.population(), bounds.dim())?;
        let mut run = Run::new(S::NAME, objective, bounds, budget, self.common(), observer);
        let mut state = self.init(&mut run, rng);
        // The initial population is always evaluated in full (an evaluation
        // limit is at least the population); if nothing in it is finite, no
        // candidate can be ranked and the result would be meaningless.
        if !run.any_finite() {
            return Err(OptimizeError::AllNonFinite {
                evaluations: run.evaluations(),
            });
        }
        loop {
            // After the initial population and after every iteration; the
            // run always ends here, at the latest when all iterations are done.
            if let Some(stop) = run.end_iteration(self.phase(&state)) {
                return Ok(run.finish(stop));
            }
            self.step(&mut state, &mut run, rng);
        }
    }
}
