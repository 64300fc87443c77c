//! Path smoothing by gradient descent (Dolgov et al. 2010, section 4), with
//! a guard that keeps every accepted move collision-free and within the
//! curvature bound.
//!
//! The vertices move one at a time (Gauss-Seidel order). A move is kept only
//! if, with the new position, every pose pair and vertex it affects still
//! turns by at most its chord over `R` and both chords through the vertex
//! stay collision-free; otherwise the step is halved a few times and then
//! given up for that vertex. With moving obstacles, after each sweep the
//! whole path is re-timed and checked again (the obstacles see the new
//! arrival times); a sweep that fails this is undone and smoothing stops.
//! The result is checked whole once more before it is returned. So it is at
//! least as valid as the search's path, whatever the weights.
//!
//! Smoothing honours the request's wall-time limit: the clock is read
//! before every sweep and every [`CLOCK_INTERVAL`] vertices within one, and
//! once the deadline has passed the search's (valid, unsmoothed) path is
//! returned, rather than failing a plan that was found in time.
//!
//! A moved vertex's heading is its original heading turned by the change in
//! the direction of the bisector of its two chords: zero displacement gives
//! back the original pose exactly, and on a smoothed polyline the heading
//! follows the chords.

use std::time::Instant;

use ddmr_kinematics::{Pose2, angle_diff, normalize_angle};
use ddmr_occupancy_grid::{Direction, Path, PlanRequest, Point};

use crate::collision::Checker;
use crate::config::SmootherConfig;
use crate::curve::{Run, Segment, SegmentKind};

/// Halvings of a vertex's step tried before it stays put for this sweep.
const MAX_HALVINGS: usize = 3;

/// Vertices moved between two looks at the clock within a sweep.
const CLOCK_INTERVAL: usize = 64;

/// The turn between the ends of a chord of length `d` on a circle of
/// radius `r`: `2 asin(d / 2r)`, the most a path of curvature at most `1 / r`
/// can turn between two points `d` apart along a single arc.
fn arc_turn(d: f64, r: f64) -> f64 {
    2.0 * libm::asin((0.5 * d / r).min(1.0))
}

struct Smoother<'a, 'c, 'w> {
    original: &'a Path,
    config: &'a SmootherConfig,
    checker: &'a Checker<'c>,
    request: &'a PlanRequest<'w>,
    fixed: Vec<bool>,
    /// Bisector direction of each vertex on the original path.
    bisector0: Vec<f64>,
    /// The minimum turning radius.
    radius: f64,
    spacing: f64,
    pts: Vec<Point>,
    times: Vec<f64>,
    /// The time of the first pose: the arrival times are by arc length from it.
    start_time: f64,
    deadline: Option<Instant>,
}

/// Smooths `path` (see [`SmootherConfig`]); returns it unchanged when no
/// move can be made safely or when `deadline` passes before smoothing ends.
///
/// `waits` lists the path's wait segments (pose `i` to `i + 1` at one
/// position, ascending). The pieces between them are smoothed one by one,
/// each timed by arc length from its first pose's time; a piece's ends stay
/// put (as every path's do), so the waits keep their poses, and the time
/// each wait ends. A smoothed piece may reach its wait earlier or later: it
/// is kept only if it arrives no later than the wait ends and the longer or
/// shorter wait that results is free ([`Checker::wait_free`]); otherwise
/// that piece stays as the search found it.
pub(crate) fn smooth(
    path: &Path,
    waits: &[usize],
    config: &SmootherConfig,
    checker: &Checker<'_>,
    turning_radius: f64,
    request: &PlanRequest<'_>,
    deadline: Option<Instant>,
) -> Path {
    if waits.is_empty() {
        return smooth_piece(
            path,
            request.start_time,
            config,
            checker,
            turning_radius,
            request,
            deadline,
        );
    }
    let n = path.poses().len();
    let (poses, dirs, times) = (path.poses(), path.directions(), path.times());
    let mut out_poses = Vec::with_capacity(n);
    let mut out_dirs = Vec::with_capacity(n.saturating_sub(1));
    let mut out_times = Vec::with_capacity(n);
    // Pose index where the current piece starts.
    let mut a = 0;
    let mut w = 0;
    while a < n {
        // The piece runs to the next wait segment's first pose, or the end.
        let b = waits.get(w).copied().unwrap_or(n - 1).min(n - 1);
        let original = Path::new(poses[a..=b].to_vec(), dirs[a..b].to_vec(), times[a..=b].to_vec());
        let piece = original.as_ref().ok().map(|orig| {
            let smoothed = smooth_piece(orig, times[a], config, checker, turning_radius, request, deadline);
            let end = smoothed.end_time();
            let keeps_wait = b + 1 >= n || (end <= times[b + 1] && checker.wait_free(poses[b], end, times[b + 1]));
            if keeps_wait { smoothed } else { orig.clone() }
        });
        let Some(piece) = piece else {
            return path.clone();
        };
        out_poses.extend_from_slice(piece.poses());
        out_dirs.extend_from_slice(piece.directions());
        out_times.extend_from_slice(piece.times());
        // The waits after the piece: their poses and times as found.
        let mut c = b;
        while waits.get(w) == Some(&c) {
            out_dirs.push(dirs[c]);
            c += 1;
            w += 1;
            if c + 1 < n && waits.get(w) == Some(&c) {
                out_poses.push(poses[c]);
                out_times.push(times[c]);
            }
        }
        if c == b {
            break;
        }
        a = c;
    }
    Path::new(out_poses, out_dirs, out_times).unwrap_or_else(|_| path.clone())
}

/// Smooths one piece of a path without waits, timed from `start_time`.
fn smooth_piece(
    path: &Path,
    start_time: f64,
    config: &SmootherConfig,
    checker: &Checker<'_>,
    turning_radius: f64,
    request: &PlanRequest<'_>,
    deadline: Option<Instant>,
) -> Path {
    let n = path.poses().len();
    if n < 7 || deadline.is_some_and(|d| Instant::now() >= d) {
        return path.clone();
    }
    let fixed = fixed_vertices(path);
    if fixed.iter().all(|&f| f) {
        return path.clone();
    }
    let pts: Vec<Point> = path.poses().iter().map(|p| Point::new(p.x, p.y)).collect();
    #[allow(clippy::cast_precision_loss)]
    let spacing = (path.length() / (n - 1) as f64).max(1e-9);
    let bisector0 = (0..n).map(|i| bisector(&pts, i)).collect();
    let mut s = Smoother {
        original: path,
        config,
        checker,
        request,
        fixed,
        bisector0,
        radius: turning_radius,
        spacing,
        times: path.times().to_vec(),
        pts,
        start_time,
        deadline,
    };
    if !s.globally_valid(&s.poses(&s.pts)) {
        return path.clone();
    }
    // The local checks of each move cover the static map and the curvature
    // bound; moving obstacles also see the arrival times, which every move
    // shifts a little, so with moving obstacles each sweep is re-checked whole.
    let dynamic = !request.world.obstacles().is_empty();
    for _ in 0..config.iterations {
        if s.expired() {
            return path.clone();
        }
        let before = s.pts.clone();
        let Some(moved) = s.sweep() else {
            return path.clone();
        };
        let poses = s.poses(&s.pts);
        if dynamic && !s.globally_valid(&poses) {
            s.pts = before;
            break;
        }
        if let Some(p) = timed(&poses, path.directions(), start_time, request) {
            s.times = p.times().to_vec();
        }
        if moved < 1e-4 * spacing {
            break;
        }
    }
    if s.expired() {
        return path.clone();
    }
    let poses = s.poses(&s.pts);
    // A last check of everything at once; it cannot fail unless the local
    // checks missed something, and then the search's path is returned.
    match timed(&poses, path.directions(), start_time, request) {
        Some(p) if s.globally_valid(&poses) => p,
        _ => path.clone(),
    }
}

/// Endpoints, cusps and two vertices either side of them keep their poses,
/// so the end headings and the gear changes are exactly the search's.
fn fixed_vertices(path: &Path) -> Vec<bool> {
    let n = path.poses().len();
    let mut fixed = vec![false; n];
    let pin = |i: usize, fixed: &mut Vec<bool>| {
        for f in fixed.iter_mut().take((i + 2).min(n - 1) + 1).skip(i.saturating_sub(2)) {
            *f = true;
        }
    };
    pin(0, &mut fixed);
    pin(n - 1, &mut fixed);
    for i in 1..path.directions().len() {
        if path.directions()[i] != path.directions()[i - 1] {
            pin(i, &mut fixed);
        }
    }
    fixed
}

/// Direction of the bisector of the two chords at vertex `i` (of the one chord at an end).
fn bisector(pts: &[Point], i: usize) -> f64 {
    let n = pts.len();
    let dir = |a: Point, b: Point| libm::atan2(b.y - a.y, b.x - a.x);
    if i == 0 {
        return dir(pts[0], pts[1]);
    }
    if i + 1 == n {
        return dir(pts[n - 2], pts[n - 1]);
    }
    let (h1, h2) = (dir(pts[i - 1], pts[i]), dir(pts[i], pts[i + 1]));
    h1 + 0.5 * angle_diff(h2, h1)
}

/// How much the turn between the chords at `b` exceeds what a circle of
/// radius `r` through the chords' ends allows (`asin(c1 / 2r) + asin(c2 /
/// 2r)`, exact for consecutive chords of one arc); positive means too sharp.
fn turn_excess(a: Point, b: Point, c: Point, r: f64) -> f64 {
    let (u, v) = (b - a, c - b);
    let (lu, lv) = (u.norm(), v.norm());
    if lu <= 0.0 || lv <= 0.0 {
        return f64::INFINITY;
    }
    let turn = libm::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y).abs();
    turn - 0.5 * (arc_turn(lu, r) + arc_turn(lv, r))
}

fn timed(poses: &[Pose2], directions: &[Direction], start_time: f64, request: &PlanRequest<'_>) -> Option<Path> {
    Path::timed(poses.to_vec(), directions.to_vec(), start_time, request.nominal_speed).ok()
}

impl Smoother<'_, '_, '_> {
    fn heading(&self, pts: &[Point], i: usize) -> f64 {
        if self.fixed[i] {
            return self.original.poses()[i].theta;
        }
        normalize_angle(self.original.poses()[i].theta + angle_diff(bisector(pts, i), self.bisector0[i]))
    }

    fn poses(&self, pts: &[Point]) -> Vec<Pose2> {
        (0..pts.len())
            .map(|i| Pose2::new(pts[i].x, pts[i].y, self.heading(pts, i)))
            .collect()
    }

    /// Whether the deadline has passed.
    fn expired(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// One Gauss-Seidel pass over the movable vertices; returns the largest
    /// move, or `None` if the deadline passed during the pass.
    fn sweep(&mut self) -> Option<f64> {
        let n = self.pts.len();
        let mut largest: f64 = 0.0;
        for i in 2..n - 2 {
            if self.fixed[i] {
                continue;
            }
            if i.is_multiple_of(CLOCK_INTERVAL) && self.expired() {
                return None;
            }
            let (gx, gy) = self.gradient(i);
            // A move below a nanometre per metre of spacing changes nothing.
            if libm::hypot(gx, gy) * self.config.step < 1e-9 * self.spacing {
                continue;
            }
            let old = self.pts[i];
            let mut step = self.config.step;
            for _ in 0..=MAX_HALVINGS {
                let trial = Point::new(old.x - step * gx, old.y - step * gy);
                self.pts[i] = trial;
                if self.locally_valid(i) {
                    largest = largest.max((trial - old).norm());
                    break;
                }
                self.pts[i] = old;
                step *= 0.5;
            }
        }
        Some(largest)
    }

    /// The objective's gradient at vertex `i`, in metres of suggested move.
    fn gradient(&self, i: usize) -> (f64, f64) {
        let c = self.config;
        let pts = &self.pts;
        let (mut gx, mut gy) = (0.0, 0.0);
        // Smoothness: d/dx_i of sum |x_{j+1} - 2 x_j + x_{j-1}|^2, scaled by
        // 1/8 so that a unit step is stable (the operator's norm is 32).
        if c.w_smooth > 0.0 {
            let w = [1.0, -4.0, 6.0, -4.0, 1.0];
            let (mut sx, mut sy) = (0.0, 0.0);
            for (k, &wk) in w.iter().enumerate() {
                sx += wk * pts[i + k - 2].x;
                sy += wk * pts[i + k - 2].y;
            }
            gx += c.w_smooth * sx / 4.0;
            gy += c.w_smooth * sy / 4.0;
        }
        // Obstacles: (d_max - margin)^2 where the clearance margin is below d_max.
        if c.w_obstacle > 0.0 {
            let t = self.times[i];
            let radius = self.request.world.robot_radius();
            let clear = |p: Point| self.request.world.clearance_at(p, t) - radius;
            let c0 = clear(pts[i]);
            if c0 < c.obstacle_distance {
                let e = self.request.world.grid().resolution();
                let p = pts[i];
                let dx = (clear(Point::new(p.x + e, p.y)) - clear(Point::new(p.x - e, p.y))) / (2.0 * e);
                let dy = (clear(Point::new(p.x, p.y + e)) - clear(Point::new(p.x, p.y - e))) / (2.0 * e);
                let k = -2.0 * c.w_obstacle * (c.obstacle_distance - c0);
                gx += k * dx;
                gy += k * dy;
            }
        }
        // Curvature: (kappa_j - kappa_max)^2 where sharper, for the three
        // turns that depend on x_i; numerical gradient scaled by spacing^2.
        if c.w_curvature > 0.0 {
            let n = pts.len();
            let penalty = |q: Point| -> f64 {
                let at = |j: usize| if j == i { q } else { pts[j] };
                ((i - 1)..=(i + 1))
                    .filter(|&j| j >= 1 && j + 1 < n)
                    .map(|j| turn_excess(at(j - 1), at(j), at(j + 1), self.radius).max(0.0).powi(2))
                    .sum()
            };
            if penalty(pts[i]) > 0.0 {
                let e = 1e-4 * self.spacing;
                let p = pts[i];
                let dx = (penalty(Point::new(p.x + e, p.y)) - penalty(Point::new(p.x - e, p.y))) / (2.0 * e);
                let dy = (penalty(Point::new(p.x, p.y + e)) - penalty(Point::new(p.x, p.y - e))) / (2.0 * e);
                let scale = c.w_curvature * self.spacing * self.spacing;
                gx += scale * dx;
                gy += scale * dy;
            }
        }
        (gx, gy)
    }

    /// The constraints a move of vertex `i` can change: headings of `i - 1
    /// ..= i + 1`, so the pose pairs from `i - 2` to `i + 2`, the turns at
    /// `i - 1 ..= i + 1`, and the two chords through `i`.
    fn locally_valid(&self, i: usize) -> bool {
        let n = self.pts.len();
        let lo = i.saturating_sub(2);
        let hi = (i + 2).min(n - 1);
        let poses: Vec<Pose2> = (lo..=hi)
            .map(|k| Pose2::new(self.pts[k].x, self.pts[k].y, self.heading(&self.pts, k)))
            .collect();
        let dirs = &self.original.directions();
        if !pairs_ok(&poses, &dirs[lo..hi], self.radius) {
            return false;
        }
        for k in (i - 1)..=(i + 1) {
            if k >= 1
                && k + 1 < n
                && dirs[k - 1] == dirs[k]
                && turn_excess(self.pts[k - 1], self.pts[k], self.pts[k + 1], self.radius) > 1e-9
            {
                return false;
            }
        }
        let runs = [
            chord_run(self.pts[i - 1], self.pts[i], 0.0),
            chord_run(self.pts[i], self.pts[i + 1], (self.pts[i] - self.pts[i - 1]).norm()),
        ];
        self.checker.runs_free(&runs, self.times[i - 1])
    }

    fn globally_valid(&self, poses: &[Pose2]) -> bool {
        let dirs = &self.original.directions();
        if !pairs_ok(poses, dirs, self.radius) {
            return false;
        }
        for k in 1..poses.len() - 1 {
            if dirs[k - 1] == dirs[k] {
                let p = |j: usize| Point::new(poses[j].x, poses[j].y);
                if turn_excess(p(k - 1), p(k), p(k + 1), self.radius) > 1e-9 {
                    return false;
                }
            }
        }
        let mut runs = Vec::with_capacity(poses.len());
        let mut s0 = 0.0;
        for w in poses.windows(2) {
            let (a, b) = (Point::new(w[0].x, w[0].y), Point::new(w[1].x, w[1].y));
            runs.push(chord_run(a, b, s0));
            s0 += (b - a).norm();
        }
        self.checker.runs_free(&runs, self.start_time)
    }
}

/// Every consecutive pair turns by at most as much as an arc of radius `r`
/// with the same chord, and its chord leaves along the pair's mean heading
/// (reversed in reverse gear) to within half that turn. `directions[k]` is
/// the gear from `poses[k]` to `poses[k + 1]`.
fn pairs_ok(poses: &[Pose2], directions: &[Direction], r: f64) -> bool {
    poses.windows(2).zip(directions).all(|(w, &dir)| {
        let d = w[0].distance(&w[1]);
        let turn = angle_diff(w[1].theta, w[0].theta);
        let limit = arc_turn(d, r);
        if turn.abs() > limit + 1e-9 {
            return false;
        }
        if d <= 1e-9 {
            return true;
        }
        let chord = libm::atan2(w[1].y - w[0].y, w[1].x - w[0].x);
        let mut along = w[0].theta + 0.5 * turn;
        if dir == Direction::Reverse {
            along += core::f64::consts::PI;
        }
        angle_diff(chord, along).abs() <= 0.5 * limit + 1e-9
    })
}

/// The chord from `a` to `b` as a one-step straight run starting `s0` metres along.
fn chord_run(a: Point, b: Point, s0: f64) -> Run {
    let d = b - a;
    let length = d.norm();
    let seg = Segment::from_parts(SegmentKind::Straight, Direction::Forward, length);
    Run::new(
        Pose2::new(a.x, a.y, libm::atan2(d.y, d.x)),
        &seg,
        length.max(1e-12),
        s0,
        1.0,
    )
}
