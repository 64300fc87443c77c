//! The safety layer: between replans, brake when the commanded twist would
//! run into a predicted obstacle within the stopping distance.
//!
//! The method is a braking check (as in Nav2's collision monitor's
//! "approach" mode, and the braking-inevitable-collision states of Fraichard
//! and Asama): the robot's own motion is simulated forward with the twist it
//! is about to apply, held for the reaction time, then braked within the
//! acceleration limits down to rest, and each simulated state is checked
//! against the predicted obstacles at its time. It is chosen over velocity
//! obstacles because it uses the same predicted obstacles (any shape, any
//! motion, growing radii) and the same collision test as the rest of the
//! navigator, needs no linearisation of the robot's arcs, and only acts
//! when stopping is what keeps the robot clear: it never steers, so it
//! cannot lead the robot into the static map. What it cannot prevent is an
//! obstacle that drives into a robot at rest; such a collision is recorded
//! as "hit while stopped".

use ddmr_kinematics::{DiffDrive, Plant, Pose2, Twist};
use ddmr_occupancy_grid::{MovingObstacle, Point, World};

use crate::config::NavConfig;
use crate::record::SafetyReason;

/// Most states one safety check simulates; longer braking is simulated
/// with a coarser step.
pub const MAX_SAFETY_SAMPLES: f64 = 1e5;

/// Most steps of the distance-following check of a robot at rest.
const MAX_REST_STEPS: f64 = 1e4;

/// The coarsest sampling of the course when evasion is on, seconds.
const CHECK_STEP: f64 = 0.02;

/// `value` moved toward `target` by at most `limit * dt` (no limit: `target`).
fn toward(value: f64, target: f64, limit: Option<f64>, dt: f64) -> f64 {
    match limit {
        Some(a) => {
            let step = a * dt;
            if target > value {
                target.min(value + step)
            } else {
                target.max(value - step)
            }
        }
        None => target,
    }
}

/// The command `wanted` within the acceleration limits from the last
/// applied twist `last`, over one step `dt`.
pub(super) fn limit_accel(config: &NavConfig, last: Twist, wanted: Twist, dt: f64) -> Twist {
    Twist::new(
        toward(last.v, wanted.v, config.max_linear_accel, dt),
        toward(last.omega, wanted.omega, config.max_angular_accel, dt),
    )
}

/// One braking step from `twist`: toward rest within the acceleration limits.
pub(super) fn brake(config: &NavConfig, twist: Twist, dt: f64) -> Twist {
    limit_accel(config, twist, Twist::new(0.0, 0.0), dt)
}

/// Whether `command` applied from `pose` at time `t` for the reaction
/// time (at least one step `dt`), then braked to rest (and, with evasion
/// on, kept at rest until the evasion horizon), keeps a disc of `radius`
/// clear of `obstacles` (and, with evasion on, the true robot clear of the
/// static map): the first predicted contact if not.
#[allow(clippy::too_many_arguments)]
pub(super) fn check(
    config: &NavConfig,
    drive: &DiffDrive,
    world: &World,
    pose: Pose2,
    command: Twist,
    t: f64,
    obstacles: &[MovingObstacle],
    radius: f64,
) -> Option<SafetyReason> {
    let dt = config.dt;
    // Without evasion the layer only brakes for moving obstacles; with it,
    // the static map counts too, as the evasion may have left the plan.
    let evading = config.safety_evasion_horizon.is_some();
    if obstacles.is_empty() && !evading {
        return None;
    }
    let hold = config.safety_reaction_time.max(dt);
    // Only obstacles that can come within reach of the course: it stays
    // within |v| (hold + braking time) of the start.
    let stop = |limit: Option<f64>, x: f64| limit.map_or(0.0, |a| x.abs() / a);
    let braking = stop(config.max_linear_accel, command.v).max(stop(config.max_angular_accel, command.omega));
    // With evasion on, the course (command, braking, then rest) is checked
    // over the evasion horizon at least, so an obstacle heading for the
    // robot at rest is seen while there is still time to get out of its way.
    let window = config.safety_evasion_horizon.unwrap_or(0.0);
    let total = (hold + braking).max(window);
    let h = if total / dt > MAX_SAFETY_SAMPLES {
        total / MAX_SAFETY_SAMPLES
    } else {
        dt
    };
    // With evasion the course is sampled at least every CHECK_STEP, each
    // sample's disc grown by what robot and obstacle can cover in half a
    // step, so nothing passes between two samples unseen.
    let h = if evading { h.max(CHECK_STEP) } else { h };
    let samples = (total / h).ceil().min(MAX_SAFETY_SAMPLES) as usize;
    let course = command.v.abs() * total + radius;
    let near: Vec<(usize, &MovingObstacle)> = obstacles
        .iter()
        .enumerate()
        .filter(|(_, o)| may_reach(o, t, total, pose.position(), course))
        .collect();
    if near.is_empty() && !evading {
        return None;
    }
    let mut pose = pose;
    let mut twist = command;
    for j in 1..=samples {
        let elapsed = j as f64 * h;
        if elapsed > hold + 0.5 * h {
            twist = drive.saturate_twist(brake(config, twist, h));
        }
        pose = drive.step(&pose, &twist, h);
        let at = t + elapsed;
        let p = pose.position();
        let grown = |o: &MovingObstacle| {
            if evading {
                radius + 0.5 * h * (command.v.abs() + o.speed_bound())
            } else {
                radius
            }
        };
        if let Some(&(obstacle, _)) = near.iter().find(|(_, o)| o.collides_with_disc(p, grown(o), at)) {
            return Some(SafetyReason::PredictedHit { at, obstacle });
        }
        if evading && !world.is_free_static(p) {
            return Some(SafetyReason::StaticMap { at });
        }
        if elapsed > hold && twist.v == 0.0 && twist.omega == 0.0 {
            // At rest until the window's end: each obstacle is followed in
            // time by its distance, which shrinks no faster than its speed
            // bound, so every skipped instant is provably clear.
            return at_rest(&near, p, radius, at, t + window);
        }
    }
    None
}

/// Whether obstacle `o` may come within `reach` of `here` between `t` and
/// `t + horizon` (its motion's reach circle, grown by its shape and its
/// growth at the end); a NaN distance keeps it (conservative).
pub(super) fn may_reach(o: &MovingObstacle, t: f64, horizon: f64, here: Point, reach: f64) -> bool {
    let (c, r) = o.motion().reach_circle(t, horizon);
    let r = r + o.bounding_radius() + o.growth_at(t + horizon);
    (c - here).norm().partial_cmp(&(r + reach)) != Some(core::cmp::Ordering::Greater)
}

/// The first predicted contact of a robot disc of `radius` at rest at `p`
/// from time `from` until `until` with one of `near`.
fn at_rest(near: &[(usize, &MovingObstacle)], p: Point, radius: f64, from: f64, until: f64) -> Option<SafetyReason> {
    // The smallest time step; at most MAX_REST_STEPS steps per obstacle.
    let floor = ((until - from) / MAX_REST_STEPS).max(1e-3);
    let mut first: Option<(f64, usize)> = None;
    for &(index, o) in near {
        let v = o.speed_bound();
        let mut at = from;
        while at <= until {
            let gap = o.distance_at(p, at) - radius;
            if gap.is_nan() || gap <= 0.0 {
                if first.is_none_or(|(t, _)| at < t) {
                    first = Some((at, index));
                }
                break;
            }
            let step = if v > 0.0 { (gap / v).max(floor) } else { f64::INFINITY };
            let next = at + step;
            if o.motion().jumps_between(at, next.min(until)) {
                at += floor;
            } else if v == 0.0 {
                break;
            } else {
                at = next;
            }
        }
    }
    first.map(|(at, obstacle)| SafetyReason::PredictedHit { at, obstacle })
}
