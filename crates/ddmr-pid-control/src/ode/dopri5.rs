//! The Dormand-Prince 5(4) stepper, its dense output and the adaptive
//! loop with switch location (see the module overview for the sources).

use ddmr_kinematics::validate;

use super::{Mode, OdeOptions, OdeSystem, ulp};
use crate::ControlError;

// The Butcher tableau of DOPRI5 (Dormand and Prince 1980; Hairer, Norsett
// and Wanner, table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// The 5th-order weights (also the last stage's row: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// The 5th- minus the 4th-order weights: the local error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// The continuous extension of order 4 (Hairer, Norsett and Wanner,
// section II.6, the dense output of DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// After this many consecutive steps that each end at a located switch,
/// the state slides along the switch (chattering): the solver stops
/// locating switches, and steps across the kink under error control, until
/// a step ends without a sign change (Simulink likewise stops locating
/// after `MaxConsecutiveZCs` crossings).
pub const MAX_CONSECUTIVE_SWITCHES: usize = 8;

/// The solution over one accepted step, `[t_start, t_end]`, as a
/// 4th-order polynomial ([`Dense::at`]).
///
/// It holds the step's stages and builds the polynomial's coefficients
/// where it is evaluated (the closed loop reads only the step's end, so
/// most steps never need them).
#[derive(Debug, Clone, Copy)]
pub struct Dense<const N: usize> {
    t0: f64,
    h: f64,
    t1: f64,
    /// The state at the start.
    y0: [f64; N],
    /// The 5th-order solution at `t0 + h` (the polynomial's end).
    y5: [f64; N],
    /// The state carried on at `t1`: `y5`, or the polynomial at `t1` when
    /// a step is cut at a switch without being redone.
    y1: [f64; N],
    /// The seven stages' slopes (`k[6]` at `(t0 + h, y5)`).
    k: [[f64; N]; 7],
}

impl<const N: usize> Dense<N> {
    const ZERO: Self = Self {
        t0: 0.0,
        h: 0.0,
        t1: 0.0,
        y0: [0.0; N],
        y5: [0.0; N],
        y1: [0.0; N],
        k: [[0.0; N]; 7],
    };

    /// Where the step starts, seconds.
    #[must_use]
    pub fn t_start(&self) -> f64 {
        self.t0
    }

    /// Where the step ends, seconds (the located switch, if the step was
    /// cut at one).
    #[must_use]
    pub fn t_end(&self) -> f64 {
        self.t1
    }

    /// The state at [`Dense::t_end`], as the solver carries it on (not
    /// interpolated).
    #[must_use]
    pub fn end_state(&self) -> &[f64; N] {
        &self.y1
    }

    /// The interpolated state at `t` (meant for `t` within the step; the
    /// polynomial is evaluated wherever asked).
    #[must_use]
    pub fn at(&self, t: f64) -> [f64; N] {
        self.at_fraction((t - self.t0) / self.h)
    }

    fn at_fraction(&self, s: f64) -> [f64; N] {
        self.head_at_fraction(s)
    }

    /// The first `K` components of the interpolated state at `t` (`K` at
    /// most `N`; beyond `N` they are zero), each the same value as
    /// [`Dense::at`]'s: for a caller that reads only the leading states
    /// (a closed loop's pose), without interpolating the others.
    #[must_use]
    pub fn head_at<const K: usize>(&self, t: f64) -> [f64; K] {
        self.head_at_fraction((t - self.t0) / self.h)
    }

    fn head_at_fraction<const K: usize>(&self, s: f64) -> [f64; K] {
        let s1 = 1.0 - s;
        let (y, y5, h) = (&self.y0, &self.y5, self.h);
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let mut out = [0.0; K];
        for (i, o) in out.iter_mut().enumerate().take(N) {
            // Hairer's coefficients r1..r5 of the continuous extension.
            let r2 = y5[i] - y[i];
            let r3 = h * k1[i] - r2;
            let r4 = r2 - h * k7[i] - r3;
            let r5 = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            *o = y[i] + s * (r2 + s1 * (r3 + s * (r4 + s1 * r5)));
        }
        out
    }
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeReport<const N: usize> {
    /// The last time reached, seconds (the end, unless the observer stopped
    /// the run).
    pub t: f64,
    /// The state there.
    pub y: [f64; N],
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
    /// Switches located (steps cut at a sign change of
    /// [`OdeSystem::switching`]).
    pub switches: usize,
    /// Whether the observer stopped the run before the end.
    pub stopped: bool,
}

/// The adaptive Dormand-Prince 5(4) solver.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dopri5 {
    options: OdeOptions,
}

/// Whether every component is finite (a fold without early exit, which
/// the compiler vectorises).
fn all_finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().fold(true, |ok, v| ok & v.is_finite())
}

impl Dopri5 {
    /// A solver with `options`.
    #[must_use]
    pub fn new(options: OdeOptions) -> Self {
        Self { options }
    }

    /// The solver's options.
    #[must_use]
    pub fn options(&self) -> &OdeOptions {
        &self.options
    }

    /// One attempted step of `h` from `(t, y)` with slope `k1`, written
    /// into `d` (its 5th-order solution, stages and end `t + h`); returns
    /// the normalised error.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn attempt<S: OdeSystem<N> + ?Sized, const N: usize>(
        &self,
        sys: &S,
        t: f64,
        y: &[f64; N],
        k1: &[f64; N],
        h: f64,
        m: Mode,
        d: &mut Dense<N>,
    ) -> f64 {
        // Plain indexed loops: the compiler unrolls and vectorises them
        // (array::from_fn over a slice of stages it did not). The inner
        // stages' states are formed only where the right-hand side reads
        // them (the others stay zero); the solution is formed in full.
        let read = sys.rhs_states().min(N);
        d.t0 = t;
        d.h = h;
        d.t1 = t + h;
        d.y0 = *y;
        d.k[0] = *k1;
        let mut z = [0.0; N];
        for i in 0..read {
            z[i] = y[i] + h * (A21 * k1[i]);
        }
        d.k[1] = sys.rhs(t + C2 * h, &z, m);
        let k2 = &d.k[1];
        for i in 0..read {
            z[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        d.k[2] = sys.rhs(t + C3 * h, &z, m);
        let [_, k2, k3, ..] = &d.k;
        for i in 0..read {
            z[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        d.k[3] = sys.rhs(t + C4 * h, &z, m);
        let [_, k2, k3, k4, ..] = &d.k;
        for i in 0..read {
            z[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        d.k[4] = sys.rhs(t + C5 * h, &z, m);
        let [_, k2, k3, k4, k5, ..] = &d.k;
        for i in 0..read {
            z[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        d.k[5] = sys.rhs(t + h, &z, m);
        let [_, _, k3, k4, k5, k6, _] = &d.k;
        for i in 0..N {
            d.y5[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
        }
        d.k[6] = sys.rhs_kept(t + h, &d.y5, m);
        d.y1 = d.y5;
        let (y5, [_, _, k3, k4, k5, k6, k7]) = (&d.y5, &d.k);
        // ode45's norm: the largest error relative to max(|y|, |y_new|,
        // abs_tol / rel_tol), compared with rel_tol.
        let threshold = self.options.abs_tol / self.options.rel_tol;
        let mut err: f64 = 0.0;
        for i in 0..sys.controlled_states().min(N) {
            let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let scale = if sys.is_absolute(i) {
                threshold
            } else {
                y[i].abs().max(y5[i].abs()).max(threshold)
            };
            err = err.max((e / scale).abs());
        }
        if !(err.is_finite() && all_finite(y5) && all_finite(k7)) {
            err = f64::INFINITY;
        }
        err
    }

    /// Integrates `sys` from `(t0, y0)` to `t_end`, calling `observer` with
    /// every accepted step's dense output; the run stops after a step for
    /// which the observer returns `false`.
    ///
    /// Each step holds the system's [`Mode`] ([`OdeSystem::mode`] at the
    /// step's start), so every stage sees the same smooth right-hand side.
    /// When [`OdeSystem::switching`] changes sign over an accepted step,
    /// the switch is located on the step's (one-mode, accurate)
    /// interpolant, the step is redone to end there, and the next step
    /// starts in the mode just past it.
    ///
    /// # Errors
    /// [`ControlError::Param`] for non-finite times or states or
    /// `t_end <= t0`; [`ControlError::StepSizeUnderflow`] where the
    /// tolerances cannot be met; [`ControlError::TooManyOdeSteps`] beyond
    /// the step cap.
    pub fn integrate<S, F, const N: usize>(
        &self,
        sys: &S,
        t0: f64,
        y0: [f64; N],
        t_end: f64,
        mut observer: F,
    ) -> Result<OdeReport<N>, ControlError>
    where
        S: OdeSystem<N> + ?Sized,
        F: FnMut(&Dense<N>) -> bool,
    {
        validate::finite("t0", t0)?;
        validate::finite("t_end", t_end)?;
        let span = validate::positive("t_end - t0", t_end - t0, "integrate forward: pass t_end > t0")?;
        if let Some(bad) = y0.iter().copied().find(|v| !v.is_finite()) {
            validate::finite("initial state", bad)?;
        }
        let o = &self.options;
        let h_max = o.max_step_for(span).min(span);
        let mut t = t0;
        let mut y = y0;
        let mut mode = sys.mode(t, &y);
        let mut f = sys.rhs_kept(t, &y, mode);
        let mut report = OdeReport {
            t,
            y,
            accepted: 0,
            rejected: 0,
            evaluations: 1,
            switches: 0,
            stopped: false,
        };
        let mut h = match o.initial_step {
            Some(h0) => h0.min(h_max),
            None => initial_step(sys, o, &y, &f, h_max),
        };
        let mut g = sys.switching(t, &y);
        let mut chatter = 0usize;
        // Two step buffers: the accepted step, and its redo to end at a
        // switch (which becomes the step if it meets the tolerance).
        let mut buffers = [Dense::ZERO; 2];
        loop {
            let h_min = 16.0 * ulp(t);
            h = h.min(h_max).max(h_min);
            let mut last = false;
            if 1.1 * h >= t_end - t {
                h = t_end - t;
                last = true;
            }
            let mut no_failure = true;
            let mut cur = 0;
            let err = loop {
                if report.accepted + report.rejected >= o.max_steps {
                    return Err(ControlError::TooManyOdeSteps { steps: o.max_steps, t });
                }
                let err = self.attempt(sys, t, &y, &f, h, mode, &mut buffers[cur]);
                report.evaluations += 6;
                if err <= o.rel_tol {
                    break err;
                }
                report.rejected += 1;
                if h <= h_min {
                    return Err(ControlError::StepSizeUnderflow { t, step: h });
                }
                let shrink = if !no_failure {
                    0.5
                } else if err.is_finite() {
                    (0.8 * fifth_root(o.rel_tol / err)).max(0.1)
                } else {
                    0.1
                };
                no_failure = false;
                h = (h * shrink).max(h_min);
                last = false;
            };
            if last {
                buffers[cur].t1 = t_end;
            }
            let mut f_new = buffers[cur].k[6];
            let mut g_new = sys.switching(buffers[cur].t1, &buffers[cur].y1);
            let mut new_mode = None;
            let crossed = matches!((g, g_new), (Some(ga), Some(gb)) if (ga < 0.0) != (gb < 0.0));
            if let (Some(ga), Some(gb)) = (g, g_new)
                && (ga < 0.0) != (gb < 0.0)
                && chatter < MAX_CONSECUTIVE_SWITCHES
                && let Some((s_at, s_past, g_past)) = self.locate(sys, &buffers[cur], ga, gb, t, h)
                && s_at < 1.0
            {
                // Redo the step (same mode) to end at the switch; the next
                // one starts in the mode where the step's own interpolant is
                // past the switch (read before the step is redone: the
                // redone step may end a rounding error short of it).
                new_mode = Some(sys.mode(t + s_past * h, &buffers[cur].at_fraction(s_past)));
                let cut = s_at * h;
                let other = 1 - cur;
                let redo_err = self.attempt(sys, t, &y, &f, cut, mode, &mut buffers[other]);
                report.evaluations += 6;
                let end = t + cut;
                if redo_err <= o.rel_tol {
                    cur = other;
                    f_new = buffers[cur].k[6];
                } else {
                    let dense = &mut buffers[cur];
                    dense.t1 = end;
                    dense.y1 = dense.at(end);
                    f_new = sys.rhs_kept(end, &dense.y1, mode);
                    report.evaluations += 1;
                }
                g_new = Some(g_past);
                report.switches += 1;
                last = false;
            }
            chatter = match (new_mode.is_some(), crossed) {
                (true, _) => chatter + 1,
                (false, true) => chatter,
                (false, false) => 0,
            };
            report.accepted += 1;
            let dense = &buffers[cur];
            let go_on = observer(dense);
            t = dense.t1;
            y = dense.y1;
            // The mode changes only where the switching function changes
            // sign: at a located switch, or at a step's very end.
            if let Some(m) = new_mode.or_else(|| crossed.then(|| sys.mode(t, &y)))
                && m != mode
            {
                mode = m;
                f_new = sys.rhs_kept(t, &y, mode);
                report.evaluations += 1;
            }
            f = f_new;
            g = g_new;
            report.t = t;
            report.y = y;
            if !go_on {
                report.stopped = true;
                return Ok(report);
            }
            if last || t >= t_end {
                return Ok(report);
            }
            if no_failure {
                // ode45: grow by at most 5x.
                let temp = 1.25 * fifth_root(err / o.rel_tol);
                h = if temp > 0.2 { h / temp } else { 5.0 * h };
            }
        }
    }

    /// The bracket of the switching function's sign change as fractions
    /// of the step (Illinois method on the dense output): the near end
    /// (where the step is cut), the far end (where the new mode is read)
    /// and the function's value there; `None` if the switching function
    /// stops being defined.
    fn locate<S: OdeSystem<N> + ?Sized, const N: usize>(
        &self,
        sys: &S,
        dense: &Dense<N>,
        ga: f64,
        gb: f64,
        t: f64,
        h: f64,
    ) -> Option<(f64, f64, f64)> {
        let tol = self.options.switch_tolerance(t, h) / h;
        let (mut a, mut b, mut fa, mut fb) = (0.0, 1.0, ga, gb);
        let mut side = 0i8;
        for _ in 0..200 {
            if b - a <= tol {
                break;
            }
            let mut s = b - fb * (b - a) / (fb - fa);
            if !(s > a && s < b) {
                s = 0.5 * (a + b);
            }
            let fs = sys.switching(t + s * h, &dense.at_fraction(s))?;
            if (fs < 0.0) == (fb < 0.0) {
                b = s;
                fb = fs;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                a = s;
                fa = fs;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
        }
        let floor = 16.0 * ulp(t) / h;
        Some((
            a.max(floor),
            b.max(floor),
            sys.switching(t + b * h, &dense.at_fraction(b))?,
        ))
    }
}

/// ode45's first step: from the initial slope, at most `h_max`.
fn initial_step<const N: usize, S: OdeSystem<N> + ?Sized>(
    sys: &S,
    o: &OdeOptions,
    y: &[f64; N],
    f: &[f64; N],
    h_max: f64,
) -> f64 {
    let threshold = o.abs_tol / o.rel_tol;
    let mut rh: f64 = 0.0;
    for i in 0..N {
        let scale = if sys.is_absolute(i) {
            threshold
        } else {
            y[i].abs().max(threshold)
        };
        rh = rh.max((f[i] / scale).abs());
    }
    let rh = rh / (0.8 * fifth_root(o.rel_tol));
    if h_max * rh > 1.0 { 1.0 / rh } else { h_max }
}

/// `x^(1/5)` for the step-size rules, as `exp(ln(x) / 5)`: `libm::pow`
/// takes about 100 ns and this about 40, once per step, and a step-size
/// factor needs no last-bit accuracy. 0 gives 0 and infinity infinity, as
/// `pow` does.
#[inline]
fn fifth_root(x: f64) -> f64 {
    libm::exp(0.2 * libm::log(x))
}
