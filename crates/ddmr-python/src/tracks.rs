//! `Track`: keyframe motions for obstacles and goals.

use ddmr_occupancy_grid::{Interpolation, Keyframe, Track, TrackEnd};
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::convert::{point_tuple, rows, rows_array};
use crate::errors::{Result, invalid};

fn interpolation(name: &str) -> Result<Interpolation> {
    match name {
        "linear" => Ok(Interpolation::Linear),
        "catmull_rom" => Ok(Interpolation::CatmullRom),
        _ => Err(invalid(format!(
            "interpolation must be \"linear\" or \"catmull_rom\", got {name:?}"
        ))),
    }
}

fn end(name: &str) -> Result<TrackEnd> {
    match name {
        "stop" => Ok(TrackEnd::Stop),
        "jump" => Ok(TrackEnd::Jump),
        "closed" => Ok(TrackEnd::Closed),
        _ => Err(invalid(format!(
            "end must be \"stop\", \"jump\" or \"closed\", got {name:?}"
        ))),
    }
}

pub(crate) fn interpolation_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Linear => "linear",
        _ => "catmull_rom",
    }
}

pub(crate) fn end_name(e: TrackEnd) -> &'static str {
    match e {
        TrackEnd::Jump => "jump",
        TrackEnd::Closed => "closed",
        _ => "stop",
    }
}

/// A point moving through timed keyframes: ``keyframes`` is an ``N x 3``
/// array-like of ``(t, x, y)`` rows (seconds, metres; times strictly
/// increasing). ``interpolation``: ``"catmull_rom"`` (default, as Gazebo
/// animates keyframes) or ``"linear"``. ``end``: ``"stop"`` (stay at the
/// last keyframe), ``"jump"`` (start again from the first) or ``"closed"``
/// (a loop whose last keyframe repeats the first position). The track's
/// clock reads ``t + time_offset`` at time ``t``.
#[pyclass(name = "Track", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyTrack {
    pub(crate) inner: Track,
}

#[pymethods]
impl PyTrack {
    #[new]
    #[pyo3(signature = (keyframes, *, interpolation = "catmull_rom", end = "stop", time_offset = 0.0))]
    fn new(keyframes: &Bound<'_, PyAny>, interpolation: &str, end: &str, time_offset: f64) -> Result<Self> {
        let keys = rows(keyframes, 3, "keyframes")?
            .into_iter()
            .map(|r| Keyframe::new(r[0], r[1], r[2]))
            .collect();
        let track = Track::new(keys, self::interpolation(interpolation)?, self::end(end)?)?;
        Ok(Self {
            inner: track.with_time_offset(time_offset)?,
        })
    }

    /// Position ``(x, y)`` at time ``t``.
    fn position_at(&self, t: f64) -> (f64, f64) {
        point_tuple(self.inner.position_at(t))
    }

    /// Velocity ``(vx, vy)`` at time ``t``, m/s.
    fn velocity_at(&self, t: f64) -> (f64, f64) {
        let v = self.inner.velocity_at(t);
        (v.x, v.y)
    }

    /// An upper bound of the speed at times in ``[lo, hi]``, m/s.
    fn speed_bound(&self, lo: f64, hi: f64) -> f64 {
        self.inner.speed_bound(lo, hi)
    }

    /// The keyframes as an ``N x 3`` array of ``(t, x, y)``.
    #[getter]
    fn keyframes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self.inner.keyframes().iter().flat_map(|k| [k.t, k.x, k.y]).collect();
        rows_array(py, flat, 3)
    }

    /// ``"catmull_rom"`` or ``"linear"``.
    #[getter]
    fn interpolation(&self) -> &'static str {
        interpolation_name(self.inner.interpolation())
    }

    /// ``"stop"``, ``"jump"`` or ``"closed"``.
    #[getter]
    fn end(&self) -> &'static str {
        end_name(self.inner.end())
    }

    /// The clock offset, seconds.
    #[getter]
    fn time_offset(&self) -> f64 {
        self.inner.time_offset()
    }

    /// Duration of one lap, seconds.
    #[getter]
    fn lap_time(&self) -> f64 {
        self.inner.lap_time()
    }

    /// An upper bound of the speed anywhere on the track, m/s.
    #[getter]
    fn max_speed(&self) -> f64 {
        self.inner.max_speed()
    }

    fn __repr__(&self) -> String {
        format!(
            "Track({} keyframes, interpolation={:?}, end={:?}, lap_time={})",
            self.inner.keyframes().len(),
            interpolation_name(self.inner.interpolation()),
            end_name(self.inner.end()),
            self.inner.lap_time()
        )
    }
}
