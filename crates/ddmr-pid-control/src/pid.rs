//! A discrete PID controller with the options practitioners expect.

use ddmr_kinematics::normalize_angle;

use crate::ControlError;
use crate::error::{finite, non_negative, positive};

/// Proportional, integral and derivative gains of one PID loop.
///
/// Any finite value is accepted by [`Pid::new`] (negative gains make a
/// reverse-acting loop); NaN or infinite gains are rejected there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PidGains {
    /// Proportional gain k_p.
    pub kp: f64,
    /// Integral gain k_i (per second).
    pub ki: f64,
    /// Derivative gain k_d (seconds).
    pub kd: f64,
}

impl PidGains {
    /// Gains from their three values.
    #[must_use]
    pub const fn new(kp: f64, ki: f64, kd: f64) -> Self {
        Self { kp, ki, kd }
    }

    /// Checks that every gain is finite.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `kp`, `ki` or `kd`.
    pub fn validate(&self) -> Result<(), ControlError> {
        finite("kp", self.kp)?;
        finite("ki", self.ki)?;
        finite("kd", self.kd)?;
        Ok(())
    }
}

impl From<[f64; 3]> for PidGains {
    /// `[kp, ki, kd]`.
    fn from([kp, ki, kd]: [f64; 3]) -> Self {
        Self { kp, ki, kd }
    }
}

impl From<PidGains> for [f64; 3] {
    fn from(g: PidGains) -> Self {
        [g.kp, g.ki, g.kd]
    }
}

/// How the integrator is kept from winding up while the output is saturated
/// by [`Pid::with_output_limits`]. Without output limits every choice
/// behaves like [`AntiWindup::None`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum AntiWindup {
    /// The integrator always integrates (the textbook PID of paper eq. 15/17).
    #[default]
    None,
    /// Conditional integration: while the output is saturated, an error that
    /// would drive it further into saturation is not integrated.
    Clamping,
    /// Back-calculation (Astrom and Hagglund): the integrator is fed
    /// `tracking_gain * (u_saturated - u_unsaturated)` in addition to
    /// `ki * e`, so it settles where the output just meets the limit.
    /// `tracking_gain` is in 1/s; a common choice is `1/T_i = ki/kp`. The
    /// correction per step is capped at the full difference (factor
    /// `min(tracking_gain * dt, 1)`), so large gains cannot overshoot.
    BackCalculation {
        /// Tracking gain k_b in 1/s, finite and positive.
        tracking_gain: f64,
    },
}

/// Which signal the derivative term differentiates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum DerivativeOn {
    /// The error `e = setpoint - measurement` (paper eq. 15/17).
    #[default]
    Error,
    /// Minus the measurement: identical to the error's derivative for a
    /// constant set-point, but without the "derivative kick" when the
    /// set-point jumps. Only [`Pid::update_measured`] can tell the two
    /// apart; [`Pid::update`] has no measurement and uses the error.
    Measurement,
}

/// A discrete-time PID controller
/// `u = kp e + ki ∫e dt + kd de/dt`, evaluated once per sample.
///
/// Discretisation (sample period `dt`, passed to every update):
/// - the integral accumulates `ki * e * dt` (backward rectangle), so a
///   constant error `e` held for `n` samples gives `ki * e * n * dt`;
/// - the derivative is the backward difference `(x_k - x_{k-1}) / dt`,
///   optionally low-pass filtered by `T_f dx_f/dt + x_f = dx/dt`
///   (backward Euler: `x_f += dt / (T_f + dt) * (raw - x_f)`); the first
///   sample after construction or [`Pid::reset`] has no previous value, so
///   its derivative is zero (no kick at start-up);
/// - with [`Pid::with_angle_input`] the differences are wrapped into
///   (-pi, pi], so an angle error crossing ±pi does not spike the derivative.
///
/// The output is clamped to the output limits (none by default). A
/// non-finite error or a `dt` that is not finite and positive leaves the
/// state untouched and returns the previous output ([`Pid::try_update`]
/// reports it as an error instead); an output that overflows is clamped to
/// ±`f64::MAX`, and NaN never leaves the controller.
///
/// ```
/// use ddmr::pid_control::{AntiWindup, Pid, PidGains};
/// # fn main() -> Result<(), ddmr::pid_control::ControlError> {
/// let mut pid = Pid::new(PidGains::new(2.0, 1.0, 0.0))?
///     .with_output_limits(-1.0, 1.0)?
///     .with_anti_windup(AntiWindup::Clamping)?;
/// assert_eq!(pid.update(0.25, 0.01), 0.5 + 1.0 * 0.25 * 0.01);
/// assert_eq!(pid.update(10.0, 0.01), 1.0); // saturated
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    gains: PidGains,
    out_min: f64,
    out_max: f64,
    anti_windup: AntiWindup,
    derivative_on: DerivativeOn,
    filter_time_constant: f64,
    angle_input: bool,
    // State.
    integral: f64,
    prev: f64,
    has_prev: bool,
    derivative: f64,
    last_output: f64,
    last_unsaturated: f64,
    last_increment: f64,
    last_factor: f64,
}

impl Pid {
    /// A PID with the given gains, no output limits, no anti-windup,
    /// derivative on error and no derivative filter.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming the first NaN or infinite gain.
    pub fn new(gains: PidGains) -> Result<Self, ControlError> {
        gains.validate()?;
        Ok(Self {
            gains,
            out_min: f64::NEG_INFINITY,
            out_max: f64::INFINITY,
            anti_windup: AntiWindup::None,
            derivative_on: DerivativeOn::Error,
            filter_time_constant: 0.0,
            angle_input: false,
            integral: 0.0,
            prev: 0.0,
            has_prev: false,
            derivative: 0.0,
            last_output: 0.0,
            last_unsaturated: 0.0,
            last_increment: 0.0,
            last_factor: 0.0,
        })
    }

    /// Clamps the output into `[low, high]`. Infinite bounds are allowed
    /// (one-sided limits); `low` must be strictly below `high`.
    ///
    /// # Errors
    /// [`ControlError::EmptyRange`] when `low >= high` or either is NaN.
    pub fn with_output_limits(mut self, low: f64, high: f64) -> Result<Self, ControlError> {
        // `!(low < high)` also catches NaN.
        if low.partial_cmp(&high) != Some(core::cmp::Ordering::Less) {
            return Err(ControlError::EmptyRange {
                name: "output limits",
                low,
                high,
            });
        }
        self.out_min = low;
        self.out_max = high;
        Ok(self)
    }

    /// Chooses the anti-windup scheme (default [`AntiWindup::None`]).
    ///
    /// # Errors
    /// For [`AntiWindup::BackCalculation`], a `tracking_gain` that is not
    /// finite and positive ([`ControlError::Param`] naming `tracking_gain`).
    pub fn with_anti_windup(mut self, anti_windup: AntiWindup) -> Result<Self, ControlError> {
        if let AntiWindup::BackCalculation { tracking_gain } = anti_windup {
            positive(
                "tracking_gain",
                tracking_gain,
                "pass the back-calculation gain in 1/s, e.g. ki / kp",
            )?;
        }
        self.anti_windup = anti_windup;
        Ok(self)
    }

    /// Chooses what the derivative term differentiates (default [`DerivativeOn::Error`]).
    #[must_use]
    pub fn with_derivative_on(mut self, on: DerivativeOn) -> Self {
        self.derivative_on = on;
        self
    }

    /// Low-pass filters the derivative with time constant `time_constant`
    /// seconds; `0` (the default) disables the filter.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming
    /// `filter_time_constant`.
    pub fn with_derivative_filter(mut self, time_constant: f64) -> Result<Self, ControlError> {
        self.filter_time_constant = non_negative(
            "filter_time_constant",
            time_constant,
            "pass the derivative filter's time constant in seconds, or 0 for no filter",
        )?;
        Ok(self)
    }

    /// Treats the input as an angle: the differences used by the derivative
    /// (and, in [`Pid::update_measured`], the error itself) are wrapped into
    /// (-pi, pi].
    #[must_use]
    pub fn with_angle_input(mut self, angle: bool) -> Self {
        self.angle_input = angle;
        self
    }

    /// Replaces the gains, keeping the state (bumpless only if the integral
    /// term suits the new gains; call [`Pid::reset`] otherwise).
    ///
    /// # Errors
    /// [`ControlError::Param`] naming the first NaN or infinite gain.
    pub fn set_gains(&mut self, gains: PidGains) -> Result<(), ControlError> {
        gains.validate()?;
        self.gains = gains;
        Ok(())
    }

    /// The gains.
    #[must_use]
    pub fn gains(&self) -> PidGains {
        self.gains
    }

    /// The output limits `(low, high)`; infinite when unset.
    #[must_use]
    pub fn output_limits(&self) -> (f64, f64) {
        (self.out_min, self.out_max)
    }

    /// The anti-windup scheme.
    #[must_use]
    pub fn anti_windup(&self) -> AntiWindup {
        self.anti_windup
    }

    /// The derivative filter's time constant in seconds (0: no filter).
    #[must_use]
    pub fn filter_time_constant(&self) -> f64 {
        self.filter_time_constant
    }

    /// Whether the input is treated as an angle ([`Pid::with_angle_input`]).
    #[must_use]
    pub fn angle_input(&self) -> bool {
        self.angle_input
    }

    /// What the derivative term differentiates.
    #[must_use]
    pub fn derivative_on(&self) -> DerivativeOn {
        self.derivative_on
    }

    /// The integral term's current contribution to the output (`ki ∫e dt`,
    /// plus any back-calculation correction).
    #[must_use]
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The output of the last successful update (zero after a reset).
    #[must_use]
    pub fn last_output(&self) -> f64 {
        self.last_output
    }

    /// Clears the integrator, the derivative filter and the previous sample.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.prev = 0.0;
        self.has_prev = false;
        self.derivative = 0.0;
        self.last_output = 0.0;
        self.last_unsaturated = 0.0;
        self.last_increment = 0.0;
        self.last_factor = 0.0;
    }

    /// Tells the PID that the actuator applied `applied` instead of the last
    /// output, because of a limit outside the PID (for example the wheel
    /// saturation after the [`TrackingController`](crate::TrackingController)).
    /// The anti-windup scheme then treats the external limit like its own
    /// output limits: [`AntiWindup::Clamping`] takes back the last
    /// integration if it pushed further into the limit,
    /// [`AntiWindup::BackCalculation`] feeds back the extra difference.
    /// Without anti-windup, or for a non-finite `applied`, nothing happens.
    #[inline]
    pub fn track_applied(&mut self, applied: f64) {
        if !applied.is_finite() || applied == self.last_output {
            return;
        }
        match self.anti_windup {
            AntiWindup::None => {}
            AntiWindup::Clamping => {
                if (self.last_unsaturated - applied) * self.last_increment > 0.0 {
                    self.integral -= self.last_increment;
                    self.last_increment = 0.0;
                }
            }
            AntiWindup::BackCalculation { .. } => {
                self.integral += self.last_factor * (applied - self.last_output);
            }
        }
    }

    /// One controller update with error `error` after `dt` seconds; the
    /// derivative acts on the error.
    #[inline]
    pub fn update(&mut self, error: f64, dt: f64) -> f64 {
        self.step(error, error, dt)
    }

    /// [`Pid::update`] that reports a bad input instead of ignoring it.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `error` or `dt`, or
    /// [`ControlError::Param`] for `dt <= 0`.
    pub fn try_update(&mut self, error: f64, dt: f64) -> Result<f64, ControlError> {
        finite("error", error)?;
        positive(
            "dt",
            dt,
            "pass the time since the previous update in seconds, e.g. 0.01",
        )?;
        Ok(self.update(error, dt))
    }

    /// One update from a set-point and a measurement: the error is
    /// `setpoint - measurement` (wrapped for an angle input), and the
    /// derivative acts on the error or on minus the measurement, as chosen
    /// by [`Pid::with_derivative_on`].
    pub fn update_measured(&mut self, setpoint: f64, measurement: f64, dt: f64) -> f64 {
        let raw = setpoint - measurement;
        let error = if self.angle_input { normalize_angle(raw) } else { raw };
        let signal = match self.derivative_on {
            DerivativeOn::Error => error,
            DerivativeOn::Measurement => -measurement,
        };
        self.step(error, signal, dt)
    }

    #[inline]
    fn step(&mut self, error: f64, signal: f64, dt: f64) -> f64 {
        if !(dt > 0.0 && dt.is_finite() && error.is_finite() && signal.is_finite()) {
            return self.last_output;
        }
        let PidGains { kp, ki, kd } = self.gains;
        let p = kp * error;
        if self.has_prev {
            let diff = if self.angle_input {
                normalize_angle(signal - self.prev)
            } else {
                signal - self.prev
            };
            let raw = diff / dt;
            if self.filter_time_constant > 0.0 {
                self.derivative += dt / (self.filter_time_constant + dt) * (raw - self.derivative);
            } else {
                self.derivative = raw;
            }
        } else {
            self.derivative = 0.0;
            self.has_prev = true;
        }
        self.prev = signal;
        let d = kd * self.derivative;
        let increment = ki * error * dt;
        let candidate = self.integral + increment;
        let unsaturated = p + candidate + d;
        let mut out = unsaturated.clamp(self.out_min, self.out_max);
        self.last_unsaturated = unsaturated;
        self.last_increment = increment;
        match self.anti_windup {
            AntiWindup::None => self.integral = candidate,
            AntiWindup::Clamping => {
                // Saturated, and the increment pushes further the same way: hold.
                if out != unsaturated && (unsaturated - out) * increment > 0.0 {
                    out = (p + self.integral + d).clamp(self.out_min, self.out_max);
                    self.last_increment = 0.0;
                } else {
                    self.integral = candidate;
                }
            }
            AntiWindup::BackCalculation { tracking_gain } => {
                let factor = (tracking_gain * dt).min(1.0);
                self.last_factor = factor;
                self.integral = candidate + factor * (out - unsaturated);
            }
        }
        if out.is_nan() || !self.integral.is_finite() || !self.derivative.is_finite() {
            // Overflowing gains: start the memory afresh rather than carry NaN.
            self.integral = 0.0;
            self.derivative = 0.0;
            if out.is_nan() {
                out = 0.0;
            }
        }
        out = out.clamp(-f64::MAX, f64::MAX);
        self.last_output = out;
        out
    }
}

#[cfg(test)]
mod tests;
