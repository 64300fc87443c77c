//! The extension point of the crate, [`Step`] (one iteration of a
//! population algorithm), and the one generic driver that turns every step
//! into an [`Optimizer`].
//!
//! In the spirit of argmin's `Solver` run by its `Executor`: an algorithm
//! says how to build its state from the initial population ([`Step::init`])
//! and how to advance that state by one iteration ([`Step::step`]); it keeps
//! only its own update equations. Everything else is the driver's
//! ([`impl<S: Step> Optimizer for S`](Optimizer)): the dimension and
//! population checks, the check that the initial population has a finite
//! value, the [`Run`] with its evaluation count, best-so-far, history and
//! observer calls, the stop rules of the [`Budget`] (iterations, evaluation
//! limit, target, stall limit), the stop reason and the result.
//!
//! A hybrid composes steps: [`crate::Hbpo`] holds the state of a
//! [`crate::Bwoa`] step, then hands its population over to the state of a
//! [`crate::Pso`] step, and delegates each iteration to the one in force.

use rand_chacha::ChaCha8Rng;

use crate::checks::check_population;
use crate::problem::check_population_size;
use crate::run::Run;
use crate::{Bounds, Budget, Objective, Observer, OptimizationResult, OptimizeError, Optimizer, RunOptions};

/// One iteration of a population algorithm, as the generic driver runs it:
/// implementing `Step` makes a type an [`Optimizer`], with the budget and
/// stop rules, the history, the [`Observer`] calls and the
/// [`OptimizationResult`] of every optimizer of this crate.
///
/// Required: the name ([`Step::NAME`]), the state carried between
/// iterations ([`Step::State`]), how to build it ([`Step::init`]) and how to
/// advance it ([`Step::step`]). Two methods, not one: the state is the
/// step's own type, so only the step can build it. Everything else has a
/// default: [`Step::min_population`] (1), [`Step::phase`] (the name) and
/// [`Step::options`] (clamp at the bounds, serial evaluation).
///
/// What a step may do with the [`Run`]: read the box, the budget, the
/// dimension, the iteration, the evaluation count and the best point so
/// far; draw and evaluate the initial population
/// ([`Run::initial_population`]); repair candidates ([`Run::repair`]); and
/// evaluate them ([`Run::evaluate`], [`Run::evaluate_selected`]). Recording
/// an iteration, stopping and building the result are the driver's, which
/// does them after [`Step::init`] and after every [`Step::step`]; a step
/// need not check the budget (evaluations beyond its limit are not made and
/// cost `+inf`). If nothing [`Step::init`] evaluated is finite, the run
/// ends with [`OptimizeError::AllNonFinite`]. A step with its own boundary
/// or parallel setting keeps a [`RunOptions`] and returns it from
/// [`Step::options`].
///
/// The contract that keeps runs reproducible (same seed, same result bit
/// for bit, serial or parallel): a step draws every random number from the
/// `rng` it is given (including those of [`Run::repair`]), in an order that
/// depends only on its state and the values it has seen, and computes and
/// repairs all candidates of an iteration before it evaluates them through
/// [`Run::evaluate`] or [`Run::evaluate_selected`], which draw nothing and
/// write each value into its own slot. For the same bits on every CPU, a
/// step computes elementary functions with `libm`, not with the standard
/// library's `f64::ln`, `f64::cos`, ... The objective is to be evaluated
/// inside the box only: repair every candidate that may leave it.
///
/// A (1+1) evolution strategy with the 1/5 success rule, written outside
/// the crate and run through the driver with a budget, an observer and the
/// history:
///
/// ```
/// use ddmr::metaheuristics::{Bounds, Budget, Optimizer, Progress, Run, Step, StopReason};
/// use ddmr::rng::{RngExt, SeedableRng};
/// use ddmr::rng::ChaCha8Rng;
///
/// /// (1+1)-ES: one parent, one Gaussian mutant per iteration.
/// struct OnePlusOne;
///
/// struct State {
///     parent: Vec<f64>,
///     value: f64,
///     sigma: f64,
///     mutant: Vec<f64>,
/// }
///
/// impl Step for OnePlusOne {
///     const NAME: &'static str = "(1+1)-ES";
///     type State = State;
///
///     fn init(&self, run: &mut Run<'_>, rng: &mut ChaCha8Rng) -> State {
///         run.initial_population(rng);
///         let bounds = run.bounds();
///         State {
///             parent: run.best_position().to_vec(),
///             value: run.best_value(),
///             sigma: 0.3 * (bounds.upper()[0] - bounds.lower()[0]),
///             mutant: vec![0.0; run.dim()],
///         }
///     }
///
///     fn step(&self, s: &mut State, run: &mut Run<'_>, rng: &mut ChaCha8Rng) {
///         for (m, p) in s.mutant.iter_mut().zip(&s.parent) {
///             // Box-Muller: a standard normal from two uniforms (libm, as
///             // the standard library's `ln` and `cos` differ in the last
///             // bit between CPUs).
///             let (u1, u2) = (1.0 - rng.random::<f64>(), rng.random::<f64>());
///             *m = p + s.sigma * (-2.0 * ddmr::libm::log(u1)).sqrt() * ddmr::libm::cos(std::f64::consts::TAU * u2);
///         }
///         run.repair(&mut s.mutant, rng);
///         let mut value = [0.0];
///         run.evaluate(&s.mutant, &mut value);
///         if value[0] <= s.value {
///             s.parent.copy_from_slice(&s.mutant);
///             s.value = value[0];
///             s.sigma *= 1.5;
///         } else {
///             s.sigma *= ddmr::libm::pow(1.5, -0.25);
///         }
///     }
/// }
///
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let sphere = |x: &[f64]| x.iter().map(|v| (v - 1.0) * (v - 1.0)).sum::<f64>();
/// let bounds = Bounds::uniform(3, -5.0, 5.0)?;
/// let budget = Budget::new(10, 400)?.with_target(1e-10)?;
/// let mut seen = Vec::new();
/// let mut observer = |p: &Progress<'_>| seen.push((p.iteration, p.best_value));
/// let mut rng = ChaCha8Rng::seed_from_u64(5);
/// let result = OnePlusOne.minimize_observed(&sphere, &bounds, &budget, &mut rng, &mut observer)?;
///
/// // It reaches the minimum at (1, 1, 1) and stops there, before the 400 iterations.
/// assert_eq!(result.stop_reason, StopReason::Target);
/// assert!(result.best_value <= 1e-10);
/// assert!(result.best_position.iter().all(|x| (x - 1.0).abs() < 1e-4));
/// // The initial population of 10, then one evaluation per iteration.
/// assert_eq!(result.evaluations, 10 + result.iterations());
/// // The observer saw the initial population and every iteration, once each.
/// assert_eq!(seen.len(), result.history.len());
/// assert!(seen.iter().enumerate().all(|(i, (iteration, _))| *iteration == i));
/// // The history never gets worse.
/// assert!(result.history.windows(2).all(|w| w[1].best_value <= w[0].best_value));
/// // Same seed, same bits.
/// let again = OnePlusOne.minimize(&sphere, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(5))?;
/// assert_eq!(again.best_value.to_bits(), result.best_value.to_bits());
/// assert_eq!(OnePlusOne.name(), "(1+1)-ES");
/// # Ok(()) }
/// ```
pub trait Step {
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

    /// Draws and evaluates the initial population (iteration 0, usually with
    /// [`Run::initial_population`]) and builds the state from it.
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

    /// The boundary handling and parallel evaluation of the step's runs
    /// (default: [`RunOptions::default`], clamp and serial).
    fn options(&self) -> RunOptions {
        RunOptions::default()
    }
}

/// The generic driver: every [`Step`] is an [`Optimizer`]. It owns the
/// population check, the budget and stop rules, the history, the observer
/// calls and the result; the step only moves the population. A step that
/// called the [`Run`] with slices of the wrong length ends the run with
/// [`OptimizeError::StepShape`] right after that step.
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
        let mut run = Run::new(S::NAME, objective, bounds, budget, self.options(), observer);
        let mut state = self.init(&mut run, rng);
        if let Some(misuse) = run.take_misuse() {
            return Err(misuse);
        }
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
            if let Some(misuse) = run.take_misuse() {
                return Err(misuse);
            }
        }
    }
}
