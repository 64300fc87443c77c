//! `Scenario`: the JSON world format and the DynaBARN-style generator.

use std::path::PathBuf;

use ddmr_scenarios::{Difficulty, DynaBarn, Scenario, ScenarioFile};
use pyo3::prelude::*;
use rand::SeedableRng;

use crate::convert::{point_tuple, pose_tuple};
use crate::errors::{Result, invalid};
use crate::grid::PyWorld;

/// A dynamic-world scenario: the world (map, robot radius, moving
/// obstacles), the start pose, the goal and the time limit. Read one with
/// :meth:`Scenario.load` or :meth:`Scenario.from_json` (the format of the
/// Rust crate ``ddmr-scenarios``), or generate one with
/// :meth:`Scenario.dynabarn`.
#[pyclass(name = "Scenario", module = "ddmr", frozen)]
pub(crate) struct PyScenario {
    pub(crate) file: ScenarioFile,
    pub(crate) inner: Scenario,
}

fn difficulty(name: &str) -> Result<Difficulty> {
    Difficulty::from_name(name).ok_or_else(|| {
        invalid(format!(
            "difficulty must be \"easy\", \"medium\" or \"hard\", got {name:?}"
        ))
    })
}

#[pymethods]
impl PyScenario {
    /// Reads the scenario file at ``path`` (a ``map`` in it is relative to the file's folder).
    #[staticmethod]
    fn load(path: PathBuf) -> Result<Self> {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| crate::errors::Error::MapIo(format!("cannot read {}: {e}", path.display())))?;
        let file: ScenarioFile = serde_json::from_str(&text).map_err(|e| invalid(format!("scenario JSON: {e}")))?;
        let inner = file.build(path.parent())?;
        Ok(Self { file, inner })
    }

    /// Parses a scenario from JSON text; ``base`` is the folder a ``map`` path is relative to.
    #[staticmethod]
    #[pyo3(signature = (text, base = None))]
    fn from_json(text: &str, base: Option<PathBuf>) -> Result<Self> {
        let file: ScenarioFile = serde_json::from_str(text).map_err(|e| invalid(format!("scenario JSON: {e}")))?;
        let inner = file.build(base.as_deref())?;
        Ok(Self { file, inner })
    }

    /// A DynaBARN-style world of ``difficulty`` (``"easy"``, ``"medium"``,
    /// ``"hard"``) from ``seed`` (ChaCha8): the same seed gives the same
    /// world as the Rust generator and the ``dynamic_worlds`` example.
    #[staticmethod]
    #[pyo3(signature = (difficulty, seed, *, resolution = 0.05, robot_radius = 0.2))]
    fn dynabarn(difficulty: &str, seed: u64, resolution: f64, robot_radius: f64) -> Result<Self> {
        let generator = DynaBarn::new()
            .with_resolution(resolution)?
            .with_robot_radius(robot_radius)?;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let file = generator.generate(self::difficulty(difficulty)?, &mut rng)?;
        let inner = file.build(None)?;
        Ok(Self { file, inner })
    }

    /// The scenario as JSON text (what :meth:`Scenario.from_json` reads).
    fn to_json(&self) -> Result<String> {
        Ok(self.file.to_json()?)
    }

    /// The name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The :class:`World`.
    #[getter]
    fn world(&self) -> PyWorld {
        PyWorld {
            inner: self.inner.world().clone(),
        }
    }

    /// The start pose ``(x, y, theta)``.
    #[getter]
    fn start(&self) -> (f64, f64, f64) {
        pose_tuple(self.inner.start())
    }

    /// Where the goal is at time ``t``, ``(x, y)``.
    #[pyo3(signature = (t = 0.0))]
    fn goal_at(&self, t: f64) -> (f64, f64) {
        point_tuple(self.inner.goal().position_at(t))
    }

    /// The goal's reach tolerance, metres.
    #[getter]
    fn goal_tolerance(&self) -> f64 {
        self.inner.goal().tolerance()
    }

    /// The time limit, seconds.
    #[getter]
    fn time_limit(&self) -> f64 {
        self.inner.time_limit()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, {} obstacles, time_limit={})",
            self.inner.name(),
            self.inner.world().obstacles().len(),
            self.inner.time_limit()
        )
    }
}
