//! [`check_path`]: an independent, dense check of a returned path against
//! its request, reporting [`PathViolation`]s.
//!
//! Independent of [`World::is_free_at`](crate::World::is_free_at) and its
//! distance field: the static map is tested cell by cell, by the geometry of
//! each occupied cell's square, and the moving obstacles by their shapes at
//! the interpolated times. It samples every segment at most
//! `min(robot radius, resolution) / 4` apart.

use std::fmt;

use ddmr_kinematics::{Path, angle_diff};

use crate::{PlanRequest, Point};

/// How strictly [`check_path`] judges a path.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PathCheck {
    /// Penetration of the robot disc into an obstacle tolerated on top of
    /// the world's documented cell quantisation, metres (default 0.05). It
    /// absorbs the planner's own sampling: a planner validating states every
    /// `d` metres may graze by about `d / 2` between them.
    pub penetration_tolerance: f64,
    /// Whether moving obstacles are checked (default `true`).
    pub moving_obstacles: bool,
    /// Whether arrival times must be `start_time + arc length /
    /// nominal_speed`, as [`PlanRequest::start_time`] documents (default `true`).
    pub arc_length_timing: bool,
    /// Absolute tolerance on times, seconds, scaled by `1 + |t|` (default 1e-6).
    pub time_epsilon: f64,
}

impl Default for PathCheck {
    fn default() -> Self {
        Self {
            penetration_tolerance: 0.05,
            moving_obstacles: true,
            arc_length_timing: true,
            time_epsilon: 1e-6,
        }
    }
}

/// One way a path breaks its request. Collisions and timing errors are
/// reported once per kind (the first found), so the list stays short.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PathViolation {
    /// The first pose is not the request's start position.
    WrongStart {
        /// Distance from the request's start, metres.
        distance: f64,
    },
    /// The first time is not the request's start time.
    WrongStartTime {
        /// The request's start time.
        expected: f64,
        /// The path's first time.
        got: f64,
    },
    /// The last pose is outside the goal tolerance (position or heading).
    GoalNotReached {
        /// Distance from the goal, metres.
        distance: f64,
        /// Heading error, radians (0 when the heading is free).
        heading_error: f64,
    },
    /// A time is below its predecessor.
    TimesDecrease {
        /// Index of the pose.
        index: usize,
    },
    /// A time differs from `start_time + arc length / nominal_speed`.
    Timing {
        /// Index of the pose.
        index: usize,
        /// The time arc length and nominal speed give.
        expected: f64,
        /// The path's time.
        got: f64,
    },
    /// A sampled state lies outside the map.
    OutsideMap {
        /// The state.
        at: Point,
        /// Its time.
        t: f64,
    },
    /// The robot disc overlaps an occupied cell beyond the tolerance.
    StaticCollision {
        /// The state.
        at: Point,
        /// Its time.
        t: f64,
        /// The occupied cell `(ix, iy)`.
        cell: (usize, usize),
        /// Robot radius minus the distance to the cell's square, metres.
        penetration: f64,
    },
    /// The robot disc overlaps a moving obstacle beyond the tolerance.
    MovingCollision {
        /// The state.
        at: Point,
        /// Its time.
        t: f64,
        /// Index of the obstacle in [`World::obstacles`](crate::World::obstacles).
        obstacle: usize,
        /// Robot radius minus the distance to the obstacle, metres.
        penetration: f64,
    },
}

impl fmt::Display for PathViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::WrongStart { distance } => write!(f, "the path starts {distance} m from the request's start"),
            Self::WrongStartTime { expected, got } => {
                write!(f, "the path starts at t = {got} s, the request at t = {expected} s")
            }
            Self::GoalNotReached {
                distance,
                heading_error,
            } => write!(
                f,
                "the path ends {distance} m (heading error {heading_error} rad) from the goal, outside the tolerance"
            ),
            Self::TimesDecrease { index } => write!(f, "time {index} is below its predecessor"),
            Self::Timing { index, expected, got } => write!(
                f,
                "time {index} is {got} s, but start_time + arc length / nominal_speed = {expected} s"
            ),
            Self::OutsideMap { at, t } => write!(f, "state ({}, {}) at t = {t} s is outside the map", at.x, at.y),
            Self::StaticCollision {
                at,
                t,
                cell,
                penetration,
            } => write!(
                f,
                "state ({}, {}) at t = {t} s overlaps occupied cell {cell:?} by {penetration} m",
                at.x, at.y
            ),
            Self::MovingCollision {
                at,
                t,
                obstacle,
                penetration,
            } => write!(
                f,
                "state ({}, {}) at t = {t} s overlaps moving obstacle {obstacle} by {penetration} m",
                at.x, at.y
            ),
        }
    }
}

/// Checks `path` against `request`: starts at the start position and start
/// time, ends within the goal tolerance (and heading tolerance, if set),
/// times never decrease and (if [`PathCheck::arc_length_timing`]) follow arc
/// length at the nominal speed, and the robot disc, sampled densely along
/// every segment at linearly interpolated times, stays in the map, off the
/// static cells and off the moving obstacles. An empty list means the path
/// passed.
///
/// The static test is exact cell geometry with a documented allowance:
/// [`World`](crate::World) resolves its static check at cell level (a state
/// is free when its cell's centre is more than the robot radius from every
/// occupied cell's centre), which lets the disc overlap an occupied square
/// by up to `sqrt(2) * resolution`; that, plus
/// [`PathCheck::penetration_tolerance`], is tolerated. A state whose centre
/// lies inside an occupied cell is always a violation. Moving obstacles get
/// only the tolerance (the world checks them exactly).
///
/// ```
/// use occupancy_grid::testing::{PathCheck, PathViolation, check_path};
/// use occupancy_grid::{OccupancyGrid, Path, PlanRequest, Point, Pose2, World};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(4.0, 0.0), Point::new(5.0, 10.0), true)?;
/// let world = World::new(grid, 0.2)?;
/// let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 1.0, 0.0));
/// // Straight through the wall.
/// let path = Path::from_points(&[Point::new(1.0, 1.0), Point::new(9.0, 1.0)], 0.0, 1.0)?;
/// let violations = check_path(&request, &path, &PathCheck::default());
/// assert!(matches!(violations[..], [PathViolation::StaticCollision { .. }]));
/// # Ok(()) }
/// ```
pub fn check_path(request: &PlanRequest<'_>, path: &Path, check: &PathCheck) -> Vec<PathViolation> {
    let mut out = Vec::new();
    let (poses, times) = (path.poses(), path.times());
    let start = request.start_point();
    let d0 = (poses[0].position() - start).norm();
    if d0 > 1e-9 * (1.0 + start.coords.norm()) {
        out.push(PathViolation::WrongStart { distance: d0 });
    }
    if !close(times[0], request.start_time, check.time_epsilon) {
        out.push(PathViolation::WrongStartTime {
            expected: request.start_time,
            got: times[0],
        });
    }
    let last = path.last();
    let distance = (last.position() - request.goal_point()).norm();
    let heading_error = request
        .goal_heading_tolerance
        .map_or(0.0, |_| angle_diff(last.theta, request.goal.theta).abs());
    let heading_ok = request.goal_heading_tolerance.is_none_or(|h| heading_error <= h + 1e-9);
    if distance > request.goal_tolerance + 1e-9 * (1.0 + request.goal_tolerance) || !heading_ok {
        out.push(PathViolation::GoalNotReached {
            distance,
            heading_error,
        });
    }
    if let Some(index) = (1..times.len()).find(|&i| times[i] < times[i - 1]) {
        out.push(PathViolation::TimesDecrease { index });
    }
    if check.arc_length_timing {
        let arc = path.arc_lengths();
        let bad = (0..times.len()).find_map(|i| {
            let expected = request.time_at(arc[i]);
            (!close(times[i], expected, check.time_epsilon)).then_some(PathViolation::Timing {
                index: i,
                expected,
                got: times[i],
            })
        });
        out.extend(bad);
    }
    collisions(request, path, check, &mut out);
    out
}

fn close(a: f64, b: f64, eps: f64) -> bool {
    (a - b).abs() <= eps * (1.0 + b.abs())
}

/// The dense sweep: at most one violation per kind, and it stops at the
/// first state outside the map (so a huge jump costs one sample).
fn collisions(request: &PlanRequest<'_>, path: &Path, check: &PathCheck, out: &mut Vec<PathViolation>) {
    let world = request.world;
    let grid = world.grid();
    let res = grid.resolution();
    let r = world.robot_radius();
    let step = if r > 0.0 { r.min(res) } else { res } / 4.0;
    let (poses, times) = (path.poses(), path.times());
    let (mut found_static, mut found_moving) = (false, false);
    let mut visit = |p: Point, t: f64| -> bool {
        let (lo, hi) = world.bounds();
        if !(p.x >= lo.x && p.y >= lo.y && p.x < hi.x && p.y < hi.y) {
            out.push(PathViolation::OutsideMap { at: p, t });
            return false;
        }
        if !found_static && let Some((cell, penetration)) = static_overlap(world, p, check.penetration_tolerance) {
            out.push(PathViolation::StaticCollision {
                at: p,
                t,
                cell,
                penetration,
            });
            found_static = true;
        }
        if check.moving_obstacles && !found_moving {
            for (i, o) in world.obstacles().iter().enumerate() {
                let d = o.shape().distance_to_point(o.position_at(t), o.orientation(), p);
                if r - d > check.penetration_tolerance {
                    out.push(PathViolation::MovingCollision {
                        at: p,
                        t,
                        obstacle: i,
                        penetration: r - d,
                    });
                    found_moving = true;
                    break;
                }
            }
        }
        true
    };
    if poses.len() == 1 {
        visit(poses[0].position(), times[0]);
        return;
    }
    for i in 0..poses.len() - 1 {
        let (a, b) = (poses[i].position(), poses[i + 1].position());
        let n = ((b - a).norm() / step).ceil().max(1.0);
        // A segment within the map has at most (map diagonal / step) samples;
        // one leaving it stops at its first outside sample.
        let n = n.min(1e9) as u64;
        for k in 0..=n {
            let s = k as f64 / n as f64;
            if !visit(a + (b - a) * s, times[i] + (times[i + 1] - times[i]) * s) {
                return;
            }
        }
    }
}

/// The worst occupied cell the robot disc at `p` overlaps beyond the
/// allowance, with its penetration.
fn static_overlap(world: &crate::World, p: Point, tolerance: f64) -> Option<((usize, usize), f64)> {
    let grid = world.grid();
    let (res, o) = (grid.resolution(), grid.origin());
    let r = world.robot_radius();
    let own = (
        ((p.x - o.x) / res).floor() as usize,
        ((p.y - o.y) / res).floor() as usize,
    );
    if grid.is_occupied_cell(own.0, own.1) {
        return Some((own, r));
    }
    let reach = r - core::f64::consts::SQRT_2 * res - tolerance;
    if reach <= 0.0 {
        return None;
    }
    let cell = |v: f64, o: f64| ((v - o) / res).floor().max(0.0) as usize;
    let (x0, x1) = (cell(p.x - reach, o.x), cell(p.x + reach, o.x).min(grid.width() - 1));
    let (y0, y1) = (cell(p.y - reach, o.y), cell(p.y + reach, o.y).min(grid.height() - 1));
    let mut worst: Option<((usize, usize), f64)> = None;
    for iy in y0..=y1 {
        for ix in x0..=x1 {
            if !grid.is_occupied_cell(ix, iy) {
                continue;
            }
            let (cx0, cy0) = (o.x + ix as f64 * res, o.y + iy as f64 * res);
            let dx = (cx0 - p.x).max(p.x - (cx0 + res)).max(0.0);
            let dy = (cy0 - p.y).max(p.y - (cy0 + res)).max(0.0);
            let d = dx.hypot(dy);
            if d < reach && worst.is_none_or(|(_, w)| r - d > w) {
                worst = Some(((ix, iy), r - d));
            }
        }
    }
    worst
}
