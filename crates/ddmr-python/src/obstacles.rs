//! `Shape` and `MovingObstacle`.

use ddmr_occupancy_grid::{MotionPolicy, MovingObstacle, ObstacleShape, Point};
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::{point, point_tuple, points};
use crate::errors::{Result, invalid};

/// The outline of a moving obstacle: a disc, a rectangle or a convex polygon,
/// about its reference point.
#[pyclass(name = "Shape", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyShape {
    inner: ObstacleShape,
}

#[pymethods]
impl PyShape {
    /// A disc of ``radius`` metres about its centre.
    #[staticmethod]
    fn disc(radius: f64) -> Result<Self> {
        Ok(Self {
            inner: ObstacleShape::disc(radius)?,
        })
    }

    /// An axis-aligned ``width`` x ``height`` rectangle centred on its reference point.
    #[staticmethod]
    fn rectangle(width: f64, height: f64) -> Result<Self> {
        Ok(Self {
            inner: ObstacleShape::rectangle(width, height)?,
        })
    }

    /// A convex polygon from its vertices (an ``N x 2`` array-like, metres,
    /// relative to the reference point).
    #[staticmethod]
    fn polygon(vertices: &Bound<'_, PyAny>) -> Result<Self> {
        Ok(Self {
            inner: ObstacleShape::convex_polygon(&points(vertices, "vertices")?)?,
        })
    }

    /// A regular polygon of ``sides`` sides inscribed in a circle of ``circumradius`` metres.
    #[staticmethod]
    fn regular_polygon(sides: usize, circumradius: f64) -> Result<Self> {
        Ok(Self {
            inner: ObstacleShape::regular_polygon(sides, circumradius)?,
        })
    }

    /// ``"disc"``, ``"rectangle"`` or ``"polygon"``.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind_name()
    }

    /// Radius of the smallest circle about the reference point that holds the shape.
    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.inner.bounding_radius()
    }

    /// The outline as an ``N x 2`` array (a disc as ``disc_segments`` chords).
    #[pyo3(signature = (disc_segments = 32))]
    fn outline<'py>(&self, py: Python<'py>, disc_segments: usize) -> Bound<'py, PyArray2<f64>> {
        let flat: Vec<f64> = self
            .inner
            .outline(disc_segments)
            .iter()
            .flat_map(|p| [p.x, p.y])
            .collect();
        crate::convert::rows_array(py, flat, 2)
    }

    fn __repr__(&self) -> String {
        format!(
            "Shape(kind={:?}, bounding_radius={})",
            self.inner.kind_name(),
            self.inner.bounding_radius()
        )
    }
}

fn policy(name: &str) -> Result<MotionPolicy> {
    match name {
        "stop" | "stop_at_target" => Ok(MotionPolicy::StopAtTarget),
        "ping_pong" => Ok(MotionPolicy::PingPong),
        "loop" => Ok(MotionPolicy::Loop),
        _ => Err(invalid(format!(
            "policy must be \"stop\", \"ping_pong\" or \"loop\", got {name:?}"
        ))),
    }
}

fn policy_name(p: MotionPolicy) -> &'static str {
    match p {
        MotionPolicy::PingPong => "ping_pong",
        MotionPolicy::Loop => "loop",
        _ => "stop",
    }
}

/// An obstacle of a :class:`Shape` moving in a straight line from ``start``
/// toward ``target`` at ``speed`` m/s from t = 0 (``target=None``: fixed at
/// ``start``), rotated by ``orientation`` radians. ``policy`` says what
/// happens at the target: ``"stop"`` (stay), ``"ping_pong"`` (go back and
/// forth) or ``"loop"`` (jump back to the start).
#[pyclass(name = "MovingObstacle", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyMovingObstacle {
    pub(crate) inner: MovingObstacle,
}

#[pymethods]
impl PyMovingObstacle {
    #[new]
    #[pyo3(signature = (shape, start, target = None, speed = 0.0, *, policy = "stop", orientation = 0.0))]
    fn new(
        shape: &PyShape,
        start: &Bound<'_, PyAny>,
        target: Option<&Bound<'_, PyAny>>,
        speed: f64,
        policy: &str,
        orientation: f64,
    ) -> Result<Self> {
        let start = point(start, "start")?;
        let obstacle = match target {
            Some(t) => MovingObstacle::new(shape.inner.clone(), start, point(t, "target")?, speed)?,
            None => MovingObstacle::fixed(shape.inner.clone(), start)?,
        };
        Ok(Self {
            inner: obstacle
                .with_policy(self::policy(policy)?)
                .with_orientation(orientation)?,
        })
    }

    /// An obstacle of ``shape`` whose reference point follows ``track`` (a
    /// :class:`Track`), rotated by ``orientation`` radians.
    #[staticmethod]
    #[pyo3(signature = (shape, track, *, orientation = 0.0))]
    fn on_track(shape: &PyShape, track: &crate::tracks::PyTrack, orientation: f64) -> Result<Self> {
        Ok(Self {
            inner: MovingObstacle::with_motion(shape.inner.clone(), track.inner.clone())
                .with_orientation(orientation)?,
        })
    }

    /// The :class:`Track` the obstacle follows, or ``None`` for a straight-line motion.
    #[getter]
    fn track(&self) -> Option<crate::tracks::PyTrack> {
        self.inner
            .motion()
            .as_track()
            .map(|t| crate::tracks::PyTrack { inner: t.clone() })
    }

    /// Velocity ``(vx, vy)`` of the reference point at time ``t``, m/s.
    fn velocity_at(&self, t: f64) -> (f64, f64) {
        let v = self.inner.motion().velocity_at(t);
        (v.x, v.y)
    }

    /// The obstacle's reference point at time ``t`` (seconds).
    fn position_at(&self, t: f64) -> (f64, f64) {
        point_tuple(self.inner.position_at(t))
    }

    /// Whether ``(x, y)`` lies inside the obstacle at time ``t``.
    fn contains_at(&self, x: f64, y: f64, t: f64) -> bool {
        self.inner.contains_at(Point::new(x, y), t)
    }

    /// Distance from ``(x, y)`` to the obstacle at time ``t`` (0 inside).
    fn distance_at(&self, x: f64, y: f64, t: f64) -> f64 {
        self.inner.distance_at(Point::new(x, y), t)
    }

    /// The obstacle's :class:`Shape`.
    #[getter]
    fn shape(&self) -> PyShape {
        PyShape {
            inner: self.inner.shape().clone(),
        }
    }

    /// Start of the motion, ``(x, y)``.
    #[getter]
    fn start(&self) -> (f64, f64) {
        point_tuple(self.inner.motion().position_at(0.0))
    }

    /// Target of the motion, ``(x, y)``.
    #[getter]
    fn target(&self) -> (f64, f64) {
        point_tuple(motion_target(self.inner.motion()))
    }

    /// Speed, m/s (on a track, an upper bound of its speed).
    #[getter]
    fn speed(&self) -> f64 {
        self.inner.motion().max_speed()
    }

    /// ``"stop"``, ``"ping_pong"`` or ``"loop"`` (``"track"`` on a track).
    #[getter]
    fn policy(&self) -> &'static str {
        self.inner
            .motion()
            .as_linear()
            .map_or("track", |m| policy_name(m.policy()))
    }

    /// Rotation about the reference point, radians.
    #[getter]
    fn orientation(&self) -> f64 {
        self.inner.orientation()
    }

    fn __repr__(&self) -> String {
        let m = self.inner.motion();
        let (start, target) = (m.position_at(0.0), motion_target(m));
        format!(
            "MovingObstacle({}, start=({}, {}), target=({}, {}), speed={}, policy={:?})",
            self.inner.shape().kind_name(),
            start.x,
            start.y,
            target.x,
            target.y,
            m.max_speed(),
            m.as_linear().map_or("track", |m| policy_name(m.policy()))
        )
    }
}

/// A linear motion's target, or a track's last keyframe.
fn motion_target(m: &ddmr_occupancy_grid::Motion) -> Point {
    match (m.as_linear(), m.as_track()) {
        (Some(l), _) => l.target(),
        (None, Some(t)) => t
            .keyframes()
            .last()
            .map_or(m.position_at(0.0), |k| Point::new(k.x, k.y)),
        (None, None) => m.position_at(0.0),
    }
}
