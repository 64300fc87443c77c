use super::*;
use approx::assert_abs_diff_eq;
use core::f64::consts::{FRAC_PI_2, PI};
use ddmr_kinematics::validate::{Expected, ParamError};

#[test]
fn paper_errors_hand_values() {
    // Robot at origin facing +x, point at (3, 4): d = 5, line of sight atan2(4, 3).
    let (ed, et) = paper_errors(&Pose2::default(), &Pose2::new(3.0, 4.0, 0.0), 0.5);
    assert_abs_diff_eq!(ed, 4.5, epsilon = 1e-15);
    assert_abs_diff_eq!(et, libm::atan2(4f64, 3.0), epsilon = 1e-15);
    // Point straight behind: e_theta = pi (wrapped into (-pi, pi]).
    let (_, et) = paper_errors(&Pose2::new(0.0, 0.0, 0.0), &Pose2::new(-1.0, 0.0, 0.0), 0.0);
    assert_abs_diff_eq!(et, PI, epsilon = 1e-15);
    // Heading near -pi, line of sight near +pi: the wrapped difference is small.
    let (_, et) = paper_errors(&Pose2::new(0.0, 0.0, -PI + 0.1), &Pose2::new(-1.0, 0.05, 0.0), 0.0);
    assert_abs_diff_eq!(et, libm::atan2(0.05f64, -1.0) - PI - 0.1, epsilon = 1e-12);
    assert!(et.abs() < 0.2);
}

#[test]
fn on_the_point_uses_reference_heading() {
    let p = Pose2::new(1.0, 1.0, 0.2);
    let (ed, et) = paper_errors(&p, &Pose2::new(1.0, 1.0, FRAC_PI_2), 0.05);
    assert_abs_diff_eq!(ed, -0.05, epsilon = 1e-15);
    assert_abs_diff_eq!(et, FRAC_PI_2 - 0.2, epsilon = 1e-15);
}

#[test]
fn p_only_controller_outputs_kp_times_errors() {
    let mut c = TrackingController::new(TrackingGains::new([2.0, 0.0, 0.0], [3.0, 0.0, 0.0]))
        .unwrap()
        .with_standoff(0.1)
        .unwrap();
    let out = c.step(&Pose2::default(), &Pose2::new(0.0, 1.0, 0.0), 0.01);
    assert_abs_diff_eq!(out.e_d, 0.9, epsilon = 1e-15);
    assert_abs_diff_eq!(out.e_theta, FRAC_PI_2, epsilon = 1e-15);
    assert_abs_diff_eq!(out.twist.v, 1.8, epsilon = 1e-15);
    assert_abs_diff_eq!(out.twist.omega, 3.0 * FRAC_PI_2, epsilon = 1e-15);
}

#[test]
fn drive_limit_saturates_keeping_curvature() {
    let drive = DiffDrive::default().with_max_wheel_speed(10.0).unwrap();
    let mut c = TrackingController::new(TrackingGains::new([100.0, 0.0, 0.0], [50.0, 0.0, 0.0]))
        .unwrap()
        .with_drive(drive);
    let out = c.step(&Pose2::default(), &Pose2::new(3.0, 1.0, 0.0), 0.01);
    let raw = Twist::new(100.0 * (10f64.sqrt() - 0.05), 50.0 * libm::atan2(1f64, 3.0));
    assert!(drive.to_wheels(out.twist).max_abs() <= 10.0 * (1.0 + 1e-12));
    assert_abs_diff_eq!(out.twist.omega / out.twist.v, raw.omega / raw.v, epsilon = 1e-12);
}

#[test]
fn gains_conversions() {
    let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let g = TrackingGains::from(a);
    assert_eq!(g.linear, [1.0, 2.0, 3.0]);
    assert_eq!(g.angular, [4.0, 5.0, 6.0]);
    assert_eq!(<[f64; 6]>::from(g), a);
    assert_eq!(TrackingGains::try_from(&a[..]).unwrap(), g);
    assert!(matches!(
        TrackingGains::try_from(&a[..5]),
        Err(ControlError::WrongLength {
            expected: 6,
            got: 5,
            ..
        })
    ));
    let c = TrackingController::new(g).unwrap();
    assert_eq!(c.gains(), g);
}

#[test]
fn validation() {
    assert!(matches!(
        TrackingController::new(TrackingGains::new([f64::NAN, 0.0, 0.0], [0.0; 3])),
        Err(ControlError::Param(ParamError {
            name: "kp",
            expected: Expected::Finite,
            ..
        }))
    ));
    let mut c = TrackingController::new(TrackingGains::ZERO).unwrap();
    assert!(matches!(
        c.with_standoff(-0.1),
        Err(ControlError::Param(ParamError {
            name: "standoff",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        c.set_gains(TrackingGains::new([0.0; 3], [0.0, 0.0, f64::INFINITY])),
        Err(ControlError::Param(ParamError {
            name: "kd2",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert_eq!(c.gains(), TrackingGains::ZERO);
    assert!(matches!(
        Kanayama::new(KanayamaGains::new(-1.0, 1.0, 1.0)),
        Err(ControlError::Param(ParamError {
            name: "kx",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        Kanayama::new(KanayamaGains::new(1.0, f64::NAN, 1.0)),
        Err(ControlError::Param(ParamError {
            name: "ky",
            expected: Expected::Finite,
            ..
        }))
    ));
}

#[test]
fn kanayama_on_reference_is_pure_feedforward() {
    let mut k = Kanayama::new(KanayamaGains::default()).unwrap();
    let r = ReferenceSample {
        pose: Pose2::new(1.0, 2.0, 0.3),
        v: 0.4,
        omega: -0.2,
        accel: 0.0,
        alpha: 0.0,
    };
    let tw = k.command(&r.pose, &r, 0.01);
    assert_abs_diff_eq!(tw.v, 0.4, epsilon = 1e-15);
    assert_abs_diff_eq!(tw.omega, -0.2, epsilon = 1e-15);
    // 1 m ahead of the robot (robot frame x): v = v_r + kx.
    let robot = Pose2::new(1.0 - libm::cos(0.3f64), 2.0 - libm::sin(0.3f64), 0.3);
    let tw = k.command(&robot, &r, 0.01);
    assert_abs_diff_eq!(tw.v, 0.4 + 2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(tw.omega, -0.2, epsilon = 1e-12);
}

#[test]
fn huge_gains_never_give_nan() {
    let drive = DiffDrive::default().with_max_wheel_speed(30.0).unwrap();
    let mut c = TrackingController::new(TrackingGains::from([f64::MAX; 6]))
        .unwrap()
        .with_drive(drive);
    for k in 0..5 {
        let out = c.step(&Pose2::default(), &Pose2::new(1e200, -1e200 * f64::from(k), 0.0), 0.01);
        assert!(out.twist.v.is_finite() && out.twist.omega.is_finite(), "{out:?}");
    }
}

#[test]
fn a_wheel_limit_never_reached_leaves_clamping_anti_windup_alone() {
    // The wheel saturation must pass a twist within the limit unchanged: a
    // round trip through the wheel speeds would move it by an ulp, and the
    // clamping anti-windup would see a "saturation" on about half of the
    // steps and undo their integration.
    let gains = TrackingGains::new([2.0, 1.5, 0.0], [6.0, 0.8, 0.1]);
    let make = |drive: DiffDrive| {
        TrackingController::new(gains)
            .and_then(|c| c.with_anti_windup(AntiWindup::Clamping))
            .map(|c| c.with_drive(drive))
            .expect("valid")
    };
    let mut free = make(DiffDrive::default());
    let mut limited = make(DiffDrive::default().with_max_wheel_speed(1e6).expect("valid"));
    let circle = crate::Circle::paper();
    let mut pose = Pose2::new(1.5, -0.3, 0.4);
    for k in 0..500 {
        let r = crate::Reference::sample(&circle, f64::from(k) * 0.01);
        let a = free.step(&pose, &r.pose, 0.01);
        let b = limited.step(&pose, &r.pose, 0.01);
        assert_eq!(a, b, "step {k}");
        pose = ddmr_kinematics::Plant::step(&DiffDrive::default(), &pose, &a.twist, 0.01);
    }
    assert_eq!(free.linear_pid().integral(), limited.linear_pid().integral());
}
