//! The integrals behind a continuous run's metrics, carried as the last
//! states of every closed loop: `∫ e_d²`, `∫ e_theta²` (under the error
//! control, so the ISE is exact to the solver's tolerance), then `∫ |e_d|`,
//! `∫ |e_theta|`, `∫ (t - t0) (|e_d| + |e_theta|)`, `∫ |p - p_r|`,
//! `∫ |p - p_r|²`, `∫ |wrap(theta_r - theta)|` and `∫ wrap(theta_r - theta)²`.

use crate::TrackingMetrics;

/// The number of integrals.
pub(super) const QUADRATURES: usize = 9;

/// How many of the integrals, from the first, enter the error control.
pub(super) const CONTROLLED: usize = 2;

/// The error signals at a state that the integrals accumulate.
pub(super) struct Signals {
    /// The distance error `e_d`.
    pub(super) e_d: f64,
    /// The heading error `e_theta`.
    pub(super) e_theta: f64,
    /// The distance to the reference point.
    pub(super) rho: f64,
    /// `wrap(theta_r - theta)`.
    pub(super) heading: f64,
}

/// The integrands at time `since_start` seconds after the span's start.
#[inline]
pub(super) fn rates(s: &Signals, since_start: f64) -> [f64; QUADRATURES] {
    [
        s.e_d * s.e_d,
        s.e_theta * s.e_theta,
        s.e_d.abs(),
        s.e_theta.abs(),
        since_start * (s.e_d.abs() + s.e_theta.abs()),
        s.rho,
        s.rho * s.rho,
        s.heading.abs(),
        s.heading * s.heading,
    ]
}

/// The metrics of a run from its integrals `q` at time `t` (the span
/// starting at `t0`) after `samples - 1` accepted steps.
pub(super) fn metrics(q: &[f64], t0: f64, t: f64, samples: usize) -> TrackingMetrics {
    let span = t - t0;
    // Every integrand here is non-negative, but one of Dormand-Prince's
    // weights is negative (b5 = -2187/6784), so an integral outside the
    // error control whose integrand spikes within a step can end below
    // zero, which would make an RMS error NaN. Such a value is zero to the
    // solver's accuracy.
    let y = |i: usize| q.get(i).copied().unwrap_or(0.0).max(0.0);
    let mean = |i: usize| if span > 0.0 { y(i) / span } else { 0.0 };
    TrackingMetrics {
        ise_distance: y(0),
        ise_heading: y(1),
        ise: y(0) + y(1),
        iae: y(2) + y(3),
        itae: y(4),
        mean_position_error: mean(5),
        rms_position_error: mean(6).sqrt(),
        mean_abs_heading_error: mean(7),
        rms_heading_error: mean(8).sqrt(),
        duration: span,
        samples,
    }
}
