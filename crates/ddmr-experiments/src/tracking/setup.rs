//! What a tracking experiment runs: the references, the controllers and the
//! set-up (robot, simulation, budget, gain bounds).

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_metaheuristics::Budget;
use ddmr_pid_control::{Circle, Infinity, Reference, SimConfig, Step};
use serde::{Deserialize, Serialize};

use crate::ExperimentError;
use crate::continuous_tuning::ContinuousTuning;

/// The three reference trajectories of section V.D.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Trajectory {
    /// The step (Tables III, IV; Figs. 11 to 17), our definition: see [`TrackingSetup::step_reference`].
    Step,
    /// The circle of eq. 25 (Tables V, VI; Figs. 18 to 23).
    Circle,
    /// The infinity curve of eq. 26 (Tables VII, VIII; Figs. 24 to 29).
    Infinity,
}

impl Trajectory {
    /// All three, in the paper's order.
    pub const ALL: [Trajectory; 3] = [Trajectory::Step, Trajectory::Circle, Trajectory::Infinity];

    /// Lower-case name used in file names.
    pub fn slug(self) -> &'static str {
        match self {
            Trajectory::Step => "step",
            Trajectory::Circle => "circle",
            Trajectory::Infinity => "infinity",
        }
    }
}

/// Which controller a run tunes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ControllerKind {
    /// The paper's two-loop PID tracker (eq. 14 to 17), six gains.
    Pid,
    /// Kanayama et al. (1990), three gains, our baseline.
    Kanayama,
}

/// Everything a tracking experiment needs, with the paper's values where it gives them.
///
/// Choices where the paper is silent (recorded in docs/paper-reproduction.md):
/// the robot starts at the origin facing +x for all three references; each
/// wheel is limited to 40 rad/s (1.32 m/s at the rim), enough for the step
/// reference's 1 m/s; the simulation step is 0.01 s; every gain is searched
/// in [0, 100] (the paper's tables contain exactly 0 and 100, so those are
/// its bounds); `d_o` = 5 cm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackingSetup {
    /// Seeds per (trajectory, controller, optimizer).
    pub seeds: usize,
    /// Population size (paper: 30).
    pub population: usize,
    /// Iterations (paper: 100).
    pub iterations: usize,
    /// Per-wheel speed limit, rad/s.
    pub wheel_limit: f64,
    /// Upper bound of every gain (lower bound 0).
    pub gain_upper: f64,
    /// Simulation step, s.
    pub dt: f64,
    /// Initial pose of the robot, `[x, y, theta]`.
    pub initial_pose: [f64; 3],
    /// Which trajectories to run.
    pub trajectories: Vec<Trajectory>,
    /// Whether to tune the Kanayama baseline too.
    pub kanayama: bool,
    /// Tune the PID in continuous time under this set-up (`--continuous`;
    /// absent from results.json when the discrete loop tunes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuous: Option<ContinuousTuning>,
}

impl TrackingSetup {
    /// The paper's set-up with `seeds` seeds: population 30, 100 iterations.
    pub fn paper(seeds: usize) -> Self {
        Self {
            seeds,
            population: 30,
            iterations: 100,
            wheel_limit: 40.0,
            gain_upper: 100.0,
            dt: 0.01,
            initial_pose: [0.0; 3],
            trajectories: Trajectory::ALL.to_vec(),
            kanayama: true,
            continuous: None,
        }
    }

    /// A small set-up for CI: population 10, 10 iterations.
    pub fn quick(seeds: usize) -> Self {
        Self {
            population: 10,
            iterations: 10,
            ..Self::paper(seeds)
        }
    }

    /// The step reference: a point advancing along +x at 1 m/s from the
    /// origin that jumps 1 m sideways at t = 1 s; 10 s long. The robot's
    /// lateral position after the jump is the step response.
    pub fn step_reference() -> Step {
        Step::default()
    }

    /// The reference of a trajectory.
    pub fn reference(t: Trajectory) -> Box<dyn Reference + Send + Sync> {
        match t {
            Trajectory::Step => Box::new(Self::step_reference()),
            Trajectory::Circle => Box::new(Circle::paper()),
            Trajectory::Infinity => Box::new(Infinity::paper()),
        }
    }

    /// The robot (the paper's, with the wheel limit).
    ///
    /// # Errors
    /// [`ExperimentError::Kinematics`] for an invalid wheel limit.
    pub fn robot(&self) -> Result<DiffDrive, ExperimentError> {
        Ok(DiffDrive::default().with_max_wheel_speed(self.wheel_limit)?)
    }

    /// The simulation configuration (the stand-off and the wheel model come
    /// from the controller and the plant, [`TrackingSetup::robot`]).
    ///
    /// # Errors
    /// [`ExperimentError`] for an invalid step or pose.
    pub fn sim_config(&self) -> Result<SimConfig, ExperimentError> {
        Ok(SimConfig::default().with_dt(self.dt)?.with_initial_pose(Pose2::new(
            self.initial_pose[0],
            self.initial_pose[1],
            self.initial_pose[2],
        ))?)
    }

    /// The optimizers' budget: the population and the iterations.
    pub(super) fn budget(&self) -> Result<Budget, ExperimentError> {
        Ok(Budget::new(self.population, self.iterations)?)
    }
}
