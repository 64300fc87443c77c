//! The tuning experiment in continuous time (`--continuous`): the
//! optimizers minimise the ISE of [`simulate_continuous`] under one
//! declared set-up of the sweep ([`crate::setup_sweep`]) instead of the
//! discrete loop's.
//!
//! The set-up is declared here, not picked at run time: a shard sees only
//! part of the sweep, and the sweep's verdict from the full run (recorded in
//! docs/paper-reproduction.md) is that no set-up reproduces the paper's
//! tables, so the tuning runs under the default ([`ContinuousTuning::declared`]):
//! ode45's defaults, Simulink's filtered derivative (N = 100), the heading
//! error wrapped, and the tuning experiment's own horizon (one period),
//! start (the origin) and wheel limit (40 rad/s).

use ddmr_kinematics::DiffDrive;
use ddmr_metaheuristics::Objective;
use ddmr_pid_control::{
    ContinuousConfig, ContinuousRun, ControlError, DIVERGED_COST, Reference, SimConfig, TrackingController,
    TrackingGains, simulate_continuous,
};
use serde::{Deserialize, Serialize};

use crate::ExperimentError;
use crate::setup_sweep::{DERIVATIVES, HEADINGS, Integration, SOLVERS};
use crate::tracking::{RunMetrics, TrackingSetup};

/// The continuous-time set-up of a tuning experiment: the ids of a sweep
/// cell's solver, derivative and heading entries (horizon, start and wheel
/// limit come from the [`crate::tracking::TrackingSetup`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContinuousTuning {
    /// [`crate::setup_sweep::SolverEntry::id`], a continuous one.
    pub solver: String,
    /// [`crate::setup_sweep::DerivativeEntry::id`].
    pub derivative: String,
    /// [`crate::setup_sweep::HeadingEntry::id`].
    pub heading: String,
}

impl ContinuousTuning {
    /// The declared set-up: `ode45`, `filtered-100`, `wrapped`.
    pub fn declared() -> Self {
        Self {
            solver: "ode45".to_owned(),
            derivative: "filtered-100".to_owned(),
            heading: "wrapped".to_owned(),
        }
    }

    /// One sentence for REPORT.md: the set-up the tuning ran under.
    pub fn describe(&self, setup: &TrackingSetup) -> String {
        let label = |entries: &[(&'static str, &'static str)], id: &str| {
            entries.iter().find(|(i, _)| *i == id).map_or("?", |(_, l)| *l)
        };
        let solvers: Vec<_> = SOLVERS.iter().map(|e| (e.id, e.label)).collect();
        let derivatives: Vec<_> = DERIVATIVES.iter().map(|e| (e.id, e.label)).collect();
        let headings: Vec<_> = HEADINGS.iter().map(|e| (e.id, e.label)).collect();
        format!(
            "**Tuned in continuous time** (`--continuous`): every PID cost is the ISE of `simulate_continuous` with {}, \
             {}, {}, over one period of each reference from {:?} (x, y, θ) with wheels <= {} rad/s, the declared \
             default set-up (`ContinuousTuning::declared`; the declared sweep below reproduces none of the paper's \
             tables, so there is no better-matching set-up to prefer). The tables' errors are the continuous runs' \
             time means; the step-response metrics are not computed in continuous time (shown as missing) and the \
             figures still simulate the tuned gains in the discrete loop.",
            label(&solvers, &self.solver),
            label(&derivatives, &self.derivative),
            label(&headings, &self.heading),
            setup.initial_pose,
            setup.wheel_limit
        )
    }

    /// The solver configuration the ids name.
    ///
    /// # Errors
    /// [`ExperimentError::UnknownSetup`] naming an id no axis entry has, or
    /// a discrete solver.
    pub fn config(&self) -> Result<ContinuousConfig, ExperimentError> {
        let unknown = |axis: &'static str, id: &str| ExperimentError::UnknownSetup {
            axis,
            id: id.to_owned(),
        };
        let ode = match SOLVERS.iter().find(|s| s.id == self.solver).map(|s| s.integration) {
            Some(Integration::Continuous { ode }) => ode(),
            _ => return Err(unknown("continuous solver", &self.solver)),
        };
        let derivative = DERIVATIVES
            .iter()
            .find(|d| d.id == self.derivative)
            .ok_or_else(|| unknown("derivative", &self.derivative))?;
        let heading = HEADINGS
            .iter()
            .find(|h| h.id == self.heading)
            .ok_or_else(|| unknown("heading", &self.heading))?;
        Ok(ContinuousConfig::new()
            .with_ode(ode)
            .with_derivative(derivative.continuous())?
            .with_heading(heading.heading))
    }
}

/// The paper's ISE of the continuous-time loop as an optimizer's
/// objective: six gains `[kp1, ki1, kd1, kp2, ki2, kd2]`; a gain vector of
/// the wrong length or with non-finite entries, a diverging run and a
/// failing simulation (solver step underflow or step cap, no solution of
/// the ideal derivative's loop) cost [`DIVERGED_COST`] (+infinity), as in
/// the discrete `TrackingCost`.
pub struct ContinuousCost<'a> {
    robot: DiffDrive,
    reference: &'a (dyn Reference + Send + Sync),
    sim: SimConfig,
    config: ContinuousConfig,
}

impl<'a> ContinuousCost<'a> {
    /// The cost of tracking `reference` with `robot` (its wheel limit),
    /// `sim`'s span, start and divergence distance, and `config`.
    pub fn new(
        robot: DiffDrive,
        reference: &'a (dyn Reference + Send + Sync),
        sim: SimConfig,
        config: ContinuousConfig,
    ) -> Self {
        Self {
            robot,
            reference,
            sim,
            config,
        }
    }

    /// The continuous run of `gains`.
    ///
    /// # Errors
    /// [`ControlError`] for bad gains or a failing simulation.
    pub fn run(&self, gains: &[f64]) -> Result<ContinuousRun, ControlError> {
        let controller = TrackingController::new(TrackingGains::try_from(gains)?)?;
        simulate_continuous(&self.robot, &controller, self.reference, &self.sim, &self.config)
    }
}

/// The cost of a run: its ISE, or [`DIVERGED_COST`] for a diverged, NaN
/// or failed (`None`) one.
fn cost_of(run: Option<&ContinuousRun>) -> f64 {
    match run {
        Some(r) if !r.diverged && !r.metrics.ise.is_nan() => r.metrics.ise,
        _ => DIVERGED_COST,
    }
}

impl Objective for ContinuousCost<'_> {
    fn evaluate(&self, x: &[f64]) -> f64 {
        cost_of(self.run(x).ok().as_ref())
    }

    fn dim(&self) -> Option<usize> {
        Some(6)
    }
}

/// The metrics of the continuous run of `gains` in the form the discrete
/// runs record: ISE (+infinity for a diverging or failing run) and the
/// time means of the errors. Not computed in continuous time: the step
/// response's metrics (`None`) and the mean applied velocities (NaN).
pub fn continuous_metrics(cost: &ContinuousCost<'_>, gains: &[f64]) -> RunMetrics {
    let run = cost.run(gains).ok();
    let m = run.as_ref().map(|r| &r.metrics);
    let get = |f: fn(&ddmr_pid_control::TrackingMetrics) -> f64| m.map_or(f64::NAN, f);
    RunMetrics {
        ise: cost_of(run.as_ref()),
        mean_abs_theta_error: get(|m| m.mean_abs_heading_error),
        rms_theta_error: get(|m| m.rms_heading_error),
        mean_position_error: get(|m| m.mean_position_error),
        rms_position_error: get(|m| m.rms_position_error),
        steady_state_error: None,
        overshoot_percent: None,
        rise_time: None,
        settling_time: None,
        mean_v: f64::NAN,
        mean_omega: f64::NAN,
    }
}
