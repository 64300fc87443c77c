//! Evasion: when braking along the commanded course would not keep the
//! robot clear (an obstacle drives into its path, or into the robot at
//! rest), the safety layer searches a fan of twists for one that does.
//!
//! The search is a dynamic-window rollout (as Fox, Burgard and Thrun's
//! dynamic window, scored by time to collision as in inevitable-collision
//! avoidance) over two families of candidates: target twists held (a fan
//! of speeds, reverse included, and turn rates), and turns to a heading
//! (eight offsets from the current one, up to +-2.2 rad) followed by
//! driving at half or full speed. Each candidate, within the drive's wheel
//! limits, is approached from the last applied twist within the
//! acceleration limits, the robot's motion simulated over the
//! evasion horizon at a 50 ms step, and each state checked against the
//! static map (true radius) and the predicted obstacles at its time. The
//! layer applies the candidate that stays clear longest; among those clear
//! equally long, the one with the widest gap to the predicted obstacles
//! (up to 1 m) less a penalty for straying from the follower's command. It
//! runs only when the braking check has failed, so it never changes a run
//! in which the layer would not have acted.

use ddmr_kinematics::{DiffDrive, Plant, Pose2, Twist};
use ddmr_occupancy_grid::{MovingObstacle, ObstacleAt, World};

use super::safety::{self, limit_accel};
use crate::config::NavConfig;

/// Fractions of the top linear speed the candidates aim at (reverse included).
const SPEEDS: [f64; 7] = [-0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0];
/// Fractions of the top turn rate the candidates aim at.
const TURNS: [f64; 9] = [-1.0, -0.6, -0.3, -0.1, 0.0, 0.1, 0.3, 0.6, 1.0];
/// Gaps wider than this (metres) score no higher when candidates are compared.
const GAP_CAP: f64 = 1.0;
/// Weight of the distance from the follower's command (each component as a
/// fraction of its top value) against the gap, metres.
const OFF_WEIGHT: f64 = 0.25;
/// Simulation step of a candidate, seconds.
const STEP: f64 = 0.05;
/// Top speeds assumed when the drive has no wheel limit: these multiples of
/// the nominal speed, and this turn rate (rad/s).
const UNLIMITED: (f64, f64) = (2.0, 4.0);

/// How long the safety layer keeps an evasive manoeuvre before it searches
/// again (while the braking check keeps failing), seconds.
pub(super) const REVISE: f64 = 0.05;

/// The twist the safety layer applies to evade, how long its rollout stays
/// clear (the horizon when clear throughout), and the manoeuvre to keep
/// following until the next search.
#[derive(Debug, Clone, Copy)]
pub(super) struct Evasion {
    pub(super) twist: Twist,
    pub(super) clear_for: f64,
    pub(super) plan: Plan,
}

/// A chosen manoeuvre with the heading it started from and the top speeds.
#[derive(Debug, Clone, Copy)]
pub(super) struct Plan {
    m: Manoeuvre,
    theta0: f64,
    limits: (f64, f64),
}

impl Plan {
    /// The next twist of the manoeuvre from `pose` after `last`, within the
    /// wheel and acceleration limits.
    pub(super) fn step(&self, config: &NavConfig, drive: &DiffDrive, pose: &Pose2, last: Twist) -> Twist {
        let (v_max, w_max) = self.limits;
        let target = drive.saturate_twist(wanted(self.m, self.theta0, pose.theta, v_max, w_max));
        feasible_step(config, drive, last, target, config.dt)
    }
}

/// One step from the applied twist `from` toward `to` within the
/// acceleration limits and the wheel limits: the accelerated twist, or, when
/// the wheels cannot take it, the farthest point toward it that they can
/// (the wheel-feasible twists form a convex set holding `from`), so both
/// limits hold at once.
pub(super) fn feasible_step(config: &NavConfig, drive: &DiffDrive, from: Twist, to: Twist, dt: f64) -> Twist {
    let c = limit_accel(config, from, to, dt);
    if drive.saturate_twist(c) == c {
        return c;
    }
    if drive.saturate_twist(from) != from {
        return drive.saturate_twist(c);
    }
    let at = |u: f64| Twist::new(from.v + u * (c.v - from.v), from.omega + u * (c.omega - from.omega));
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if drive.saturate_twist(at(mid)) == at(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(lo)
}

/// A candidate manoeuvre: a twist held, or a turn to a heading (relative
/// to the start's) at up to the turn rate, driving at a fraction of the top
/// speed once roughly aligned.
#[derive(Debug, Clone, Copy)]
enum Manoeuvre {
    Hold(Twist),
    Heading { offset: f64, speed: f64 },
}

/// Gain of the heading manoeuvres' turn, 1/s.
const HEADING_GAIN: f64 = 4.0;
/// Heading offsets of the heading manoeuvres, radians.
const OFFSETS: [f64; 8] = [
    -core::f64::consts::FRAC_PI_2,
    -1.0,
    -0.5,
    0.5,
    1.0,
    core::f64::consts::FRAC_PI_2,
    2.2,
    -2.2,
];

/// The twist manoeuvre `m` asks for at heading `theta` (started at `theta0`).
fn wanted(m: Manoeuvre, theta0: f64, theta: f64, v_max: f64, w_max: f64) -> Twist {
    match m {
        Manoeuvre::Hold(t) => t,
        Manoeuvre::Heading { offset, speed } => {
            let err = ddmr_kinematics::normalize_angle(theta0 + offset - theta);
            let w = (HEADING_GAIN * err).clamp(-w_max, w_max);
            Twist::new(speed * v_max * libm::cos(err).max(0.0), w)
        }
    }
}

/// The outcome of one candidate's rollout: its first twist, how long it
/// stays clear (up to the horizon), and its smallest gap to the predicted
/// obstacles until then (a lower bound from their bounding circles; 0 when
/// it collides).
#[derive(Debug, Clone, Copy)]
struct Outcome {
    first: Twist,
    clear_for: f64,
    gap: f64,
}

/// A candidate's state during the rollouts: its first twist, where it is,
/// its smallest gap so far, and when it stopped being clear.
struct Rolling {
    first: Twist,
    pose: Pose2,
    twist: Twist,
    gap: f64,
    done: Option<f64>,
}

/// The rollouts of the manoeuvres `ms` from `pose` with the last applied
/// twist `last`, up to `horizon` (see [`Outcome`]). The candidates advance
/// in lockstep over the same time steps, so each obstacle's position and
/// dilation at a step are evaluated once for all of them.
#[allow(clippy::too_many_arguments)]
fn rollouts(
    config: &NavConfig,
    drive: &DiffDrive,
    world: &World,
    pose: Pose2,
    last: Twist,
    ms: &[Manoeuvre],
    (v_max, w_max): (f64, f64),
    t: f64,
    obstacles: &[&MovingObstacle],
    radius: f64,
    horizon: f64,
) -> Vec<Outcome> {
    let theta0 = pose.theta;
    let target = |m: Manoeuvre, theta: f64| drive.saturate_twist(wanted(m, theta0, theta, v_max, w_max));
    let steps = (horizon / STEP).ceil().clamp(1.0, 1200.0) as usize;
    let mut states: Vec<Rolling> = ms
        .iter()
        .map(|&m| Rolling {
            first: feasible_step(config, drive, last, target(m, theta0), config.dt),
            pose,
            twist: last,
            gap: f64::INFINITY,
            done: None,
        })
        .collect();
    let mut frame: Vec<ObstacleAt<'_>> = Vec::with_capacity(obstacles.len());
    let mut rolling = ms.len();
    for j in 1..=steps {
        if rolling == 0 {
            break;
        }
        let elapsed = j as f64 * STEP;
        let at = t + elapsed;
        frame.clear();
        frame.extend(obstacles.iter().map(|o| o.at(at)));
        for (s, &m) in states.iter_mut().zip(ms) {
            if s.done.is_some() {
                continue;
            }
            s.twist = feasible_step(config, drive, s.twist, target(m, s.pose.theta), STEP);
            s.pose = drive.step(&s.pose, &s.twist, STEP);
            let p = s.pose.position();
            if !world.is_free_static(p) || frame.iter().any(|o| o.collides_with_disc(p, radius)) {
                s.done = Some(elapsed - STEP);
                rolling -= 1;
                continue;
            }
            for (o, f) in obstacles.iter().zip(&frame) {
                let d = (p - f.position()).norm() - o.bounding_radius() - f.growth() - radius;
                s.gap = s.gap.min(d);
            }
        }
    }
    states
        .iter()
        .map(|s| Outcome {
            first: s.first,
            clear_for: s.done.unwrap_or(horizon),
            gap: if s.done.is_some() { 0.0 } else { s.gap },
        })
        .collect()
}

/// The best evasive twist from `pose` at time `t`, or `None` when no
/// candidate stays clear longer than braking does.
#[allow(clippy::too_many_arguments)]
pub(super) fn evade(
    config: &NavConfig,
    drive: &DiffDrive,
    world: &World,
    pose: Pose2,
    last: Twist,
    command: Twist,
    t: f64,
    obstacles: &[MovingObstacle],
    radius: f64,
    horizon: f64,
) -> Option<Evasion> {
    let top = drive.saturate_twist(Twist::new(1e6, 0.0)).v;
    let v_max = if top < 1e6 {
        top
    } else {
        UNLIMITED.0 * config.nominal_speed
    };
    let spin = drive.saturate_twist(Twist::new(0.0, 1e6)).omega;
    let w_max = if spin < 1e6 { spin } else { UNLIMITED.1 };
    // Only obstacles that can come within reach of the robot in the horizon.
    let reach = v_max * horizon + radius;
    let near: Vec<&MovingObstacle> = obstacles
        .iter()
        .filter(|o| safety::may_reach(o, t, horizon, pose.position(), reach))
        .collect();
    let limits = (v_max, w_max);
    let holds = SPEEDS.iter().flat_map(|&v| {
        TURNS
            .iter()
            .map(move |&w| Manoeuvre::Hold(Twist::new(v * v_max, w * w_max)))
    });
    let turns = OFFSETS.iter().flat_map(|&offset| {
        [0.5, 1.0]
            .into_iter()
            .map(move |speed| Manoeuvre::Heading { offset, speed })
    });
    // Braking first, then the candidates.
    let ms: Vec<Manoeuvre> = core::iter::once(Manoeuvre::Hold(Twist::new(0.0, 0.0)))
        .chain(holds)
        .chain(turns)
        .collect();
    let outcomes = rollouts(config, drive, world, pose, last, &ms, limits, t, &near, radius, horizon);
    let braking = outcomes[0].clear_for;
    // The candidate clear longest; among those clear equally long, the
    // widest gap (counted up to GAP_CAP) less a penalty for straying from
    // the follower's command.
    let mut best: Option<(Evasion, f64)> = None;
    for (&m, o) in ms.iter().zip(&outcomes).skip(1) {
        let asked = wanted(m, pose.theta, pose.theta, v_max, w_max);
        let off = (asked.v - command.v).abs() / v_max + (asked.omega - command.omega).abs() / w_max;
        let score = o.gap.min(GAP_CAP) - OFF_WEIGHT * off;
        let better = match &best {
            None => true,
            Some((b, b_score)) => o.clear_for > b.clear_for || (o.clear_for == b.clear_for && score > *b_score),
        };
        if better {
            let plan = Plan {
                m,
                theta0: pose.theta,
                limits,
            };
            best = Some((
                Evasion {
                    twist: o.first,
                    clear_for: o.clear_for,
                    plan,
                },
                score,
            ));
        }
    }
    best.map(|(e, _)| e).filter(|e| e.clear_for > braking)
}
