//! An adaptive Dormand-Prince 5(4) solver with dense output and switch
//! location, for continuous-time models such as a plant under PID control.
//!
//! The method is Dormand and Prince's embedded Runge-Kutta pair of orders
//! 5 and 4 (J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta
//! formulae", J. Comput. Appl. Math. 6, 1980), the method of MATLAB's
//! `ode45` and Simulink's `ode45` solver, with local extrapolation (the
//! 5th-order solution is propagated), first-same-as-last, and Hairer's
//! 4th-order continuous extension (E. Hairer, S. P. Norsett, G. Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993,
//! section II.6, the dense output of DOPRI5).
//!
//! Error control and step-size rules follow `ode45` as described by
//! Shampine and Reichelt ("The MATLAB ODE Suite", SIAM J. Sci. Comput. 18,
//! 1997): a step is accepted when, in every component,
//! `|err_i| <= max(rel_tol * max(|y_i|, |y_new_i|), abs_tol)` (`abs_tol`
//! alone for a component that [`OdeSystem::is_absolute`]); the first
//! step comes from the initial slope; the step grows at most 5x and
//! shrinks at least to 0.1x; the smallest step is 16 ulps of `t`.
//!
//! A piecewise-smooth [`OdeSystem`] states its [`Mode`] and a switching
//! function (for example, a saturation's margin). The mode is held over
//! each step, so every stage sees one smooth branch; when the switching
//! function's sign changes over an accepted step, the switch is located on
//! the step's interpolant by the Illinois method to
//! [`OdeOptions::switch_tolerance`], the step is redone to end there, and
//! the next one starts in the new mode, so no step straddles the kink (as
//! Simulink's zero-crossing detection does). Two switches inside one step
//! cancel and are not seen; the maximum step bounds how close they may be.
//! A state that slides along a switch (each step ends at one) stops being
//! located after [`MAX_CONSECUTIVE_SWITCHES`] and is left to the error
//! control, which is sound for a kink (a continuous right-hand side) and
//! costly for a jump.
//!
//! Written here rather than taken from a crate (`ode_solvers`, for
//! example) because the closed loop needs switch location on the dense
//! output, a fixed-size state without allocation, and ode45's error norm
//! so that its default tolerances mean what they mean in MATLAB.
//!
//! ```
//! use ddmr::pid_control::ode::{Dopri5, Mode, OdeOptions, OdeSystem};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! struct Decay;
//! impl OdeSystem<1> for Decay {
//!     fn rhs(&self, _t: f64, y: &[f64; 1], _mode: Mode) -> [f64; 1] {
//!         [-y[0]]
//!     }
//! }
//! let options = OdeOptions::tight();
//! let end = Dopri5::new(options).integrate(&Decay, 0.0, [1.0], 2.0, |_| true)?;
//! assert!((end.y[0] - ddmr::libm::exp(-2.0f64)).abs() < 1e-9);
//! # Ok(()) }
//! ```

use ddmr_kinematics::validate;

use crate::ControlError;

mod dopri5;
#[cfg(test)]
mod tests;

pub use dopri5::{Dense, Dopri5, MAX_CONSECUTIVE_SWITCHES, OdeReport};

/// Which smooth branch of a piecewise-smooth right-hand side applies (for
/// example, saturated or not). The solver holds it over a step, as
/// Simulink holds its blocks' modes between zero crossings, so that every
/// stage sees one smooth function; the default system has one mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Mode(pub u32);

/// A system `y' = f(t, y)` of `N` first-order equations, possibly
/// piecewise smooth.
///
/// One required method. A system with kinks or jumps states its
/// [`OdeSystem::mode`] (which branch applies at a state) and a
/// [`OdeSystem::switching`] function that changes sign where the mode
/// changes; `rhs` must then evaluate the branch it is given, also a little
/// beyond the switch (the solver extends a branch past the switch before
/// it locates it).
pub trait OdeSystem<const N: usize> {
    /// The derivative `f(t, y)` on branch `mode`.
    fn rhs(&self, t: f64, y: &[f64; N], mode: Mode) -> [f64; N];

    /// The right-hand side at a point the solver goes on from: the end of
    /// an accepted step or a trial step (its last stage, first same as
    /// last), the start, and each point where the mode changes; the solver
    /// asks for [`switching`](Self::switching) there next. The same values
    /// as [`rhs`](Self::rhs) (the default calls it); a system may keep what
    /// it finds there for that question, and skip the keeping at the inner
    /// stages.
    fn rhs_kept(&self, t: f64, y: &[f64; N], mode: Mode) -> [f64; N] {
        self.rhs(t, y, mode)
    }

    /// The branch that applies at `(t, y)`. Default: one branch.
    fn mode(&self, _t: f64, _y: &[f64; N]) -> Mode {
        Mode::default()
    }

    /// A function whose sign change marks a change of [`OdeSystem::mode`]
    /// (for example `limit - |u|` of a saturation); the solver ends a
    /// step exactly where it changes sign. Default: none.
    fn switching(&self, _t: f64, _y: &[f64; N]) -> Option<f64> {
        None
    }

    /// How many leading components the right-hand side reads (default all
    /// `N`); the solver forms the inner stages' states only for these and
    /// passes zeros for the rest, for example for quadratures that no
    /// derivative depends on.
    fn rhs_states(&self) -> usize {
        N
    }

    /// Whether component `i`'s error is held to `abs_tol` alone, not to
    /// `rel_tol` of its size: for coordinates whose size is not a scale of
    /// the precision they need, such as a position (its distance from an
    /// arbitrary origin) or a heading that winds (the same state at
    /// `theta` and `theta + 2 pi k`). Default: no component (ode45's rule
    /// for every one).
    fn is_absolute(&self, _i: usize) -> bool {
        false
    }

    /// How many leading components enter the error control (default all
    /// `N`); the rest are carried along, for example quadratures kept only
    /// for reporting, which a Simulink model would not hold as states.
    fn controlled_states(&self) -> usize {
        N
    }
}

/// The most steps a run takes by default.
pub const DEFAULT_MAX_ODE_STEPS: usize = 10_000_000;

ddmr_params::settings! {
    /// Tolerances and limits of the adaptive solver.
    ///
    /// Defaults ([`OdeOptions::ode45`]): MATLAB's `ode45` (and Simulink's)
    /// defaults, relative tolerance 1e-3, absolute 1e-6, maximum step a
    /// fiftieth of the span (Simulink's "auto"), the initial step from the
    /// initial slope.
    ///
    /// Declared with [`ddmr_params::settings!`] ([`SETTINGS`](Self::SETTINGS)
    /// lists the settings). With the `serde` feature it serialises as a flat
    /// record of its fields (`max_step` and `initial_step` `null` when unset);
    /// deserialising starts from `Default` (fields may be left out) and runs
    /// every `with_*` setter, the two tolerances together.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct OdeOptions {
        type Error = ControlError;
        type Mirror = OdeOptionsRaw;

        /// Set with [`with_tolerances`](Self::with_tolerances).
        rel_tol: f64 = OdeOptions::ode45().rel_tol => {
            get "The relative tolerance.";
            replay try with_tolerances(rel_tol, abs_tol);
        }
        /// Set with [`with_tolerances`](Self::with_tolerances).
        abs_tol: f64 = OdeOptions::ode45().abs_tol => {
            get "The absolute tolerance.";
            by with_tolerances;
        }
        /// Sets the largest step, seconds (default: a fiftieth of the span,
        /// [`max_step_for`](Self::max_step_for)).
        ///
        /// # Errors
        /// [`ControlError::Param`] naming `max_step` unless positive and finite.
        max_step: Option<f64> = None => {
            set some with_max_step(max_step: f64) valid validate::positive("pass a step in seconds, e.g. 0.01");
        }
        /// Sets the first step, seconds (default: from the initial slope).
        ///
        /// # Errors
        /// [`ControlError::Param`] naming `initial_step` unless positive and
        /// finite.
        initial_step: Option<f64> = None => {
            get "The first step, if set.";
            set some with_initial_step(step: f64) valid validate::positive("pass a step in seconds, e.g. 1e-3");
        }
        /// Sets the cap on accepted plus rejected steps (default
        /// [`DEFAULT_MAX_ODE_STEPS`]); a run that needs more ends with
        /// [`ControlError::TooManyOdeSteps`].
        ///
        /// # Errors
        /// [`ControlError::Param`] naming `max_steps` if zero.
        max_steps: usize = DEFAULT_MAX_ODE_STEPS => {
            get "The cap on steps.";
            set with_max_steps valid validate::count_at_least(1, "pass a positive cap such as 10_000_000");
        }
    }
}

impl OdeOptions {
    /// ode45's defaults: `RelTol = 1e-3`, `AbsTol = 1e-6`, maximum step a
    /// fiftieth of the span.
    #[must_use]
    pub const fn ode45() -> Self {
        Self {
            rel_tol: 1e-3,
            abs_tol: 1e-6,
            max_step: None,
            initial_step: None,
            max_steps: DEFAULT_MAX_ODE_STEPS,
        }
    }

    /// Tight tolerances, `RelTol = AbsTol = 1e-10`: the reference solution
    /// the default tolerances are judged against.
    #[must_use]
    pub const fn tight() -> Self {
        Self {
            rel_tol: 1e-10,
            abs_tol: 1e-10,
            ..Self::ode45()
        }
    }

    /// Sets the relative and absolute tolerances.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `rel_tol` unless in `[1e-14, 1)`
    /// (below 1e-14 the error estimate is rounding noise), or `abs_tol`
    /// unless positive and finite.
    pub fn with_tolerances(mut self, rel_tol: f64, abs_tol: f64) -> Result<Self, ControlError> {
        self.rel_tol = validate::in_range(
            "rel_tol",
            rel_tol,
            1e-14,
            1.0 - f64::EPSILON,
            "pass a relative tolerance such as 1e-3 (ode45's default) or 1e-10",
        )?;
        self.abs_tol = validate::positive("abs_tol", abs_tol, "pass an absolute tolerance such as 1e-6")?;
        Ok(self)
    }

    /// The largest step for a run over `span` seconds.
    #[must_use]
    pub fn max_step_for(&self, span: f64) -> f64 {
        self.max_step.unwrap_or(span / 50.0)
    }

    /// How precisely a switch is located, seconds, for a step of `h` at
    /// time `t`: `rel_tol * 1e-3 * h`, but not below 4 ulps of `t`.
    #[must_use]
    pub fn switch_tolerance(&self, t: f64, h: f64) -> f64 {
        (self.rel_tol * 1e-3 * h).max(4.0 * ulp(t))
    }
}

/// The spacing of `f64` values at `t` (the distance to the next one up in
/// magnitude), MATLAB's `eps(t)`.
#[must_use]
pub(crate) fn ulp(t: f64) -> f64 {
    let a = t.abs();
    if a < f64::MIN_POSITIVE {
        return f64::MIN_POSITIVE * f64::EPSILON;
    }
    let next = f64::from_bits(a.to_bits() + 1);
    next - a
}
