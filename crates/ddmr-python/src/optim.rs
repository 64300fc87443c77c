//! `minimize` with the six optimizers of the registry, on a Python callable
//! or a native cost, and the statistics for comparing them.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use ddmr_metaheuristics::{
    Batch, Bounds, Budget, Memo, Objective, Observer, OptimizationResult, Optimizer, Progress, RunOptions, StopReason,
    TestFunction, by_name, registry,
};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::control::{PyKanayamaCost, PyTrackingCost};
use crate::convert::{describe, vec_array};
use crate::errors::{Error, Result, invalid};

/// Every registered optimizer as ``(name, summary)``, in registry order
/// (the paper's abstract: PSO, FPA, CSA, SSA, BWOA, HBPO).
#[pyfunction]
pub(crate) fn optimizers() -> Vec<(&'static str, &'static str)> {
    registry().iter().map(|e| (e.name, e.summary)).collect()
}

type BoxedOptimizer = Box<dyn Optimizer + Send + Sync>;

/// The registered optimizer `name` with its default (the paper's)
/// parameters, evaluating populations in parallel when asked.
fn build(name: &str, parallel: bool) -> Result<BoxedOptimizer> {
    let Some(entry) = by_name(name) else {
        let names: Vec<&str> = registry().iter().map(|e| e.name).collect();
        return Err(invalid(format!(
            "no optimizer {name:?}; registered optimizers: {}",
            names.join(", ")
        )));
    };
    Ok(entry.optimizer_with(RunOptions::new().with_parallel(parallel)))
}

/// Bounds from one ``(low, high)`` pair per dimension (as SciPy's
/// ``differential_evolution``), or an ``N x 2`` array.
fn bounds(obj: &Bound<'_, PyAny>) -> Result<Bounds> {
    let rows = crate::convert::rows(obj, 2, "bounds").map_err(|_| {
        invalid(format!(
            "bounds must be one (low, high) pair per dimension, e.g. [(0, 10)] * 6, got {}",
            describe(obj)
        ))
    })?;
    let (lower, upper) = rows.iter().map(|r| (r[0], r[1])).unzip();
    Ok(Bounds::new(lower, upper)?)
}

/// A Python callable as an objective. Every call happens on the thread
/// that called :func:`minimize`, with the GIL held; the first exception it
/// raises is kept, later evaluations return NaN without calling it, and
/// `minimize` re-raises the exception when the run returns.
/// A borrowed objective as one [`Memo`] can own.
struct Borrowed<'a>(&'a (dyn Objective + Sync));

impl Objective for Borrowed<'_> {
    fn evaluate(&self, x: &[f64]) -> f64 {
        self.0.evaluate(x)
    }

    fn dim(&self) -> Option<usize> {
        self.0.dim()
    }

    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        self.0.evaluate_batch(batch, out);
    }
}

struct PyObjective<'a> {
    func: &'a Py<PyAny>,
    dim: usize,
    vectorized: bool,
    error: Mutex<Option<PyErr>>,
}

impl PyObjective<'_> {
    fn failed(&self) -> bool {
        self.error.lock().map_or(true, |e| e.is_some())
    }

    fn keep(&self, err: PyErr) {
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(err);
        }
    }

    fn call_one(&self, py: Python<'_>, x: &[f64]) -> f64 {
        if self.failed() {
            return f64::NAN;
        }
        let arg = PyArray1::from_slice(py, x);
        let value = self.func.bind(py).call1((arg,)).and_then(|v| {
            v.extract::<f64>().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "the objective must return a float, it returned {}",
                    describe(&v)
                ))
            })
        });
        value.unwrap_or_else(|e| {
            self.keep(e);
            f64::NAN
        })
    }

    fn call_batch(&self, py: Python<'_>, batch: &Batch<'_>, out: &mut [f64]) {
        let n = batch.len();
        let result = numpy::ndarray::Array2::from_shape_vec((n, self.dim), batch.positions().to_vec())
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))
            .and_then(|a| {
                let arg = numpy::IntoPyArray::into_pyarray(a, py);
                let v = self.func.bind(py).call1((arg,))?;
                let values: PyArrayLike1<'_, f64, AllowTypeChange> = v.extract().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(format!(
                        "a vectorized objective must return {n} floats, it returned {}",
                        describe(&v)
                    ))
                })?;
                let values = values.as_array();
                if values.len() != n {
                    return Err(pyo3::exceptions::PyValueError::new_err(format!(
                        "a vectorized objective must return {n} floats (one per row), it returned {}",
                        values.len()
                    )));
                }
                for (o, v) in out.iter_mut().zip(values.iter()) {
                    *o = *v;
                }
                Ok(())
            });
        if let Err(e) = result {
            self.keep(e);
            out.fill(f64::NAN);
        }
    }
}

impl Objective for PyObjective<'_> {
    fn evaluate(&self, x: &[f64]) -> f64 {
        Python::attach(|py| self.call_one(py, x))
    }

    fn dim(&self) -> Option<usize> {
        Some(self.dim)
    }

    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        Python::attach(|py| {
            if let Err(e) = py.check_signals() {
                self.keep(e);
            }
            if self.failed() {
                out.fill(f64::NAN);
            } else if self.vectorized {
                self.call_batch(py, &batch, out);
            } else {
                for (o, row) in out.iter_mut().zip(batch.rows()) {
                    *o = self.call_one(py, row);
                }
            }
        });
    }
}

/// Calls a Python ``callback(progress)`` after each iteration (with the GIL).
struct PyObserver<'a> {
    callback: &'a Py<PyAny>,
    error: &'a Mutex<Option<PyErr>>,
}

impl Observer for PyObserver<'_> {
    fn observe(&mut self, p: &Progress<'_>) {
        Python::attach(|py| {
            if self.error.lock().map_or(true, |e| e.is_some()) {
                return;
            }
            let call = || -> PyResult<()> {
                let d = PyDict::new(py);
                d.set_item("algorithm", p.algorithm)?;
                d.set_item("phase", p.phase)?;
                d.set_item("iteration", p.iteration)?;
                d.set_item("iterations", p.iterations)?;
                d.set_item("evaluations", p.evaluations)?;
                d.set_item("best_value", p.best_value)?;
                d.set_item("best_position", PyArray1::from_slice(py, p.best_position))?;
                self.callback.bind(py).call1((d,))?;
                Ok(())
            };
            if let Err(e) = call()
                && let Ok(mut slot) = self.error.lock()
            {
                *slot = Some(e);
            }
        });
    }
}

/// How often a run looks for a pending signal (Ctrl-C), at most.
const SIGNAL_CHECK_PERIOD: Duration = Duration::from_millis(20);

/// Wraps the run's observer: after each iteration, at most every
/// [`SIGNAL_CHECK_PERIOD`], takes the GIL briefly for
/// `Python::check_signals`; a signal's exception (KeyboardInterrupt for
/// Ctrl-C) is kept in `error` and ends the run, as does an exception the
/// objective raised (`objective_failed`), so `minimize` raises it at once
/// instead of when the budget is used up.
struct Interruptible<'a> {
    inner: &'a mut (dyn Observer + Send),
    error: &'a Mutex<Option<PyErr>>,
    objective_failed: Option<&'a (dyn Fn() -> bool + Sync)>,
    last_check: Instant,
    interrupted: bool,
}

impl<'a> Interruptible<'a> {
    fn new(
        inner: &'a mut (dyn Observer + Send),
        error: &'a Mutex<Option<PyErr>>,
        objective_failed: Option<&'a (dyn Fn() -> bool + Sync)>,
    ) -> Self {
        Self {
            inner,
            error,
            objective_failed,
            last_check: Instant::now(),
            interrupted: false,
        }
    }
}

impl Observer for Interruptible<'_> {
    fn observe(&mut self, p: &Progress<'_>) {
        self.inner.observe(p);
        if self.last_check.elapsed() < SIGNAL_CHECK_PERIOD {
            return;
        }
        self.last_check = Instant::now();
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.interrupted = true;
            if let Ok(mut slot) = self.error.lock()
                && slot.is_none()
            {
                *slot = Some(e);
            }
        }
    }

    fn stop_requested(&self) -> bool {
        self.interrupted || self.inner.stop_requested() || self.objective_failed.is_some_and(|failed| failed())
    }
}

fn stop_name(s: StopReason) -> &'static str {
    match s {
        StopReason::Iterations => "iterations",
        StopReason::MaxEvaluations => "max_evaluations",
        StopReason::Target => "target",
        StopReason::Stall => "stall",
        StopReason::Stopped => "stopped",
        _ => "other",
    }
}

/// What a run of :func:`minimize` found and what it cost.
#[pyclass(name = "OptimizationResult", module = "ddmr", frozen)]
pub(crate) struct PyOptimizationResult {
    inner: OptimizationResult,
    optimizer: &'static str,
}

#[pymethods]
impl PyOptimizationResult {
    /// The best point evaluated (inside the bounds).
    #[getter]
    fn best_position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.best_position)
    }

    /// Its objective value.
    #[getter]
    fn best_value(&self) -> f64 {
        self.inner.best_value
    }

    /// Objective evaluations made.
    #[getter]
    fn evaluations(&self) -> usize {
        self.inner.evaluations
    }

    /// Iterations done.
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations()
    }

    /// Wall-clock time of the run, seconds.
    #[getter]
    fn wall_time(&self) -> f64 {
        self.inner.wall_time.as_secs_f64()
    }

    /// ``"iterations"``, ``"max_evaluations"``, ``"target"`` or ``"stall"``.
    #[getter]
    fn stop_reason(&self) -> &'static str {
        stop_name(self.inner.stop_reason)
    }

    /// The optimizer's name.
    #[getter]
    fn optimizer(&self) -> &'static str {
        self.optimizer
    }

    /// Best value after the initial population and after each iteration.
    #[getter]
    fn convergence<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_array(py, self.inner.convergence())
    }

    /// The history as a dict of arrays: ``iteration``, ``evaluations``, ``best_value``.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let h = &self.inner.history;
        let d = PyDict::new(py);
        d.set_item(
            "iteration",
            PyArray1::from_vec(py, h.iter().map(|p| p.iteration as u64).collect()),
        )?;
        d.set_item(
            "evaluations",
            PyArray1::from_vec(py, h.iter().map(|p| p.evaluations as u64).collect()),
        )?;
        d.set_item("best_value", vec_array(py, h.iter().map(|p| p.best_value).collect()))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "OptimizationResult(optimizer={:?}, best_value={}, best_position={:?}, evaluations={}, stop_reason={:?})",
            self.optimizer,
            self.inner.best_value,
            self.inner.best_position,
            self.inner.evaluations,
            stop_name(self.inner.stop_reason)
        )
    }
}

/// A benchmark function with a known optimum (``"sphere"``,
/// ``"rosenbrock"``, ``"rastrigin"``, ``"ackley"``, ``"griewank"``,
/// ``"schwefel-2.26"``) in ``dim`` dimensions: callable, and a native
/// objective for :func:`minimize` (no Python call per evaluation).
#[pyclass(name = "TestFunction", module = "ddmr", frozen)]
pub(crate) struct PyTestFunction {
    f: TestFunction,
    dim: usize,
}

impl Objective for PyTestFunction {
    fn evaluate(&self, x: &[f64]) -> f64 {
        self.f.evaluate(x)
    }

    fn dim(&self) -> Option<usize> {
        Some(self.dim)
    }
}

#[pymethods]
impl PyTestFunction {
    #[new]
    fn new(name: &str, dim: usize) -> Result<Self> {
        let Some(f) = TestFunction::ALL.into_iter().find(|f| f.name() == name) else {
            let names: Vec<&str> = TestFunction::ALL.iter().map(|f| f.name()).collect();
            return Err(invalid(format!(
                "no test function {name:?}; known: {}",
                names.join(", ")
            )));
        };
        if dim == 0 {
            return Err(invalid("dim must be at least 1"));
        }
        Ok(Self { f, dim })
    }

    /// The function's value at ``x``.
    fn __call__(&self, x: PyArrayLike1<'_, f64, AllowTypeChange>) -> Result<f64> {
        Ok(self.f.evaluate(&crate::convert::vec1(&x, "x")?))
    }

    /// The standard box, one ``(low, high)`` pair per dimension.
    #[getter]
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-self.f.half_width(), self.f.half_width()); self.dim]
    }

    /// ``(x*, f(x*))``, the global minimiser and minimum.
    #[getter]
    fn optimum<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, f64) {
        let (x, v) = self.f.optimum(self.dim);
        (PyArray1::from_vec(py, x), v)
    }

    /// The function's name.
    #[getter]
    fn name(&self) -> &'static str {
        self.f.name()
    }

    /// The number of dimensions.
    #[getter]
    fn dim(&self) -> usize {
        self.dim
    }

    fn __repr__(&self) -> String {
        format!("TestFunction({:?}, dim={})", self.f.name(), self.dim)
    }
}

/// Minimises ``objective`` over ``bounds`` (one ``(low, high)`` pair per
/// dimension) with a registered optimizer (see :func:`optimizers`; the
/// paper's parameters), drawing every random number from a ChaCha8 RNG
/// seeded with ``seed``: the same seed gives the same result as the Rust
/// API, bit for bit.
///
/// ``objective`` is a Python callable ``f(x: ndarray) -> float`` (called
/// with the GIL held, one call per evaluation; with ``vectorized=True`` one
/// call per population, ``f(X: (n, dim) ndarray) -> (n,) array``), or a
/// native cost (:class:`TrackingCost`, :class:`KanayamaCost`,
/// :class:`TestFunction`), which runs without the GIL and, with
/// ``parallel=True``, evaluates each population on all cores.
///
/// The budget: ``population`` agents for ``iterations`` iterations, stopping
/// early after ``max_evaluations`` evaluations, at ``target`` or after
/// ``stall_limit`` iterations without improvement. ``callback(progress)``
/// (a dict: ``algorithm``, ``phase``, ``iteration``, ``iterations``,
/// ``evaluations``, ``best_value``, ``best_position``) runs after the
/// initial population and after each iteration.
///
/// Ctrl-C (or any signal whose handler raises) ends the run after the
/// iteration under way and raises the handler's exception
/// (``KeyboardInterrupt``), for native costs too; so does an exception
/// raised by the objective.
///
/// ``memo=True`` answers points evaluated before (a candidate clamped onto
/// the same corner of the bounds again) from memory instead of calling the
/// objective, and sends each new point once (the Rust ``Memo``): the same
/// result, sooner when points repeat, for an objective that is a function
/// of ``x`` alone (every native cost is; a Python callable with state or
/// randomness is not).
#[pyfunction]
#[pyo3(signature = (objective, bounds, *, optimizer = "HBPO", population = 30, iterations = 100, seed = 0,
    max_evaluations = None, target = None, stall_limit = None, parallel = false, vectorized = false, callback = None,
    memo = false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn minimize(
    py: Python<'_>,
    objective: &Bound<'_, PyAny>,
    bounds: &Bound<'_, PyAny>,
    optimizer: &str,
    population: usize,
    iterations: usize,
    seed: u64,
    max_evaluations: Option<usize>,
    target: Option<f64>,
    stall_limit: Option<usize>,
    parallel: bool,
    vectorized: bool,
    callback: Option<Py<PyAny>>,
    memo: bool,
) -> Result<PyOptimizationResult> {
    let bounds = self::bounds(bounds)?;
    let mut budget = Budget::new(population, iterations)?;
    if let Some(n) = max_evaluations {
        budget = budget.with_max_evaluations(n)?;
    }
    if let Some(t) = target {
        budget = budget.with_target(t)?;
    }
    if let Some(n) = stall_limit {
        budget = budget.with_stall_limit(n)?;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let callback_error: Mutex<Option<PyErr>> = Mutex::new(None);
    let mut observer = callback.as_ref().map(|c| PyObserver {
        callback: c,
        error: &callback_error,
    });
    let observer: &mut (dyn Observer + Send) = match observer.as_mut() {
        Some(o) => o,
        None => &mut (),
    };

    let native: Option<&(dyn Objective + Sync)> = if let Ok(c) = objective.cast::<PyTrackingCost>() {
        Some(&c.get().inner)
    } else if let Ok(c) = objective.cast::<PyKanayamaCost>() {
        Some(&c.get().inner)
    } else if let Ok(c) = objective.cast::<PyTestFunction>() {
        Some(c.get())
    } else {
        None
    };
    let result = if let Some(native) = native {
        if vectorized {
            return Err(invalid(
                "vectorized=True is for Python callables; a native cost is batched in Rust already",
            ));
        }
        let opt = build(optimizer, parallel)?;
        let rng = &mut rng;
        let bounds = &bounds;
        let budget = &budget;
        let mut observer = Interruptible::new(observer, &callback_error, None);
        let observer = &mut observer;
        py.detach(move || {
            if memo {
                opt.minimize_observed(&Memo::new(Borrowed(native)), bounds, budget, rng, observer)
            } else {
                opt.minimize_observed(native, bounds, budget, rng, observer)
            }
        })
    } else {
        if !objective.is_callable() {
            return Err(invalid(format!(
                "objective must be a callable f(x) -> float or a native cost (TrackingCost, KanayamaCost, \
                 TestFunction), got {}",
                describe(objective)
            )));
        }
        if parallel {
            return Err(invalid(
                "parallel=True needs a native cost (TrackingCost, KanayamaCost, TestFunction): a Python \
                 callable runs with the GIL, one evaluation at a time; pass vectorized=True to evaluate a \
                 whole population in one call instead",
            ));
        }
        let func = objective.clone().unbind();
        let wrapped = PyObjective {
            func: &func,
            dim: bounds.dim(),
            vectorized,
            error: Mutex::new(None),
        };
        let opt = build(optimizer, false)?;
        let failed = || wrapped.failed();
        let mut observer = Interruptible::new(observer, &callback_error, Some(&failed));
        let result = if memo {
            opt.minimize_observed(
                &Memo::new(Borrowed(&wrapped)),
                &bounds,
                &budget,
                &mut rng,
                &mut observer,
            )
        } else {
            opt.minimize_observed(&wrapped, &bounds, &budget, &mut rng, &mut observer)
        };
        if let Some(e) = wrapped.error.into_inner().ok().flatten() {
            return Err(Error::Py(e));
        }
        result
    };
    if let Some(e) = callback_error.into_inner().ok().flatten() {
        return Err(Error::Py(e));
    }
    let result = result?;
    Ok(PyOptimizationResult {
        inner: result,
        optimizer: by_name(optimizer).map_or("optimizer", |e| e.name),
    })
}
