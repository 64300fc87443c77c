//! One planning query in progress ([`Query`]), with what the planners
//! share: request checking, sampling, steering,
//! timed edge checks, limits, path assembly and shortcutting.

use std::time::{Duration, Instant};

use ddmr_occupancy_grid::{Path, Plan, PlanError, PlanRequest, PlanStats, Point, StopReason};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::config::Common;
use crate::segment::SegmentValidator;
use crate::tree::{NodeId, Tree, dist, heading};

/// One planning query in progress.
pub(crate) struct Query<'a, 'w> {
    pub(crate) req: &'a PlanRequest<'w>,
    pub(crate) validator: SegmentValidator<'w>,
    pub(crate) validation_distance: f64,
    pub(crate) step: f64,
    pub(crate) start: [f64; 2],
    pub(crate) goal: [f64; 2],
    pub(crate) max_iterations: usize,
    pub(crate) max_nodes: usize,
    shortcut: bool,
    lo: [f64; 2],
    span: [f64; 2],
    tolerance: f64,
    started: Instant,
    deadline: Option<Instant>,
}

impl<'a, 'w> Query<'a, 'w> {
    /// Validates the request and takes its limits
    /// ([`DEFAULT_MAX_ITERATIONS`](crate::DEFAULT_MAX_ITERATIONS) when it sets none).
    pub(crate) fn new(req: &'a PlanRequest<'w>, common: &Common) -> Result<Self, PlanError> {
        let started = Instant::now();
        req.validate()?;
        let (lo, hi) = req.world.bounds();
        let max_iterations = req.limits.max_iterations.unwrap_or(crate::DEFAULT_MAX_ITERATIONS);
        let wall = req.limits.max_wall_time;
        Ok(Self {
            req,
            validator: SegmentValidator::new(req.world),
            validation_distance: common.validation_distance,
            step: common.max_connection_distance,
            start: [req.start.x, req.start.y],
            goal: [req.goal.x, req.goal.y],
            max_iterations,
            max_nodes: common.max_nodes,
            shortcut: common.shortcut,
            lo: [lo.x, lo.y],
            span: [hi.x - lo.x, hi.y - lo.y],
            tolerance: req.goal_tolerance,
            started,
            deadline: wall.and_then(|d| started.checked_add(d)),
        })
    }

    /// A uniform sample over the map, or the goal with probability `goal_bias`.
    #[inline]
    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng, goal_bias: f64) -> [f64; 2] {
        if self.goal_biased(rng, goal_bias) {
            return self.goal;
        }
        self.uniform(rng)
    }

    /// The map's rectangle: its lower-left corner and its size.
    pub(crate) fn rectangle(&self) -> ([f64; 2], [f64; 2]) {
        (self.lo, self.span)
    }

    /// Whether to sample the goal itself: true with probability `goal_bias`
    /// (one draw unless the bias is zero).
    #[inline]
    pub(crate) fn goal_biased(&self, rng: &mut ChaCha8Rng, goal_bias: f64) -> bool {
        goal_bias > 0.0 && rng.random::<f64>() < goal_bias
    }

    /// A uniform sample over the map's rectangle.
    #[inline]
    pub(crate) fn uniform(&self, rng: &mut ChaCha8Rng) -> [f64; 2] {
        let u: f64 = rng.random();
        let v: f64 = rng.random();
        [self.lo[0] + self.span[0] * u, self.lo[1] + self.span[1] * v]
    }

    /// The point at most one connection distance from `from` toward `to`,
    /// and whether it is `to` itself.
    #[inline]
    pub(crate) fn steer(&self, from: [f64; 2], to: [f64; 2]) -> ([f64; 2], bool) {
        let d = dist(from, to);
        if d <= self.step {
            (to, true)
        } else {
            let k = self.step / d;
            (
                [from[0] + (to[0] - from[0]) * k, from[1] + (to[1] - from[1]) * k],
                false,
            )
        }
    }

    /// Arrival time at arc length `cost` from the start.
    #[inline]
    pub(crate) fn time_at(&self, cost: f64) -> f64 {
        self.req.time_at(cost)
    }

    /// Whether the robot can drive from `a` (reached at arc length `cost_a`)
    /// straight to `b` (at `cost_b`), static map and moving obstacles.
    #[inline]
    pub(crate) fn edge_free_timed(&self, a: [f64; 2], cost_a: f64, b: [f64; 2], cost_b: f64) -> bool {
        self.validator.is_free_at(
            pt(a),
            self.time_at(cost_a),
            pt(b),
            self.time_at(cost_b),
            self.validation_distance,
        )
    }

    /// Whether the segment from `a` to `b` is free of the static map.
    #[inline]
    pub(crate) fn edge_free_static(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        self.validator.is_free_static(pt(a), pt(b), self.validation_distance)
    }

    /// Whether the segment from `a` (arc length `cost_a`) to `b` is free of
    /// the moving obstacles alone.
    #[inline]
    pub(crate) fn edge_free_moving(&self, a: [f64; 2], cost_a: f64, b: [f64; 2], cost_b: f64) -> bool {
        self.validator.is_free_moving(
            pt(a),
            self.time_at(cost_a),
            pt(b),
            self.time_at(cost_b),
            self.validation_distance,
        )
    }

    /// Whether the segment from `a` to `b` is free of the moving obstacles
    /// whatever the times it is driven at
    /// ([`SegmentValidator::is_free_moving_always`]): then re-timing it
    /// needs no [`Query::edge_free_moving`].
    #[inline]
    pub(crate) fn edge_free_moving_always(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        self.validator
            .is_free_moving_always(pt(a), pt(b), self.validation_distance)
    }

    /// Whether turns in place need checking: the world's footprint is not
    /// a disc (a disc turns freely wherever it stands).
    #[inline]
    pub(crate) fn checks_turns(&self) -> bool {
        self.validator.checks_turns()
    }

    /// The heading the robot arrives at start-tree node `id` with: along
    /// the edge from its parent, or the start pose's heading at the root.
    /// Only meaningful when [`Query::checks_turns`].
    #[inline]
    pub(crate) fn arrival_heading(&self, tree: &Tree, id: NodeId) -> f64 {
        match tree.parent(id) {
            Some(p) => heading(tree.point(p), tree.point(id)),
            None => self.req.start.theta,
        }
    }

    /// Whether the footprint can turn in place at `p` (reached at arc
    /// length `cost`) from heading `from` to heading `to`, static map and
    /// moving obstacles (turns take no time in the arrival-time model).
    /// Always true for a disc footprint.
    #[inline]
    pub(crate) fn turn_free_timed(&self, p: [f64; 2], from: f64, to: f64, cost: f64) -> bool {
        !self.checks_turns()
            || self
                .validator
                .turn_is_free_at(pt(p), from, to, self.time_at(cost), self.validation_distance)
    }

    /// [`Query::turn_free_timed`] against the static map alone.
    #[inline]
    pub(crate) fn turn_free_static(&self, p: [f64; 2], from: f64, to: f64) -> bool {
        !self.checks_turns()
            || self
                .validator
                .turn_is_free_static(pt(p), from, to, self.validation_distance)
    }

    /// [`Query::turn_free_timed`] against the moving obstacles alone.
    #[inline]
    pub(crate) fn turn_free_moving(&self, p: [f64; 2], from: f64, to: f64, cost: f64) -> bool {
        !self.checks_turns()
            || self
                .validator
                .turn_is_free_moving(pt(p), from, to, self.time_at(cost), self.validation_distance)
    }

    /// Whether the robot, at start-tree node `id`, can turn from its
    /// arrival heading toward `b` and drive there: the turn and the edge,
    /// static map and moving obstacles, at the times implied by the costs.
    #[inline]
    pub(crate) fn leave_free_timed(&self, tree: &Tree, id: NodeId, b: [f64; 2]) -> bool {
        let (a, cost_a) = (tree.point(id), tree.cost(id));
        self.edge_free_timed(a, cost_a, b, cost_a + dist(a, b))
            && (!self.checks_turns() || self.turn_free_timed(a, self.arrival_heading(tree, id), heading(a, b), cost_a))
    }

    /// Whether the world has moving obstacles.
    pub(crate) fn has_moving_obstacles(&self) -> bool {
        self.validator.has_moving_obstacles()
    }

    /// Whether `p` is within the goal tolerance (position only: the RRTs
    /// ignore the goal heading).
    #[inline]
    pub(crate) fn goal_reached(&self, p: [f64; 2]) -> bool {
        dist(p, self.goal) <= self.tolerance
    }

    /// Why the loop must stop now, if it must: checked before each iteration.
    #[inline]
    pub(crate) fn should_stop(&self, iterations: usize, nodes: usize) -> Option<StopReason> {
        if iterations >= self.max_iterations {
            Some(StopReason::IterationLimit {
                limit: self.max_iterations,
            })
        } else if nodes >= self.max_nodes {
            Some(StopReason::NodeLimit { limit: self.max_nodes })
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            Some(StopReason::TimeLimit)
        } else {
            None
        }
    }

    /// Time since the search started.
    pub(crate) fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// The error for a search that stopped without a path: the reason and
    /// the statistics (without tree edges).
    pub(crate) fn no_path(
        &self,
        reason: StopReason,
        iterations: usize,
        start_tree: &Tree,
        goal_tree: Option<&Tree>,
    ) -> PlanError {
        let mut stats = PlanStats::new();
        stats.iterations = iterations;
        stats.nodes = start_tree.len();
        stats.nodes_goal_tree = goal_tree.map_or(0, Tree::len);
        stats.wall_time = self.elapsed();
        PlanError::no_path(reason, stats)
    }

    /// Statistics with the trees' edges.
    pub(crate) fn stats(&self, iterations: usize, start_tree: &Tree, goal_tree: Option<&Tree>) -> PlanStats {
        let mut stats = PlanStats::new();
        stats.iterations = iterations;
        stats.nodes = start_tree.len();
        stats.nodes_goal_tree = goal_tree.map_or(0, Tree::len);
        let edges = start_tree.len() - 1 + goal_tree.map_or(0, |t| t.len() - 1);
        let mut tree_edges = Vec::with_capacity(edges);
        tree_edges.extend(start_tree.edges().map(|(a, b)| (pt(a), pt(b))));
        if let Some(t) = goal_tree {
            tree_edges.extend(t.edges().map(|(a, b)| (pt(a), pt(b))));
        }
        stats.tree_edges = tree_edges;
        stats
    }

    /// The plan for a path through `points` with arc lengths `costs` (the
    /// values every edge was validated with), shortcut if configured.
    pub(crate) fn finish(&self, points: &[[f64; 2]], costs: &[f64], mut stats: PlanStats) -> Result<Plan, PlanError> {
        let raw = self.timed_path(points, costs)?;
        let raw_length = raw.length();
        let path = if self.shortcut && points.len() > 2 {
            match shortcut_points(self, points) {
                Some((pts, cs)) => self.timed_path(&pts, &cs)?,
                None => raw,
            }
        } else {
            raw
        };
        stats.wall_time = self.elapsed();
        Ok(Plan::new(path, stats).with_raw_length(raw_length))
    }

    /// A forward path through `points`, headed along its segments, with the
    /// arrival times the edges were validated at.
    fn timed_path(&self, points: &[[f64; 2]], costs: &[f64]) -> Result<Path, PlanError> {
        let pts: Vec<Point> = points.iter().map(|&p| pt(p)).collect();
        let (poses, directions, _) = Path::from_points(&pts, self.req.start_time, self.req.nominal_speed)?.into_parts();
        let times = costs.iter().map(|&c| self.time_at(c)).collect();
        Ok(Path::new(poses, directions, times)?)
    }
}

/// The crate's `[x, y]` as the world's point type.
#[inline]
pub(crate) fn pt(p: [f64; 2]) -> Point {
    Point::new(p[0], p[1])
}

/// Greedy space-time shortcutting: from each kept point, jump to the
/// farthest later point whose straight connection is free at the times the
/// robot would now reach it, splitting the connection into pieces no longer
/// than the connection distance. Returns `None` (keep the raw path) when a
/// point can no longer be left at its new, earlier time, which only moving
/// obstacles can cause.
fn shortcut_points(s: &Query<'_, '_>, points: &[[f64; 2]]) -> Option<(Vec<[f64; 2]>, Vec<f64>)> {
    let n = points.len();
    let mut out = vec![points[0]];
    let mut costs = vec![0.0];
    let mut i = 0;
    let mut pieces = Vec::new();
    while i + 1 < n {
        let cost_i = *costs.last()?;
        let mut next = None;
        let arrival = match out.len() {
            0 | 1 => s.req.start.theta,
            k => heading(out[k - 2], out[k - 1]),
        };
        for j in (i + 1..n).rev() {
            pieces.clear();
            if connect_in_pieces(s, points[i], cost_i, arrival, points[j], &mut pieces) {
                next = Some(j);
                break;
            }
        }
        let j = next?;
        for &(p, c) in &pieces {
            out.push(p);
            costs.push(c);
        }
        i = j;
    }
    Some((out, costs))
}

/// Checks the straight connection `a -> b` split into equal pieces no longer
/// than the connection distance, each validated at its own times (and, for
/// a polygon footprint, the turn at `a` from the `arrival` heading toward
/// `b`); on success `pieces` holds the end point and arc length of every piece.
fn connect_in_pieces(
    s: &Query<'_, '_>,
    a: [f64; 2],
    cost_a: f64,
    arrival: f64,
    b: [f64; 2],
    pieces: &mut Vec<([f64; 2], f64)>,
) -> bool {
    let d = dist(a, b);
    // Cheap static rejection of the whole connection first.
    if !s.edge_free_static(a, b) && d > s.step {
        return false;
    }
    if !s.turn_free_timed(a, arrival, heading(a, b), cost_a) {
        return false;
    }
    let m = (d / s.step).ceil().max(1.0);
    let parts = m as usize;
    let mut prev = a;
    let mut cost = cost_a;
    for k in 1..=parts {
        let p = if k == parts {
            b
        } else {
            let u = k as f64 / m;
            [a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u]
        };
        let c = cost + dist(prev, p);
        if !s.edge_free_timed(prev, cost, p, c) {
            return false;
        }
        pieces.push((p, c));
        prev = p;
        cost = c;
    }
    true
}
