//! The machinery every algorithm shares: the run state (evaluation counting,
//! best-so-far, history, stop rules, observer calls), population sampling,
//! index sampling and the repair of out-of-box candidates.
//!
//! Determinism: every algorithm first computes (and repairs) all candidate
//! positions of an iteration, drawing all its random numbers, and only then
//! hands the whole population to [`Run::evaluate`]. Evaluation consumes no
//! random numbers and writes each fitness into its own slot, so serial and
//! parallel evaluation give identical runs.

use std::time::Instant;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::{
    Batch, BoundaryHandling, Bounds, Budget, HistoryPoint, Objective, Observer, OptimizationResult, OptimizeError,
    Progress, StopReason,
};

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
        impl $crate::engine::HasCommon for $t {
            fn common(&self) -> $crate::engine::Common {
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

/// Checks that a parameter is finite and inside `[lo, hi]` (`open_lo`: strictly above `lo`).
pub(crate) fn check_param(
    algorithm: &'static str,
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    open_lo: bool,
    expected: &'static str,
) -> Result<f64, OptimizeError> {
    let above = if open_lo { value > lo } else { value >= lo };
    if value.is_finite() && above && value <= hi {
        Ok(value)
    } else {
        Err(OptimizeError::InvalidParameter {
            algorithm,
            name,
            value,
            expected,
        })
    }
}

/// Rejects a population smaller than `minimum`.
pub(crate) fn check_population(algorithm: &'static str, budget: &Budget, minimum: usize) -> Result<(), OptimizeError> {
    if budget.population() < minimum {
        Err(OptimizeError::PopulationTooSmall {
            algorithm,
            minimum,
            population: budget.population(),
        })
    } else {
        Ok(())
    }
}

/// A uniform draw in [0, 1).
#[inline]
pub(crate) fn unit(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// A uniform index in `0..n` (`n >= 1`). Unbiased, unlike `round(1 + (n - 1) rand)`
/// in several published codes, which picks the two end indices half as often
/// as the others.
#[inline]
pub(crate) fn index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    rng.random_range(0..n)
}

/// A uniform index in `0..n` other than `except` (`n >= 2`).
#[inline]
pub(crate) fn index_except(rng: &mut ChaCha8Rng, n: usize, except: usize) -> usize {
    let r = rng.random_range(0..n - 1);
    if r >= except { r + 1 } else { r }
}

/// A uniformly drawn ordered pair of distinct indices in `0..n` (`n >= 2`).
#[inline]
pub(crate) fn distinct_pair(rng: &mut ChaCha8Rng, n: usize) -> (usize, usize) {
    let a = rng.random_range(0..n);
    (a, index_except(rng, n, a))
}

/// `n` points drawn uniformly in the box, row-major (`n * dim` values).
fn random_population(bounds: &Bounds, n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let d = bounds.dim();
    let mut out = Vec::with_capacity(n * d);
    for _ in 0..n {
        for (lo, hi) in bounds.lower().iter().zip(bounds.upper()) {
            out.push(uniform_in(rng, *lo, *hi));
        }
    }
    out
}

/// A uniform draw in `[lo, hi]`.
#[inline]
pub(crate) fn uniform_in(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    // lo + (hi - lo) u can round up to exactly hi, never above it for u < 1;
    // the min() guards the last ulp anyway.
    (lo + (hi - lo) * unit(rng)).min(hi)
}

/// The most history points reserved up front (24 bytes each: 1.5 MiB); a
/// longer run grows its history as it goes.
const HISTORY_RESERVE_MAX: usize = 1 << 16;

/// History points reserved before a run: the initial population plus the
/// iterations that can run, the smaller of the budget's iterations and
/// what the evaluation limit pays for at a full population per iteration
/// (`ceil((max_evaluations - population) / population)`), at most
/// [`HISTORY_RESERVE_MAX`]. Only a reservation: an iteration that spends
/// fewer evaluations (CSA's rejection rule) may let more iterations run,
/// and the history then grows. Checked arithmetic throughout.
fn history_reservation(budget: &Budget) -> usize {
    let n = budget.population();
    let by_evaluations = budget
        .max_evaluations()
        .map_or(usize::MAX, |m| (m - n.min(m)).div_ceil(n));
    budget
        .iterations()
        .min(by_evaluations)
        .min(HISTORY_RESERVE_MAX)
        .saturating_add(1)
}

/// The state of one run, shared by the phases of a hybrid.
pub(crate) struct Run<'a> {
    objective: &'a dyn Objective,
    bounds: &'a Bounds,
    budget: &'a Budget,
    observer: &'a mut dyn Observer,
    algorithm: &'static str,
    common: Common,
    cap: usize,
    evaluations: usize,
    best_value: f64,
    best_position: Vec<f64>,
    history: Vec<HistoryPoint>,
    /// Iterations completed (the next one to record).
    iteration: usize,
    since_improvement: usize,
    improved: bool,
    /// Whether any counted evaluation so far returned a finite value.
    finite_seen: bool,
    start: Instant,
}

impl<'a> Run<'a> {
    pub(crate) fn new(
        algorithm: &'static str,
        objective: &'a dyn Objective,
        bounds: &'a Bounds,
        budget: &'a Budget,
        common: Common,
        observer: &'a mut dyn Observer,
    ) -> Self {
        Self {
            objective,
            bounds,
            budget,
            observer,
            algorithm,
            common,
            cap: budget.max_evaluations().unwrap_or(usize::MAX),
            evaluations: 0,
            best_value: f64::INFINITY,
            best_position: Vec::new(),
            history: Vec::with_capacity(history_reservation(budget)),
            iteration: 0,
            since_improvement: 0,
            improved: false,
            finite_seen: false,
            start: Instant::now(),
        }
    }

    pub(crate) fn bounds(&self) -> &'a Bounds {
        self.bounds
    }

    pub(crate) fn budget(&self) -> &'a Budget {
        self.budget
    }

    /// Draws `budget.population()` points uniformly in the box and evaluates
    /// them: the initial population (row-major positions) and its fitness.
    pub(crate) fn initial_population(&mut self, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
        let positions = random_population(self.bounds, self.budget.population(), rng);
        let mut fitness = vec![0.0; self.budget.population()];
        self.evaluate(&positions, &mut fitness);
        (positions, fitness)
    }

    pub(crate) fn dim(&self) -> usize {
        self.bounds.dim()
    }

    /// Whether any evaluation so far returned a finite value.
    pub(crate) fn any_finite(&self) -> bool {
        self.finite_seen
    }

    /// Evaluations made so far.
    pub(crate) fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The iteration about to be computed (1 for the first one after the initial population).
    pub(crate) fn iteration(&self) -> usize {
        self.iteration
    }

    pub(crate) fn best_position(&self) -> &[f64] {
        &self.best_position
    }

    /// The run's boundary handling.
    pub(crate) fn boundary(&self) -> BoundaryHandling {
        self.common.boundary
    }

    /// Repairs one candidate with the run's boundary handling.
    #[inline]
    pub(crate) fn repair(&self, x: &mut [f64], rng: &mut ChaCha8Rng) {
        // Most candidates are inside: a branch-free check first.
        let inside = x
            .iter()
            .zip(self.bounds.lower().iter().zip(self.bounds.upper()))
            .fold(true, |acc, (v, (lo, hi))| acc & (lo <= v) & (v <= hi));
        if !inside {
            crate::boundary::repair(self.common.boundary, self.bounds, x, rng);
        }
    }

    /// Evaluates every row of `positions` (row-major, `fitness.len()` rows) into `fitness`.
    pub(crate) fn evaluate(&mut self, positions: &[f64], fitness: &mut [f64]) {
        self.evaluate_selected(positions, fitness, None);
    }

    /// Evaluates the rows of `positions` whose `selected` flag is set (all rows
    /// when `None`). Rows beyond the evaluation limit, in index order, and
    /// unselected rows get `+inf`. NaN values become `+inf`.
    pub(crate) fn evaluate_selected(&mut self, positions: &[f64], fitness: &mut [f64], selected: Option<&[bool]>) {
        let d = self.dim();
        debug_assert_eq!(positions.len(), fitness.len() * d);
        let remaining = self.cap - self.evaluations;
        // `take[i]`: row i is evaluated. Computed without allocation in the common case.
        let (count, mask): (usize, Option<Vec<bool>>) = match selected {
            None => (fitness.len().min(remaining), None),
            Some(sel) => {
                let mut left = remaining;
                let take: Vec<bool> = sel
                    .iter()
                    .map(|&s| {
                        let t = s && left > 0;
                        if t {
                            left -= 1;
                        }
                        t
                    })
                    .collect();
                (remaining - left, Some(take))
            }
        };
        match &mask {
            None => {
                let (head, tail) = fitness.split_at_mut(count);
                self.evaluate_rows(&positions[..count * d], head);
                tail.fill(f64::INFINITY);
            }
            Some(take) => {
                // Only the selected rows go to the objective, as one batch.
                let picked: Vec<f64> = positions
                    .chunks_exact(d)
                    .zip(take)
                    .filter(|(_, t)| **t)
                    .flat_map(|(x, _)| x.iter().copied())
                    .collect();
                let mut values = vec![f64::INFINITY; count];
                self.evaluate_rows(&picked, &mut values);
                let mut next = values.into_iter();
                for (f, &t) in fitness.iter_mut().zip(take) {
                    *f = if t {
                        next.next().unwrap_or(f64::INFINITY)
                    } else {
                        f64::INFINITY
                    };
                }
            }
        }
        self.evaluations += count;
        for (i, &f) in fitness.iter().enumerate() {
            let counted = mask.as_ref().map_or(i < count, |m| m[i]);
            self.finite_seen |= counted && f.is_finite();
            if counted && (f < self.best_value || self.best_position.is_empty()) {
                if f < self.best_value {
                    self.improved = true;
                }
                self.best_value = f;
                self.best_position.clear();
                self.best_position.extend_from_slice(&positions[i * d..(i + 1) * d]);
            }
        }
    }

    /// Evaluates the `out.len()` rows of `positions` into `out` with one
    /// [`Objective::evaluate_batch`] call (parallel when the run asks for
    /// it); NaN values become `+inf`.
    fn evaluate_rows(&self, positions: &[f64], out: &mut [f64]) {
        if out.is_empty() {
            return;
        }
        match Batch::new(positions, self.dim()) {
            Ok(batch) => self
                .objective
                .evaluate_batch(batch.with_parallel(self.common.parallel), out),
            // Unreachable: the callers pass whole rows of the bounds' dimension.
            Err(_) => out.fill(f64::INFINITY),
        }
        for f in out.iter_mut() {
            if f.is_nan() {
                *f = f64::INFINITY;
            }
        }
    }

    /// Records the iteration just completed, calls the observer and decides
    /// whether the run stops (in this order: target, all iterations done,
    /// evaluation limit, stall).
    pub(crate) fn end_iteration(&mut self, phase: &'static str) -> Option<StopReason> {
        self.history.push(HistoryPoint {
            iteration: self.iteration,
            evaluations: self.evaluations,
            best_value: self.best_value,
        });
        self.observer.observe(&Progress {
            algorithm: self.algorithm,
            phase,
            iteration: self.iteration,
            iterations: self.budget.iterations(),
            evaluations: self.evaluations,
            best_value: self.best_value,
            best_position: &self.best_position,
        });
        if self.improved || self.iteration == 0 {
            self.since_improvement = 0;
        } else {
            self.since_improvement += 1;
        }
        self.improved = false;
        let done = self.iteration;
        self.iteration += 1;
        if self.budget.target().is_some_and(|t| self.best_value <= t) {
            Some(StopReason::Target)
        } else if done >= self.budget.iterations() {
            Some(StopReason::Iterations)
        } else if self.evaluations >= self.cap {
            Some(StopReason::MaxEvaluations)
        } else if self.budget.stall_limit().is_some_and(|s| self.since_improvement >= s) {
            Some(StopReason::Stall)
        } else {
            None
        }
    }

    /// The run's result.
    pub(crate) fn finish(self, stop_reason: StopReason) -> OptimizationResult {
        OptimizationResult {
            best_position: self.best_position,
            best_value: self.best_value,
            history: self.history,
            evaluations: self.evaluations,
            wall_time: self.start.elapsed(),
            stop_reason,
        }
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn index_except_is_uniform_over_the_others() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut counts = [0usize; 5];
        let n = 50_000;
        for _ in 0..n {
            counts[index_except(&mut rng, 5, 2)] += 1;
        }
        assert_eq!(counts[2], 0);
        // Each of the other four: expected 12,500, sd about 97; 5 sd of slack.
        for (i, &c) in counts.iter().enumerate().filter(|(i, _)| *i != 2) {
            assert!((c as f64 - 12_500.0).abs() < 500.0, "index {i}: {c}");
        }
    }

    #[test]
    fn distinct_pair_covers_every_ordered_pair() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut counts = [[0usize; 4]; 4];
        for _ in 0..48_000 {
            let (a, b) = distinct_pair(&mut rng, 4);
            counts[a][b] += 1;
        }
        // 12 ordered pairs, 4,000 each expected (sd about 60).
        for (a, row) in counts.iter().enumerate() {
            for (b, &c) in row.iter().enumerate() {
                if a == b {
                    assert_eq!(c, 0);
                } else {
                    assert!((c as f64 - 4_000.0).abs() < 300.0, "({a}, {b}): {c}");
                }
            }
        }
    }
}
