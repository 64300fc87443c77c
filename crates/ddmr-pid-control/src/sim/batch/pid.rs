//! One PID loop in lanes, the lane form of [`Pid`]'s update.

use super::is_nan;
use crate::lanes::{Lanes, wrap_angle};
use crate::{AntiWindup, Pid};

/// One PID loop in lanes: the template's options, per-lane gains and state;
/// the same update as [`Pid`]'s (derivative on the error).
pub(super) struct PidLanes<L: Lanes> {
    kp: L,
    ki: L,
    kd: L,
    out_min: L,
    out_max: L,
    /// Whether the output limits are finite (else clamping is the identity).
    limited: bool,
    anti_windup: AntiWindup,
    /// `dt / (T_f + dt)`, or `None` without a derivative filter.
    filter: Option<L>,
    angle: bool,
    integral: L,
    prev: L,
    has_prev: L::Mask,
    /// Every lane of `has_prev` is set (so its select can be skipped).
    all_have_prev: bool,
    derivative: L,
    last_output: L,
    last_unsaturated: L,
    last_increment: L,
    last_factor: L,
}

impl<L: Lanes> PidLanes<L> {
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    pub(super) fn new(template: &Pid, [kp, ki, kd]: [L; 3], dt: f64) -> Self {
        let (lo, hi) = template.output_limits();
        let tf = template.filter_time_constant();
        Self {
            kp,
            ki,
            kd,
            out_min: L::splat(lo),
            out_max: L::splat(hi),
            limited: lo > f64::NEG_INFINITY || hi < f64::INFINITY,
            anti_windup: template.anti_windup(),
            filter: (tf > 0.0).then(|| L::splat(dt / (tf + dt))),
            angle: template.angle_input(),
            integral: L::splat(0.0),
            prev: L::splat(0.0),
            has_prev: L::mask(false),
            all_have_prev: false,
            derivative: L::splat(0.0),
            last_output: L::splat(0.0),
            last_unsaturated: L::splat(0.0),
            last_increment: L::splat(0.0),
            last_factor: L::splat(0.0),
        }
    }

    /// One update, as `Pid::update`. Value for value the same as
    /// [`PidLanes::update_general`]; this path only skips the selects that
    /// cannot change anything when every lane's error is finite and nothing
    /// overflows.
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    pub(super) fn update(&mut self, error: L, dt: f64, inv_dt: L) -> L {
        if L::any(L::not(error.finite())) || !matches!(self.anti_windup, AntiWindup::None) {
            return self.update_general(error, dt, inv_dt);
        }
        let zero = L::splat(0.0);
        let p = self.kp * error;
        let diff = error - self.prev;
        let diff = if self.angle { wrap_angle(diff) } else { diff };
        let raw = diff * inv_dt;
        let filtered = match self.filter {
            Some(a) => self.derivative + a * (raw - self.derivative),
            None => raw,
        };
        let mut derivative = if self.all_have_prev {
            filtered
        } else {
            L::select(self.has_prev, filtered, zero)
        };
        let d = self.kd * derivative;
        let increment = self.ki * error * L::splat(dt);
        let mut integral = self.integral + increment;
        let unsaturated = p + integral + d;
        let mut out = if self.limited {
            unsaturated.clamp(self.out_min, self.out_max)
        } else {
            unsaturated
        };
        // A finite unsaturated sum means a finite integral and derivative
        // term (an infinite or NaN part cannot add up to a finite sum), so
        // one test decides whether the general reset below can act.
        if L::any(L::not(unsaturated.finite())) {
            let out_nan = is_nan(out);
            let reset = L::or(out_nan, L::or(L::not(integral.finite()), L::not(derivative.finite())));
            integral = L::select(reset, zero, integral);
            derivative = L::select(reset, zero, derivative);
            out = L::select(out_nan, zero, out).clamp(L::splat(-f64::MAX), L::splat(f64::MAX));
        }
        self.integral = integral;
        self.derivative = derivative;
        self.prev = error;
        self.has_prev = L::mask(true);
        self.all_have_prev = true;
        // `last_unsaturated` and `last_increment` are read by the clamping
        // anti-windup only, never on this path (no anti-windup): not kept.
        self.last_output = out;
        out
    }

    /// One update for any input and anti-windup scheme (per-lane selects).
    /// Rare in tuning (a non-finite error, or an anti-windup scheme), so
    /// kept out of line: the dispatched kernels call its baseline build,
    /// which gives the same bits.
    #[inline(never)]
    fn update_general(&mut self, error: L, dt: f64, inv_dt: L) -> L {
        let valid = error.finite();
        let zero = L::splat(0.0);
        let p = self.kp * error;
        let diff = error - self.prev;
        let diff = if self.angle { wrap_angle(diff) } else { diff };
        let raw = diff * inv_dt;
        let filtered = match self.filter {
            Some(a) => self.derivative + a * (raw - self.derivative),
            None => raw,
        };
        let mut derivative = L::select(self.has_prev, filtered, zero);
        let d = self.kd * derivative;
        let increment = self.ki * error * L::splat(dt);
        let candidate = self.integral + increment;
        let unsaturated = p + candidate + d;
        let mut out = unsaturated.clamp(self.out_min, self.out_max);
        let mut last_increment = increment;
        let mut integral = match self.anti_windup {
            AntiWindup::Clamping => {
                let hold = L::and(L::not(out.eq(unsaturated)), ((unsaturated - out) * increment).gt(zero));
                let held = (p + self.integral + d).clamp(self.out_min, self.out_max);
                out = L::select(hold, held, out);
                last_increment = L::select(hold, zero, increment);
                L::select(hold, self.integral, candidate)
            }
            AntiWindup::BackCalculation { tracking_gain } => {
                let factor = L::splat((tracking_gain * dt).min(1.0));
                self.last_factor = L::select(valid, factor, self.last_factor);
                candidate + factor * (out - unsaturated)
            }
            // `None`, and any scheme added later, integrate plainly.
            _ => candidate,
        };
        let out_nan = is_nan(out);
        let bad = L::or(out_nan, L::or(L::not(integral.finite()), L::not(derivative.finite())));
        integral = L::select(bad, zero, integral);
        derivative = L::select(bad, zero, derivative);
        out = L::select(out_nan, zero, out);
        out = out.clamp(L::splat(-f64::MAX), L::splat(f64::MAX));
        // A non-finite error leaves the state as it was (as `Pid` does).
        self.integral = L::select(valid, integral, self.integral);
        self.derivative = L::select(valid, derivative, self.derivative);
        self.prev = L::select(valid, error, self.prev);
        self.has_prev = L::or(self.has_prev, valid);
        self.all_have_prev = !L::any(L::not(self.has_prev));
        self.last_unsaturated = L::select(valid, unsaturated, self.last_unsaturated);
        self.last_increment = L::select(valid, last_increment, self.last_increment);
        self.last_output = L::select(valid, out, self.last_output);
        self.last_output
    }

    /// [`Pid::track_applied`].
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    pub(super) fn track_applied(&mut self, applied: L) {
        let act = L::and(applied.finite(), L::not(applied.eq(self.last_output)));
        match self.anti_windup {
            AntiWindup::Clamping => {
                let undo = L::and(
                    act,
                    ((self.last_unsaturated - applied) * self.last_increment).gt(L::splat(0.0)),
                );
                self.integral = L::select(undo, self.integral - self.last_increment, self.integral);
                self.last_increment = L::select(undo, L::splat(0.0), self.last_increment);
            }
            AntiWindup::BackCalculation { .. } => {
                let corrected = self.integral + self.last_factor * (applied - self.last_output);
                self.integral = L::select(act, corrected, self.integral);
            }
            _ => {}
        }
    }
}
