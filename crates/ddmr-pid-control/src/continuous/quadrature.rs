//! The integrals behind a continuous run's metrics: `∫ e_d²`, `∫ e_theta²`,
//! `∫ |e_d|`, `∫ |e_theta|`, `∫ (t - t0) (|e_d| + |e_theta|)`,
//! `∫ |p - p_r|`, `∫ |p - p_r|²`, `∫ |wrap(theta_r - theta)|` and
//! `∫ wrap(theta_r - theta)²`, each taken over every accepted step by
//! Simpson's rule on the step's dense output (the integrands at the step's
//! two ends and its midpoint).
//!
//! The integrals are not states of the solver: a Runge-Kutta quadrature
//! carries the stages' values, which are only low-order approximations of
//! the solution and are combined with one negative weight in
//! Dormand-Prince's formula, so an integral whose increments lie far below
//! the absolute tolerance can drift, and end below zero. Simpson's weights
//! are positive and its nodes are points of the accurate interpolant, so
//! every integral of a non-negative integrand is non-negative and each RMS
//! error is at least the mean of the same error (Cauchy-Schwarz holds for
//! any positive weights); the rule's error, `h^5` per step, is of the
//! interpolant's own order.

use crate::TrackingMetrics;

/// The number of integrals.
const QUADRATURES: usize = 9;

/// The error signals at a state that the integrals accumulate.
#[derive(Debug, Clone, Copy)]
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

impl Signals {
    /// Whether every signal is finite.
    pub(super) fn is_finite(&self) -> bool {
        self.e_d.is_finite() && self.e_theta.is_finite() && self.rho.is_finite() && self.heading.is_finite()
    }
}

/// The integrands at time `since_start` seconds after the span's start.
#[inline]
fn rates(s: &Signals, since_start: f64) -> [f64; QUADRATURES] {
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

/// The integrals from the span's start up to the last step added.
pub(super) struct Quadrature {
    t0: f64,
    /// The time of the last node and the integrands there.
    t: f64,
    at_t: [f64; QUADRATURES],
    sums: [f64; QUADRATURES],
}

impl Quadrature {
    /// Empty integrals at the span's start `t0`, where the signals are `start`.
    pub(super) fn new(t0: f64, start: &Signals) -> Self {
        Self {
            t0,
            t: t0,
            at_t: rates(start, 0.0),
            sums: [0.0; QUADRATURES],
        }
    }

    /// Adds the step from the last node to `t_end`, with the signals at its
    /// midpoint and at its end.
    #[inline]
    pub(super) fn add_step(&mut self, t_end: f64, mid: &Signals, end: &Signals) {
        let h = t_end - self.t;
        let g_mid = rates(mid, 0.5 * (self.t + t_end) - self.t0);
        let g_end = rates(end, t_end - self.t0);
        let w = h / 6.0;
        for i in 0..QUADRATURES {
            self.sums[i] += w * (self.at_t[i] + 4.0 * g_mid[i] + g_end[i]);
        }
        self.t = t_end;
        self.at_t = g_end;
    }

    /// The run's metrics after `samples - 1` accepted steps.
    pub(super) fn metrics(&self, samples: usize) -> TrackingMetrics {
        let span = self.t - self.t0;
        let q = &self.sums;
        let mean = |i: usize| if span > 0.0 { q[i] / span } else { 0.0 };
        TrackingMetrics {
            ise_distance: q[0],
            ise_heading: q[1],
            ise: q[0] + q[1],
            iae: q[2] + q[3],
            itae: q[4],
            mean_position_error: mean(5),
            rms_position_error: mean(6).sqrt(),
            mean_abs_heading_error: mean(7),
            rms_heading_error: mean(8).sqrt(),
            duration: span,
            samples,
        }
    }
}
