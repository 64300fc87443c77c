//! The robot, references, controllers, `simulate`, the tracking costs and
//! the metrics.

use ddmr_kinematics::{DiffDrive, Integrator, Plant, Twist, WheelSpeeds};
use ddmr_pid_control::{
    AntiWindup, Circle, Controller, DEFAULT_STANDOFF, Infinity, Kanayama, KanayamaCost, KanayamaGains, PathReference,
    Reference, ReferenceSample, SimConfig, Step, StepMetrics, TrackingController, TrackingCost, TrackingGains,
    TrackingMetrics, simulate as rust_simulate,
};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{describe, pose, pose_tuple, vec_array};
use crate::errors::{Result, invalid};
use crate::planning::PyPath;

/// The paper's two-wheel differential-drive robot: wheel radius and track
/// width in metres (default 0.033 and 0.105), an optional wheel-speed limit
/// in rad/s (saturated preserving curvature) and the integrator
/// (``"exact"`` arcs, ``"rk4"`` or ``"euler"``).
#[pyclass(name = "DiffDrive", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyDiffDrive {
    pub(crate) inner: DiffDrive,
}

fn integrator_name(i: Integrator) -> &'static str {
    match i {
        Integrator::Euler => "euler",
        Integrator::Rk4 => "rk4",
        _ => "exact",
    }
}

#[pymethods]
impl PyDiffDrive {
    #[new]
    #[pyo3(signature = (wheel_radius = 0.033, track_width = 0.105, max_wheel_speed = None, integrator = "exact"))]
    fn new(wheel_radius: f64, track_width: f64, max_wheel_speed: Option<f64>, integrator: &str) -> Result<Self> {
        let mut d = DiffDrive::new(wheel_radius, track_width)?;
        if let Some(limit) = max_wheel_speed {
            d = d.with_max_wheel_speed(limit)?;
        }
        let integrator = match integrator {
            "exact" => Integrator::Exact,
            "rk4" => Integrator::Rk4,
            "euler" => Integrator::Euler,
            other => {
                return Err(invalid(format!(
                    "integrator must be \"exact\", \"rk4\" or \"euler\", got {other:?}"
                )));
            }
        };
        Ok(Self {
            inner: d.with_integrator(integrator),
        })
    }

    /// Wheel radius, metres.
    #[getter]
    fn wheel_radius(&self) -> f64 {
        self.inner.wheel_radius()
    }

    /// Distance between the wheels, metres.
    #[getter]
    fn track_width(&self) -> f64 {
        self.inner.track_width()
    }

    /// Wheel-speed limit, rad/s, or ``None``.
    #[getter]
    fn max_wheel_speed(&self) -> Option<f64> {
        self.inner.max_wheel_speed()
    }

    /// ``"exact"``, ``"rk4"`` or ``"euler"``.
    #[getter]
    fn integrator(&self) -> &'static str {
        integrator_name(self.inner.integrator())
    }

    /// Wheel speeds ``(left, right)`` in rad/s for body velocity ``v`` (m/s)
    /// and ``omega`` (rad/s), before any limit (paper eq. 10).
    fn to_wheels(&self, v: f64, omega: f64) -> (f64, f64) {
        let w = self.inner.to_wheels(Twist::new(v, omega));
        (w.left, w.right)
    }

    /// Body velocity ``(v, omega)`` from wheel speeds in rad/s (paper eq. 5).
    fn to_twist(&self, left: f64, right: f64) -> (f64, f64) {
        let t = self.inner.to_twist(WheelSpeeds { right, left });
        (t.v, t.omega)
    }

    /// The pose after ``dt`` seconds at ``(v, omega)`` (saturated by the wheel limit).
    fn step(&self, pose: &Bound<'_, PyAny>, v: f64, omega: f64, dt: f64) -> Result<(f64, f64, f64)> {
        let p = crate::convert::pose(pose, "pose")?;
        Ok(pose_tuple(self.inner.step(&p, &Twist::new(v, omega), dt)))
    }

    fn __repr__(&self) -> String {
        format!(
            "DiffDrive(wheel_radius={}, track_width={}, max_wheel_speed={:?}, integrator={:?})",
            self.inner.wheel_radius(),
            self.inner.track_width(),
            self.inner.max_wheel_speed(),
            integrator_name(self.inner.integrator())
        )
    }
}

/// Any of the bindings' references.
#[derive(Clone)]
pub(crate) enum AnyReference {
    Circle(Circle),
    Infinity(Infinity),
    Step(Step),
    Path(Box<PathReference>),
}

impl Reference for AnyReference {
    fn sample(&self, t: f64) -> ReferenceSample {
        match self {
            Self::Circle(r) => r.sample(t),
            Self::Infinity(r) => r.sample(t),
            Self::Step(r) => r.sample(t),
            Self::Path(r) => r.sample(t),
        }
    }

    fn duration(&self) -> Option<f64> {
        match self {
            Self::Circle(r) => r.duration(),
            Self::Infinity(r) => r.duration(),
            Self::Step(r) => r.duration(),
            Self::Path(r) => r.duration(),
        }
    }

    fn start_time(&self) -> f64 {
        match self {
            Self::Circle(r) => r.start_time(),
            Self::Infinity(r) => r.start_time(),
            Self::Step(r) => r.start_time(),
            Self::Path(r) => r.start_time(),
        }
    }
}

/// A reference trajectory (see the four constructors :meth:`circle`,
/// :meth:`infinity`, :meth:`step` and :meth:`path`).
#[pyclass(name = "Reference", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyReference {
    pub(crate) inner: AnyReference,
}

fn sample_dict<'py>(py: Python<'py>, s: &ReferenceSample) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x", s.pose.x)?;
    d.set_item("y", s.pose.y)?;
    d.set_item("theta", s.pose.theta)?;
    d.set_item("v", s.v)?;
    d.set_item("omega", s.omega)?;
    d.set_item("accel", s.accel)?;
    d.set_item("alpha", s.alpha)?;
    Ok(d)
}

#[pymethods]
impl PyReference {
    /// A circle of ``radius`` metres about ``center``, traversed at ``rate``
    /// rad/s; the default is the paper's eq. 25 (centre (1, 0), radius 1,
    /// 0.1 rad/s: one lap in 62.8 s).
    #[staticmethod]
    #[pyo3(signature = (center = (1.0, 0.0), radius = 1.0, rate = 0.1))]
    fn circle(center: (f64, f64), radius: f64, rate: f64) -> Result<Self> {
        Ok(Self {
            inner: AnyReference::Circle(Circle::new(center.0, center.1, radius, rate)?),
        })
    }

    /// A figure of eight about ``center`` with half-widths ``amplitude``
    /// and base ``rate`` rad/s; the default is the paper's eq. 26.
    #[staticmethod]
    #[pyo3(signature = (center = (1.75, 0.0), amplitude = (1.75, 1.0), rate = std::f64::consts::PI / 25.0))]
    fn infinity(center: (f64, f64), amplitude: (f64, f64), rate: f64) -> Result<Self> {
        Ok(Self {
            inner: AnyReference::Infinity(Infinity::new(center.0, center.1, amplitude.0, amplitude.1, rate)?),
        })
    }

    /// A reference moving along +x at ``speed`` m/s from ``start`` that jumps
    /// ``height`` metres in y at ``step_time`` seconds, ``duration`` seconds long.
    #[staticmethod]
    #[pyo3(signature = (speed = 1.0, step_time = 1.0, height = 1.0, duration = 10.0, start = (0.0, 0.0)))]
    fn step(speed: f64, step_time: f64, height: f64, duration: f64, start: (f64, f64)) -> Result<Self> {
        Ok(Self {
            inner: AnyReference::Step(Step::new(speed, step_time, height, duration)?.with_start(start.0, start.1)?),
        })
    }

    /// A reference along ``path`` (a :class:`Path` or :class:`Plan`) at
    /// ``speed`` m/s, leaving at the path's first time; ``acceleration``
    /// (m/s²) adds a trapezoidal speed profile; ``tangent_headings=True``
    /// uses each segment's direction of travel as the heading.
    #[staticmethod]
    #[pyo3(signature = (path, speed, *, acceleration = None, tangent_headings = false))]
    fn path(path: &Bound<'_, PyAny>, speed: f64, acceleration: Option<f64>, tangent_headings: bool) -> Result<Self> {
        let path = PyPath::extract_path(path)?;
        let mut r = PathReference::new(&path, speed)?;
        if let Some(a) = acceleration {
            r = r.with_acceleration(a)?;
        }
        if tangent_headings {
            r = r.with_tangent_headings();
        }
        Ok(Self {
            inner: AnyReference::Path(Box::new(r)),
        })
    }

    /// ``"circle"``, ``"infinity"``, ``"step"`` or ``"path"``.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            AnyReference::Circle(_) => "circle",
            AnyReference::Infinity(_) => "infinity",
            AnyReference::Step(_) => "step",
            AnyReference::Path(_) => "path",
        }
    }

    /// The natural length in seconds (one period, or the time to the end), or ``None``.
    #[getter]
    fn duration(&self) -> Option<f64> {
        self.inner.duration()
    }

    /// The start time, seconds.
    #[getter]
    fn start_time(&self) -> f64 {
        self.inner.start_time()
    }

    /// The state at time ``t``: a dict with ``x``, ``y``, ``theta``, ``v``,
    /// ``omega``, ``accel`` and ``alpha``.
    fn sample<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        sample_dict(py, &self.inner.sample(t))
    }

    /// The states at each of ``times``: a dict of arrays with the keys of :meth:`sample`.
    fn sample_many<'py>(
        &self,
        py: Python<'py>,
        times: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let times = crate::convert::vec1(&times, "times")?;
        let samples: Vec<ReferenceSample> = times.iter().map(|&t| self.inner.sample(t)).collect();
        let d = PyDict::new(py);
        let col = |f: fn(&ReferenceSample) -> f64| vec_array(py, samples.iter().map(f).collect());
        d.set_item("x", col(|s| s.pose.x))?;
        d.set_item("y", col(|s| s.pose.y))?;
        d.set_item("theta", col(|s| s.pose.theta))?;
        d.set_item("v", col(|s| s.v))?;
        d.set_item("omega", col(|s| s.omega))?;
        d.set_item("accel", col(|s| s.accel))?;
        d.set_item("alpha", col(|s| s.alpha))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("Reference({}, duration={:?})", self.kind(), self.inner.duration())
    }
}

fn anti_windup(obj: Option<&Bound<'_, PyAny>>) -> Result<AntiWindup> {
    let Some(obj) = obj else {
        return Ok(AntiWindup::None);
    };
    if let Ok(name) = obj.extract::<String>() {
        return match name.as_str() {
            "none" => Ok(AntiWindup::None),
            "clamping" => Ok(AntiWindup::Clamping),
            _ => Err(invalid(format!(
                "anti_windup must be \"none\", \"clamping\" or (\"back_calculation\", tracking_gain), got {name:?}"
            ))),
        };
    }
    if let Ok((name, gain)) = obj.extract::<(String, f64)>()
        && name == "back_calculation"
    {
        return Ok(AntiWindup::BackCalculation { tracking_gain: gain });
    }
    Err(invalid(format!(
        "anti_windup must be \"none\", \"clamping\" or (\"back_calculation\", tracking_gain), got {}",
        describe(obj)
    )))
}

fn six_gains(obj: &Bound<'_, PyAny>) -> Result<TrackingGains> {
    let v: Vec<f64> = obj.extract().map_err(|_| {
        invalid(format!(
            "gains must be six numbers [kp1, ki1, kd1, kp2, ki2, kd2], got {}",
            describe(obj)
        ))
    })?;
    Ok(TrackingGains::try_from(v.as_slice())?)
}

/// The paper's two-loop PID tracker (eq. 14 to 17): ``gains`` =
/// ``[kp1, ki1, kd1, kp2, ki2, kd2]`` (distance loop, heading loop),
/// stand-off ``d_o`` in metres, optional anti-windup (``"clamping"`` or
/// ``("back_calculation", k_b)``) and a :class:`DiffDrive` whose wheel limit
/// the controller saturates its command with.
#[pyclass(name = "TrackingController", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyTrackingController {
    pub(crate) inner: TrackingController,
}

#[pymethods]
impl PyTrackingController {
    #[new]
    #[pyo3(signature = (gains, *, standoff = DEFAULT_STANDOFF, anti_windup = None, drive = None))]
    fn new(
        gains: &Bound<'_, PyAny>,
        standoff: f64,
        anti_windup: Option<&Bound<'_, PyAny>>,
        drive: Option<&PyDiffDrive>,
    ) -> Result<Self> {
        let mut c = TrackingController::new(six_gains(gains)?)?
            .with_standoff(standoff)?
            .with_anti_windup(self::anti_windup(anti_windup)?)?;
        if let Some(d) = drive {
            c = c.with_drive(d.inner);
        }
        Ok(Self { inner: c })
    }

    /// ``[kp1, ki1, kd1, kp2, ki2, kd2]``.
    #[getter]
    fn gains(&self) -> [f64; 6] {
        self.inner.gains().to_array()
    }

    /// The stand-off ``d_o``, metres.
    #[getter]
    fn standoff(&self) -> f64 {
        self.inner.standoff()
    }

    fn __repr__(&self) -> String {
        format!(
            "TrackingController(gains={:?}, standoff={})",
            self.inner.gains().to_array(),
            self.inner.standoff()
        )
    }
}

/// Kanayama's feedforward tracker (1990): gains ``(kx, ky, ktheta)``
/// (default ``(2, 25, 10)``) and an optional :class:`DiffDrive` for the wheel limit.
#[pyclass(name = "Kanayama", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyKanayama {
    pub(crate) inner: Kanayama,
}

#[pymethods]
impl PyKanayama {
    #[new]
    #[pyo3(signature = (gains = (2.0, 25.0, 10.0), *, drive = None))]
    fn new(gains: (f64, f64, f64), drive: Option<&PyDiffDrive>) -> Result<Self> {
        let mut k = Kanayama::new(KanayamaGains::new(gains.0, gains.1, gains.2))?;
        if let Some(d) = drive {
            k = k.with_drive(d.inner);
        }
        Ok(Self { inner: k })
    }

    /// ``(kx, ky, ktheta)``.
    #[getter]
    fn gains(&self) -> (f64, f64, f64) {
        let g = self.inner.gains();
        (g.kx, g.ky, g.ktheta)
    }

    fn __repr__(&self) -> String {
        let g = self.inner.gains();
        format!("Kanayama(gains=({}, {}, {}))", g.kx, g.ky, g.ktheta)
    }
}

/// The closed loop's set-up from keyword arguments (`None`: the default).
#[allow(clippy::too_many_arguments)]
fn sim_config(
    dt: f64,
    duration: Option<f64>,
    start_time: Option<f64>,
    initial_pose: Option<&Bound<'_, PyAny>>,
    standoff: f64,
    wheel_model: DiffDrive,
    divergence_distance: Option<f64>,
) -> Result<SimConfig> {
    let mut c = SimConfig::default()
        .with_dt(dt)?
        .with_standoff(standoff)?
        .with_wheel_model(wheel_model);
    if let Some(d) = duration {
        c = c.with_duration(d)?;
    }
    if let Some(t) = start_time {
        c = c.with_start_time(t)?;
    }
    if let Some(p) = initial_pose {
        c = c.with_initial_pose(pose(p, "initial_pose")?)?;
    }
    if let Some(d) = divergence_distance {
        c = c.with_divergence_distance(d)?;
    }
    Ok(c)
}

enum AnyController {
    Tracking(Box<TrackingController>),
    Kanayama(Kanayama),
}

impl AnyController {
    fn extract(obj: &Bound<'_, PyAny>) -> Result<Self> {
        if let Ok(c) = obj.cast::<PyTrackingController>() {
            return Ok(Self::Tracking(Box::new(c.get().inner)));
        }
        if let Ok(c) = obj.cast::<PyKanayama>() {
            return Ok(Self::Kanayama(c.get().inner));
        }
        if obj.extract::<Vec<f64>>().is_ok() {
            return Ok(Self::Tracking(Box::new(TrackingController::new(six_gains(obj)?)?)));
        }
        Err(invalid(format!(
            "controller must be a ddmr.TrackingController, a ddmr.Kanayama or six PID gains, got {}",
            describe(obj)
        )))
    }

    fn standoff(&self) -> f64 {
        match self {
            Self::Tracking(c) => c.standoff(),
            Self::Kanayama(_) => DEFAULT_STANDOFF,
        }
    }

    fn as_dyn(&mut self) -> &mut (dyn Controller + Send) {
        match self {
            Self::Tracking(c) => c.as_mut(),
            Self::Kanayama(k) => k,
        }
    }
}

fn metrics_dict<'py>(py: Python<'py>, m: &TrackingMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("ise_distance", m.ise_distance)?;
    d.set_item("ise_heading", m.ise_heading)?;
    d.set_item("ise", m.ise)?;
    d.set_item("iae", m.iae)?;
    d.set_item("itae", m.itae)?;
    d.set_item("mean_position_error", m.mean_position_error)?;
    d.set_item("rms_position_error", m.rms_position_error)?;
    d.set_item("mean_abs_heading_error", m.mean_abs_heading_error)?;
    d.set_item("rms_heading_error", m.rms_heading_error)?;
    d.set_item("duration", m.duration)?;
    d.set_item("samples", m.samples)?;
    Ok(d)
}

/// Runs ``controller`` (a :class:`TrackingController`, a :class:`Kanayama`
/// or six PID gains; a fresh copy runs) on ``robot`` (default: the paper's
/// :class:`DiffDrive` without a wheel limit) against ``reference``, without
/// holding the GIL.
///
/// Returns a dict of numpy arrays, one value per sample ``t = t0 + k dt``:
/// ``t``, ``x``, ``y``, ``theta`` (the robot), ``ref_x``, ``ref_y``,
/// ``ref_theta``, ``ref_v``, ``ref_omega`` (the reference), ``e_d``,
/// ``e_theta`` (the paper's errors, eq. 14 and 16), ``v``, ``omega`` (the
/// command), ``wheel_left``, ``wheel_right`` (rad/s, after the wheel
/// model's limit); plus ``diverged`` (bool) and ``metrics`` (a dict: ISE,
/// IAE, ITAE, mean and RMS errors over the samples at or after
/// ``metrics_from`` seconds, default all).
///
/// ``duration`` and ``start_time`` default to the reference's own;
/// ``standoff`` defaults to the controller's; ``wheel_model`` (for the
/// recorded wheel speeds) defaults to ``robot``.
#[pyfunction]
#[pyo3(signature = (reference, controller, *, robot = None, dt = ddmr_pid_control::DEFAULT_DT, duration = None,
    start_time = None, initial_pose = None, standoff = None, wheel_model = None, divergence_distance = None,
    metrics_from = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    reference: &PyReference,
    controller: &Bound<'py, PyAny>,
    robot: Option<&PyDiffDrive>,
    dt: f64,
    duration: Option<f64>,
    start_time: Option<f64>,
    initial_pose: Option<&Bound<'py, PyAny>>,
    standoff: Option<f64>,
    wheel_model: Option<&PyDiffDrive>,
    divergence_distance: Option<f64>,
    metrics_from: Option<f64>,
) -> Result<Bound<'py, PyDict>> {
    let mut controller = AnyController::extract(controller)?;
    let robot = robot.map_or_else(DiffDrive::default, |r| r.inner);
    let wheel_model = wheel_model.map_or(robot, |w| w.inner);
    let config = sim_config(
        dt,
        duration,
        start_time,
        initial_pose,
        standoff.unwrap_or_else(|| controller.standoff()),
        wheel_model,
        divergence_distance,
    )?;
    let reference = &reference.inner;
    let (trace, metrics) = py.detach(|| {
        rust_simulate(&robot, controller.as_dyn(), reference, &config).map(|trace| {
            let m = trace.metrics_from(metrics_from.unwrap_or(f64::NEG_INFINITY));
            (trace, m)
        })
    })?;
    let s = trace.samples();
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&ddmr_pid_control::TraceSample) -> f64| vec_array(py, s.iter().map(f).collect());
    d.set_item("t", col(&|s| s.t))?;
    d.set_item("x", col(&|s| s.pose.x))?;
    d.set_item("y", col(&|s| s.pose.y))?;
    d.set_item("theta", col(&|s| s.pose.theta))?;
    d.set_item("ref_x", col(&|s| s.reference.pose.x))?;
    d.set_item("ref_y", col(&|s| s.reference.pose.y))?;
    d.set_item("ref_theta", col(&|s| s.reference.pose.theta))?;
    d.set_item("ref_v", col(&|s| s.reference.v))?;
    d.set_item("ref_omega", col(&|s| s.reference.omega))?;
    d.set_item("e_d", col(&|s| s.e_d))?;
    d.set_item("e_theta", col(&|s| s.e_theta))?;
    d.set_item("v", col(&|s| s.twist.v))?;
    d.set_item("omega", col(&|s| s.twist.omega))?;
    d.set_item("wheel_left", col(&|s| s.wheels.left))?;
    d.set_item("wheel_right", col(&|s| s.wheels.right))?;
    d.set_item("diverged", trace.diverged())?;
    d.set_item("metrics", metrics_dict(py, &metrics)?)?;
    Ok(d)
}

mod costs;

pub(crate) use costs::{PyKanayamaCost, PyTrackingCost, iae, ise, itae, step_metrics};
