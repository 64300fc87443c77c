//! Bidirectional RRT (RRT-Connect, Kuffner and LaValle 2000), time-aware.

use ddmr_occupancy_grid::{Capabilities, Plan, PlanError, PlanRequest, Planner};
use rand_chacha::ChaCha8Rng;

use crate::BiRrtConfig;
use crate::query::Query;
use crate::tree::{NodeId, Tree, dist, heading};

/// RRT-Connect (Kuffner and LaValle, "RRT-Connect: an efficient approach to
/// single-query path planning", ICRA 2000), the bidirectional RRT of the
/// paper's section IV.B, MATLAB's `plannerBiRRT` and OMPL's `RRTConnect`.
///
/// One tree grows from the start, one from the goal. Each iteration draws a
/// uniform sample, EXTENDs one tree one step toward it, then grows the
/// other tree toward the new node: greedily until it reaches it or is
/// blocked (CONNECT, with [`connect_heuristic`](BiRrtConfig::connect_heuristic)
/// on, the default) or by one step (EXTEND). Then the trees swap roles.
/// When the trees meet, the path runs from the start through the meeting
/// node to the goal, which it reaches exactly.
///
/// **Time awareness.** The start tree's nodes carry arrival times and its
/// edges are validated in space-time, as in [`Rrt`](crate::Rrt). The goal
/// tree's arrival times are unknown until the trees meet, so its edges are
/// validated against the static map only (in the direction the robot will
/// drive them). When the trees meet, the goal-tree part of the joined path
/// is validated forward in time against the moving obstacles; if it fails,
/// the search goes on.
///
/// ```
/// use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
/// use ddmr::sampling_planners::{BiRrt, BiRrtConfig};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut grid = OccupancyGrid::new(200, 200, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(9.5, 0.0), Point::new(10.5, 15.0), true)?;
/// let world = World::new(grid, 0.2)?;
/// let request = PlanRequest::new(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(18.0, 2.0, 0.0));
///
/// let mut birrt = BiRrt::with_seed(BiRrtConfig::default().with_validation_distance(0.05)?, 7);
/// let plan = birrt.plan(&request)?;
/// let end = plan.path.last();
/// assert_eq!((end.x, end.y), (18.0, 2.0)); // the goal tree's root
/// assert!(world.path_is_free(&plan.path, 0.05));
/// assert!(plan.stats.nodes_goal_tree > 1);
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct BiRrt {
    config: BiRrtConfig,
    rng: ChaCha8Rng,
}

seeded_planner!(BiRrt, BiRrtConfig);

/// Outcome of one EXTEND step.
enum Extend {
    /// The edge was blocked (or the tree is full, or the target is a node).
    Trapped,
    /// A new node part of the way to the target.
    Advanced(NodeId),
    /// A new node at the target itself.
    Reached(NodeId),
}

/// The two trees; the start tree's costs are arc lengths from the start,
/// the goal tree's arc lengths to the goal.
struct Trees {
    start: Tree,
    goal: Tree,
}

impl Trees {
    fn tree(&self, from_start: bool) -> &Tree {
        if from_start { &self.start } else { &self.goal }
    }
}

/// One EXTEND of the start tree (`from_start`) or the goal tree from node
/// `near` toward `q`.
fn extend_from(s: &Query<'_, '_>, trees: &mut Trees, from_start: bool, near: NodeId, q: [f64; 2]) -> Extend {
    let tree = if from_start { &mut trees.start } else { &mut trees.goal };
    if tree.len() >= s.max_nodes {
        return Extend::Trapped;
    }
    let a = tree.point(near);
    let (b, reached) = s.steer(a, q);
    if b == a {
        return Extend::Trapped;
    }
    let free = if from_start {
        s.leave_free_timed(tree, near, b)
    } else {
        // Driven from the new node toward its parent, i.e. toward the goal,
        // turning at the parent toward the grandparent.
        s.edge_free_static(b, a)
            && (!s.checks_turns()
                || tree
                    .parent(near)
                    .is_none_or(|g| s.turn_free_static(a, heading(b, a), heading(a, tree.point(g)))))
    };
    if !free {
        return Extend::Trapped;
    }
    let id = tree.push(b, near);
    if reached {
        Extend::Reached(id)
    } else {
        Extend::Advanced(id)
    }
}

/// The joined path through start-tree node `s_id` and goal-tree node
/// `g_id` (at the same point), with its arc lengths, if the goal-tree part
/// is free of the moving obstacles at the times the robot would drive it.
fn join(s: &Query<'_, '_>, trees: &Trees, s_id: NodeId, g_id: NodeId) -> Option<(Vec<[f64; 2]>, Vec<f64>)> {
    let (st, gt) = (&trees.start, &trees.goal);
    let mut points = Vec::new();
    let mut costs = Vec::new();
    for id in st.path_to_root(s_id).into_iter().rev() {
        points.push(st.point(id));
        costs.push(st.cost(id));
    }
    let moving = s.has_moving_obstacles();
    let mut prev = st.point(s_id);
    let mut cost = st.cost(s_id);
    let mut cur = g_id;
    let mut arrival = if s.checks_turns() {
        s.arrival_heading(st, s_id)
    } else {
        0.0
    };
    while let Some(next) = gt.parent(cur) {
        let p = gt.point(next);
        let c = cost + dist(prev, p);
        if moving && !s.edge_free_moving(prev, cost, p, c) {
            return None;
        }
        if s.checks_turns() {
            // The turn where the trees meet is new; the goal tree's own
            // turns were checked against the static map as it grew.
            let h = heading(prev, p);
            let free = if cur == g_id {
                s.turn_free_timed(prev, arrival, h, cost)
            } else {
                !moving || s.turn_free_moving(prev, arrival, h, cost)
            };
            if !free {
                return None;
            }
            arrival = h;
        }
        points.push(p);
        costs.push(c);
        prev = p;
        cost = c;
        cur = next;
    }
    Some((points, costs))
}

impl Planner for BiRrt {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let s = Query::new(request, &self.config.common())?;
        let cap = s.max_nodes.min(4096);
        let mut trees = Trees {
            start: Tree::new(s.start, cap),
            goal: Tree::new(s.goal, cap),
        };
        if s.goal_reached(s.start) {
            return s.finish(&[s.start], &[0.0], s.stats(0, &trees.start, None));
        }
        let connect = self.config.connect_heuristic;
        // `a_is_start`: whether the tree that extends toward the sample this
        // iteration is the start tree.
        let mut a_is_start = true;
        let mut iterations = 0;
        let stop = loop {
            let nodes = trees.start.len().max(trees.goal.len());
            if let Some(stop) = s.should_stop(iterations, nodes) {
                break stop;
            }
            iterations += 1;
            let q = s.uniform(&mut self.rng);
            let (near, _) = trees.tree(a_is_start).nearest(q);
            let new_a = match extend_from(&s, &mut trees, a_is_start, near, q) {
                Extend::Trapped => None,
                Extend::Advanced(id) | Extend::Reached(id) => Some(id),
            };
            if let Some(new_a) = new_a {
                let target = trees.tree(a_is_start).point(new_a);
                let b_is_start = !a_is_start;
                let (mut near_b, _) = trees.tree(b_is_start).nearest(target);
                let met = loop {
                    match extend_from(&s, &mut trees, b_is_start, near_b, target) {
                        Extend::Trapped => break None,
                        Extend::Reached(id) => break Some(id),
                        // The new node is the other tree's nearest to the
                        // target now (it is closer than its parent was, and
                        // the parent was the nearest), so no search is needed.
                        Extend::Advanced(id) if connect => near_b = id,
                        Extend::Advanced(_) => break None,
                    }
                };
                if let Some(new_b) = met {
                    let (s_id, g_id) = if a_is_start { (new_a, new_b) } else { (new_b, new_a) };
                    if let Some((points, costs)) = join(&s, &trees, s_id, g_id) {
                        let stats = s.stats(iterations, &trees.start, Some(&trees.goal));
                        return s.finish(&points, &costs, stats);
                    }
                }
            }
            a_is_start = !a_is_start;
        };
        Err(s.no_path(stop, iterations, &trees.start, Some(&trees.goal)))
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities::NONE.randomised().time_aware().footprint_aware()
    }

    fn name(&self) -> &str {
        "BiRRT"
    }
}
