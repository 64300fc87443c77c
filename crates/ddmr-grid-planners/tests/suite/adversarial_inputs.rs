//! Grid A* and Theta* from adversarial numbers: the configuration's setters
//! refuse NaN, infinities and out-of-domain values by name, and a plan
//! request with any start, goal, tolerance, start time or speed returns a
//! typed error or a path whose poses and times are finite, without
//! panicking.

use std::time::Duration;

use ddmr_grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr_occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
use proptest::prelude::*;

#[path = "../../../../tests/support/adversarial_floats.rs"]
mod adversarial_floats;

/// The shared adversarial values, with ordinary ones in `0.0..8.0`.
fn nasty() -> impl Strategy<Value = f64> {
    adversarial_floats::nasty(0.0..8.0)
}

fn world() -> World {
    let mut grid = OccupancyGrid::new(32, 32, 0.25, Point::origin()).expect("valid grid");
    grid.fill_rect(Point::new(3.5, 0.0), Point::new(4.0, 6.0), true)
        .expect("inside the map");
    World::new(grid, 0.2).expect("valid radius")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn configurations_refuse_or_keep_the_value(distance in nasty(), penalty in nasty()) {
        match GridSearchConfig::default().with_validation_distance(distance) {
            Ok(c) => prop_assert!(c.validation_distance() == distance && distance.is_finite() && distance > 0.0),
            Err(e) => prop_assert!(e.to_string().contains("validation_distance"), "{e}"),
        }
        match GridSearchConfig::default().with_cost_penalty(penalty) {
            Ok(c) => prop_assert!(c.cost_penalty() == penalty && penalty.is_finite() && penalty >= 0.0),
            Err(e) => prop_assert!(e.to_string().contains("cost_penalty"), "{e}"),
        }
    }

    #[test]
    fn plans_are_refused_or_finite(
        sx in nasty(), sy in nasty(), gx in nasty(), gy in nasty(), theta in nasty(),
        tolerance in nasty(), t0 in nasty(), speed in nasty(), penalty in prop_oneof![Just(0.0), Just(2.0)],
    ) {
        let world = world();
        let config = GridSearchConfig::default().with_cost_penalty(penalty).expect("valid penalty");
        let request = PlanRequest::new(&world, Pose2::new(sx, sy, theta), Pose2::new(gx, gy, 0.0))
            .with_goal_tolerance(tolerance)
            .with_start_time(t0)
            .with_nominal_speed(speed)
            .with_max_wall_time(Duration::from_millis(200));
        let (mut astar, mut theta) = (GridAStar::new(config), ThetaStar::new(config));
        let planners: [&mut dyn Planner; 2] = [&mut astar, &mut theta];
        for planner in planners {
            if let Ok(plan) = planner.plan(&request) {
                for (pose, t) in plan.path.poses().iter().zip(plan.path.times()) {
                    prop_assert!(pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite(), "{pose:?}");
                    prop_assert!(t.is_finite(), "time {t}");
                }
            }
        }
    }
}

mod sipp {
    //! SIPP from adversarial numbers: its settings refuse out-of-domain
    //! values by name, and a plan among moving obstacles (far outside the
    //! map, looping, jumping, growing without bound) at any start time
    //! returns a path with finite times or a typed error, within its
    //! wall-time limit.

    use std::time::{Duration, Instant};

    use ddmr_grid_planners::{Sipp, SippConfig};
    use ddmr_occupancy_grid::{
        Interpolation, Keyframe, MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, PlanRequest, Planner,
        Point, Pose2, Track, TrackEnd, World,
    };
    use proptest::prelude::*;

    use super::nasty;

    fn obstacles() -> Vec<MovingObstacle> {
        let disc = || ObstacleShape::disc(0.3).unwrap();
        let line = |a: (f64, f64), b: (f64, f64), v: f64| {
            MovingObstacle::new(disc(), Point::new(a.0, a.1), Point::new(b.0, b.1), v).unwrap()
        };
        let jump = Track::new(
            vec![Keyframe::new(0.0, 4.0, 0.5), Keyframe::new(2.0, 4.0, 7.5)],
            Interpolation::Linear,
            TrackEnd::Jump,
        )
        .unwrap();
        vec![
            line((2.0, 0.0), (2.0, 8.0), 1.0).with_policy(MotionPolicy::Loop),
            line((6.0, 0.0), (6.0, 8.0), 0.7).with_policy(MotionPolicy::PingPong),
            MovingObstacle::with_motion(disc(), jump),
            line((1e12, 1e12), (-1e12, 1e12), 1e6),
            line((5.0, 4.0), (5.0, 4.0), 0.0).with_growth(f64::MAX, 1.0).unwrap(),
            line((7.0, 7.0), (7.0, 7.0), 0.0)
                .with_growth(1e300, -1e300)
                .unwrap()
                .with_growth_until(1e300)
                .unwrap(),
            line((1.3, 7.5), (1.3, 7.5), 0.0),
        ]
    }

    /// A 10 x 8 m map with the obstacles whose bits are set in `which`.
    fn world(which: u8) -> World {
        let grid = OccupancyGrid::new(40, 32, 0.25, Point::origin()).expect("valid grid");
        let chosen = obstacles()
            .into_iter()
            .enumerate()
            .filter(|(i, _)| which >> i & 1 == 1)
            .map(|(_, o)| o);
        World::new(grid, 0.2).expect("valid radius").with_obstacles(chosen)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        #[test]
        fn settings_refuse_or_keep_the_value(v in nasty()) {
            let c = SippConfig::default();
            for (name, got) in [
                ("horizon", c.with_horizon(v).map(|c| c.horizon())),
                ("time_step", c.with_time_step(v).map(|c| c.time_step())),
                ("cell_size", c.with_cell_size(v).map(|c| c.cell_size())),
                ("max_turn_rate", c.with_max_turn_rate(v).map(|c| c.max_turn_rate())),
                ("goal_hold", c.with_goal_hold(Some(v)).map(|c| c.goal_hold().unwrap_or(f64::NAN))),
            ] {
                match got {
                    Ok(x) => prop_assert!(x == v && v.is_finite() && v > 0.0, "{name} {v} kept as {x}"),
                    Err(e) => prop_assert!(e.to_string().contains(name), "{name}: {e}"),
                }
            }
        }

        #[test]
        fn plans_among_odd_obstacles_are_refused_or_finite(
            t0 in prop_oneof![nasty(), Just(1e9), Just(1e15), Just(-1e15)],
            speed in prop_oneof![nasty(), Just(1e-9)],
            horizon in prop_oneof![Just(30.0), Just(1e5), Just(1e300), nasty()],
            step in prop_oneof![Just(0.1), Just(1e-3), Just(5e-324), nasty()],
            cell in prop_oneof![Just(0.2), Just(5e-324), Just(1e300), nasty()],
            hold in prop_oneof![Just(None), Just(Some(3.0)), nasty().prop_map(Some)],
            gx in 0.5f64..9.5, gy in 0.5f64..7.5, which in any::<u8>(),
        ) {
            let world = world(which);
            let mut config = SippConfig::default();
            if let Ok(c) = config.with_horizon(horizon) { config = c }
            if let Ok(c) = config.with_time_step(step) { config = c }
            if let Ok(c) = config.with_cell_size(cell) { config = c }
            if let Ok(c) = config.with_goal_hold(hold) { config = c }
            let limit = Duration::from_millis(100);
            let request = PlanRequest::new(&world, Pose2::new(0.5, 7.5, 0.0), Pose2::new(gx, gy, 0.0))
                .with_start_time(t0)
                .with_nominal_speed(speed)
                .with_max_wall_time(limit);
            let clock = Instant::now();
            let result = Sipp::new(config).plan(&request);
            let took = clock.elapsed();
            eprintln!("t0 {t0:e} v {speed:e} h {:e} dt {:e} cell {:e} obstacles {which:08b}: {:?} in {took:?}",
                config.horizon(), config.time_step(), config.cell_size(),
                result.as_ref().map(|p| p.path.poses().len()).map_err(|e| e.to_string().chars().take(60).collect::<String>()));
            // 10 % or 10 ms over the limit, plus slack for a loaded machine.
            prop_assert!(took <= limit + Duration::from_millis(150), "took {took:?}");
            if let Ok(plan) = result {
                for (pose, t) in plan.path.poses().iter().zip(plan.path.times()) {
                    prop_assert!(pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite(), "{pose:?}");
                    prop_assert!(t.is_finite(), "time {t}");
                }
            }
        }
    }

    /// The costliest settings SIPP accepts (2^20 samples per obstacle, the
    /// finest lattice, no goal hold), at large start times: the wall-time
    /// limit is honoured (10 ms or 10 % over it, plus slack for a loaded
    /// machine).
    #[test]
    fn the_wall_time_limit_holds_at_the_costliest_settings() {
        let cases = [(1e5, 0.1), (1_048_576.0, 1.0), (30.0, 30.0 / 1_048_576.0)];
        for (horizon, step) in cases {
            for (t0, ms) in [(0.0, 50), (1e6, 50), (1e12, 50), (0.0, 400)] {
                let world = world(if ms > 100 { 0b0100_1111 } else { 0b0000_1111 });
                let config = SippConfig::default()
                    .with_horizon(horizon)
                    .and_then(|c| c.with_time_step(step))
                    .and_then(|c| c.with_cell_size(1e-3))
                    .and_then(|c| c.with_goal_hold(None))
                    .expect("valid settings");
                let limit = Duration::from_millis(ms);
                let request = PlanRequest::new(&world, Pose2::new(0.5, 7.5, 0.0), Pose2::new(9.5, 0.5, 0.0))
                    .with_start_time(t0)
                    .with_max_wall_time(limit);
                let clock = Instant::now();
                let result = Sipp::new(config).plan(&request);
                let took = clock.elapsed();
                eprintln!(
                    "horizon {horizon}, step {step}, t0 {t0}: {:?} in {took:?}",
                    result.as_ref().map(|p| p.path.poses().len()).map_err(|e| e
                        .to_string()
                        .chars()
                        .take(50)
                        .collect::<String>())
                );
                assert!(
                    took <= limit + Duration::from_millis(100),
                    "horizon {horizon}, step {step}, t0 {t0}: {took:?} for {limit:?}"
                );
            }
        }
    }
}
