//! The checks the wait primitive needs: which kind of obstacle stopped a
//! run, and whether the robot can stay at one pose over a time interval.
//!
//! A wait at `pose` from `t0` to `t1` is free when no moving obstacle can
//! touch the robot there in between. Per obstacle, the conservative swept
//! test [`MovingObstacle::may_collide_along`] clears most intervals at
//! once; for the others the interval is walked with a Lipschitz bound: a
//! gap `g` between the robot disc and the obstacle at time `t` cannot close
//! before `t + g / v`, with `v` the obstacle's
//! [`speed_bound`](MovingObstacle::speed_bound) (motion speed plus growth
//! rate), so the walk jumps there, but never by less than [`MIN_WAIT_STEP`]
//! (a dense check at that step where the bound gives nothing, as when the
//! obstacle is about to touch, or where its motion jumps). Where the disc
//! touches, a polygon footprint gets its exact test at that time.

use ddmr_kinematics::Pose2;
use ddmr_occupancy_grid::MovingObstacle;

use super::{Checker, point};
use crate::curve::Run;

/// The finest step of the wait check's walk, seconds.
pub(crate) const MIN_WAIT_STEP: f64 = 1e-3;

/// How a run fared against the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Clear of everything.
    Free,
    /// It hits the static map (or leaves it).
    Static,
    /// It is clear of the static map but may hit a moving obstacle.
    Moving,
}

impl Checker<'_> {
    /// [`runs_free`](Self::runs_free), telling a static collision from a moving one.
    pub fn verdict(&self, runs: &[Run], t0: f64) -> Verdict {
        let Some(first) = runs.first() else {
            return Verdict::Free;
        };
        if !self.static_free(runs, first) {
            Verdict::Static
        } else if self.world.obstacles().is_empty() || self.dynamic_free(runs, first, t0) {
            Verdict::Free
        } else {
            Verdict::Moving
        }
    }

    /// Whether the robot at `pose` stays clear of every moving obstacle
    /// from `t0` to `t1` (the static map is not looked at: the pose is a
    /// search state's, already checked).
    pub fn wait_free(&self, pose: Pose2, t0: f64, t1: f64) -> bool {
        if !(t0.is_finite() && t1.is_finite() && t0 <= t1) {
            return false;
        }
        let p = point(pose);
        self.world
            .obstacles()
            .iter()
            .all(|o| !o.may_collide_along(p, t0, p, t1, self.radius) || self.walk_wait(o, pose, t0, t1))
    }

    /// The Lipschitz walk of one obstacle over `[t0, t1]` (see the module docs).
    fn walk_wait(&self, o: &MovingObstacle, pose: Pose2, t0: f64, t1: f64) -> bool {
        let p = point(pose);
        let v = o.speed_bound();
        let mut t = t0;
        loop {
            let gap = o.distance_at(p, t) - self.radius;
            if gap <= 0.0 && self.footprint.is_none_or(|fp| o.collides_with_footprint(fp, pose, t)) {
                return false;
            }
            if t >= t1 {
                return true;
            }
            let bound = if gap <= 0.0 {
                0.0
            } else if v > 0.0 {
                gap / v
            } else {
                f64::INFINITY
            };
            let mut step = bound.max(MIN_WAIT_STEP);
            if o.motion().jumps_between(t, (t + step).min(t1)) {
                step = MIN_WAIT_STEP;
            }
            t = (t + step).min(t1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_occupancy_grid::{ObstacleShape, OccupancyGrid, Point, World};

    fn crossing() -> World {
        let g = OccupancyGrid::new(200, 200, 0.1, Point::origin()).expect("valid grid");
        // A 0.5 m disc moving up x = 10 at 1 m/s: its centre crosses y = 10 at t = 10 s.
        let o = MovingObstacle::new(
            ObstacleShape::disc(0.5).expect("valid"),
            Point::new(10.0, 0.0),
            Point::new(10.0, 20.0),
            1.0,
        )
        .expect("valid");
        World::new(g, 0.3).expect("valid").with_obstacle(o)
    }

    #[test]
    fn a_wait_is_free_exactly_when_the_disc_keeps_away() {
        let w = crossing();
        let c = Checker::new(&w, 1.0);
        let pose = Pose2::new(10.0, 10.0, 0.0);
        // Contact while the centre is within 0.8 m of y = 10: t in [9.2, 10.8].
        assert!(c.wait_free(pose, 0.0, 9.15));
        assert!(!c.wait_free(pose, 0.0, 9.25));
        assert!(!c.wait_free(pose, 9.5, 9.6));
        assert!(!c.wait_free(pose, 10.7, 12.0));
        assert!(c.wait_free(pose, 10.85, 30.0));
        // Beside the track the wait is always free.
        assert!(c.wait_free(Pose2::new(11.0, 10.0, 0.0), 0.0, 30.0));
        // Against a dense scan at 1 ms for many intervals.
        for i in 0..80 {
            let t0 = 0.25 * f64::from(i);
            let t1 = t0 + 0.5;
            let dense = (0..=500).all(|k| w.is_free_at(point(pose), t0 + 1e-3 * f64::from(k)));
            assert_eq!(c.wait_free(pose, t0, t1), dense, "[{t0}, {t1}]");
        }
        assert!(!c.wait_free(pose, f64::NAN, 1.0));
        assert!(!c.wait_free(pose, 2.0, 1.0));
    }
}
