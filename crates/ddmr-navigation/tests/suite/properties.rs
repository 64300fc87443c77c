//! Property tests: the record against independent recomputations, the
//! physical limits, determinism, and the geometry helpers against brute force.

use crate::strategies;

use ddmr_kinematics::Pose2;
use ddmr_navigation::{
    NavConfig, NavigationRecord, Navigator, Outcome, Prediction, TrackedPath, intercept, predicted_collision,
};
use ddmr_occupancy_grid::{Goal, MotionPolicy, MovingObstacle, Path, Point, World};
use proptest::prelude::*;
use strategies::{DetourPlanner, Scenario, heading, pose_at, robot, scenario};

/// Distance from `p` to an axis-aligned `w` x `h` rectangle centred at `c` (0 inside).
fn rect_distance(p: Point, c: Point, w: f64, h: f64) -> f64 {
    let dx = ((p.x - c.x).abs() - 0.5 * w).max(0.0);
    let dy = ((p.y - c.y).abs() - 0.5 * h).max(0.0);
    libm::hypot(dx, dy)
}

/// Position at `t` of a point moving from `a` toward `b` at `speed`, stopping there.
fn linear(a: (f64, f64), b: (f64, f64), speed: f64, t: f64) -> Point {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = libm::hypot(dx, dy);
    if len == 0.0 || speed == 0.0 || t <= 0.0 {
        return Point::new(a.0, a.1);
    }
    let u = (speed * t / len).min(1.0);
    Point::new(a.0 + u * dx, a.1 + u * dy)
}

/// Centres of the occupied cells of the world's grid.
fn occupied_centres(world: &World) -> Vec<Point> {
    let grid = world.grid();
    let r = grid.resolution();
    let mut out = Vec::new();
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_occupied_cell(ix, iy) {
                out.push(Point::new((ix as f64 + 0.5) * r, (iy as f64 + 0.5) * r));
            }
        }
    }
    out
}

/// Clearance recomputed from the scenario's definition: brute force over
/// the occupied cells (cell-centre distances, as the distance field is
/// defined), closed-form distances to the discs and the rectangle.
fn clearance(s: &Scenario, occupied: &[Point], p: Point, t: f64) -> f64 {
    let r = 0.1;
    if !(p.x >= 0.0 && p.y >= 0.0 && p.x < 20.0 && p.y < 12.0) {
        return 0.0;
    }
    let centre = Point::new(((p.x / r).floor() + 0.5) * r, ((p.y / r).floor() + 0.5) * r);
    let mut best = occupied
        .iter()
        .map(|q| (q - centre).norm())
        .fold(f64::INFINITY, f64::min);
    for &(from, to, speed, radius) in &s.discs {
        best = best.min(((linear(from, to, speed, t) - p).norm() - radius).max(0.0));
    }
    if let Some((from, to, speed, (w, h))) = s.rect {
        best = best.min(rect_distance(p, linear(from, to, speed, t), w, h));
    }
    best
}

fn run(s: &Scenario, prediction: Prediction) -> Option<(World, NavigationRecord)> {
    let world = s.world();
    let start = pose_at(
        s.start,
        heading(Point::new(s.start.0, s.start.1), Point::new(s.goal.0, s.goal.1)),
    );
    if !world.is_free_at(Point::new(start.x, start.y), 0.0) {
        return None;
    }
    let config = NavConfig::default()
        .with_dt(0.05)
        .unwrap()
        .with_time_limit(30.0)
        .unwrap()
        .with_prediction(prediction);
    let mut nav = Navigator::new(world.clone(), robot(), DetourPlanner::new())
        .unwrap()
        .with_config(config)
        .unwrap();
    let goal = Goal::fixed(Point::new(s.goal.0, s.goal.1), 0.5).unwrap();
    Some((world, nav.run(start, &goal).unwrap()))
}

fn prediction() -> impl Strategy<Value = Prediction> {
    prop_oneof![
        Just(Prediction::Exact),
        Just(Prediction::ConstantVelocity),
        Just(Prediction::Static)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The reported clearances and their minimum equal an independent
    /// recomputation from the recorded trajectory.
    #[test]
    fn min_clearance_matches_recomputation(s in scenario(), p in prediction()) {
        let Some((world, record)) = run(&s, p) else { return Ok(()); };
        let occupied = occupied_centres(&world);
        let mut min = f64::INFINITY;
        for sample in &record.trajectory {
            let c = clearance(&s, &occupied, Point::new(sample.pose.x, sample.pose.y), sample.t);
            prop_assert!((c - sample.clearance).abs() <= 1e-9 || c == sample.clearance,
                "t = {}: recomputed {c}, recorded {}", sample.t, sample.clearance);
            min = min.min(c);
        }
        prop_assert!((min - record.min_clearance).abs() <= 1e-9 || min == record.min_clearance,
            "recomputed {min}, recorded {}", record.min_clearance);
    }

    /// The outcome agrees with the trajectory: a collision is the first
    /// sample within the robot radius of an obstacle, reaching is the first
    /// sample within the goal's tolerance, and no step is faster than the
    /// wheels allow.
    #[test]
    fn outcome_matches_the_trajectory(s in scenario(), p in prediction()) {
        let Some((world, record)) = run(&s, p) else { return Ok(()); };
        let goal = Point::new(s.goal.0, s.goal.1);
        let (last, before) = record.trajectory.split_last().unwrap();
        for q in before {
            let here = Point::new(q.pose.x, q.pose.y);
            prop_assert!(q.clearance > world.robot_radius(), "{q:?}");
            prop_assert!(world.is_free_at(here, q.t));
            prop_assert!((here - goal).norm() > 0.5);
        }
        let here = Point::new(last.pose.x, last.pose.y);
        match record.outcome {
            Outcome::Collided { t, .. } => {
                prop_assert_eq!(t, last.t);
                prop_assert!(last.clearance <= world.robot_radius());
            }
            Outcome::Reached { t } => {
                prop_assert_eq!(t, last.t);
                prop_assert!((here - goal).norm() <= 0.5);
            }
            Outcome::TimedOut { t } => prop_assert!((t - 30.0).abs() < 1e-9),
            Outcome::NoPath { .. } => prop_assert_eq!(record.trajectory.len(), 1),
            _ => prop_assert!(false, "unknown outcome"),
        }
        let top = robot().wheel_radius() * robot().max_wheel_speed().unwrap();
        for w in record.trajectory.windows(2) {
            prop_assert!(w[0].pose.distance(&w[1].pose) <= top * 0.05 + 1e-9);
            prop_assert!(robot().to_wheels(w[1].twist).max_abs() <= 40.0 * (1.0 + 1e-12));
        }
        prop_assert!(record.planning_time.calls >= record.plans.len() + record.failed_plans);
    }

    /// Two runs of the same scenario give the same record (wall times aside).
    #[test]
    fn runs_are_deterministic(s in scenario(), p in prediction()) {
        let (Some((_, a)), Some((_, b))) = (run(&s, p), run(&s, p)) else { return Ok(()); };
        // Outcomes carry no wall time except inside a planner error.
        prop_assert_eq!(a.outcome.name(), b.outcome.name());
        prop_assert_eq!(a.outcome.time(), b.outcome.time());
        prop_assert_eq!(&a.trajectory, &b.trajectory);
        prop_assert_eq!(a.plans.len(), b.plans.len());
        for (x, y) in a.plans.iter().zip(&b.plans) {
            prop_assert_eq!(&x.plan.path, &y.plan.path);
            prop_assert_eq!(x.t, y.t);
        }
    }
}

/// `predicted_collision` without its obstacle pre-filter.
fn predicted_collision_unfiltered(
    path: &TrackedPath,
    from: f64,
    now: f64,
    radius: f64,
    obstacles: &[MovingObstacle],
    horizon: f64,
    spacing: f64,
) -> Option<f64> {
    let hits = |p: Point, t: f64| obstacles.iter().any(|o| o.collides_with_disc(p, radius, t));
    let (v, len, until) = (path.speed(), path.length(), now + horizon);
    let start = from.clamp(0.0, len);
    let mut s = start;
    loop {
        let own = now + (s - start) / v;
        let planned = path.time_at_arc(s).max(now);
        let (lo, hi) = (own.min(planned), own.max(planned));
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
        s = (s + spacing).min(len);
    }
    let mut t = (now + (len - start) / v).min(path.end_time()).max(now);
    while t <= until {
        if hits(path.end(), t) {
            return Some(t);
        }
        t += spacing / v;
    }
    None
}

fn moving_obstacle() -> impl Strategy<Value = MovingObstacle> {
    (
        (-12.0f64..12.0, -12.0f64..12.0),
        (-12.0f64..12.0, -12.0f64..12.0),
        0.0f64..2.0,
        0.2f64..2.0,
        prop_oneof![
            Just(MotionPolicy::StopAtTarget),
            Just(MotionPolicy::PingPong),
            Just(MotionPolicy::Loop)
        ],
    )
        .prop_map(|(a, b, speed, r, policy)| strategies::disc(r, a, b, speed).with_policy(policy))
}

fn polyline() -> impl Strategy<Value = Vec<Point>> {
    proptest::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 2..7)
        .prop_map(|v| v.into_iter().map(|(x, y)| Point::new(x, y)).collect())
}

proptest! {
    /// The obstacle pre-filter of `predicted_collision` changes nothing.
    #[test]
    fn predicted_collision_filter_is_exact(
        pts in polyline(),
        obstacles in proptest::collection::vec(moving_obstacle(), 0..4),
        from in 0.0f64..1.0,
        now in 0.0f64..20.0,
        lag in -3.0f64..3.0,
        horizon in 0.5f64..8.0,
    ) {
        let path = Path::from_points(&pts, (now + lag).max(0.0), 1.0).unwrap();
        prop_assume!(path.length() > 1e-3);
        let tracked = TrackedPath::new(path, 1.0).unwrap();
        let from = from * tracked.length();
        let fast = predicted_collision(&tracked, from, now, 0.3, &obstacles, horizon, 0.1).unwrap();
        let slow = predicted_collision_unfiltered(&tracked, from, now, 0.3, &obstacles, horizon, 0.1);
        prop_assert_eq!(fast, slow);
    }

    /// The projection onto a window of the path is the closest point of a
    /// dense sampling of that window (to the sampling's resolution).
    #[test]
    fn projection_matches_dense_sampling(
        pts in polyline(),
        p in (-12.0f64..12.0, -12.0f64..12.0),
        window in (0.0f64..1.0, 0.0f64..1.0),
    ) {
        let path = Path::from_points(&pts, 0.0, 1.0).unwrap();
        prop_assume!(path.length() > 1e-3);
        let tracked = TrackedPath::new(path, 1.0).unwrap();
        let len = tracked.length();
        let (a, b) = if window.0 <= window.1 { window } else { (window.1, window.0) };
        let (from, to) = (a * len, b * len);
        let p = Point::new(p.0, p.1);
        let s = tracked.project(p, from, to);
        prop_assert!(s >= from - 1e-12 && s <= to + 1e-12);
        let n = 4000;
        let best = (0..=n)
            .map(|i| (tracked.point_at(from + (to - from) * f64::from(i) / f64::from(n)) - p).norm())
            .fold(f64::INFINITY, f64::min);
        let step = (to - from) / f64::from(n);
        prop_assert!((tracked.point_at(s) - p).norm() <= best + 1e-9);
        prop_assert!((tracked.point_at(s) - p).norm() >= best - step - 1e-9);
    }

    /// For a goal on a straight line slower than the robot, the aim after
    /// enough iterations is the meeting point, the positive root of
    /// `|g + u tau - from| = v tau`.
    #[test]
    fn intercept_is_the_meeting_point(
        from in (1.0f64..99.0, 1.0f64..99.0),
        g0 in (30.0f64..70.0, 30.0f64..70.0),
        dir in -3.2f64..3.2,
        goal_speed in 0.05f64..0.6,
    ) {
        let world = World::new(
            ddmr_occupancy_grid::OccupancyGrid::new(100, 100, 1.0, Point::origin()).unwrap(), 0.2).unwrap();
        // The goal's target lies far beyond the map, so it never stops on the way.
        let target = Point::new(g0.0 + 1e4 * libm::cos(dir), g0.1 + 1e4 * libm::sin(dir));
        let goal = Goal::moving(Point::new(g0.0, g0.1), target, goal_speed, 0.5).unwrap();
        let from = Point::new(from.0, from.1);
        let now = 3.0;
        let g_now = goal.position_at(now);
        let u = (target - Point::new(g0.0, g0.1)).normalize() * goal_speed;
        let d = g_now - from;
        let (a, b, c) = (u.norm_squared() - 1.0, 2.0 * d.dot(&u), d.norm_squared());
        let tau = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
        let meet = g_now + u * tau;
        prop_assume!(meet.x > 1.0 && meet.x < 99.0 && meet.y > 1.0 && meet.y < 99.0);
        let aim = intercept(&world, &goal, Prediction::Exact, from, now, 1.0, 200);
        prop_assert!((aim - meet).norm() < 1e-6, "aim {aim:?}, meeting point {meet:?}");
    }
}

#[test]
fn start_pose_heading_is_kept_in_the_first_sample() {
    let s = Scenario {
        blocks: vec![],
        discs: vec![],
        rect: None,
        start: (2.0, 6.0),
        goal: (18.0, 6.0),
    };
    let (_, record) = run(&s, Prediction::Exact).unwrap();
    assert_eq!(record.trajectory[0].pose, Pose2::new(2.0, 6.0, 0.0));
    assert!(record.outcome.is_reached());
}
