//! Performance metrics: integral criteria (ISE, eq. 23/24; IAE; ITAE), mean
//! and RMS tracking errors, and step-response characteristics.

use ddmr_kinematics::validate::{Expected, ParamError};

use crate::ControlError;
use crate::error::{finite, positive};

fn check_dt(dt: f64) -> Result<(), ControlError> {
    positive("dt", dt, "pass the sample period of the signal in seconds")?;
    Ok(())
}

/// Trapezoidal integral of `f(values[k])` over samples `dt` apart
/// (zero for fewer than two samples).
fn trapezoid(values: &[f64], dt: f64, f: impl Fn(usize, f64) -> f64) -> f64 {
    match values.len() {
        0 | 1 => 0.0,
        n => {
            let inner: f64 = values[1..n - 1].iter().enumerate().map(|(i, &v)| f(i + 1, v)).sum();
            dt * (inner + 0.5 * (f(0, values[0]) + f(n - 1, values[n - 1])))
        }
    }
}

/// Integral of the squared error `∫ e(t)² dt` (paper eq. 23) of samples
/// taken every `dt` seconds, by the trapezoidal rule.
///
/// # Errors
/// [`ControlError::Param`] naming `dt`.
pub fn ise(values: &[f64], dt: f64) -> Result<f64, ControlError> {
    check_dt(dt)?;
    Ok(trapezoid(values, dt, |_, v| v * v))
}

/// Integral of the absolute error `∫ |e(t)| dt` (trapezoidal rule).
///
/// # Errors
/// [`ControlError::Param`] naming `dt`.
pub fn iae(values: &[f64], dt: f64) -> Result<f64, ControlError> {
    check_dt(dt)?;
    Ok(trapezoid(values, dt, |_, v| v.abs()))
}

/// Integral of time-weighted absolute error `∫ t |e(t)| dt`, with `t`
/// measured from the first sample (trapezoidal rule).
///
/// # Errors
/// [`ControlError::Param`] naming `dt`.
pub fn itae(values: &[f64], dt: f64) -> Result<f64, ControlError> {
    check_dt(dt)?;
    Ok(trapezoid(values, dt, |k, v| k as f64 * dt * v.abs()))
}

/// Summary of a tracking run (the quantities of the paper's tables IV, V
/// and VII, and more).
///
/// The integral criteria use the paper's error signals `e_d` (eq. 14) and
/// `e_theta` (eq. 16); the mean and RMS errors use the Euclidean distance to
/// the reference point (position error) and the wrapped difference of the
/// reference's and the robot's headings, `theta_r - theta` (heading error).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackingMetrics {
    /// `∫ e_d² dt`.
    pub ise_distance: f64,
    /// `∫ e_theta² dt`.
    pub ise_heading: f64,
    /// The paper's cost, eq. 24: `ise_distance + ise_heading`.
    pub ise: f64,
    /// `∫ |e_d| dt + ∫ |e_theta| dt`.
    pub iae: f64,
    /// `∫ t (|e_d| + |e_theta|) dt`, `t` from the window's start.
    pub itae: f64,
    /// Mean distance from the robot to the reference point, metres.
    pub mean_position_error: f64,
    /// RMS of that distance, metres.
    pub rms_position_error: f64,
    /// Mean of `|theta_r - theta|`, radians.
    pub mean_abs_heading_error: f64,
    /// RMS of `theta_r - theta`, radians.
    pub rms_heading_error: f64,
    /// Length of the window, seconds.
    pub duration: f64,
    /// Number of samples in the window.
    pub samples: usize,
}

/// Per-sample error signals that [`TrackingMetrics::from_signals`] summarises.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ErrorSample {
    /// Distance error `e_d` (eq. 14).
    pub e_d: f64,
    /// Heading error `e_theta` (eq. 16).
    pub e_theta: f64,
    /// Distance to the reference point.
    pub position_error: f64,
    /// `theta_r - theta`, wrapped.
    pub heading_error: f64,
}

impl TrackingMetrics {
    /// Metrics of error samples taken every `dt` seconds (trapezoidal
    /// integrals, arithmetic means over samples).
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `dt`.
    pub fn from_signals(samples: &[ErrorSample], dt: f64) -> Result<Self, ControlError> {
        check_dt(dt)?;
        let n = samples.len();
        if n == 0 {
            return Ok(Self::default());
        }
        let mut m = Self {
            samples: n,
            duration: (n - 1) as f64 * dt,
            ..Self::default()
        };
        for (k, s) in samples.iter().enumerate() {
            let w = if n > 1 && (k == 0 || k == n - 1) { 0.5 } else { 1.0 };
            let abs = s.e_d.abs() + s.e_theta.abs();
            m.ise_distance += w * s.e_d * s.e_d;
            m.ise_heading += w * s.e_theta * s.e_theta;
            m.iae += w * abs;
            m.itae += w * k as f64 * dt * abs;
            m.mean_position_error += s.position_error;
            m.rms_position_error += s.position_error * s.position_error;
            m.mean_abs_heading_error += s.heading_error.abs();
            m.rms_heading_error += s.heading_error * s.heading_error;
        }
        let scale = if n > 1 { dt } else { 0.0 };
        m.ise_distance *= scale;
        m.ise_heading *= scale;
        m.iae *= scale;
        m.itae *= scale;
        m.ise = m.ise_distance + m.ise_heading;
        let nf = n as f64;
        m.mean_position_error /= nf;
        m.rms_position_error = (m.rms_position_error / nf).sqrt();
        m.mean_abs_heading_error /= nf;
        m.rms_heading_error = (m.rms_heading_error / nf).sqrt();
        Ok(m)
    }
}

/// Step-response characteristics, in the conventions of MATLAB's and
/// python-control's `stepinfo` (but interpolating between samples).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepMetrics {
    /// Time from first reaching 10% to first reaching 90% of the step,
    /// seconds; `None` if the response never reaches 90%.
    pub rise_time: Option<f64>,
    /// Peak overshoot beyond the target in percent of the step size (zero
    /// when the response never passes the target).
    pub overshoot_percent: f64,
    /// Time from the first sample until the response last enters the ±2%
    /// band around the target and stays there; `None` if the last sample is
    /// outside the band.
    pub settling_time: Option<f64>,
    /// `|target - last value|`, in the signal's units.
    pub steady_state_error: f64,
    /// The sample farthest in the step's direction, in the signal's units.
    pub peak: f64,
    /// Its time, relative to the first sample.
    pub peak_time: f64,
}

/// The 2% settling band of [`step_metrics`].
pub const SETTLING_BAND: f64 = 0.02;

/// Characteristics of a sampled step response from `initial` to `target`.
///
/// The response is normalised to `(y - initial) / (target - initial)`, so
/// steps downwards work the same. Crossing times (10% and 90% for the rise
/// time, the band edge for the settling time) are interpolated linearly
/// between samples; peak and overshoot use the samples themselves.
/// Times are relative to `times[0]`.
///
/// # Errors
/// [`ControlError::LengthMismatch`], [`ControlError::TooShort`] (fewer than
/// two samples), [`ControlError::Param`] (a time, value, `initial` or
/// `target` that is not finite, a step `target - initial` that overflows,
/// or a value whose normalised response `(y - initial) / (target -
/// initial)` does), [`ControlError::NotIncreasing`],
/// [`ControlError::ZeroStep`].
pub fn step_metrics(times: &[f64], values: &[f64], initial: f64, target: f64) -> Result<StepMetrics, ControlError> {
    if times.len() != values.len() {
        return Err(ControlError::LengthMismatch {
            first: "times",
            first_len: times.len(),
            second: "values",
            second_len: values.len(),
        });
    }
    if times.len() < 2 {
        return Err(ControlError::TooShort {
            name: "step response",
            min: 2,
            got: times.len(),
        });
    }
    finite("initial", initial)?;
    finite("target", target)?;
    if target == initial {
        return Err(ControlError::ZeroStep { target });
    }
    for (i, (&t, &y)) in times.iter().zip(values).enumerate() {
        finite("times", t)?;
        finite("values", y)?;
        if i > 0 && t <= times[i - 1] {
            return Err(ControlError::NotIncreasing { index: i, value: t });
        }
    }
    let span = target - initial;
    if !span.is_finite() {
        return Err(ControlError::Param(ParamError::new(
            "target",
            target,
            Expected::AtMost {
                max: initial + f64::MAX,
            },
            "the step target - initial overflows: give initial and target on a physical scale",
        )));
    }
    let norm = |y: f64| (y - initial) / span;
    if let Some(&y) = values.iter().find(|&&y| !norm(y).is_finite()) {
        return Err(ControlError::Param(ParamError::new(
            "values",
            y,
            Expected::Finite,
            "a value's distance from initial, relative to the step, overflows: give the response on the step's scale",
        )));
    }
    let t0 = times[0];
    let crossing = |level: f64| -> Option<f64> {
        let k = values.iter().position(|&y| norm(y) >= level)?;
        if k == 0 {
            return Some(times[0]);
        }
        let (a, b) = (norm(values[k - 1]), norm(values[k]));
        let lambda = (level - a) / (b - a);
        Some(times[k - 1] + lambda * (times[k] - times[k - 1]))
    };
    let rise_time = match (crossing(0.1), crossing(0.9)) {
        (Some(lo), Some(hi)) => Some(hi - lo),
        _ => None,
    };
    let (peak_index, peak_norm) =
        values
            .iter()
            .map(|&y| norm(y))
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |best, (i, v)| if v > best.1 { (i, v) } else { best },
            );
    let outside = |y: f64| (norm(y) - 1.0).abs() > SETTLING_BAND;
    let settling_time = match values.iter().rposition(|&y| outside(y)) {
        None => Some(0.0),
        Some(k) if k + 1 == values.len() => None,
        Some(k) => {
            let (a, b) = (norm(values[k]), norm(values[k + 1]));
            let edge = if a > 1.0 {
                1.0 + SETTLING_BAND
            } else {
                1.0 - SETTLING_BAND
            };
            let lambda = ((edge - a) / (b - a)).clamp(0.0, 1.0);
            Some(times[k] + lambda * (times[k + 1] - times[k]) - t0)
        }
    };
    let last = values[values.len() - 1];
    Ok(StepMetrics {
        rise_time,
        overshoot_percent: ((peak_norm - 1.0) * 100.0).max(0.0),
        settling_time,
        steady_state_error: (target - last).abs(),
        peak: values[peak_index],
        peak_time: times[peak_index] - t0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ddmr_kinematics::validate::{Expected, ParamError};

    #[test]
    fn integrals_of_known_signals() {
        // e(t) = t on [0, 1]: ISE 1/3, IAE 1/2, ITAE 1/3.
        let dt = 1e-4;
        let v: Vec<f64> = (0..=10_000).map(|k| f64::from(k) * dt).collect();
        assert_abs_diff_eq!(ise(&v, dt).unwrap(), 1.0 / 3.0, epsilon = 1e-8);
        assert_abs_diff_eq!(iae(&v, dt).unwrap(), 0.5, epsilon = 1e-12);
        assert_abs_diff_eq!(itae(&v, dt).unwrap(), 1.0 / 3.0, epsilon = 1e-8);
        // Trapezoid is exact for a linear |e|: IAE of a constant.
        assert_abs_diff_eq!(iae(&[2.0, -2.0, 2.0], 0.5).unwrap(), 2.0, epsilon = 1e-15);
        assert_eq!(ise(&[3.0], 0.1).unwrap(), 0.0);
        assert!(matches!(
            ise(&v, 0.0),
            Err(ControlError::Param(ParamError {
                name: "dt",
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            iae(&v, f64::NAN),
            Err(ControlError::Param(ParamError {
                name: "dt",
                expected: Expected::Finite,
                ..
            }))
        ));
    }

    #[test]
    fn tracking_metrics_of_constant_errors() {
        let s = ErrorSample {
            e_d: 0.5,
            e_theta: -0.1,
            position_error: 0.55,
            heading_error: -0.2,
        };
        let m = TrackingMetrics::from_signals(&[s; 101], 0.01).unwrap();
        assert_abs_diff_eq!(m.duration, 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(m.ise_distance, 0.25, epsilon = 1e-12);
        assert_abs_diff_eq!(m.ise_heading, 0.01, epsilon = 1e-12);
        assert_abs_diff_eq!(m.ise, 0.26, epsilon = 1e-12);
        assert_abs_diff_eq!(m.iae, 0.6, epsilon = 1e-12);
        assert_abs_diff_eq!(m.itae, 0.3, epsilon = 1e-12);
        assert_abs_diff_eq!(m.mean_position_error, 0.55, epsilon = 1e-12);
        assert_abs_diff_eq!(m.rms_position_error, 0.55, epsilon = 1e-12);
        assert_abs_diff_eq!(m.mean_abs_heading_error, 0.2, epsilon = 1e-12);
        assert_abs_diff_eq!(m.rms_heading_error, 0.2, epsilon = 1e-12);
    }

    #[test]
    fn step_metrics_validation() {
        let t = [0.0, 1.0, 2.0];
        let y = [0.0, 0.5, 1.0];
        assert!(matches!(
            step_metrics(&t, &y[..2], 0.0, 1.0),
            Err(ControlError::LengthMismatch { .. })
        ));
        assert!(matches!(
            step_metrics(&t[..1], &y[..1], 0.0, 1.0),
            Err(ControlError::TooShort { .. })
        ));
        assert!(matches!(
            step_metrics(&t, &y, 1.0, 1.0),
            Err(ControlError::ZeroStep { .. })
        ));
        assert!(matches!(
            step_metrics(&[0.0, 1.0, 1.0], &y, 0.0, 1.0),
            Err(ControlError::NotIncreasing { index: 2, .. })
        ));
        assert!(matches!(
            step_metrics(&t, &[0.0, f64::NAN, 1.0], 0.0, 1.0),
            Err(ControlError::Param(ParamError {
                name: "values",
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            step_metrics(&t, &y, 0.0, f64::INFINITY),
            Err(ControlError::Param(ParamError {
                name: "target",
                expected: Expected::Finite,
                ..
            }))
        ));
    }

    #[test]
    fn step_metrics_of_a_ramp() {
        // y = t on [0, 2] toward 1, then stays at 1: 10% at 0.1, 90% at 0.9.
        let t: Vec<f64> = (0..=300).map(|k| f64::from(k) * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|&t| t.min(1.0)).collect();
        let m = step_metrics(&t, &y, 0.0, 1.0).unwrap();
        assert_abs_diff_eq!(m.rise_time.unwrap(), 0.8, epsilon = 1e-9);
        assert_eq!(m.overshoot_percent, 0.0);
        assert_abs_diff_eq!(m.settling_time.unwrap(), 0.98, epsilon = 1e-9);
        assert_eq!(m.steady_state_error, 0.0);
        // Downward step mirrored: same times.
        let y2: Vec<f64> = y.iter().map(|v| 3.0 - 2.0 * v).collect();
        let m2 = step_metrics(&t, &y2, 3.0, 1.0).unwrap();
        assert_abs_diff_eq!(m2.rise_time.unwrap(), 0.8, epsilon = 1e-9);
        assert_abs_diff_eq!(m2.settling_time.unwrap(), 0.98, epsilon = 1e-9);
        // Never reaching 90%, never settling.
        let y3: Vec<f64> = t.iter().map(|&t| 0.5 * t.min(1.0)).collect();
        let m3 = step_metrics(&t, &y3, 0.0, 1.0).unwrap();
        assert_eq!(m3.rise_time, None);
        assert_eq!(m3.settling_time, None);
        assert_abs_diff_eq!(m3.steady_state_error, 0.5, epsilon = 1e-15);
    }
}
