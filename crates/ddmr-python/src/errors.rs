//! Rust errors as Python exceptions.
//!
//! Every error of the Rust crates becomes one of the classes below, with the
//! Rust message (which names the parameter, the value and the fix) as its
//! text. The classes are made at import time with `type(name, bases, ns)`
//! because two of them need two bases (`InvalidInput` is a `ValueError` and
//! a `DdmrError`), which `pyo3::create_exception!` cannot express.
//!
//! | class | bases | raised for |
//! |---|---|---|
//! | `DdmrError` | `Exception` | base of every ddmr error |
//! | `InvalidInput` | `DdmrError`, `ValueError` | a parameter out of its domain, a request the planner rejects, a malformed array |
//! | `MapFileError` | `InvalidInput` | a malformed ROS map (PGM or YAML) |
//! | `MapIoError` | `DdmrError`, `OSError` | a map, scenario or recording file that cannot be read or written |
//! | `NoPathFound` | `DdmrError`, `RuntimeError` | a planner that stopped without a path (attributes `reason`, `iterations`, `nodes`, `wall_time`) |

use std::fmt::Display;

use ddmr_occupancy_grid::{GridError, MapError, PlanError, StopReason};
use pyo3::exceptions::{PyException, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// The exception classes, created once by [`register`].
struct Classes {
    ddmr: Py<PyType>,
    invalid: Py<PyType>,
    map_file: Py<PyType>,
    map_io: Py<PyType>,
    no_path: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

fn make_class<'py>(
    py: Python<'py>,
    name: &str,
    bases: &[&Bound<'py, PyType>],
    doc: &str,
) -> PyResult<Bound<'py, PyType>> {
    let ns = PyDict::new(py);
    ns.set_item("__module__", "ddmr")?;
    ns.set_item("__doc__", doc)?;
    let bases = PyTuple::new(py, bases)?;
    let class = py.get_type::<PyType>().call1((name, bases, ns))?;
    Ok(class.cast_into::<PyType>()?)
}

/// Creates the exception classes and adds them to the module `m`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let exception = py.get_type::<PyException>();
    let value_error = py.get_type::<PyValueError>();
    let os_error = py.get_type::<PyOSError>();
    let runtime_error = py.get_type::<PyRuntimeError>();
    let ddmr = make_class(
        py,
        "DdmrError",
        &[&exception],
        "Base class of every error raised by ddmr.",
    )?;
    let invalid = make_class(
        py,
        "InvalidInput",
        &[&ddmr, &value_error],
        "A parameter out of its domain or a request that cannot be served (the message names the\n\
         parameter, the value and the fix). A ValueError.",
    )?;
    let map_file = make_class(
        py,
        "MapFileError",
        &[&invalid],
        "A ROS map file (PGM image or YAML) that is malformed; the message says where.",
    )?;
    let map_io = make_class(
        py,
        "MapIoError",
        &[&ddmr, &os_error],
        "A map, scenario or recording file that cannot be read or written. An OSError.",
    )?;
    let no_path = make_class(
        py,
        "NoPathFound",
        &[&ddmr, &runtime_error],
        "A planner stopped without reaching the goal. Attributes: reason (str), iterations (int),\n\
         nodes (int), wall_time (float, seconds).",
    )?;
    for class in [&ddmr, &invalid, &map_file, &map_io, &no_path] {
        m.add(class.name()?, class)?;
    }
    let classes = Classes {
        ddmr: ddmr.unbind(),
        invalid: invalid.unbind(),
        map_file: map_file.unbind(),
        map_io: map_io.unbind(),
        no_path: no_path.unbind(),
    };
    // A second import of the module (sub-interpreters are not supported)
    // keeps the first classes.
    let _ = CLASSES.set(py, classes);
    Ok(())
}

/// The error of every binding: a Python exception already made, or a Rust
/// error on its way to one.
#[derive(Debug)]
pub(crate) enum Error {
    /// A Python exception (raised by a callback or by argument extraction).
    Py(PyErr),
    /// `InvalidInput` with this message.
    Invalid(String),
    /// `MapFileError` with this message.
    MapFile(String),
    /// `MapIoError` with this message.
    MapIo(String),
    /// `NoPathFound`.
    NoPath {
        message: String,
        reason: StopReason,
        iterations: usize,
        nodes: usize,
        wall_time: f64,
    },
}

/// The bindings' result type.
pub(crate) type Result<T> = std::result::Result<T, Error>;

/// `InvalidInput` with `message`.
pub(crate) fn invalid(message: impl Display) -> Error {
    Error::Invalid(message.to_string())
}

fn reason_name(reason: StopReason) -> &'static str {
    match reason {
        StopReason::IterationLimit { .. } => "iteration_limit",
        StopReason::NodeLimit { .. } => "node_limit",
        StopReason::TimeLimit => "time_limit",
        StopReason::Exhausted => "exhausted",
        StopReason::Blocked => "blocked",
        _ => "other",
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Self::Py(e)
    }
}

impl From<PlanError> for Error {
    fn from(e: PlanError) -> Self {
        match &e {
            PlanError::NoPathFound { reason, stats } => Self::NoPath {
                message: e.to_string(),
                reason: *reason,
                iterations: stats.iterations,
                nodes: stats.nodes,
                wall_time: stats.wall_time.as_secs_f64(),
            },
            _ => invalid(e),
        }
    }
}

impl From<MapError> for Error {
    fn from(e: MapError) -> Self {
        match e {
            MapError::Io { .. } | MapError::NotAFile { .. } => Self::MapIo(e.to_string()),
            MapError::Grid(g) => g.into(),
            _ => Self::MapFile(e.to_string()),
        }
    }
}

impl From<ddmr_scenarios::ScenarioError> for Error {
    fn from(e: ddmr_scenarios::ScenarioError) -> Self {
        match e {
            ddmr_scenarios::ScenarioError::Io { .. } => Self::MapIo(e.to_string()),
            ddmr_scenarios::ScenarioError::Map(m) => m.into(),
            _ => invalid(e),
        }
    }
}

/// Errors that are always bad input.
impl From<ddmr_recording::RecordingError> for Error {
    fn from(e: ddmr_recording::RecordingError) -> Self {
        match e {
            ddmr_recording::RecordingError::Io { .. } => Self::MapIo(e.to_string()),
            _ => invalid(e),
        }
    }
}

macro_rules! invalid_input {
    ($($t:ty),* $(,)?) => {$(
        impl From<$t> for Error {
            fn from(e: $t) -> Self {
                invalid(e)
            }
        }
    )*};
}

invalid_input!(
    ddmr_navigation::NavError,
    GridError,
    ddmr_kinematics::KinematicsError,
    ddmr_kinematics::ParamError,
    ddmr_sampling_planners::ConfigError,
    ddmr_hybrid_astar::HybridAStarError,
    ddmr_pid_control::ControlError,
    ddmr_metaheuristics::OptimizeError,
    ddmr_metaheuristics::StatsError,
);

impl From<Error> for PyErr {
    fn from(e: Error) -> Self {
        Python::attach(|py| {
            let Some(classes) = CLASSES.get(py) else {
                // Only before the module finished importing.
                return PyValueError::new_err(format!("{e:?}"));
            };
            let raise = |class: &Py<PyType>, message: String| PyErr::from_type(class.bind(py).clone(), (message,));
            match e {
                Error::Py(e) => e,
                Error::Invalid(m) => raise(&classes.invalid, m),
                Error::MapFile(m) => raise(&classes.map_file, m),
                Error::MapIo(m) => raise(&classes.map_io, m),
                Error::NoPath {
                    message,
                    reason,
                    iterations,
                    nodes,
                    wall_time,
                } => {
                    let made = classes.no_path.bind(py).call1((message.clone(),)).and_then(|err| {
                        err.setattr("reason", reason_name(reason))?;
                        err.setattr("iterations", iterations)?;
                        err.setattr("nodes", nodes)?;
                        err.setattr("wall_time", wall_time)?;
                        Ok(err)
                    });
                    match made {
                        Ok(err) => PyErr::from_value(err),
                        Err(_) => raise(&classes.ddmr, message),
                    }
                }
            }
        })
    }
}
