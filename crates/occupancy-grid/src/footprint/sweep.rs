//! The footprint swept along a straight segment and turned in place: the
//! dense reference checks that planners of positions (the sampling
//! planners) answer for a non-disc robot.

use ddmr_kinematics::{Path, Pose2};

use crate::Point;
use crate::world::World;

/// The most states one sweep or turn may visit, so every loop is bounded
/// whatever the arguments (far more than any segment or turn inside a map
/// of [`MAX_CELLS`](crate::MAX_CELLS) cells needs at a 64th of a cell).
const MAX_STATES: f64 = (1u64 << 40) as f64;

/// The validation distance actually used: `validation_distance`, or a 64th
/// of a cell when it is NaN, not positive or finer (as
/// [`World::segment_is_free_at`] does).
pub(crate) fn effective_validation_distance(world: &World, validation_distance: f64) -> f64 {
    let min_vd = world.grid().resolution() / 64.0;
    if validation_distance >= min_vd {
        validation_distance
    } else {
        min_vd
    }
}

/// The signed turn from heading `from` to heading `to` the short way
/// round, in `[-pi, pi]` (NaN when either is not finite).
fn turn_angle(from: f64, to: f64) -> f64 {
    let tau = core::f64::consts::TAU;
    let d = (to - from) % tau;
    if d > core::f64::consts::PI {
        d - tau
    } else if d < -core::f64::consts::PI {
        d + tau
    } else {
        d
    }
}

impl World {
    /// The headings a turn in place from `from` to `to` (the short way
    /// round) is checked at: `from + k turn / m`, `k = 0..=m` (exactly
    /// `from + turn` last), `m = ceil(|turn| circumscribed radius /
    /// validation_distance)` and at least 1, so that no point of the
    /// footprint moves more than the validation distance (treated as by
    /// [`World::segment_is_free_at`]) between two. `None` for a non-finite
    /// heading (or a turn needing more than 2^40 steps).
    pub fn turn_headings(&self, from: f64, to: f64, validation_distance: f64) -> Option<impl Iterator<Item = f64>> {
        let vd = effective_validation_distance(self, validation_distance);
        let angle = turn_angle(from, to);
        let steps = (angle.abs() * self.footprint().circumscribed_radius() / vd).ceil();
        if steps.is_nan() || steps > MAX_STATES {
            return None;
        }
        // Non-negative and at most 2^40: the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let m = (steps as usize).max(1);
        let inv_m = 1.0 / m as f64;
        Some((0..=m).map(move |k| {
            if k == m {
                from + angle
            } else {
                from + angle * (k as f64 * inv_m)
            }
        }))
    }

    /// Whether the footprint can drive the straight segment from `a` at
    /// time `t_a` to `b` at `t_b` heading along it (`atan2` of `b - a`; 0
    /// for a zero-length segment): the states `a + (b - a) i / n`, `i =
    /// 0..=n`, `n = ceil(|b - a| / validation_distance)`, at the linearly
    /// interpolated times, must all pass [`World::is_pose_free_at`]. The
    /// validation distance is treated as by [`World::segment_is_free_at`].
    /// For a disc footprint the answer is that of
    /// [`World::segment_is_free_at`], state by state.
    pub fn segment_pose_free_at(&self, a: Point, t_a: f64, b: Point, t_b: f64, validation_distance: f64) -> bool {
        let vd = effective_validation_distance(self, validation_distance);
        let d = b - a;
        let len = d.norm();
        let steps = (len / vd).ceil();
        if !len.is_finite() || steps.is_nan() || steps > MAX_STATES {
            return false;
        }
        // Non-negative and at most 2^40: the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = (steps as usize).max(1);
        let theta = d.y.atan2(d.x);
        let inv_n = 1.0 / n as f64;
        let dt = t_b - t_a;
        (0..=n).all(|i| {
            let s = i as f64 * inv_n;
            let p = Point::new(a.x + d.x * s, a.y + d.y * s);
            self.is_pose_free_at(Pose2::new(p.x, p.y, theta), t_a + dt * s)
        })
    }

    /// Whether the footprint can turn in place at `p`, at time `t`, from
    /// heading `from` to heading `to` the short way round: every heading of
    /// [`World::turn_headings`] must pass [`World::is_pose_free_at`]. Always the
    /// answer of [`World::is_free_at`] for a disc footprint.
    pub fn turn_is_free_at(&self, p: Point, from: f64, to: f64, t: f64, validation_distance: f64) -> bool {
        self.turn_headings(from, to, validation_distance)
            .is_some_and(|mut headings| headings.all(|h| self.is_pose_free_at(Pose2::new(p.x, p.y, h), t)))
    }

    /// Whether the footprint can follow `path` pose by pose: every segment
    /// passes [`World::segment_pose_free_at`] at its arrival times, and at
    /// every interior pose the turn from the incoming segment's heading to
    /// the outgoing one passes [`World::turn_is_free_at`] (a single pose:
    /// whether it is free at its time). The path's poses must head along
    /// their segments, as planners of positions return them.
    pub fn path_footprint_is_free(&self, path: &Path, validation_distance: f64) -> bool {
        let (poses, times) = (path.poses(), path.times());
        if poses.len() == 1 {
            return self.is_pose_free_at(poses[0], times[0]);
        }
        let segments = (0..poses.len() - 1).all(|i| {
            self.segment_pose_free_at(
                poses[i].position(),
                times[i],
                poses[i + 1].position(),
                times[i + 1],
                validation_distance,
            )
        });
        segments
            && (1..poses.len() - 1).all(|i| {
                self.turn_is_free_at(
                    poses[i].position(),
                    poses[i - 1].theta,
                    poses[i].theta,
                    times[i],
                    validation_distance,
                )
            })
    }
}
