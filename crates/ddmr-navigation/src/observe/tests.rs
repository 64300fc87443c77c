//! The tracker: sensing range, timeout, determinism and predictions.

use super::*;
use ddmr_occupancy_grid::{ObstacleShape, OccupancyGrid};

fn world() -> World {
    let g = OccupancyGrid::new(100, 100, 1.0, Point::origin()).unwrap();
    // One disc moving +x at 1 m/s from (10, 10), one far away at rest.
    let near = MovingObstacle::new(
        ObstacleShape::disc(1.0).unwrap(),
        Point::new(10.0, 10.0),
        Point::new(90.0, 10.0),
        1.0,
    )
    .unwrap();
    let far = MovingObstacle::fixed(ObstacleShape::disc(1.0).unwrap(), Point::new(80.0, 80.0)).unwrap();
    World::new(g, 0.5).unwrap().with_obstacle(near).with_obstacle(far)
}

fn goal() -> Goal {
    Goal::moving(Point::new(50.0, 50.0), Point::new(50.0, 90.0), 0.5, 0.5).unwrap()
}

#[test]
fn out_of_range_obstacles_are_not_predicted_and_tracks_time_out() {
    let w = world();
    // 20 m from the robot at (5, 10) to the far disc's surface is ~ 99 m.
    let cfg = NavConfig::default().with_sensing_range(Some(20.0)).unwrap();
    let mut tracker = Tracker::new(&cfg);
    let robot = Point::new(5.0, 10.0);
    tracker.observe(&w, &goal(), robot, 0.0);
    assert!(tracker.tracks()[0].is_some());
    assert!(tracker.tracks()[1].is_none());
    let predicted = tracker.predicted_obstacles(&w, 0.0);
    assert_eq!(predicted.len(), 1);
    assert!((predicted[0].position_at(0.0) - Point::new(10.0, 10.0)).norm() < 1e-12);
    // Out of range from t = 15 (the disc at x = 25 is 19 m away, at 26 m
    // it leaves): still predicted within the timeout, then dropped.
    let mut t = 0.0;
    for k in 1..=300 {
        t = f64::from(k) * 0.1;
        tracker.observe(&w, &goal(), robot, t);
    }
    assert!(tracker.tracks()[0].is_none(), "{:?}", tracker.tracks()[0]);
    assert!(tracker.predicted_obstacles(&w, t).is_empty());
    // The goal is always seen.
    assert!(tracker.goal_track().is_some());
}

#[test]
fn the_estimate_predicts_the_obstacle_and_the_goal() {
    let w = world();
    let mut tracker = Tracker::new(&NavConfig::default());
    for k in 0..=50 {
        let t = f64::from(k) * 0.1;
        tracker.observe(&w, &goal(), Point::new(5.0, 5.0), t);
    }
    let p = tracker.predicted_obstacles(&w, 5.0);
    assert_eq!(p.len(), 2);
    // At 1 m/s along +x: at (15, 10) now, (20, 10) 5 s later.
    assert!(
        (p[0].position_at(10.0) - Point::new(20.0, 10.0)).norm() < 1e-2,
        "{:?}",
        p[0].position_at(10.0)
    );
    assert!((p[1].position_at(10.0) - Point::new(80.0, 80.0)).norm() < 1e-2);
    let g = tracker.predicted_goal(&goal(), 5.0, 9.0);
    assert!((g - Point::new(50.0, 54.5)).norm() < 1e-2, "{g:?}");
}

#[test]
fn the_same_seed_gives_the_same_estimates() {
    let w = world();
    let run = |seed: u64| {
        let cfg = NavConfig::default()
            .with_sensing_noise(0.2)
            .unwrap()
            .with_sensing_seed(seed);
        let mut tracker = Tracker::new(&cfg);
        for k in 0..20 {
            tracker.observe(&w, &goal(), Point::new(5.0, 5.0), f64::from(k) * 0.1);
        }
        tracker.tracks()[0].unwrap()
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7), run(8));
}

/// A predicted radius grows at `k σv + floor` from `k σp` at `now`, and
/// stops growing `growth_horizon` after `now` (closed form from the
/// estimate's covariance); without a horizon it grows without end.
#[test]
fn predicted_radii_stop_growing_at_the_horizon() {
    let w = world();
    let radius_growth = |horizon: Option<f64>| {
        let cfg = NavConfig::default().with_growth_horizon(horizon).unwrap();
        let mut tracker = Tracker::new(&cfg);
        for k in 0..=20 {
            tracker.observe(&w, &goal(), Point::new(5.0, 5.0), f64::from(k) * 0.1);
        }
        let now = 2.0;
        let track = tracker.tracks()[0].unwrap().predicted(now, cfg.process_noise());
        let [[pp, _], [_, vv]] = track.covariance();
        let k = cfg.growth_sigmas();
        let (at_now, rate) = (k * pp.sqrt(), k * vv.sqrt() + cfg.growth_floor());
        let o = tracker.predicted_obstacles(&w, now).remove(0);
        (o, now, at_now, rate)
    };
    let (o, now, at_now, rate) = radius_growth(Some(0.5));
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
    assert!(close(o.growth_at(now), at_now), "{} vs {at_now}", o.growth_at(now));
    assert!(close(o.growth_at(now + 0.25), at_now + 0.25 * rate));
    for late in [0.5, 1.0, 10.0, 1e6, f64::INFINITY] {
        assert!(close(o.growth_at(now + late), at_now + 0.5 * rate), "at {late}");
    }
    let (o, now, at_now, rate) = radius_growth(None);
    assert!(close(o.growth_at(now + 10.0), at_now + 10.0 * rate));
    assert_eq!(o.growth_at(f64::INFINITY), f64::INFINITY);
}

#[test]
fn an_obstacle_on_a_circle_is_predicted_on_its_arc() {
    use ddmr_occupancy_grid::{Interpolation, Keyframe, Track, TrackEnd};
    // A disc circling (50, 50) at radius 3 m, 0.5 rad/s (1.5 m/s), keyframes
    // every 1/64 of a lap.
    let (r, w) = (3.0, 0.5);
    let at = |t: f64| Point::new(50.0 + r * libm::cos(w * t), 50.0 + r * libm::sin(w * t));
    let lap = core::f64::consts::TAU / w;
    let keys = (0..=64)
        .map(|k| {
            let t = lap * f64::from(k) / 64.0;
            let p = at(t);
            Keyframe::new(t, p.x, p.y)
        })
        .collect();
    let track = Track::new(keys, Interpolation::Linear, TrackEnd::Closed).unwrap();
    let g = OccupancyGrid::new(100, 100, 1.0, Point::origin()).unwrap();
    let w_ = World::new(g, 0.5)
        .unwrap()
        .with_obstacle(MovingObstacle::with_motion(ObstacleShape::disc(0.5).unwrap(), track));
    let error_after = |turns: bool, ahead: f64| {
        let cfg = NavConfig::default().with_turn_prediction(turns);
        let mut tracker = Tracker::new(&cfg);
        for k in 0..=40 {
            tracker.observe(&w_, &goal(), Point::new(5.0, 5.0), f64::from(k) * 0.1);
        }
        let predicted = tracker.predicted_obstacles(&w_, 4.0);
        (predicted[0].position_at(4.0 + ahead) - at(4.0 + ahead)).norm()
    };
    // One second ahead a straight line is off by about v w t^2 / 2 = 0.375 m
    // (0.363 m); the arc by the constant-velocity filter's lag (0.100 m).
    let (straight, arced) = (error_after(false, 1.0), error_after(true, 1.0));
    assert!(straight > 0.3, "straight: {straight}");
    assert!(arced < 0.3 * straight, "arc: {arced}, straight: {straight}");
    assert!(error_after(true, 0.0) < 0.1);
}

#[test]
fn a_turning_obstacle_is_predicted_even_where_no_arc_can_be_drawn() {
    // Seen near the end of a track's time range: the arc's continuation
    // would end past MAX_TRACK_TIME, so the prediction falls back to the
    // straight line rather than dropping the obstacle.
    let t0 = ddmr_occupancy_grid::MAX_TRACK_TIME - 50.0;
    let (r, w) = (3.0, 0.5);
    let at = |t: f64| Point::new(50.0 + r * libm::cos(w * (t - t0)), 50.0 + r * libm::sin(w * (t - t0)));
    let mut tracker = Tracker::new(&NavConfig::default());
    let world_at = |t: f64| {
        let g = OccupancyGrid::new(100, 100, 1.0, Point::origin()).unwrap();
        World::new(g, 0.5)
            .unwrap()
            .with_obstacle(MovingObstacle::fixed(ObstacleShape::disc(0.5).unwrap(), at(t)).unwrap())
    };
    let mut now = t0;
    for k in 0..=40 {
        now = t0 + f64::from(k) * 0.1;
        tracker.observe(&world_at(now), &goal(), Point::new(5.0, 5.0), now);
    }
    assert!(tracker.turn_rates()[0].is_some_and(|turn| (turn.rate() - w).abs() < 0.2));
    let predicted = tracker.predicted_obstacles(&world_at(now), now);
    assert_eq!(predicted.len(), 1);
    assert!((predicted[0].position_at(now) - at(now)).norm() < 0.2);
}
