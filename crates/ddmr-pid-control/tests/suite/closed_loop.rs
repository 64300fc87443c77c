//! Closed-loop behaviour of both controllers on the paper's references.

use crate::strategies;

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::{
    AntiWindup, Circle, Controller, Infinity, Kanayama, KanayamaCost, KanayamaGains, Reference, SimConfig, Step,
    TrackingController, TrackingCost, TrackingGains, simulate,
};
use proptest::prelude::*;
use strategies::{gains6, near_pose, wild_gains6};

const LIMIT: f64 = 40.0;

fn robot() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(LIMIT).unwrap()
}

/// A hand-picked PI/PD set (not optimised), with clamping anti-windup on the wheel limit.
fn pid_tracker() -> TrackingController {
    TrackingController::new(TrackingGains::from([3.0, 1.0, 0.2, 8.0, 0.5, 0.2]))
        .unwrap()
        .with_anti_windup(AntiWindup::Clamping)
        .unwrap()
        .with_drive(robot())
}

fn check_pid_follows<R: Reference>(reference: &R, period: f64) {
    let mut c = pid_tracker();
    let config = SimConfig::default().with_wheel_model(robot());
    let trace = simulate(&robot(), &mut c, reference, &config).unwrap();
    assert!(!trace.diverged());
    let m = trace.metrics_from(period / 4.0);
    assert!(
        m.mean_position_error < c.standoff() + 0.05,
        "mean position error {} (d_o {})",
        m.mean_position_error,
        c.standoff()
    );
    for s in trace.samples() {
        assert!(s.wheels.max_abs() <= LIMIT * (1.0 + 1e-12), "{:?}", s.wheels);
        assert!(robot().to_wheels(s.twist).max_abs() <= LIMIT * (1.0 + 1e-12));
    }
}

#[test]
fn pid_tracker_follows_circle() {
    check_pid_follows(&Circle::paper(), Circle::paper().period());
}

#[test]
fn pid_tracker_follows_infinity() {
    check_pid_follows(&Infinity::paper(), Infinity::paper().period());
}

fn check_kanayama<R: Reference>(reference: &R, period: f64, offset: Pose2) {
    let start = reference.sample(0.0).pose.compose(&offset);
    let mut k = Kanayama::new(KanayamaGains::default()).unwrap().with_drive(robot());
    let config = SimConfig::default()
        .with_initial_pose(start)
        .unwrap()
        .with_wheel_model(robot());
    let trace = simulate(&robot(), &mut k, reference, &config).unwrap();
    let m = trace.metrics_from(period / 4.0);
    assert!(
        m.rms_position_error < 0.01,
        "RMS {} from {offset:?}",
        m.rms_position_error
    );
    assert!(
        trace
            .samples()
            .iter()
            .all(|s| s.wheels.max_abs() <= LIMIT * (1.0 + 1e-12))
    );
}

#[test]
fn kanayama_tracks_from_one_metre_off() {
    // 1 m to either side, 1 m behind, 1 m ahead, in the reference's frame.
    for offset in [
        Pose2::new(0.0, 1.0, 0.0),
        Pose2::new(0.0, -1.0, 0.0),
        Pose2::new(-1.0, 0.0, 0.0),
        Pose2::new(1.0, 0.0, 0.0),
    ] {
        check_kanayama(&Circle::paper(), Circle::paper().period(), offset);
        check_kanayama(&Infinity::paper(), Infinity::paper().period(), offset);
    }
}

#[test]
fn costs_are_bit_identical_across_runs() {
    let cost = TrackingCost::new(robot(), &Circle::paper(), &SimConfig::default()).unwrap();
    let g = [17.1237, 58.1017, 71.6045, 28.4260, 0.0, 82.3290];
    let h = [3.0, 1.0, 0.2, 8.0, 0.5, 0.2];
    for gains in [g, h] {
        let a = cost.evaluate(&gains);
        let b = cost.clone().evaluate(&gains);
        assert_eq!(a.to_bits(), b.to_bits());
    }
    let k = KanayamaCost::new(robot(), &Infinity::paper(), &SimConfig::default()).unwrap();
    assert_eq!(
        k.evaluate(&[2.0, 25.0, 10.0]).to_bits(),
        k.evaluate(&[2.0, 25.0, 10.0]).to_bits()
    );
}

#[test]
fn malformed_gains_cost_infinity() {
    let cost = TrackingCost::new(robot(), &Step::default(), &SimConfig::default()).unwrap();
    assert_eq!(cost.evaluate(&[]), f64::INFINITY);
    assert_eq!(cost.evaluate(&[1.0; 7]), f64::INFINITY);
    assert_eq!(cost.evaluate(&[1.0, 1.0, 1.0, f64::NAN, 1.0, 1.0]), f64::INFINITY);
    assert_eq!(cost.evaluate(&[1.0, 1.0, 1.0, 1.0, f64::INFINITY, 1.0]), f64::INFINITY);
    let k = KanayamaCost::new(robot(), &Step::default(), &SimConfig::default()).unwrap();
    assert_eq!(k.evaluate(&[1.0, 1.0]), f64::INFINITY);
    assert_eq!(k.evaluate(&[-1.0, 1.0, 1.0]), f64::INFINITY);
    assert!(k.evaluate(&[1.0, 1.0, 1.0]).is_finite());
}

#[test]
fn kanayama_cost_prefers_tracking_gains() {
    let cost = KanayamaCost::new(robot(), &Circle::paper(), &SimConfig::default()).unwrap();
    let tuned = cost.evaluate(&[2.0, 25.0, 10.0]);
    let open_loop = cost.evaluate(&[0.0, 0.0, 0.0]);
    assert!(tuned < open_loop, "{tuned} vs {open_loop}");
}

fn short_config() -> SimConfig {
    SimConfig::default().with_duration(5.0).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A fixed goal (a set-point step at t = 0) is reached to within d_o + 1 cm.
    #[test]
    fn pid_tracker_reaches_a_fixed_goal(goal in near_pose(), heading in -3.0f64..3.0) {
        prop_assume!(libm::hypot(goal.x, goal.y) > 0.2);
        // A set-point jump at t = 0 from the robot's position to the goal.
        let step = Step::new(0.0, 0.0, 1.0, 30.0).unwrap().with_start(goal.x, goal.y - 1.0).unwrap();
        let mut c = TrackingController::new(TrackingGains::from([2.0, 0.0, 0.0, 6.0, 0.0, 0.0]))
            .unwrap()
            .with_drive(robot());
        let config = SimConfig::default()
            .with_initial_pose(Pose2::new(0.0, 0.0, heading))
            .unwrap()
            .with_wheel_model(robot());
        let trace = simulate(&robot(), &mut c, &step, &config).unwrap();
        let last = trace.last().unwrap();
        let d = last.position_error();
        prop_assert!(d <= c.standoff() + 0.01, "ended {d} m from the goal");
        prop_assert!(trace.samples().iter().all(|s| s.wheels.max_abs() <= LIMIT * (1.0 + 1e-12)));
    }

    /// Any gains in the paper's box give a finite cost or +inf, never NaN, never a panic.
    #[test]
    fn cost_is_never_nan(g in gains6()) {
        let cost = TrackingCost::new(robot(), &Circle::paper(), &short_config()).unwrap();
        let c = cost.evaluate(&g);
        prop_assert!(!c.is_nan() && c >= 0.0, "{c}");
    }

    /// Wild gains of any sign and size: still no NaN, and no NaN in the trace.
    #[test]
    fn wild_gains_never_produce_nan(g in wild_gains6(), start in near_pose()) {
        let config = short_config().with_initial_pose(start).unwrap();
        let cost = TrackingCost::new(robot(), &Infinity::paper(), &config).unwrap();
        prop_assert!(!cost.evaluate(&g).is_nan());
        let mut c = TrackingController::new(TrackingGains::from(g)).unwrap().with_drive(robot());
        let trace = simulate(&robot(), &mut c, &Infinity::paper(), &config).unwrap();
        for s in trace.samples() {
            prop_assert!(s.twist.v.is_finite() && s.twist.omega.is_finite());
            prop_assert!(s.e_d.is_finite() && s.e_theta.is_finite());
        }
    }

    /// The cost function and the recorded trace agree on the ISE. The
    /// scalar reference path runs the same arithmetic as `simulate`; the
    /// SIMD lane kernel behind `evaluate` is checked against it in
    /// `sim::batch::tests` (random gains in [0, 100] are often chaotic, and
    /// there two implementations of `atan2` part in the eighth digit).
    #[test]
    fn cost_matches_trace(g in gains6(), start in near_pose()) {
        let config = short_config().with_initial_pose(start).unwrap();
        let cost = TrackingCost::new(robot(), &Circle::paper(), &config).unwrap();
        let c = cost.evaluate_reference(&g);
        let mut ctrl = TrackingController::new(TrackingGains::from(g)).unwrap();
        let trace = simulate(&robot(), &mut ctrl, &Circle::paper(), &config).unwrap();
        if trace.diverged() {
            prop_assert_eq!(c, f64::INFINITY);
        } else {
            let ise = trace.metrics().ise;
            prop_assert!((c - ise).abs() <= 1e-9 * ise.max(1.0), "{c} vs {ise}");
        }
    }
}

#[test]
fn reset_restores_initial_behaviour() {
    let mut c = pid_tracker();
    let r = Circle::paper().sample(0.0);
    let first = c.command(&Pose2::default(), &r, 0.01);
    for _ in 0..10 {
        c.command(&Pose2::new(0.3, 0.1, 0.2), &r, 0.01);
    }
    c.reset();
    assert_eq!(c.command(&Pose2::default(), &r, 0.01), first);
}
