//! What a run returns: the [`OptimizationResult`], its convergence
//! [`HistoryPoint`]s and the [`StopReason`].

use std::time::Duration;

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
    /// The observer asked the run to stop ([`Observer::stop_requested`](crate::Observer::stop_requested)).
    Stopped,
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
