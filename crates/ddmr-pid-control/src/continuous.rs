//! The paper's closed loop in continuous time, as a Simulink model would
//! run it: the unicycle (eq. 4) under the two PIDs of eq. 15 and 17 with
//! the plant's wheel limit, integrated by the adaptive
//! [`Dopri5`](crate::ode::Dopri5) solver (ode45) ([`simulate_continuous`]);
//! and any memoryless [`ControlLaw`], such as [`Kanayama`](crate::Kanayama)'s,
//! under the same wheel limit, solver and metrics
//! ([`simulate_continuous_law`]: its states are the pose and the metrics'
//! integrals).
//!
//! The states are the pose, both PIDs' integrals and their derivative
//! filters' states. The solver's error control is ode45's, except that the
//! pose's error is held to the absolute tolerance
//! ([`OdeSystem::is_absolute`](crate::ode::OdeSystem::is_absolute)): a
//! heading grows by 2 pi a lap and a position is a distance from an
//! arbitrary origin, so RelTol of their size is no precision (at ode45's
//! RelTol 1e-3 the heading of a robot circling for 1,000 s was held to
//! 0.5 rad, far above the heading errors the metrics integrate). The
//! metrics' integrals (ISE, mean and RMS errors) are
//! not states: they are taken over every accepted step by a quadrature
//! with positive weights on the step's dense output, so they follow the
//! solution as closely as the solver's tolerance makes it, cannot go
//! negative, and each RMS error is at least the mean of the same error.
//!
//! The derivative is Simulink's parallel PID block's: `kd N (e - x_f)`
//! with `x_f' = N (e - x_f)` ([`Derivative::Filtered`], N = 100 by
//! default), or the ideal derivative ([`Derivative::Ideal`]), which makes
//! the loop algebraic: the speeds enter their own error rates. It is solved
//! exactly (module `ideal`): without saturation
//! `v = (P1 + kd1 rho_r') / (1 + kd1 cos e_theta)` and
//! `omega = (P2 + kd2 (phi_r' + v sin(e_theta) / rho)) / (1 + kd2)`, with
//! `P = kp e + ki ∫e`, `rho_r'` and `phi_r'` the rates of the distance and
//! bearing to the reference point from the reference's own motion.
//!
//! The wheel limit scales `(v, omega)` as
//! [`DiffDrive::saturate_twist`] does. The saturation is continuous with a
//! kink where it engages: the switches are located to the solver's switch
//! tolerance and steps end there (up to
//! [`MAX_CONSECUTIVE_SWITCHES`](crate::ode::MAX_CONSECUTIVE_SWITCHES) in a
//! row, when the state slides along the limit). It is evaluated at every
//! stage rather than held as a mode over a step, which would make a state
//! sliding along the limit cross it at every step. Two more kinks are not
//! located and are left to the step-size control: which wheel is the faster
//! one changing while saturated, and the heading error's wrap at ±π (a
//! jump, when the reference point passes directly behind the robot).
//!
//! ```
//! use ddmr::pid_control::{Circle, ContinuousConfig, SimConfig, TrackingController, TrackingGains, simulate_continuous};
//! use ddmr::kinematics::DiffDrive;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
//! let pid = TrackingController::new(TrackingGains::from([3.0, 0.5, 0.1, 8.0, 0.1, 0.2]))?;
//! let run = simulate_continuous(&robot, &pid, &Circle::paper(), &SimConfig::default(), &ContinuousConfig::default())?;
//! assert!(!run.diverged && run.metrics.ise.is_finite());
//! assert!(run.metrics.mean_position_error < 0.2);
//! # Ok(()) }
//! ```

use ddmr_kinematics::{DiffDrive, Pose2, validate};
use ddmr_params::ParamError;

use crate::controller::DEFAULT_STANDOFF;
use crate::ode::{Dopri5, OdeOptions, OdeReport, OdeSystem};
use crate::{ControlError, ControlLaw, Reference, SimConfig, TrackingController, TrackingMetrics};

mod ideal;
mod law;
mod quadrature;
mod system;
#[cfg(test)]
mod tests;

use law::LawSystem;
use quadrature::{Quadrature, Signals};
use system::LoopSystem;

/// Simulink's default derivative filter coefficient `N` (1/s).
pub const DEFAULT_FILTER_COEFFICIENT: f64 = 100.0;

/// How the PIDs' derivative term is realised.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Derivative {
    /// Simulink's filtered derivative `kd N (e - x_f)`, `x_f' = N (e -
    /// x_f)`: the derivative seen through a first-order lag of time
    /// constant `1/N`.
    Filtered {
        /// The filter coefficient N, 1/s (finite, positive).
        n: f64,
        /// The filter state at the start: `false` for Simulink's default
        /// initial condition 0 (a derivative kick `kd N e(0)` at the
        /// start), `true` for the initial error (no kick, as the discrete
        /// controller starts).
        start_at_error: bool,
    },
    /// The ideal derivative `kd e'` (N -> infinity), an algebraic loop
    /// solved exactly.
    Ideal,
}

impl Default for Derivative {
    fn default() -> Self {
        Self::Filtered {
            n: DEFAULT_FILTER_COEFFICIENT,
            start_at_error: false,
        }
    }
}

/// How the heading error `e_theta` is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum HeadingError {
    /// Wrapped into `(-pi, pi]`, as [`paper_errors`](crate::paper_errors)
    /// forms it (the default).
    #[default]
    Wrapped,
    /// `atan2(dy, dx) - theta` with the heading integrated without wrapping,
    /// as a plain Simulink model of eq. 16 forms it: it jumps by 2 pi where
    /// the bearing crosses atan2's branch cut, and grows with every lap.
    Unwrapped,
}

ddmr_params::settings! {
    /// The continuous-time set-up: solver tolerances, derivative, heading
    /// error. The time span, initial pose and divergence distance come from a
    /// [`SimConfig`] (its `dt` is not used: the solver picks its steps).
    /// `Default`: ode45's default tolerances, Simulink's filtered derivative
    /// (N = 100, filter state 0 at the start), wrapped heading error.
    ///
    /// Declared with [`ddmr_params::settings!`] ([`SETTINGS`](Self::SETTINGS)
    /// lists the settings). With the `serde` feature it serialises as a flat
    /// record of its fields; deserialising starts from `Default` (fields may
    /// be left out) and runs every `with_*` setter.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct ContinuousConfig {
        type Error = ControlError;
        type Mirror = ContinuousConfigRaw;

        /// Sets the solver's options.
        ode: OdeOptions = OdeOptions::ode45() => {
            get ref "The solver's options.";
            set with_ode(ode);
        }
        /// Sets the derivative.
        ///
        /// # Errors
        /// [`ControlError::Param`] naming `n` unless the filter coefficient is
        /// positive and finite.
        derivative: Derivative = Derivative::default() => {
            get "The derivative.";
            set with_derivative(derivative) = checked_derivative(derivative);
        }
        /// Sets how the heading error is formed.
        heading: HeadingError = HeadingError::Wrapped => {
            get "The heading error.";
            set with_heading(heading);
        }
    }
}

/// `derivative` if its filter coefficient (if any) is positive and finite.
fn checked_derivative(derivative: Derivative) -> Result<Derivative, ParamError> {
    if let Derivative::Filtered { n, .. } = derivative {
        validate::positive(
            "n",
            n,
            "pass a filter coefficient in 1/s, e.g. 100 (Simulink's default)",
        )?;
    }
    Ok(derivative)
}

impl ContinuousConfig {
    /// ode45's default tolerances, Simulink's filtered derivative (N = 100,
    /// filter state 0 at the start), wrapped heading error.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }
}

/// The solver's work for one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SolverStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// Saturation switches located.
    pub switches: usize,
}

/// The result of [`simulate_continuous`] and [`simulate_continuous_law`].
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousRun {
    /// The run's metrics, as time integrals over the span (`samples` is the
    /// number of accepted steps plus one; `itae` is measured from the
    /// span's start).
    pub metrics: TrackingMetrics,
    /// The pose at the end (or where the run diverged), heading wrapped.
    pub final_pose: Pose2,
    /// Whether the run left the divergence distance (the metrics then cover
    /// the span up to that point; a tuning cost treats it as infinite).
    pub diverged: bool,
    /// The solver's work.
    pub stats: SolverStats,
}

/// Runs the paper's tracking loop in continuous time: `controller`'s gains
/// and stand-off (its discrete-only options, output limits, anti-windup
/// and derivative filter, are not used: the continuous loop is Simulink's
/// plain parallel PID), the wheel limit of `plant`, the span, initial pose
/// and divergence distance of `sim`, the derivative, heading error and
/// tolerances of `config`.
///
/// # Errors
/// Those of [`SimConfig::span`]; [`ControlError::StepSizeUnderflow`] or
/// [`ControlError::TooManyOdeSteps`] from the solver;
/// [`ControlError::AlgebraicLoop`] for an ideal derivative without a
/// solution.
pub fn simulate_continuous<R: Reference + ?Sized>(
    plant: &DiffDrive,
    controller: &TrackingController,
    reference: &R,
    sim: &SimConfig,
    config: &ContinuousConfig,
) -> Result<ContinuousRun, ControlError> {
    let (t0, t_end) = sim.time_span(reference)?;
    let system = LoopSystem::new(plant, controller, reference, config);
    let y0 = system.initial_state(sim.initial_pose(), t0);
    run_loop(&system, y0, t0, t_end, sim, config)
}

/// Runs a memoryless control law in continuous time: the unicycle (eq. 4)
/// under `u = law(pose, reference(t))`, evaluated at every stage of the
/// adaptive [`Dopri5`] solver (ode45), with the wheel limit of `plant`
/// ([`DiffDrive::saturate_twist`], its switches located as in
/// [`simulate_continuous`]). The span, initial pose and divergence
/// distance come from `sim`, the solver's tolerances from `config` (its
/// derivative and heading-error options are the paper's PIDs' and are not
/// used).
///
/// The metrics are time integrals of the paper's error signals
/// ([`paper_errors`](crate::paper_errors), `e_d` with the stand-off
/// [`simulate`](crate::simulate) records: [`SimConfig::standoff`], else
/// [`Controller::error_standoff`](crate::Controller::error_standoff), else
/// [`DEFAULT_STANDOFF`]), integrated on the dense output as in
/// [`simulate_continuous`]. As the discrete step `dt` of
/// [`simulate`](crate::simulate) goes to zero, its run tends to this one.
///
/// ```
/// use ddmr::pid_control::{Circle, ContinuousConfig, Kanayama, KanayamaGains, SimConfig, simulate_continuous_law};
/// use ddmr::kinematics::{DiffDrive, Pose2};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
/// let kanayama = Kanayama::new(KanayamaGains::default())?;
/// let sim = SimConfig::default().with_initial_pose(Pose2::new(1.5, 0.0, 1.0))?;
/// let run = simulate_continuous_law(&robot, &kanayama, &Circle::paper(), &sim, &ContinuousConfig::default())?;
/// assert!(!run.diverged);
/// // One lap: back on the reference, at (2, 0).
/// assert!(run.final_pose.distance(&Pose2::new(2.0, 0.0, 0.0)) < 0.01);
/// # Ok(()) }
/// ```
///
/// # Errors
/// Those of [`SimConfig::span`]; [`ControlError::StepSizeUnderflow`] or
/// [`ControlError::TooManyOdeSteps`] from the solver.
pub fn simulate_continuous_law<C, R>(
    plant: &DiffDrive,
    law: &C,
    reference: &R,
    sim: &SimConfig,
    config: &ContinuousConfig,
) -> Result<ContinuousRun, ControlError>
where
    C: ControlLaw + ?Sized,
    R: Reference + ?Sized,
{
    let (t0, t_end) = sim.time_span(reference)?;
    let standoff = sim
        .standoff()
        .or_else(|| law.error_standoff())
        .unwrap_or(DEFAULT_STANDOFF);
    let system = LawSystem::new(plant, law, reference, standoff);
    let y0 = LawSystem::<C, R>::initial_state(sim.initial_pose());
    run_loop(&system, y0, t0, t_end, sim, config)
}

/// A closed loop in continuous time, its first three states the pose.
trait ClosedLoop<const N: usize>: OdeSystem<N> {
    /// The error signals the metrics integrate, at `(t, y)`.
    fn signals(&self, t: f64, y: &[f64; N]) -> Signals;
    /// The same signals from the pose `[x, y, theta]` alone (they depend on
    /// nothing else), at a point where no right-hand side was evaluated.
    fn pose_signals(&self, t: f64, pose: &[f64; 3]) -> Signals;
    /// Where an algebraic loop first had no solution, if it did.
    fn loop_failure(&self) -> Option<(f64, f64)> {
        None
    }
}

impl<R: Reference + ?Sized> ClosedLoop<{ system::STATES }> for LoopSystem<'_, R> {
    fn signals(&self, t: f64, y: &[f64; system::STATES]) -> Signals {
        LoopSystem::signals(self, t, y)
    }
    fn pose_signals(&self, t: f64, pose: &[f64; 3]) -> Signals {
        LoopSystem::pose_signals(self, t, pose)
    }
    fn loop_failure(&self) -> Option<(f64, f64)> {
        LoopSystem::loop_failure(self)
    }
}

impl<C: ControlLaw + ?Sized, R: Reference + ?Sized> ClosedLoop<{ law::LAW_STATES }> for LawSystem<'_, C, R> {
    fn signals(&self, t: f64, y: &[f64; law::LAW_STATES]) -> Signals {
        LawSystem::signals(self, t, y)
    }
    fn pose_signals(&self, t: f64, pose: &[f64; 3]) -> Signals {
        LawSystem::pose_signals(self, t, pose)
    }
}

/// Integrates `system` from `y0` at `t0` to `t_end`, stopping where the
/// run leaves `sim`'s divergence distance or a state turns non-finite; the
/// metrics integrate the error signals over every accepted step (module
/// `quadrature`), up to the last step with finite states.
fn run_loop<const N: usize, S: ClosedLoop<N>>(
    system: &S,
    y0: [f64; N],
    t0: f64,
    t_end: f64,
    sim: &SimConfig,
    config: &ContinuousConfig,
) -> Result<ContinuousRun, ControlError> {
    let divergence = sim.divergence_distance();
    let mut diverged = false;
    let mut integrals = Quadrature::new(t0, &system.signals(t0, &y0));
    let result = Dopri5::new(config.ode).integrate(system, t0, y0, t_end, |d| {
        let (t_start, t1) = (d.t_start(), d.t_end());
        let y = d.end_state();
        // The end first: the signals there come from the solver's last
        // right-hand side.
        let end = system.signals(t1, y);
        let t_mid = 0.5 * (t_start + t1);
        // The midpoint: a point of the interpolant, not of the solver, whose
        // signals need only its pose.
        // The midpoint: a point of the interpolant, not of the solver, whose
        // signals need only its pose.
        let mid = system.pose_signals(t_mid, &d.head_at::<3>(t_mid));
        if !(all_finite(y) && end.is_finite() && mid.is_finite()) {
            diverged = true;
            return false;
        }
        integrals.add_step(t1, &mid, &end);
        if end.rho > divergence {
            diverged = true;
            return false;
        }
        true
    });
    // The ideal loop may lack a solution at a state only a rejected trial
    // step visited; it is an error only if the run could not go on.
    let report: OdeReport<N> = match (result, system.loop_failure()) {
        (Ok(r), _) => r,
        (Err(_), Some((t, factor))) => return Err(ControlError::AlgebraicLoop { t, factor }),
        (Err(e), None) => return Err(e),
    };
    Ok(ContinuousRun {
        metrics: integrals.metrics(report.accepted + 1),
        final_pose: Pose2::new(report.y[0], report.y[1], report.y[2]),
        diverged,
        stats: SolverStats {
            accepted: report.accepted,
            rejected: report.rejected,
            evaluations: report.evaluations,
            switches: report.switches,
        },
    })
}

fn all_finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}
