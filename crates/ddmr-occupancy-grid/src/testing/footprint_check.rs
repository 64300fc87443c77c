//! The dense check of a path for a polygon footprint (see
//! [`check_path`](super::check_path)): the footprint heading along each
//! segment at its sampled states, and turning in place at each interior
//! pose, against the static map by the exact polygon test (no distance
//! field) and the moving obstacles by their exact shapes.

use ddmr_kinematics::{Path, Pose2};

use super::check::{PathCheck, PathViolation};
use crate::World;

/// The most states one segment or turn is sampled at: a bound on the loops
/// (a segment leaving the map stops at its first outside state anyway).
const MAX_SAMPLES: f64 = 1e9;

/// Appends at most one static and one moving violation; stops at the first
/// state outside the map.
pub(super) fn footprint_collisions(world: &World, path: &Path, check: &PathCheck, out: &mut Vec<PathViolation>) {
    let footprint = world.footprint();
    let spacing = check.footprint_spacing.max(world.grid().resolution() / 64.0);
    let (poses, times) = (path.poses(), path.times());
    let (mut found_static, mut found_moving) = (false, false);
    let mut visit = |pose: Pose2, t: f64| -> bool {
        let p = pose.position();
        if !world.contains(p) {
            out.push(PathViolation::OutsideMap { at: p, t });
            return false;
        }
        if !found_static && !world.is_pose_free_static_exact(pose) {
            out.push(PathViolation::FootprintCollision {
                at: pose,
                t,
                obstacle: None,
            });
            found_static = true;
        }
        if check.moving_obstacles
            && !found_moving
            && let Some(i) = world
                .obstacles()
                .iter()
                .position(|o| o.collides_with_footprint(footprint, pose, t))
        {
            out.push(PathViolation::FootprintCollision {
                at: pose,
                t,
                obstacle: Some(i),
            });
            found_moving = true;
        }
        true
    };
    if poses.len() == 1 {
        visit(poses[0], times[0]);
        return;
    }
    let r = footprint.circumscribed_radius();
    for i in 0..poses.len() - 1 {
        let (a, b) = (poses[i].position(), poses[i + 1].position());
        let d = b - a;
        let theta = libm::atan2(d.y, d.x);
        if i > 0 {
            let from = poses[i - 1].theta;
            let turn = ddmr_kinematics::angle_diff(theta, from);
            let m = (turn.abs() * r / spacing).ceil().clamp(1.0, MAX_SAMPLES) as u64;
            for k in 0..=m {
                let h = from + turn * (k as f64 / m as f64);
                if !visit(Pose2::new(a.x, a.y, h), times[i]) {
                    return;
                }
            }
        }
        let n = (d.norm() / spacing).ceil().clamp(1.0, MAX_SAMPLES) as u64;
        for k in 0..=n {
            let s = k as f64 / n as f64;
            let p = a + d * s;
            if !visit(Pose2::new(p.x, p.y, theta), times[i] + (times[i + 1] - times[i]) * s) {
                return;
            }
        }
    }
}
