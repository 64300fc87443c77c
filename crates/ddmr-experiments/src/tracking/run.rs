//! The runner: every (trajectory, controller, optimizer, seed) job of a
//! set-up, or of one shard of it, tuned in parallel, and the record of each
//! optimizer run.

use std::time::Instant;

use ddmr_metaheuristics::{Bounds, Memo, OptimizerEntry};
use ddmr_pid_control::{Kanayama, KanayamaCost, KanayamaGains, TrackingCost};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{ControllerKind, RunMetrics, TrackingSetup, Trajectory, metrics_of, trace_of};
use crate::ExperimentError;
use crate::continuous_tuning::{ContinuousCost, continuous_metrics};
use crate::shard::Shard;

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
    #[serde(with = "crate::json_float")]
    pub cost: f64,
    /// The best gains (six for the PID in the paper's order kp1, ki1, kd1, kp2, ki2, kd2; three for Kanayama).
    #[serde(with = "crate::json_float::vec")]
    pub gains: Vec<f64>,
    /// Best-so-far cost after the initial population and each iteration.
    #[serde(with = "crate::json_float::vec")]
    pub convergence: Vec<f64>,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// Wall time of the optimizer run, s.
    #[serde(with = "crate::json_float")]
    pub wall_time_s: f64,
    /// Metrics of a full simulation with the best gains.
    pub metrics: RunMetrics,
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
