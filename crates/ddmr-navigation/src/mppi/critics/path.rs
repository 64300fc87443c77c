//! Path critics: follow (reach the point ahead), align (stay on the
//! path), angle (face the point ahead).

use ddmr_occupancy_grid::Point;
use ddmr_pid_control::rollout::RolloutStates;

use super::{Critic, CriticData};

/// The point the path critics aim at: `offset` metres of arc beyond the
/// furthest point of the path window that a rollout's last state is
/// nearest to ([`CriticData::furthest`]; [`CriticData::aim_limit`] at most), as Nav2's
/// path critics aim `offset_from_furthest` points beyond the furthest
/// point reached.
pub(super) fn aim(d: &CriticData<'_>, offset: f64) -> Point {
    let arc = d.window_arcs.get(d.furthest).copied().unwrap_or(d.progress);
    d.path.point_at((arc + offset).min(d.aim_limit))
}

/// Rollouts [`furthest_nearest`] takes at a time.
const CHUNK: usize = 64;

/// The largest index over the rollouts of the window point nearest to the
/// rollout's last state (the first of equally near ones; 0 for an empty
/// window): for each chunk of rollouts, the window's points in turn, so
/// the inner loop runs over the rollouts side by side.
pub(crate) fn furthest_nearest(states: &RolloutStates, window: &[Point]) -> usize {
    let batch = states.batch();
    let last = (states.steps() - 1) * batch;
    let (xs, ys) = (&states.x()[last..], &states.y()[last..]);
    let mut furthest = 0;
    for (xs, ys) in xs.chunks(CHUNK).zip(ys.chunks(CHUNK)) {
        let mut best = [f64::INFINITY; CHUNK];
        let mut index = [0u32; CHUNK];
        for (j, p) in window.iter().enumerate() {
            for (((b, n), &x), &y) in best.iter_mut().zip(index.iter_mut()).zip(xs).zip(ys) {
                let (dx, dy) = (x - p.x, y - p.y);
                let d2 = dx * dx + dy * dy;
                if d2 < *b {
                    *b = d2;
                    *n = j as u32;
                }
            }
        }
        furthest = furthest.max(index[..xs.len()].iter().copied().max().unwrap_or(0));
    }
    furthest as usize
}

/// Nav2's path-follow critic: `weight` times the distance from each
/// rollout's last state to the aim point ([`CriticData::path_window`]; the
/// point `offset` metres of arc beyond the furthest one a rollout ends
/// nearest to). Off within `threshold` of the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathFollowCritic {
    weight: f64,
    offset: f64,
    threshold: f64,
}

impl PathFollowCritic {
    /// The critic with its weight, offset (metres) and goal threshold (metres).
    pub fn new(weight: f64, offset: f64, threshold: f64) -> Self {
        Self {
            weight,
            offset,
            threshold,
        }
    }
}

impl Critic for PathFollowCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if d.near_goal(self.threshold) {
            return;
        }
        let target = aim(d, self.offset);
        let batch = d.batch();
        let last = (d.steps() - 1) * batch;
        let (xs, ys) = (&d.states.x()[last..], &d.states.y()[last..]);
        for ((c, &x), &y) in costs.iter_mut().zip(xs).zip(ys) {
            let (dx, dy) = (x - target.x, y - target.y);
            *c += self.weight * (dx * dx + dy * dy).sqrt();
        }
    }
    fn name(&self) -> &str {
        "path_follow"
    }
}

/// Segments the path-align critic searches ahead of a rollout's first
/// measured state (from the window's start).
const SEARCH_FIRST: usize = 8;
/// Segments searched behind and ahead of the previous measured state's
/// nearest one.
const SEARCH_BACK: usize = 2;
const SEARCH_AHEAD: usize = 4;

/// Nav2's path-align critic: `weight` times the mean distance from every
/// `stride`-th state to the stretch of path ahead of the robot
/// ([`CriticData::path_window`], its points joined by segments; each
/// state's nearest segment is searched among the few around the previous
/// measured state's, the first eight from the window's start for the
/// first, since a rollout moves along the window a few segments between
/// measured states). Off within `threshold` of the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathAlignCritic {
    weight: f64,
    stride: usize,
    threshold: f64,
}

impl PathAlignCritic {
    /// The critic with its weight, stride (states) and goal threshold (metres).
    pub fn new(weight: f64, stride: usize, threshold: f64) -> Self {
        Self {
            weight,
            stride: stride.max(1),
            threshold,
        }
    }
}

/// A segment of the path window: its start, its direction (end minus
/// start), and the divisor of the projection's parameter (the direction's
/// squared length where it is positive, infinity otherwise).
#[derive(Clone, Copy)]
struct Segment {
    ax: f64,
    ay: f64,
    ex: f64,
    ey: f64,
    div: f64,
}

impl Segment {
    fn new(a: Point, b: Point) -> Self {
        let (ex, ey) = (b.x - a.x, b.y - a.y);
        let len2 = ex * ex + ey * ey;
        Self {
            ax: a.x,
            ay: a.y,
            ex,
            ey,
            div: if len2 > 0.0 { len2 } else { f64::INFINITY },
        }
    }

    /// Squared distance from `(x, y)` to the segment, without branches:
    /// the projection's parameter `dot / len2` clamped to `[0, 1]`, 0
    /// where `dot` is not positive (which holds for a segment of zero
    /// length, whose `dot` is 0, or NaN for an infinite point).
    #[inline(always)]
    fn distance2(&self, x: f64, y: f64) -> f64 {
        let (px, py) = (x - self.ax, y - self.ay);
        let dot = px * self.ex + py * self.ey;
        // `q.min(1.0)` for every `q` (1 is neither NaN nor zero), as a
        // comparison and a selection.
        let q = dot / self.div;
        let q = if q < 1.0 { q } else { 1.0 };
        let u = if dot > 0.0 { q } else { 0.0 };
        let (dx, dy) = (px - u * self.ex, py - u * self.ey);
        dx * dx + dy * dy
    }
}

/// Rollouts [`align_row`] searches side by side.
const LANES: usize = 4;

/// For one measured step, each rollout's nearest segment among
/// `near - back ..= near + ahead` (clipped to the window; the first of
/// equally near ones) into `near`, and its squared distance into `d2`.
/// The rollouts go [`LANES`] at a time: every segment between the lanes'
/// lowest and highest candidates is measured in all lanes, and a lane
/// keeps it only within its own candidates, in increasing order with a
/// strict comparison, so each lane finds what its own scan would.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn align_row(
    segments: &[Segment],
    (back, ahead): (usize, usize),
    (xs, ys): (&[f64], &[f64]),
    near: &mut [f64],
    d2: &mut [f64],
) {
    // Segment indices as f64 (exact below 2^53), so the lanes compare and
    // select them as they do the distances.
    #[allow(clippy::cast_precision_loss)]
    let (back, ahead, last) = (back as f64, ahead as f64, (segments.len() - 1) as f64);
    for (((xs, ys), near), d2) in xs
        .chunks(LANES)
        .zip(ys.chunks(LANES))
        .zip(near.chunks_mut(LANES))
        .zip(d2.chunks_mut(LANES))
    {
        let m = xs.len();
        let (mut x, mut y, mut from, mut to) = ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
        // A lane that finds no segment nearer than infinity keeps its
        // previous one.
        let mut at = [0.0; LANES];
        for l in 0..LANES {
            // Lanes past the batch's end repeat the chunk's first rollout.
            let i = if l < m { l } else { 0 };
            x[l] = xs[i];
            y[l] = ys[i];
            at[l] = near[i];
            let (a, b) = (near[i] - back, near[i] + ahead);
            from[l] = if a > 0.0 { a } else { 0.0 };
            to[l] = if b < last { b } else { last };
        }
        let lo = from.iter().fold(f64::INFINITY, |m, &a| if a < m { a } else { m });
        let hi = to.iter().fold(0.0, |m, &b| if b > m { b } else { m });
        // Indices of the window, exact in f64.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let (lo, hi) = (lo as usize, hi as usize);
        let mut best = [f64::INFINITY; LANES];
        for (s, j) in segments[lo..=hi].iter().zip(lo..) {
            #[allow(clippy::cast_precision_loss)]
            let jf = j as f64;
            for l in 0..LANES {
                let d = s.distance2(x[l], y[l]);
                let keep = (jf >= from[l]) & (jf <= to[l]) & (d < best[l]);
                best[l] = if keep { d } else { best[l] };
                at[l] = if keep { jf } else { at[l] };
            }
        }
        near.copy_from_slice(&at[..m]);
        d2.copy_from_slice(&best[..m]);
    }
}

impl Critic for PathAlignCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if d.near_goal(self.threshold) {
            return;
        }
        let window = d.path_window;
        if window.is_empty() {
            return;
        }
        let batch = d.batch();
        let (xs, ys) = (d.states.x(), d.states.y());
        let measured: Vec<usize> = (self.stride - 1..d.steps()).step_by(self.stride).collect();
        if measured.is_empty() {
            return;
        }
        let k = self.weight / measured.len() as f64;
        if window.len() == 1 {
            for &step in &measured {
                for (i, c) in costs.iter_mut().enumerate() {
                    let at = step * batch + i;
                    *c += k * libm::hypot(xs[at] - window[0].x, ys[at] - window[0].y);
                }
            }
            return;
        }
        // Each rollout's nearest segment, searched near the previous one:
        // between two measured states a rollout moves at most a few
        // segments along the window.
        let segments: Vec<Segment> = window.windows(2).map(|s| Segment::new(s[0], s[1])).collect();
        let mut near = vec![0.0; batch];
        let mut d2 = vec![0.0; batch];
        for (n, &step) in measured.iter().enumerate() {
            let search = if n == 0 {
                (0, SEARCH_FIRST)
            } else {
                (SEARCH_BACK, SEARCH_AHEAD)
            };
            let row = step * batch..(step + 1) * batch;
            align_row(&segments, search, (&xs[row.clone()], &ys[row]), &mut near, &mut d2);
            for (c, &d) in costs.iter_mut().zip(&d2) {
                *c += k * d.sqrt();
            }
        }
    }
    fn name(&self) -> &str {
        "path_align"
    }
}

/// Nav2's path-angle critic: when the robot's heading is more than
/// `max_angle` from the direction to the aim point (as the path-follow
/// critic's, `offset` metres beyond the furthest point reached), `weight` times the mean over every `stride`-th state of the
/// absolute angle between the state's heading and the direction from it to
/// that point. Off within `threshold` of the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathAngleCritic {
    weight: f64,
    offset: f64,
    max_angle: f64,
    stride: usize,
    threshold: f64,
}

impl PathAngleCritic {
    /// The critic with its weight, offset (metres), threshold angle
    /// (radians), stride (states) and goal threshold (metres).
    pub fn new(weight: f64, offset: f64, max_angle: f64, stride: usize, threshold: f64) -> Self {
        Self {
            weight,
            offset,
            max_angle,
            stride: stride.max(1),
            threshold,
        }
    }
}

/// The absolute angle between the unit heading `(c, s)` and the vector
/// `(dx, dy)`, radians in `[0, pi]` (0 for a zero vector).
#[inline]
pub(super) fn angle_to(c: f64, s: f64, dx: f64, dy: f64) -> f64 {
    libm::atan2((c * dy - s * dx).abs(), c * dx + s * dy)
}

impl Critic for PathAngleCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if d.near_goal(self.threshold) {
            return;
        }
        let target = aim(d, self.offset);
        let (s0, c0) = libm::sincos(d.pose.theta);
        if angle_to(c0, s0, target.x - d.pose.x, target.y - d.pose.y) <= self.max_angle {
            return;
        }
        let batch = d.batch();
        let measured: Vec<usize> = (self.stride - 1..d.steps()).step_by(self.stride).collect();
        if measured.is_empty() {
            return;
        }
        let k = self.weight / measured.len() as f64;
        let (xs, ys, cs, ss) = (d.states.x(), d.states.y(), d.states.cos(), d.states.sin());
        for &step in &measured {
            for (i, c) in costs.iter_mut().enumerate() {
                let at = step * batch + i;
                *c += k * angle_to(cs[at], ss[at], target.x - xs[at], target.y - ys[at]);
            }
        }
    }
    fn name(&self) -> &str {
        "path_angle"
    }
}
