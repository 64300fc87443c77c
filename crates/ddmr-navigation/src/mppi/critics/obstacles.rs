//! Obstacle critics: the static map's distance field and cost layer, and
//! the predicted moving obstacles at each state's time.

use ddmr_occupancy_grid::{DistanceField, INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE, Point, TOUCH_TOLERANCE, World};
use ddmr_pid_control::rollout::RolloutStates;

use super::{Critic, CriticData};

/// Each state's cell in `map`'s distance field into `cells`
/// ([`CriticData::map_cells`]): its row-major index, or `u32::MAX` outside
/// the map, by the field's own arithmetic
/// ([`DistanceField::clearance`]), so that the map critics share one
/// lookup per state. Left empty without a map or for a map of more than
/// `u32::MAX - 1` cells.
pub(crate) fn fill_map_cells(states: &RolloutStates, map: Option<&World>, cells: &mut Vec<u32>) {
    let Some(map) = map else {
        cells.clear();
        return;
    };
    let field = map.distance_field();
    let (w, h) = (field.width(), field.height());
    if w.checked_mul(h).is_none_or(|n| n >= u32::MAX as usize) {
        cells.clear();
        return;
    }
    let (o, inv) = (field.origin(), 1.0 / field.resolution());
    // Every entry is written below: the previous cycle's are not cleared.
    cells.resize(states.x().len(), 0);
    map_cells(states.x(), states.y(), (o.x, o.y), inv, (w, h), cells);
}

/// [`fill_map_cells`]'s arithmetic over the states, without branches so
/// that it runs in vector lanes: the cell `(fx, fy)` of a state is
/// `(x - ox) / resolution`, `(y - oy) / resolution` truncated, inside when
/// `0 <= fx < w` and `0 <= fy < h` (NaN is outside). The row-major index is
/// formed in `f64`, exact below `2^53` (here below `w x h < u32::MAX`), and
/// read from the low bits of its sum with `2^52` (an integer below `2^52`
/// plus `2^52` is exact and has the integer as its low mantissa bits), so
/// every index is the integer `fy as usize * w + fx as usize`, without a
/// conversion instruction the lanes lack.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
pub(super) fn map_cells(
    xs: &[f64],
    ys: &[f64],
    (ox, oy): (f64, f64),
    inv: f64,
    (w, h): (usize, usize),
    cells: &mut [u32],
) {
    #[allow(clippy::cast_precision_loss)]
    let (wf, hf) = (w as f64, h as f64);
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    for ((c, &x), &y) in cells.iter_mut().zip(xs).zip(ys) {
        let fx = (x - ox) * inv;
        let fy = (y - oy) * inv;
        let inside = fx >= 0.0 && fy >= 0.0 && fx < wf && fy < hf;
        let index = if inside { fy.trunc() * wf + fx.trunc() } else { 0.0 };
        // An integer in [0, 2^32 - 1): its sum with 2^52 holds it in the
        // low 32 bits.
        #[allow(clippy::cast_possible_truncation)]
        let index = (index + TWO_52).to_bits() as u32;
        *c = if inside { index } else { u32::MAX };
    }
}

/// Nav2's obstacles critic on the distance field: a rollout whose state
/// touches the static map (clearance at most the robot radius,
/// [`DistanceField::touches`], as the navigator's collision test) costs
/// `collision_cost` once and is not scored further; each state closer than
/// `margin` metres (gap = clearance minus radius) adds
/// `weight x (margin - gap) / margin x model_dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstaclesCritic {
    weight: f64,
    margin: f64,
    collision_cost: f64,
}

impl ObstaclesCritic {
    /// The critic with its weight, margin (metres) and collision cost.
    pub fn new(weight: f64, margin: f64, collision_cost: f64) -> Self {
        Self {
            weight,
            margin,
            collision_cost,
        }
    }
}

impl Critic for ObstaclesCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        let Some(map) = d.map else {
            return;
        };
        let field = map.distance_field();
        let (batch, r) = (d.batch(), d.robot_radius);
        let (xs, ys) = (d.states.x(), d.states.y());
        let k = self.weight * d.model_dt;
        // One rollout at a time: its states are neighbours on the field, so
        // the field's cache lines serve several states in a row.
        let values = field.as_slice();
        let cells = (d.map_cells.len() == xs.len()).then_some(d.map_cells);
        // Beyond `far` a state neither touches nor comes within the margin
        // (with slack far above the rounding of `clearance - r`): one
        // comparison for the many states far from the map's obstacles.
        let reach = (r + r * TOUCH_TOLERANCE).max(r + self.margin);
        let far = reach + reach.abs() * 1e-9 + f64::MIN_POSITIVE;
        for (i, c) in costs.iter_mut().enumerate() {
            for step in 0..d.steps() {
                let at = step * batch + i;
                let clearance = match cells {
                    // Outside the map: 0, as the field's own lookup.
                    Some(cells) => values.get(cells[at] as usize).copied().unwrap_or(0.0),
                    None => field.clearance(Point::new(xs[at], ys[at])),
                };
                if clearance > far {
                    continue;
                }
                if DistanceField::touches(clearance, r) {
                    *c += self.collision_cost;
                    break;
                }
                let gap = clearance - r;
                if gap < self.margin {
                    *c += k * (self.margin - gap) / self.margin;
                }
            }
        }
    }
    fn name(&self) -> &str {
        "obstacles"
    }
}

/// Nav2's cost critic on the cost layer ([`World::costmap`](ddmr_occupancy_grid::World::costmap)): a rollout
/// with a state on an inscribed or lethal cell (or outside the map) costs
/// `collision_cost` once; otherwise `weight` times the mean over states of
/// the cell's cost divided by 254.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostCritic {
    weight: f64,
    collision_cost: f64,
}

impl CostCritic {
    /// The critic with its weight and collision cost.
    pub fn new(weight: f64, collision_cost: f64) -> Self {
        Self { weight, collision_cost }
    }
}

impl Critic for CostCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        let Some(map) = d.map else {
            return;
        };
        let costmap = map.costmap();
        let batch = d.batch();
        let (xs, ys) = (d.states.x(), d.states.y());
        let k = self.weight / (254.0 * d.steps() as f64);
        // One rollout at a time, as the obstacles critic.
        let values = costmap.as_slice();
        // The cells are the distance field's: usable where the cost layer
        // has the field's geometry.
        let field = map.distance_field();
        let same = (
            costmap.width(),
            costmap.height(),
            costmap.resolution().to_bits(),
            costmap.origin(),
        ) == (
            field.width(),
            field.height(),
            field.resolution().to_bits(),
            field.origin(),
        );
        let cells = (same && d.map_cells.len() == xs.len()).then_some(d.map_cells);
        for (i, c) in costs.iter_mut().enumerate() {
            let mut sum = 0u32;
            let mut hit = false;
            for step in 0..d.steps() {
                let at = step * batch + i;
                let cost = match cells {
                    // Outside the map: lethal, as the layer's own lookup.
                    Some(cells) => values.get(cells[at] as usize).copied().unwrap_or(LETHAL_OBSTACLE),
                    None => costmap.cost_at(Point::new(xs[at], ys[at])),
                };
                if cost >= INSCRIBED_INFLATED_OBSTACLE {
                    hit = true;
                    break;
                }
                sum += u32::from(cost);
            }
            *c += if hit { self.collision_cost } else { k * f64::from(sum) };
        }
    }
    fn name(&self) -> &str {
        "cost"
    }
}

/// The predicted moving obstacles at each state's own time: state `k` of
/// a rollout is checked against every obstacle where the prediction puts
/// it at `t + (k + 1) model_dt` (its growth included). A state within the
/// robot radius of one ([`MovingObstacle::distance_at`](ddmr_occupancy_grid::MovingObstacle::distance_at)) makes the rollout
/// cost `collision_cost` once, the rest unscored; a state closer than
/// `margin` adds `weight x (margin - gap) / margin x model_dt`. Obstacles
/// whose bounding circle is out of reach skip the exact distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingObstaclesCritic {
    weight: f64,
    margin: f64,
    collision_cost: f64,
}

impl MovingObstaclesCritic {
    /// The critic with its weight, margin (metres) and collision cost.
    pub fn new(weight: f64, margin: f64, collision_cost: f64) -> Self {
        Self {
            weight,
            margin,
            collision_cost,
        }
    }
}

impl Critic for MovingObstaclesCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if d.obstacles.is_empty() {
            return;
        }
        let (batch, r) = (d.batch(), d.robot_radius);
        let (xs, ys) = (d.states.x(), d.states.y());
        let mut hit = vec![false; batch];
        let k = self.weight * d.model_dt;
        let mut near: Vec<Near<'_>> = Vec::with_capacity(d.obstacles.len());
        let mut bins = Bins::default();
        for step in 0..d.steps() {
            let t = d.t + (step + 1) as f64 * d.model_dt;
            let row = step * batch..(step + 1) * batch;
            let (xs, ys) = (&xs[row.clone()], &ys[row]);
            // The box of this step's states: obstacles out of reach of it are skipped.
            let (lo_x, hi_x) = extent(xs);
            let (lo_y, hi_y) = extent(ys);
            near.clear();
            for o in d.obstacles {
                let c = o.position_at(t);
                let reach = o.bounding_radius() + o.growth_at(t) + r + self.margin;
                if !(c.x.is_finite() && c.y.is_finite() && reach.is_finite()) {
                    continue;
                }
                if c.x + reach < lo_x || c.x - reach > hi_x || c.y + reach < lo_y || c.y - reach > hi_y {
                    continue;
                }
                near.push(Near {
                    o,
                    c,
                    reach,
                    reach2: reach * reach,
                });
            }
            if near.is_empty() {
                continue;
            }
            bins.fill(&near, (lo_x, lo_y), (hi_x, hi_y));
            for (i, (&x, &y)) in xs.iter().zip(ys).enumerate() {
                for &j in bins.at(x, y) {
                    let n = &near[j as usize];
                    let (dx, dy) = (x - n.c.x, y - n.c.y);
                    if hit[i] || dx * dx + dy * dy >= n.reach2 {
                        continue;
                    }
                    let gap = n.o.distance_at(Point::new(x, y), t) - r;
                    if gap <= 0.0 {
                        hit[i] = true;
                        costs[i] += self.collision_cost;
                    } else if gap < self.margin {
                        costs[i] += k * (self.margin - gap) / self.margin;
                    }
                }
            }
        }
    }
    fn name(&self) -> &str {
        "moving_obstacles"
    }
}

/// Values [`extent`] compares side by side.
const EXTENT_LANES: usize = 8;

/// The least and the greatest of the values that are numbers (infinite
/// and negative infinite when there are none), in lanes: the extremes do
/// not depend on the order of comparison (but for the sign of a zero,
/// which compares equal).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
pub(super) fn extent(values: &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; EXTENT_LANES], [f64::NEG_INFINITY; EXTENT_LANES]);
    let mut chunks = values.chunks_exact(EXTENT_LANES);
    for chunk in &mut chunks {
        for ((l, h), &v) in lo.iter_mut().zip(hi.iter_mut()).zip(chunk) {
            // A NaN compares false and leaves both.
            *l = if v < *l { v } else { *l };
            *h = if v > *h { v } else { *h };
        }
    }
    let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in chunks.remainder().iter().chain(&lo) {
        a = if v < a { v } else { a };
    }
    for &v in chunks.remainder().iter().chain(&hi) {
        b = if v > b { v } else { b };
    }
    (a, b)
}

/// An obstacle within reach of a step's states: where the prediction puts
/// it, and the distance within which a state may be scored.
struct Near<'a> {
    o: &'a ddmr_occupancy_grid::MovingObstacle,
    c: Point,
    reach: f64,
    reach2: f64,
}

/// Most bins a side of [`Bins`].
const MAX_BINS: usize = 16;

/// A coarse grid over a step's box of states, each bin listing (in
/// ascending order) the obstacles whose reach square overlaps it, so that
/// a state is tested only against the obstacles of its own bin. The bins
/// are at least the largest reach wide.
#[derive(Default)]
struct Bins {
    origin: (f64, f64),
    inv: f64,
    nx: usize,
    ny: usize,
    /// Bin `b` lists `items[start[b]..start[b + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Bins {
    /// The bins of `near` over the box `lo`-`hi` (finite: it holds states).
    fn fill(&mut self, near: &[Near<'_>], lo: (f64, f64), hi: (f64, f64)) {
        let reach = near.iter().fold(0.0_f64, |m, n| m.max(n.reach));
        let (w, h) = (hi.0 - lo.0, hi.1 - lo.1);
        let side = reach.max(w / MAX_BINS as f64).max(h / MAX_BINS as f64).max(1e-9);
        self.origin = lo;
        self.inv = 1.0 / side;
        self.nx = ((w * self.inv) as usize + 1).min(MAX_BINS);
        self.ny = ((h * self.inv) as usize + 1).min(MAX_BINS);
        let bins = self.nx * self.ny;
        self.start.clear();
        self.start.resize(bins + 1, 0);
        // Two passes: count each bin's obstacles, then place them.
        for n in near {
            let (x0, x1, y0, y1) = self.span(n);
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    self.start[by * self.nx + bx + 1] += 1;
                }
            }
        }
        for b in 0..bins {
            self.start[b + 1] += self.start[b];
        }
        self.items.clear();
        self.items.resize(self.start[bins] as usize, 0);
        let mut next: Vec<u32> = self.start[..bins].to_vec();
        for (j, n) in near.iter().enumerate() {
            let (x0, x1, y0, y1) = self.span(n);
            for by in y0..=y1 {
                for bx in x0..=x1 {
                    let b = by * self.nx + bx;
                    self.items[next[b] as usize] = j as u32;
                    next[b] += 1;
                }
            }
        }
    }

    /// The bin index of the coordinate `v` on the axis from `o` with `n` bins.
    #[inline]
    fn index(&self, v: f64, o: f64, n: usize) -> usize {
        // A saturating cast: below the box (and NaN) bin 0, above it the last.
        (((v - o) * self.inv) as usize).min(n - 1)
    }

    /// The bins the reach square of `n` overlaps.
    fn span(&self, n: &Near<'_>) -> (usize, usize, usize, usize) {
        (
            self.index(n.c.x - n.reach, self.origin.0, self.nx),
            self.index(n.c.x + n.reach, self.origin.0, self.nx),
            self.index(n.c.y - n.reach, self.origin.1, self.ny),
            self.index(n.c.y + n.reach, self.origin.1, self.ny),
        )
    }

    /// The obstacles listed in the bin of `(x, y)`.
    #[inline]
    fn at(&self, x: f64, y: f64) -> &[u32] {
        let b = self.index(y, self.origin.1, self.ny) * self.nx + self.index(x, self.origin.0, self.nx);
        &self.items[self.start[b] as usize..self.start[b + 1] as usize]
    }
}
