//! A generic best-first (A*) search core, after Nav2 smac_planner's
//! `AStarAlgorithm<NodeT>`: the loop, the open list, the closed set and the
//! limits live here; the node type, its expansion, the heuristic and the goal
//! test come from a [`SearchProblem`]. Hybrid A* runs on it; a grid A* or
//! Theta* can too.
//!
//! - States are filed under a discrete [`SearchProblem::Key`] (a cell, or a
//!   cell and a heading bin): a key keeps only its cheapest state. A
//!   successor whose key was already expanded is dropped, one cheaper than
//!   the key's open state replaces it (the old queue entry goes stale and is
//!   skipped when popped).
//! - The open list is a binary heap ordered by `f = g + h`, ties broken
//!   towards the larger `g` (the deeper node), then towards the older node,
//!   so the order is total and the search deterministic.
//! - The heuristic may be refined lazily ([`SearchProblem::refined_heuristic`]):
//!   when a node is first popped its refined heuristic is computed and, if
//!   it raises `f`, the node goes back into the queue.
//! - After the goal test, an optional analytic expansion
//!   ([`SearchProblem::analytic_expansion`]) may finish the search with a
//!   path of its own from the expanded node to the goal.
//! - [`Limits`] bound the expansions, the nodes and the wall time (checked
//!   inside the loop); the search returns a typed [`StopReason`].
//!
//! Each key is expanded at most once, so on a finite key space the search
//! always ends; on an unbounded one, set [`Limits::with_max_expansions`].
//! With non-negative costs, one state per key and a consistent heuristic,
//! the first goal expanded is a cheapest one. Expanded keys are never
//! reopened, so an admissible but inconsistent heuristic, or several states
//! sharing a key (as in Hybrid A*), may give a costlier path.
//!
//! A 4-connected grid A* with the Manhattan heuristic:
//!
//! ```
//! use occupancy_grid::search::{BestFirstSearch, Limits, Node, SearchProblem, StopReason, Successors};
//!
//! struct Grid {
//!     rows: Vec<&'static [u8]>,
//!     goal: (i32, i32),
//! }
//!
//! impl SearchProblem for Grid {
//!     type State = (i32, i32);
//!     type Key = (i32, i32);
//!     type Finish = std::convert::Infallible;
//!     fn key(&self, s: &(i32, i32)) -> (i32, i32) {
//!         *s
//!     }
//!     fn heuristic(&self, s: &(i32, i32)) -> f64 {
//!         f64::from((self.goal.0 - s.0).abs() + (self.goal.1 - s.1).abs())
//!     }
//!     fn is_goal(&self, s: &(i32, i32)) -> bool {
//!         *s == self.goal
//!     }
//!     fn expand(&mut self, node: &Node<(i32, i32)>, out: &mut Successors<'_, Self>) {
//!         let (x, y) = *node.state();
//!         for (nx, ny) in [(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)] {
//!             let free = usize::try_from(ny).ok().and_then(|r| self.rows.get(r))
//!                 .and_then(|row| usize::try_from(nx).ok().and_then(|c| row.get(c)))
//!                 == Some(&b'.');
//!             if free {
//!                 out.push((nx, ny), 1.0);
//!             }
//!         }
//!     }
//! }
//!
//! let mut grid = Grid { rows: vec![b"....", b".##.", b"...#", b"#..."], goal: (3, 3) };
//! let mut search = BestFirstSearch::new();
//! let outcome = search.run(&mut grid, (0, 0), &Limits::new());
//! let StopReason::Goal { node, .. } = outcome.stop else { panic!("the goal is reachable") };
//! assert_eq!(search.node(node).map(Node::g), Some(6.0));
//! let cells: Vec<_> = search.path(node).iter().map(|n| *n.state()).collect();
//! assert_eq!(cells.first(), Some(&(0, 0)));
//! assert_eq!(cells.len(), 7);
//! ```

use std::cmp::Ordering;
use std::collections::hash_map::RandomState;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasher, Hash};
use std::time::{Duration, Instant};

/// Expansions between two wall-clock reads, by default.
pub const DEFAULT_TIME_CHECK_INTERVAL: usize = 64;

/// The parent of the start node.
const NO_PARENT: u32 = u32::MAX;

/// A refined `f` re-queues its node only when larger than the queued one by
/// more than this relative amount (rounding noise does not).
const REQUEUE_TOLERANCE: f64 = 1e-9;

/// The index of a node in a search's arena (in creation order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(u32);

impl NodeId {
    /// The index into [`BestFirstSearch::nodes`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A node of the search tree: a state, its cost from the start and its parent.
#[derive(Debug, Clone, PartialEq)]
pub struct Node<S> {
    state: S,
    g: f64,
    parent: u32,
    refined: bool,
    closed: bool,
}

impl<S> Node<S> {
    /// The problem's state.
    pub fn state(&self) -> &S {
        &self.state
    }

    /// The cost from the start.
    pub fn g(&self) -> f64 {
        self.g
    }

    /// The node this one was reached from; `None` for the start.
    pub fn parent(&self) -> Option<NodeId> {
        (self.parent != NO_PARENT).then_some(NodeId(self.parent))
    }

    /// Whether the node has been expanded.
    pub fn is_closed(&self) -> bool {
        self.closed
    }
}

/// What a best-first search searches: the states, their keys, expansion,
/// heuristic and goal test.
///
/// Costs must be non-negative and finite; heuristics are lower bounds on
/// the remaining cost (a successor with a NaN or infinite heuristic is a
/// dead end and is dropped).
pub trait SearchProblem {
    /// A state of the search (a cell, a continuous pose ...).
    type State;
    /// The discrete index a state is filed under; each key keeps one state.
    type Key: Copy + Eq + Hash;
    /// What [`analytic_expansion`](Self::analytic_expansion) returns to
    /// finish a search (use `std::convert::Infallible` without one).
    type Finish;

    /// The key of `state`.
    fn key(&self, state: &Self::State) -> Self::Key;

    /// A lower bound on the cost from `state` to a goal, computed for every
    /// successor.
    fn heuristic(&self, state: &Self::State) -> f64;

    /// A costlier, tighter heuristic computed once per node, when it is first
    /// popped (most generated nodes never are); `None` (the default) keeps
    /// [`heuristic`](Self::heuristic).
    fn refined_heuristic(&self, state: &Self::State) -> Option<f64> {
        let _ = state;
        None
    }

    /// Whether `state` is a goal; tested when the state is expanded.
    fn is_goal(&self, state: &Self::State) -> bool;

    /// Pushes the successors of `node` with their step costs into `out`.
    fn expand(&mut self, node: &Node<Self::State>, out: &mut Successors<'_, Self>);

    /// Tried at every expansion after the goal test: a path of the problem's
    /// own from `node` to the goal ends the search with
    /// [`StopReason::Goal`]. `expansions` counts this one. The default never
    /// finishes.
    fn analytic_expansion(&mut self, node: &Node<Self::State>, expansions: usize) -> Option<Self::Finish> {
        let _ = (node, expansions);
        None
    }
}

/// The best cost filed under a key and whether that key was expanded.
type BestOf<'a, K> = dyn Fn(&K) -> Option<(f64, bool)> + 'a;

/// Where [`SearchProblem::expand`] puts the successors of a node.
///
/// Successors are filed after `expand` returns, in push order. Before paying
/// for an expensive check (a collision test), [`improves`](Self::improves)
/// tells whether a successor with a given key and step cost could be kept.
pub struct Successors<'a, P: SearchProblem + ?Sized> {
    parent_g: f64,
    pending: &'a mut Vec<(P::State, f64)>,
    best: &'a BestOf<'a, P::Key>,
}

impl<P: SearchProblem + ?Sized> Successors<'_, P> {
    /// A successor reached from the expanded node at `step_cost`.
    pub fn push(&mut self, state: P::State, step_cost: f64) {
        self.pending.push((state, step_cost));
    }

    /// Whether a successor filed under `key` at `step_cost` would be kept:
    /// the key has not been expanded and holds no state as cheap. (Successors
    /// pushed during this expansion are not seen yet.)
    pub fn improves(&self, key: &P::Key, step_cost: f64) -> bool {
        let g = self.parent_g + step_cost;
        // Written as filing tests it, so NaN costs are treated alike.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        (self.best)(key).is_none_or(|(best_g, closed)| !closed && !(best_g <= g))
    }

    /// The expanded node's cost from the start.
    pub fn parent_g(&self) -> f64 {
        self.parent_g
    }
}

/// Bounds on a search. The default has none but the node arena's size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    max_expansions: Option<usize>,
    max_nodes: usize,
    deadline: Option<Instant>,
    time_check_interval: usize,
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

    /// Stop with [`StopReason::IterationLimit`] before expansion `n + 1`.
    #[must_use]
    pub fn with_max_expansions(mut self, n: usize) -> Self {
        self.max_expansions = Some(n);
        self
    }

    /// Stop with [`StopReason::NodeLimit`] rather than create more than `n`
    /// nodes (at most `u32::MAX - 1`, the default).
    #[must_use]
    pub fn with_max_nodes(mut self, n: usize) -> Self {
        self.max_nodes = n.min(NO_PARENT as usize);
        self
    }

    /// Stop with [`StopReason::TimeLimit`] once `deadline` has passed.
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
pub enum StopReason<F> {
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
    pub stop: StopReason<F>,
    /// Nodes expanded (goal tests done).
    pub expansions: usize,
}

/// An open-list entry: smallest `f` first, then the largest `g`, then the
/// oldest node.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    f: f64,
    g: f64,
    idx: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: the greatest entry is popped first.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&other.g))
            .then_with(|| other.idx.cmp(&self.idx))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The search's containers: node arena, best node per key, open list. Reuse
/// one value for several searches to keep the allocations.
#[derive(Debug, Clone)]
pub struct BestFirstSearch<P: SearchProblem, H = RandomState> {
    nodes: Vec<Node<P::State>>,
    best: HashMap<P::Key, u32, H>,
    open: BinaryHeap<Entry>,
    pending: Vec<(P::State, f64)>,
}

impl<P: SearchProblem> BestFirstSearch<P> {
    /// Empty containers with the standard hasher.
    pub fn new() -> Self {
        Self::with_capacity_and_hasher(0, RandomState::new())
    }
}

impl<P: SearchProblem> Default for BestFirstSearch<P> {
    fn default() -> Self {
        Self::new()
    }
}

impl<P: SearchProblem, H: BuildHasher> BestFirstSearch<P, H> {
    /// Containers with room for `capacity` nodes, hashing keys with `hasher`.
    pub fn with_capacity_and_hasher(capacity: usize, hasher: H) -> Self {
        Self {
            nodes: Vec::with_capacity(capacity),
            best: HashMap::with_capacity_and_hasher(capacity, hasher),
            open: BinaryHeap::with_capacity(capacity),
            pending: Vec::new(),
        }
    }

    /// Searches from `start` until a [`StopReason`]. The containers are
    /// cleared first; the tree stays readable until the next run. The start
    /// is queued whatever its heuristic (it is the first node, id 0).
    pub fn run(&mut self, problem: &mut P, start: P::State, limits: &Limits) -> SearchOutcome<P::Finish> {
        self.nodes.clear();
        self.best.clear();
        self.open.clear();
        let mut expansions = 0;
        let stop = self.search(problem, start, limits, &mut expansions);
        SearchOutcome { stop, expansions }
    }

    fn search(
        &mut self,
        problem: &mut P,
        start: P::State,
        limits: &Limits,
        expansions: &mut usize,
    ) -> StopReason<P::Finish> {
        if limits.max_nodes == 0 {
            return StopReason::NodeLimit;
        }
        let h = problem.heuristic(&start);
        let key = problem.key(&start);
        self.insert(key, start, 0.0, h, NO_PARENT);
        while let Some(entry) = self.open.pop() {
            let i = entry.idx as usize;
            let node = &self.nodes[i];
            if node.closed || self.best.get(&problem.key(&node.state)) != Some(&entry.idx) {
                continue;
            }
            if !node.refined {
                let refined = problem.refined_heuristic(&node.state);
                let g = node.g;
                self.nodes[i].refined = true;
                if let Some(h) = refined {
                    let f = g + h;
                    if f > entry.f + REQUEUE_TOLERANCE * f.abs().max(1.0) {
                        self.open.push(Entry { f, g, idx: entry.idx });
                        continue;
                    }
                }
            }
            if limits.max_expansions.is_some_and(|m| *expansions >= m) {
                return StopReason::IterationLimit;
            }
            if let Some(deadline) = limits.deadline
                && expansions.is_multiple_of(limits.time_check_interval)
                && Instant::now() >= deadline
            {
                return StopReason::TimeLimit;
            }
            *expansions += 1;
            self.nodes[i].closed = true;
            let node = &self.nodes[i];
            let id = NodeId(entry.idx);
            if problem.is_goal(&node.state) {
                return StopReason::Goal { node: id, finish: None };
            }
            if let Some(finish) = problem.analytic_expansion(node, *expansions) {
                return StopReason::Goal {
                    node: id,
                    finish: Some(finish),
                };
            }
            let (nodes, best) = (&self.nodes, &self.best);
            let lookup = |k: &P::Key| best.get(k).map(|&e| (nodes[e as usize].g, nodes[e as usize].closed));
            let mut out = Successors {
                parent_g: node.g,
                pending: &mut self.pending,
                best: &lookup,
            };
            problem.expand(node, &mut out);
            let parent_g = node.g;
            let mut pending = std::mem::take(&mut self.pending);
            let full = self.file(problem, &mut pending, parent_g, entry.idx, limits.max_nodes);
            self.pending = pending;
            if full {
                return StopReason::NodeLimit;
            }
        }
        StopReason::Exhausted
    }

    /// Files the successors of node `parent` in push order; true when the
    /// node limit stopped it.
    fn file(
        &mut self,
        problem: &P,
        pending: &mut Vec<(P::State, f64)>,
        parent_g: f64,
        parent: u32,
        max_nodes: usize,
    ) -> bool {
        for (state, step_cost) in pending.drain(..) {
            let g = parent_g + step_cost;
            let key = problem.key(&state);
            if let Some(&e) = self.best.get(&key) {
                let other = &self.nodes[e as usize];
                if other.closed || other.g <= g {
                    continue;
                }
            }
            let h = problem.heuristic(&state);
            if !h.is_finite() {
                continue;
            }
            if self.nodes.len() >= max_nodes {
                return true;
            }
            self.insert(key, state, g, g + h, parent);
        }
        false
    }

    fn insert(&mut self, key: P::Key, state: P::State, g: f64, f: f64, parent: u32) {
        // `max_nodes` is at most u32::MAX - 1, so the index fits.
        #[allow(clippy::cast_possible_truncation)]
        let idx = self.nodes.len() as u32;
        self.nodes.push(Node {
            state,
            g,
            parent,
            refined: false,
            closed: false,
        });
        self.open.push(Entry { f, g, idx });
        self.best.insert(key, idx);
    }

    /// The node `id` of the last run (`None` for an id from no run of this
    /// search, or from an earlier, larger one).
    pub fn node(&self, id: NodeId) -> Option<&Node<P::State>> {
        self.nodes.get(id.index())
    }

    /// Every node of the last run, in creation order (the start first; a
    /// parent always comes before its children).
    pub fn nodes(&self) -> &[Node<P::State>] {
        &self.nodes
    }

    /// The nodes from the start to `id`, start first (empty for an id not
    /// from the last run).
    pub fn path(&self, id: NodeId) -> Vec<&Node<P::State>> {
        let mut out = Vec::new();
        let mut i = id.0;
        // Parents have smaller indices, so this ends.
        while let Some(node) = self.nodes.get(i as usize) {
            out.push(node);
            if node.parent >= i {
                break;
            }
            i = node.parent;
        }
        out.reverse();
        out
    }

    /// Bytes held by the containers, from their capacities (the map's
    /// buckets estimated as hashbrown lays them out: at most 7/8 in use, one
    /// control byte each); the states' own heap data are not counted.
    pub fn memory_bytes(&self) -> usize {
        use core::mem::size_of;
        let buckets = self.best.capacity() * 8 / 7 + 16;
        self.nodes.capacity() * size_of::<Node<P::State>>()
            + buckets * (size_of::<P::Key>() + size_of::<u32>() + 1)
            + self.open.capacity() * size_of::<Entry>()
            + self.pending.capacity() * size_of::<(P::State, f64)>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded xorshift in [0, 1).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            #[allow(clippy::cast_precision_loss)]
            let u = (self.0 >> 11) as f64 / (1u64 << 53) as f64;
            u
        }
    }

    /// An 8-connected grid (diagonals cost sqrt 2, no corner cutting
    /// checks needed for the comparison) with an octile heuristic scaled by
    /// `weight`, counting expansions and refinements.
    struct Grid {
        w: i32,
        h: i32,
        blocked: Vec<bool>,
        goal: (i32, i32),
        weight: f64,
        refine: bool,
        refined: usize,
        analytic_at: Option<usize>,
        order: Vec<(i32, i32)>,
    }

    const MOVES: [(i32, i32, f64); 8] = [
        (1, 0, 1.0),
        (-1, 0, 1.0),
        (0, 1, 1.0),
        (0, -1, 1.0),
        (1, 1, core::f64::consts::SQRT_2),
        (1, -1, core::f64::consts::SQRT_2),
        (-1, 1, core::f64::consts::SQRT_2),
        (-1, -1, core::f64::consts::SQRT_2),
    ];

    impl Grid {
        fn random(rng: &mut Rng, w: i32, h: i32, density: f64) -> Self {
            #[allow(clippy::cast_sign_loss)]
            let blocked = (0..w * h).map(|_| rng.next() < density).collect();
            Self {
                w,
                h,
                blocked,
                goal: (w - 1, h - 1),
                weight: 1.0,
                refine: false,
                refined: 0,
                analytic_at: None,
                order: Vec::new(),
            }
        }

        fn free(&self, x: i32, y: i32) -> bool {
            #[allow(clippy::cast_sign_loss)]
            let i = (y * self.w + x) as usize;
            x >= 0 && y >= 0 && x < self.w && y < self.h && !self.blocked[i]
        }

        fn octile(&self, s: (i32, i32)) -> f64 {
            let dx = f64::from((self.goal.0 - s.0).abs());
            let dy = f64::from((self.goal.1 - s.1).abs());
            dx.max(dy) + (core::f64::consts::SQRT_2 - 1.0) * dx.min(dy)
        }

        /// Bellman-Ford: the exact cheapest cost from `start` to every cell.
        fn brute_force(&self, start: (i32, i32)) -> Vec<f64> {
            #[allow(clippy::cast_sign_loss)]
            let idx = |x: i32, y: i32| (y * self.w + x) as usize;
            let mut d = vec![f64::INFINITY; self.blocked.len()];
            d[idx(start.0, start.1)] = 0.0;
            for _ in 0..self.blocked.len() {
                let mut changed = false;
                for y in 0..self.h {
                    for x in 0..self.w {
                        if !self.free(x, y) || d[idx(x, y)].is_infinite() {
                            continue;
                        }
                        for (dx, dy, c) in MOVES {
                            let (nx, ny) = (x + dx, y + dy);
                            if self.free(nx, ny) && d[idx(x, y)] + c < d[idx(nx, ny)] - 1e-12 {
                                d[idx(nx, ny)] = d[idx(x, y)] + c;
                                changed = true;
                            }
                        }
                    }
                }
                if !changed {
                    break;
                }
            }
            d
        }
    }

    impl SearchProblem for Grid {
        type State = (i32, i32);
        type Key = (i32, i32);
        type Finish = &'static str;

        fn key(&self, s: &(i32, i32)) -> (i32, i32) {
            *s
        }

        fn heuristic(&self, s: &(i32, i32)) -> f64 {
            // With refinement on, the cheap heuristic is half the octile one.
            let scale = if self.refine { 0.5 } else { 1.0 };
            self.weight * scale * self.octile(*s)
        }

        fn refined_heuristic(&self, s: &(i32, i32)) -> Option<f64> {
            self.refine.then(|| self.weight * self.octile(*s))
        }

        fn is_goal(&self, s: &(i32, i32)) -> bool {
            *s == self.goal
        }

        fn expand(&mut self, node: &Node<(i32, i32)>, out: &mut Successors<'_, Self>) {
            let (x, y) = *node.state();
            self.order.push((x, y));
            if self.refine {
                self.refined += 1;
            }
            for (dx, dy, c) in MOVES {
                if self.free(x + dx, y + dy) && out.improves(&(x + dx, y + dy), c) {
                    out.push((x + dx, y + dy), c);
                }
            }
        }

        fn analytic_expansion(&mut self, _node: &Node<(i32, i32)>, expansions: usize) -> Option<&'static str> {
            (self.analytic_at == Some(expansions)).then_some("shot")
        }
    }

    fn at<P: SearchProblem>(search: &BestFirstSearch<P>, id: NodeId) -> &Node<P::State> {
        search.node(id).expect("an id of the last run")
    }

    fn check_path(search: &BestFirstSearch<Grid>, grid: &Grid, id: NodeId) {
        let path = search.path(id);
        assert_eq!(*path[0].state(), (0, 0));
        assert!(path[0].parent().is_none());
        let mut cost = 0.0;
        for w in path.windows(2) {
            let (a, b) = (*w[0].state(), *w[1].state());
            assert!(grid.free(b.0, b.1));
            let step = MOVES
                .iter()
                .find(|m| (a.0 + m.0, a.1 + m.1) == b)
                .expect("adjacent cells");
            cost += step.2;
        }
        assert!(
            (cost - at(search, id).g()).abs() < 1e-9,
            "{cost} vs {}",
            at(search, id).g()
        );
    }

    #[test]
    fn grid_shortest_paths_match_brute_force() {
        let mut rng = Rng(0x5eed_1234_abcd_0001);
        let mut search = BestFirstSearch::new();
        let mut reached = 0;
        for trial in 0..300 {
            #[allow(clippy::cast_possible_truncation)]
            let (w, h) = (2 + (rng.next() * 10.0) as i32, 2 + (rng.next() * 10.0) as i32);
            let density = 0.35 * rng.next();
            let mut grid = Grid::random(&mut rng, w, h, density);
            grid.blocked[0] = false;
            let goal = grid.goal;
            #[allow(clippy::cast_sign_loss)]
            let gi = (goal.1 * w + goal.0) as usize;
            grid.blocked[gi] = false;
            grid.refine = trial % 3 == 0;
            let exact = grid.brute_force((0, 0))[gi];
            let outcome = search.run(&mut grid, (0, 0), &Limits::new());
            match outcome.stop {
                StopReason::Goal { node, finish: None } => {
                    reached += 1;
                    let g = at(&search, node).g();
                    assert!((g - exact).abs() < 1e-9, "trial {trial}: found {g}, optimum {exact}");
                    check_path(&search, &grid, node);
                }
                StopReason::Exhausted => assert!(exact.is_infinite(), "trial {trial}: missed a path of {exact}"),
                other => panic!("trial {trial}: {other:?}"),
            }
            // No cell is expanded twice.
            let mut seen = grid.order.clone();
            seen.sort_unstable();
            seen.dedup();
            assert_eq!(seen.len(), grid.order.len());
            assert_eq!(outcome.expansions, grid.order.len() + usize::from(exact.is_finite()));
        }
        assert!(reached > 150, "too few reachable goals: {reached}");
    }

    #[test]
    fn inflated_heuristic_stays_within_its_weight() {
        // Weighted A* with weight w finds a path at most w times the optimum.
        let mut rng = Rng(99);
        let mut search = BestFirstSearch::new();
        let mut worse = 0;
        for _ in 0..100 {
            let mut grid = Grid::random(&mut rng, 12, 12, 0.3);
            grid.blocked[0] = false;
            grid.blocked[143] = false;
            grid.weight = 2.0;
            let exact = grid.brute_force((0, 0))[143];
            if let StopReason::Goal { node, .. } = search.run(&mut grid, (0, 0), &Limits::new()).stop {
                let g = at(&search, node).g();
                assert!(g >= exact - 1e-9 && g <= 2.0 * exact + 1e-9, "{g} vs {exact}");
                worse += usize::from(g > exact + 1e-9);
            }
        }
        // The bound is not vacuous: some paths are suboptimal.
        assert!(worse > 0);
    }

    #[test]
    fn limits_stop_with_their_reason() {
        let open = || {
            let mut g = Grid::random(&mut Rng(1), 30, 30, 0.0);
            g.goal = (40, 40); // outside: never reached
            g
        };
        let mut search = BestFirstSearch::new();
        let out = search.run(&mut open(), (0, 0), &Limits::new().with_max_expansions(17));
        assert_eq!(out.stop, StopReason::IterationLimit);
        assert_eq!(out.expansions, 17);
        let out = search.run(&mut open(), (0, 0), &Limits::new().with_max_nodes(40));
        assert_eq!(out.stop, StopReason::NodeLimit);
        assert_eq!(search.nodes().len(), 40);
        let out = search.run(&mut open(), (0, 0), &Limits::new().with_max_nodes(0));
        assert_eq!((out.stop, out.expansions), (StopReason::NodeLimit, 0));
        let past = Limits::new().with_deadline(Instant::now());
        let out = search.run(&mut open(), (0, 0), &past);
        assert_eq!((out.stop, out.expansions), (StopReason::TimeLimit, 0));
        // The clock is read every n-th expansion only.
        let out = search.run(&mut open(), (0, 0), &past.with_time_check_interval(5));
        assert_eq!(out.stop, StopReason::TimeLimit);
        assert_eq!(out.expansions, 0);
        let mut g = open();
        let out = search.run(&mut g, (0, 0), &Limits::new());
        assert_eq!((out.stop, out.expansions), (StopReason::Exhausted, 900));
        // A generous deadline does not stop a search that ends by itself.
        let out = search.run(
            &mut open(),
            (0, 0),
            &Limits::new().with_max_wall_time(Duration::from_secs(3600)),
        );
        assert_eq!(out.stop, StopReason::Exhausted);
    }

    /// An explicit graph: successors and heuristic by function, a goal,
    /// an optional sleep per expansion, and the `improves` answers for the
    /// probes at one state.
    struct Graph {
        edges: fn(u64) -> Vec<(u64, f64)>,
        h: fn(u64) -> f64,
        goal: u64,
        sleep: Duration,
        probe: (u64, Vec<(u64, f64)>),
        probed: Vec<bool>,
        order: Vec<(u64, f64)>,
    }

    impl Graph {
        fn new(edges: fn(u64) -> Vec<(u64, f64)>, h: fn(u64) -> f64, goal: u64) -> Self {
            Self {
                edges,
                h,
                goal,
                sleep: Duration::ZERO,
                probe: (u64::MAX, Vec::new()),
                probed: Vec::new(),
                order: Vec::new(),
            }
        }
    }

    impl SearchProblem for Graph {
        type State = u64;
        type Key = u64;
        type Finish = ();
        fn key(&self, s: &u64) -> u64 {
            *s
        }
        fn heuristic(&self, s: &u64) -> f64 {
            (self.h)(*s)
        }
        fn is_goal(&self, s: &u64) -> bool {
            *s == self.goal
        }
        fn expand(&mut self, node: &Node<u64>, out: &mut Successors<'_, Self>) {
            std::thread::sleep(self.sleep);
            self.order.push((*node.state(), node.g()));
            if *node.state() == self.probe.0 {
                self.probed = self.probe.1.iter().map(|(k, c)| out.improves(k, *c)).collect();
            }
            for (t, c) in (self.edges)(*node.state()) {
                out.push(t, c);
            }
        }
    }

    #[test]
    fn time_limit_is_checked_inside_the_loop() {
        // An endless line that sleeps per expansion.
        let mut line = Graph::new(|s| vec![(s + 1, 1.0)], |_| 0.0, u64::MAX);
        line.sleep = Duration::from_millis(1);
        let started = Instant::now();
        let limits = Limits::new()
            .with_max_wall_time(Duration::from_millis(30))
            .with_time_check_interval(4);
        let out = BestFirstSearch::new().run(&mut line, 0, &limits);
        assert_eq!(out.stop, StopReason::TimeLimit);
        assert!(
            out.expansions >= 4 && out.expansions.is_multiple_of(4),
            "{}",
            out.expansions
        );
        assert!(started.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn analytic_expansion_finishes_after_the_goal_test() {
        let mut grid = Grid::random(&mut Rng(3), 8, 8, 0.0);
        grid.analytic_at = Some(3);
        let mut search = BestFirstSearch::new();
        let out = search.run(&mut grid, (0, 0), &Limits::new());
        let StopReason::Goal { node, finish } = out.stop else {
            panic!("{:?}", out.stop)
        };
        assert_eq!((finish, out.expansions), (Some("shot"), 3));
        // The third expanded node finished the search before being expanded.
        assert_eq!(grid.order.len(), 2);
        assert!(at(&search, node).is_closed() && !grid.order.contains(at(&search, node).state()));
        // At the goal the goal test wins.
        let mut grid = Grid::random(&mut Rng(3), 1, 1, 0.0);
        grid.analytic_at = Some(1);
        let out = search.run(&mut grid, (0, 0), &Limits::new());
        assert!(matches!(out.stop, StopReason::Goal { finish: None, .. }));
    }

    #[test]
    fn refinement_requeues_and_keeps_the_optimum() {
        let mut grid = Grid::random(&mut Rng(5), 10, 10, 0.0);
        let mut plain = Grid::random(&mut Rng(5), 10, 10, 0.0);
        grid.refine = true;
        let mut search = BestFirstSearch::new();
        let a = search.run(&mut grid, (0, 0), &Limits::new());
        let ga = match a.stop {
            StopReason::Goal { node, .. } => at(&search, node).g(),
            other => panic!("{other:?}"),
        };
        let b = search.run(&mut plain, (0, 0), &Limits::new());
        let gb = match b.stop {
            StopReason::Goal { node, .. } => at(&search, node).g(),
            other => panic!("{other:?}"),
        };
        assert!((ga - gb).abs() < 1e-12);
        // Refining to the full octile heuristic expands exactly what it does directly.
        assert_eq!(grid.order, plain.order);
    }

    #[test]
    fn ties_go_to_the_deeper_then_the_older_node() {
        // From 0: 1 (g 1, h 2) and 2 (g 2, h 1) tie on f = 3; the deeper 2 is
        // expanded first. Then 3 and 4, both g 3, h 0, created in that order.
        let edges = |s| match s {
            0 => vec![(1, 1.0), (2, 2.0)],
            2 => vec![(3, 1.0), (4, 1.0)],
            _ => vec![],
        };
        let mut t = Graph::new(edges, |s| [3.0, 2.0, 1.0, 0.0, 0.0][s as usize], 9);
        let out = BestFirstSearch::new().run(&mut t, 0, &Limits::new());
        assert_eq!(out.stop, StopReason::Exhausted);
        let order: Vec<u64> = t.order.iter().map(|o| o.0).collect();
        assert_eq!(order, vec![0, 2, 3, 4, 1]);
    }

    #[test]
    fn expanded_keys_are_not_reopened_and_infinite_heuristics_are_dead_ends() {
        // 0 -> 1 (A) at 3, 0 -> 2 (B) at 1, B -> A at 1, A -> 3 (goal) at 1,
        // and 0 -> 4 at 0.5 with an infinite heuristic. h(B) = 2 is
        // admissible but not consistent: A is expanded first at g 3 (tie on
        // f = 3, deeper first) and the cheaper A through B comes too late.
        let edges = |s| match s {
            0 => vec![(1, 3.0), (2, 1.0), (4, 0.5)],
            2 => vec![(1, 1.0)],
            1 => vec![(3, 1.0)],
            _ => vec![],
        };
        let h = |s| {
            if s == 2 {
                2.0
            } else if s == 4 {
                f64::INFINITY
            } else {
                0.0
            }
        };
        let mut g = Graph::new(edges, h, 3);
        g.probe = (2, vec![(1, 1.0)]);
        let mut search = BestFirstSearch::new();
        let StopReason::Goal { node, .. } = search.run(&mut g, 0, &Limits::new()).stop else {
            panic!("the goal is reachable")
        };
        assert_eq!(g.order, vec![(0, 0.0), (1, 3.0), (2, 1.0)]);
        assert_eq!(g.probed, vec![false]);
        assert_eq!(at(&search, node).g(), 4.0);
        assert!(search.nodes().iter().all(|n| *n.state() != 4));
    }

    #[test]
    fn a_cheaper_state_replaces_an_open_one_and_expanded_keys_stay_closed() {
        // 0 -> 1 at 5 and 0 -> 2 at 1, 2 -> 1 at 1 (and back to the closed 0): key 1 is reached at 2.
        let edges = |s| match s {
            0 => vec![(1, 5.0), (2, 1.0)],
            2 => vec![(1, 1.0), (0, 0.0)],
            1 => vec![(3, 1.0)],
            _ => vec![],
        };
        let mut d = Graph::new(edges, |_| 0.0, 3);
        d.probe = (2, vec![(1, 1.0), (1, 4.0), (0, 0.0), (7, 100.0)]);
        let mut search = BestFirstSearch::new();
        let out = search.run(&mut d, 0, &Limits::new());
        let StopReason::Goal { node, .. } = out.stop else {
            panic!("{:?}", out.stop)
        };
        assert_eq!(d.probed, vec![true, false, false, true]);
        assert_eq!(d.order, vec![(0, 0.0), (2, 1.0), (1, 2.0)]);
        assert_eq!(at(&search, node).g(), 3.0);
        let states: Vec<u64> = search.path(node).iter().map(|n| *n.state()).collect();
        assert_eq!(states, vec![0, 2, 1, 3]);
        assert!(search.path(NodeId(99)).is_empty() && search.node(NodeId(99)).is_none());
        assert!(search.memory_bytes() > 0);
    }
}
