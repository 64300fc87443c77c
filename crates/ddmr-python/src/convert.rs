//! Conversions between Python values and the Rust vocabulary (poses,
//! points, arrays).

use ddmr_kinematics::{Direction, Point, Pose2};
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike2};
use pyo3::prelude::*;

use crate::errors::{Result, invalid};

/// A pose from `(x, y)` or `(x, y, theta)` (any sequence of numbers).
pub(crate) fn pose(obj: &Bound<'_, PyAny>, name: &str) -> Result<Pose2> {
    if let Ok((x, y, theta)) = obj.extract::<(f64, f64, f64)>() {
        return Ok(Pose2::new(x, y, theta));
    }
    if let Ok((x, y)) = obj.extract::<(f64, f64)>() {
        return Ok(Pose2::new(x, y, 0.0));
    }
    match obj.extract::<Vec<f64>>() {
        Ok(v) if v.len() == 3 => Ok(Pose2::new(v[0], v[1], v[2])),
        Ok(v) if v.len() == 2 => Ok(Pose2::new(v[0], v[1], 0.0)),
        _ => Err(invalid(format!(
            "{name} must be (x, y) or (x, y, theta) in metres and radians, got {}",
            describe(obj)
        ))),
    }
}

/// A point from `(x, y)`.
pub(crate) fn point(obj: &Bound<'_, PyAny>, name: &str) -> Result<Point> {
    if let Ok((x, y)) = obj.extract::<(f64, f64)>() {
        return Ok(Point::new(x, y));
    }
    match obj.extract::<Vec<f64>>() {
        Ok(v) if v.len() == 2 => Ok(Point::new(v[0], v[1])),
        _ => Err(invalid(format!(
            "{name} must be a point (x, y) in metres, got {}",
            describe(obj)
        ))),
    }
}

/// `repr(obj)`, shortened.
pub(crate) fn describe(obj: &Bound<'_, PyAny>) -> String {
    let text = obj.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string());
    if text.chars().count() > 60 {
        let cut: String = text.chars().take(57).collect();
        format!("{cut}...")
    } else {
        text
    }
}

/// The most elements an array argument copied into Rust may have (2^28,
/// the grid's `MAX_CELLS`: 2 GiB of floats); a larger one, such as a huge
/// broadcast view that takes no memory, is refused before it is copied.
pub(crate) const MAX_ARRAY_ELEMENTS: usize = 1 << 28;

/// Refuses an array of `shape` with more than [`MAX_ARRAY_ELEMENTS`] elements.
pub(crate) fn check_elements(name: &str, shape: &[usize]) -> Result<()> {
    let elements = shape.iter().try_fold(1_usize, |n, &d| n.checked_mul(d));
    if elements.is_none_or(|n| n > MAX_ARRAY_ELEMENTS) {
        return Err(invalid(format!(
            "{name} has shape {shape:?}, more than the {MAX_ARRAY_ELEMENTS} elements an array argument may have; \
             pass a smaller array"
        )));
    }
    Ok(())
}

/// The numbers of a 1-D array argument, at most [`MAX_ARRAY_ELEMENTS`].
pub(crate) fn vec1(a: &numpy::PyArrayLike1<'_, f64, numpy::AllowTypeChange>, name: &str) -> Result<Vec<f64>> {
    let view = a.as_array();
    check_elements(name, view.shape())?;
    Ok(view.to_vec())
}

/// Rows of an `N x k` array-like of floats (lists are converted), at most
/// [`MAX_ARRAY_ELEMENTS`] numbers.
pub(crate) fn rows(obj: &Bound<'_, PyAny>, k: usize, name: &str) -> Result<Vec<Vec<f64>>> {
    let array: PyArrayLike2<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        invalid(format!(
            "{name} must be an N x {k} array of numbers, got {}",
            describe(obj)
        ))
    })?;
    let view = array.as_array();
    if view.ncols() != k {
        return Err(invalid(format!(
            "{name} must have {k} columns, got an array of shape {:?}",
            view.shape()
        )));
    }
    check_elements(name, view.shape())?;
    Ok(view.rows().into_iter().map(|r| r.to_vec()).collect())
}

/// Points from an `N x 2` array-like.
pub(crate) fn points(obj: &Bound<'_, PyAny>, name: &str) -> Result<Vec<Point>> {
    Ok(rows(obj, 2, name)?
        .into_iter()
        .map(|r| Point::new(r[0], r[1]))
        .collect())
}

/// Poses from an `N x 3` array-like.
pub(crate) fn poses(obj: &Bound<'_, PyAny>, name: &str) -> Result<Vec<Pose2>> {
    Ok(rows(obj, 3, name)?
        .into_iter()
        .map(|r| Pose2::new(r[0], r[1], r[2]))
        .collect())
}

/// An `N x 3` array of `(x, y, theta)` rows.
pub(crate) fn poses_array<'py>(py: Python<'py>, poses: &[Pose2]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = poses.iter().flat_map(|p| [p.x, p.y, p.theta]).collect();
    rows_array(py, flat, 3)
}

/// An `N x k` array from row-major values (`flat.len()` a multiple of `k`).
pub(crate) fn rows_array<'py>(py: Python<'py>, flat: Vec<f64>, k: usize) -> Bound<'py, PyArray2<f64>> {
    let n = flat.len() / k;
    match Array2::from_shape_vec((n, k), flat) {
        Ok(a) => a.into_pyarray(py),
        // Unreachable for callers that pass whole rows; an empty array keeps it panic-free.
        Err(_) => Array2::<f64>::zeros((0, k)).into_pyarray(py),
    }
}

/// `+1` forward, `-1` reverse.
pub(crate) fn direction_sign(d: Direction) -> i8 {
    if d.is_reverse() { -1 } else { 1 }
}

/// A direction from `+1`/`-1` (or any positive / negative number).
pub(crate) fn direction_from(v: f64) -> Result<Direction> {
    if v > 0.0 {
        Ok(Direction::Forward)
    } else if v < 0.0 {
        Ok(Direction::Reverse)
    } else {
        Err(invalid(format!(
            "a direction must be +1 (forward) or -1 (reverse), got {v}"
        )))
    }
}

/// A 1-D float array.
pub(crate) fn vec_array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// `(x, y)` as a tuple.
pub(crate) fn point_tuple(p: Point) -> (f64, f64) {
    (p.x, p.y)
}

/// `(x, y, theta)` as a tuple.
pub(crate) fn pose_tuple(p: Pose2) -> (f64, f64, f64) {
    (p.x, p.y, p.theta)
}
