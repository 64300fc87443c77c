//! The per-iteration [`Observer`] hook and the [`Progress`] it receives.

/// Called after each iteration with the run's [`Progress`]; the hook for
/// progress bars and live convergence plots (the library itself prints nothing).
///
/// Every `FnMut(&Progress<'_>)` is an observer, and `()` is the observer that does nothing.
///
/// An observer may also end the run: [`Observer::stop_requested`], asked
/// right after each [`Observer::observe`], ends it with
/// [`StopReason::Stopped`](crate::StopReason::Stopped) (e.g. on Ctrl-C).
pub trait Observer {
    /// Receives the state after one iteration.
    fn observe(&mut self, progress: &Progress<'_>);

    /// Whether the run should stop after the iteration just observed
    /// (default: never).
    fn stop_requested(&self) -> bool {
        false
    }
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
