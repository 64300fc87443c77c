//! The tracking costs (the optimizers' native objectives) and the error
//! integrals and step metrics.

use super::*;

/// Rows of an ``N x dim`` float array-like, row-major.
fn batch_rows(gains: &Bound<'_, PyAny>, dim: usize) -> Result<(Vec<f64>, usize)> {
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = gains.extract().map_err(|_| {
        invalid(format!(
            "gains must be an N x {dim} array of numbers, got {}",
            describe(gains)
        ))
    })?;
    let view = a.as_array();
    if view.ncols() != dim {
        return Err(invalid(format!(
            "gains must have {dim} columns, got an array of shape {:?}",
            view.shape()
        )));
    }
    crate::convert::check_elements("gains", view.shape())?;
    Ok((view.iter().copied().collect(), view.nrows()))
}

fn one_row(gains: &Bound<'_, PyAny>) -> Result<Vec<f64>> {
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = gains.extract().map_err(|_| {
        invalid(format!(
            "gains must be a 1-D sequence of numbers, got {}",
            describe(gains)
        ))
    })?;
    crate::convert::vec1(&a, "gains")
}

/// The paper's tuning objective: the ISE of eq. 24 (``∫e_d² dt + ∫e_theta² dt``)
/// of the :class:`TrackingController` with six gains tracking ``reference``
/// on ``robot``, the reference sampled once up front.
///
/// ``cost(gains)`` evaluates one gain vector, :meth:`evaluate_batch` many
/// (rows of an ``N x 6`` array, SIMD lanes); both without the GIL, and
/// ``inf`` for divergence or malformed gains. Passed to :func:`minimize`
/// it runs entirely in Rust (in parallel with ``parallel=True``).
/// ``template`` supplies the PID options, stand-off and drive (its gains
/// are replaced); the other keyword arguments are those of :func:`simulate`.
#[pyclass(name = "TrackingCost", module = "ddmr", frozen)]
pub(crate) struct PyTrackingCost {
    pub(crate) inner: TrackingCost<DiffDrive>,
}

/// The Kanayama counterpart of :class:`TrackingCost`: the ISE of the pose
/// error for three gains ``(kx, ky, ktheta)``.
#[pyclass(name = "KanayamaCost", module = "ddmr", frozen)]
pub(crate) struct PyKanayamaCost {
    pub(crate) inner: KanayamaCost<DiffDrive>,
}

#[pymethods]
impl PyTrackingCost {
    #[new]
    #[pyo3(signature = (reference, *, robot = None, dt = ddmr_pid_control::DEFAULT_DT, duration = None, start_time = None,
        initial_pose = None, standoff = None, divergence_distance = None, template = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        reference: &PyReference,
        robot: Option<&PyDiffDrive>,
        dt: f64,
        duration: Option<f64>,
        start_time: Option<f64>,
        initial_pose: Option<&Bound<'_, PyAny>>,
        standoff: Option<f64>,
        divergence_distance: Option<f64>,
        template: Option<&PyTrackingController>,
    ) -> Result<Self> {
        let robot = robot.map_or_else(DiffDrive::default, |r| r.inner);
        let standoff = standoff.unwrap_or_else(|| template.map_or(DEFAULT_STANDOFF, |t| t.inner.standoff()));
        let config = sim_config(
            dt,
            duration,
            start_time,
            initial_pose,
            standoff,
            robot,
            divergence_distance,
        )?;
        let reference = &reference.inner;
        let mut cost = py.detach(|| TrackingCost::new(robot, reference, &config))?;
        if let Some(t) = template {
            cost = cost.with_template(t.inner);
        }
        Ok(Self { inner: cost })
    }

    /// The ISE of ``gains`` = ``[kp1, ki1, kd1, kp2, ki2, kd2]``.
    fn __call__(&self, py: Python<'_>, gains: &Bound<'_, PyAny>) -> Result<f64> {
        let g = one_row(gains)?;
        Ok(py.detach(|| self.inner.evaluate(&g)))
    }

    /// The ISE of each row of an ``N x 6`` array, as an ``N`` array.
    fn evaluate_batch<'py>(&self, py: Python<'py>, gains: &Bound<'py, PyAny>) -> Result<Bound<'py, PyArray1<f64>>> {
        let (flat, n) = batch_rows(gains, self.inner.gain_count())?;
        let mut out = vec![0.0; n];
        py.detach(|| self.inner.evaluate_batch(&flat, &mut out));
        Ok(PyArray1::from_vec(py, out))
    }

    /// The ISE by the generic scalar loop (the reference the SIMD kernel is tested against).
    fn evaluate_reference(&self, py: Python<'_>, gains: &Bound<'_, PyAny>) -> Result<f64> {
        let g = one_row(gains)?;
        Ok(py.detach(|| self.inner.evaluate_reference(&g)))
    }

    /// Number of gains, 6.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.gain_count()
    }

    /// Simulation steps per evaluation.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps()
    }

    fn __repr__(&self) -> String {
        format!("TrackingCost(dim=6, steps={})", self.inner.steps())
    }
}

#[pymethods]
impl PyKanayamaCost {
    #[new]
    #[pyo3(signature = (reference, *, robot = None, dt = ddmr_pid_control::DEFAULT_DT, duration = None, start_time = None,
        initial_pose = None, divergence_distance = None, template = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        reference: &PyReference,
        robot: Option<&PyDiffDrive>,
        dt: f64,
        duration: Option<f64>,
        start_time: Option<f64>,
        initial_pose: Option<&Bound<'_, PyAny>>,
        divergence_distance: Option<f64>,
        template: Option<&PyKanayama>,
    ) -> Result<Self> {
        let robot = robot.map_or_else(DiffDrive::default, |r| r.inner);
        let config = sim_config(
            dt,
            duration,
            start_time,
            initial_pose,
            DEFAULT_STANDOFF,
            robot,
            divergence_distance,
        )?;
        let reference = &reference.inner;
        let mut cost = py.detach(|| KanayamaCost::new(robot, reference, &config))?;
        if let Some(t) = template {
            cost = cost.with_template(t.inner);
        }
        Ok(Self { inner: cost })
    }

    /// The pose ISE of ``gains`` = ``(kx, ky, ktheta)``.
    fn __call__(&self, py: Python<'_>, gains: &Bound<'_, PyAny>) -> Result<f64> {
        let g = one_row(gains)?;
        Ok(py.detach(|| self.inner.evaluate(&g)))
    }

    /// The cost of each row of an ``N x 3`` array.
    fn evaluate_batch<'py>(&self, py: Python<'py>, gains: &Bound<'py, PyAny>) -> Result<Bound<'py, PyArray1<f64>>> {
        let (flat, n) = batch_rows(gains, self.inner.gain_count())?;
        let mut out = vec![0.0; n];
        py.detach(|| self.inner.evaluate_batch(&flat, &mut out));
        Ok(PyArray1::from_vec(py, out))
    }

    /// Number of gains, 3.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.gain_count()
    }

    fn __repr__(&self) -> String {
        "KanayamaCost(dim=3)".to_owned()
    }
}

/// Integral of squared ``values`` sampled every ``dt`` seconds (trapezoidal).
#[pyfunction]
pub(crate) fn ise(values: PyArrayLike1<'_, f64, AllowTypeChange>, dt: f64) -> Result<f64> {
    Ok(ddmr_pid_control::ise(&crate::convert::vec1(&values, "values")?, dt)?)
}

/// Integral of absolute ``values`` (trapezoidal).
#[pyfunction]
pub(crate) fn iae(values: PyArrayLike1<'_, f64, AllowTypeChange>, dt: f64) -> Result<f64> {
    Ok(ddmr_pid_control::iae(&crate::convert::vec1(&values, "values")?, dt)?)
}

/// Integral of time times absolute ``values`` (trapezoidal, t from 0).
#[pyfunction]
pub(crate) fn itae(values: PyArrayLike1<'_, f64, AllowTypeChange>, dt: f64) -> Result<f64> {
    Ok(ddmr_pid_control::itae(&crate::convert::vec1(&values, "values")?, dt)?)
}

/// Step-response characteristics of ``values`` at ``times`` from ``initial``
/// to ``target``: a dict with ``rise_time`` (10-90 %, or ``None``),
/// ``overshoot_percent``, ``settling_time`` (2 %, or ``None``),
/// ``steady_state_error``, ``peak`` and ``peak_time`` (crossings interpolated).
#[pyfunction]
pub(crate) fn step_metrics<'py>(
    py: Python<'py>,
    times: PyArrayLike1<'py, f64, AllowTypeChange>,
    values: PyArrayLike1<'py, f64, AllowTypeChange>,
    initial: f64,
    target: f64,
) -> Result<Bound<'py, PyDict>> {
    let m: StepMetrics = ddmr_pid_control::step_metrics(
        &crate::convert::vec1(&times, "times")?,
        &crate::convert::vec1(&values, "values")?,
        initial,
        target,
    )?;
    let d = PyDict::new(py);
    d.set_item("rise_time", m.rise_time)?;
    d.set_item("overshoot_percent", m.overshoot_percent)?;
    d.set_item("settling_time", m.settling_time)?;
    d.set_item("steady_state_error", m.steady_state_error)?;
    d.set_item("peak", m.peak)?;
    d.set_item("peak_time", m.peak_time)?;
    Ok(d)
}
