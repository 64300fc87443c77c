use super::*;
use crate::{Circle, Step, TrackingController, TrackingGains};
use approx::assert_abs_diff_eq;
use ddmr_kinematics::validate::{Expected, ParamError};

#[test]
fn span_counts_steps() {
    let c = SimConfig::default();
    assert_eq!(c.span(&Circle::paper()).unwrap(), (0.0, 6283));
    assert_eq!(c.span(&crate::Infinity::paper()).unwrap(), (0.0, 5000));
    let c = c.with_duration(1.0).unwrap().with_start_time(2.0).unwrap();
    assert_eq!(c.span(&Circle::paper()).unwrap(), (2.0, 100));
}

#[test]
fn config_validation() {
    let c = SimConfig::default();
    assert!(matches!(
        c.with_dt(0.0),
        Err(ControlError::Param(ParamError {
            name: "dt",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        c.with_dt(-0.01),
        Err(ControlError::Param(ParamError {
            name: "dt",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        c.with_dt(f64::NAN),
        Err(ControlError::Param(ParamError {
            name: "dt",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        c.with_duration(0.0),
        Err(ControlError::Param(ParamError {
            name: "duration",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        c.with_start_time(f64::INFINITY),
        Err(ControlError::Param(ParamError {
            name: "start_time",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        c.with_initial_pose(Pose2 {
            x: 0.0,
            y: f64::NAN,
            theta: 0.0
        }),
        Err(ControlError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        c.with_standoff(-1.0),
        Err(ControlError::Param(ParamError {
            name: "standoff",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        c.with_divergence_distance(0.0),
        Err(ControlError::Param(ParamError {
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        c.with_dt(1e-12).unwrap().span(&Circle::paper()),
        Err(ControlError::TooManySteps { .. })
    ));
    struct Endless;
    impl Reference for Endless {
        fn sample(&self, _t: f64) -> ReferenceSample {
            ReferenceSample::default()
        }
    }
    assert!(matches!(c.span(&Endless), Err(ControlError::NoDuration)));
}

#[test]
fn cost_equals_trace_ise() {
    let robot = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let gains = TrackingGains::from([3.0, 0.5, 0.1, 8.0, 0.1, 0.2]);
    let config = SimConfig::default()
        .with_initial_pose(Pose2::new(1.8, -0.3, 0.5))
        .unwrap();
    let cost = TrackingCost::new(robot, &Circle::paper(), &config).unwrap();
    let mut ctrl = TrackingController::new(gains).unwrap();
    let trace = simulate(&robot, &mut ctrl, &Circle::paper(), &config).unwrap();
    let c = cost.evaluate(&gains.to_array());
    assert_abs_diff_eq!(c, trace.metrics().ise, epsilon = 1e-9 * c.max(1.0));
    assert_eq!(trace.samples().len(), 6284);
}

#[test]
fn divergence_costs_infinity() {
    // A negative distance gain drives the robot away from the point.
    let robot = DiffDrive::default();
    let config = SimConfig::default().with_divergence_distance(5.0).unwrap();
    let step = Step::default();
    let cost = TrackingCost::new(robot, &step, &config).unwrap();
    assert_eq!(cost.evaluate(&[-50.0, 0.0, 0.0, 0.0, 0.0, 0.0]), f64::INFINITY);
    let mut ctrl = TrackingController::new(TrackingGains::from([-50.0, 0.0, 0.0, 0.0, 0.0, 0.0])).unwrap();
    let trace = simulate(&robot, &mut ctrl, &step, &config).unwrap();
    assert!(trace.diverged());
    assert!(trace.samples().len() < 1001);
}

#[test]
fn simulation_takes_standoff_and_wheels_from_controller_and_plant() {
    // A tuning cost with a 0.2 m template and a simulation of the same
    // controller on the default configuration measure the same ISE: the
    // simulation reads the stand-off from the controller, not from a
    // configuration default the user would have to repeat.
    let robot = DiffDrive::default().with_max_wheel_speed(15.0).unwrap();
    let gains = TrackingGains::from([3.0, 0.5, 0.1, 8.0, 0.1, 0.2]);
    let template = TrackingController::new(TrackingGains::ZERO)
        .unwrap()
        .with_standoff(0.2)
        .unwrap();
    let config = SimConfig::default();
    let cost = TrackingCost::new(robot, &Circle::paper(), &config)
        .unwrap()
        .with_template(template);
    let mut ctrl = template;
    ctrl.set_gains(gains).unwrap();
    let trace = simulate(&robot, &mut ctrl, &Circle::paper(), &config).unwrap();
    let c = cost.evaluate(&gains.to_array());
    assert_abs_diff_eq!(c, trace.metrics().ise, epsilon = 1e-9 * c.max(1.0));
    for s in trace.samples() {
        let d = s.pose.distance(&s.reference.pose);
        assert_abs_diff_eq!(s.e_d, d - 0.2, epsilon = 1e-12);
        // The plant's 15 rad/s limit, which the paper's default robot lacks.
        assert!(s.wheels.max_abs() <= 15.0 + 1e-9, "{:?}", s.wheels);
    }
    // The robot starts off the circle: the commanded wheels saturate.
    assert!(trace.samples().iter().any(|s| s.wheels.max_abs() > 15.0 - 1e-9));

    // An explicit override wins over the controller and the plant.
    let wide = DiffDrive::default();
    let config = SimConfig::default().with_standoff(0.0).unwrap().with_wheel_model(wide);
    let mut ctrl = template;
    ctrl.set_gains(gains).unwrap();
    let trace = simulate(&robot, &mut ctrl, &Circle::paper(), &config).unwrap();
    let s = &trace.samples()[0];
    assert_abs_diff_eq!(s.e_d, s.pose.distance(&s.reference.pose), epsilon = 1e-12);
    assert!(trace.samples().iter().any(|s| s.wheels.max_abs() > 15.0 + 1.0));

    // A controller that states no stand-off is recorded with the default.
    assert_eq!(
        crate::Kanayama::new(crate::KanayamaGains::default())
            .unwrap()
            .error_standoff(),
        None
    );
    assert_eq!(ctrl.error_standoff(), Some(0.2));
}
