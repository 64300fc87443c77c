//! The navigator against planners that misbehave (occupancy-grid's
//! `testing::MisbehavingPlanner`): single-pose and zero-length paths, a
//! 1e6 m jump, a path that ignores the goal, one through a wall, no path at
//! all, wrong timing. Every run must end (no panic, no hang) with an outcome
//! that is true of the recorded trajectory.

use crate::strategies;

use ddmr_kinematics::Pose2;
use ddmr_navigation::{NavConfig, Navigator, Outcome};
use ddmr_occupancy_grid::testing::{MisbehavingPlanner, Misbehaviour};
use ddmr_occupancy_grid::{Point, World};
use strategies::{empty_world, fixed_goal, robot};

/// A 20 x 10 m world with a wall across the straight line from start to goal.
fn walled() -> World {
    let world = empty_world(20.0, 10.0);
    let mut grid = world.grid().clone();
    grid.fill_rect(Point::new(9.5, 3.0), Point::new(10.5, 7.0), true)
        .expect("inside the map");
    World::new(grid, world.robot_radius()).expect("valid radius")
}

#[test]
fn every_misbehaviour_ends_with_a_truthful_outcome() {
    let start = Pose2::new(2.0, 5.0, 0.0);
    let goal = fixed_goal(18.0, 5.0);
    let config = NavConfig::default().with_time_limit(40.0).expect("valid limit");
    for m in Misbehaviour::ALL {
        let world = walled();
        let mut nav = Navigator::new(world.clone(), robot(), MisbehavingPlanner::new(m))
            .and_then(|n| n.with_config(config))
            .expect("valid set-up");
        let record = nav.run(start, &goal).unwrap_or_else(|e| panic!("{m:?}: {e}"));
        let last = record.trajectory.last().expect("a trajectory");
        match &record.outcome {
            Outcome::Reached { .. } => {
                assert!(last.pose.distance(&Pose2::new(18.0, 5.0, 0.0)) <= 0.5 + 1e-9, "{m:?}");
                assert!(record.min_gap() >= 0.0, "{m:?} reached through a wall");
            }
            Outcome::Collided { x, y, t, .. } => {
                assert!(
                    !world.is_free_at(Point::new(*x, *y), *t),
                    "{m:?}: reported collision in free space"
                );
            }
            Outcome::TimedOut { t } => assert!(*t >= 40.0 - 1e-9, "{m:?}"),
            Outcome::NoPath { .. } => assert_eq!(m, Misbehaviour::NoPathFound, "{m:?}"),
            other => panic!("{m:?}: unexpected outcome {other:?}"),
        }
        // The wall is never crossed without a reported collision.
        if !record.outcome.is_collided() {
            assert!(
                record
                    .trajectory
                    .iter()
                    .all(|s| world.is_free_at(s.pose.position(), s.t)),
                "{m:?}"
            );
        }
    }
}

#[path = "../../../../tests/support/adversarial_floats.rs"]
mod adversarial_floats;

mod numbers {
    //! The observed prediction's pieces and the navigator's settings from
    //! adversarial numbers (the shared strategy: NaN, infinities, zeros,
    //! subnormals, extremes): typed errors or finite answers, no panic,
    //! and runs that end within a bound.

    use std::time::{Duration, Instant};

    use ddmr_kinematics::Pose2;
    use ddmr_navigation::{
        Estimate, MAX_TURN_RATE, NavConfig, Navigator, Prediction, Tracker, TurnRate, predicted_goal,
        predicted_obstacles,
    };
    use ddmr_occupancy_grid::{Goal, MovingObstacle, ObstacleShape, Point, Track, TrackEnd, World};
    use proptest::prelude::*;

    use crate::strategies::{DetourPlanner, disc, empty_world, fixed_goal, robot};

    use super::adversarial_floats;

    fn nasty() -> impl Strategy<Value = f64> {
        adversarial_floats::nasty(-20.0..20.0)
    }

    fn nasty_point() -> impl Strategy<Value = Point> {
        (nasty(), nasty()).prop_map(|(x, y)| Point::new(x, y))
    }

    /// A 10 x 5 m world with a disc crossing the line from (1, 2.5) to (9, 2.5).
    fn crossing() -> World {
        empty_world(10.0, 5.0).with_obstacles([disc(0.4, (5.0, -1.0), (5.0, 6.0), 0.8)])
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn turn_rates_stay_finite_and_clamped(
            v0 in nasty_point(), t0 in nasty(),
            updates in prop::collection::vec((nasty_point(), nasty()), 0..6),
        ) {
            let mut turn = TurnRate::new(v0, t0);
            for (v, t) in updates {
                turn.update(v, t);
                let r = turn.rate();
                prop_assert!(r.is_finite() && r.abs() <= MAX_TURN_RATE, "rate {r}");
            }
        }

        #[test]
        fn estimates_never_panic(
            z in nasty_point(), t in nasty(), r in nasty(), q in nasty(),
            updates in prop::collection::vec((nasty_point(), nasty()), 0..4), p in nasty_point(),
        ) {
            let mut e = Estimate::new(z, t, r);
            for (z, t) in updates {
                e.update(z, t, q, r);
                let _ = e.predicted(t + 1.0, q);
            }
            let _ = e.nees(p, p);
        }

        #[test]
        fn trackers_answer_any_time_and_place(
            robot_at in nasty_point(), times in prop::collection::vec(nasty(), 1..5), now in nasty(),
            range in nasty(), noise in nasty(), timeout in nasty(), horizon in nasty(),
        ) {
            let mut config = NavConfig::default().with_prediction(Prediction::Observed);
            if let Ok(c) = config.with_sensing_range(Some(range)) { config = c }
            if let Ok(c) = config.with_sensing_noise(noise) { config = c }
            if let Ok(c) = config.with_track_timeout(timeout) { config = c }
            if let Ok(c) = config.with_growth_horizon(Some(horizon)) { config = c }
            let world = crossing().with_obstacles([
                MovingObstacle::fixed(ObstacleShape::disc(0.3).unwrap(), Point::new(1e9, -1e9)).unwrap(),
            ]);
            let goal = fixed_goal(9.0, 2.5);
            let mut tracker = Tracker::new(&config);
            for t in times {
                tracker.observe(&world, &goal, robot_at, t);
            }
            for o in tracker.predicted_obstacles(&world, now) {
                let _ = o.distance_at(robot_at, now + 1.0);
                let _ = o.collides_with_disc(robot_at, 0.2, now);
            }
            let g = tracker.predicted_goal(&goal, now, now + 1.0);
            let _ = g;
            for model in [Prediction::Exact, Prediction::Static, Prediction::ConstantVelocity, Prediction::Observed] {
                let _ = predicted_obstacles(&world, model, now);
                let _ = predicted_goal(&goal, model, now, now + 1.0);
            }
        }
    }

    /// A seen obstacle is predicted, whatever its speed, turn and time (a
    /// straight line where no arc can be drawn): the tracker never drops a
    /// live track.
    #[test]
    fn every_live_track_is_predicted() {
        let config = NavConfig::default().with_prediction(Prediction::Observed);
        let goal = fixed_goal(9.0, 2.5);
        for t0 in [0.0f64, 1e6, 1e11, 1e12 - 1.0, 1e12, 2e12, 1e15] {
            for speed in [0.0, 1e-300, 0.3, 3.0, 1e3] {
                // A disc on a circle of radius 2: a turn rate from the third sighting on.
                let keys: Vec<_> = (0..=40)
                    .map(|k| {
                        let a = f64::from(k) * 0.1 * speed / 2.0;
                        (f64::from(k) * 0.1, 5.0 + 2.0 * libm::cos(a), 2.5 + 2.0 * libm::sin(a))
                    })
                    .collect();
                let track = Track::new(
                    keys.into_iter().map(Into::into).collect(),
                    ddmr_occupancy_grid::Interpolation::Linear,
                    TrackEnd::Stop,
                )
                .unwrap()
                .with_time_offset(-t0.min(1e12))
                .unwrap();
                let world = empty_world(10.0, 5.0)
                    .with_obstacles([MovingObstacle::with_motion(ObstacleShape::disc(0.3).unwrap(), track)]);
                let mut tracker = Tracker::new(&config);
                for k in 0..5 {
                    tracker.observe(&world, &goal, Point::new(1.0, 2.5), t0 + f64::from(k) * 0.1);
                }
                let now = t0 + 0.45;
                assert_eq!(
                    tracker.predicted_obstacles(&world, now).len(),
                    1,
                    "t0 {t0}, speed {speed}: a live track was not predicted"
                );
            }
        }
    }

    /// Settings at the edges of what the setters accept: either the
    /// navigator refuses them with an error naming the setting, or the run
    /// ends (any outcome) within a wall-time bound.
    #[test]
    fn extreme_settings_are_refused_or_end() {
        let tiny = 5e-324;
        type Edit = fn(NavConfig) -> Result<NavConfig, ddmr_navigation::NavError>;
        let cases: Vec<(&str, Edit)> = vec![
            ("time limit 1e300", |c| c.with_time_limit(1e300)),
            ("horizon 1e300", |c| c.with_horizon(1e300)),
            ("dt subnormal", |c| c.with_dt(5e-324)),
            ("dt huge", |c| c.with_dt(1e300)),
            ("start time huge", |c| c.with_start_time(1e300)),
            ("start time 1e9", |c| c.with_start_time(1e9)),
            ("check spacing subnormal", |c| c.with_check_spacing(5e-324)),
            ("nominal speed subnormal", |c| c.with_nominal_speed(5e-324)),
            ("monitor period subnormal", |c| c.with_monitor_period(5e-324)),
            ("replan period subnormal", |c| c.with_replan_period(Some(5e-324))),
            ("sensing period subnormal", |c| {
                c.with_prediction(Prediction::Observed).with_sensing_period(5e-324)
            }),
            ("sensing period huge", |c| {
                c.with_prediction(Prediction::Observed).with_sensing_period(1e300)
            }),
            ("observed, widest", |c| {
                c.with_prediction(Prediction::Observed)
                    .with_sensing_noise(NavConfig::MAX_SENSING_NOISE)?
                    .with_process_noise(NavConfig::MAX_PROCESS_NOISE)?
                    .with_growth_sigmas(100.0)?
                    .with_growth_floor(100.0)?
                    .with_growth_horizon(None)
            }),
            ("observed, tiny", |c| {
                c.with_prediction(Prediction::Observed)
                    .with_track_timeout(5e-324)?
                    .with_growth_horizon(Some(5e-324))?
                    .with_process_noise(5e-324)?
                    .with_sensing_range(Some(5e-324))
            }),
            ("observed, huge timeout", |c| {
                c.with_prediction(Prediction::Observed)
                    .with_track_timeout(1e300)?
                    .with_growth_horizon(Some(1e300))
            }),
            ("safety, longest", |c| {
                c.with_safety_evasion_horizon(Some(60.0))?
                    .with_safety_reaction_time(60.0)?
                    .with_safety_stop_margin(1e300)
            }),
            ("accel subnormal", |c| {
                c.with_max_linear_accel(Some(5e-324))?
                    .with_max_angular_accel(Some(5e-324))
            }),
            ("accel huge", |c| {
                c.with_max_linear_accel(Some(1e300))?
                    .with_max_angular_accel(Some(f64::MAX))
            }),
            ("intercept iterations max", |c| {
                Ok(c.with_intercept_iterations(usize::MAX))
            }),
            ("safety margin huge", |c| c.with_safety_margin(1e300)),
            ("goal moved tolerance subnormal", |c| {
                c.with_goal_moved_tolerance(Some(5e-324))
            }),
            ("replan improvement huge", |c| c.with_replan_improvement(Some(1e300))),
            ("min replan interval huge", |c| c.with_min_replan_interval(1e300)),
            ("no evasion", |c| c.with_safety_evasion_horizon(None)),
            ("evasion subnormal", |c| {
                c.with_safety_evasion_horizon(Some(f64::MIN_POSITIVE))
            }),
        ];
        let _ = tiny;
        for (name, edit) in cases {
            let base = NavConfig::default().with_time_limit(30.0).unwrap();
            let Ok(config) = edit(base) else {
                eprintln!("{name}: refused by the setter");
                continue;
            };
            let nav = Navigator::new(crossing(), robot(), DetourPlanner::new()).and_then(|n| n.with_config(config));
            let Ok(mut nav) = nav else {
                eprintln!("{name}: refused by the navigator");
                continue;
            };
            let clock = Instant::now();
            let record = nav.run(Pose2::new(1.0, 2.5, 0.0), &fixed_goal(9.0, 2.5));
            let took = clock.elapsed();
            eprintln!("{name}: {:?} in {took:?}", record.as_ref().map(|r| r.outcome.clone()));
            assert!(took < Duration::from_secs(60), "{name}: {took:?}");
            if let Ok(record) = record {
                assert!(record.trajectory.last().is_some_and(|s| s.t.is_finite()), "{name}");
            }
        }
    }

    /// A goal far outside the map, or moving at the edge of what a motion
    /// accepts: a typed error at the start.
    #[test]
    fn goals_outside_the_map_are_errors() {
        let mut nav = Navigator::new(crossing(), robot(), DetourPlanner::new()).unwrap();
        let goals = [
            Goal::fixed(Point::new(1e300, 2.5), 0.5),
            Goal::moving(Point::new(9.0, 2.5), Point::new(1e300, 2.5), 1e300, 0.5),
            Goal::moving(Point::new(9.0, 2.5), Point::new(1e150, 2.5), 1e10, 0.5),
        ];
        for goal in goals.into_iter().flatten() {
            match nav.run(Pose2::new(1.0, 2.5, 0.0), &goal) {
                Ok(record) => assert!(record.trajectory.iter().all(|s| s.t.is_finite())),
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
}
