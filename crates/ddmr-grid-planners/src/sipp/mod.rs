//! [`Sipp`]: Safe Interval Path Planning on a lattice over the inflated grid.

mod config;
mod intervals;
mod lattice;
mod path;
mod search;
mod start;

use std::f64::consts::SQRT_2;
use std::time::Instant;

use ddmr_occupancy_grid::{Capabilities, Plan, PlanError, PlanRequest, PlanStats, Planner, Point};
use ddmr_params::validate::{Expected, ParamError};
use ddmr_search::{BestFirstSearch, CostToGo, Stop};

pub use config::SippConfig;

use crate::cells::{CellHash, CellSpace, Coords, GridSearchConfig, no_path};
use intervals::{IntervalCache, MAX_SAMPLES, Timeline};
use lattice::Lattice;
use path::{Timed, finish};
use search::{Arrivals, FREE_HEADING, Problem, State, turn_table};

/// What SIPP promises: complete on its lattice and time steps, moving
/// obstacles avoided over the horizon; it plans the footprint's
/// circumscribed disc and ignores costs.
const SIPP: Capabilities = Capabilities::NONE.complete().time_aware();

/// The most search nodes (about 1 GB of them).
const MAX_NODES: usize = 1 << 24;

/// Safe Interval Path Planning (Phillips and Likhachev, "SIPP: Safe
/// Interval Path Planning for Dynamic Environments", ICRA 2011): A* over
/// `(cell, heading bin, safe interval)` with the earliest arrival time as
/// the cost, so the robot waits for a moving obstacle to pass where the
/// time-aware [`GridAStar`](crate::GridAStar) can only go round.
///
/// **Lattice.** SIPP searches its own lattice, not the map's cells: square
/// cells of `k x k` cells of the world's inflated grid, `k` the
/// [`cell_size`](SippConfig::cell_size) (default 0.2 m) over the map's
/// resolution, rounded down, at least 1. A lattice cell is free when every
/// grid cell under it is free in the inflated grid (the robot disc centred
/// anywhere in it clears the static map), so the static check is
/// conservative; 8-connected without cutting corners, a move between two
/// centres stays in free lattice cells. An axis-aligned passage of the
/// inflated grid `2 k - 1` cells wide always holds a row of free lattice
/// cells; narrower ones may not, so when the start's or the goal's lattice
/// cell is not free, or the two are not statically connected, `k` is
/// halved until they are (at `k = 1` the lattice is the inflated grid).
/// Why: a state space a `k^2` smaller (16 times at 0.05 m maps) for safe
/// intervals a little more conservative (the reach below grows with the
/// cell).
///
/// **Motions.** The robot drives forward between cell centres at the
/// request's [`nominal_speed`](PlanRequest::nominal_speed), only along its
/// heading, which is one of 8 bins (multiples of 45 degrees); it turns in
/// place at [`SippConfig::max_turn_rate`], and it waits. A move turns in
/// place to its direction (the shorter way), waits as long as the next
/// cell needs, then drives; the heading is kept in the state, as a
/// differential drive's turns take time, but turns are not states of their
/// own. An arrival in an interval with heading `h` at `t` is dropped when
/// an arrival in the same interval with another heading `h'` at `t'` has
/// `t' + turn(h', h) <= t` (its every successor is one of the other's, no
/// later), which halves the search without changing its optimum. The
/// robot starts wherever it is in its start cell (a replan mid-move starts
/// between centres): its first move turns to face a neighbour's centre and
/// drives there straight (free when the start cell's interval lasts until
/// the robot leaves the cell, the neighbour's from its entry, and, for a
/// diagonal drive that crosses a cell beside the step, that cell's over
/// the crossing), or drives to the centre of the start cell first, from
/// which the moves are as from every other cell. Footprints are planned as
/// their circumscribed disc.
///
/// **Safe intervals.** A lattice cell is unsafe at `t` when a moving
/// obstacle may come within the robot radius plus half the cell's diagonal
/// of the centre, so the robot anywhere in the cell is clear. The unsafe
/// spans are computed on a cell's first visit (and kept), over the
/// [`horizon`](SippConfig::horizon) from the request's start time
/// (default 30 s: a navigator replans long before; beyond it the obstacles
/// are not checked), conservatively: the obstacles are sampled every
/// [`time_step`](SippConfig::time_step) and bounded between samples by
/// their speed, jumps of looping obstacles included. The state of a cell
/// at the horizon's end is taken to last: a cell safe then has a last
/// interval without end, one unsafe then is unsafe forever. The spans
/// that end before the robot could reach the cell at all (driving
/// straight from its start cell at the nominal speed) are skipped: they
/// change no decision of the search.
///
/// **Moves.** A move from cell `a` to its neighbour `b` keeps the robot in
/// `a` for its first half and in `b` for its second, so it is free when
/// `a`'s interval lasts until the midpoint and one of `b`'s holds the
/// second half: the robot departs at the earliest time that allows it,
/// waiting in `a` (safe throughout, that is what the interval says). A
/// move is checked continuously in time by the intervals themselves.
///
/// **Goal.** A goal state is a lattice cell whose centre is within the
/// goal tolerance of the goal (or the goal's own cell), statically
/// connected to the goal, in an interval that stays safe for
/// [`goal_hold`](SippConfig::goal_hold) seconds (default 3) after the
/// arrival and the finish, or until the horizon's end when that comes
/// sooner: a navigator ends its run at the goal, and replans long before
/// the hold ends. With `goal_hold = None` it is the classic SIPP test: the
/// robot stops at the goal for ever, so the cell must be in its last
/// interval, safe from the arrival until the horizon's end and after it. From the goal's own cell the path drives on to the goal
/// itself, and with a goal heading tolerance it ends with a turn to the
/// goal heading; both come after the arrival time that is minimised.
///
/// **Optimality.** The heuristic is the larger of the straight-line
/// distance to the goal region and the static 16-connected cost-to-go on
/// the lattice ([`CostToGo`], less its largest value on the goal cells),
/// over the speed: consistent, so the first goal state expanded is the
/// earliest arrival on this lattice, headings and moves, under the
/// conservative intervals (up to grid A*'s `1e-7` tie-breaking weight,
/// which prefers the larger arrival time among equal estimates). Each
/// `(cell, heading, interval)` keeps its earliest arrival, and waiting
/// makes later arrivals in the same interval no better, so the search is
/// complete and optimal for its discretisation.
///
/// **Path.** The path's poses carry their times: a wait is two poses at
/// the same place with increasing times, a turn two poses at the same
/// place with different headings; moves are timed at the nominal speed.
/// So times do not follow `start_time + arc length / nominal_speed`, they
/// are later where the robot waits or turns. [`PlanStats::iterations`]
/// counts expansions (the request's iteration limit bounds them),
/// [`PlanStats::nodes`] the search nodes; the wall-time limit is a
/// deadline checked in every phase.
///
/// ```
/// use ddmr::grid_planners::{Sipp, SippConfig};
/// use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(4.0, 0.0), Point::new(5.0, 8.0), true)?;
/// let world = World::new(grid, 0.2)?;
/// let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 1.0, 0.0));
/// let plan = Sipp::new(SippConfig::default()).plan(&request)?;
/// assert!(plan.path.length() > 2.0 * 6.5); // round the wall's top at y = 8
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sipp {
    config: SippConfig,
}

impl Sipp {
    /// A SIPP planner with `config`.
    pub fn new(config: SippConfig) -> Self {
        Self { config }
    }

    /// The configuration.
    pub fn config(&self) -> &SippConfig {
        &self.config
    }
}

impl Planner for Sipp {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        request.validate()?;
        let steps = self.steps()?;
        let space = CellSpace::new(request, &GridSearchConfig::default(), started)?;
        self.search(&space, steps, started)
    }

    fn capabilities(&self) -> Capabilities {
        SIPP
    }

    fn name(&self) -> &str {
        "SIPP"
    }
}

/// The error for a search stopped by `stop` before or while searching.
fn stopped(request: &PlanRequest<'_>, stop: &Stop<()>, expansions: usize, nodes: usize, started: Instant) -> PlanError {
    no_path(stop, request, expansions, nodes, started)
}

impl Sipp {
    /// The number of prediction steps over the horizon.
    fn steps(&self) -> Result<usize, PlanError> {
        let (horizon, dt) = (self.config.horizon(), self.config.time_step());
        let n = (horizon / dt).ceil();
        #[allow(clippy::cast_precision_loss)]
        let max = MAX_SAMPLES as f64;
        if n.is_nan() || n > max {
            return Err(ParamError::new(
                "time_step",
                dt,
                Expected::AtLeast { min: horizon / max },
                "the horizon over the time step exceeds 2^20 samples: pass a coarser time_step or a shorter horizon",
            )
            .into());
        }
        // 1 <= n <= 2^20, so the cast is exact.
        Ok((n as usize).max(1))
    }

    /// The search on `space` with `steps` prediction steps.
    fn search(&self, space: &CellSpace<'_, '_>, steps: usize, started: Instant) -> Result<Plan, PlanError> {
        let request = space.request;
        let world = request.world;
        let deadline = request.limits.max_wall_time.and_then(|d| started.checked_add(d));
        let time_out = || stopped(request, &Stop::TimeLimit, 0, 0, started);
        let Some((lattice, ctg)) = choose_lattice(space, self.config.cell_size(), deadline) else {
            return Err(if deadline.is_some_and(|d| Instant::now() >= d) {
                time_out()
            } else {
                stopped(request, &Stop::Exhausted, 1, 1, started)
            });
        };
        let (start_cell, goal_cell) = lattice.ends;
        let lattice = &lattice.lattice;
        let goal = request.goal_point();
        let tolerance = request.goal_tolerance;
        let goal_ctg = goal_region_ctg(lattice, goal_cell, goal, &ctg, tolerance);
        let (t0, dt) = (request.start_time, self.config.time_step());
        let Some(timeline) = Timeline::new(world, t0, dt, steps, deadline) else {
            return Err(if deadline.is_some_and(|d| Instant::now() >= d) {
                time_out()
            } else {
                stopped(request, &Stop::NodeLimit, 0, 0, started)
            });
        };
        let reach = world.robot_radius() + 0.5 * SQRT_2 * lattice.side;
        let (rate, speed) = (self.config.max_turn_rate(), request.nominal_speed);
        let from = request.start_point();
        let mut cache = IntervalCache::new(
            &timeline,
            reach,
            (lattice.origin, lattice.side),
            (from, speed),
            (lattice.width, lattice.height),
            deadline,
        );
        // No goal cell safe at the horizon's end: no goal state at all.
        let mut open_goal = false;
        for_goal_cells(lattice, goal_cell, goal, &ctg, tolerance, |c| {
            if !open_goal {
                let (intervals, _) = cache.of(c, lattice.key(c));
                open_goal = intervals.last().is_some_and(|iv| iv.end == f64::INFINITY);
            }
        });
        if cache.stopped {
            return Err(time_out());
        }
        if !open_goal && self.config.goal_hold().is_none() {
            return Err(stopped(request, &Stop::Exhausted, 1, 1, started));
        }
        // The start state: the robot at its start pose, in its cell's
        // interval at the start time.
        let start = request.start;
        let mut timed = Timed::new(start, t0, 64);
        let (intervals, _) = cache.of(start_cell, lattice.key(start_cell));
        let Some((index, first)) = intervals
            .iter()
            .enumerate()
            .find(|(_, iv)| iv.start <= t0 && t0 <= iv.end)
        else {
            if cache.stopped {
                return Err(time_out());
            }
            return Err(space.blocked(started));
        };
        let root = State {
            cell: start_cell,
            heading: FREE_HEADING,
            // Below 2^20 + 1 intervals per cell.
            interval: index as u32,
            end: first.end,
            t: t0,
            turned: t0,
            depart: t0,
            theta: start.theta,
        };
        let mut problem = Problem {
            lattice,
            goal_cell,
            cache,
            ctg: &ctg,
            goal_ctg,
            goal,
            tolerance,
            speed,
            turn_rate: rate,
            start: request.start_point(),
            goal_hold: self.config.goal_hold(),
            horizon_end: timeline.end(),
            final_turn: if request.goal_heading_tolerance.is_some() {
                std::f64::consts::PI / rate
            } else {
                0.0
            },
            best: Arrivals::default(),
            turns: turn_table(std::f64::consts::FRAC_PI_4 / rate),
        };
        // Room for about two nodes per lattice cell (the bench's crossing
        // makes 1.06 per cell), so the containers seldom grow.
        let capacity = lattice.free.len().saturating_mul(2).clamp(4096, 1 << 16);
        let mut search = BestFirstSearch::with_capacity_and_hasher(capacity, CellHash);
        let mut limits = space.limits(started).with_max_nodes(MAX_NODES);
        if request.limits.max_iterations.is_none() {
            limits = limits.with_max_expansions(self.config.max_expansions());
        }
        let limits = if request.limits.max_iterations.is_none() {
            limits
        } else {
            limits.with_time_check_interval(16)
        };
        let outcome = search.run(&mut problem, root, &limits);
        let nodes = search.nodes().len();
        if problem.cache.stopped {
            let stop = if deadline.is_some_and(|d| Instant::now() >= d) {
                Stop::TimeLimit
            } else {
                Stop::NodeLimit
            };
            return Err(stopped(request, &stop, outcome.expansions, nodes, started));
        }
        let node = space.reached(&outcome, nodes, started)?;
        let chain = search.path(node);
        timed.follow(lattice, request.start_point(), &chain);
        finish(&mut timed, request, rate);
        let path = timed.into_path()?;
        let mut stats = PlanStats::new();
        stats.iterations = outcome.expansions;
        stats.nodes = nodes;
        if self.config.record_tree() {
            let all = search.nodes();
            stats.tree_edges = all
                .iter()
                .filter_map(|n| {
                    let p = all[n.parent()?.index()].state();
                    let c = n.state().cell;
                    (p.cell != c).then(|| (lattice.centre(p.cell), lattice.centre(c)))
                })
                .collect();
        }
        stats.wall_time = started.elapsed();
        Ok(Plan::new(path, stats))
    }
}

/// A lattice with its start and goal cells and the static cost-to-go
/// from the goal's cell, in lattice cells.
struct Chosen {
    lattice: Lattice,
    ends: (Coords, Coords),
}

/// The coarsest lattice of at most `cell_size` (halving its number of
/// grid cells per side down to one) whose start and goal cells are free
/// and statically connected, with the cost-to-go from the goal's cell;
/// `None` when the deadline passes or even the grid's cells do not
/// connect them.
fn choose_lattice(space: &CellSpace<'_, '_>, cell_size: f64, deadline: Option<Instant>) -> Option<(Chosen, Vec<f64>)> {
    let request = space.request;
    let cells = (cell_size / space.resolution() * (1.0 + 1e-9)).floor();
    // At least one, at most the map's larger side: the cast is exact.
    let most = space.width.max(space.height) as f64;
    let mut k = cells.clamp(1.0, most) as usize;
    loop {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return None;
        }
        let found = Lattice::new(space.inflated, k).and_then(|lattice| {
            let start = lattice.cell_of(request.start_point())?;
            let goal = lattice.cell_of(request.goal_point())?;
            if !lattice.is_free(start) || !lattice.is_free(goal) {
                return None;
            }
            let key = lattice.key(goal) as usize;
            let ctg = CostToGo::compute(&lattice.free, lattice.width, lattice.height, key, deadline)
                .ok()?
                .into_distances();
            ctg[lattice.key(start) as usize].is_finite().then_some((
                Chosen {
                    lattice,
                    ends: (start, goal),
                },
                ctg,
            ))
        });
        if found.is_some() || k == 1 {
            return found;
        }
        k /= 2;
    }
}

/// The largest static cost-to-go (in cells, finite) of the goal cells
/// ([`for_goal_cells`]): a goal cell is at most that far from the goal's
/// cell.
fn goal_region_ctg(lattice: &Lattice, goal_cell: Coords, goal: Point, ctg: &[f64], tolerance: f64) -> f64 {
    let mut most = 0.0f64;
    for_goal_cells(lattice, goal_cell, goal, ctg, tolerance, |c| {
        most = most.max(ctg[lattice.key(c) as usize]);
    });
    most
}

/// Calls `f` on every goal cell: the goal's own, and every cell whose
/// centre is within `tolerance` of the goal and whose static cost-to-go
/// is finite (statically connected to the goal).
fn for_goal_cells(
    lattice: &Lattice,
    goal_cell: Coords,
    goal: Point,
    ctg: &[f64],
    tolerance: f64,
    mut f: impl FnMut(Coords),
) {
    let side = lattice.side;
    let span = |v: f64, o: f64, n: usize| {
        let lo = ((v - tolerance - o) / side).floor().max(0.0);
        let hi = ((v + tolerance - o) / side).ceil().max(0.0);
        // Clamped to the lattice, so the casts are exact.
        (
            lo.min(n as f64) as usize,
            (hi.min(n as f64) as usize).min(n.saturating_sub(1)),
        )
    };
    let (x0, x1) = span(goal.x, lattice.origin.x, lattice.width);
    let (y0, y1) = span(goal.y, lattice.origin.y, lattice.height);
    f(goal_cell);
    for y in y0..=y1 {
        for x in x0..=x1 {
            // Inside the lattice: below the map's cell count, an i32 each.
            let c = (x as i32, y as i32);
            if c != goal_cell
                && ctg[lattice.key(c) as usize].is_finite()
                && (lattice.centre(c) - goal).norm() <= tolerance
            {
                f(c);
            }
        }
    }
}
