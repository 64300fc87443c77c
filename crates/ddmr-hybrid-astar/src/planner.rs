//! The Hybrid A* search (Dolgov, Thrun, Montemerlo and Diebel, "Practical
//! Search Techniques in Path Planning for Autonomous Driving", STAIR 2008,
//! and IJRR 29(5), 2010), behind the workspace's `Planner` trait.
//!
//! States are continuous poses; each is filed in a bin (square position
//! bin, heading bin), and a bin keeps only its cheapest state: a new state
//! in a bin whose state was already expanded is dropped, one cheaper than
//! the bin's open state replaces it. Successors come from arcs of one length
//! with a few curvatures in `[-1/R, 1/R]`, forward and (Reeds-Shepp model)
//! in reverse, each checked for collisions at its arrival times. Every few
//! expansions, and at every expansion near the goal, the analytic
//! Reeds-Shepp (or Dubins) curve to the goal is tried and, if free, ends the
//! search.
//!
//! The heuristic, times the cheapest cost per metre (and the optional
//! weight), is the largest of three lower bounds on the remaining length:
//! the obstacle-aware 2-D distance (module `heuristic`), the heading-aware
//! reach bound (`reach_bound`) and, when the goal heading is constrained,
//! the obstacle-free Reeds-Shepp / Dubins length less the largest such
//! length from inside the goal region to the goal (so reaching the region
//! anywhere is never underpriced). The curve length is evaluated lazily,
//! when a state is first popped from the queue (a state whose full
//! heuristic raises its priority goes back into the queue), since most
//! generated states are never expanded.
//!
//! With moving obstacles each state is checked at its time: its arc length
//! over the request's nominal speed after the start time. The planner then
//! cannot wait, and an obstacle crossing its way forces a detour, unless the
//! wait primitive is on ([`HybridAStarConfig::with_wait_step`]): a state
//! whose way on is blocked by a moving obstacle also gets a successor that
//! stays at its pose for one wait step, kept if the robot there is clear of
//! every moving obstacle for the whole step. A state's time is then its arc
//! length over the speed plus its waits, its bin key carries the number of
//! waits (so a later arrival is not pruned for an earlier one whose way is
//! blocked), a wait costs what driving forward for as long costs (`g` is
//! the arrival time in metres at the nominal speed, for plain forward
//! driving), and the returned path has each wait as two poses at one
//! position with increasing times, which the smoother keeps (module
//! `wait` has the rules and why). A wait primitive rather than safe
//! intervals: it keeps the search, its bins, heuristic and analytic
//! expansion as they are, and with waiting off (the default) nothing
//! changes, bit for bit.

mod analytic;
mod primitives;
mod problem;
mod reach;
mod reconstruct;
mod wait;

use std::hash::BuildHasherDefault;

use ddmr_occupancy_grid::StopReason;
use ddmr_occupancy_grid::{Capabilities, Plan, PlanError, PlanRequest, Planner};
use ddmr_search::{BestFirstSearch, Stop};

use crate::config::HybridAStarConfig;
use primitives::{position_bin, primitive_length};
use problem::{Problem, ROOT, Search, State};

/// The Hybrid A* planner.
///
/// ```
/// use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig};
/// use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// // A 20 m x 10 m map with a wall in the middle and a gap at the top.
/// let mut grid = OccupancyGrid::new(200, 100, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(9.5, 0.0), Point::new(10.5, 7.0), true)?;
/// let world = World::new(grid, 0.3)?;
/// let mut planner = HybridAStar::new(HybridAStarConfig::default().with_turning_radius(1.5)?);
/// let request = PlanRequest::new(&world, Pose2::new(3.0, 2.0, 0.0), Pose2::new(17.0, 2.0, 0.0))
///     .with_goal_tolerance(0.2)
///     .with_goal_heading_tolerance(Some(0.1));
/// let plan = planner.plan(&request)?;
/// assert!(request.is_goal_reached(&plan.path.last()));
/// assert!(plan.path.poses().iter().all(|p| p.y < 10.0));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Default)]
pub struct HybridAStar {
    config: HybridAStarConfig,
    last_memory: Option<usize>,
}

impl HybridAStar {
    /// A planner with the given (already validated) settings.
    pub fn new(config: HybridAStarConfig) -> Self {
        Self {
            config,
            last_memory: None,
        }
    }

    /// Bytes held at their largest by the last search that got past request
    /// validation (node arena, bin map, priority queue, the 2-D heuristic's
    /// tables including its construction temporaries, and the returned
    /// path), counted from the containers' capacities: an upper bound on the
    /// planner's own heap use, not counting the world. `None` before any
    /// such search.
    pub fn last_search_memory(&self) -> Option<usize> {
        self.last_memory
    }

    /// The settings.
    pub fn config(&self) -> &HybridAStarConfig {
        &self.config
    }

    /// The motion primitive length this planner would use on a map of
    /// `resolution` metres per cell (see [`HybridAStarConfig::with_primitive_length`]).
    ///
    /// # Errors
    /// `PlanError::InvalidParameter` when no primitive can leave a cell, or
    /// the set one cannot or is longer than a quarter circle.
    pub fn primitive_length_for(&self, resolution: f64) -> Result<f64, PlanError> {
        primitive_length(&self.config, resolution)
    }

    /// The position bin side this planner would use on a map of `resolution`
    /// metres per cell (see [`HybridAStarConfig::with_position_bin_size`]).
    ///
    /// # Errors
    /// As [`primitive_length_for`](Self::primitive_length_for), and
    /// `PlanError::InvalidParameter` for a set bin the primitives cannot
    /// leave, or one smaller than 1/256 of a cell (the bin index would overflow).
    pub fn position_bin_for(&self, resolution: f64) -> Result<f64, PlanError> {
        position_bin(&self.config, primitive_length(&self.config, resolution)?, resolution)
    }
}

impl Planner for HybridAStar {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        plan(&self.config, request, &mut self.last_memory)
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities::NONE
            .complete()
            .time_aware()
            .footprint_aware()
            .cost_aware()
    }

    fn name(&self) -> &str {
        if self.config.wait_step.is_some() && self.config.max_wait > 0.0 {
            "Hybrid A* (waits)"
        } else {
            "Hybrid A*"
        }
    }
}

/// Runs the search for `request` and, past validation, reports its memory use.
fn plan(config: &HybridAStarConfig, request: &PlanRequest<'_>, memory: &mut Option<usize>) -> Result<Plan, PlanError> {
    let mut problem = Problem::new(config, request)?;
    let mut search: Search<'_, '_, '_> =
        BestFirstSearch::with_capacity_and_hasher(1 << 12, BuildHasherDefault::default());
    let start = request.start;
    let result = if problem.obstacle_h.raw(start.x, start.y).is_infinite() {
        // The goal cannot be reached from the start in the inflated static map.
        Err(problem.failure(&search, 0, StopReason::Exhausted))
    } else {
        let root = State {
            pose: start,
            s: 0.0,
            prim: ROOT,
            waits: 0,
        };
        let limits = problem.limits();
        let outcome = search.run(&mut problem, root, &limits);
        let n = outcome.expansions;
        match outcome.stop {
            Stop::Goal { node, finish } => problem.finish(&search, node, finish, n),
            Stop::Exhausted => Err(problem.failure(&search, n, StopReason::Exhausted)),
            Stop::IterationLimit => Err(problem.failure(
                &search,
                n,
                StopReason::IterationLimit {
                    limit: limits.max_expansions().unwrap_or(usize::MAX),
                },
            )),
            Stop::TimeLimit => Err(problem.failure(&search, n, StopReason::TimeLimit)),
            Stop::NodeLimit => Err(problem.failure(
                &search,
                n,
                StopReason::NodeLimit {
                    limit: limits.max_nodes(),
                },
            )),
        }
    };
    *memory = Some(bytes(&search, &problem, result.as_ref().ok()));
    result
}

/// Bytes held by the search's containers (see [`HybridAStar::last_search_memory`]).
fn bytes(search: &Search<'_, '_, '_>, problem: &Problem<'_, '_, '_>, plan: Option<&Plan>) -> usize {
    let path = plan.map_or(0, |p| p.path.heap_bytes());
    search.memory_bytes() + problem.obstacle_h.peak_bytes() + path
}
