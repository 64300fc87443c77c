//! `Planner`: a registered planner by id, or one planner configured by
//! keyword arguments, and its `plan`.

use std::time::Duration;

use ddmr_grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr_hybrid_astar::{HybridAStar, HybridAStarConfig, MotionModel, SmootherConfig};
use ddmr_occupancy_grid::{PlanRequest, Planner, PlannerSettings, find_planner};
use ddmr_sampling_planners::{BiRrt, BiRrtConfig, Rrt, RrtConfig, RrtStar, RrtStarConfig};
use pyo3::prelude::*;

use super::registry::{Shared, registries};
use super::{PyPath, PyPlan, PyPlanStats};
use crate::convert::pose;
use crate::errors::{Error, Result, invalid};
use crate::grid::PyWorld;

/// A path planner: one of the registered planners (see :func:`planners`),
/// seeded at construction. Randomised planners keep their RNG between
/// calls, so a second :meth:`plan` continues the random stream; build a new
/// planner with the same seed to repeat a plan.
///
/// ``Planner(id)`` builds a registered planner with its documented defaults
/// and the two per-world distances; :meth:`rrt`, :meth:`birrt`,
/// :meth:`rrt_star` and :meth:`hybrid_astar` take every configuration field
/// as a keyword argument (``None`` keeps the Rust default).
#[pyclass(name = "Planner", module = "ddmr")]
pub(crate) struct PyPlanner {
    pub(crate) inner: Box<dyn Planner + Send + Sync>,
    id: String,
}

/// `$config.$method(v)?` for each `Some(v)`; after `infallible:`,
/// `$config.$method(v)` (the setters that cannot fail).
macro_rules! set_opt {
    ($config:ident, $($method:ident($value:expr)),* $(,)?) => {
        $(if let Some(v) = $value {
            $config = $config.$method(v)?;
        })*
    };
    ($config:ident, infallible: $($method:ident($value:expr)),* $(,)?) => {
        $(if let Some(v) = $value {
            $config = $config.$method(v);
        })*
    };
}

/// The grid planners' configuration with an optional cost penalty.
fn grid_config(cost_penalty: Option<f64>) -> Result<GridSearchConfig> {
    let mut c = GridSearchConfig::default();
    set_opt!(c, with_cost_penalty(cost_penalty));
    Ok(c)
}

impl PyPlanner {
    fn boxed(inner: impl Planner + Send + Sync + 'static, id: &str) -> Self {
        Self {
            inner: Box::new(inner),
            id: id.to_owned(),
        }
    }
}

#[pymethods]
impl PyPlanner {
    /// A registered planner by id (``"Rrt"``, ``"BiRrt"``, ``"RrtStar"``,
    /// ``"HybridAStar"``, ``"StraightLine"``) with its defaults, seeded with
    /// ``seed``; ``validation_distance`` and ``max_connection_distance``
    /// (metres) are the per-world distances the registry passes to every planner.
    #[new]
    #[pyo3(signature = (id = "BiRrt", *, seed = 0, validation_distance = None, max_connection_distance = None))]
    fn new(
        id: &str,
        seed: u64,
        validation_distance: Option<f64>,
        max_connection_distance: Option<f64>,
    ) -> Result<Self> {
        let Some(entry) = find_planner(&registries(), id) else {
            let ids: Vec<&str> = registries().iter().flat_map(|r| r.iter()).map(|e| e.id).collect();
            return Err(invalid(format!(
                "no planner {id:?}; registered planners: {}",
                ids.join(", ")
            )));
        };
        let mut settings = PlannerSettings::default();
        set_opt!(
            settings,
            with_validation_distance(validation_distance),
            with_max_connection_distance(max_connection_distance),
        );
        let planner = (entry.build)(&settings, seed)?;
        let name = planner.name().to_owned();
        Ok(Self {
            inner: Box::new(Shared {
                planner: std::sync::Mutex::new(planner),
                name,
            }),
            id: entry.id.to_owned(),
        })
    }

    /// LaValle's RRT with goal bias (MATLAB ``plannerRRT``).
    #[staticmethod]
    #[pyo3(signature = (*, seed = 0, max_connection_distance = None, validation_distance = None, max_nodes = None, shortcut = None, goal_bias = None))]
    fn rrt(
        seed: u64,
        max_connection_distance: Option<f64>,
        validation_distance: Option<f64>,
        max_nodes: Option<usize>,
        shortcut: Option<bool>,
        goal_bias: Option<f64>,
    ) -> Result<Self> {
        let mut c = RrtConfig::default();
        set_opt!(
            c,
            with_max_connection_distance(max_connection_distance),
            with_validation_distance(validation_distance),
            with_max_nodes(max_nodes),
            with_goal_bias(goal_bias),
        );
        set_opt!(c, infallible: with_shortcut(shortcut));
        Ok(Self::boxed(Rrt::with_seed(c, seed), "Rrt"))
    }

    /// RRT-Connect (MATLAB ``plannerBiRRT``), with the greedy connect heuristic on or off.
    #[staticmethod]
    #[pyo3(signature = (*, seed = 0, max_connection_distance = None, validation_distance = None, max_nodes = None, shortcut = None, connect_heuristic = None))]
    fn birrt(
        seed: u64,
        max_connection_distance: Option<f64>,
        validation_distance: Option<f64>,
        max_nodes: Option<usize>,
        shortcut: Option<bool>,
        connect_heuristic: Option<bool>,
    ) -> Result<Self> {
        let mut c = BiRrtConfig::default();
        set_opt!(
            c,
            with_max_connection_distance(max_connection_distance),
            with_validation_distance(validation_distance),
            with_max_nodes(max_nodes),
        );
        set_opt!(c, infallible: with_shortcut(shortcut), with_connect_heuristic(connect_heuristic));
        Ok(Self::boxed(BiRrt::with_seed(c, seed), "BiRrt"))
    }

    /// Karaman and Frazzoli's RRT* (choose-parent and rewiring);
    /// ``k_nearest=True`` rewires the k nearest nodes instead of those
    /// within the shrinking radius.
    #[staticmethod]
    #[pyo3(signature = (*, seed = 0, max_connection_distance = None, validation_distance = None, max_nodes = None, shortcut = None, goal_bias = None, rewire_factor = None, stop_at_first_solution = None, k_nearest = None))]
    #[allow(clippy::too_many_arguments)]
    fn rrt_star(
        seed: u64,
        max_connection_distance: Option<f64>,
        validation_distance: Option<f64>,
        max_nodes: Option<usize>,
        shortcut: Option<bool>,
        goal_bias: Option<f64>,
        rewire_factor: Option<f64>,
        stop_at_first_solution: Option<bool>,
        k_nearest: Option<bool>,
    ) -> Result<Self> {
        let mut c = RrtStarConfig::default();
        set_opt!(
            c,
            with_max_connection_distance(max_connection_distance),
            with_validation_distance(validation_distance),
            with_max_nodes(max_nodes),
            with_goal_bias(goal_bias),
            with_rewire_factor(rewire_factor),
        );
        set_opt!(
            c,
            infallible:
            with_shortcut(shortcut),
            with_stop_at_first_solution(stop_at_first_solution),
            with_k_nearest(k_nearest),
        );
        Ok(Self::boxed(RrtStar::with_seed(c, seed), "RrtStar"))
    }

    /// A* on the 8-connected grid of the world's inflated cells
    /// (deterministic). ``cost_penalty`` (default 0: costs ignored) charges
    /// each connection ``cost_penalty / 252`` times the world's cost layer
    /// integrated along it, as Nav2 Smac's ``cost_penalty``.
    #[staticmethod]
    #[pyo3(signature = (*, cost_penalty = None))]
    fn grid_astar(cost_penalty: Option<f64>) -> Result<Self> {
        Ok(Self::boxed(GridAStar::new(grid_config(cost_penalty)?), "GridAStar"))
    }

    /// Theta* (any-angle A* with line-of-sight parents, deterministic);
    /// ``cost_penalty`` as for :meth:`grid_astar`, charged along every line
    /// of sight.
    #[staticmethod]
    #[pyo3(signature = (*, cost_penalty = None))]
    fn theta_star(cost_penalty: Option<f64>) -> Result<Self> {
        Ok(Self::boxed(ThetaStar::new(grid_config(cost_penalty)?), "ThetaStar"))
    }

    /// Hybrid A* (deterministic; ``motion_model`` ``"reeds_shepp"`` or
    /// ``"dubins"``; ``smoother=True`` turns on the guarded smoother with
    /// its defaults; ``cost_penalty`` as Nav2 Smac's, default 0;
    /// ``wait_step`` in seconds turns on waiting, up to ``max_wait`` s in all,
    /// default 10).
    #[staticmethod]
    #[pyo3(signature = (*, turning_radius = None, heading_bins = None, primitive_length = None, curvatures = None,
        position_bin_size = None, motion_model = None, forward_cost = None, reverse_cost = None,
        direction_switch_cost = None, steering_penalty = None, steering_change_penalty = None,
        clearance_cost = None, clearance_distance = None, heuristic_weight = None, heuristic_downsample = None,
        analytic_expansion_interval = None, analytic_expansion_radius = None,
        analytic_expansion_max_length = None, path_spacing = None, record_tree = None, smoother = None,
        cost_penalty = None, wait_step = None, max_wait = None))]
    #[allow(clippy::too_many_arguments)]
    fn hybrid_astar(
        turning_radius: Option<f64>,
        heading_bins: Option<usize>,
        primitive_length: Option<f64>,
        curvatures: Option<usize>,
        position_bin_size: Option<f64>,
        motion_model: Option<&str>,
        forward_cost: Option<f64>,
        reverse_cost: Option<f64>,
        direction_switch_cost: Option<f64>,
        steering_penalty: Option<f64>,
        steering_change_penalty: Option<f64>,
        clearance_cost: Option<f64>,
        clearance_distance: Option<f64>,
        heuristic_weight: Option<f64>,
        heuristic_downsample: Option<usize>,
        analytic_expansion_interval: Option<usize>,
        analytic_expansion_radius: Option<f64>,
        analytic_expansion_max_length: Option<f64>,
        path_spacing: Option<f64>,
        record_tree: Option<bool>,
        smoother: Option<bool>,
        cost_penalty: Option<f64>,
        wait_step: Option<f64>,
        max_wait: Option<f64>,
    ) -> Result<Self> {
        let mut c = HybridAStarConfig::default();
        set_opt!(
            c,
            with_turning_radius(turning_radius),
            with_heading_bins(heading_bins),
            with_primitive_length(primitive_length.map(Some)),
            with_curvatures(curvatures),
            with_position_bin_size(position_bin_size.map(Some)),
            with_forward_cost(forward_cost),
            with_reverse_cost(reverse_cost),
            with_direction_switch_cost(direction_switch_cost),
            with_steering_penalty(steering_penalty),
            with_steering_change_penalty(steering_change_penalty),
            with_heuristic_weight(heuristic_weight),
            with_heuristic_downsample(heuristic_downsample.map(Some)),
            with_analytic_expansion_radius(analytic_expansion_radius.map(Some)),
            with_analytic_expansion_max_length(analytic_expansion_max_length.map(Some)),
            with_path_spacing(path_spacing.map(Some)),
            with_cost_penalty(cost_penalty),
            with_wait_step(wait_step.map(Some)),
            with_max_wait(max_wait),
        );
        if clearance_cost.is_some() || clearance_distance.is_some() {
            // The one not given keeps the Rust default (read, not copied).
            let (weight, distance) = c.clearance_cost();
            c = c.with_clearance_cost(clearance_cost.unwrap_or(weight), clearance_distance.unwrap_or(distance))?;
        }
        match motion_model {
            None | Some("reeds_shepp") => {}
            Some("dubins") => c = c.with_motion_model(MotionModel::Dubins),
            Some(other) => {
                return Err(invalid(format!(
                    "motion_model must be \"reeds_shepp\" or \"dubins\", got {other:?}"
                )));
            }
        }
        if motion_model == Some("reeds_shepp") {
            c = c.with_motion_model(MotionModel::ReedsShepp);
        }
        set_opt!(
            c,
            infallible:
            with_analytic_expansion_interval(analytic_expansion_interval),
            with_tree_recording(record_tree),
        );
        if let Some(on) = smoother {
            c = c.with_smoother(on.then(SmootherConfig::default));
        }
        Ok(Self::boxed(HybridAStar::new(c), "HybridAStar"))
    }

    /// Plans from ``start`` to ``goal`` (each ``(x, y)`` or ``(x, y, theta)``)
    /// in ``world``, without holding the GIL.
    ///
    /// ``goal_tolerance`` (metres, default 0.5) and ``goal_heading_tolerance``
    /// (radians, default ``None``: heading free) define the goal;
    /// ``start_time`` (s) and ``nominal_speed`` (m/s) turn arc length into
    /// arrival times against moving obstacles; ``max_iterations`` and
    /// ``max_wall_time`` (seconds) limit the search (``None``: the planner's
    /// own default, no time limit). Raises :class:`NoPathFound` when the
    /// limits are reached, :class:`InvalidInput` for a bad request.
    #[pyo3(signature = (world, start, goal, *, goal_tolerance = PlanRequest::DEFAULT_GOAL_TOLERANCE,
        goal_heading_tolerance = None, start_time = 0.0, nominal_speed = PlanRequest::DEFAULT_NOMINAL_SPEED,
        max_iterations = None, max_wall_time = None))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &mut self,
        py: Python<'_>,
        world: PyRef<'_, PyWorld>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        goal_tolerance: f64,
        goal_heading_tolerance: Option<f64>,
        start_time: f64,
        nominal_speed: f64,
        max_iterations: Option<usize>,
        max_wall_time: Option<f64>,
    ) -> Result<PyPlan> {
        let mut request = PlanRequest::new(&world.inner, pose(start, "start")?, pose(goal, "goal")?)
            .with_goal_tolerance(goal_tolerance)
            .with_goal_heading_tolerance(goal_heading_tolerance)
            .with_start_time(start_time)
            .with_nominal_speed(nominal_speed);
        if let Some(n) = max_iterations {
            request = request.with_max_iterations(n);
        }
        if let Some(s) = max_wall_time {
            let d = Duration::try_from_secs_f64(s).map_err(|_| {
                invalid(format!(
                    "max_wall_time must be a finite number of seconds >= 0, got {s}"
                ))
            })?;
            request = request.with_max_wall_time(d);
        }
        let planner = &mut self.inner;
        let plan = py.detach(|| planner.plan(&request)).map_err(Error::from)?;
        let name = self.inner.name().to_owned();
        Ok(PyPlan {
            path: Py::new(py, PyPath { inner: plan.path })?,
            stats: Py::new(py, PyPlanStats { inner: plan.stats })?,
            raw_length: plan.raw_length,
            planner: name,
        })
    }

    /// The registry id (``"Rrt"``, ``"BiRrt"``, ...).
    #[getter]
    fn id(&self) -> &str {
        &self.id
    }

    /// The planner's display name (``"RRT"``, ``"Hybrid A*"``, ...).
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// What the planner declares it does, as names in a fixed order:
    /// ``"randomised"``, ``"anytime"``, ``"complete"``, ``"time-aware"``,
    /// ``"footprint-aware"``, ``"cost-aware"`` (those that hold).
    #[getter]
    fn capabilities(&self) -> Vec<&'static str> {
        self.inner.capabilities().names()
    }

    fn __repr__(&self) -> String {
        format!("Planner({:?})", self.id)
    }
}
