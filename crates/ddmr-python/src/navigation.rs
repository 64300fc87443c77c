//! `navigate` and `NavigationRecord`: the closed loop on a scenario.

use ddmr_kinematics::DiffDrive;
use ddmr_navigation::{NavConfig, NavigationRecord, Navigator, Prediction, SafetyReason, find_follower};
use ddmr_occupancy_grid::{Goal, World};
use ddmr_recording::Recording;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::rows_array;
use crate::errors::{Result, invalid};
use crate::planning::PyPlanner;
use crate::scenario::PyScenario;

fn prediction(name: &str) -> Result<Prediction> {
    match name {
        "oracle" | "exact" => Ok(Prediction::Exact),
        "observed" => Ok(Prediction::Observed),
        "constant_velocity" => Ok(Prediction::ConstantVelocity),
        "static" => Ok(Prediction::Static),
        _ => Err(invalid(format!(
            "prediction must be \"oracle\", \"observed\", \"constant_velocity\" or \"static\", got {name:?}"
        ))),
    }
}

/// The record of one navigation run (:func:`navigate`).
#[pyclass(name = "NavigationRecord", module = "ddmr", frozen)]
pub(crate) struct PyNavigationRecord {
    inner: NavigationRecord,
    /// The world, goal and prediction of the run, for the recordings.
    world: World,
    goal: Goal,
    prediction: Prediction,
}

impl PyNavigationRecord {
    fn recording(&self, trees: bool) -> Result<Recording<'_>> {
        Ok(Recording::new(&self.world, &self.inner)?
            .with_goal(&self.goal)
            .with_prediction(self.prediction)
            .with_trees(trees))
    }
}

#[pymethods]
impl PyNavigationRecord {
    /// ``"reached"``, ``"collided"``, ``"timed out"`` or ``"no path"``.
    #[getter]
    fn outcome(&self) -> &'static str {
        self.inner.outcome.name()
    }

    /// For a collision, ``"robot moving"`` or ``"hit while stopped"``; else ``None``.
    #[getter]
    fn collision(&self) -> Option<&'static str> {
        self.inner.outcome.collision_kind()
    }

    /// Simulated time the run ended, seconds.
    #[getter]
    fn t_end(&self) -> f64 {
        self.inner.outcome.time()
    }

    /// Seconds from the start to the goal, ``None`` if not reached.
    #[getter]
    fn time_to_goal(&self) -> Option<f64> {
        self.inner.time_to_goal()
    }

    /// The trajectory as an ``N x 7`` array of ``(t, x, y, theta, v, omega, clearance)``.
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self
            .inner
            .trajectory
            .iter()
            .flat_map(|s| {
                [
                    s.t,
                    s.pose.x,
                    s.pose.y,
                    s.pose.theta,
                    s.twist.v,
                    s.twist.omega,
                    s.clearance,
                ]
            })
            .collect();
        rows_array(py, flat, 7)
    }

    /// Successful plans, the first included.
    #[getter]
    fn plans(&self) -> usize {
        self.inner.plans.len()
    }

    /// Successful replans after the first plan.
    #[getter]
    fn replans(&self) -> usize {
        self.inner.replans()
    }

    /// Failed planner calls.
    #[getter]
    fn failed_plans(&self) -> usize {
        self.inner.failed_plans
    }

    /// The safety layer's interventions as ``(t, until, reason)`` tuples
    /// (``until`` ``None`` when the run ended first; ``reason``
    /// ``"moving obstacle"`` or ``"static map"``).
    #[getter]
    fn safety_events(&self) -> Vec<(f64, Option<f64>, &'static str)> {
        self.inner
            .safety_events
            .iter()
            .map(|e| {
                let why = match e.reason {
                    SafetyReason::StaticMap { .. } => "static map",
                    _ => "moving obstacle",
                };
                (e.t, e.until, why)
            })
            .collect()
    }

    /// Mean wall time of a planner call, seconds.
    #[getter]
    fn planning_time_mean(&self) -> f64 {
        self.inner.planning_time.mean().as_secs_f64()
    }

    /// Longest planner call, seconds.
    #[getter]
    fn planning_time_max(&self) -> f64 {
        self.inner.planning_time.max.as_secs_f64()
    }

    /// Distance driven, metres.
    #[getter]
    fn traveled_length(&self) -> f64 {
        self.inner.traveled_length
    }

    /// Smallest gap between the robot disc and any obstacle, metres (negative: contact).
    #[getter]
    fn min_gap(&self) -> f64 {
        self.inner.min_gap()
    }

    /// The whole record as JSON (the Rust `NavigationRecord`'s serde form).
    fn to_json(&self) -> Result<String> {
        serde_json::to_string(&self.inner).map_err(|e| invalid(format!("cannot write the record: {e}")))
    }

    /// Writes the run as an MCAP file (Foxglove's schemas, JSON encoding,
    /// stamped in the run's clock; ``trees=True`` adds the planner trees),
    /// through a temporary file renamed into place. Raises
    /// :class:`InvalidInput` for a record without samples and
    /// :class:`MapIoError` (an ``OSError``) for a path that cannot be written.
    #[pyo3(signature = (path, *, trees = false))]
    fn to_mcap(&self, py: Python<'_>, path: std::path::PathBuf, trees: bool) -> Result<()> {
        let rec = self.recording(trees)?;
        py.detach(|| rec.write_mcap(&path))?;
        Ok(())
    }

    /// Writes the run as one self-contained animated HTML page (no
    /// network: play/pause, speed, time slider, timeline of replans and
    /// safety stops), through a temporary file renamed into place; errors
    /// as :meth:`to_mcap`.
    #[pyo3(signature = (path, *, trees = false))]
    fn to_html(&self, py: Python<'_>, path: std::path::PathBuf, trees: bool) -> Result<()> {
        let rec = self.recording(trees)?;
        py.detach(|| rec.write_html(&path))?;
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "NavigationRecord(outcome={:?}, t_end={}, plans={}, safety_events={})",
            self.inner.outcome.name(),
            self.inner.outcome.time(),
            self.inner.plans.len(),
            self.inner.safety_events.len()
        )
    }
}

/// Drives the paper's robot (wheels limited to ``wheel_limit`` rad/s)
/// through ``scenario`` with ``planner`` and the follower ``follower``
/// (``"pid"``, ``"pure_pursuit"`` or ``"mppi"``), predicting the obstacles as
/// ``prediction`` says (``"oracle"``, ``"observed"``,
/// ``"constant_velocity"``, ``"static"``). ``config`` is a dict of the Rust
/// ``NavConfig`` settings by name (e.g. ``{"nominal_speed": 1.5,
/// "sensing_noise": 0.1}``), each validated as its setter does; the
/// scenario's time limit applies unless ``config`` sets ``time_limit``.
/// The same arguments give the same record, bit for bit.
#[pyfunction]
#[pyo3(signature = (scenario, planner, *, follower = "pid", prediction = "observed", wheel_limit = 60.0, config = None))]
pub(crate) fn navigate(
    py: Python<'_>,
    scenario: PyRef<'_, PyScenario>,
    mut planner: PyRefMut<'_, PyPlanner>,
    follower: &str,
    prediction: &str,
    wheel_limit: f64,
    config: Option<Bound<'_, PyDict>>,
) -> Result<PyNavigationRecord> {
    let drive = DiffDrive::default().with_max_wheel_speed(wheel_limit)?;
    let entry = find_follower(follower).ok_or_else(|| {
        let ids: Vec<&str> = ddmr_navigation::FOLLOWERS.iter().map(|f| f.id).collect();
        invalid(format!(
            "no follower {follower:?}; registered followers: {}",
            ids.join(", ")
        ))
    })?;
    let s = &scenario.inner;
    let mut cfg = NavConfig::default().with_time_limit(s.time_limit())?;
    if let Some(dict) = config {
        let dict = dict.copy()?;
        if !dict.contains("time_limit")? {
            dict.set_item("time_limit", s.time_limit())?;
        }
        let text: String = py.import("json")?.call_method1("dumps", (dict,))?.extract()?;
        cfg = serde_json::from_str(&text).map_err(|e| invalid(format!("config: {e}")))?;
    }
    let predicted = self::prediction(prediction)?;
    let cfg = cfg.with_prediction(predicted);
    let world = s.world().clone();
    let (start, goal) = (s.start(), s.goal().clone());
    let (world_kept, goal_kept) = (world.clone(), goal.clone());
    let built = (entry.build)(&drive)?;
    let planner = &mut *planner.inner;
    let record = py.detach(move || -> Result<NavigationRecord> {
        let mut nav = Navigator::new(world, drive, planner)?
            .with_follower(built)
            .with_config(cfg)?;
        Ok(nav.run(start, &goal)?)
    })?;
    Ok(PyNavigationRecord {
        inner: record,
        world: world_kept,
        goal: goal_kept,
        prediction: predicted,
    })
}
