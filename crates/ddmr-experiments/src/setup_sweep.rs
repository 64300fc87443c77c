//! The declared sweep of simulation set-ups: the paper's own
//! HBPO gains (Tables III, VI, VIII) run under every combination of six
//! axes (integration, derivative, horizon, start, wheel limit, heading
//! error), to find which set-up, if any, reproduces the paper's Tables IV,
//! V and VII.
//!
//! The sweep was declared in docs/paper-reproduction.md ("Continuous-time
//! loop") before it was run; the axes below are that declaration, one
//! entry per value, and nothing here was tuned to approach the paper's
//! numbers. Two deviations from the declaration, both recorded in the
//! docs: the step has no implied horizon (its table gives no RMS error),
//! so it has no cells on that axis value; and the discrete loop forms only
//! the wrapped heading error, so its unwrapped cells are listed as not run.
//!
//! ```
//! use ddmr_experiments::setup_sweep::{SweepScope, cells};
//! use ddmr_experiments::tracking::Trajectory;
//! let all = cells(&SweepScope::full(vec![Trajectory::Circle]));
//! assert_eq!(all.len(), 3 * 2 * 3 * 2 * 2 * 2);
//! ```

use std::time::Instant;

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::{
    ContinuousConfig, HeadingError, Pid, PidGains, SimConfig, TrackingController, TrackingGains, TrackingMetrics,
    simulate, simulate_continuous,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ExperimentError;
use crate::shard::Shard;
use crate::tracking::{RunObserver, TrackingSetup, Trajectory, paper};

mod axes;
pub mod report;
#[cfg(test)]
mod tests;

pub use axes::{
    DERIVATIVES, DerivativeEntry, HEADINGS, HORIZONS, HeadingEntry, Horizon, HorizonEntry, Integration, SOLVERS,
    STARTS, SolverEntry, StartEntry, WHEELS, WheelEntry,
};

/// The relative tolerance within which a cell reproduces a table: 10 % on
/// the ISE and on each error the table reports.
pub const REPRODUCTION_TOLERANCE: f64 = 0.10;

/// The relative difference beyond which a cell under ode45's defaults is
/// "tolerance-limited": some reported metric differs by more than this from
/// the same set-up under the tight solver (its converged value).
pub const TOLERANCE_LIMIT: f64 = 0.05;

/// The step cap of a continuous cell's solver, in attempted steps
/// (accepted plus rejected), instead of the solver's default 10 million: a
/// compute budget, the "step cap reported as such" the declaration
/// foresaw. A cell beyond it is recorded as failed with the solver's
/// message ("took 4000000 steps and stopped at t = ..."); with the default
/// cap the failing cells, stiff chattering along the wheel limit or at the
/// unwrapped heading error's jumps, cost up to 40 s each.
pub const MAX_CELL_STEPS: usize = 4_000_000;

/// Which cells of the sweep run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Subset {
    /// Every cell of the declaration.
    Full,
    /// The cells `--quick` runs, the entries marked `quick`
    /// ([`SolverEntry::quick`], [`HorizonEntry::quick`],
    /// [`WheelEntry::quick`], [`HeadingEntry::quick`]): the discrete loop,
    /// ode45's defaults and the tight solver (each ode45 cell's convergence
    /// check), both derivatives, one period, both starts, the 40 rad/s
    /// wheel limit, the wrapped heading error (12 cells per reference).
    /// Declared in docs/paper-reproduction.md; it keeps CI's quick
    /// reproduction within seconds (the long horizons, the unlimited wheels
    /// and the unwrapped heading error hold the sweep's slowest cells).
    Quick,
}

/// The references the sweep runs for and which of its cells.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SweepScope {
    /// The references (each with the paper's HBPO gains for it).
    pub trajectories: Vec<Trajectory>,
    /// The full sweep or the quick subset.
    pub subset: Subset,
}

impl SweepScope {
    /// Every declared cell for `trajectories`.
    pub fn full(trajectories: Vec<Trajectory>) -> Self {
        Self {
            trajectories,
            subset: Subset::Full,
        }
    }

    /// The quick subset for `trajectories`.
    pub fn quick(trajectories: Vec<Trajectory>) -> Self {
        Self {
            trajectories,
            subset: Subset::Quick,
        }
    }
}

/// One cell: a reference and one value of each axis (entries' ids, so that
/// results.json names them).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct CellSetup {
    /// The reference.
    pub trajectory: Trajectory,
    /// [`SolverEntry::id`].
    pub solver: String,
    /// [`DerivativeEntry::id`].
    pub derivative: String,
    /// [`HorizonEntry::id`].
    pub horizon: String,
    /// [`StartEntry::id`].
    pub start: String,
    /// [`WheelEntry::id`].
    pub wheels: String,
    /// [`HeadingEntry::id`].
    pub heading: String,
}

/// The entries of one cell.
#[derive(Debug, Clone, Copy)]
pub struct Cell {
    /// The reference.
    pub trajectory: Trajectory,
    /// Integration.
    pub solver: &'static SolverEntry,
    /// Derivative.
    pub derivative: &'static DerivativeEntry,
    /// Horizon.
    pub horizon: &'static HorizonEntry,
    /// Initial pose.
    pub start: &'static StartEntry,
    /// Wheel limit.
    pub wheels: &'static WheelEntry,
    /// Heading error.
    pub heading: &'static HeadingEntry,
}

impl Cell {
    /// The ids of the cell's entries.
    pub fn setup(&self) -> CellSetup {
        CellSetup {
            trajectory: self.trajectory,
            solver: self.solver.id.to_owned(),
            derivative: self.derivative.id.to_owned(),
            horizon: self.horizon.id.to_owned(),
            start: self.start.id.to_owned(),
            wheels: self.wheels.id.to_owned(),
            heading: self.heading.id.to_owned(),
        }
    }

    /// A one-line description, e.g. `ode45, filtered N = 100, 997 s, ...`.
    pub fn label(&self) -> String {
        let horizon = self
            .horizon
            .seconds(self.trajectory)
            .map_or_else(|| "-".to_owned(), |s| format!("{s:.0} s"));
        format!(
            "{}, {}, {} ({horizon}), {}, {}, {}",
            self.solver.label,
            self.derivative.label,
            self.horizon.label,
            self.start.label,
            self.wheels.label,
            self.heading.label
        )
    }
}

/// The metrics of a cell's run (time integrals for the continuous loop,
/// trapezoidal sums over the samples for the discrete one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CellMetrics {
    /// The ISE of eq. 24 up to the end (or up to where the run diverged).
    #[serde(with = "crate::json_float")]
    pub ise: f64,
    /// Mean distance to the reference point, m.
    #[serde(with = "crate::json_float")]
    pub mean_position_error: f64,
    /// RMS distance to the reference point, m.
    #[serde(with = "crate::json_float")]
    pub rms_position_error: f64,
    /// Mean |wrap(theta_r - theta)|, rad.
    #[serde(with = "crate::json_float")]
    pub mean_abs_heading_error: f64,
    /// RMS of wrap(theta_r - theta), rad.
    #[serde(with = "crate::json_float")]
    pub rms_heading_error: f64,
    /// Whether the run left the divergence distance (1 km) and stopped.
    pub diverged: bool,
    /// The simulated time reached, s.
    #[serde(with = "crate::json_float")]
    pub duration: f64,
    /// Fixed steps (discrete) or accepted solver steps (continuous).
    pub steps: usize,
}

impl CellMetrics {
    fn new(m: &TrackingMetrics, diverged: bool, steps: usize) -> Self {
        Self {
            ise: m.ise,
            mean_position_error: m.mean_position_error,
            rms_position_error: m.rms_position_error,
            mean_abs_heading_error: m.mean_abs_heading_error,
            rms_heading_error: m.rms_heading_error,
            diverged,
            duration: m.duration,
            steps,
        }
    }
}

/// What became of a cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum CellOutcome {
    /// The run finished (or diverged and stopped): its metrics.
    Ran(CellMetrics),
    /// The simulation failed (the solver's step size underflowed, its step
    /// cap was reached, or the ideal derivative's algebraic loop had no
    /// solution): the error.
    Failed(String),
    /// The cell cannot be run as declared: why.
    NotRun(String),
}

/// One cell's record in results.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellRun {
    /// The set-up.
    pub setup: CellSetup,
    /// The simulated horizon, s.
    #[serde(with = "crate::json_float")]
    pub horizon_s: f64,
    /// The outcome.
    pub outcome: CellOutcome,
    /// Wall time of the cell, s.
    #[serde(with = "crate::json_float")]
    pub wall_time_s: f64,
}

/// The sweep's part of results.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResults {
    /// What ran.
    pub scope: SweepScope,
    /// One record per cell, in [`cells`]' order.
    pub cells: Vec<CellRun>,
}

/// The cells of `scope`, in the declaration's order: per reference, per
/// solver, derivative, horizon, start, wheel limit, heading. Horizons a
/// reference lacks (the step's implied one) have no cells.
pub fn cells(scope: &SweepScope) -> Vec<Cell> {
    let quick = scope.subset == Subset::Quick;
    let mut out = Vec::new();
    for &trajectory in &scope.trajectories {
        for solver in SOLVERS.iter().filter(|s| !quick || s.quick) {
            for derivative in &DERIVATIVES {
                for horizon in HORIZONS.iter().filter(|h| !quick || h.quick) {
                    if horizon.seconds(trajectory).is_none() {
                        continue;
                    }
                    for start in &STARTS {
                        for wheels in WHEELS.iter().filter(|w| !quick || w.quick) {
                            for heading in HEADINGS.iter().filter(|h| !quick || h.quick) {
                                out.push(Cell {
                                    trajectory,
                                    solver,
                                    derivative,
                                    horizon,
                                    start,
                                    wheels,
                                    heading,
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// The paper's HBPO gains for `trajectory` (Tables III, VI, VIII).
pub fn paper_gains(trajectory: Trajectory) -> TrackingGains {
    TrackingGains::from(paper::gains(trajectory)[paper::row(paper::HYPOTHESIS).unwrap_or(5)])
}

/// Runs one cell. Simulation failures are the cell's outcome, not an error.
///
/// # Errors
/// [`ExperimentError`] if the cell's set-up cannot be built (a bug in the
/// declaration, not a property of the set-up).
pub fn run_cell(cell: &Cell) -> Result<CellRun, ExperimentError> {
    let start_clock = Instant::now();
    let t = cell.trajectory;
    let reference = TrackingSetup::reference(t);
    let horizon = cell.horizon.seconds(t).unwrap_or(f64::NAN);
    let robot = match cell.wheels.limit {
        Some(limit) => DiffDrive::default().with_max_wheel_speed(limit)?,
        None => DiffDrive::default(),
    };
    let pose = if cell.start.on_reference {
        reference.sample(reference.start_time()).pose
    } else {
        Pose2::default()
    };
    let sim = SimConfig::default().with_duration(horizon)?.with_initial_pose(pose)?;
    let gains = paper_gains(t);
    let outcome = match cell.solver.integration {
        Integration::Discrete { dt } => {
            if cell.heading.heading != HeadingError::Wrapped {
                CellOutcome::NotRun(
                    "the discrete controller forms only the wrapped heading error (a deviation from the \
                     declaration)"
                        .to_owned(),
                )
            } else {
                let time_constant = cell.derivative.filter_coefficient.map_or(0.0, |n| 1.0 / n);
                let linear = Pid::new(PidGains::from(gains.linear))?.with_derivative_filter(time_constant)?;
                let angular = Pid::new(PidGains::from(gains.angular))?.with_derivative_filter(time_constant)?;
                let mut controller = TrackingController::from_pids(linear, angular).with_drive(robot);
                let sim = sim.with_dt(dt)?;
                match simulate(&robot, &mut controller, reference.as_ref(), &sim) {
                    Ok(trace) => {
                        let steps = trace.samples().len().saturating_sub(1);
                        CellOutcome::Ran(CellMetrics::new(&trace.metrics(), trace.diverged(), steps))
                    }
                    Err(e) => CellOutcome::Failed(e.to_string()),
                }
            }
        }
        Integration::Continuous { ode } => {
            let config = ContinuousConfig::new()
                .with_ode(ode().with_max_steps(MAX_CELL_STEPS)?)
                .with_derivative(cell.derivative.continuous())?
                .with_heading(cell.heading.heading);
            let controller = TrackingController::new(gains)?;
            match simulate_continuous(&robot, &controller, reference.as_ref(), &sim, &config) {
                Ok(run) => CellOutcome::Ran(CellMetrics::new(&run.metrics, run.diverged, run.stats.accepted)),
                Err(e) => CellOutcome::Failed(e.to_string()),
            }
        }
    };
    Ok(CellRun {
        setup: cell.setup(),
        horizon_s: horizon,
        outcome,
        wall_time_s: start_clock.elapsed().as_secs_f64(),
    })
}

/// The cells of `scope` that belong to `shard` (the sweep is one part: its
/// cells are numbered from 0 in [`cells`]' order).
pub fn sweep_jobs(scope: &SweepScope, shard: Shard) -> Vec<Cell> {
    shard.select(cells(scope))
}

/// Runs `shard`'s cells of `scope` in parallel (each cell is serial and
/// deterministic, so the results do not depend on the thread count), in
/// [`cells`]' order.
///
/// # Errors
/// Those of [`run_cell`].
pub fn run_sweep_shard(
    scope: &SweepScope,
    shard: Shard,
    observer: &dyn RunObserver,
) -> Result<SweepResults, ExperimentError> {
    let jobs = sweep_jobs(scope, shard);
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let cells = jobs
        .par_iter()
        .with_max_len(1)
        .map(|cell| {
            let run = run_cell(cell);
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            observer.finished(d, total);
            run
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SweepResults {
        scope: scope.clone(),
        cells,
    })
}
