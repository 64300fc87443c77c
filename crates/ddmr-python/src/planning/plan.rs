//! `Plan` and `PlanStats`: what a planner returns.

use ddmr_occupancy_grid::PlanStats;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::PyPath;
use crate::convert::rows_array;

/// What a planner reports besides the path (read-only fields).
#[pyclass(name = "PlanStats", module = "ddmr", frozen)]
pub(crate) struct PyPlanStats {
    pub(super) inner: PlanStats,
}

#[pymethods]
impl PyPlanStats {
    /// Iterations performed (samples drawn, or nodes expanded).
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations
    }

    /// Nodes in the (start) search tree.
    #[getter]
    fn nodes(&self) -> usize {
        self.inner.nodes
    }

    /// Nodes in the goal tree of a bidirectional planner (0 otherwise).
    #[getter]
    fn nodes_goal_tree(&self) -> usize {
        self.inner.nodes_goal_tree
    }

    /// Wall-clock planning time inside Rust, seconds.
    #[getter]
    fn wall_time(&self) -> f64 {
        self.inner.wall_time.as_secs_f64()
    }

    /// The search tree's edges, an ``M x 4`` array of ``(x0, y0, x1, y1)``
    /// (empty for planners that do not record them).
    #[getter]
    fn tree_edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self
            .inner
            .tree_edges
            .iter()
            .flat_map(|(a, b)| [a.x, a.y, b.x, b.y])
            .collect();
        rows_array(py, flat, 4)
    }

    /// The scalar fields as a dict.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("iterations", self.inner.iterations)?;
        d.set_item("nodes", self.inner.nodes)?;
        d.set_item("nodes_goal_tree", self.inner.nodes_goal_tree)?;
        d.set_item("wall_time", self.inner.wall_time.as_secs_f64())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "PlanStats(iterations={}, nodes={}, nodes_goal_tree={}, wall_time={:.6})",
            self.inner.iterations,
            self.inner.nodes,
            self.inner.nodes_goal_tree,
            self.inner.wall_time.as_secs_f64()
        )
    }
}

/// A planner's result: the :class:`Path`, its :class:`PlanStats` and the
/// length before post-processing. ``poses``, ``times`` and ``directions``
/// are the path's arrays.
#[pyclass(name = "Plan", module = "ddmr", frozen)]
pub(crate) struct PyPlan {
    pub(super) path: Py<PyPath>,
    pub(super) stats: Py<PyPlanStats>,
    pub(super) raw_length: f64,
    pub(super) planner: String,
}

#[pymethods]
impl PyPlan {
    /// The planned :class:`Path`.
    #[getter]
    fn path(&self, py: Python<'_>) -> Py<PyPath> {
        self.path.clone_ref(py)
    }

    /// The search statistics.
    #[getter]
    fn stats(&self, py: Python<'_>) -> Py<PyPlanStats> {
        self.stats.clone_ref(py)
    }

    /// ``N x 3`` array of ``(x, y, theta)``.
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.path.get().poses(py)
    }

    /// Arrival times, seconds (``N``).
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.path.get().times(py)
    }

    /// Segment directions, ``+1``/``-1`` (``N - 1``, int8).
    #[getter]
    fn directions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i8>> {
        self.path.get().directions(py)
    }

    /// Length of the returned path, metres.
    #[getter]
    fn length(&self) -> f64 {
        self.path.get().inner.length()
    }

    /// Length before post-processing (smoothing, shortcutting), metres.
    #[getter]
    fn raw_length(&self) -> f64 {
        self.raw_length
    }

    /// The planner's name.
    #[getter]
    fn planner(&self) -> &str {
        &self.planner
    }

    fn __repr__(&self) -> String {
        let p = &self.path.get().inner;
        format!(
            "Plan(planner={:?}, {} poses, length={:.6} m, raw_length={:.6} m)",
            self.planner,
            p.len(),
            p.length(),
            self.raw_length
        )
    }
}
