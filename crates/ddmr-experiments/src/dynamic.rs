//! Navigation in dynamic worlds: every planner x follower x prediction over
//! seeded DynaBARN-style worlds per difficulty and over scenario files.
//!
//! The set-up is declared in [`DynamicSetup`] before anything runs; the
//! decision rule of the report (which pair is best) is stated in
//! [`report`]. Every run is deterministic (planners seeded from the set-up,
//! no wall-time limits), so the same set-up gives the same results on any
//! machine apart from the wall times.

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use ddmr_kinematics::DiffDrive;
use ddmr_navigation::{NavConfig, NavError, NavigationRecord, Navigator, Outcome, Prediction, find_follower};
use ddmr_occupancy_grid::{PlanLimits, PlannerSettings};
use ddmr_scenarios::{Difficulty, DynaBarn, Scenario};

use crate::ExperimentError;
use crate::tracking::RunObserver;

mod recordings;
pub mod report;

pub use recordings::Recordings;

/// What the navigator assumes about the obstacles' future, by name.
#[derive(Debug, Clone, Copy)]
pub struct PredictionSetup {
    /// Stable identifier (command line, results).
    pub id: &'static str,
    /// Label for tables.
    pub label: &'static str,
    /// Sets the prediction (and its sensing settings) on a configuration.
    pub apply: fn(NavConfig) -> Result<NavConfig, NavError>,
}

/// The true future of every obstacle: the upper bound of any prediction.
pub const ORACLE: PredictionSetup = PredictionSetup {
    id: "oracle",
    label: "oracle",
    apply: |c| Ok(c.with_prediction(Prediction::Exact)),
};

/// The true current velocity, extrapolated on a straight line.
pub const CONSTANT_VELOCITY: PredictionSetup = PredictionSetup {
    id: "constant_velocity",
    label: "true velocity, extrapolated",
    apply: |c| Ok(c.with_prediction(Prediction::ConstantVelocity)),
};

/// Obstacles frozen where they are at each plan.
pub const FROZEN: PredictionSetup = PredictionSetup {
    id: "static",
    label: "frozen",
    apply: |c| Ok(c.with_prediction(Prediction::Static)),
};

/// Positions seen every 0.1 s without noise or range limit, velocities
/// estimated by the navigator's Kalman filter.
pub const OBSERVED: PredictionSetup = PredictionSetup {
    id: "observed",
    label: "observed",
    apply: |c| c.with_prediction(Prediction::Observed).with_sensing_period(0.1),
};

/// As [`OBSERVED`] with Gaussian position noise of 0.1 m per axis (seeded).
pub const OBSERVED_NOISY: PredictionSetup = PredictionSetup {
    id: "observed_noisy",
    label: "observed, 0.1 m noise",
    apply: |c| {
        c.with_prediction(Prediction::Observed)
            .with_sensing_period(0.1)?
            .with_sensing_noise(0.1)
    },
};

/// Every prediction set-up, in table order.
pub const PREDICTIONS: &[PredictionSetup] = &[ORACLE, OBSERVED, OBSERVED_NOISY, CONSTANT_VELOCITY, FROZEN];

/// The prediction set-up registered as `id`.
pub fn find_prediction(id: &str) -> Option<&'static PredictionSetup> {
    PREDICTIONS.iter().find(|p| p.id == id)
}

/// The declared set-up of a dynamic-worlds run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicSetup {
    /// Generated worlds per difficulty.
    pub worlds_per_difficulty: usize,
    /// Base seed of the world generator and the planners.
    pub seed: u64,
    /// Registry ids of the planners.
    pub planners: Vec<String>,
    /// Registry ids of the followers.
    pub followers: Vec<String>,
    /// Ids of the prediction set-ups ([`PREDICTIONS`]).
    pub predictions: Vec<String>,
    /// Scenario files run besides the generated worlds.
    pub files: Vec<PathBuf>,
    /// Wheel-speed limit, rad/s (60: about 2 m/s with the paper's 0.033 m wheels, like a Jackal).
    pub wheel_limit: f64,
    /// Speed along the plan, m/s.
    pub nominal_speed: f64,
    /// Replanning period, s.
    pub replan_period: f64,
    /// How much sooner a periodic replan must arrive to replace a plan that
    /// is still valid, s (`NavConfig::replan_improvement`; `None`: always).
    #[serde(default)]
    pub replan_improvement: Option<f64>,
    /// Iteration budget of RRT* and its variants per plan.
    pub rrt_star_iterations: usize,
    /// Validation distance of the sampling planners, m.
    pub validation_distance: f64,
    /// Linear acceleration limit, m/s² (Nav2's DWB default `acc_lim_x`, 2.5).
    pub max_linear_accel: f64,
    /// Angular acceleration limit, rad/s² (Nav2's DWB default `acc_lim_theta`, 3.2).
    pub max_angular_accel: f64,
}

impl DynamicSetup {
    /// The full set-up: 20 worlds per difficulty, every registered planner
    /// that plans in space-time, every registered follower, every prediction.
    pub fn full() -> Self {
        Self {
            worlds_per_difficulty: 20,
            seed: 1,
            planners: default_planners(),
            followers: ddmr_navigation::FOLLOWERS.iter().map(|f| f.id.to_owned()).collect(),
            predictions: PREDICTIONS.iter().map(|p| p.id.to_owned()).collect(),
            files: Vec::new(),
            wheel_limit: 60.0,
            nominal_speed: 1.5,
            replan_period: 1.0,
            replan_improvement: Some(1.0),
            rrt_star_iterations: 2000,
            validation_distance: 0.05,
            max_linear_accel: 2.5,
            max_angular_accel: 3.2,
        }
    }

    /// The CI set-up: one world per difficulty, Hybrid A* and k-nearest
    /// RRT* (plus SIPP when registered) behind the PID and pure-pursuit
    /// followers (MPPI, [`ddmr_navigation::MPPI`], runs in the full set-up
    /// only: a thousand rollouts every 0.05 s would multiply the CI step's
    /// time), the oracle and the observed prediction.
    pub fn quick() -> Self {
        let planners = ["HybridAStar", "RrtStarKNearest", "SIPP"]
            .into_iter()
            .filter(|id| ddmr_planners::find(id).is_some())
            .map(str::to_owned)
            .collect();
        Self {
            worlds_per_difficulty: 1,
            planners,
            followers: [ddmr_navigation::PID.id, ddmr_navigation::PURE_PURSUIT.id]
                .map(str::to_owned)
                .to_vec(),
            predictions: vec![ORACLE.id.to_owned(), OBSERVED.id.to_owned()],
            ..Self::full()
        }
    }

    /// The navigator's configuration for a scenario with `time_limit`.
    ///
    /// # Errors
    /// [`ExperimentError::Navigation`] for a set-up value the navigator rejects.
    pub fn nav_config(&self, time_limit: f64) -> Result<NavConfig, ExperimentError> {
        Ok(NavConfig::default()
            .with_time_limit(time_limit)?
            .with_nominal_speed(self.nominal_speed)?
            .with_replan_period(Some(self.replan_period))?
            .with_replan_improvement(self.replan_improvement)?
            .with_min_replan_interval(0.2)?
            .with_max_linear_accel(Some(self.max_linear_accel))?
            .with_max_angular_accel(Some(self.max_angular_accel))?)
    }

    /// The planners' settings.
    ///
    /// # Errors
    /// [`ExperimentError::Plan`] for a bad validation distance.
    pub fn planner_settings(&self) -> Result<PlannerSettings, ExperimentError> {
        Ok(PlannerSettings::default()
            .with_validation_distance(self.validation_distance)?
            .with_max_connection_distance(1.0)?)
    }

    /// Per-plan limits of planner `id`.
    pub fn limits(&self, id: &str) -> PlanLimits {
        if crate::planning::RRT_STAR_FAMILY.contains(&id) {
            PlanLimits::new().with_max_iterations(self.rrt_star_iterations)
        } else {
            PlanLimits::new()
        }
    }
}

/// The registered planners that declare they plan in space-time.
fn default_planners() -> Vec<String> {
    ddmr_planners::planners()
        .filter(|e| e.capabilities().is_time_aware())
        .map(|e| e.id.to_owned())
        .collect()
}

/// One world of the run: a generated one or a scenario file.
#[derive(Debug, Clone)]
pub struct DynamicWorld {
    /// Name in tables (`easy-03`, or the file's stem).
    pub name: String,
    /// `"easy"`, `"medium"`, `"hard"` or `"file"`.
    pub group: String,
    /// The scenario.
    pub scenario: Scenario,
}

/// The seed of generated world `index` of `difficulty` under base seed `seed`.
pub fn world_seed(seed: u64, difficulty: Difficulty, index: usize) -> u64 {
    let d = Difficulty::ALL.iter().position(|&x| x == difficulty).unwrap_or(0) as u64;
    seed.wrapping_mul(1_000_003)
        .wrapping_add(d * 10_000)
        .wrapping_add(index as u64)
}

/// The worlds of `setup`: generated ones (the paper's robot radius, 0.05 m
/// cells), then the files in order.
///
/// # Errors
/// [`ExperimentError::Scenario`] for a file that cannot be read or built.
pub fn worlds(setup: &DynamicSetup) -> Result<Vec<DynamicWorld>, ExperimentError> {
    use rand::SeedableRng;
    let generator = DynaBarn::new();
    let mut out = Vec::new();
    for d in Difficulty::ALL {
        for i in 0..setup.worlds_per_difficulty {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(world_seed(setup.seed, d, i));
            let file = generator.generate(d, &mut rng)?;
            out.push(DynamicWorld {
                name: format!("{}-{i:02}", d.name()),
                group: d.name().to_owned(),
                scenario: file.build(None)?,
            });
        }
    }
    for path in &setup.files {
        let scenario = Scenario::load(path)?;
        let stem = path
            .file_stem()
            .map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned());
        out.push(DynamicWorld {
            name: stem,
            group: "file".to_owned(),
            scenario,
        });
    }
    Ok(out)
}

/// One navigation run as recorded in results.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicRun {
    /// World name.
    pub world: String,
    /// `"easy"`, `"medium"`, `"hard"` or `"file"`.
    pub group: String,
    /// Planner id.
    pub planner: String,
    /// Follower id.
    pub follower: String,
    /// Prediction id.
    pub prediction: String,
    /// `"reached"`, `"collided"`, `"timed out"` or `"no path"`.
    pub outcome: String,
    /// For a collision, `"robot moving"` or `"hit while stopped"`.
    pub collision: Option<String>,
    /// Times the safety layer braked.
    pub safety_stops: usize,
    /// Simulated time the run ended, s.
    pub t_end: f64,
    /// Time to the goal, s (reached runs).
    pub time_to_goal: Option<f64>,
    /// Successful replans after the first plan.
    pub replans: usize,
    /// Failed planner calls.
    pub failed_plans: usize,
    /// Planner calls.
    pub plan_calls: usize,
    /// Mean wall time per planner call, ms.
    pub plan_mean_ms: f64,
    /// Longest planner call, ms.
    pub plan_max_ms: f64,
    /// Wall time of the whole run, s.
    pub wall_s: f64,
    /// Smallest gap between the robot disc and an obstacle, m.
    pub min_gap: f64,
    /// Distance driven, m.
    pub traveled: f64,
}

fn to_run(
    w: &DynamicWorld,
    planner: &str,
    follower: &str,
    prediction: &str,
    rec: &NavigationRecord,
    wall: f64,
) -> DynamicRun {
    let outcome = match rec.outcome {
        Outcome::Reached { .. } => "reached",
        Outcome::Collided { .. } => "collided",
        Outcome::TimedOut { .. } => "timed out",
        Outcome::NoPath { .. } => "no path",
        _ => "other",
    };
    DynamicRun {
        world: w.name.clone(),
        group: w.group.clone(),
        planner: planner.to_owned(),
        follower: follower.to_owned(),
        prediction: prediction.to_owned(),
        outcome: outcome.to_owned(),
        collision: rec.outcome.collision_kind().map(str::to_owned),
        safety_stops: rec.safety_events.len(),
        t_end: rec.outcome.time(),
        time_to_goal: rec.time_to_goal(),
        replans: rec.replans(),
        failed_plans: rec.failed_plans,
        plan_calls: rec.planning_time.calls,
        plan_mean_ms: rec.planning_time.mean().as_secs_f64() * 1e3,
        plan_max_ms: rec.planning_time.max.as_secs_f64() * 1e3,
        wall_s: wall,
        min_gap: rec.min_gap(),
        traveled: rec.traveled_length,
    }
}

/// Runs every (world, planner, follower, prediction) of `setup`, in
/// parallel; the runs come out in that nested order.
///
/// # Errors
/// [`ExperimentError::UnknownPlanner`] / [`ExperimentError::UnknownSetup`]
/// for an id no registry has, and any set-up error of the navigator.
pub fn run_dynamic(
    setup: &DynamicSetup,
    worlds: &[DynamicWorld],
    observer: &dyn RunObserver,
) -> Result<Vec<DynamicRun>, ExperimentError> {
    run_dynamic_recorded(setup, worlds, observer, None)
}

/// [`run_dynamic`], writing the [`Recordings`] of every run as it ends
/// (the runs are the same with and without).
///
/// # Errors
/// As [`run_dynamic`], and the recordings' errors.
pub fn run_dynamic_recorded(
    setup: &DynamicSetup,
    worlds: &[DynamicWorld],
    observer: &dyn RunObserver,
    recordings: Option<&Recordings>,
) -> Result<Vec<DynamicRun>, ExperimentError> {
    let mut jobs = Vec::new();
    for (wi, _) in worlds.iter().enumerate() {
        for p in &setup.planners {
            let entry = ddmr_planners::find(p).ok_or_else(|| ExperimentError::UnknownPlanner(p.clone()))?;
            for f in &setup.followers {
                let follower = find_follower(f).ok_or_else(|| ExperimentError::UnknownSetup {
                    axis: "follower",
                    id: f.clone(),
                })?;
                for q in &setup.predictions {
                    let prediction = find_prediction(q).ok_or_else(|| ExperimentError::UnknownSetup {
                        axis: "prediction",
                        id: q.clone(),
                    })?;
                    jobs.push((wi, entry, follower, prediction));
                }
            }
        }
    }
    let robot = DiffDrive::default().with_max_wheel_speed(setup.wheel_limit)?;
    let settings = setup.planner_settings()?;
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    jobs.par_iter()
        .map(|&(wi, entry, follower, prediction)| {
            let w = &worlds[wi];
            let s = &w.scenario;
            let seed = setup.seed.wrapping_mul(7_919).wrapping_add(wi as u64);
            let planner = (entry.build)(&settings, seed)?;
            let config = (prediction.apply)(
                setup
                    .nav_config(s.time_limit())?
                    .with_plan_limits(setup.limits(entry.id)),
            )?;
            let predicted = config.prediction();
            let mut nav = Navigator::new(s.world().clone(), robot, planner)?
                .with_follower((follower.build)(&robot)?)
                .with_config(config)?;
            let clock = Instant::now();
            let rec = nav.run(s.start(), s.goal())?;
            if let Some(r) = recordings {
                r.write(w, [entry.id, follower.id, prediction.id], predicted, &rec)?;
            }
            let run = to_run(
                w,
                entry.id,
                follower.id,
                prediction.id,
                &rec,
                clock.elapsed().as_secs_f64(),
            );
            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            observer.finished(d, total);
            Ok(run)
        })
        .collect()
}

/// What results.json of the dynamic-worlds example holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicResults {
    /// The declared set-up.
    pub setup: DynamicSetup,
    /// Every run.
    pub runs: Vec<DynamicRun>,
}
