//! Time that stops advancing and runs too long to record: every such
//! configuration is a typed error, never a frozen clock, a hang or an
//! allocation abort.

use ddmr_kinematics::validate::ParamError;
use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::{
    Circle, ControlError, KanayamaCost, MAX_TRACE_SAMPLES, SimConfig, TrackingController, TrackingCost, TrackingGains,
    max_resolved_time, simulate,
};
use proptest::prelude::*;

fn controller() -> TrackingController {
    TrackingController::new(TrackingGains::from([2.0, 0.5, 0.0, 6.0, 0.0, 0.1])).expect("valid gains")
}

fn param_name(e: &ControlError) -> Option<&'static str> {
    match e {
        ControlError::Param(ParamError { name, .. }) => Some(name),
        _ => None,
    }
}

/// At t = 1e300, t + 0.01 == t: the clock froze and the ISE was that of a
/// reference standing still. Now the start time is rejected by name.
#[test]
fn a_start_time_that_freezes_the_clock_is_rejected() {
    let robot = DiffDrive::default();
    let config = SimConfig::default().with_start_time(1e300).expect("finite");
    let r = simulate(&robot, &mut controller(), &Circle::paper(), &config);
    assert_eq!(r.as_ref().err().and_then(param_name), Some("start_time"), "{r:?}");
    let r = TrackingCost::new(robot, &Circle::paper(), &config);
    assert_eq!(r.as_ref().err().and_then(param_name), Some("start_time"), "{r:?}");
    // Just inside the documented bound the run is accepted; t advances every step.
    let bound = max_resolved_time(0.01);
    let config = SimConfig::default()
        .with_start_time(bound - 2.0)
        .and_then(|c| c.with_duration(1.0))
        .expect("valid");
    let trace = simulate(&robot, &mut controller(), &Circle::paper(), &config).expect("resolved");
    assert!(trace.samples().windows(2).all(|w| w[1].t > w[0].t));
    // A duration that carries the end past the bound names the duration.
    let config = config.with_duration(4.0).expect("positive");
    let r = simulate(&robot, &mut controller(), &Circle::paper(), &config);
    assert_eq!(r.as_ref().err().and_then(param_name), Some("duration"), "{r:?}");
}

/// 1e9 steps at dt = 0.01: `simulate` reserved 136 GB and `TrackingCost`
/// 56 GB up front, and the process aborted. Now both name the memory cap.
#[test]
fn a_run_too_long_to_record_is_a_typed_error() {
    let robot = DiffDrive::default();
    let config = SimConfig::default().with_duration(1e7).expect("positive");
    let r = simulate(&robot, &mut controller(), &Circle::paper(), &config);
    assert!(
        matches!(
            r,
            Err(ControlError::TooManySamples {
                samples: 1_000_000_001,
                max: MAX_TRACE_SAMPLES
            })
        ),
        "{r:?}"
    );
    let msg = r.unwrap_err().to_string();
    assert!(msg.contains("100000000"), "{msg}");
    let r = TrackingCost::new(robot, &Circle::paper(), &config);
    assert!(matches!(r, Err(ControlError::TooManySamples { .. })), "{r:?}");
    let r = KanayamaCost::new(robot, &Circle::paper(), &config);
    assert!(matches!(r, Err(ControlError::TooManySamples { .. })), "{r:?}");
}

/// Log-uniform in [10^lo, 10^hi].
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| libm::pow(10f64, e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any start time up to 1e300 with any step either runs with a clock
    /// that advances every step or is a typed error, and returns at once.
    #[test]
    fn any_start_time_returns_quickly(
        t0 in prop_oneof![log_uniform(-3.0, 300.0), log_uniform(-3.0, 300.0).prop_map(|t| -t), Just(0.0)],
        dt in log_uniform(-4.0, 1.0),
        steps in 1.0f64..500.0,
    ) {
        let robot = DiffDrive::default().with_max_wheel_speed(40.0).expect("valid");
        let config = SimConfig::default()
            .with_dt(dt)
            .and_then(|c| c.with_start_time(t0))
            .and_then(|c| c.with_duration(steps * dt))
            .and_then(|c| c.with_initial_pose(Pose2::new(1.8, 0.0, 1.5)))
            .expect("valid");
        let sim = simulate(&robot, &mut controller(), &Circle::paper(), &config);
        match &sim {
            Ok(trace) => {
                prop_assert!(trace.samples().windows(2).all(|w| w[1].t > w[0].t));
                prop_assert!(t0.abs() <= max_resolved_time(dt));
            }
            Err(e) => prop_assert!(param_name(e).is_some(), "{e:?}"),
        }
        let cost = TrackingCost::new(robot, &Circle::paper(), &config);
        prop_assert_eq!(cost.is_ok(), sim.is_ok());
        if let Ok(cost) = cost {
            let _ = cost.evaluate(&[2.0, 0.5, 0.0, 6.0, 0.0, 0.1]);
        }
    }

    /// Durations and steps up to the validators' limits never abort: a run
    /// short enough is simulated, a longer one is a typed error (the sizes
    /// in between are too slow for a test, not unsafe).
    #[test]
    fn any_duration_is_run_or_rejected(
        dt in prop_oneof![log_uniform(-300.0, 300.0), Just(f64::MIN_POSITIVE), Just(f64::MAX)],
        steps in prop_oneof![1.0f64..2000.0, log_uniform(8.1, 300.0)],
    ) {
        let robot = DiffDrive::default();
        let duration = steps * dt;
        prop_assume!(duration.is_finite() && duration > 0.0);
        let config = SimConfig::default().with_dt(dt).and_then(|c| c.with_duration(duration)).expect("valid");
        let sim = simulate(&robot, &mut controller(), &Circle::paper(), &config);
        let cost = TrackingCost::new(robot, &Circle::paper(), &config);
        if steps > 1e8 {
            prop_assert!(sim.is_err(), "{:?}", sim.map(|t| t.samples().len()));
            prop_assert!(cost.is_err());
        }
        if let Ok(trace) = sim {
            prop_assert!(trace.samples().len() <= MAX_TRACE_SAMPLES);
        }
        if let Ok(cost) = cost {
            prop_assert!(cost.steps() < MAX_TRACE_SAMPLES);
        }
    }
}
