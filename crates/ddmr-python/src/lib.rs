//! Python bindings of ddmr: the extension module `ddmr._ddmr`, which the
//! pure-Python package `ddmr` (`python/ddmr/__init__.py`) re-exports.
//!
//! Built by maturin (`pip install ./crates/ddmr-python`) on PyO3's stable
//! ABI (abi3, CPython 3.9 and later); the Python API, its type stubs and
//! its tests are in this crate's `python/` and `tests/` folders, and
//! `README.md` shows it in use. The bindings add no planning or control
//! logic: each class wraps the Rust type of the same name (a `Grid` is an
//! `OccupancyGrid`), each function the Rust function, with Rust errors
//! turned into the Python exceptions listed in `src/errors.rs`.

// PyO3 extracts Python arguments into owned values (`PyArrayLike1`, `Vec`,
// `Py<PyAny>`), so functions take them by value.
#![allow(clippy::needless_pass_by_value)]

use pyo3::prelude::*;

mod control;
mod convert;
mod costmap;
mod curves;
pub(crate) mod errors;
mod grid;
mod navigation;
mod obstacles;
mod optim;
mod planning;
mod scenario;
mod stats;
mod tracks;

/// The extension module.
#[pymodule]
fn _ddmr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;

    m.add_class::<grid::PyGrid>()?;
    m.add_class::<obstacles::PyShape>()?;
    m.add_class::<obstacles::PyMovingObstacle>()?;
    m.add_class::<grid::PyWorld>()?;
    m.add_class::<tracks::PyTrack>()?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<navigation::PyNavigationRecord>()?;
    m.add_function(wrap_pyfunction!(navigation::navigate, m)?)?;
    costmap::register(m)?;

    m.add_class::<planning::PyPath>()?;
    m.add_class::<planning::PyPlan>()?;
    m.add_class::<planning::PyPlanStats>()?;
    m.add_class::<planning::PyPlanner>()?;
    m.add_function(wrap_pyfunction!(planning::planners, m)?)?;

    m.add_class::<curves::PyCurve>()?;
    m.add_function(wrap_pyfunction!(curves::reeds_shepp, m)?)?;
    m.add_function(wrap_pyfunction!(curves::reeds_shepp_length, m)?)?;
    m.add_function(wrap_pyfunction!(curves::dubins, m)?)?;
    m.add_function(wrap_pyfunction!(curves::dubins_length, m)?)?;

    m.add_class::<control::PyDiffDrive>()?;
    m.add_class::<control::PyReference>()?;
    m.add_class::<control::PyTrackingController>()?;
    m.add_class::<control::PyKanayama>()?;
    m.add_class::<control::PyTrackingCost>()?;
    m.add_class::<control::PyKanayamaCost>()?;
    m.add_function(wrap_pyfunction!(control::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(control::ise, m)?)?;
    m.add_function(wrap_pyfunction!(control::iae, m)?)?;
    m.add_function(wrap_pyfunction!(control::itae, m)?)?;
    m.add_function(wrap_pyfunction!(control::step_metrics, m)?)?;

    m.add_class::<optim::PyOptimizationResult>()?;
    m.add_class::<optim::PyTestFunction>()?;
    m.add_function(wrap_pyfunction!(optim::optimizers, m)?)?;
    m.add_function(wrap_pyfunction!(optim::minimize, m)?)?;
    m.add_function(wrap_pyfunction!(stats::mann_whitney_u, m)?)?;
    m.add_function(wrap_pyfunction!(stats::summary, m)?)?;
    Ok(())
}
