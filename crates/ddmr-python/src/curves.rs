//! Reeds-Shepp and Dubins shortest paths.

use ddmr_hybrid_astar::dubins::{self as rs_dubins, DubinsPath};
use ddmr_hybrid_astar::reeds_shepp::{self as rs_reeds_shepp, ReedsSheppPath};
use ddmr_hybrid_astar::{CurveSample, Segment};
use ddmr_kinematics::Pose2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{direction_sign, pose, pose_tuple, poses_array, vec_array};
use crate::errors::{Result, invalid};

enum Kind {
    ReedsShepp(ReedsSheppPath),
    Dubins(DubinsPath),
}

/// A shortest path of a car with a minimum turning radius: Reeds-Shepp
/// (forward and reverse) or Dubins (forward only). ``segments`` lists
/// ``(steering, direction, length)`` with steering ``"L"``, ``"S"`` or
/// ``"R"`` and direction ``+1``/``-1``.
#[pyclass(name = "Curve", module = "ddmr", frozen)]
pub(crate) struct PyCurve {
    kind: Kind,
}

impl PyCurve {
    fn segments_slice(&self) -> &[Segment] {
        match &self.kind {
            Kind::ReedsShepp(p) => p.segments(),
            Kind::Dubins(p) => p.segments(),
        }
    }

    fn detailed(&self, step: f64) -> Result<Vec<CurveSample>> {
        Ok(match &self.kind {
            Kind::ReedsShepp(p) => p.sample_detailed(step)?,
            Kind::Dubins(p) => p.sample_detailed(step)?,
        })
    }
}

#[pymethods]
impl PyCurve {
    /// ``"reeds_shepp"`` or ``"dubins"``.
    #[getter]
    fn family(&self) -> &'static str {
        match self.kind {
            Kind::ReedsShepp(_) => "reeds_shepp",
            Kind::Dubins(_) => "dubins",
        }
    }

    /// Total length, metres (forward and reverse distances added).
    #[getter]
    fn length(&self) -> f64 {
        match &self.kind {
            Kind::ReedsShepp(p) => p.length(),
            Kind::Dubins(p) => p.length(),
        }
    }

    /// The word, e.g. ``"L+R-L+"`` or ``"LSL"``.
    #[getter]
    fn word(&self) -> &'static str {
        match &self.kind {
            Kind::ReedsShepp(p) => p.word().name(),
            Kind::Dubins(p) => p.word().name(),
        }
    }

    /// ``(steering, direction, length)`` per segment, in driving order.
    #[getter]
    fn segments(&self) -> Vec<(char, i8, f64)> {
        self.segments_slice()
            .iter()
            .map(|s| (s.kind().letter(), direction_sign(s.direction()), s.length()))
            .collect()
    }

    /// Number of direction changes (0 for Dubins).
    #[getter]
    fn cusps(&self) -> usize {
        match &self.kind {
            Kind::ReedsShepp(p) => p.cusps(),
            Kind::Dubins(p) => p.cusps(),
        }
    }

    /// The turning radius, metres.
    #[getter]
    fn turning_radius(&self) -> f64 {
        match &self.kind {
            Kind::ReedsShepp(p) => p.turning_radius(),
            Kind::Dubins(p) => p.turning_radius(),
        }
    }

    /// The start pose ``(x, y, theta)``.
    #[getter]
    fn start(&self) -> (f64, f64, f64) {
        pose_tuple(match &self.kind {
            Kind::ReedsShepp(p) => p.start(),
            Kind::Dubins(p) => p.start(),
        })
    }

    /// The goal pose ``(x, y, theta)``.
    #[getter]
    fn goal(&self) -> (f64, f64, f64) {
        pose_tuple(match &self.kind {
            Kind::ReedsShepp(p) => p.goal(),
            Kind::Dubins(p) => p.goal(),
        })
    }

    /// The pose ``s`` metres along the curve (clamped into ``[0, length]``).
    fn pose_at(&self, s: f64) -> (f64, f64, f64) {
        pose_tuple(match &self.kind {
            Kind::ReedsShepp(p) => p.pose_at(s),
            Kind::Dubins(p) => p.pose_at(s),
        })
    }

    /// Poses at most ``step`` metres apart, an ``N x 3`` array including the
    /// start, every segment junction and the goal exactly.
    fn sample<'py>(&self, py: Python<'py>, step: f64) -> Result<Bound<'py, PyArray2<f64>>> {
        let poses: Vec<Pose2> = match &self.kind {
            Kind::ReedsShepp(p) => p.sample(step)?,
            Kind::Dubins(p) => p.sample(step)?,
        };
        Ok(poses_array(py, &poses))
    }

    /// Like :meth:`sample`, as a dict of arrays: ``poses`` (``N x 3``),
    /// ``distance`` (arc length, metres), ``direction`` (``+1``/``-1``, int8)
    /// and ``steer`` (``+1`` left, ``0`` straight, ``-1`` right).
    fn sample_detailed<'py>(&self, py: Python<'py>, step: f64) -> Result<Bound<'py, PyDict>> {
        let samples = self.detailed(step)?;
        let poses: Vec<Pose2> = samples.iter().map(|s| s.pose).collect();
        let d = PyDict::new(py);
        d.set_item("poses", poses_array(py, &poses))?;
        d.set_item("distance", vec_array(py, samples.iter().map(|s| s.distance).collect()))?;
        d.set_item(
            "direction",
            PyArray1::from_vec(py, samples.iter().map(|s| direction_sign(s.direction)).collect()),
        )?;
        d.set_item("steer", vec_array(py, samples.iter().map(|s| s.kind.steer()).collect()))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Curve({}, word={:?}, length={:.6} m, turning_radius={})",
            self.family(),
            self.word(),
            self.length(),
            self.turning_radius()
        )
    }
}

fn bad_curve_input(start: Pose2, goal: Pose2, turning_radius: f64) -> crate::errors::Error {
    invalid(format!(
        "no curve from {start:?} to {goal:?} with turning_radius {turning_radius}: every pose component \
         must be finite, the turning radius finite and greater than zero, and the poses at most 1e100 \
         turning radii apart"
    ))
}

/// The shortest Reeds-Shepp path (forward and reverse) from ``start`` to
/// ``goal`` (each ``(x, y, theta)``) for ``turning_radius`` metres.
#[pyfunction]
pub(crate) fn reeds_shepp(start: &Bound<'_, PyAny>, goal: &Bound<'_, PyAny>, turning_radius: f64) -> Result<PyCurve> {
    let (s, g) = (pose(start, "start")?, pose(goal, "goal")?);
    let path =
        rs_reeds_shepp::shortest_path(s, g, turning_radius).ok_or_else(|| bad_curve_input(s, g, turning_radius))?;
    Ok(PyCurve {
        kind: Kind::ReedsShepp(path),
    })
}

/// The length (metres) of the shortest Reeds-Shepp path, without building it.
#[pyfunction]
pub(crate) fn reeds_shepp_length(
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    turning_radius: f64,
) -> Result<f64> {
    let (s, g) = (pose(start, "start")?, pose(goal, "goal")?);
    rs_reeds_shepp::shortest_length(s, g, turning_radius).ok_or_else(|| bad_curve_input(s, g, turning_radius))
}

/// The shortest Dubins path (forward only).
#[pyfunction]
pub(crate) fn dubins(start: &Bound<'_, PyAny>, goal: &Bound<'_, PyAny>, turning_radius: f64) -> Result<PyCurve> {
    let (s, g) = (pose(start, "start")?, pose(goal, "goal")?);
    let path = rs_dubins::shortest_path(s, g, turning_radius).ok_or_else(|| bad_curve_input(s, g, turning_radius))?;
    Ok(PyCurve {
        kind: Kind::Dubins(path),
    })
}

/// The length (metres) of the shortest Dubins path, without building it.
#[pyfunction]
pub(crate) fn dubins_length(start: &Bound<'_, PyAny>, goal: &Bound<'_, PyAny>, turning_radius: f64) -> Result<f64> {
    let (s, g) = (pose(start, "start")?, pose(goal, "goal")?);
    rs_dubins::shortest_length(s, g, turning_radius).ok_or_else(|| bad_curve_input(s, g, turning_radius))
}
