//! [`GridAStar`]: A* on the 8-connected cells of the inflated grid.

use std::f64::consts::SQRT_2;
use std::time::Instant;

use crate::cells::{
    Cell, CellHash, CellSpace, Coords, GRID_SEARCH, GridSearchConfig, NEIGHBOURS, merge_straight_runs, plan_on_cells,
};
use crate::free_bits::FreeBits;
use crate::jump_points::{Jump, JumpPoints, run_cells};
use ddmr_occupancy_grid::PlanError;
use ddmr_occupancy_grid::Point;
use ddmr_occupancy_grid::{Capabilities, Plan, PlanRequest, PlanStats, Planner, StopReason};
use ddmr_search::{BestFirstSearch, Node, SearchProblem, Successors};

/// A* on the 8-connected grid of the world's inflated cells, on the
/// shared best-first core ([`ddmr_search`]): the cheapest path between
/// cell centres that never cuts a corner (a diagonal step needs both cells
/// beside it free), joined straight to the exact start and goal inside
/// their cells. Axis steps cost one cell side, diagonal steps `sqrt 2`
/// sides, and the octile distance is the (consistent) heuristic, so on the
/// static map the path is a shortest one on that graph.
///
/// The centre of the start cell is dropped when the start sees the next
/// centre in free cells, and so is the centre of the goal cell when the
/// point before it sees the goal: those centres are where the graph begins
/// and ends, and a robot between its cell's centre and the next one would
/// otherwise be sent back to the centre first. The path is then shorter
/// than the graph's by at most twice the two stubs (start to its centre,
/// centre to the goal), and arrives correspondingly earlier. With moving
/// obstacles the cut path is checked again at those earlier times; should
/// it fail, the graph's path (checked at its own times during the search)
/// is returned instead.
///
/// **Jump points.** On a static map without a cost penalty the search is a
/// jump-point search (Harabor and Grastien, AAAI 2011, in its variant
/// without corner cutting): of the many equally short orders of the same
/// moves it keeps one, sliding along straight and diagonal runs and queueing
/// only the cells where a run must turn (the ends of walls beside it and the
/// goal), so it finds a path of the same (shortest) length as the plain
/// search after a small fraction of the expansions; the path is then filled
/// in cell by cell. With moving obstacles or a cost penalty each cell is
/// expanded on its own, as below. Among equally promising cells the one
/// nearer the goal goes first (the heuristic's tie-breaking factor, then
/// the core's larger `g`).
///
/// **Costs.** With a cost penalty ([`GridSearchConfig::with_cost_penalty`])
/// a step costs its length plus the penalty times the cost along it, in
/// the world's cost layer ([`World::costmap`](ddmr_occupancy_grid::World::costmap)): half
/// a step in each of its two cells. The octile distance stays a lower
/// bound, so the path is a cheapest one on that graph: it keeps off walls
/// where a detour is cheaper than the inflation it would cross. Path
/// lengths and times stay geometric. With no penalty (the default) costs
/// are not read at all.
///
/// Like the sampling planners it plans positions: the goal heading and
/// `goal_heading_tolerance` are ignored, each pose heads along its segment,
/// and the path ends at the goal itself. Straight runs of steps are merged
/// into one segment. [`PlanStats::iterations`] counts expansions (the
/// request's iteration limit bounds them; there is no default limit, the
/// grid being finite).
///
/// **Moving obstacles.** Each step is checked with
/// [`World::segment_is_free_at`](ddmr_occupancy_grid::World::segment_is_free_at) at the
/// arrival times its path length implies (`start_time + length /
/// nominal_speed`), so the path avoids where the obstacles will be, and its
/// times are those it was checked at. A cell is expanded once, at its
/// earliest arrival: the search never waits, so an obstacle crossing the
/// only corridor can make it report [`StopReason::Exhausted`](ddmr_occupancy_grid::StopReason::Exhausted) although
/// waiting would have worked.
///
/// ```
/// use ddmr::grid_planners::{GridAStar, GridSearchConfig};
/// use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(4.0, 0.0), Point::new(5.0, 8.0), true)?;
/// let world = World::new(grid, 0.2)?;
/// let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 1.0, 0.0));
/// let plan = GridAStar::new(GridSearchConfig::default()).plan(&request)?;
/// assert!(world.path_is_free(&plan.path, 0.01));
/// assert!(plan.path.length() > 2.0 * 7.0); // round the wall's top at y = 8
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GridAStar {
    config: GridSearchConfig,
}

impl GridAStar {
    /// A grid A* with `config`.
    pub fn new(config: GridSearchConfig) -> Self {
        Self { config }
    }

    /// The configuration.
    pub fn config(&self) -> &GridSearchConfig {
        &self.config
    }
}

/// A cell reached at path length `s` from its cell centre's start stub
/// (the search's `g` is the cost, which equals `s` without a penalty).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Step {
    cell: Coords,
    s: f64,
}

/// The search on cell centres; path lengths along it are offset by the
/// start stub (start to its cell's centre).
struct Problem<'s, 'a, 'w> {
    space: &'s CellSpace<'a, 'w>,
    start_stub: f64,
    goal_centre: Point,
    goal_stub: f64,
}

impl Problem<'_, '_, '_> {
    /// Path length from the start to the centre of a cell reached at `s`
    /// from the start's cell centre.
    #[inline]
    fn arc(&self, s: f64) -> f64 {
        self.start_stub + s
    }
}

impl SearchProblem for Problem<'_, '_, '_> {
    type State = Step;
    type Key = Cell;
    type Finish = ();

    fn key(&self, c: &Step) -> Cell {
        self.space.key(c.cell)
    }

    #[inline]
    fn heuristic(&self, s: &Step) -> f64 {
        self.space.octile_to_goal(s.cell)
    }

    /// The goal cell ends the search in [`analytic_expansion`](Self::analytic_expansion),
    /// which knows the arrival time.
    fn is_goal(&self, _: &Step) -> bool {
        false
    }

    fn expand(&mut self, node: &Node<Step>, out: &mut Successors<'_, Self>) {
        let Step { cell: c, s } = *node.state();
        let res = self.space.resolution();
        let from = self.space.centre(c);
        for d in NEIGHBOURS {
            let Some(n) = self.space.step(c, d) else { continue };
            let step = if d.0 != 0 && d.1 != 0 { SQRT_2 * res } else { res };
            let to = self.space.centre(n);
            let cost = self.space.traversal(from, to, step);
            if !out.improves(&self.space.key(n), cost) {
                continue;
            }
            if !self.space.clear_of_moving(from, self.arc(s), to, self.arc(s + step)) {
                continue;
            }
            out.push(Step { cell: n, s: s + step }, cost);
        }
    }

    /// Reaching the goal cell finishes with the straight stub to the goal,
    /// if the moving obstacles leave it free at that time.
    fn analytic_expansion(&mut self, node: &Node<Step>, _: usize) -> Option<()> {
        let s = self.arc(node.state().s);
        (node.state().cell == self.space.goal_cell
            && self
                .space
                .clear_of_moving(self.goal_centre, s, self.space.request.goal_point(), s + self.goal_stub))
        .then_some(())
    }
}

impl Planner for GridAStar {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        plan_on_cells(request, &self.config, |space, started| self.search(space, started))
    }

    fn capabilities(&self) -> Capabilities {
        GRID_SEARCH
    }

    fn name(&self) -> &str {
        "grid A*"
    }
}

impl GridAStar {
    /// The search from the start cell to the goal cell.
    fn search(&self, space: &CellSpace<'_, '_>, started: Instant) -> Result<Plan, PlanError> {
        let request = space.request;
        let (start, goal) = (request.start_point(), request.goal_point());
        let mut stats = PlanStats::new();
        let start_centre = space.centre(space.start_cell);
        let goal_centre = space.centre(space.goal_cell);
        let mut problem = Problem {
            space,
            start_stub: (start_centre - start).norm(),
            goal_centre,
            goal_stub: (goal - goal_centre).norm(),
        };
        if !space.clear_of_moving(start, 0.0, start_centre, problem.start_stub) {
            return Err(space.blocked(started));
        }
        let (cells, expansions, nodes, tree) = if space.uniform_static() {
            jump_point_chain(space, started, self.config.record_tree())?
        } else {
            self.cell_chain(&mut problem, started)?
        };
        let mut points = Vec::with_capacity(cells.len() + 2);
        let mut arcs = Vec::with_capacity(cells.len() + 2);
        points.push(start);
        arcs.push(0.0);
        for &(cell, s) in &cells {
            points.push(space.centre(cell));
            arcs.push(problem.arc(s));
        }
        let end = arcs[arcs.len() - 1] + problem.goal_stub;
        points.push(goal);
        arcs.push(end);
        stats.iterations = expansions;
        stats.nodes = nodes;
        stats.tree_edges = tree;
        if let Some((mut cut, mut cut_arcs)) = cut_stubs(space, &points, &arcs) {
            merge_straight_runs(&mut cut, &mut cut_arcs);
            match space.plan(&cut, &cut_arcs, stats.clone(), started) {
                Err(PlanError::NoPathFound {
                    reason: StopReason::Blocked,
                    ..
                }) => {}
                done => return done,
            }
        }
        merge_straight_runs(&mut points, &mut arcs);
        space.plan(&points, &arcs, stats, started)
    }
}

impl GridAStar {
    /// A* on every cell (moving obstacles or costs): the cells from the
    /// start cell to the goal cell with their path lengths from the start
    /// cell's centre, the expansions, the nodes and the tree if recorded.
    fn cell_chain(&self, problem: &mut Problem<'_, '_, '_>, started: Instant) -> Result<Chain, PlanError> {
        let space = problem.space;
        let mut search = BestFirstSearch::with_capacity_and_hasher(1024, CellHash);
        let root = Step {
            cell: space.start_cell,
            s: 0.0,
        };
        let outcome = search.run(problem, root, &space.limits(started));
        let node = space.reached(&outcome, search.nodes().len(), started)?;
        let cells = search
            .path(node)
            .iter()
            .map(|n| (n.state().cell, n.state().s))
            .collect();
        let nodes = search.nodes();
        let tree = tree_edges(space, nodes, self.config.record_tree(), |s| s.cell);
        Ok((cells, outcome.expansions, nodes.len(), tree))
    }
}

/// The cells of a search's path with their path lengths from the start
/// cell's centre, its expansions, its nodes and its recorded tree.
type Chain = (Vec<(Coords, f64)>, usize, usize, Vec<(Point, Point)>);

/// [`JumpPoints`] on a static map without costs: its chain of jump points
/// filled in cell by cell (the same shape as A*'s chain, so the stubs are
/// cut alike), with the tree of jump points if recorded.
fn jump_point_chain(space: &CellSpace<'_, '_>, started: Instant, record_tree: bool) -> Result<Chain, PlanError> {
    let mut problem = JumpPoints {
        space,
        bits: FreeBits::new(space.inflated),
    };
    let mut search = BestFirstSearch::with_capacity_and_hasher(256, CellHash);
    let outcome = search.run(&mut problem, Jump::start(space.start_cell), &space.limits(started));
    let node = space.reached(&outcome, search.nodes().len(), started)?;
    let jumps = search.path(node);
    let mut cells = vec![(space.start_cell, 0.0)];
    for pair in jumps.windows(2) {
        let (a, b) = (pair[0].state(), pair[1].state());
        run_cells(a.cell, a.s, b.cell, space.resolution(), &mut cells);
    }
    let nodes = search.nodes();
    let tree = tree_edges(space, nodes, record_tree, |j| j.cell);
    Ok((cells, outcome.expansions, nodes.len(), tree))
}

/// Every edge of a search tree between cell centres when `record` is set
/// (else none).
fn tree_edges<S>(
    space: &CellSpace<'_, '_>,
    nodes: &[Node<S>],
    record: bool,
    cell: fn(&S) -> Coords,
) -> Vec<(Point, Point)> {
    if !record {
        return Vec::new();
    }
    nodes
        .iter()
        .filter_map(|n| {
            let p = nodes[n.parent()?.index()].state();
            Some((space.centre(cell(p)), space.centre(cell(n.state()))))
        })
        .collect()
}

/// The path `points` (start, the cell centres, goal; path lengths `arcs`)
/// without the centre of the start cell when the start sees the next
/// centre, and without the centre of the goal cell when the point before
/// it sees the goal (static sight lines on the inflated grid), or `None`
/// when neither can go. Those centres are where the search's graph
/// begins and ends, not places the path needs: a robot between its cell's
/// centre and the next one would otherwise be sent back to the centre
/// first. Path lengths after a cut shrink by what it saves, so the times
/// stay those of the nominal speed (the caller re-checks moving obstacles
/// at them).
fn cut_stubs(space: &CellSpace<'_, '_>, points: &[Point], arcs: &[f64]) -> Option<(Vec<Point>, Vec<f64>)> {
    // start, at least two centres, goal.
    if points.len() < 4 {
        return None;
    }
    let (mut p, mut a) = (points.to_vec(), arcs.to_vec());
    let mut changed = false;
    if space.line_of_sight(p[0], p[2]) {
        let saved = a[2] - (p[2] - p[0]).norm();
        p.remove(1);
        a.remove(1);
        for s in &mut a[1..] {
            *s -= saved;
        }
        changed = true;
    }
    let n = p.len();
    if n >= 3 && space.line_of_sight(p[n - 3], p[n - 1]) {
        a[n - 1] = a[n - 3] + (p[n - 1] - p[n - 3]).norm();
        p.remove(n - 2);
        a.remove(n - 2);
        changed = true;
    }
    // Rounding can leave a length a hair below the one before it; a path's
    // times never go back.
    for i in 1..a.len() {
        a[i] = a[i].max(a[i - 1]);
    }
    changed.then_some((p, a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_occupancy_grid::{OccupancyGrid, Pose2, World};

    fn open_world() -> World {
        let grid = OccupancyGrid::new(10, 10, 1.0, Point::origin()).expect("valid grid");
        World::new(grid, 0.0).expect("valid world")
    }

    /// A start between its cell's centre and the goal goes straight on,
    /// not back to the centre first (the graph's path would be 0.4 m back
    /// and 8 m forward).
    #[test]
    fn the_start_and_goal_cells_centres_are_cut_when_in_sight() {
        let world = open_world();
        let request = PlanRequest::new(&world, Pose2::new(0.9, 0.5, 0.0), Pose2::new(8.2, 0.5, 0.0));
        let plan = GridAStar::new(GridSearchConfig::default())
            .plan(&request)
            .expect("a path");
        let poses = plan.path.poses();
        assert_eq!(poses.len(), 2, "{poses:?}");
        assert!((plan.path.length() - 7.3).abs() < 1e-12, "{}", plan.path.length());
        assert!(
            poses[0].theta.abs() < 1e-12,
            "heads to the goal, not back: {}",
            poses[0].theta
        );
        // An L-shaped path: the start goes straight to the second centre.
        let request = PlanRequest::new(&world, Pose2::new(0.9, 0.9, 0.0), Pose2::new(0.5, 5.5, 0.0));
        let plan = GridAStar::new(GridSearchConfig::default())
            .plan(&request)
            .expect("a path");
        // Straight up the column is the only shortest graph path (0.57 m of
        // stub, then 5 m); cut, the start goes to the centre of (0, 1),
        // then straight up to the goal.
        let positions: Vec<Point> = plan.path.poses().iter().map(Pose2::position).collect();
        assert_eq!(
            positions,
            [Point::new(0.9, 0.9), Point::new(0.5, 1.5), Point::new(0.5, 5.5)]
        );
        assert!(
            (plan.path.length() - ((0.4f64 * 0.4 + 0.6 * 0.6).sqrt() + 4.0)).abs() < 1e-12,
            "{}",
            plan.path.length()
        );
    }
}
