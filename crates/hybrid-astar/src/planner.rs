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

use std::hash::{BuildHasherDefault, Hasher};
use std::time::Instant;

use core::f64::consts::{FRAC_PI_2, PI, SQRT_2, TAU};

use ddmr_kinematics::{Pose2, angle_diff, normalize_angle};
use occupancy_grid::search::{BestFirstSearch, Limits, Node, NodeId, SearchProblem, StopReason, Successors};
use occupancy_grid::{Direction, Path, Plan, PlanError, PlanRequest, PlanStats, Planner, Point};

use crate::collision::Checker;
use crate::config::{HybridAStarConfig, MotionModel};
use crate::curve::{Run, Segment, SegmentKind, normalised_goal};
use crate::heuristic::ObstacleHeuristic;
use crate::smoother;
use crate::{dubins, reeds_shepp};

/// The Hybrid A* planner.
///
/// ```
/// use ddmr_kinematics::Pose2;
/// use hybrid_astar::{HybridAStar, HybridAStarConfig};
/// use occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, World};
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
/// let end = plan.path.poses.last().expect("a path has poses");
/// assert!(request.is_goal_reached(end));
/// assert!(plan.path.poses.iter().all(|p| p.y < 10.0));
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
    /// `PlanError::InvalidParameter` for a set bin the primitives cannot leave.
    pub fn position_bin_for(&self, resolution: f64) -> Result<f64, PlanError> {
        position_bin(&self.config, primitive_length(&self.config, resolution)?, resolution)
    }
}

impl Planner for HybridAStar {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        plan(&self.config, request, &mut self.last_memory)
    }

    fn name(&self) -> &str {
        "Hybrid A*"
    }
}

/// Chord of an arc of length `l` and radius `r`.
fn chord(l: f64, r: f64) -> f64 {
    2.0 * r * (0.5 * l / r).min(FRAC_PI_2_MAX).sin()
}

/// Half-angles beyond a quarter turn make the chord shrink again; the
/// primitives never turn by more than a quarter circle.
const FRAC_PI_2_MAX: f64 = core::f64::consts::FRAC_PI_2;

fn primitive_length(config: &HybridAStarConfig, resolution: f64) -> Result<f64, PlanError> {
    let r = config.turning_radius;
    let min_chord = SQRT_2 * resolution;
    let quarter = 0.5 * PI * r;
    if let Some(l) = config.primitive_length {
        if l > quarter * (1.0 + 1e-12) {
            return Err(PlanError::InvalidParameter {
                name: "primitive_length",
                value: l,
                reason: "is longer than a quarter circle of the turning radius (pi R / 2); shorten it or raise R",
            });
        }
        if sharpest_chord(config, l) < min_chord * (1.0 - 1e-12) {
            return Err(PlanError::InvalidParameter {
                name: "primitive_length",
                value: l,
                reason: "is too short to leave a cell: the sharpest primitive's chord must be at least a cell diagonal (sqrt(2) x resolution)",
            });
        }
        return Ok(l);
    }
    // A sixth of a circle (30 degrees of turn) rounded to whole heading
    // bins, lengthened by whole bins until its chord spans a cell diagonal.
    #[allow(clippy::cast_precision_loss)]
    let bin = TAU / config.heading_bins as f64;
    let mut k = (DEFAULT_TURN / bin).round().max(1.0);
    loop {
        let l = r * bin * k;
        if l > quarter * (1.0 + 1e-12) {
            return Err(PlanError::InvalidParameter {
                name: "turning_radius",
                value: r,
                reason: "is too small for the map's cells: no arc up to a quarter circle leaves a cell; raise R or use a finer map",
            });
        }
        if sharpest_chord(config, l) >= min_chord {
            return Ok(l);
        }
        k += 1.0;
    }
}

/// The most poses one primitive is split into (bounds the work per expansion).
const MAX_STEPS_PER_PRIMITIVE: f64 = 10_000.0;

/// Heading change of the default primitive at full lock, radians (30 degrees).
const DEFAULT_TURN: f64 = PI / 6.0;

/// The chord of the sharpest primitive of length `length`.
fn sharpest_chord(config: &HybridAStarConfig, length: f64) -> f64 {
    if config.curvatures > 1 {
        chord(length, config.turning_radius)
    } else {
        length
    }
}

/// The side of a position bin: the set one, or the largest bin every
/// primitive leaves (its chord spans the bin's diagonal), but at least a cell.
fn position_bin(config: &HybridAStarConfig, length: f64, resolution: f64) -> Result<f64, PlanError> {
    let largest = sharpest_chord(config, length) / SQRT_2;
    match config.position_bin_size {
        Some(b) if b > largest * (1.0 + 1e-9) => Err(PlanError::InvalidParameter {
            name: "position_bin_size",
            value: b,
            reason: "is too large: the sharpest primitive's chord must span a bin diagonal; use a smaller bin or longer primitives",
        }),
        Some(b) => Ok(b),
        None => Ok(largest.max(resolution)),
    }
}

/// One motion primitive: steering, direction and curvature.
#[derive(Debug, Clone, Copy)]
struct Primitive {
    kind: SegmentKind,
    direction: Direction,
    /// Radius of the arc (unused for straight).
    radius: f64,
    /// Signed curvature of the path (1/m), positive to the left.
    curvature: f64,
    /// Cost per metre, before the change and switch penalties.
    cost_per_metre: f64,
}

fn primitives(config: &HybridAStarConfig) -> Vec<Primitive> {
    let kmax = config.max_curvature();
    let n = config.curvatures;
    let directions: &[Direction] = match config.motion_model {
        MotionModel::ReedsShepp => &[Direction::Forward, Direction::Reverse],
        MotionModel::Dubins => &[Direction::Forward],
    };
    let mut out = Vec::with_capacity(n * directions.len());
    for &direction in directions {
        let per_metre = match direction {
            Direction::Forward => config.forward_cost,
            Direction::Reverse => config.reverse_cost,
        };
        for i in 0..n {
            #[allow(clippy::cast_precision_loss)]
            let k = if n == 1 {
                0.0
            } else {
                kmax * (2.0 * i as f64 / (n - 1) as f64 - 1.0)
            };
            let k = if k.abs() < 1e-12 * kmax { 0.0 } else { k };
            let kind = if k > 0.0 {
                SegmentKind::Left
            } else if k < 0.0 {
                SegmentKind::Right
            } else {
                SegmentKind::Straight
            };
            out.push(Primitive {
                kind,
                direction,
                radius: if k == 0.0 { config.turning_radius } else { 1.0 / k.abs() },
                curvature: k,
                cost_per_metre: per_metre * (1.0 + config.steering_penalty * k.abs() / kmax),
            });
        }
    }
    out
}

/// A multiplicative hasher for the bin keys (they are already well spread
/// integers; SipHash would cost more than the rest of a lookup).
#[derive(Debug, Default, Clone, Copy)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }

    fn write_u64(&mut self, i: u64) {
        let x = (i ^ (i >> 31)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 = x ^ (x >> 29);
    }
}

/// The generic search core over Hybrid A*'s problem, with the bin-key hasher.
type Search<'c, 'r, 'w> = BestFirstSearch<Problem<'c, 'r, 'w>, BuildHasherDefault<KeyHasher>>;

/// The primitive index of the start state.
const ROOT: u8 = u8::MAX;

/// A search state: a pose, the arc length to it and the primitive that reached it.
#[derive(Debug, Clone, Copy)]
struct State {
    pose: Pose2,
    /// Arc length from the start, metres.
    s: f64,
    /// Index into the primitives ([`ROOT`] for the start).
    prim: u8,
}

/// An analytic shot that reached the goal: its sample runs.
struct Shot {
    runs: [Run; 5],
    count: usize,
    target: Pose2,
}

/// Hybrid A* as a [`SearchProblem`]: states in (position bin, heading bin)
/// keys, arc primitives as the expansion, the analytic shot as the
/// analytic expansion.
struct Problem<'c, 'r, 'w> {
    config: &'c HybridAStarConfig,
    request: &'r PlanRequest<'w>,
    checker: Checker<'w>,
    obstacle_h: ObstacleHeuristic,
    prims: Vec<Primitive>,
    length: f64,
    spacing: f64,
    /// Cheapest cost per metre times the heuristic weight.
    h_scale: f64,
    /// Largest curve length from a pose inside the goal region to the goal
    /// (subtracted from the curve heuristic to keep it a lower bound).
    curve_slack: f64,
    analytic_radius: f64,
    /// Position bins per row.
    bins_across: u64,
    inv_bin_size: f64,
    origin: Point,
    bins_per_turn: usize,
    inv_bin: f64,
    started: Instant,
}

impl<'c, 'r, 'w> Problem<'c, 'r, 'w> {
    fn new(config: &'c HybridAStarConfig, request: &'r PlanRequest<'w>) -> Result<Self, PlanError> {
        let started = Instant::now();
        request.validate()?;
        let world = request.world;
        let grid = world.grid();
        let res = grid.resolution();
        let length = primitive_length(config, res)?;
        let bin_size = position_bin(config, length, res)?;
        #[allow(
            clippy::cast_precision_loss,
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss
        )]
        let bins_across = (grid.width() as f64 * res / bin_size).ceil() as u64 + 1;
        let spacing = config.path_spacing.unwrap_or(res);
        if length / spacing > MAX_STEPS_PER_PRIMITIVE {
            return Err(PlanError::InvalidParameter {
                name: "path_spacing",
                value: spacing,
                reason: "is too small: a primitive would be split into more than 10,000 poses; use a spacing of at least primitive length / 10,000",
            });
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let factor = config
            .heuristic_downsample
            .unwrap_or_else(|| ((config.turning_radius / (4.0 * res)).floor().max(1.0) as usize).min(64));
        let goal = request.goal_point();
        let obstacle_h = ObstacleHeuristic::new(world.inflated_grid(), goal, factor);
        let curve_slack = match request.goal_heading_tolerance {
            Some(h) => goal_region_slack(config, request.goal, request.goal_tolerance, h),
            None => 0.0,
        };
        let r = config.turning_radius;
        #[allow(clippy::cast_precision_loss)]
        let inv_bin = config.heading_bins as f64 / TAU;
        Ok(Self {
            config,
            request,
            checker: Checker::new(world, request.nominal_speed),
            obstacle_h,
            prims: primitives(config),
            length,
            spacing,
            h_scale: config.min_cost_per_metre() * config.heuristic_weight,
            curve_slack,
            analytic_radius: config.analytic_expansion_radius.unwrap_or(5.0 * r),
            bins_across,
            inv_bin_size: 1.0 / bin_size,
            origin: grid.origin(),
            bins_per_turn: config.heading_bins,
            inv_bin,
            started,
        })
    }

    /// The bin of a pose inside the map.
    #[inline]
    fn bin(&self, p: &Pose2) -> u64 {
        // Poses reaching here passed the collision check, so they are inside the map.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let ix = ((p.x - self.origin.x) * self.inv_bin_size).max(0.0) as u64;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let iy = ((p.y - self.origin.y) * self.inv_bin_size).max(0.0) as u64;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let hb = ((p.theta.rem_euclid(TAU) * self.inv_bin + 0.5) as usize % self.bins_per_turn) as u64;
        (iy * self.bins_across + ix) * self.bins_per_turn as u64 + hb
    }

    /// The cheap part of the heuristic: the 2-D obstacle-aware distance and
    /// the heading-aware bound [`reach_bound`].
    #[inline]
    fn h_cheap(&self, p: &Pose2) -> f64 {
        let goal = &self.request.goal;
        let tol = self.request.goal_tolerance;
        let d2 = (self.obstacle_h.lower_bound(p.x, p.y) - tol).max(0.0);
        let reach = reach_bound(
            p,
            goal.x,
            goal.y,
            tol,
            self.config.turning_radius,
            self.config.motion_model == MotionModel::ReedsShepp,
        );
        self.h_scale * d2.max(reach)
    }

    /// The obstacle-free curve length to the goal pose, less the goal region's slack.
    fn h_curve(&self, p: &Pose2) -> f64 {
        let r = self.config.turning_radius;
        let (x, y, phi) = normalised_goal(p, &self.request.goal, r);
        let unit = match self.config.motion_model {
            MotionModel::ReedsShepp => reeds_shepp::unit_shortest_length(x, y, phi),
            MotionModel::Dubins => dubins::unit_shortest_length(x, y, phi),
        };
        self.h_scale * (unit * r - self.curve_slack).max(0.0)
    }

    fn time_at(&self, s: f64) -> f64 {
        self.request.start_time + s / self.request.nominal_speed
    }

    /// The search limits: the request's, else the configured expansion limit.
    fn limits(&self) -> Limits {
        let max_expansions = self.request.limits.max_iterations.unwrap_or(self.config.max_expansions);
        let mut limits = Limits::new().with_max_expansions(max_expansions);
        if let Some(deadline) = self
            .request
            .limits
            .max_wall_time
            .and_then(|d| self.started.checked_add(d))
        {
            limits = limits.with_deadline(deadline);
        }
        limits
    }

    /// The run of primitive `prim` from `pose`.
    fn run_of(&self, pose: Pose2, prim: &Primitive) -> Run {
        let seg = Segment {
            kind: prim.kind,
            direction: prim.direction,
            length: self.length,
        };
        Run::new(pose, &seg, self.spacing, 0.0, prim.radius)
    }

    /// The analytic curve from `node` to the goal, if it is collision-free.
    fn analytic_shot(&self, node: &State) -> Option<Shot> {
        let goal = self.request.goal;
        let mut targets = [goal, goal];
        let mut n = 1;
        if self.request.goal_heading_tolerance.is_none() {
            // Heading free: also aim along the line from the node to the goal.
            let bearing = (goal.y - node.pose.y).atan2(goal.x - node.pose.x);
            if angle_diff(bearing, goal.theta).abs() > 1e-9 {
                targets[1] = Pose2::new(goal.x, goal.y, bearing);
                n = 2;
            }
        }
        let r = self.config.turning_radius;
        let mut candidates: Vec<(f64, crate::curve::Chain, Pose2)> = targets[..n]
            .iter()
            .filter_map(|&t| {
                let chain = match self.config.motion_model {
                    MotionModel::ReedsShepp => reeds_shepp::shortest_path(node.pose, t, r).map(|p| p.chain),
                    MotionModel::Dubins => dubins::shortest_path(node.pose, t, r).map(|p| p.chain),
                }?;
                Some((chain.length(), chain, t))
            })
            .collect();
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let t0 = self.time_at(node.s);
        for (len, chain, target) in candidates {
            if self.config.analytic_expansion_max_length.is_some_and(|m| len > m) {
                continue;
            }
            let Ok((runs, count)) = chain.runs(self.spacing) else {
                continue;
            };
            if self.checker.runs_free(&runs[..count], t0) {
                return Some(Shot { runs, count, target });
            }
        }
        None
    }

    fn failure(&self, search: &Search<'_, '_, '_>, expansions: usize, reason: &str) -> PlanError {
        PlanError::NoPathFound {
            iterations: expansions,
            nodes: search.nodes().len(),
            wall_time: self.started.elapsed(),
            reason: reason.to_string(),
        }
    }

    /// The plan through the search tree to `last`, then along `shot`.
    fn finish(
        &self,
        search: &Search<'_, '_, '_>,
        last: NodeId,
        shot: Option<Shot>,
        expansions: usize,
    ) -> Result<Plan, PlanError> {
        let chain = search.path(last);
        let mut poses = vec![self.request.start];
        let mut directions = Vec::new();
        let mut arcs = vec![0.0];
        for w in chain.windows(2) {
            let parent = search.node(w[0]).state();
            let child = search.node(w[1]).state();
            let prim = self.prims[usize::from(child.prim)];
            let run = self.run_of(parent.pose, &prim);
            for k in 1..=run.count {
                poses.push(run.pose(k));
                directions.push(prim.direction);
                arcs.push(parent.s + run.offset(k));
            }
        }
        if let Some(shot) = shot {
            let base = search.node(last).state().s;
            for run in &shot.runs[..shot.count] {
                for k in 1..=run.count {
                    poses.push(run.pose(k));
                    directions.push(run.direction);
                    arcs.push(base + run.s0 + run.offset(k));
                }
            }
            if shot.count > 0
                && let Some(end) = poses.last_mut()
            {
                *end = shot.target;
            }
        }
        let times: Vec<f64> = arcs.iter().map(|&s| self.time_at(s)).collect();
        let raw = Path::new(poses, directions, times)?;
        let raw_length = raw.length();
        let path = match &self.config.smoother {
            Some(sc) => smoother::smooth(&raw, sc, &self.checker, self.config.turning_radius, self.request),
            None => raw,
        };
        let mut stats = PlanStats::new();
        stats.iterations = expansions;
        stats.nodes = search.nodes().len();
        stats.wall_time = self.started.elapsed();
        if self.config.record_tree {
            let nodes = search.nodes();
            stats.tree_edges = nodes
                .iter()
                .filter_map(|n| {
                    let p = nodes[n.parent()?.index()].state().pose;
                    let q = n.state().pose;
                    Some((Point::new(p.x, p.y), Point::new(q.x, q.y)))
                })
                .collect();
        }
        Ok(Plan::new(path, stats).with_raw_length(raw_length))
    }
}

impl SearchProblem for Problem<'_, '_, '_> {
    type State = State;
    type Key = u64;
    type Finish = Shot;

    fn key(&self, state: &State) -> u64 {
        self.bin(&state.pose)
    }

    fn heuristic(&self, state: &State) -> f64 {
        self.h_cheap(&state.pose)
    }

    /// The curve-length part, evaluated lazily (only when the goal heading is constrained).
    fn refined_heuristic(&self, state: &State) -> Option<f64> {
        self.request.goal_heading_tolerance?;
        Some(self.h_cheap(&state.pose).max(self.h_curve(&state.pose)))
    }

    fn is_goal(&self, state: &State) -> bool {
        self.request.is_goal_reached(&state.pose)
    }

    fn expand(&mut self, node: &Node<State>, out: &mut Successors<'_, Self>) {
        let from = node.state();
        let parent_prim = (from.prim != ROOT).then(|| self.prims[usize::from(from.prim)]);
        let t0 = self.time_at(from.s);
        for (pi, prim) in self.prims.iter().enumerate() {
            let run = self.run_of(from.pose, prim);
            let end = run.end();
            // Outside the map: no bin (and the collision check would fail).
            if !self.request.world.contains(Point::new(end.x, end.y)) {
                continue;
            }
            let mut cost = self.length * prim.cost_per_metre;
            if let Some(pp) = parent_prim {
                if pp.curvature != prim.curvature {
                    cost *= 1.0 + self.config.steering_change_penalty;
                }
                if pp.direction != prim.direction {
                    cost += self.config.direction_switch_cost;
                }
            }
            if self.config.clearance_cost > 0.0 {
                let margin = self.checker.static_margin(Point::new(end.x, end.y)).max(0.0);
                let d = self.config.clearance_distance;
                cost += self.length * self.config.clearance_cost * (1.0 - margin / d).max(0.0);
            }
            if !out.improves(&self.bin(&end), cost) || !self.checker.runs_free(&[run], t0) {
                continue;
            }
            // At most 63 curvatures x 2 gears, so the index fits in u8.
            #[allow(clippy::cast_possible_truncation)]
            let prim = pi as u8;
            out.push(
                State {
                    pose: end,
                    s: from.s + self.length,
                    prim,
                },
                cost,
            );
        }
    }

    fn analytic_expansion(&mut self, node: &Node<State>, expansions: usize) -> Option<Shot> {
        let interval = self.config.analytic_expansion_interval;
        if interval == 0 {
            return None;
        }
        let state = node.state();
        let near = state.pose.distance(&self.request.goal) <= self.analytic_radius;
        if near || (expansions - 1).is_multiple_of(interval) {
            self.analytic_shot(state)
        } else {
            None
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
        Err(problem.failure(
            &search,
            0,
            "the goal cannot be reached from the start in the inflated static map",
        ))
    } else {
        let root = State {
            pose: start,
            s: 0.0,
            prim: ROOT,
        };
        let limits = problem.limits();
        let outcome = search.run(&mut problem, root, &limits);
        let n = outcome.expansions;
        match outcome.stop {
            StopReason::Goal { node, finish } => problem.finish(&search, node, finish, n),
            StopReason::Exhausted => {
                Err(problem.failure(&search, n, "explored every reachable state without reaching the goal"))
            }
            StopReason::IterationLimit => Err(problem.failure(&search, n, "reached the expansion limit")),
            StopReason::TimeLimit => Err(problem.failure(&search, n, "reached the wall-time limit")),
            StopReason::NodeLimit => Err(problem.failure(&search, n, "reached the node limit")),
        }
    };
    *memory = Some(bytes(&search, &problem, result.as_ref().ok()));
    result
}

/// Bytes held by the search's containers (see [`HybridAStar::last_search_memory`]).
fn bytes(search: &Search<'_, '_, '_>, problem: &Problem<'_, '_, '_>, plan: Option<&Plan>) -> usize {
    use core::mem::size_of;
    let path = plan.map_or(0, |p| {
        p.path.poses.capacity() * size_of::<Pose2>()
            + p.path.times.capacity() * size_of::<f64>()
            + p.path.directions.capacity() * size_of::<Direction>()
    });
    search.memory_bytes() + problem.obstacle_h.peak_bytes() + path
}

/// A lower bound on the length of any path of curvature at most `1 / r`
/// from `p` to within `tol` of the point `(gx, gy)`, whatever the final heading.
///
/// In the frame whose x axis points from `p` to the goal, the heading starts
/// `b` away from that axis (from the axis or its reverse when reversing is
/// allowed) and closes in on it at most `1 / r` per metre, so the progress
/// towards the goal per metre is at most `cos(max(0, b - s / r))`. Driving
/// `l` metres therefore covers at most `I(l) = r (sin b - sin(b - l / r))`
/// for `l <= r b`, and `r sin b + l - r b` beyond; the bound is the least
/// `l` with `I(l) >= d`. It grows with `d` and `b`, so the tolerance is
/// handled by shrinking `d` by `tol` and `b` by the angle `asin(tol / d)`
/// the tolerance disc subtends. In open space this exceeds the straight-line
/// distance by `r (b - sin b)`: the cost of turning towards the goal.
#[inline]
fn reach_bound(p: &Pose2, gx: f64, gy: f64, tol: f64, r: f64, reverse: bool) -> f64 {
    let (dx, dy) = (gx - p.x, gy - p.y);
    let d = dx.hypot(dy);
    if d <= tol {
        return 0.0;
    }
    let mut b = angle_diff(dy.atan2(dx), p.theta).abs();
    if reverse && b > FRAC_PI_2 {
        b = PI - b;
    }
    let b = (b - (tol / d).min(1.0).asin()).max(0.0);
    let d = d - tol;
    let sb = b.sin();
    if d > r * sb {
        r * (b - sb) + d
    } else {
        r * (b - (sb - d / r).clamp(-1.0, 1.0).asin())
    }
}

/// The largest obstacle-free curve length from a pose of the goal region
/// (within `tolerance` of the goal position and `heading_tolerance` of its
/// heading) to the goal, sampled on the region's boundary: any path ending
/// in the region is at most this much shorter than one ending at the goal.
fn goal_region_slack(config: &HybridAStarConfig, goal: Pose2, tolerance: f64, heading_tolerance: f64) -> f64 {
    let r = config.turning_radius;
    let dh = heading_tolerance.min(PI);
    let len = |q: Pose2| match config.motion_model {
        MotionModel::ReedsShepp => reeds_shepp::shortest_length(q, goal, r),
        MotionModel::Dubins => dubins::shortest_length(q, goal, r),
    };
    let mut worst: f64 = 0.0;
    let rings: &[f64] = if tolerance > 0.0 { &[0.0, 0.5, 1.0] } else { &[0.0] };
    for &ring in rings {
        let dirs = if ring == 0.0 { 1 } else { 24 };
        for i in 0..dirs {
            let a = TAU * f64::from(i) / f64::from(dirs);
            for dth in [-dh, 0.0, dh] {
                let q = Pose2::new(
                    goal.x + ring * tolerance * a.cos(),
                    goal.y + ring * tolerance * a.sin(),
                    normalize_angle(goal.theta + dth),
                );
                if let Some(l) = len(q) {
                    worst = worst.max(l);
                }
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn reach_bound_is_below_every_curve_to_the_point() {
        // Against the shortest Reeds-Shepp / Dubins path over 720 final headings.
        let mut seed = 777u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            #[allow(clippy::cast_precision_loss)]
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            u
        };
        for _ in 0..200 {
            let p = Pose2::new(0.0, 0.0, 0.0);
            let (gx, gy) = (12.0 * next() - 6.0, 12.0 * next() - 6.0);
            let r = 0.5 + 2.0 * next();
            let tol = if next() < 0.5 { 0.0 } else { 0.5 * next() };
            for reverse in [true, false] {
                let best = (0..720)
                    .map(|i| {
                        let goal = Pose2::new(gx, gy, TAU * f64::from(i) / 720.0);
                        if reverse {
                            reeds_shepp::shortest_length(p, goal, r)
                        } else {
                            dubins::shortest_length(p, goal, r)
                        }
                        .expect("valid")
                    })
                    .fold(f64::INFINITY, f64::min);
                let bound = reach_bound(&p, gx, gy, tol, r, reverse);
                assert!(
                    bound <= best + 1e-9,
                    "({gx}, {gy}) r {r} tol {tol} reverse {reverse}: bound {bound} > {best}"
                );
                assert!(bound >= (gx.hypot(gy) - tol).max(0.0) - 1e-12);
            }
        }
    }

    #[test]
    fn reach_bound_prices_the_turn() {
        // Straight ahead: the distance. Abeam, far: the distance plus r (pi/2 - 1).
        let p = Pose2::default();
        assert_abs_diff_eq!(reach_bound(&p, 10.0, 0.0, 0.0, 2.0, false), 10.0, epsilon = 1e-12);
        assert_abs_diff_eq!(
            reach_bound(&p, 0.0, 10.0, 0.0, 2.0, false),
            10.0 + 2.0 * (FRAC_PI_2 - 1.0),
            epsilon = 1e-12
        );
        // Behind: forward only pays the half turn, with reverse nothing.
        assert_abs_diff_eq!(
            reach_bound(&p, -10.0, 0.0, 0.0, 2.0, false),
            10.0 + 2.0 * PI,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(reach_bound(&p, -10.0, 0.0, 0.0, 2.0, true), 10.0, epsilon = 1e-12);
        assert_eq!(reach_bound(&p, 0.3, 0.0, 0.5, 2.0, true), 0.0);
    }

    #[test]
    fn default_primitive_turns_thirty_degrees() {
        let planner = HybridAStar::default();
        let l = planner.primitive_length_for(0.1).expect("valid");
        assert_abs_diff_eq!(l, 2.0 * PI / 6.0, epsilon = 1e-12);
        // The bin is the largest square the sharpest primitive leaves.
        let bin = planner.position_bin_for(0.1).expect("valid");
        assert_abs_diff_eq!(bin, 2.0 * 2.0 * (PI / 12.0).sin() / SQRT_2, epsilon = 1e-12);
        // On a coarse map the primitive grows by whole bins until it leaves a cell.
        let coarse = planner.primitive_length_for(1.0).expect("valid");
        assert!(chord(coarse, 2.0) >= SQRT_2);
        let bins = coarse / (2.0 * TAU / 72.0);
        assert_abs_diff_eq!(bins, bins.round(), epsilon = 1e-9);
    }
}
