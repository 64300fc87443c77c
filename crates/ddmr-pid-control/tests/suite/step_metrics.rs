//! Step-response and integral metrics against closed forms and against
//! python-control 0.10.2's `step_info` (tests/data/step_metrics.csv, a copy of
//! shared/reference/step_metrics.csv).

use core::f64::consts::PI;

use approx::assert_abs_diff_eq;
use ddmr_pid_control::{ise, itae, step_metrics};

fn first_order(t: f64, tau: f64) -> f64 {
    1.0 - libm::exp(-t / tau)
}

/// Unit step response of omega_n² / (s² + 2 zeta omega_n s + omega_n²).
fn second_order(t: f64, zeta: f64, wn: f64) -> f64 {
    if zeta < 1.0 {
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let k = zeta / (1.0 - zeta * zeta).sqrt();
        1.0 - libm::exp(-zeta * wn * t) * (libm::cos(wd * t) + k * libm::sin(wd * t))
    } else if zeta == 1.0 {
        1.0 - libm::exp(-wn * t) * (1.0 + wn * t)
    } else {
        let r = (zeta * zeta - 1.0).sqrt();
        let (p1, p2) = (wn * (zeta - r), wn * (zeta + r));
        1.0 - (p2 * libm::exp(-p1 * t) - p1 * libm::exp(-p2 * t)) / (p2 - p1)
    }
}

fn grid(dt: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

#[test]
fn first_order_rise_time_is_tau_ln9() {
    for tau in [0.1, 0.5, 2.0] {
        let t = grid(tau / 2000.0, 12.0 * tau);
        let y: Vec<f64> = t.iter().map(|&t| 3.0 * first_order(t, tau)).collect();
        let m = step_metrics(&t, &y, 0.0, 3.0).unwrap();
        assert_abs_diff_eq!(m.rise_time.unwrap(), tau * libm::log(9f64), epsilon = 1e-6 * tau);
        assert_eq!(m.overshoot_percent, 0.0);
        // 2% band: 1 - exp(-t/tau) = 0.98 at t = tau ln 50.
        assert_abs_diff_eq!(m.settling_time.unwrap(), tau * libm::log(50f64), epsilon = 1e-6 * tau);
        assert!(m.steady_state_error < 3.0 * libm::exp(-12.0f64) * 1.001);
    }
}

#[test]
fn second_order_overshoot_closed_form() {
    for zeta in [0.1, 0.3, 0.5, 0.7, 0.9] {
        let wn = 2.0;
        let t = grid(1e-4, 60.0 / (zeta * wn));
        let y: Vec<f64> = t.iter().map(|&t| second_order(t, zeta, wn)).collect();
        let m = step_metrics(&t, &y, 0.0, 1.0).unwrap();
        let expected = 100.0 * libm::exp(-zeta * PI / (1.0 - zeta * zeta).sqrt());
        assert_abs_diff_eq!(m.overshoot_percent, expected, epsilon = 1e-5);
        // Peak at t = pi / omega_d.
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        assert_abs_diff_eq!(m.peak_time, PI / wd, epsilon = 2e-4);
        assert_abs_diff_eq!(m.peak, 1.0 + expected / 100.0, epsilon = 1e-7);
    }
}

#[test]
fn ise_of_known_signals() {
    // ∫_0^{2 pi} sin² = pi; ∫_0^5 (e^{-t})² = (1 - e^{-10}) / 2.
    let dt = 1e-3;
    let t = grid(dt, 2.0 * PI);
    // grid() rounds 2 pi / dt, so integrate up to the grid's end exactly.
    let end = *t.last().unwrap();
    let s: Vec<f64> = t.iter().map(|&t| libm::sin(t)).collect();
    assert_abs_diff_eq!(
        ise(&s, dt).unwrap(),
        end / 2.0 - libm::sin(2.0 * end) / 4.0,
        epsilon = 1e-6
    );
    let t = grid(dt, 5.0);
    let e: Vec<f64> = t.iter().map(|t| libm::exp(-t)).collect();
    assert_abs_diff_eq!(ise(&e, dt).unwrap(), (1.0 - libm::exp(-10.0f64)) / 2.0, epsilon = 1e-6);
    // ITAE of e^{-t} on [0, 5]: 1 - 6 e^{-5}.
    assert_abs_diff_eq!(itae(&e, dt).unwrap(), 1.0 - 6.0 * libm::exp(-5.0f64), epsilon = 1e-6);
}

fn parse(field: &str) -> Option<f64> {
    match field.trim() {
        "nan" | "" => None,
        s => Some(s.parse().expect("number")),
    }
}

#[test]
fn matches_python_control_step_info() {
    let csv = include_str!("../data/step_metrics.csv");
    let mut rows = 0;
    for line in csv.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<Option<f64>> = line.split(',').map(parse).collect();
        let [dt, t_end, fv, tau, zeta, wn, rise, os, settle, peak, peak_time] = f[..] else {
            panic!("bad row {line}");
        };
        let (dt, t_end, fv) = (dt.unwrap(), t_end.unwrap(), fv.unwrap());
        let t = grid(dt, t_end);
        let y: Vec<f64> = match (tau, zeta, wn) {
            (Some(tau), _, _) => t.iter().map(|&t| fv * first_order(t, tau)).collect(),
            (None, Some(z), Some(w)) => t.iter().map(|&t| fv * second_order(t, z, w)).collect(),
            _ => panic!("row has neither tau nor zeta: {line}"),
        };
        let m = step_metrics(&t, &y, 0.0, fv).unwrap();
        // python-control reports sample times; we interpolate: within one dt.
        let tol = dt * (1.0 + 1e-9);
        let r = m.rise_time.expect("reaches 90%");
        assert!((r - rise.unwrap()).abs() <= tol, "rise {r} vs {rise:?} in {line}");
        let s = m.settling_time.expect("settles");
        let expected = settle.unwrap();
        assert!(
            s <= expected + 1e-9 && s >= expected - tol,
            "settling {s} vs {expected} in {line}"
        );
        assert_abs_diff_eq!(m.overshoot_percent, os.unwrap(), epsilon = 1e-6);
        assert_abs_diff_eq!(m.peak, peak.unwrap(), epsilon = 1e-9);
        assert_abs_diff_eq!(m.peak_time, peak_time.unwrap(), epsilon = 1e-9);
        rows += 1;
    }
    assert_eq!(rows, 40);
}

#[test]
fn an_overflowing_step_or_response_is_a_named_error_not_nan() {
    use ddmr_pid_control::{ControlError, step_metrics};
    let t = [0.0, 1.0, 2.0];
    let name = |r: Result<_, ControlError>| match r {
        Err(ControlError::Param(p)) => p.name,
        other => panic!("expected a parameter error, got {other:?}"),
    };
    assert_eq!(name(step_metrics(&t, &[0.0, 1.0, 1.0], -f64::MAX, f64::MAX)), "target");
    assert_eq!(
        name(step_metrics(&t, &[-1e308, -0.6e308, 1e308], -1e308, -0.5e308)),
        "values"
    );
    // Huge but representable steps still give finite metrics.
    let m = step_metrics(&t, &[0.0, 1e308, 1e308], 0.0, 1e308).expect("valid");
    assert!(m.settling_time.is_some_and(f64::is_finite) && m.rise_time.is_some_and(f64::is_finite));
}
