//! The bounds of a search ([`Limits`]) and how it ended ([`Stop`],
//! [`SearchOutcome`]).

use std::time::{Duration, Instant};

use crate::{DEFAULT_TIME_CHECK_INTERVAL, NO_PARENT, NodeId};

/// Bounds on a search. The default has none but the node arena's size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    pub(crate) max_expansions: Option<usize>,
    pub(crate) max_nodes: usize,
    pub(crate) deadline: Option<Instant>,
    pub(crate) time_check_interval: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_expansions: None,
            max_nodes: NO_PARENT as usize,
            deadline: None,
            time_check_interval: DEFAULT_TIME_CHECK_INTERVAL,
        }
    }
}

impl Limits {
    /// No limits (same as `Default`).
    pub fn new() -> Self {
        Self::default()
    }

    /// Stop with [`Stop::IterationLimit`] before expansion `n + 1`.
    #[must_use]
    pub fn with_max_expansions(mut self, n: usize) -> Self {
        self.max_expansions = Some(n);
        self
    }

    /// Stop with [`Stop::NodeLimit`] rather than create more than `n`
    /// nodes (at most `u32::MAX - 1`, the default).
    #[must_use]
    pub fn with_max_nodes(mut self, n: usize) -> Self {
        self.max_nodes = n.min(NO_PARENT as usize);
        self
    }

    /// Stop with [`Stop::TimeLimit`] once `deadline` has passed.
    #[must_use]
    pub fn with_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Some(deadline);
        self
    }

    /// A deadline `duration` from now (none if that is beyond the clock's range).
    #[must_use]
    pub fn with_max_wall_time(mut self, duration: Duration) -> Self {
        self.deadline = Instant::now().checked_add(duration);
        self
    }

    /// The expansion limit, if any.
    pub fn max_expansions(&self) -> Option<usize> {
        self.max_expansions
    }

    /// The node limit.
    pub fn max_nodes(&self) -> usize {
        self.max_nodes
    }

    /// Read the clock before every `n`-th expansion (default
    /// [`DEFAULT_TIME_CHECK_INTERVAL`]; 0 counts as 1), starting with the first.
    #[must_use]
    pub fn with_time_check_interval(mut self, n: usize) -> Self {
        self.time_check_interval = n.max(1);
        self
    }
}

/// Why a search stopped.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stop<F> {
    /// `node` was a goal (`finish: None`) or its analytic expansion reached
    /// the goal (`finish: Some`).
    Goal {
        /// The last node of the search tree on the path.
        node: NodeId,
        /// The analytic expansion's path from `node`, if it ended the search.
        finish: Option<F>,
    },
    /// Every reachable key was expanded without reaching a goal.
    Exhausted,
    /// The expansion limit was reached.
    IterationLimit,
    /// The deadline passed.
    TimeLimit,
    /// The node limit was reached.
    NodeLimit,
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SearchOutcome<F> {
    /// Why it stopped.
    pub stop: Stop<F>,
    /// Nodes expanded (goal tests done).
    pub expansions: usize,
}
