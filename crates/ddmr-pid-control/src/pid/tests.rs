use super::*;
use approx::assert_abs_diff_eq;
use ddmr_kinematics::validate::{Expected, ParamError};

fn pid(kp: f64, ki: f64, kd: f64) -> Pid {
    Pid::new(PidGains::new(kp, ki, kd)).unwrap()
}

#[test]
fn p_only_is_kp_times_error() {
    let mut c = pid(3.5, 0.0, 0.0);
    for e in [-2.0, 0.0, 0.1, 7.0] {
        assert_eq!(c.update(e, 0.01), 3.5 * e);
    }
}

#[test]
fn integral_of_constant_error() {
    // ki * e * T after T seconds: 0.7 * 1.5 * 2.0 = 2.1
    let mut c = pid(0.0, 0.7, 0.0);
    let dt = 0.001;
    let mut out = 0.0;
    for _ in 0..2000 {
        out = c.update(1.5, dt);
    }
    assert_abs_diff_eq!(out, 2.1, epsilon = 1e-9);
}

#[test]
fn derivative_of_ramp() {
    // e = 0.3 t: derivative term kd * 0.3 after the first sample.
    let mut c = pid(0.0, 0.0, 4.0);
    let dt = 0.02;
    assert_eq!(c.update(0.0, dt), 0.0); // no kick on the first sample
    for k in 1..50 {
        let out = c.update(0.3 * f64::from(k) * dt, dt);
        assert_abs_diff_eq!(out, 4.0 * 0.3, epsilon = 1e-9);
    }
}

#[test]
fn filtered_derivative_approaches_slope_as_first_order_lag() {
    // With T_f = 0.1 s the filtered derivative of a ramp of slope 1 follows
    // 1 - (T_f / (T_f + dt))^k, which tends to 1.
    let tf = 0.1;
    let dt = 0.01;
    let mut c = pid(0.0, 0.0, 1.0).with_derivative_filter(tf).unwrap();
    c.update(0.0, dt);
    let a = tf / (tf + dt);
    for k in 1..200 {
        let out = c.update(f64::from(k) * dt, dt);
        assert_abs_diff_eq!(out, 1.0 - a.powi(k), epsilon = 1e-9);
    }
}

#[test]
fn derivative_on_measurement_ignores_setpoint_jump() {
    let mut on_err = pid(0.0, 0.0, 1.0);
    let mut on_meas = pid(0.0, 0.0, 1.0).with_derivative_on(DerivativeOn::Measurement);
    on_err.update_measured(0.0, 0.0, 0.1);
    on_meas.update_measured(0.0, 0.0, 0.1);
    // Set-point jumps from 0 to 1, measurement stays 0.
    assert_abs_diff_eq!(on_err.update_measured(1.0, 0.0, 0.1), 10.0, epsilon = 1e-12);
    assert_eq!(on_meas.update_measured(1.0, 0.0, 0.1), 0.0);
    // Measurement ramps by 0.05 per step: both see -0.5.
    assert_abs_diff_eq!(on_meas.update_measured(1.0, 0.05, 0.1), -0.5, epsilon = 1e-12);
}

#[test]
fn angle_input_wraps_the_difference() {
    let mut c = pid(0.0, 0.0, 1.0).with_angle_input(true);
    let dt = 0.01;
    c.update(core::f64::consts::PI - 0.001, dt);
    // Crossing +pi to -pi + 0.001 is a change of +0.002 rad, not -2 pi.
    let out = c.update(-core::f64::consts::PI + 0.001, dt);
    assert_abs_diff_eq!(out, 0.002 / dt, epsilon = 1e-9);
}

/// Drives a saturated loop for 2 s with error +1, then 0.5 s with error -1.
fn windup_run(aw: AntiWindup) -> (f64, f64, Vec<f64>) {
    let mut c = pid(1.0, 5.0, 0.0)
        .with_output_limits(-2.0, 2.0)
        .unwrap()
        .with_anti_windup(aw)
        .unwrap();
    let dt = 0.01;
    let mut mid = 0.0;
    for k in 0..200 {
        c.update(1.0, dt);
        if k == 99 {
            mid = c.integral();
        }
    }
    let end = c.integral();
    let after: Vec<f64> = (0..50).map(|_| c.update(-1.0, dt)).collect();
    (mid, end, after)
}

#[test]
fn clamping_stops_integrator_while_saturated() {
    let (mid, end, after) = windup_run(AntiWindup::Clamping);
    // The output saturates once kp*1 + I >= 2, i.e. I = 1; it then stays there.
    assert_abs_diff_eq!(mid, end, epsilon = 1e-12);
    assert!(end <= 1.0 + 0.05 + 1e-12, "{end}");
    // Recovery: with I near 1, an error of -1 gives about 0 at once.
    assert!(after[0] < 0.1, "{}", after[0]);
    // Without anti-windup the integrator reaches ki*T = 10 and the output stays pinned.
    let (_, end_none, after_none) = windup_run(AntiWindup::None);
    assert_abs_diff_eq!(end_none, 10.0, epsilon = 1e-9);
    assert_eq!(after_none[49], 2.0);
}

#[test]
fn back_calculation_settles_at_the_limit_and_recovers() {
    let (mid, end, after) = windup_run(AntiWindup::BackCalculation { tracking_gain: 20.0 });
    // Discrete equilibrium of I += ki e dt + kb dt (u_sat - u) with u = kp e + I + ki e dt:
    // 0.05 + 0.2 (2 - 1 - I - 0.05) = 0 -> I = 1.2 (the continuous-time value is 1.25).
    assert_abs_diff_eq!(end, 1.2, epsilon = 1e-6);
    assert_abs_diff_eq!(mid, end, epsilon = 1e-4);
    assert!(after[0] < 0.5, "{}", after[0]);
}

#[test]
fn external_saturation_feeds_anti_windup() {
    // No internal limits; the actuator caps the output at 1.
    let run = |aw: AntiWindup| {
        let mut c = pid(0.5, 2.0, 0.0).with_anti_windup(aw).unwrap();
        for _ in 0..300 {
            let u = c.update(1.0, 0.01);
            c.track_applied(u.min(1.0));
        }
        c.integral()
    };
    // Without anti-windup: ki e T = 6. Clamping holds once 0.5 + I > 1.
    assert_abs_diff_eq!(run(AntiWindup::None), 6.0, epsilon = 1e-9);
    let held = run(AntiWindup::Clamping);
    assert!((0.48..=0.5 + 1e-12).contains(&held), "{held}");
    // Back-calculation equilibrium: 0.02 + 0.1 (1 - 0.5 - I - 0.02) = 0 -> I = 0.68.
    assert_abs_diff_eq!(
        run(AntiWindup::BackCalculation { tracking_gain: 10.0 }),
        0.68,
        epsilon = 1e-6
    );
}

#[test]
fn output_limits_hold() {
    let mut c = pid(100.0, 0.0, 0.0).with_output_limits(-1.0, 3.0).unwrap();
    assert_eq!(c.update(1.0, 0.01), 3.0);
    assert_eq!(c.update(-1.0, 0.01), -1.0);
}

#[test]
fn reset_clears_state() {
    let mut c = pid(1.0, 1.0, 1.0);
    c.update(1.0, 0.1);
    c.update(2.0, 0.1);
    c.reset();
    assert_eq!(c.integral(), 0.0);
    assert_eq!(c.last_output(), 0.0);
    // First update after reset: no derivative kick.
    assert_abs_diff_eq!(c.update(1.0, 0.1), 1.0 + 0.1, epsilon = 1e-12);
}

#[test]
fn bad_inputs_leave_state_alone() {
    let mut c = pid(1.0, 1.0, 1.0);
    let first = c.update(1.0, 0.1);
    assert_eq!(c.update(f64::NAN, 0.1), first);
    assert_eq!(c.update(1.0, 0.0), first);
    assert_eq!(c.update(1.0, -0.1), first);
    assert_eq!(c.update(1.0, f64::NAN), first);
    assert_eq!(c.update(f64::INFINITY, 0.1), first);
    assert!(matches!(
        c.try_update(1.0, 0.0),
        Err(ControlError::Param(ParamError {
            name: "dt",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        c.try_update(1.0, f64::NAN),
        Err(ControlError::Param(ParamError {
            name: "dt",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        c.try_update(f64::NAN, 0.1),
        Err(ControlError::Param(ParamError {
            name: "error",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert_eq!(c.integral(), 0.1);
}

#[test]
fn overflowing_gains_never_give_nan() {
    let mut c = pid(f64::MAX, f64::MAX, f64::MAX);
    for e in [1e300, -1e300, 1e300, 0.0] {
        let out = c.update(e, 0.01);
        assert!(!out.is_nan());
    }
}

#[test]
fn configuration_is_validated() {
    assert!(matches!(
        Pid::new(PidGains::new(f64::NAN, 0.0, 0.0)),
        Err(ControlError::Param(ParamError {
            name: "kp",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        Pid::new(PidGains::new(0.0, f64::INFINITY, 0.0)),
        Err(ControlError::Param(ParamError {
            name: "ki",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        Pid::new(PidGains::new(0.0, 0.0, f64::NEG_INFINITY)),
        Err(ControlError::Param(ParamError {
            name: "kd",
            expected: Expected::Finite,
            ..
        }))
    ));
    let c = pid(1.0, 0.0, 0.0);
    assert!(matches!(
        c.with_output_limits(1.0, 1.0),
        Err(ControlError::EmptyRange { .. })
    ));
    assert!(matches!(
        c.with_output_limits(2.0, 1.0),
        Err(ControlError::EmptyRange { .. })
    ));
    assert!(matches!(
        c.with_output_limits(f64::NAN, 1.0),
        Err(ControlError::EmptyRange { .. })
    ));
    assert!(c.with_output_limits(f64::NEG_INFINITY, 0.0).is_ok());
    assert!(matches!(
        c.with_derivative_filter(-0.1),
        Err(ControlError::Param(ParamError {
            name: "filter_time_constant",
            expected: Expected::NonNegative,
            ..
        }))
    ));
    assert!(matches!(
        c.with_derivative_filter(f64::NAN),
        Err(ControlError::Param(ParamError {
            name: "filter_time_constant",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        c.with_anti_windup(AntiWindup::BackCalculation { tracking_gain: 0.0 }),
        Err(ControlError::Param(ParamError {
            name: "tracking_gain",
            expected: Expected::Positive,
            ..
        }))
    ));
    let mut c2 = c;
    assert!(c2.set_gains(PidGains::new(1.0, f64::NAN, 0.0)).is_err());
    assert_eq!(c2.gains(), PidGains::new(1.0, 0.0, 0.0));
}

#[test]
fn gains_array_round_trip() {
    let g = PidGains::from([1.0, 2.0, 3.0]);
    assert_eq!(g, PidGains::new(1.0, 2.0, 3.0));
    assert_eq!(<[f64; 3]>::from(g), [1.0, 2.0, 3.0]);
}
