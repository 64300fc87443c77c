//! Predicting a collision along the remaining path.

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{MovingObstacle, Point};
use ddmr_pid_control::{STEP_RESOLUTION, check_time_interval, max_resolved_time};

use super::check_count;
use crate::error::{NavError, finite, non_negative, positive};
use crate::tracked::TrackedPath;

/// The earliest time within `horizon` seconds of `now` at which the robot,
/// following `path` from arc length `from`, comes within `radius` of one of
/// `obstacles`; `None` if it does not. The navigator's trigger (b).
///
/// Each state, `spacing` metres apart, is checked at two times: the plan's
/// (the reference's schedule) and the robot's own at the path's speed from
/// where it is now. After the path's end the robot is assumed to wait at
/// the end point until the horizon. Obstacles that cannot come near the
/// checked stretch of path within the horizon (a bounding box of the
/// stretch against a circle that holds the obstacle over the horizon) are
/// skipped, which leaves the answer unchanged.
///
/// # Errors
/// [`NavError::Param`] naming the
/// argument: `from` and `now` must be finite, `radius` and `horizon` finite
/// and not negative, `spacing` positive, and the horizon at the path's speed
/// must hold at most [`MAX_CHECKS`] states. The clock must resolve the time
/// between checked states, `dt = spacing / speed`, over the whole horizon
/// (pid-control's rule, [`STEP_RESOLUTION`](ddmr_pid_control::STEP_RESOLUTION):
/// `|t| <= `[`max_resolved_time`](ddmr_pid_control::max_resolved_time)`(dt)`
/// for `t` in `[now, now + horizon]`, else the error names `now` or
/// `horizon`), and arc length must resolve the spacing along the path
/// (`length <= max_resolved_time(spacing)`, else it names `spacing`), so
/// every step of the check advances.
pub fn predicted_collision(
    path: &TrackedPath,
    from: f64,
    now: f64,
    radius: f64,
    obstacles: &[MovingObstacle],
    horizon: f64,
    spacing: f64,
) -> Result<Option<f64>, NavError> {
    finite("from", from)?;
    finite("now", now)?;
    non_negative("radius", radius, "the robot radius is in metres, zero or positive")?;
    non_negative("horizon", horizon, "the horizon is in seconds, zero or positive")?;
    positive(
        "spacing",
        spacing,
        "the spacing of the checked states must be greater than zero (metres)",
    )?;
    check_count("spacing", path.speed(), horizon, spacing)?;
    check_resolution(path.speed(), now, horizon, spacing, path.length())?;
    Ok(collision_within(path, from, now, radius, obstacles, horizon, spacing))
}

/// Most states one predicted-collision check may visit along the path
/// (`speed * horizon / spacing`).
pub const MAX_CHECKS: f64 = 1e7;

/// The clock resolves the time between checked states over
/// `[now, now + horizon]`, and arc length resolves `spacing` up to `length`.
fn check_resolution(speed: f64, now: f64, horizon: f64, spacing: f64, length: f64) -> Result<(), NavError> {
    let dt = spacing / speed;
    if dt == 0.0 {
        return Err(ParamError::new(
            "spacing",
            spacing,
            Expected::AtLeast {
                min: speed * f64::MIN_POSITIVE,
            },
            "spacing / speed underflows to zero seconds between checked states; use a coarser spacing",
        )
        .into());
    }
    check_time_interval("now", now, "horizon", horizon, dt)?;
    if length > max_resolved_time(spacing) {
        return Err(ParamError::new(
            "spacing",
            spacing,
            Expected::AtLeast {
                min: length * f64::EPSILON / STEP_RESOLUTION,
            },
            "too fine for the path's length: arc length s + spacing would not advance to six digits; use a coarser spacing",
        )
        .into());
    }
    Ok(())
}

fn collision_within(
    path: &TrackedPath,
    from: f64,
    now: f64,
    radius: f64,
    obstacles: &[MovingObstacle],
    horizon: f64,
    spacing: f64,
) -> Option<f64> {
    if path.is_timed() {
        return timed_collision_within(path, from, now, radius, obstacles, horizon, spacing);
    }
    let speed = path.speed();
    let until = now + horizon;
    let len = path.length();
    let from = from.clamp(0.0, len);
    // The states checked: arc lengths up to where both schedules pass the horizon.
    let by_own = from + speed * horizon;
    let by_plan = (until - path.start_time()) * speed;
    let reach = by_own.max(by_plan).min(len);
    // Only the obstacles that can come near that stretch within the horizon.
    let (lo, hi) = stretch_box(path, from, reach);
    let near: Vec<&MovingObstacle> = obstacles
        .iter()
        .filter(|o| {
            let (c, r) = reach_circle(o, now, horizon);
            let dx = (lo.x - c.x).max(c.x - hi.x).max(0.0);
            let dy = (lo.y - c.y).max(c.y - hi.y).max(0.0);
            libm::hypot(dx, dy) <= r + radius
        })
        .collect();
    if near.is_empty() {
        return None;
    }
    let hits = |p: Point, t: f64| near.iter().any(|o| o.collides_with_disc(p, radius, t));
    let mut s = from;
    let start = s;
    loop {
        let own = now + (s - start) / speed;
        let planned = path.time_at_arc(s).max(now);
        let (lo, hi) = if own <= planned { (own, planned) } else { (planned, own) };
        if lo > until {
            return None;
        }
        let p = path.point_at(s);
        if hits(p, lo) {
            return Some(lo);
        }
        if hi <= until && hi > lo && hits(p, hi) {
            return Some(hi);
        }
        if s >= len {
            break;
        }
        let next = (s + spacing).min(len);
        if next <= s {
            // Unreachable: predicted_collision checked that s + spacing advances.
            break;
        }
        s = next;
    }
    let end = path.end();
    let mut t = (now + (len - start) / speed).min(path.end_time()).max(now);
    let dt = spacing / speed;
    while t <= until {
        if hits(end, t) {
            return Some(t);
        }
        let next = t + dt;
        if next <= t {
            // Unreachable: predicted_collision checked that t + dt advances.
            break;
        }
        t = next;
    }
    None
}

/// [`collision_within`] for a path that follows its own times (waits
/// included): the states are the plan's positions at times `spacing /
/// speed` apart from `now` to the horizon, each checked at its time on the
/// plan's schedule and on that schedule delayed by the robot's lag (how
/// long after the plan left arc length `from` the robot is there).
fn timed_collision_within(
    path: &TrackedPath,
    from: f64,
    now: f64,
    radius: f64,
    obstacles: &[MovingObstacle],
    horizon: f64,
    spacing: f64,
) -> Option<f64> {
    let until = now + horizon;
    let from = from.clamp(0.0, path.length());
    let reach = path.arc_at_time(until).max(from);
    let (lo, hi) = stretch_box(path, from, reach);
    let near: Vec<&MovingObstacle> = obstacles
        .iter()
        .filter(|o| {
            let (c, r) = reach_circle(o, now, horizon);
            let dx = (lo.x - c.x).max(c.x - hi.x).max(0.0);
            let dy = (lo.y - c.y).max(c.y - hi.y).max(0.0);
            libm::hypot(dx, dy) <= r + radius
        })
        .collect();
    if near.is_empty() {
        return None;
    }
    let hits = |p: Point, t: f64| near.iter().any(|o| o.collides_with_disc(p, radius, t));
    let lag = (now - path.leave_time_at_arc(from)).max(0.0);
    let dt = spacing / path.speed();
    let mut t = now;
    while t <= until {
        // On the plan's schedule, but never behind the robot.
        let planned = path.arc_at_time(t).max(from);
        if hits(path.point_at(planned), t) {
            return Some(t);
        }
        if lag > 0.0 && hits(path.point_at(path.arc_at_time(t - lag).max(from)), t) {
            return Some(t);
        }
        let next = t + dt;
        if next <= t {
            // Unreachable: predicted_collision checked that t + dt advances.
            break;
        }
        t = next;
    }
    None
}

/// The axis-aligned bounding box of `path` between arc lengths `from` and `to`.
fn stretch_box(path: &TrackedPath, from: f64, to: f64) -> (Point, Point) {
    let (a, b) = (path.point_at(from), path.point_at(to));
    let mut lo = Point::new(a.x.min(b.x), a.y.min(b.y));
    let mut hi = Point::new(a.x.max(b.x), a.y.max(b.y));
    let poses = &path.path().poses();
    let (first, last) = (path.segment_at(from), path.segment_at(to));
    for q in poses.iter().take(last + 1).skip(first + 1) {
        lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
    }
    (lo, hi)
}

/// A circle that contains the obstacle at every time in `[now, now + horizon]`.
fn reach_circle(o: &MovingObstacle, now: f64, horizon: f64) -> (Point, f64) {
    let (centre, reach) = o.motion().reach_circle(now, horizon);
    (centre, reach + o.shape().bounding_radius() + o.growth_at(now + horizon))
}
