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
//! - A popped node may be revised before it is expanded
//!   ([`SearchProblem::revise`]): its state, cost and parent replaced, or
//!   the node dropped, as Lazy Theta* checks a sight line only when the node
//!   it leads to comes out of the queue. A revised node whose `f` rose goes
//!   back into the queue.
//! - After the goal test, an optional analytic expansion
//!   ([`SearchProblem::analytic_expansion`]) may finish the search with a
//!   path of its own from the expanded node to the goal.
//! - [`Limits`] bound the expansions, the nodes and the wall time (checked
//!   inside the loop); the search returns a typed [`Stop`].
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
//! use ddmr::search::{BestFirstSearch, Limits, Node, SearchProblem, Stop, Successors};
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
//! let Stop::Goal { node, .. } = outcome.stop else { panic!("the goal is reachable") };
//! assert_eq!(search.node(node).map(Node::g), Some(6.0));
//! let cells: Vec<_> = search.path(node).iter().map(|n| *n.state()).collect();
//! assert_eq!(cells.first(), Some(&(0, 0)));
//! assert_eq!(cells.len(), 7);
//! ```

use std::collections::hash_map::RandomState;
use std::collections::{BinaryHeap, HashMap};
use std::hash::{BuildHasher, Hash};
use std::time::Instant;

/// Expansions between two wall-clock reads, by default.
pub const DEFAULT_TIME_CHECK_INTERVAL: usize = 64;

/// The parent of the start node.
pub(crate) const NO_PARENT: u32 = u32::MAX;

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
    revised: bool,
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

    /// Called once for each node when it is first popped, before its goal
    /// test: keep it ([`Revision::Keep`], the default), replace its state,
    /// cost and parent ([`Revision::Replace`]; the state must keep its key),
    /// or drop it ([`Revision::Drop`]: its key is free to be reached again).
    /// `expanded` finds the expanded node filed under a key. A replaced node
    /// whose `f` (its new cost plus the heuristic it was queued with) rose
    /// goes back into the queue; else it is expanded at once.
    ///
    /// Lazy Theta* checks here the sight line to the parent it assumed when
    /// it queued the node, and otherwise takes the best expanded neighbour.
    fn revise(&mut self, node: &Node<Self::State>, expanded: &Expanded<'_, Self>) -> Revision<Self::State> {
        let _ = (node, expanded);
        Revision::Keep
    }

    /// Whether `state` is a goal; tested when the state is expanded.
    fn is_goal(&self, state: &Self::State) -> bool;

    /// Pushes the successors of `node` with their step costs into `out`.
    fn expand(&mut self, node: &Node<Self::State>, out: &mut Successors<'_, Self>);

    /// Tried at every expansion after the goal test: a path of the problem's
    /// own from `node` to the goal ends the search with
    /// [`Stop::Goal`]. `expansions` counts this one. The default never
    /// finishes.
    fn analytic_expansion(&mut self, node: &Node<Self::State>, expansions: usize) -> Option<Self::Finish> {
        let _ = (node, expansions);
        None
    }
}

/// What [`SearchProblem::revise`] makes of a popped node.
#[derive(Debug, Clone, PartialEq)]
pub enum Revision<S> {
    /// Expand it as it is.
    Keep,
    /// Replace its state (same key), its cost from the start and its parent
    /// (an expanded node, so the tree stays a tree).
    Replace {
        /// The new state.
        state: S,
        /// The new cost from the start.
        g: f64,
        /// The new parent.
        parent: NodeId,
    },
    /// Drop it without expanding it.
    Drop,
}

/// The expanded node filed under a key, if any.
type ExpandedOf<'a, K, S> = dyn Fn(&K) -> Option<(NodeId, &'a Node<S>)> + 'a;

/// Where [`SearchProblem::revise`] looks up the expanded nodes.
pub struct Expanded<'a, P: SearchProblem + ?Sized> {
    find: &'a ExpandedOf<'a, P::Key, P::State>,
}

impl<'a, P: SearchProblem + ?Sized> Expanded<'a, P> {
    /// The expanded node filed under `key` and its id, if that key was
    /// expanded.
    pub fn get(&self, key: &P::Key) -> Option<(NodeId, &'a Node<P::State>)> {
        (self.find)(key)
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

/// What the loop does with a node after [`SearchProblem::revise`].
enum Revised {
    Expand,
    /// Back into the queue, its `f` raised by this much.
    Requeue(f64),
    Dropped,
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

    /// Searches from `start` until a [`Stop`]. The containers are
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

    fn search(&mut self, problem: &mut P, start: P::State, limits: &Limits, expansions: &mut usize) -> Stop<P::Finish> {
        if limits.max_nodes == 0 {
            return Stop::NodeLimit;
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
            if !node.revised {
                match self.revise(problem, i) {
                    Revised::Expand => {}
                    Revised::Requeue(rise) => {
                        let g = self.nodes[i].g;
                        self.open.push(Entry::new(entry.f() + rise, g, entry.idx));
                        continue;
                    }
                    Revised::Dropped => continue,
                }
            }
            let node = &self.nodes[i];
            if !node.refined {
                let refined = problem.refined_heuristic(&node.state);
                let g = node.g;
                self.nodes[i].refined = true;
                if let Some(h) = refined {
                    let f = g + h;
                    if f > entry.f() + REQUEUE_TOLERANCE * f.abs().max(1.0) {
                        self.open.push(Entry::new(f, g, entry.idx));
                        continue;
                    }
                }
            }
            if limits.max_expansions.is_some_and(|m| *expansions >= m) {
                return Stop::IterationLimit;
            }
            if let Some(deadline) = limits.deadline
                && expansions.is_multiple_of(limits.time_check_interval)
                && Instant::now() >= deadline
            {
                return Stop::TimeLimit;
            }
            *expansions += 1;
            self.nodes[i].closed = true;
            let node = &self.nodes[i];
            let id = NodeId(entry.idx);
            if problem.is_goal(&node.state) {
                return Stop::Goal { node: id, finish: None };
            }
            if let Some(finish) = problem.analytic_expansion(node, *expansions) {
                return Stop::Goal {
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
                return Stop::NodeLimit;
            }
        }
        Stop::Exhausted
    }

    /// Runs [`SearchProblem::revise`] on node `i` (queued at `f = g + h`)
    /// and applies its answer.
    fn revise(&mut self, problem: &mut P, i: usize) -> Revised {
        let (nodes, best) = (&self.nodes, &self.best);
        let find = |k: &P::Key| {
            let &e = best.get(k)?;
            let n = &nodes[e as usize];
            n.closed.then_some((NodeId(e), n))
        };
        let revision = problem.revise(&nodes[i], &Expanded { find: &find });
        self.nodes[i].revised = true;
        match revision {
            Revision::Keep => Revised::Expand,
            Revision::Drop => {
                let key = problem.key(&self.nodes[i].state);
                self.best.remove(&key);
                Revised::Dropped
            }
            Revision::Replace { state, g, parent } => {
                let node = &mut self.nodes[i];
                let rise = g - node.g;
                node.state = state;
                node.g = g;
                node.parent = parent.0;
                if rise > REQUEUE_TOLERANCE * g.abs().max(1.0) {
                    Revised::Requeue(rise)
                } else {
                    Revised::Expand
                }
            }
        }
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
            revised: false,
            closed: false,
        });
        self.open.push(Entry::new(f, g, idx));
        self.best.insert(key, idx);
    }

    /// The node `id` of the last run (`None` for an id from no run of this
    /// search, or from an earlier, larger one).
    pub fn node(&self, id: NodeId) -> Option<&Node<P::State>> {
        self.nodes.get(id.index())
    }

    /// Every node of the last run, in creation order (the start first; a
    /// parent comes before its children unless [`SearchProblem::revise`]
    /// gave a child a parent created after it).
    pub fn nodes(&self) -> &[Node<P::State>] {
        &self.nodes
    }

    /// The nodes from the start to `id`, start first (empty for an id not
    /// from the last run).
    pub fn path(&self, id: NodeId) -> Vec<&Node<P::State>> {
        let mut out = Vec::new();
        let mut i = id.0;
        // A parent was expanded before its child, so the chain has no
        // cycle; the bound makes the walk end whatever the arena holds.
        while let Some(node) = self.nodes.get(i as usize) {
            out.push(node);
            if node.parent == NO_PARENT || out.len() > self.nodes.len() {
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

mod cost_to_go;
mod limits;
mod open;

use open::Entry;

pub use cost_to_go::{CostToGo, CostToGoError, DIAG, KNIGHT};
pub use limits::{Limits, SearchOutcome, Stop};

#[cfg(test)]
mod tests;
