//! The state of one run ([`Run`]): evaluation counting, best-so-far,
//! history, stop rules and observer calls; what a [`Step`](crate::Step)
//! may call on it, and what only the driver calls.
//!
//! Determinism: every algorithm first computes (and repairs) all candidate
//! positions of an iteration, drawing all its random numbers, and only then
//! hands the whole population to [`Run::evaluate`]. Evaluation consumes no
//! random numbers and writes each fitness into its own slot, so serial and
//! parallel evaluation give identical runs.

use std::time::Instant;

use rand_chacha::ChaCha8Rng;

use crate::draws::random_population;
use crate::{
    Batch, Bounds, Budget, HistoryPoint, Objective, Observer, OptimizationResult, OptimizeError, Progress, RunOptions,
    StopReason,
};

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

/// The state of one run as a [`Step`](crate::Step) sees it: the box, the
/// budget, the evaluation count, the best point so far, and the one way to
/// evaluate candidates ([`Run::evaluate`], [`Run::evaluate_selected`]).
///
/// Only the driver (the [`Optimizer`](crate::Optimizer) implementation of
/// every `Step`) creates a `Run`, records its iterations (history, observer
/// calls, stop rules) and turns it into the result; a step reads it and
/// evaluates through it. The phases of a hybrid share one `Run`.
///
/// A call with slices of the wrong length (positions that are not whole
/// rows of [`Run::dim`] coordinates, one per fitness slot; a selection
/// flag per row; a candidate of [`Run::dim`] coordinates) evaluates or
/// repairs nothing, and the run ends after that step with
/// [`OptimizeError::StepShape`] naming the call and both lengths.
pub struct Run<'a> {
    objective: &'a dyn Objective,
    bounds: &'a Bounds,
    budget: &'a Budget,
    observer: &'a mut dyn Observer,
    algorithm: &'static str,
    options: RunOptions,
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
    /// The first call a step made with slices of the wrong length.
    misuse: Option<OptimizeError>,
    start: Instant,
}

impl<'a> Run<'a> {
    pub(crate) fn new(
        algorithm: &'static str,
        objective: &'a dyn Objective,
        bounds: &'a Bounds,
        budget: &'a Budget,
        options: RunOptions,
        observer: &'a mut dyn Observer,
    ) -> Self {
        Self {
            objective,
            bounds,
            budget,
            observer,
            algorithm,
            options,
            cap: budget.max_evaluations().unwrap_or(usize::MAX),
            evaluations: 0,
            best_value: f64::INFINITY,
            best_position: Vec::new(),
            history: Vec::with_capacity(history_reservation(budget)),
            iteration: 0,
            since_improvement: 0,
            improved: false,
            finite_seen: false,
            misuse: None,
            start: Instant::now(),
        }
    }

    /// The search box.
    #[must_use]
    pub fn bounds(&self) -> &'a Bounds {
        self.bounds
    }

    /// The budget: population, iterations and the early stops (which the
    /// driver applies; a step need not check them).
    #[must_use]
    pub fn budget(&self) -> &'a Budget {
        self.budget
    }

    /// The run's boundary handling and parallel evaluation.
    #[must_use]
    pub fn options(&self) -> RunOptions {
        self.options
    }

    /// Draws `budget.population()` points uniformly in the box (row by row,
    /// coordinate by coordinate, one draw each) and evaluates them: the
    /// initial population (row-major positions) and its fitness.
    pub fn initial_population(&mut self, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
        let positions = random_population(self.bounds, self.budget.population(), rng);
        let mut fitness = vec![0.0; self.budget.population()];
        self.evaluate(&positions, &mut fitness);
        (positions, fitness)
    }

    /// The dimension of the box: coordinates per candidate.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.bounds.dim()
    }

    /// Whether any evaluation so far returned a finite value.
    pub(crate) fn any_finite(&self) -> bool {
        self.finite_seen
    }

    /// The first call with slices of the wrong length, taken out of the run.
    pub(crate) fn take_misuse(&mut self) -> Option<OptimizeError> {
        self.misuse.take()
    }

    /// Keeps the first call with slices of the wrong length; returns
    /// whether the lengths fit.
    fn fits(&mut self, call: &'static str, given: usize, expected: usize) -> bool {
        if given != expected && self.misuse.is_none() {
            self.misuse = Some(OptimizeError::StepShape { call, given, expected });
        }
        given == expected
    }

    /// Objective evaluations counted so far (those beyond the evaluation
    /// limit are not made and not counted).
    #[must_use]
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The iteration being computed: 0 during [`Step::init`](crate::Step::init),
    /// then 1 for the first [`Step::step`](crate::Step::step) after the
    /// initial population, and so on.
    #[must_use]
    pub fn iteration(&self) -> usize {
        self.iteration
    }

    /// The best point evaluated so far (empty before the first counted evaluation).
    #[must_use]
    pub fn best_position(&self) -> &[f64] {
        &self.best_position
    }

    /// Its value (`+inf` before the first finite one).
    #[must_use]
    pub fn best_value(&self) -> f64 {
        self.best_value
    }

    /// Brings the candidate `x` (of [`Run::dim`] coordinates) into the box
    /// with the run's [`BoundaryHandling`](crate::BoundaryHandling): leaves
    /// a candidate inside untouched, draws from `rng` only with
    /// [`BoundaryHandling::Reinitialize`](crate::BoundaryHandling::Reinitialize)
    /// and only for coordinates outside, sets NaN to the interval's
    /// midpoint and an infinity to the bound on its side.
    #[inline]
    pub fn repair(&mut self, x: &mut [f64], rng: &mut ChaCha8Rng) {
        if !self.fits("Run::repair (coordinates of the candidate)", x.len(), self.dim()) {
            return;
        }
        // Most candidates are inside: a branch-free check first.
        let inside = x
            .iter()
            .zip(self.bounds.lower().iter().zip(self.bounds.upper()))
            .fold(true, |acc, (v, (lo, hi))| acc & (lo <= v) & (v <= hi));
        if !inside {
            crate::boundary::repair(self.options.boundary(), self.bounds, x, rng);
        }
    }

    /// Evaluates every row of `positions` (row-major, `fitness.len()` rows
    /// of [`Run::dim`] coordinates) into `fitness`, in one
    /// [`Objective::evaluate_batch`] call, and updates the evaluation count
    /// and the best point. Rows beyond the evaluation limit, in index
    /// order, are not evaluated and get `+inf`; NaN values become `+inf`.
    /// Draws no random numbers. The candidates should be inside the box
    /// (see [`Run::repair`]).
    pub fn evaluate(&mut self, positions: &[f64], fitness: &mut [f64]) {
        self.evaluate_selected(positions, fitness, None);
    }

    /// [`Run::evaluate`] for the rows whose `selected` flag is set (all rows
    /// when `None`; one flag per row): only those reach the objective, and
    /// only those count. Unselected rows get `+inf`.
    pub fn evaluate_selected(&mut self, positions: &[f64], fitness: &mut [f64], selected: Option<&[bool]>) {
        let d = self.dim();
        let rows_fit = self.fits(
            "Run::evaluate (position values, dim per fitness slot)",
            positions.len(),
            fitness.len().saturating_mul(d),
        );
        let flags_fit = selected.is_none_or(|sel| {
            self.fits(
                "Run::evaluate_selected (selection flags, one per fitness slot)",
                sel.len(),
                fitness.len(),
            )
        });
        if !(rows_fit && flags_fit) {
            fitness.fill(f64::INFINITY);
            return;
        }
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
                .evaluate_batch(batch.with_parallel(self.options.parallel()), out),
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
    /// evaluation limit, stall, the observer's request).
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
        } else if self.observer.stop_requested() {
            Some(StopReason::Stopped)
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
