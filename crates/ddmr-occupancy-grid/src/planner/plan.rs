//! [`Plan`], [`PlanStats`] and [`StopReason`]: what a planner returns.

use std::fmt;
use std::time::Duration;

use ddmr_kinematics::Path;

use crate::Point;

/// Why a planner stopped without a path: the typed reason carried by
/// [`PlanError::NoPathFound`](crate::PlanError::NoPathFound).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum StopReason {
    /// The iteration limit (samples or expansions) was reached.
    IterationLimit {
        /// The limit in force.
        limit: usize,
    },
    /// The node (tree size or open-list) limit was reached.
    NodeLimit {
        /// The limit in force.
        limit: usize,
    },
    /// The wall-time limit was reached.
    TimeLimit,
    /// Every reachable state was explored: the goal is unreachable for this
    /// planner at its resolution.
    Exhausted,
    /// The only candidate (a straight segment, an analytic curve) is blocked.
    Blocked,
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::IterationLimit { limit } => write!(f, "reached the iteration limit ({limit})"),
            Self::NodeLimit { limit } => write!(f, "reached the node limit ({limit})"),
            Self::TimeLimit => f.write_str("reached the wall-time limit"),
            Self::Exhausted => f.write_str("explored every reachable state without reaching the goal"),
            Self::Blocked => f.write_str("the only candidate path is blocked"),
        }
    }
}

/// What a planner reports besides the path.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct PlanStats {
    /// Iterations performed (samples drawn, or nodes expanded).
    pub iterations: usize,
    /// Nodes in the (start) search tree.
    pub nodes: usize,
    /// Nodes in the goal tree of a bidirectional planner (0 otherwise).
    pub nodes_goal_tree: usize,
    /// Wall-clock planning time (with the `serde` feature, written as
    /// seconds by the crate's `serde_secs` module).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_secs"))]
    pub wall_time: Duration,
    /// The search tree's edges, for plotting (may be left empty).
    pub tree_edges: Vec<(Point, Point)>,
}

impl PlanStats {
    /// Empty statistics.
    pub fn new() -> Self {
        Self::default()
    }
}

/// A planner's result: the path and how it was found.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Plan {
    /// The path, after any post-processing the planner does.
    pub path: Path,
    /// Search statistics.
    pub stats: PlanStats,
    /// Length of the path before post-processing (smoothing, shortcutting), metres.
    pub raw_length: f64,
}

impl Plan {
    /// A plan whose raw length is the path's length.
    pub fn new(path: Path, stats: PlanStats) -> Self {
        let raw_length = path.length();
        Self {
            path,
            stats,
            raw_length,
        }
    }

    /// With the length measured before post-processing.
    #[must_use]
    pub fn with_raw_length(mut self, raw_length: f64) -> Self {
        self.raw_length = raw_length;
        self
    }
}
