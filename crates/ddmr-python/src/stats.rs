//! Statistics for comparing optimizer runs: the Mann-Whitney U test and
//! the five-number summary, on numpy arrays.

use ddmr_metaheuristics::{MannWhitneyMethod, Summary};
use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{Result, invalid};

/// Two-sided Mann-Whitney U test of sample ``a`` against ``b``:
/// ``(u, p_value, method)`` with ``u`` of the first sample (SciPy's ``U1``)
/// and ``method`` ``"exact"`` or ``"asymptotic"`` (``"auto"``: exact when
/// there are no ties and both samples have fewer than 50 values).
#[pyfunction]
#[pyo3(signature = (a, b, method = "auto"))]
pub(crate) fn mann_whitney_u(
    a: PyArrayLike1<'_, f64, AllowTypeChange>,
    b: PyArrayLike1<'_, f64, AllowTypeChange>,
    method: &str,
) -> Result<(f64, f64, &'static str)> {
    let method = match method {
        "auto" => MannWhitneyMethod::Auto,
        "exact" => MannWhitneyMethod::Exact,
        "asymptotic" => MannWhitneyMethod::Asymptotic,
        other => {
            return Err(invalid(format!(
                "method must be \"auto\", \"exact\" or \"asymptotic\", got {other:?}"
            )));
        }
    };
    let t = ddmr_metaheuristics::mann_whitney_u_with(
        &crate::convert::vec1(&a, "a")?,
        &crate::convert::vec1(&b, "b")?,
        method,
    )?;
    let used = if t.method == MannWhitneyMethod::Exact {
        "exact"
    } else {
        "asymptotic"
    };
    Ok((t.u, t.p_value, used))
}

/// Summary statistics of ``values`` (infinite values allowed): a dict with
/// ``n``, ``mean``, ``sd``, ``median``, ``q1``, ``q3``, ``best``, ``worst``.
#[pyfunction]
pub(crate) fn summary<'py>(
    py: Python<'py>,
    values: PyArrayLike1<'py, f64, AllowTypeChange>,
) -> Result<Bound<'py, PyDict>> {
    let s = Summary::of(&crate::convert::vec1(&values, "values")?)?;
    let d = PyDict::new(py);
    d.set_item("n", s.n)?;
    d.set_item("mean", s.mean)?;
    d.set_item("sd", s.sd)?;
    d.set_item("median", s.median)?;
    d.set_item("q1", s.q1)?;
    d.set_item("q3", s.q3)?;
    d.set_item("best", s.best)?;
    d.set_item("worst", s.worst)?;
    Ok(d)
}
