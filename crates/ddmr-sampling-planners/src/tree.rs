//! A search tree: nodes with parent links and costs, indexed by a k-d tree
//! (kiddo) for the nearest node to a sample and, in RRT*'s trees, by a
//! uniform layout of buckets ([`buckets`]) for the neighbourhoods around a
//! new node.
//!
//! Memory is linear in the number of nodes: a point, a parent index and a
//! cost per node, the k-d tree's leaf buckets, and (for RRT* only) child
//! lists and the neighbour buckets.

mod buckets;

use kiddo::{KdTree, SquaredEuclidean};

/// Index of a node in its tree.
pub(crate) type NodeId = usize;

const NO_PARENT: u32 = u32::MAX;

/// No node (the end of a sibling list).
const NONE: u32 = u32::MAX;

/// Every node's children as an intrusive doubly linked list over node ids:
/// three indices per node and no allocation per node (a `Vec` of children
/// per node had cost RRT* about 4 % of its instructions in `malloc` and
/// `free`). A new child goes to the front of its parent's list.
#[derive(Debug, Clone, Default)]
struct Children {
    first: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
}

impl Children {
    fn with_capacity(capacity: usize) -> Self {
        Self {
            first: Vec::with_capacity(capacity),
            next: Vec::with_capacity(capacity),
            prev: Vec::with_capacity(capacity),
        }
    }

    /// A new node without children (and in no list yet).
    fn add_node(&mut self) {
        self.first.push(NONE);
        self.next.push(NONE);
        self.prev.push(NONE);
    }

    /// Puts `child` at the front of `parent`'s list.
    fn link(&mut self, parent: usize, child: usize) {
        let head = self.first[parent];
        self.next[child] = head;
        self.prev[child] = NONE;
        if head != NONE {
            self.prev[head as usize] = child as u32;
        }
        self.first[parent] = child as u32;
    }

    /// Takes `child` out of `parent`'s list.
    fn unlink(&mut self, parent: usize, child: usize) {
        let (prev, next) = (self.prev[child], self.next[child]);
        if prev == NONE {
            self.first[parent] = next;
        } else {
            self.next[prev as usize] = next;
        }
        if next != NONE {
            self.prev[next as usize] = prev;
        }
        self.next[child] = NONE;
        self.prev[child] = NONE;
    }

    /// The children of `id`, most recently linked first.
    fn of(&self, id: usize) -> impl Iterator<Item = usize> + '_ {
        let mut cur = self.first[id];
        core::iter::from_fn(move || {
            (cur != NONE).then(|| {
                let c = cur as usize;
                cur = self.next[c];
                c
            })
        })
    }
}

/// A tree rooted at its first node.
#[derive(Debug, Clone)]
pub(crate) struct Tree {
    points: Vec<[f64; 2]>,
    parents: Vec<u32>,
    /// Path length from the root along the tree, in metres.
    costs: Vec<f64>,
    /// Length of the edge from the parent, metres (0 at the root): kept so
    /// that re-costing a subtree adds it instead of recomputing `hypot`.
    lengths: Vec<f64>,
    /// Child lists, kept only when the tree is rewired (RRT*).
    children: Option<Children>,
    kd: KdTree<f64, 2>,
    /// The neighbourhood index, kept only when the tree is rewired (RRT*).
    buckets: Option<buckets::NeighbourBuckets>,
    /// Scratch of the buckets' queries: [`buckets::key`]s.
    found: Vec<u128>,
}

impl Tree {
    /// A tree holding only `root`, for RRT and BiRRT.
    pub(crate) fn new(root: [f64; 2], capacity: usize) -> Self {
        Self::build(root, capacity, None)
    }

    /// A tree holding only `root`, for RRT*: with child lists, so that
    /// [`Tree::reparent`] can update descendants, and the neighbour
    /// buckets for [`Tree::within`] and [`Tree::nearest_k`], over `area`
    /// (lower-left corner and size: the map's; it grows for points outside).
    pub(crate) fn rewired(root: [f64; 2], capacity: usize, area: ([f64; 2], [f64; 2])) -> Self {
        Self::build(root, capacity, Some(area))
    }

    fn build(root: [f64; 2], capacity: usize, rewired: Option<([f64; 2], [f64; 2])>) -> Self {
        let capacity = capacity.clamp(1, 1 << 16);
        let mut tree = Self {
            points: Vec::with_capacity(capacity),
            parents: Vec::with_capacity(capacity),
            costs: Vec::with_capacity(capacity),
            lengths: Vec::with_capacity(capacity),
            children: rewired.map(|_| Children::with_capacity(capacity)),
            kd: KdTree::with_capacity(capacity),
            buckets: rewired.map(|(lo, span)| buckets::NeighbourBuckets::new(lo, span)),
            found: Vec::new(),
        };
        tree.insert(root, NO_PARENT, 0.0, 0.0);
        tree
    }

    fn insert(&mut self, p: [f64; 2], parent: u32, cost: f64, length: f64) -> NodeId {
        let id = self.points.len();
        self.points.push(p);
        self.parents.push(parent);
        self.costs.push(cost);
        self.lengths.push(length);
        if let Some(children) = &mut self.children {
            children.add_node();
            if parent != NO_PARENT {
                children.link(parent as usize, id);
            }
        }
        self.kd.add(&p, id as u64);
        if let Some(buckets) = &mut self.buckets {
            buckets.insert(&self.points, id);
        }
        id
    }

    /// Number of nodes, root included.
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// Adds a node below `parent`; its cost is the parent's plus the edge length.
    pub(crate) fn push(&mut self, p: [f64; 2], parent: NodeId) -> NodeId {
        let length = dist(self.points[parent], p);
        self.insert(p, parent as u32, self.costs[parent] + length, length)
    }

    /// The node's position.
    pub(crate) fn point(&self, id: NodeId) -> [f64; 2] {
        self.points[id]
    }

    /// The node's parent, `None` for the root.
    pub(crate) fn parent(&self, id: NodeId) -> Option<NodeId> {
        let p = self.parents[id];
        (p != NO_PARENT).then_some(p as usize)
    }

    /// Path length from the root to the node along the tree.
    pub(crate) fn cost(&self, id: NodeId) -> f64 {
        self.costs[id]
    }

    /// Length of the edge into the node, `dist(point(parent), point(id))`
    /// bit for bit (0 at the root).
    pub(crate) fn edge_length(&self, id: NodeId) -> f64 {
        self.lengths[id]
    }

    /// The nearest node to `q` (Euclidean) and its distance.
    pub(crate) fn nearest(&self, q: [f64; 2]) -> (NodeId, f64) {
        let n = self.kd.nearest_one::<SquaredEuclidean>(&q);
        (n.item as usize, n.distance.sqrt())
    }

    /// Every node within `radius` of `q` (inclusive), with its distance,
    /// sorted by distance and then by index so that the order never depends
    /// on the index's internal layout.
    /// Into `out` (cleared first), reusing its allocation.
    pub(crate) fn within(&mut self, q: [f64; 2], radius: f64, out: &mut Vec<(NodeId, f64)>) {
        self.found.clear();
        match &self.buckets {
            Some(buckets) => buckets.within(q, radius, &mut self.found),
            // Not a rewired tree (no caller): every node, checked.
            None => self.found.extend(
                self.points
                    .iter()
                    .enumerate()
                    .map(|(i, &p)| buckets::key(buckets::dist2(q, p), i as u32))
                    .filter(|&k| buckets::unkey(k).1 <= radius * radius),
            ),
        }
        self.sorted_found(out);
    }

    /// The `k` nodes nearest to `q` (all of them if the tree is smaller),
    /// with their distances, sorted by distance and then by index (of
    /// nodes at equal distances, the lowest indices are the ones kept),
    /// into `out` (cleared first).
    pub(crate) fn nearest_k(&mut self, q: [f64; 2], k: usize, out: &mut Vec<(NodeId, f64)>) {
        match &mut self.buckets {
            Some(buckets) => buckets.nearest_k(q, k, &mut self.found),
            // Not a rewired tree (no caller): every node, sorted.
            None => {
                self.found.clear();
                self.found.extend(
                    self.points
                        .iter()
                        .enumerate()
                        .map(|(i, &p)| buckets::key(buckets::dist2(q, p), i as u32)),
                );
                self.found.sort_unstable();
                self.found.truncate(k);
            }
        }
        self.sorted_found(out);
    }

    /// The buckets' last answer with distances, sorted by distance and then
    /// by index (sorting keys of the distance's bits and the index, which
    /// order as the pairs do: distances are non-negative).
    fn sorted_found(&mut self, out: &mut Vec<(NodeId, f64)>) {
        for k in &mut self.found {
            let (id, d2) = buckets::unkey(*k);
            *k = buckets::key(d2.sqrt(), id);
        }
        self.found.sort_unstable();
        out.clear();
        out.extend(self.found.iter().map(|&k| {
            let (id, d) = buckets::unkey(k);
            (id as usize, d)
        }));
    }

    /// Node ids from `id` up to the root, `id` first.
    pub(crate) fn path_to_root(&self, id: NodeId) -> Vec<NodeId> {
        let mut out = vec![id];
        let mut cur = id;
        while let Some(p) = self.parent(cur) {
            out.push(p);
            cur = p;
        }
        out
    }

    /// The children of `id` (none without child lists), in no particular
    /// order.
    pub(crate) fn children(&self, id: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.children.iter().flat_map(move |c| c.of(id))
    }

    /// `id` and all its descendants, parents before children (siblings in
    /// no particular order). Needs child lists.
    #[cfg(test)]
    pub(crate) fn subtree(&self, id: NodeId) -> Vec<NodeId> {
        let mut out = Vec::new();
        self.subtree_into(id, &mut out);
        out
    }

    /// [`Tree::subtree`] into `out` (cleared first), reusing its
    /// allocation: RRT* asks for a subtree at every rewiring.
    pub(crate) fn subtree_into(&self, id: NodeId, out: &mut Vec<NodeId>) {
        out.clear();
        out.push(id);
        let Some(children) = &self.children else {
            return;
        };
        let mut k = 0;
        while k < out.len() {
            let n = out[k];
            out.extend(children.of(n));
            k += 1;
        }
    }

    /// Moves `id` below `new_parent` (RRT* rewiring) and updates the costs
    /// of `id` and every descendant. The caller guarantees `new_parent` is
    /// not in the subtree of `id`. Needs child lists. Leaves the subtree
    /// (`id` and its descendants, parents first), whose costs changed, in
    /// `nodes`.
    pub(crate) fn reparent(&mut self, id: NodeId, new_parent: NodeId, nodes: &mut Vec<NodeId>) {
        self.subtree_into(id, nodes);
        self.reparent_listed(id, new_parent, nodes);
    }

    /// [`Tree::reparent`] with the subtree of `id` already in `nodes`, as
    /// [`Tree::subtree_into`] left it (moving `id` changes no child list
    /// below it, so the list stays right).
    pub(crate) fn reparent_listed(&mut self, id: NodeId, new_parent: NodeId, nodes: &[NodeId]) {
        debug_assert_eq!(nodes.first(), Some(&id));
        let children = self
            .children
            .as_mut()
            .expect("internal: reparent is only called on trees with child lists");
        let old = self.parents[id];
        if old != NO_PARENT {
            children.unlink(old as usize, id);
        }
        children.link(new_parent, id);
        self.parents[id] = new_parent as u32;
        self.lengths[id] = dist(self.points[new_parent], self.points[id]);
        // Recompute along the subtree (parents first), so that every cost
        // stays exactly the sum of its edge lengths; only the edge into
        // `id` changed length.
        for &n in nodes {
            if let Some(p) = self.parent(n) {
                self.costs[n] = self.costs[p] + self.lengths[n];
            }
        }
    }

    /// Every edge `(parent, child)` of the tree, in node order.
    pub(crate) fn edges(&self) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
        (1..self.len()).filter_map(|i| self.parent(i).map(|p| (self.points[p], self.points[i])))
    }
}

/// The heading of the straight move from `a` to `b` (as
/// [`Path::from_points`](ddmr_occupancy_grid::Path::from_points) heads a pose).
#[inline]
pub(crate) fn heading(a: [f64; 2], b: [f64; 2]) -> f64 {
    libm::atan2(b[1] - a[1], b[0] - a[0])
}

/// Euclidean distance.
#[inline]
pub(crate) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    libm::hypot(b[0] - a[0], b[1] - a[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_tree(seed: u64, n: usize, track: bool) -> Tree {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut t = if track {
            Tree::rewired([0.0, 0.0], n, ([-50.0, -50.0], [100.0, 100.0]))
        } else {
            Tree::new([0.0, 0.0], n)
        };
        for _ in 1..n {
            let p = [rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0)];
            let (near, _) = t.nearest(p);
            t.push(p, near);
        }
        t
    }

    #[test]
    fn nearest_and_within_agree_with_brute_force() {
        let mut t = random_tree(7, 3000, true);
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..300 {
            let q = [rng.random_range(-60.0..60.0), rng.random_range(-60.0..60.0)];
            let (id, d) = t.nearest(q);
            let brute = (0..t.len()).map(|i| dist(t.point(i), q)).fold(f64::INFINITY, f64::min);
            assert_abs_diff_eq!(d, brute, epsilon = 1e-9);
            assert_abs_diff_eq!(dist(t.point(id), q), brute, epsilon = 1e-9);

            let r = rng.random_range(0.5..8.0);
            let mut found = Vec::new();
            t.within(q, r, &mut found);
            let got: Vec<NodeId> = found.into_iter().map(|(i, _)| i).collect();
            let mut want: Vec<(NodeId, f64)> = (0..t.len())
                .map(|i| (i, dist(t.point(i), q)))
                .filter(|&(_, d)| d <= r)
                .collect();
            want.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            let want: Vec<NodeId> = want.into_iter().map(|(i, _)| i).collect();
            assert_eq!(got, want);
        }
    }

    #[test]
    fn nearest_k_agrees_with_brute_force() {
        let mut t = random_tree(11, 2000, true);
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for k in [1, 5, 37, 2500] {
            let q = [rng.random_range(-60.0..60.0), rng.random_range(-60.0..60.0)];
            let mut got = Vec::new();
            t.nearest_k(q, k, &mut got);
            let mut want: Vec<f64> = (0..t.len()).map(|i| dist(t.point(i), q)).collect();
            want.sort_by(f64::total_cmp);
            want.truncate(k);
            assert_eq!(got.len(), want.len());
            for ((i, d), w) in got.iter().zip(&want) {
                assert_abs_diff_eq!(*d, *w, epsilon = 1e-9);
                assert_abs_diff_eq!(dist(t.point(*i), q), *w, epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn costs_are_path_lengths_and_paths_end_at_the_root() {
        let t = random_tree(3, 500, false);
        for id in [1, 17, 250, 499] {
            let path = t.path_to_root(id);
            assert_eq!(path[0], id);
            assert_eq!(*path.last().unwrap(), 0);
            let len: f64 = path.windows(2).map(|w| dist(t.point(w[0]), t.point(w[1]))).sum();
            assert_abs_diff_eq!(t.cost(id), len, epsilon = 1e-9);
        }
        assert_eq!(t.edges().count(), 499);
        assert_eq!(t.parent(0), None);
    }

    #[test]
    fn reparent_updates_every_descendant() {
        // A chain 0 -> 1 -> 2 -> 3 bending away, and a shortcut node 4 near the root.
        let mut t = Tree::rewired([0.0, 0.0], 8, ([0.0, 0.0], [4.0, 4.0]));
        let a = t.push([0.0, 3.0], 0);
        let b = t.push([3.0, 3.0], a);
        let c = t.push([4.0, 3.0], b);
        let d = t.push([1.0, 1.0], 0);
        assert_abs_diff_eq!(t.cost(c), 7.0, epsilon = 1e-12);
        t.reparent(b, d, &mut Vec::new());
        assert_eq!(t.parent(b), Some(d));
        let want_b = 2f64.sqrt() + 8f64.sqrt();
        assert_abs_diff_eq!(t.cost(b), want_b, epsilon = 1e-12);
        assert_abs_diff_eq!(t.cost(c), want_b + 1.0, epsilon = 1e-12);
        assert_eq!(t.subtree(d), vec![d, b, c]);
        assert_eq!(t.subtree(a), vec![a]);
        assert_eq!(t.path_to_root(c), vec![c, b, d, 0]);
    }

    #[test]
    fn child_lists_follow_any_sequence_of_rewirings() {
        // Random reparentings (never below a node's own subtree), checked
        // against the parent array after each: every node's children are
        // exactly the nodes naming it as parent, and a subtree is every
        // node whose chain of parents passes through its root, parents
        // first.
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut t = Tree::rewired([0.0, 0.0], 300, ([-50.0, -50.0], [100.0, 100.0]));
        for _ in 1..300 {
            let p = [rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0)];
            let parent = rng.random_range(0..t.len());
            t.push(p, parent);
        }
        let mut nodes = Vec::new();
        for round in 0..400 {
            let x = rng.random_range(1..t.len());
            let sub = t.subtree(x);
            let target = rng.random_range(0..t.len());
            if sub.contains(&target) {
                continue;
            }
            t.reparent(x, target, &mut nodes);
            assert_eq!(nodes, sub, "round {round}: the subtree moves whole");
            for n in 0..t.len() {
                let mut got: Vec<NodeId> = t.children(n).collect();
                got.sort_unstable();
                let want: Vec<NodeId> = (0..t.len()).filter(|&c| t.parent(c) == Some(n)).collect();
                assert_eq!(got, want, "round {round}: children of {n}");
            }
            let r = rng.random_range(0..t.len());
            let listed = t.subtree(r);
            let mut seen = vec![false; t.len()];
            for &n in &listed {
                if n != r {
                    assert!(seen[t.parent(n).expect("below the root")], "parents first");
                }
                seen[n] = true;
            }
            let under = |mut n: NodeId| loop {
                if n == r {
                    return true;
                }
                match t.parent(n) {
                    Some(p) => n = p,
                    None => return false,
                }
            };
            let want = (0..t.len()).filter(|&n| under(n)).count();
            assert_eq!(listed.len(), want, "round {round}: subtree of {r}");
        }
    }

    #[test]
    fn many_nodes_on_one_axis_do_not_break_the_index() {
        // Kiddo's fixed buckets must cope with many equal x coordinates.
        let mut t = Tree::new([0.0, 0.0], 200);
        for i in 1..200u32 {
            t.push([0.0, f64::from(i) * 0.5], i as usize - 1);
        }
        let (id, d) = t.nearest([0.1, 50.0]);
        assert_eq!(id, 100);
        assert_abs_diff_eq!(d, 0.1, epsilon = 1e-12);
    }
}
