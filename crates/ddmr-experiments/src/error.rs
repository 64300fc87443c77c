//! The crate's error type.

/// Why an experiment could not run or its report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// The robot model rejected a parameter.
    #[error("invalid robot set-up: {0}")]
    Kinematics(#[from] ddmr_kinematics::KinematicsError),
    /// The controller or simulation rejected a parameter.
    #[error("invalid tracking set-up: {0}")]
    Control(#[from] ddmr_pid_control::ControlError),
    /// The optimizer rejected its bounds or budget.
    #[error("invalid optimizer set-up: {0}")]
    Optimize(#[from] ddmr_metaheuristics::OptimizeError),
    /// A world could not be built.
    #[error("invalid world: {0}")]
    Grid(#[from] ddmr_occupancy_grid::GridError),
    /// A registered planner could not be built for its settings.
    #[error("invalid planner set-up: {0}")]
    Plan(#[from] ddmr_occupancy_grid::PlanError),
    /// A set-up names a planner that no registry has.
    #[error("no registered planner has the id {0:?}; see ddmr_experiments::planning::all_planner_ids")]
    UnknownPlanner(String),
    /// A scenario file could not be read or a world not generated.
    #[error("scenario: {0}")]
    Scenario(#[from] ddmr_scenarios::ScenarioError),
    /// The navigator rejected its set-up.
    #[error("navigation: {0}")]
    Navigation(#[from] ddmr_navigation::NavError),
    /// A set-up names an entry no axis of the set-up sweep has.
    #[error("no {axis} of the set-up sweep has the id {id:?}; see ddmr_experiments::setup_sweep's axes")]
    UnknownSetup {
        /// The axis, e.g. `derivative`.
        axis: &'static str,
        /// The id given.
        id: String,
    },
    /// A gain vector of the wrong length.
    #[error("expected 3 Kanayama gains, got {0}; pass [kx, ky, ktheta]")]
    GainCount(usize),
    /// A figure could not be drawn.
    #[error(transparent)]
    Figure(#[from] crate::figure::FigureError),
    /// Writing an output file failed.
    #[error("could not write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// results.json could not be written or read.
    #[error("results.json: {0}")]
    Json(#[from] serde_json::Error),
    /// A results file that could not be read as results.json.
    #[error("{path} is not a readable results.json: {source}")]
    JsonFile {
        /// The file.
        path: String,
        /// What the JSON parser said.
        source: serde_json::Error,
    },
    /// A run's recording could not be made or written.
    #[error("recording: {0}")]
    Recording(#[from] ddmr_recording::RecordingError),
    /// Shard results that do not merge into one run.
    #[error(transparent)]
    Merge(#[from] crate::shard::MergeError),
}
