//! Tests of the best-first search core: brute-force shortest paths on
//! random grids, tie-breaking, limits.

use super::*;
use std::time::Duration;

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
            Stop::Goal { node, finish: None } => {
                reached += 1;
                let g = at(&search, node).g();
                assert!((g - exact).abs() < 1e-9, "trial {trial}: found {g}, optimum {exact}");
                check_path(&search, &grid, node);
            }
            Stop::Exhausted => assert!(exact.is_infinite(), "trial {trial}: missed a path of {exact}"),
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
        if let Stop::Goal { node, .. } = search.run(&mut grid, (0, 0), &Limits::new()).stop {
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
    assert_eq!(out.stop, Stop::IterationLimit);
    assert_eq!(out.expansions, 17);
    let out = search.run(&mut open(), (0, 0), &Limits::new().with_max_nodes(40));
    assert_eq!(out.stop, Stop::NodeLimit);
    assert_eq!(search.nodes().len(), 40);
    let out = search.run(&mut open(), (0, 0), &Limits::new().with_max_nodes(0));
    assert_eq!((out.stop, out.expansions), (Stop::NodeLimit, 0));
    let past = Limits::new().with_deadline(Instant::now());
    let out = search.run(&mut open(), (0, 0), &past);
    assert_eq!((out.stop, out.expansions), (Stop::TimeLimit, 0));
    // The clock is read every n-th expansion only.
    let out = search.run(&mut open(), (0, 0), &past.with_time_check_interval(5));
    assert_eq!(out.stop, Stop::TimeLimit);
    assert_eq!(out.expansions, 0);
    let mut g = open();
    let out = search.run(&mut g, (0, 0), &Limits::new());
    assert_eq!((out.stop, out.expansions), (Stop::Exhausted, 900));
    // A generous deadline does not stop a search that ends by itself.
    let out = search.run(
        &mut open(),
        (0, 0),
        &Limits::new().with_max_wall_time(Duration::from_secs(3600)),
    );
    assert_eq!(out.stop, Stop::Exhausted);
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
    assert_eq!(out.stop, Stop::TimeLimit);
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
    let Stop::Goal { node, finish } = out.stop else {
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
    assert!(matches!(out.stop, Stop::Goal { finish: None, .. }));
}

#[test]
fn refinement_requeues_and_keeps_the_optimum() {
    let mut grid = Grid::random(&mut Rng(5), 10, 10, 0.0);
    let mut plain = Grid::random(&mut Rng(5), 10, 10, 0.0);
    grid.refine = true;
    let mut search = BestFirstSearch::new();
    let a = search.run(&mut grid, (0, 0), &Limits::new());
    let ga = match a.stop {
        Stop::Goal { node, .. } => at(&search, node).g(),
        other => panic!("{other:?}"),
    };
    let b = search.run(&mut plain, (0, 0), &Limits::new());
    let gb = match b.stop {
        Stop::Goal { node, .. } => at(&search, node).g(),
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
    assert_eq!(out.stop, Stop::Exhausted);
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
    let Stop::Goal { node, .. } = search.run(&mut g, 0, &Limits::new()).stop else {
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
    let Stop::Goal { node, .. } = out.stop else {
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

/// A small graph whose edge 2 -> 3 turns out blocked when node 3 is popped
/// (as Lazy Theta* finds a sight line blocked): the revision takes the
/// expanded node 1 as 3's parent instead, its cost rises from 1.5 to 2 and
/// it is queued again, then reached through 1.
struct Lazy {
    revised: Vec<u32>,
}

impl SearchProblem for Lazy {
    type State = u32;
    type Key = u32;
    type Finish = std::convert::Infallible;
    fn key(&self, s: &u32) -> u32 {
        *s
    }
    fn heuristic(&self, _: &u32) -> f64 {
        0.0
    }
    fn is_goal(&self, s: &u32) -> bool {
        *s == 3
    }
    fn expand(&mut self, node: &Node<u32>, out: &mut Successors<'_, Self>) {
        let edges: &[(u32, f64)] = match node.state() {
            0 => &[(1, 1.0), (2, 1.0)],
            1 => &[(3, 1.0)],
            2 => &[(3, 0.5)],
            _ => &[],
        };
        for &(to, cost) in edges {
            out.push(to, cost);
        }
    }
    fn revise(&mut self, node: &Node<u32>, expanded: &Expanded<'_, Self>) -> Revision<u32> {
        self.revised.push(*node.state());
        let Some(parent) = node.parent() else {
            return Revision::Keep;
        };
        if *node.state() != 3 {
            return Revision::Keep;
        }
        let (id, one) = expanded.get(&1).expect("node 1 was expanded");
        assert!(one.is_closed() && parent != id);
        assert!(expanded.get(&3).is_none(), "node 3 is not expanded yet");
        Revision::Replace {
            state: 3,
            g: one.g() + 1.0,
            parent: id,
        }
    }
}

#[test]
fn a_revised_node_takes_its_new_parent_and_cost() {
    let mut problem = Lazy { revised: Vec::new() };
    let mut search = BestFirstSearch::new();
    let outcome = search.run(&mut problem, 0, &Limits::new());
    let Stop::Goal { node, .. } = outcome.stop else {
        panic!("reachable: {outcome:?}")
    };
    assert_eq!(search.node(node).map(Node::g), Some(2.0));
    let path: Vec<u32> = search.path(node).iter().map(|n| *n.state()).collect();
    assert_eq!(path, [0, 1, 3]);
    // Each node is revised once, node 3 although it was popped twice.
    assert_eq!(problem.revised, [0, 1, 2, 3]);
    assert_eq!(outcome.expansions, 4);
}
