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
/// start) and that vector's squared length.
#[derive(Clone, Copy)]
struct Segment {
    ax: f64,
    ay: f64,
    ex: f64,
    ey: f64,
    len2: f64,
}

impl Segment {
    fn new(a: Point, b: Point) -> Self {
        let (ex, ey) = (b.x - a.x, b.y - a.y);
        Self {
            ax: a.x,
            ay: a.y,
            ex,
            ey,
            len2: ex * ex + ey * ey,
        }
    }

    /// Squared distance from `(x, y)` to the segment.
    #[inline]
    fn distance2(&self, x: f64, y: f64) -> f64 {
        let (px, py) = (x - self.ax, y - self.ay);
        let dot = px * self.ex + py * self.ey;
        // The projection's parameter clamped to [0, 1]; the division only
        // where it is not clamped (where it is, the quotient clamps to the
        // same end: rounding keeps the quotient's order to 0 and 1).
        let u = if self.len2 > 0.0 && dot > 0.0 {
            if dot >= self.len2 { 1.0 } else { dot / self.len2 }
        } else {
            0.0
        };
        let (dx, dy) = (px - u * self.ex, py - u * self.ey);
        dx * dx + dy * dy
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
        let last = segments.len() - 1;
        let mut near = vec![0usize; batch];
        for (n, &step) in measured.iter().enumerate() {
            let (back, ahead) = if n == 0 {
                (0, SEARCH_FIRST)
            } else {
                (SEARCH_BACK, SEARCH_AHEAD)
            };
            let row = step * batch..(step + 1) * batch;
            for (((c, n), &x), &y) in costs
                .iter_mut()
                .zip(near.iter_mut())
                .zip(&xs[row.clone()])
                .zip(&ys[row])
            {
                let from = n.saturating_sub(back);
                let to = (*n + ahead).min(last);
                let mut best = (f64::INFINITY, *n);
                for (j, s) in segments[from..=to].iter().enumerate() {
                    let d2 = s.distance2(x, y);
                    if d2 < best.0 {
                        best = (d2, from + j);
                    }
                }
                *n = best.1;
                *c += k * best.0.sqrt();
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
