//! The declared axes: one entry per value (docs/paper-reproduction.md,
//! "Declared set-up grid").

use ddmr_pid_control::ode::OdeOptions;
use ddmr_pid_control::{Derivative, HeadingError};

use crate::tracking::{TrackingSetup, Trajectory, paper};

/// How a cell integrates the loop.
#[derive(Debug, Clone, Copy)]
pub enum Integration {
    /// The discrete loop of `ddmr_pid_control::simulate` with step `dt`, s.
    Discrete {
        /// The step, s.
        dt: f64,
    },
    /// The continuous loop of `ddmr_pid_control::simulate_continuous` with the
    /// solver options `ode` gives.
    Continuous {
        /// The options.
        ode: fn() -> OdeOptions,
    },
}

/// One value of the integration axis.
#[derive(Debug)]
pub struct SolverEntry {
    /// Short id, as results.json names it.
    pub id: &'static str,
    /// Name in the report.
    pub label: &'static str,
    /// The integration.
    pub integration: Integration,
    /// Whether `--quick` runs it.
    pub quick: bool,
}

/// The integration axis.
pub static SOLVERS: [SolverEntry; 3] = [
    SolverEntry {
        id: "discrete",
        label: "discrete dt 0.01 s",
        integration: Integration::Discrete { dt: 0.01 },
        quick: true,
    },
    SolverEntry {
        id: "ode45",
        label: "ode45 defaults",
        integration: Integration::Continuous { ode: ode45 },
        quick: true,
    },
    SolverEntry {
        id: "tight",
        label: "continuous tight (1e-10)",
        integration: Integration::Continuous { ode: tight },
        quick: true,
    },
];

fn ode45() -> OdeOptions {
    OdeOptions::ode45()
}

fn tight() -> OdeOptions {
    OdeOptions::tight()
}

/// One value of the derivative axis.
#[derive(Debug)]
pub struct DerivativeEntry {
    /// Short id.
    pub id: &'static str,
    /// Name in the report.
    pub label: &'static str,
    /// The filter coefficient N, 1/s (filter state 0 at the start in
    /// continuous time; time constant 1/N in the discrete PID); `None` for
    /// the ideal derivative (the discrete loop's plain backward difference).
    pub filter_coefficient: Option<f64>,
}

impl DerivativeEntry {
    /// The continuous loop's derivative: Simulink's filtered one (filter
    /// state 0 at the start) or the ideal one.
    pub fn continuous(&self) -> Derivative {
        match self.filter_coefficient {
            Some(n) => Derivative::Filtered {
                n,
                start_at_error: false,
            },
            None => Derivative::Ideal,
        }
    }
}

/// The derivative axis.
pub static DERIVATIVES: [DerivativeEntry; 2] = [
    DerivativeEntry {
        id: "filtered-100",
        label: "filtered N = 100",
        filter_coefficient: Some(ddmr_pid_control::DEFAULT_FILTER_COEFFICIENT),
    },
    DerivativeEntry {
        id: "ideal",
        label: "ideal derivative",
        filter_coefficient: None,
    },
];

/// A horizon rule.
#[derive(Debug, Clone, Copy)]
pub enum Horizon {
    /// A number of the reference's periods (its own duration: step 10 s,
    /// circle 62.83 s, infinity 50 s).
    Periods(f64),
    /// The run length the consistency section implies from the paper's
    /// HBPO row, `ISE / (RMS_pos² + RMS_θ²)`; none for the step.
    Implied,
}

/// One value of the horizon axis.
#[derive(Debug)]
pub struct HorizonEntry {
    /// Short id.
    pub id: &'static str,
    /// Name in the report.
    pub label: &'static str,
    /// The rule.
    pub horizon: Horizon,
    /// Whether `--quick` runs it.
    pub quick: bool,
}

impl HorizonEntry {
    /// The horizon for `trajectory`, s (`None` where the rule gives none).
    pub fn seconds(&self, trajectory: Trajectory) -> Option<f64> {
        match self.horizon {
            Horizon::Periods(k) => TrackingSetup::reference(trajectory).duration().map(|d| k * d),
            Horizon::Implied => paper::implied_horizon(trajectory, paper::HYPOTHESIS),
        }
    }
}

/// The horizon axis.
pub static HORIZONS: [HorizonEntry; 3] = [
    HorizonEntry {
        id: "one-period",
        label: "one period",
        horizon: Horizon::Periods(1.0),
        quick: true,
    },
    HorizonEntry {
        id: "implied",
        label: "implied horizon",
        horizon: Horizon::Implied,
        quick: false,
    },
    HorizonEntry {
        id: "ten-periods",
        label: "10 periods",
        horizon: Horizon::Periods(10.0),
        quick: false,
    },
];

/// One value of the start axis.
#[derive(Debug)]
pub struct StartEntry {
    /// Short id.
    pub id: &'static str,
    /// Name in the report.
    pub label: &'static str,
    /// `false`: the origin facing +x; `true`: the reference's pose at its start.
    pub on_reference: bool,
}

/// The start axis.
pub static STARTS: [StartEntry; 2] = [
    StartEntry {
        id: "origin",
        label: "at the origin",
        on_reference: false,
    },
    StartEntry {
        id: "on-reference",
        label: "on the reference",
        on_reference: true,
    },
];

/// One value of the wheel-limit axis.
#[derive(Debug)]
pub struct WheelEntry {
    /// Short id.
    pub id: &'static str,
    /// Name in the report.
    pub label: &'static str,
    /// The per-wheel limit, rad/s (`None`: unlimited).
    pub limit: Option<f64>,
    /// Whether `--quick` runs it.
    pub quick: bool,
}

/// The wheel-limit axis.
pub static WHEELS: [WheelEntry; 2] = [
    WheelEntry {
        id: "40",
        label: "wheels <= 40 rad/s",
        limit: Some(40.0),
        quick: true,
    },
    WheelEntry {
        id: "none",
        label: "no wheel limit",
        limit: None,
        quick: false,
    },
];

/// One value of the heading-error axis.
#[derive(Debug)]
pub struct HeadingEntry {
    /// Short id.
    pub id: &'static str,
    /// Name in the report.
    pub label: &'static str,
    /// How the heading error is formed.
    pub heading: HeadingError,
    /// Whether `--quick` runs it.
    pub quick: bool,
}

/// The heading-error axis.
pub static HEADINGS: [HeadingEntry; 2] = [
    HeadingEntry {
        id: "wrapped",
        label: "heading error wrapped",
        heading: HeadingError::Wrapped,
        quick: true,
    },
    HeadingEntry {
        id: "unwrapped",
        label: "heading error unwrapped",
        heading: HeadingError::Unwrapped,
        quick: false,
    },
];
