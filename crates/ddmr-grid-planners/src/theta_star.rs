//! [`ThetaStar`]: any-angle A* with line-of-sight parents.

use std::time::Instant;

use crate::cells::{
    Cell, CellHash, CellSpace, Coords, GRID_SEARCH, GridSearchConfig, NEIGHBOURS, TIE_BREAK, plan_on_cells,
};
use ddmr_occupancy_grid::PlanError;
use ddmr_occupancy_grid::Point;
use ddmr_occupancy_grid::{Capabilities, Plan, PlanRequest, PlanStats, Planner};
use ddmr_search::{BestFirstSearch, Expanded, Node, NodeId, Revision, SearchProblem, Successors};

/// Theta* (Nash, Daniel, Koenig and Felner, "Theta*: Any-Angle Path
/// Planning on Grids", AAAI 2007) on the world's inflated cells, in its lazy
/// form (Lazy Theta*: Nash, Koenig and Tovey, "Lazy Theta*: Any-Angle Path
/// Planning and Path Length Analysis in 3D", AAAI 2010), on the shared
/// best-first core ([`ddmr_search`]).
///
/// It expands the 8-connected cells like [`GridAStar`](crate::GridAStar),
/// but a successor `n` of `s` is queued with `s`'s own parent as its
/// parent, at cost `g(parent) + |parent - n|` (the paper's "path 2"),
/// without a sight check. The straight connection from that parent to `n`
/// is checked only when `n` comes out of the queue: one sight line per
/// expanded cell rather than one per successor. Should it be blocked, `n`
/// takes the expanded neighbour that reaches it cheapest as its parent
/// (the step between neighbouring cells is free) and, its cost having
/// risen, goes back into the queue. Paths therefore bend only where an
/// obstacle makes them, at any angle. The vertices are the exact start and
/// goal and cell centres; the heuristic is the straight distance to the
/// goal. Connections are checked by the exact cell traversal of the
/// inflated grid (every cell touched must be free). Theta* is not always
/// optimal: its paths can be a little longer than the shortest any-angle
/// path.
///
/// Planning, goal, statistics and moving obstacles are as for
/// [`GridAStar`](crate::GridAStar): positions only, every connection checked
/// against the moving obstacles at the arrival times it implies, each cell
/// expanded once at its earliest arrival.
///
/// **Costs.** With a cost penalty ([`GridSearchConfig::with_cost_penalty`])
/// every connection, the line-of-sight ones included, costs its length
/// plus the penalty times the cost integrated along it over the cells it
/// crosses ([`Costmap::cost_along`](ddmr_occupancy_grid::Costmap::cost_along) on
/// [`World::costmap`](ddmr_occupancy_grid::World::costmap)), so a shortcut through an
/// inflated zone pays for every cell of it. The triangle inequality then
/// no longer makes the parent's connection the cheaper one: both are
/// priced when a successor is made; the parent's, when it is the cheaper,
/// is queued and checked when popped, else the step from `s` is checked at
/// once. Path lengths and times stay geometric; with no penalty (the
/// default) costs are not read.
///
/// (On the search core: a successor via `s`'s parent can be cheaper than
/// `s` itself, so its step cost from `s` is negative; the core files it
/// like any other, and only its optimality argument, which Theta* does not
/// claim, needs non-negative steps. The check when popped is the core's
/// [`SearchProblem::revise`](ddmr_search::SearchProblem::revise).)
///
/// ```
/// use ddmr::grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
/// use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(4.0, 0.0), Point::new(5.0, 8.0), true)?;
/// let world = World::new(grid, 0.2)?;
/// let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 1.0, 0.0));
/// let theta = ThetaStar::new(GridSearchConfig::default()).plan(&request)?;
/// let grid_path = GridAStar::new(GridSearchConfig::default()).plan(&request)?;
/// assert!(world.path_is_free(&theta.path, 0.01));
/// assert!(theta.path.length() < grid_path.path.length());
/// // Straight from the start to the wall's top, round its corners, straight to the goal.
/// let poses = theta.path.poses();
/// assert!(poses[1..poses.len() - 1].iter().all(|p| p.y > 7.9 && (3.5..5.5).contains(&p.x)));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThetaStar {
    config: GridSearchConfig,
}

impl ThetaStar {
    /// A Theta* with `config`.
    pub fn new(config: GridSearchConfig) -> Self {
        Self { config }
    }

    /// The configuration.
    pub fn config(&self) -> &GridSearchConfig {
        &self.config
    }
}

/// A cell reached through its any-angle parent (the start is its own
/// parent), with the parent's search cost and path length and its own
/// path length (the search's `g` is the cost, which equals the path
/// length without a penalty). `checked` tells whether the connection from
/// the parent is known to be free; an unchecked one is checked when the
/// node comes out of the queue ([`SearchProblem::revise`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    cell: Coords,
    parent: Coords,
    parent_g: f64,
    parent_s: f64,
    s: f64,
    checked: bool,
}

struct Problem<'s, 'a, 'w> {
    space: &'s CellSpace<'a, 'w>,
    start: Point,
    goal: Point,
}

impl Problem<'_, '_, '_> {
    /// The vertex of a cell: the start or goal itself in theirs, else the centre.
    #[inline]
    fn vertex(&self, c: Coords) -> Point {
        if c == self.space.start_cell {
            self.start
        } else if c == self.space.goal_cell {
            self.goal
        } else {
            self.space.centre(c)
        }
    }

    /// Whether the robot can drive straight from `a` (at path length `s_a`)
    /// to `b` (at `s_b`). The sight line is traced from `b`: `b` is a
    /// neighbour of a cell that `a` sees, so a blocked line is usually
    /// blocked near `b`.
    #[inline]
    fn connects(&self, a: Point, s_a: f64, b: Point, s_b: f64) -> bool {
        self.space.line_of_sight(b, a) && self.space.clear_of_moving(a, s_a, b, s_b)
    }

    /// The successor in cell `n` (reached at path length `s`) of the node
    /// `st` through `st`'s own parent, unchecked.
    fn via_parent(st: &State, n: Coords, s: f64) -> State {
        State {
            cell: n,
            s,
            checked: false,
            ..*st
        }
    }
}

impl SearchProblem for Problem<'_, '_, '_> {
    type State = State;
    type Key = Cell;
    type Finish = std::convert::Infallible;

    fn key(&self, s: &State) -> Cell {
        self.space.key(s.cell)
    }

    #[inline]
    fn heuristic(&self, s: &State) -> f64 {
        (self.goal - self.vertex(s.cell)).norm() * TIE_BREAK
    }

    fn is_goal(&self, s: &State) -> bool {
        s.cell == self.space.goal_cell
    }

    /// Lazy Theta*'s check: a node queued through its parent's parent
    /// keeps that parent when the sight line is free; otherwise it takes
    /// the cheapest expanded neighbour as its parent (the straight step
    /// between neighbouring cells is free on the static map), or is
    /// dropped when moving obstacles block every such step.
    fn revise(&mut self, node: &Node<State>, expanded: &Expanded<'_, Self>) -> Revision<State> {
        let st = *node.state();
        if st.checked {
            return Revision::Keep;
        }
        let here = self.vertex(st.cell);
        if self.connects(self.vertex(st.parent), st.parent_s, here, st.s) {
            return Revision::Keep;
        }
        let mut best: Option<(State, f64, NodeId)> = None;
        for d in NEIGHBOURS {
            let Some(m) = self.space.step(st.cell, d) else { continue };
            let Some((id, n)) = expanded.get(&self.space.key(m)) else {
                continue;
            };
            let from = self.vertex(m);
            let len = (here - from).norm();
            let g = n.g() + self.space.traversal(from, here, len);
            if best.is_some_and(|(_, b, _)| b <= g) {
                continue;
            }
            let s_from = n.state().s;
            if self.space.clear_of_moving(from, s_from, here, s_from + len) {
                let state = State {
                    cell: st.cell,
                    parent: m,
                    parent_g: n.g(),
                    parent_s: s_from,
                    s: s_from + len,
                    checked: true,
                };
                best = Some((state, g, id));
            }
        }
        match best {
            Some((state, g, parent)) => Revision::Replace { state, g, parent },
            None => Revision::Drop,
        }
    }

    fn expand(&mut self, node: &Node<State>, out: &mut Successors<'_, Self>) {
        if self.space.cost_aware() {
            self.expand_with_costs(node, out);
            return;
        }
        let (s, g) = (*node.state(), node.g());
        let parent = self.vertex(s.parent);
        for d in NEIGHBOURS {
            let Some(n) = self.space.step(s.cell, d) else { continue };
            // Through the parent, checked when popped: never costlier than
            // the step from `s` (the triangle inequality), which the check
            // falls back on.
            let len = (self.vertex(n) - parent).norm();
            let via_parent = s.parent_g + len - g;
            if out.improves(&self.space.key(n), via_parent) {
                out.push(Self::via_parent(&s, n, s.parent_s + len), via_parent);
            }
        }
    }
}

impl Problem<'_, '_, '_> {
    /// [`SearchProblem::expand`] with a cost penalty: both connections
    /// priced with their costs; the parent's, when the cheaper, is queued
    /// unchecked, else the step from the node itself, checked now.
    fn expand_with_costs(&self, node: &Node<State>, out: &mut Successors<'_, Self>) {
        let (st, g) = (*node.state(), node.g());
        let here = self.vertex(st.cell);
        let parent = self.vertex(st.parent);
        for d in NEIGHBOURS {
            let Some(n) = self.space.step(st.cell, d) else { continue };
            let to = self.vertex(n);
            let key = self.space.key(n);
            let step = (to - here).norm();
            let own_cost = self.space.traversal(here, to, step);
            let len = (to - parent).norm();
            // A connection costs at least its length: the parent's cannot
            // improve if its length alone does not, and then its costs
            // along the sight line need not be traced.
            if st.parent != st.cell && out.improves(&key, st.parent_g + len - g) {
                let cost = st.parent_g + self.space.traversal(parent, to, len) - g;
                if cost <= own_cost {
                    if out.improves(&key, cost) {
                        out.push(Self::via_parent(&st, n, st.parent_s + len), cost);
                    }
                    continue;
                }
            }
            if out.improves(&key, own_cost) && self.connects(here, st.s, to, st.s + step) {
                let own = State {
                    cell: n,
                    parent: st.cell,
                    parent_g: g,
                    parent_s: st.s,
                    s: st.s + step,
                    checked: true,
                };
                out.push(own, own_cost);
            }
        }
    }
}

impl Planner for ThetaStar {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        plan_on_cells(request, &self.config, |space, started| self.search(space, started))
    }

    fn capabilities(&self) -> Capabilities {
        GRID_SEARCH
    }

    fn name(&self) -> &str {
        "Theta*"
    }
}

impl ThetaStar {
    /// The search from the start cell to the goal cell.
    fn search(&self, space: &CellSpace<'_, '_>, started: Instant) -> Result<Plan, PlanError> {
        let request = space.request;
        let (start, goal) = (request.start_point(), request.goal_point());
        let mut stats = PlanStats::new();
        let mut problem = Problem { space, start, goal };
        let root = State {
            cell: space.start_cell,
            parent: space.start_cell,
            parent_g: 0.0,
            parent_s: 0.0,
            s: 0.0,
            checked: true,
        };
        let mut search = BestFirstSearch::with_capacity_and_hasher(1024, CellHash);
        let outcome = search.run(&mut problem, root, &space.limits(started));
        let node = space.reached(&outcome, search.nodes().len(), started)?;
        // The any-angle parents are ancestors in the search tree: walk the
        // tree from the goal and keep each parent as it comes.
        let chain = search.path(node);
        let mut points = Vec::new();
        let mut arcs = Vec::new();
        let mut want = space.goal_cell;
        for n in chain.iter().rev() {
            let s = n.state();
            if s.cell == want {
                points.push(problem.vertex(s.cell));
                arcs.push(s.s);
                want = s.parent;
            }
        }
        points.reverse();
        arcs.reverse();
        stats.iterations = outcome.expansions;
        stats.nodes = search.nodes().len();
        if self.config.record_tree() {
            stats.tree_edges = search
                .nodes()
                .iter()
                .filter(|n| n.parent().is_some())
                .map(|n| (problem.vertex(n.state().parent), problem.vertex(n.state().cell)))
                .collect();
        }
        space.plan(&points, &arcs, stats, started)
    }
}
