//! The trajectory-tracking experiments of paper section V.D (Tables III to
//! VIII, Figs. 11 to 29): six optimizers tune the paper's two PIDs (six
//! gains) and, beyond the paper, Kanayama's controller (three gains), on the
//! step, circle and infinity references, over many seeds.

use std::time::Instant;

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_metaheuristics::{Bounds, Budget, Memo, OptimizerEntry};
use ddmr_pid_control::{
    Circle, Infinity, Kanayama, KanayamaCost, KanayamaGains, Reference, SimConfig, Step, Trace, TrackingController,
    TrackingCost, TrackingGains, simulate, step_metrics,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ExperimentError;
use crate::continuous_tuning::{ContinuousCost, ContinuousTuning, continuous_metrics};
use crate::shard::Shard;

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

    fn budget(&self) -> Result<Budget, ExperimentError> {
        Ok(Budget::new(self.population, self.iterations)?)
    }
}

/// The metrics of one tuned controller, from one full simulation with its gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// The paper's ISE (eq. 24) of the PID's error signals over the run.
    #[serde(with = "crate::jsonf64")]
    pub ise: f64,
    /// Mean |theta_r - theta|, rad.
    #[serde(with = "crate::jsonf64")]
    pub mean_abs_theta_error: f64,
    /// RMS of theta_r - theta, rad.
    #[serde(with = "crate::jsonf64")]
    pub rms_theta_error: f64,
    /// Mean distance to the reference point, m.
    #[serde(with = "crate::jsonf64")]
    pub mean_position_error: f64,
    /// RMS distance to the reference point, m.
    #[serde(with = "crate::jsonf64")]
    pub rms_position_error: f64,
    /// Step only: |1 m - final lateral offset|, m.
    #[serde(with = "crate::jsonf64::option")]
    pub steady_state_error: Option<f64>,
    /// Step only: overshoot, % of the step.
    #[serde(with = "crate::jsonf64::option")]
    pub overshoot_percent: Option<f64>,
    /// Step only: 10-90% rise time, s.
    #[serde(with = "crate::jsonf64::option")]
    pub rise_time: Option<f64>,
    /// Step only: 2% settling time, s.
    #[serde(with = "crate::jsonf64::option")]
    pub settling_time: Option<f64>,
    /// Mean applied linear velocity (after the wheel limit), m/s.
    #[serde(with = "crate::jsonf64")]
    pub mean_v: f64,
    /// Mean applied angular velocity (after the wheel limit), rad/s.
    #[serde(with = "crate::jsonf64")]
    pub mean_omega: f64,
}

/// One optimizer run: what it found and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackingRun {
    /// The reference.
    pub trajectory: Trajectory,
    /// The controller tuned.
    pub controller: ControllerKind,
    /// The optimizer's name.
    pub algorithm: String,
    /// The seed of its `ChaCha8Rng`.
    pub seed: u64,
    /// The best cost found (the controller's own tuning objective).
    #[serde(with = "crate::jsonf64")]
    pub cost: f64,
    /// The best gains (six for the PID in the paper's order kp1, ki1, kd1, kp2, ki2, kd2; three for Kanayama).
    #[serde(with = "crate::jsonf64::vec")]
    pub gains: Vec<f64>,
    /// Best-so-far cost after the initial population and each iteration.
    #[serde(with = "crate::jsonf64::vec")]
    pub convergence: Vec<f64>,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// Wall time of the optimizer run, s.
    #[serde(with = "crate::jsonf64")]
    pub wall_time_s: f64,
    /// Metrics of a full simulation with the best gains.
    pub metrics: RunMetrics,
}

/// Simulates `controller` with the set-up's robot and returns the trace.
///
/// # Errors
/// [`ExperimentError`] if the simulation cannot be configured.
pub fn trace_of(
    setup: &TrackingSetup,
    trajectory: Trajectory,
    controller: ControllerKind,
    gains: &[f64],
) -> Result<Trace, ExperimentError> {
    let robot = setup.robot()?;
    let reference = TrackingSetup::reference(trajectory);
    let config = setup.sim_config()?;
    let trace = match controller {
        ControllerKind::Pid => {
            let g = TrackingGains::try_from(gains)?;
            let mut c = TrackingController::new(g)?;
            simulate(&robot, &mut c, reference.as_ref(), &config)?
        }
        ControllerKind::Kanayama => {
            let arr: [f64; 3] = gains.try_into().map_err(|_| ExperimentError::GainCount(gains.len()))?;
            let mut c = Kanayama::new(KanayamaGains::from(arr))?.with_drive(robot);
            simulate(&robot, &mut c, reference.as_ref(), &config)?
        }
    };
    Ok(trace)
}

/// The body velocity the wheels actually produced at a sample (the
/// controller's command after the wheel limit).
pub fn applied_twist(robot: &DiffDrive, sample: &ddmr_pid_control::TraceSample) -> ddmr_kinematics::Twist {
    robot.to_twist(sample.wheels)
}

/// The metrics of a simulation trace (velocities as applied by `robot`'s wheels).
pub fn metrics_of(robot: &DiffDrive, trajectory: Trajectory, trace: &Trace) -> RunMetrics {
    let m = trace.metrics();
    let n = trace.samples().len().max(1) as f64;
    let mean_v = trace.samples().iter().map(|s| applied_twist(robot, s).v).sum::<f64>() / n;
    let mean_omega = trace
        .samples()
        .iter()
        .map(|s| applied_twist(robot, s).omega)
        .sum::<f64>()
        / n;
    let mut out = RunMetrics {
        ise: if trace.diverged() { f64::INFINITY } else { m.ise },
        mean_abs_theta_error: m.mean_abs_heading_error,
        rms_theta_error: m.rms_heading_error,
        mean_position_error: m.mean_position_error,
        rms_position_error: m.rms_position_error,
        steady_state_error: None,
        overshoot_percent: None,
        rise_time: None,
        settling_time: None,
        mean_v,
        mean_omega,
    };
    if trajectory == Trajectory::Step {
        let step = TrackingSetup::step_reference();
        let (t, y) = step.response(trace.samples().iter().map(|s| (s.t, s.pose)));
        if let Ok(sm) = step_metrics(&t, &y, 0.0, step.height()) {
            out.steady_state_error = Some(sm.steady_state_error);
            out.overshoot_percent = Some(sm.overshoot_percent);
            out.rise_time = sm.rise_time;
            out.settling_time = sm.settling_time;
        }
    }
    out
}

/// A progress callback: called once per finished optimizer run with (done, total).
pub trait RunObserver: Sync {
    /// One more run finished.
    fn finished(&self, done: usize, total: usize);
}

impl RunObserver for () {
    fn finished(&self, _done: usize, _total: usize) {}
}

impl<F: Fn(usize, usize) + Sync> RunObserver for F {
    fn finished(&self, done: usize, total: usize) {
        self(done, total);
    }
}

fn seed_for(trajectory: Trajectory, seed: usize) -> u64 {
    // The same seed for every optimizer and controller of one trajectory
    // (common random numbers), different across trajectories.
    1_000_003 * (trajectory as u64 + 1) + seed as u64
}

/// Runs every (trajectory, controller, optimizer, seed) of `setup`, the runs in parallel
/// (each optimizer evaluates serially, so results do not depend on the thread count).
/// The optimizers are every entry of [`ddmr_metaheuristics::registry()`] with its
/// default parameters, in registration order: a newly registered optimizer
/// runs here (and appears in the report) without an edit to this crate.
///
/// # Errors
/// [`ExperimentError`] if the set-up is invalid.
pub fn run_tracking(setup: &TrackingSetup, observer: &dyn RunObserver) -> Result<Vec<TrackingRun>, ExperimentError> {
    run_tracking_shard(setup, Shard::WHOLE, observer)
}

/// One tracking job: (trajectory, controller, optimizer, seed index).
pub(crate) type TrackingJob = (Trajectory, ControllerKind, &'static OptimizerEntry, usize);

/// The jobs of `setup` that belong to `shard`, in the order a whole run makes
/// them: per trajectory, per controller, per optimizer, per seed. Each
/// trajectory is a part: its jobs are numbered from 0 for [`Shard::owns`].
pub(crate) fn tracking_jobs(setup: &TrackingSetup, shard: Shard) -> Vec<TrackingJob> {
    let mut jobs = Vec::new();
    for &t in &setup.trajectories {
        let mut part = Vec::new();
        let mut kinds = vec![ControllerKind::Pid];
        if setup.kanayama {
            kinds.push(ControllerKind::Kanayama);
        }
        for kind in kinds {
            for entry in ddmr_metaheuristics::registry() {
                for seed in 0..setup.seeds {
                    part.push((t, kind, entry, seed));
                }
            }
        }
        jobs.extend(shard.select(part));
    }
    jobs
}

/// [`run_tracking`] for the jobs of one `shard` only (see [`crate::shard`]):
/// the runs come out in the whole run's order, each identical to the whole
/// run's apart from its wall time.
///
/// # Errors
/// [`ExperimentError`] if the set-up is invalid.
pub fn run_tracking_shard(
    setup: &TrackingSetup,
    shard: Shard,
    observer: &dyn RunObserver,
) -> Result<Vec<TrackingRun>, ExperimentError> {
    let budget = setup.budget()?;
    let robot = setup.robot()?;
    let config = setup.sim_config()?;
    let jobs = tracking_jobs(setup, shard);
    // One cost per trajectory and controller, memoised and shared by all of
    // its runs: the costs are deterministic, so a point that an optimizer
    // evaluates again (candidates clamped onto the same corner of the
    // bounds, in one run or in several) is answered from memory with the
    // value it would get anyway. Runs are the same, bit for bit.
    // Built from the jobs themselves, so every job finds its cost below.
    // The continuous-time costs borrow their reference, kept here.
    let mut references = std::collections::BTreeMap::new();
    for &(t, _, _, _) in &jobs {
        references.entry(t).or_insert_with(|| TrackingSetup::reference(t));
    }
    let mut pid_costs = std::collections::BTreeMap::new();
    let mut continuous_costs = std::collections::BTreeMap::new();
    let mut kanayama_costs = std::collections::BTreeMap::new();
    for &(t, kind, _, _) in &jobs {
        let reference = references[&t].as_ref();
        match (&setup.continuous, kind) {
            (None, ControllerKind::Pid) if !pid_costs.contains_key(&t) => {
                pid_costs.insert(t, Memo::new(TrackingCost::new(robot, reference, &config)?));
            }
            (Some(c), ControllerKind::Pid) if !continuous_costs.contains_key(&t) => {
                continuous_costs.insert(t, Memo::new(ContinuousCost::new(robot, reference, config, c.config()?)));
            }
            _ => {}
        }
        if kind == ControllerKind::Kanayama && !kanayama_costs.contains_key(&t) {
            let cost = KanayamaCost::new(robot, reference, &config)?
                .with_template(Kanayama::new(KanayamaGains::default())?.with_drive(robot));
            kanayama_costs.insert(t, Memo::new(cost));
        }
    }
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let results: Result<Vec<TrackingRun>, ExperimentError> = jobs
        .par_iter()
        .map(|&(t, kind, entry, seed)| {
            let optimizer = entry.optimizer();
            let reference = TrackingSetup::reference(t);
            let dim = if kind == ControllerKind::Pid { 6 } else { 3 };
            let bounds = Bounds::uniform(dim, 0.0, setup.gain_upper)?;
            let mut rng = ChaCha8Rng::seed_from_u64(seed_for(t, seed));
            let start = Instant::now();
            let result = match kind {
                ControllerKind::Pid => match &setup.continuous {
                    Some(_) => optimizer.minimize(&continuous_costs[&t], &bounds, &budget, &mut rng)?,
                    None => {
                        // The cost is an `Objective` (pid-control's `metaheuristics`
                        // feature): each population's new points go to its SIMD
                        // batch kernel.
                        optimizer.minimize(&pid_costs[&t], &bounds, &budget, &mut rng)?
                    }
                },
                ControllerKind::Kanayama => optimizer.minimize(&kanayama_costs[&t], &bounds, &budget, &mut rng)?,
            };
            let wall = start.elapsed().as_secs_f64();
            let metrics = match (&setup.continuous, kind) {
                (Some(c), ControllerKind::Pid) => {
                    let cost = ContinuousCost::new(robot, reference.as_ref(), config, c.config()?);
                    continuous_metrics(&cost, &result.best_position)
                }
                _ => metrics_of(&robot, t, &trace_of(setup, t, kind, &result.best_position)?),
            };
            let run = TrackingRun {
                trajectory: t,
                controller: kind,
                algorithm: optimizer.name().to_string(),
                seed: seed as u64,
                cost: result.best_value,
                gains: result.best_position.clone(),
                convergence: result.convergence(),
                evaluations: result.evaluations,
                wall_time_s: wall,
                metrics,
            };
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            observer.finished(d, total);
            Ok(run)
        })
        .collect();
    results
}

/// The paper's published gains (Tables III, VI, VIII) and costs (Tables IV,
/// V, VII), for checking them against our simulation.
pub mod paper {
    use ddmr_pid_control::TrackingGains;

    use super::Trajectory;

    /// Optimizer names in the paper's table order: the rows of every table
    /// below. Published data, keyed by these names; which optimizers run
    /// comes from [`ddmr_metaheuristics::registry()`], not from here.
    pub const ALGORITHMS: [&str; 6] = ["BWOA", "SSA", "CSA", "FPA", "PSO", "HBPO"];

    /// The optimizer whose superiority is the paper's hypothesis ("HBPO
    /// tunes the PIDs better", "HBPO converges faster").
    pub const HYPOTHESIS: &str = "HBPO";

    /// The row of `algorithm` in the paper's tables, if the paper has one.
    pub fn row(algorithm: &str) -> Option<usize> {
        ALGORITHMS.iter().position(|a| *a == algorithm)
    }

    /// The entry of `algorithm` in one of the per-algorithm tables below,
    /// or `None` where the paper has no value for it: for example
    /// `of(ise(Trajectory::Step), "HBPO")` is `Some(7.793504)`.
    pub fn of<T>(table: [T; 6], algorithm: &str) -> Option<T> {
        let i = row(algorithm)?;
        table.into_iter().nth(i)
    }

    /// Tuned gains `[kp1, ki1, kd1, kp2, ki2, kd2]` per algorithm (paper order).
    pub fn gains(t: Trajectory) -> [[f64; 6]; 6] {
        match t {
            // Table III
            Trajectory::Step => [
                [100.0, 100.0, 0.0, 45.6146, 0.0, 100.0],
                [42.9632, 50.3425, 20.0289, 62.7554, 1.8723, 81.7839],
                [11.9689, 50.9254, 0.0, 39.0076, 0.8895, 86.9655],
                [55.3151, 88.8281, 10.0719, 66.0847, 1.4761, 88.9655],
                [94.3493, 60.3425, 20.4682, 57.2069, 0.0, 100.0],
                // HBPO: the preset of pid-control, the one copy of these numbers.
                TrackingGains::paper_hbpo_step().to_array(),
            ],
            // Table VI
            Trajectory::Circle => [
                [4.9523, 3.5044, 0.5044, 7.6460, 4.9261, 0.0],
                [0.0, 15.3075, 57.6537, 74.3207, 79.0809, 78.2815],
                [0.0, 12.0816, 3.6663, 71.8918, 3.4893, 57.4392],
                [98.4396, 24.9320, 49.1363, 97.8517, 93.0542, 93.4386],
                [3.1701, 11.0525, 95.5090, 52.6500, 9.5805, 52.8107],
                TrackingGains::paper_hbpo_circle().to_array(),
            ],
            // Table VIII
            Trajectory::Infinity => [
                [29.9948, 82.8134, 92.1403, 22.7539, 9.0083, 92.1403],
                [16.9525, 10.1654, 5.9273, 7.2740, 12.0810, 17.6589],
                [11.6308, 5.2432, 71.1011, 69.7079, 13.3668, 2.4071],
                [42.2155, 6.0082, 58.6787, 17.1339, 3.0096, 85.0459],
                [76.5364, 13.5711, 97.9813, 67.6214, 87.9217, 5.7824],
                TrackingGains::paper_hbpo_infinity().to_array(),
            ],
        }
    }

    /// The published cost (ISE) per algorithm (Tables IV, V, VII).
    pub fn ise(t: Trajectory) -> [f64; 6] {
        match t {
            Trajectory::Step => [7.794938, 7.796996, 7.793578, 7.795929, 7.795727, 7.793504],
            Trajectory::Circle => [
                178.3209477,
                178.4514863,
                177.5024909,
                182.1830604,
                179.054176,
                177.3844145,
            ],
            Trajectory::Infinity => [
                110.1105399,
                120.9838025,
                114.5678863,
                116.7042237,
                114.0221917,
                110.1002824,
            ],
        }
    }

    /// Published computation time per optimizer run, s (Tables IV, V, VII).
    pub fn computation_time(t: Trajectory) -> [f64; 6] {
        match t {
            Trajectory::Step => [
                207.5861311,
                205.8857722,
                191.3467333,
                188.1626445,
                187.2791222,
                188.7617778,
            ],
            Trajectory::Circle => [
                210.6478667,
                237.7954556,
                203.5981778,
                200.9670556,
                225.2624778,
                213.9983889,
            ],
            Trajectory::Infinity => [229.3048556, 218.3599, 224.4454778, 204.961556, 215.9737222, 219.2750444],
        }
    }

    /// Published (mean |theta err|, RMS theta err, mean position err, RMS position err)
    /// per algorithm, circle and infinity only (Tables V, VII).
    pub fn errors(t: Trajectory) -> Option<[[f64; 4]; 6]> {
        match t {
            Trajectory::Step => None,
            Trajectory::Circle => Some([
                [0.010344, 0.0392, 0.077, 0.42023],
                [9.755e-3, 0.0783, 0.070955, 0.420155],
                [5.644e-3, 0.01828, 0.07851, 0.420955],
                [0.014711, 0.203044, 0.09808, 0.441666],
                [0.013466, 0.10554, 0.06951, 0.420788],
                [4.8e-3, 0.018166, 0.06788, 0.421388],
            ]),
            Trajectory::Infinity => Some([
                [5.844e-3, 0.016455, 0.10622, 0.48164],
                [0.014055, 0.035766, 0.115211, 0.49222],
                [0.02006, 0.034533, 0.129911, 0.48838],
                [0.01357, 0.041133, 0.105355, 0.48193],
                [5.677e-3, 0.021477, 0.1074, 0.481588],
                [7.955e-3, 0.01984, 0.105344, 0.47707],
            ]),
        }
    }

    /// The run length, s, that `algorithm`'s row of Table V or VII implies
    /// through eq. 24 with `e_d` ≈ the position error and `e_theta` ≈ the
    /// heading error: `ISE / (RMS_pos² + RMS_θ²)`. `None` for the step
    /// (Table IV gives no RMS error) or an algorithm the paper lacks.
    pub fn implied_horizon(t: Trajectory, algorithm: &str) -> Option<f64> {
        let [_, rms_th, _, rms_pos] = of(errors(t)?, algorithm)?;
        Some(of(ise(t), algorithm)? / (rms_pos * rms_pos + rms_th * rms_th))
    }

    /// Published step metrics (steady-state error, overshoot %, rise time) per algorithm (Table IV).
    pub const STEP_METRICS: [[f64; 3]; 6] = [
        [2.140e-04, 0.012, 1.2726],
        [5.716e-05, 0.089, 1.2724],
        [1.204e-05, 0.03, 1.2696],
        [2.115e-05, 0.02, 1.2674],
        [5.340e-05, 9e-3, 1.2681],
        [6.223e-06, 0.028, 1.2701],
    ];
}
