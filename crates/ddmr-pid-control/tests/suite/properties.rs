//! Property tests of the PID and the controllers' invariants.

use crate::strategies;

use core::f64::consts::PI;

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::{
    AntiWindup, Controller, Kanayama, KanayamaGains, Pid, PidGains, ReferenceSample, TrackingController, TrackingGains,
    paper_errors,
};
use proptest::prelude::*;
use strategies::{gains6, pose, wild_gains6};

proptest! {
    #[test]
    fn p_only_is_linear(kp in -100.0f64..100.0, errors in proptest::collection::vec(-10.0f64..10.0, 1..30)) {
        let mut c = Pid::new(PidGains::new(kp, 0.0, 0.0)).unwrap();
        for e in errors {
            prop_assert_eq!(c.update(e, 0.01), kp * e);
        }
    }

    /// The integral of a piecewise-constant error is the sum of ki e dt.
    #[test]
    fn integral_sums_the_error(ki in -10.0f64..10.0, errors in proptest::collection::vec((-5.0f64..5.0, 0.001f64..0.1), 1..50)) {
        let mut c = Pid::new(PidGains::new(0.0, ki, 0.0)).unwrap();
        let mut expected = 0.0;
        let mut out = 0.0;
        for (e, dt) in errors {
            expected += ki * e * dt;
            out = c.update(e, dt);
        }
        prop_assert!((out - expected).abs() <= 1e-9 * (1.0 + expected.abs()));
    }

    /// Output limits always hold, whatever the anti-windup and input.
    #[test]
    fn output_stays_within_limits(
        g in proptest::array::uniform3(-50.0f64..50.0),
        lo in -5.0f64..0.0,
        width in 0.1f64..10.0,
        aw in prop_oneof![Just(AntiWindup::None), Just(AntiWindup::Clamping), (0.1f64..100.0).prop_map(|k| AntiWindup::BackCalculation { tracking_gain: k })],
        errors in proptest::collection::vec(-10.0f64..10.0, 1..50),
    ) {
        let mut c = Pid::new(PidGains::from(g)).unwrap()
            .with_output_limits(lo, lo + width).unwrap()
            .with_anti_windup(aw).unwrap()
            .with_derivative_filter(0.05).unwrap();
        for e in errors {
            let u = c.update(e, 0.01);
            prop_assert!(u >= lo && u <= lo + width, "{u}");
        }
    }

    /// With clamping, the integrator never moves further into saturation
    /// while the output is saturated.
    #[test]
    fn clamping_never_winds_further(ki in 0.1f64..20.0, errors in proptest::collection::vec(-3.0f64..3.0, 1..80)) {
        let mut c = Pid::new(PidGains::new(1.0, ki, 0.0)).unwrap()
            .with_output_limits(-1.0, 1.0).unwrap()
            .with_anti_windup(AntiWindup::Clamping).unwrap();
        for e in errors {
            let before = c.integral();
            let u = c.update(e, 0.01);
            let after = c.integral();
            if u >= 1.0 && e > 0.0 { prop_assert!(after <= before, "{before} -> {after}"); }
            if u <= -1.0 && e < 0.0 { prop_assert!(after >= before, "{before} -> {after}"); }
        }
    }

    /// e_d is the distance minus d_o and e_theta lies in (-pi, pi] and
    /// points the heading at the reference.
    #[test]
    fn paper_errors_geometry(p in pose(), r in pose(), d_o in 0.0f64..0.5) {
        let (ed, et) = paper_errors(&p, &r, d_o);
        prop_assert!((ed - (p.distance(&r) - d_o)).abs() < 1e-12);
        prop_assert!(et > -PI && et <= PI);
        if p.distance(&r) > 1e-6 {
            // Turning the robot by e_theta makes it face the reference.
            let h = p.theta + et;
            let ahead = (r.x - p.x) * libm::cos(h) + (r.y - p.y) * libm::sin(h);
            prop_assert!((ahead - p.distance(&r)).abs() < 1e-9 * (1.0 + p.distance(&r)));
        }
    }

    /// Whatever the gains and poses, the commanded wheel speeds respect the
    /// limit and the twist is finite.
    #[test]
    fn commands_respect_wheel_limit(g in wild_gains6(), limit in 1.0f64..100.0, poses in proptest::collection::vec((pose(), pose()), 1..20)) {
        let drive = DiffDrive::default().with_max_wheel_speed(limit).unwrap();
        let mut c = TrackingController::new(TrackingGains::from(g)).unwrap().with_drive(drive);
        let mut k = Kanayama::new(KanayamaGains::new(g[0].abs(), g[1].abs(), g[2].abs())).unwrap().with_drive(drive);
        for (p, r) in poses {
            let s = ReferenceSample { pose: r, v: g[3].clamp(-5.0, 5.0), omega: g[4].clamp(-5.0, 5.0), accel: 0.0, alpha: 0.0 };
            for tw in [c.command(&p, &s, 0.01), k.command(&p, &s, 0.01)] {
                prop_assert!(tw.v.is_finite() && tw.omega.is_finite());
                prop_assert!(drive.to_wheels(tw).max_abs() <= limit * (1.0 + 1e-12));
            }
        }
    }

    /// The tracking controller is a pure function of its inputs and state.
    #[test]
    fn controller_is_deterministic(g in gains6(), poses in proptest::collection::vec((pose(), pose()), 1..20)) {
        let mut a = TrackingController::new(TrackingGains::from(g)).unwrap();
        let mut b = a;
        for (p, r) in poses {
            prop_assert_eq!(a.step(&p, &r, 0.01), b.step(&p, &r, 0.01));
        }
    }
}

#[test]
fn on_the_reference_point_nothing_is_nan() {
    let mut c = TrackingController::new(TrackingGains::from([10.0, 10.0, 10.0, 10.0, 10.0, 10.0])).unwrap();
    let p = Pose2::new(1.0, 2.0, 0.5);
    for _ in 0..100 {
        let out = c.step(&p, &Pose2::new(1.0, 2.0, -0.5), 0.01);
        assert!(out.twist.v.is_finite() && out.twist.omega.is_finite());
        assert!((out.e_theta + 1.0).abs() < 1e-12);
    }
}
