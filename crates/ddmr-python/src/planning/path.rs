//! `Path`: the time-parameterised path, built from poses, points or CSV.

use ddmr_kinematics::{Direction, Path};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use super::PyPlan;
use crate::convert::{direction_from, direction_sign, poses_array, vec_array};
use crate::errors::{Result, invalid};

/// A time-parameterised path: ``N`` poses, one arrival time per pose and one
/// driving direction per segment (``N - 1``, ``+1`` forward, ``-1`` reverse).
#[pyclass(name = "Path", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyPath {
    pub(crate) inner: Path,
}

impl PyPath {
    /// The Rust path of a `Path` or a `Plan`.
    pub(crate) fn extract_path(obj: &Bound<'_, PyAny>) -> Result<Path> {
        if let Ok(p) = obj.cast::<PyPath>() {
            return Ok(p.get().inner.clone());
        }
        if let Ok(p) = obj.cast::<PyPlan>() {
            return Ok(p.get().path.get().inner.clone());
        }
        Err(invalid(format!(
            "expected a ddmr.Path or ddmr.Plan, got {}",
            crate::convert::describe(obj)
        )))
    }
}

#[pymethods]
impl PyPath {
    /// A path from ``poses`` (``N x 3``), ``directions`` (``N - 1`` values,
    /// ``+1``/``-1``; default all forward) and ``times`` (``N``,
    /// non-decreasing; default: arc length at 1 m/s from t = 0).
    #[new]
    #[pyo3(signature = (poses, directions = None, times = None))]
    fn new(poses: &Bound<'_, PyAny>, directions: Option<Vec<f64>>, times: Option<Vec<f64>>) -> Result<Self> {
        let poses = crate::convert::poses(poses, "poses")?;
        let n = poses.len();
        let directions = match directions {
            Some(d) => d.into_iter().map(direction_from).collect::<Result<Vec<_>>>()?,
            None => vec![Direction::Forward; n.saturating_sub(1)],
        };
        let times = match times {
            Some(t) => t,
            None => {
                let mut t = Vec::with_capacity(n);
                let mut s = 0.0;
                for (i, p) in poses.iter().enumerate() {
                    if i > 0 {
                        s += p.distance(&poses[i - 1]);
                    }
                    t.push(s);
                }
                t
            }
        };
        Ok(Self {
            inner: Path::new(poses, directions, times)?,
        })
    }

    /// A forward path through ``points`` (``N x 2``), timed at ``speed`` m/s from ``start_time``.
    #[staticmethod]
    #[pyo3(signature = (points, start_time = 0.0, speed = 1.0))]
    fn from_points(points: &Bound<'_, PyAny>, start_time: f64, speed: f64) -> Result<Self> {
        let points = crate::convert::points(points, "points")?;
        Ok(Self {
            inner: Path::from_points(&points, start_time, speed)?,
        })
    }

    /// A path from CSV text with the header ``t,x,y,theta,direction``.
    #[staticmethod]
    fn from_csv(text: &str) -> Result<Self> {
        Ok(Self {
            inner: Path::from_csv(text).map_err(invalid)?,
        })
    }

    /// The path as CSV text, ``t,x,y,theta,direction`` rows.
    fn to_csv(&self) -> String {
        self.inner.to_csv()
    }

    /// The poses, an ``N x 3`` array of ``(x, y, theta)``.
    #[getter]
    pub(super) fn poses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        poses_array(py, self.inner.poses())
    }

    /// Arrival time at each pose, seconds (``N``).
    #[getter]
    pub(super) fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_array(py, self.inner.times().to_vec())
    }

    /// Driving direction of each segment, ``+1`` forward, ``-1`` reverse (``N - 1``, int8).
    #[getter]
    pub(super) fn directions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i8>> {
        PyArray1::from_vec(py, self.inner.directions().iter().map(|&d| direction_sign(d)).collect())
    }

    /// Arc length from the first pose to each pose, metres (``N``).
    #[getter]
    fn arc_lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_array(py, self.inner.arc_lengths().to_vec())
    }

    /// Total length, metres.
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// ``end_time - start_time``, seconds.
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Number of direction changes.
    #[getter]
    fn cusps(&self) -> usize {
        self.inner.cusps()
    }

    /// The point ``s`` metres along the path.
    fn point_at(&self, s: f64) -> (f64, f64) {
        crate::convert::point_tuple(self.inner.point_at(s))
    }

    /// The path resampled at most ``spacing`` metres apart.
    fn resample(&self, spacing: f64) -> Result<Self> {
        Ok(Self {
            inner: self.inner.resample(spacing)?,
        })
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!(
            "Path({} poses, length={:.6} m, t=[{}, {}] s, {} cusps)",
            self.inner.len(),
            self.inner.length(),
            self.inner.start_time(),
            self.inner.end_time(),
            self.inner.cusps()
        )
    }
}
