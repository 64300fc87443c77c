//! Predicting the motion of obstacles and goal, and the interception point
//! of a moving goal.

use std::borrow::Cow;

use ddmr_occupancy_grid::{Goal, GridError, LinearMotion, MovingObstacle, Point, World};

use crate::config::Prediction;

/// Most fixed-point iterations [`intercept`] performs.
pub const MAX_INTERCEPT_ITERATIONS: usize = 1000;

/// How far ahead (seconds) a constant-velocity extrapolation runs before it
/// stops; far beyond any run.
const EXTRAPOLATION_SPAN: f64 = 1e5;

/// The obstacles as `prediction` sees them from time `now`: the true ones
/// ([`Prediction::Exact`]), or copies moving on at their current velocity
/// or frozen at their current position. Valid for query times `>= now`.
/// (An obstacle whose state at `now` is not finite, which a validated
/// motion cannot produce, is kept as it is.) [`Prediction::Observed`]
/// depends on a run's observations ([`Tracker::predicted_obstacles`](crate::Tracker::predicted_obstacles));
/// given it, this function predicts as [`Prediction::ConstantVelocity`]
/// does, the limit of noiseless, continuous observation.
pub fn predicted_obstacles(world: &World, prediction: Prediction, now: f64) -> Cow<'_, [MovingObstacle]> {
    if prediction == Prediction::Exact {
        return Cow::Borrowed(world.obstacles());
    }
    let predicted = world
        .obstacles()
        .iter()
        .map(|o| {
            let velocity = if prediction == Prediction::Static {
                (0.0, 0.0)
            } else {
                let v = o.motion().velocity_at(now);
                (v.x, v.y)
            };
            extrapolate(o.position_at(now), velocity, now)
                .and_then(|m| MovingObstacle::with_motion(o.shape().clone(), m).with_orientation(o.orientation()))
                .unwrap_or_else(|_| o.clone())
        })
        .collect();
    Cow::Owned(predicted)
}

/// A motion that is at `p` at time `now` and moves with `velocity` from then on.
pub(crate) fn extrapolate(p: Point, (vx, vy): (f64, f64), now: f64) -> Result<LinearMotion, GridError> {
    let speed = libm::hypot(vx, vy);
    if speed > 0.0 && speed.is_finite() {
        // LinearMotion starts at t = 0: start it where it would have been then.
        let start = Point::new(p.x - vx * now, p.y - vy * now);
        let target = Point::new(p.x + vx * EXTRAPOLATION_SPAN, p.y + vy * EXTRAPOLATION_SPAN);
        LinearMotion::new(start, target, speed)
    } else {
        LinearMotion::fixed(p)
    }
}

/// Where `prediction` expects the goal at time `t`, seen from time `now`
/// ([`Prediction::Observed`] as [`Prediction::ConstantVelocity`]: the run's
/// own estimate is [`Tracker::predicted_goal`](crate::Tracker::predicted_goal)).
pub fn predicted_goal(goal: &Goal, prediction: Prediction, now: f64, t: f64) -> Point {
    match prediction {
        Prediction::Exact => goal.position_at(t),
        Prediction::Static => goal.position_at(now),
        Prediction::ConstantVelocity | Prediction::Observed => {
            let p = goal.position_at(now);
            let v = goal.motion().velocity_at(now);
            let dt = (t - now).max(0.0);
            Point::new(p.x + v.x * dt, p.y + v.y * dt)
        }
    }
}

/// The point to aim at from `from` at time `now`, approaching at
/// `effective_speed` m/s (the nominal speed divided by the expected detour
/// factor of the path, planned length over straight distance): the fixed
/// point of `T = now + |goal(T) - from| / effective_speed`, iterated
/// `iterations` times (at most [`MAX_INTERCEPT_ITERATIONS`], stopping
/// early once `T` changes by less than a nanosecond) from `T = now`. When
/// the goal is slower than the
/// effective speed the iteration contracts and converges to the meeting
/// point. A point outside the map or inside the (true-radius) static map is
/// pulled back towards the goal's current position.
pub fn intercept(
    world: &World,
    goal: &Goal,
    prediction: Prediction,
    from: Point,
    now: f64,
    effective_speed: f64,
    iterations: usize,
) -> Point {
    let predict = |t: f64| predicted_goal(goal, prediction, now, t);
    intercept_with(world, &predict, from, now, effective_speed, iterations)
}

/// [`intercept`] for the goal predicted by `predict` (time to position; its
/// value at `now` is the goal's current position).
pub(crate) fn intercept_with(
    world: &World,
    predict: &dyn Fn(f64) -> Point,
    from: Point,
    now: f64,
    effective_speed: f64,
    iterations: usize,
) -> Point {
    let current = predict(now);
    let mut arrival = now;
    for _ in 0..iterations.min(MAX_INTERCEPT_ITERATIONS) {
        let g = predict(arrival);
        let next = now + (g - from).norm() / effective_speed;
        if !next.is_finite() {
            break;
        }
        let change = (next - arrival).abs();
        arrival = next;
        if change < 1e-9 {
            break;
        }
    }
    let aim = predict(arrival);
    // Pull back along the segment to the current position until valid.
    const STEPS: u32 = 8;
    for k in 0..STEPS {
        let u = f64::from(STEPS - k) / f64::from(STEPS);
        let p = current + (aim - current) * u;
        if world.contains(p) && world.is_free_static(p) {
            return p;
        }
    }
    current
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ddmr_occupancy_grid::{ObstacleShape, OccupancyGrid};

    fn world() -> World {
        let g = OccupancyGrid::new(100, 100, 1.0, Point::origin()).unwrap();
        let o = MovingObstacle::new(
            ObstacleShape::disc(1.0).unwrap(),
            Point::new(10.0, 10.0),
            Point::new(20.0, 10.0),
            1.0,
        )
        .unwrap();
        World::new(g, 0.5).unwrap().with_obstacle(o)
    }

    #[test]
    fn obstacle_predictions() {
        let w = world();
        let now = 8.0; // at (18, 10), stops at (20, 10) at t = 10
        let exact = predicted_obstacles(&w, Prediction::Exact, now);
        assert_eq!(exact[0].position_at(15.0), Point::new(20.0, 10.0));
        let cv = predicted_obstacles(&w, Prediction::ConstantVelocity, now);
        assert_abs_diff_eq!(cv[0].position_at(now).x, 18.0, epsilon = 1e-9);
        assert_abs_diff_eq!(cv[0].position_at(15.0).x, 25.0, epsilon = 1e-9);
        assert_abs_diff_eq!(cv[0].position_at(15.0).y, 10.0, epsilon = 1e-9);
        let st = predicted_obstacles(&w, Prediction::Static, now);
        assert_abs_diff_eq!(st[0].position_at(15.0).x, 18.0, epsilon = 1e-12);
        // Shapes are kept.
        assert_abs_diff_eq!(cv[0].distance_at(Point::new(25.0, 12.0), 15.0), 1.0, epsilon = 1e-9);
    }

    #[test]
    fn goal_predictions() {
        let g = Goal::moving(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 1.0, 0.5).unwrap();
        assert_eq!(predicted_goal(&g, Prediction::Exact, 2.0, 20.0), Point::new(10.0, 0.0));
        assert_abs_diff_eq!(predicted_goal(&g, Prediction::ConstantVelocity, 2.0, 20.0).x, 20.0);
        assert_abs_diff_eq!(predicted_goal(&g, Prediction::Static, 2.0, 20.0).x, 2.0);
    }

    #[test]
    fn intercept_converges_to_the_meeting_point() {
        // Goal from (50, 10) towards (90, 10) at 0.5 m/s, robot at (10, 10)
        // at 1 m/s: they meet where 40 + 0.5 T = T, T = 80 s, at x = 90.
        // Closed form for a goal slower than the robot: with detour 1 the
        // iteration T <- |50 + 0.5 T - 10| contracts with factor 0.5.
        let w = {
            let g = OccupancyGrid::new(100, 20, 1.0, Point::origin()).unwrap();
            World::new(g, 0.2).unwrap()
        };
        let g = Goal::moving(Point::new(30.0, 10.0), Point::new(90.0, 10.0), 0.5, 0.5).unwrap();
        // 20 + 0.5 T = T -> T = 40, x = 50.
        let aim = intercept(&w, &g, Prediction::Exact, Point::new(10.0, 10.0), 0.0, 1.0, 60);
        assert_abs_diff_eq!(aim.x, 50.0, epsilon = 1e-9);
        let aim0 = intercept(&w, &g, Prediction::Exact, Point::new(10.0, 10.0), 0.0, 1.0, 0);
        assert_eq!(aim0, Point::new(30.0, 10.0));
        // A huge iteration count is capped (and converged long before).
        let many = intercept(&w, &g, Prediction::Exact, Point::new(10.0, 10.0), 0.0, 1.0, usize::MAX);
        assert_abs_diff_eq!(many.x, 50.0, epsilon = 1e-6);
        // A zero or NaN speed stops the iteration instead of producing NaN.
        for speed in [0.0, f64::NAN] {
            let p = intercept(&w, &g, Prediction::Exact, Point::new(10.0, 10.0), 0.0, speed, 5);
            assert!(p.x.is_finite() && p.y.is_finite());
        }
        // A goal predicted off the map is pulled back inside.
        let fast = Goal::moving(Point::new(80.0, 10.0), Point::new(99.0, 10.0), 3.0, 0.5).unwrap();
        let aim = intercept(
            &w,
            &fast,
            Prediction::ConstantVelocity,
            Point::new(10.0, 10.0),
            0.0,
            1.0,
            5,
        );
        assert!(w.contains(aim), "{aim:?}");
        assert!(aim.x >= 80.0);
    }
}
