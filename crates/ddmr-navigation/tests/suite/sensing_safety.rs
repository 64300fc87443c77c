//! Observed prediction and the safety layer in closed loop: a head-on
//! obstacle the planner cannot foresee, reproducible noisy runs, and the
//! acceleration limits.

use crate::strategies;

use ddmr_kinematics::Pose2;
use ddmr_navigation::{Event, NavConfig, NavError, Navigator, Outcome, Prediction, SafetyReason};
use ddmr_params::ParamError;
use strategies::{DetourPlanner, disc, empty_world, fixed_goal, robot};

/// A 40 m x 10 m map; the robot drives along y = 5 from x = 2 to the goal at
/// x = 18; a disc of radius 0.5 comes the other way along y = 5 from x = 30
/// at 1 m/s. Planned on a frozen snapshot (the disc is beyond the goal then)
/// and without replanning, the robot cannot foresee it.
fn head_on(config: NavConfig) -> Navigator<DetourPlanner> {
    let world = empty_world(40.0, 10.0).with_obstacle(disc(0.5, (30.0, 5.0), (0.0, 5.0), 1.0));
    Navigator::new(world, robot(), DetourPlanner::straight())
        .unwrap()
        .with_config(config)
        .unwrap()
}

fn static_planning() -> NavConfig {
    NavConfig::default()
        .with_prediction(Prediction::Static)
        .with_replanning(false)
        .with_time_limit(40.0)
        .unwrap()
}

const START: Pose2 = Pose2 {
    x: 2.0,
    y: 5.0,
    theta: 0.0,
};

#[test]
fn head_on_without_the_safety_layer_the_robot_collides_moving() {
    let rec = head_on(static_planning().with_safety_layer(false))
        .run(START, &fixed_goal(18.0, 5.0))
        .unwrap();
    // Closing at 2 m/s from 28 m apart less the radii (0.7 m), the robot
    // trailing its reference by ~0.1 m: contact at t = (27.3 - 0.1) / 2.
    let Outcome::Collided { t, moving, x, .. } = rec.outcome else {
        panic!("expected a collision, got {:?}", rec.outcome);
    };
    assert!(moving);
    assert!((13.4..13.9).contains(&t), "t = {t}");
    assert!((15.0..15.8).contains(&x), "x = {x}");
    assert_eq!(rec.outcome.collision_kind(), Some("robot moving"));
    assert!(rec.safety_events.is_empty());
}

#[test]
fn head_on_the_safety_layer_brakes_and_evades() {
    for observed in [true, false] {
        let model = if observed {
            Prediction::Observed
        } else {
            Prediction::ConstantVelocity
        };
        // Evading, the robot leaves the disc's line and is never hit.
        let config = static_planning().with_safety_prediction(Some(model));
        let rec = head_on(config).run(START, &fixed_goal(18.0, 5.0)).unwrap();
        assert!(!rec.outcome.is_collided(), "{model:?}: {:?}", rec.outcome);
        assert!(!rec.safety_events.is_empty(), "{model:?}");
        assert!(rec.min_gap() > 0.0, "{model:?}: {}", rec.min_gap());
        // Braking only, it stops, and the disc drives into it.
        let config = static_planning()
            .with_safety_prediction(Some(model))
            .with_safety_evasion_horizon(None)
            .unwrap();
        let mut events = 0;
        let rec = head_on(config)
            .run_observed(START, &fixed_goal(18.0, 5.0), &mut |e: &Event<'_>| {
                if matches!(e, Event::Safety(_)) {
                    events += 1;
                }
            })
            .unwrap();
        let Outcome::Collided { t, moving, .. } = rec.outcome else {
            panic!(
                "{model:?}: expected the disc to drive into the stopped robot, got {:?}",
                rec.outcome
            );
        };
        assert!(!moving, "{model:?}");
        assert_eq!(rec.outcome.collision_kind(), Some("hit while stopped"));
        assert_eq!(events, rec.safety_events.len());
        let first = rec.safety_events[0];
        // It braked when contact was predicted within the reaction time
        // (0.1 s, at least one step) plus the 0.05 m margin at 2 m/s closing.
        let SafetyReason::PredictedHit { at, obstacle } = first.reason else {
            panic!("{:?}", first.reason);
        };
        assert_eq!(obstacle, 0);
        assert!(at > first.t && at <= first.t + 0.1 + 1e-9, "{first:?}");
        assert!(first.speed > 0.9, "{first:?}");
        assert_eq!(first.until, None, "{first:?}");
        // Stopped at once (no acceleration limit), the disc still ~0.25 m away
        // (0.2 m of closing within the reaction time, plus the margin), and
        // it arrives at 1 m/s.
        assert!(
            t > first.t + 0.15 && t < first.t + 0.4,
            "{model:?}: hit at {t}, braked at {}",
            first.t
        );
        let stopped = rec.trajectory.iter().filter(|s| s.t > first.t + 0.011);
        for s in stopped {
            assert_eq!((s.twist.v, s.twist.omega), (0.0, 0.0), "{s:?}");
        }
    }
}

#[test]
fn evasion_keeps_the_acceleration_limits() {
    let config = static_planning()
        .with_safety_prediction(Some(Prediction::Observed))
        .with_max_linear_accel(Some(2.0))
        .unwrap()
        .with_max_angular_accel(Some(20.0))
        .unwrap();
    let rec = head_on(config).run(START, &fixed_goal(18.0, 5.0)).unwrap();
    assert!(!rec.safety_events.is_empty());
    for w in rec.trajectory.windows(2) {
        let dv = (w[1].twist.v - w[0].twist.v).abs();
        assert!(dv <= 2.0 * 0.01 + 1e-9, "{:?} -> {:?}", w[0], w[1]);
        let dw = (w[1].twist.omega - w[0].twist.omega).abs();
        assert!(dw <= 20.0 * 0.01 + 1e-9, "{:?} -> {:?}", w[0], w[1]);
    }
    assert!(!rec.outcome.is_collided(), "{:?}", rec.outcome);
}

#[test]
fn with_acceleration_limits_the_robot_brakes_earlier_within_them() {
    let config = static_planning()
        .with_safety_prediction(Some(Prediction::Observed))
        .with_safety_evasion_horizon(None)
        .unwrap()
        .with_max_linear_accel(Some(2.0))
        .unwrap()
        .with_max_angular_accel(Some(20.0))
        .unwrap();
    let rec = head_on(config).run(START, &fixed_goal(18.0, 5.0)).unwrap();
    for w in rec.trajectory.windows(2) {
        let dv = (w[1].twist.v - w[0].twist.v).abs();
        assert!(dv <= 2.0 * 0.01 + 1e-9, "{:?} -> {:?}", w[0], w[1]);
        let dw = (w[1].twist.omega - w[0].twist.omega).abs();
        assert!(dw <= 20.0 * 0.01 + 1e-9, "{:?} -> {:?}", w[0], w[1]);
    }
    let first = rec.safety_events[0];
    // Braking from 1 m/s at 2 m/s² takes 0.5 s: contact predicted within
    // the reaction time plus that, and one more 0.01 s step when the speed
    // is a rounding error above 1 m/s (braking then ends a step later).
    let SafetyReason::PredictedHit { at, .. } = first.reason else {
        panic!()
    };
    assert!(at - first.t > 0.1 && at - first.t <= 0.61 + 1e-9, "{first:?}");
    assert!(rec.outcome.is_collided(), "{:?}", rec.outcome);
    assert_eq!(rec.outcome.collision_kind(), Some("hit while stopped"));
}

#[test]
fn noisy_observed_runs_are_reproducible_from_the_seed() {
    let config = |seed| {
        NavConfig::default()
            .with_prediction(Prediction::Observed)
            .with_sensing_noise(0.05)
            .unwrap()
            .with_sensing_range(Some(15.0))
            .unwrap()
            .with_sensing_seed(seed)
            .with_time_limit(40.0)
            .unwrap()
    };
    let world = empty_world(20.0, 10.0).with_obstacle(disc(0.5, (10.0, 9.0), (10.0, 1.0), 0.5));
    let run = |seed| {
        Navigator::new(world.clone(), robot(), DetourPlanner::new())
            .unwrap()
            .with_config(config(seed))
            .unwrap()
            .run(START, &fixed_goal(18.0, 5.0))
            .unwrap()
    };
    let (a, b) = (run(3), run(3));
    assert!(a.outcome.is_reached(), "{:?}", a.outcome);
    assert_eq!(a.trajectory.len(), b.trajectory.len());
    for (x, y) in a.trajectory.iter().zip(&b.trajectory) {
        assert_eq!(x.pose.x.to_bits(), y.pose.x.to_bits());
        assert_eq!(x.pose.y.to_bits(), y.pose.y.to_bits());
    }
    assert_eq!(a.plans.len(), b.plans.len());
    assert_eq!(a.safety_events, b.safety_events);
    let c = run(4);
    assert!(
        a.trajectory.len() != c.trajectory.len()
            || a.trajectory.iter().zip(&c.trajectory).any(|(x, y)| x.pose != y.pose)
    );
}

#[test]
fn bad_sensing_and_safety_settings_are_typed_errors() {
    let c = NavConfig::default();
    let name = |r: Result<NavConfig, NavError>| match r {
        Err(NavError::Param(ParamError { name, .. })) => name,
        other => panic!("{other:?}"),
    };
    for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(name(c.with_sensing_period(bad)), "sensing_period");
        assert_eq!(name(c.with_sensing_range(Some(bad))), "sensing_range");
        assert_eq!(name(c.with_process_noise(bad)), "process_noise");
        assert_eq!(name(c.with_track_timeout(bad)), "track_timeout");
        assert_eq!(name(c.with_growth_horizon(Some(bad))), "growth_horizon");
        assert_eq!(name(c.with_max_linear_accel(Some(bad))), "max_linear_accel");
        assert_eq!(name(c.with_max_angular_accel(Some(bad))), "max_angular_accel");
    }
    for bad in [-0.1, f64::NAN, f64::INFINITY, 1e300] {
        assert_eq!(name(c.with_sensing_noise(bad)), "sensing_noise");
        assert_eq!(name(c.with_growth_sigmas(bad)), "growth_sigmas");
        assert_eq!(name(c.with_growth_floor(bad)), "growth_floor");
        assert_eq!(name(c.with_safety_reaction_time(bad)), "safety_reaction_time");
    }
    assert_eq!(name(c.with_process_noise(1e300)), "process_noise");
    for bad in [-0.1, f64::NAN] {
        assert_eq!(name(c.with_safety_stop_margin(bad)), "safety_stop_margin");
    }
    // Zero noise, zero sigmas and zero reaction time are valid.
    assert!(c.with_sensing_noise(0.0).is_ok() && c.with_growth_sigmas(0.0).is_ok());
    assert!(c.with_safety_reaction_time(0.0).is_ok());
}

/// Extreme but valid settings still end: a sensing period far beyond the
/// run, a tiny acceleration limit (braking simulated over at most
/// `MAX_SAFETY_SAMPLES` states) and a huge safety margin.
#[test]
fn extreme_settings_terminate() {
    let config = static_planning()
        .with_time_limit(2.0)
        .unwrap()
        .with_safety_prediction(Some(Prediction::Observed))
        .with_sensing_period(1e300)
        .unwrap()
        .with_max_linear_accel(Some(1e-300))
        .unwrap()
        .with_safety_stop_margin(1e6)
        .unwrap();
    let rec = head_on(config).run(START, &fixed_goal(18.0, 5.0)).unwrap();
    assert!(matches!(rec.outcome, Outcome::TimedOut { .. }), "{:?}", rec.outcome);
}
