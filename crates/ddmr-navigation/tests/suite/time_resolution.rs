//! Times so large that `t + dt == t`, where the clock stops advancing: the
//! predicted-collision check and the navigator return a typed error naming
//! the value at once instead of stepping for ever.

use crate::strategies;

use ddmr_kinematics::Pose2;
use ddmr_kinematics::validate::ParamError;
use ddmr_navigation::{NavConfig, NavError, Navigator, TrackedPath, predicted_collision};
use ddmr_occupancy_grid::{Path, Point};
use ddmr_pid_control::max_resolved_time;
use proptest::prelude::*;
use strategies::{DetourPlanner, disc, empty_world, fixed_goal, robot};

fn param_name(r: &Result<impl std::fmt::Debug, NavError>) -> Option<&'static str> {
    match r {
        Err(NavError::Param(ParamError { name, .. })) => Some(name),
        _ => None,
    }
}

/// A 10 m path along y = 5 at 1 m/s, starting at `t0`.
fn path_at(t0: f64) -> TrackedPath {
    let path = Path::from_points(&[Point::new(0.0, 5.0), Point::new(10.0, 5.0)], t0, 1.0).expect("valid path");
    TrackedPath::new(path, 1.0).expect("valid speed")
}

/// A robot at the end of a path that ended 20 s ago, an obstacle close
/// enough to be checked but never hit: the check waits at the end point
/// over the horizon, where `t += dt` stalled at t = 1e17 (spacing 1e17 = 16).
#[test]
fn predicted_collision_at_a_frozen_clock_is_an_error() {
    let obstacles = [disc(0.5, (5.0, 8.0), (5.0, 9.0), 1.0)];
    let r = predicted_collision(&path_at(1e17 - 20.0), 10.0, 1e17, 0.2, &obstacles, 100.0, 0.1);
    assert_eq!(param_name(&r), Some("now"), "{r:?}");
    // A horizon that carries the check past the resolved range names the horizon.
    let bound = max_resolved_time(0.1);
    let r = predicted_collision(&path_at(bound - 1.0), 0.0, bound - 1.0, 0.2, &obstacles, 5.0, 0.1);
    assert_eq!(param_name(&r), Some("horizon"), "{r:?}");
    // Within the range the answer is unchanged: no collision.
    let r = predicted_collision(&path_at(1e6), 0.0, 1e6, 0.2, &obstacles, 5.0, 0.1);
    assert_eq!(r, Ok(None));
}

/// `NavConfig::with_start_time(1e17)`, no replanning period and an obstacle
/// near the path: once `t0 + k dt` jumps (by 16 s, after 8 s of steps) the
/// monitor checks the path and the check never returned. Now the
/// configuration is rejected, naming the start time.
#[test]
fn a_navigator_starting_at_a_frozen_clock_is_rejected() {
    let world = empty_world(20.0, 10.0).with_obstacle(disc(0.5, (10.0, 8.0), (10.0, 9.0), 1.0));
    let config = NavConfig::default()
        .with_start_time(1e17)
        .and_then(|c| c.with_replan_period(None))
        .and_then(|c| c.with_time_limit(30.0))
        .and_then(|c| c.with_horizon(100.0))
        .expect("each value is valid on its own");
    let nav = Navigator::new(world, robot(), DetourPlanner::straight()).and_then(|n| n.with_config(config));
    match nav {
        Err(e) => assert_eq!(param_name(&Err::<(), _>(e)), Some("start_time")),
        Ok(mut nav) => {
            let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0));
            panic!("accepted a start time of 1e17: {:?}", record.map(|r| r.outcome));
        }
    }
}

/// Log-uniform in [10^lo, 10^hi].
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| libm::pow(10f64, e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Any time up to 1e300 with any horizon and spacing: the check
    /// returns (an answer or a typed error) at once.
    #[test]
    fn predicted_collision_returns_for_any_time(
        now in prop_oneof![log_uniform(-3.0, 300.0), log_uniform(-3.0, 300.0).prop_map(|t| -t), Just(0.0)],
        lag in -20.0f64..20.0,
        horizon in log_uniform(-3.0, 300.0),
        spacing in log_uniform(-2.0, 1.0),
    ) {
        let obstacles = [disc(0.5, (5.0, 8.0), (5.0, 9.0), 1.0), disc(0.3, (0.0, 0.0), (9.0, 9.0), 0.5)];
        let start = now + lag;
        prop_assume!(start.is_finite());
        let r = predicted_collision(&path_at(start), 0.0, now, 0.2, &obstacles, horizon, spacing);
        if r.is_err() {
            prop_assert!(param_name(&r).is_some(), "{r:?}");
        }
    }

    /// Any start time up to 1e300 with any step: the navigator is rejected
    /// by name or runs (few steps) to an outcome.
    #[test]
    fn navigator_returns_for_any_start_time(
        t0 in prop_oneof![log_uniform(-3.0, 300.0), Just(0.0)],
        dt in log_uniform(-3.0, 0.0),
        steps in 1.0f64..300.0,
        horizon in log_uniform(0.0, 2.5),
    ) {
        let world = empty_world(20.0, 10.0).with_obstacle(disc(0.5, (10.0, 8.0), (10.0, 9.0), 1.0));
        let config = NavConfig::default()
            .with_dt(dt)
            .and_then(|c| c.with_start_time(t0))
            .and_then(|c| c.with_replan_period(None))
            .and_then(|c| c.with_monitor_period(dt.max(0.1)))
            .and_then(|c| c.with_time_limit(steps * dt))
            .and_then(|c| c.with_horizon(horizon))
            .expect("each value is valid on its own");
        match Navigator::new(world, robot(), DetourPlanner::straight()).and_then(|n| n.with_config(config)) {
            Ok(mut nav) => {
                let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0));
                prop_assert!(record.is_ok(), "{record:?}");
            }
            Err(e) => prop_assert!(param_name(&Err::<(), _>(e)).is_some()),
        }
    }
}

/// A time limit too long for the clock is refused with the value given (the
/// message showed the run length of `usize::MAX` steps, 1.8e17 s at 0.01 s).
#[test]
fn a_huge_time_limit_is_reported_as_given() {
    let world = empty_world(20.0, 10.0);
    for limit in [1e300, 1e20, 2e15] {
        let config = NavConfig::default()
            .with_time_limit(limit)
            .expect("positive and finite");
        let r = Navigator::new(world.clone(), robot(), DetourPlanner::straight()).and_then(|n| n.with_config(config));
        match r {
            Err(NavError::Param(e)) => {
                assert_eq!(e.name, "time_limit", "{e}");
                assert_eq!(e.value, limit, "{e}");
                assert!(
                    e.to_string().contains(&format!("{limit:e}")) || e.to_string().contains(&format!("{limit}")),
                    "{e}"
                );
            }
            other => panic!("a time limit of {limit:e} s: {:?}", other.map(|_| ())),
        }
    }
}

/// The step cap: a time limit of `MAX_STEPS` steps is accepted (the record
/// grows as the run goes, nothing is reserved up front), one a tenth above
/// it is refused naming the time limit and the largest accepted.
#[test]
fn time_limits_beyond_the_step_cap_are_refused() {
    let world = empty_world(20.0, 10.0);
    let dt = NavConfig::default().dt();
    let navigator = |limit: f64| {
        let config = NavConfig::default()
            .with_time_limit(limit)
            .expect("positive and finite");
        Navigator::new(world.clone(), robot(), DetourPlanner::straight()).and_then(|n| n.with_config(config))
    };
    assert!(navigator(ddmr_navigation::MAX_STEPS * dt).is_ok());
    match navigator(1.1 * ddmr_navigation::MAX_STEPS * dt) {
        Err(NavError::Param(e)) => {
            assert_eq!(e.name, "time_limit", "{e}");
            assert!(e.to_string().contains("1e7 steps"), "{e}");
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
}
