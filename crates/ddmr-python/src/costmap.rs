//! `Footprint`, `Costmap` and the Nav2 cost constants.

use ddmr_occupancy_grid::{Costmap, Footprint, InflationConfig, Point, UnknownCells};
use numpy::ndarray::{Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{describe, point, point_tuple, points, rows_array};
use crate::errors::{Result, invalid};
use crate::grid::{PyGrid, PyWorld};

/// A robot's outline in its own frame (metres, +x along the heading): a
/// disc about the reference point, a rectangle centred on it, or a convex
/// polygon (at most 64 vertices, in either order, as Nav2's ``footprint``
/// parameter lists them).
///
/// A :class:`World` with a footprint checks poses ``(x, y, theta)`` with
/// it: the circumscribed radius decides "free" and the inscribed radius
/// "in collision" through the distance field, the exact polygon the rest.
/// Against the static map the check is at cell level, as for a disc robot:
/// the footprint placed at the centre of the pose's cell collides when the
/// centre of an occupied cell lies inside it (touching included); moving
/// obstacles are checked exactly at the true pose.
#[pyclass(name = "Footprint", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyFootprint {
    pub(crate) inner: Footprint,
}

#[pymethods]
impl PyFootprint {
    /// A disc of ``radius`` metres (0 for a point robot).
    #[staticmethod]
    fn disc(radius: f64) -> Result<Self> {
        Ok(Self {
            inner: Footprint::disc(radius)?,
        })
    }

    /// A rectangle ``length`` metres along the heading and ``width`` across,
    /// centred on the reference point.
    #[staticmethod]
    fn rectangle(length: f64, width: f64) -> Result<Self> {
        Ok(Self {
            inner: Footprint::rectangle(length, width)?,
        })
    }

    /// The convex polygon through ``vertices`` (an ``N x 2`` array-like),
    /// in the robot's frame.
    #[staticmethod]
    fn polygon(vertices: &Bound<'_, PyAny>) -> Result<Self> {
        Ok(Self {
            inner: Footprint::polygon(&points(vertices, "vertices")?)?,
        })
    }

    /// Distance from the reference point to the farthest point of the outline, metres.
    #[getter]
    fn circumscribed_radius(&self) -> f64 {
        self.inner.circumscribed_radius()
    }

    /// Radius of the largest disc about the reference point inside the
    /// outline, metres (0 when the point lies outside it).
    #[getter]
    fn inscribed_radius(&self) -> f64 {
        self.inner.inscribed_radius()
    }

    /// Whether it is a disc.
    #[getter]
    fn is_disc(&self) -> bool {
        self.inner.is_disc()
    }

    /// The polygon's vertices as an ``N x 2`` array, or ``None`` for a disc.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.inner.vertices().map(|v| outline_array(py, v))
    }

    /// The outline in the robot's frame as an ``N x 2`` array (a disc as
    /// ``disc_segments`` points).
    #[pyo3(signature = (disc_segments = 32))]
    fn outline<'py>(&self, py: Python<'py>, disc_segments: usize) -> Bound<'py, PyArray2<f64>> {
        outline_array(py, &self.inner.outline(disc_segments))
    }

    /// The outline placed at ``(x, y)`` with heading ``theta``, an ``N x 2`` array.
    #[pyo3(signature = (x, y, theta, disc_segments = 32))]
    fn outline_at<'py>(
        &self,
        py: Python<'py>,
        x: f64,
        y: f64,
        theta: f64,
        disc_segments: usize,
    ) -> Bound<'py, PyArray2<f64>> {
        outline_array(py, &self.inner.outline_at(Point::new(x, y), theta, disc_segments))
    }

    /// The outline grown by ``padding`` metres on every side (Nav2's
    /// ``footprint_padding``): a disc's radius grows by it, a polygon's
    /// edges move outward by it.
    fn padded(&self, padding: f64) -> Result<Self> {
        Ok(Self {
            inner: self.inner.padded(padding)?,
        })
    }

    /// Whether the point ``(x, y)`` of the robot's frame lies inside the outline.
    fn contains(&self, x: f64, y: f64) -> bool {
        self.inner.contains_local(Point::new(x, y))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        match self.inner.vertices() {
            None => format!("Footprint.disc({})", self.inner.circumscribed_radius()),
            Some(v) => format!(
                "Footprint.polygon({} vertices, circumscribed_radius={:.4})",
                v.len(),
                self.inner.circumscribed_radius()
            ),
        }
    }
}

fn outline_array<'py>(py: Python<'py>, pts: &[Point]) -> Bound<'py, PyArray2<f64>> {
    rows_array(py, pts.iter().flat_map(|p| [p.x, p.y]).collect(), 2)
}

/// The unknown-cell policy from its Python name.
fn unknown_policy(name: &str) -> Result<UnknownCells> {
    match name {
        "lethal" => Ok(UnknownCells::Lethal),
        "free" => Ok(UnknownCells::Free),
        "no_information" => Ok(UnknownCells::NoInformation),
        other => Err(invalid(format!(
            "unknown_cells must be \"lethal\", \"free\" or \"no_information\", got {other:?}"
        ))),
    }
}

/// Nav2's inflation parameters, validated.
fn inflation(
    inscribed_radius: f64,
    inflation_radius: f64,
    cost_scaling_factor: f64,
    unknown: &str,
) -> Result<InflationConfig> {
    Ok(
        InflationConfig::new(inscribed_radius, inflation_radius, cost_scaling_factor)?
            .with_unknown(unknown_policy(unknown)?),
    )
}

/// The cost Nav2's inflation layer gives a cell whose centre lies
/// ``distance`` metres from the nearest occupied cell's: 254 at 0, 253
/// within ``inscribed_radius``, ``int(252 * exp(-cost_scaling_factor *
/// (distance - inscribed_radius)))`` out to ``inflation_radius``, 0 beyond.
#[pyfunction]
#[pyo3(signature = (distance, *, inscribed_radius = 0.1, inflation_radius = 0.55, cost_scaling_factor = 10.0))]
pub(crate) fn inflation_cost(
    distance: f64,
    inscribed_radius: f64,
    inflation_radius: f64,
    cost_scaling_factor: f64,
) -> Result<u8> {
    Ok(inflation(inscribed_radius, inflation_radius, cost_scaling_factor, "lethal")?.cost(distance))
}

/// A Nav2-style cost layer: one byte per cell, ``FREE_SPACE`` (0) to 252
/// by distance to the nearest obstacle, ``INSCRIBED_INFLATED_OBSTACLE``
/// (253), ``LETHAL_OBSTACLE`` (254) and ``NO_INFORMATION`` (255).
///
/// Built from a :class:`Grid` (its exact distance field) with Nav2's
/// inflation parameters (defaults as Nav2's: inscribed radius 0.1 m,
/// inflation radius 0.55 m, cost scaling factor 10 per metre), optionally
/// with a grid of unknown cells treated by ``unknown_cells`` (``"lethal"``,
/// ``"free"`` or ``"no_information"``). Arrays are indexed
/// ``costs[iy, ix]``, row 0 at the bottom (``flip_y=True`` for the top).
#[pyclass(name = "Costmap", module = "ddmr", frozen)]
#[derive(Clone)]
pub(crate) struct PyCostmap {
    pub(crate) inner: Costmap,
}

#[pymethods]
impl PyCostmap {
    #[new]
    #[pyo3(signature = (grid, *, inscribed_radius = 0.1, inflation_radius = 0.55, cost_scaling_factor = 10.0,
                        unknown = None, unknown_cells = "lethal"))]
    fn new(
        py: Python<'_>,
        grid: &PyGrid,
        inscribed_radius: f64,
        inflation_radius: f64,
        cost_scaling_factor: f64,
        unknown: Option<PyRef<'_, PyGrid>>,
        unknown_cells: &str,
    ) -> Result<Self> {
        let config = inflation(inscribed_radius, inflation_radius, cost_scaling_factor, unknown_cells)?;
        let grid = &grid.inner;
        let inner = match unknown {
            Some(u) => {
                let u = &u.inner;
                py.detach(|| Costmap::with_unknown(grid, u, &config))?
            }
            None => py.detach(|| Costmap::new(grid, &config)),
        };
        Ok(Self { inner })
    }

    /// The cost layer of a :class:`World`'s static map, from the distance
    /// field the world already holds (no recomputation).
    #[staticmethod]
    #[pyo3(signature = (world, *, inscribed_radius = 0.1, inflation_radius = 0.55, cost_scaling_factor = 10.0))]
    fn from_world(
        py: Python<'_>,
        world: &PyWorld,
        inscribed_radius: f64,
        inflation_radius: f64,
        cost_scaling_factor: f64,
    ) -> Result<Self> {
        let config = inflation(inscribed_radius, inflation_radius, cost_scaling_factor, "lethal")?;
        let field = world.inner.distance_field();
        Ok(Self {
            inner: py.detach(|| Costmap::from_distance_field(field, &config)),
        })
    }

    /// A costmap from a 2-D ``uint8`` array of costs (``costs[iy, ix]``).
    #[staticmethod]
    #[pyo3(signature = (costs, resolution, origin = None, *, flip_y = false))]
    fn from_array(
        costs: &Bound<'_, PyAny>,
        resolution: f64,
        origin: Option<&Bound<'_, PyAny>>,
        flip_y: bool,
    ) -> Result<Self> {
        let origin = origin.map_or(Ok(Point::origin()), |o| point(o, "origin"))?;
        let array: PyReadonlyArray2<'_, u8> = costs.extract().map_err(|_| {
            invalid(format!(
                "costs must be a 2-D numpy array of uint8, got {}",
                describe(costs)
            ))
        })?;
        let view: ArrayView2<'_, u8> = array.as_array();
        let (h, w) = (array.shape()[0], array.shape()[1]);
        // The size cap before the copy: a huge shape that takes no memory
        // (a broadcast or strided view) is refused without copying it.
        if w.checked_mul(h)
            .is_none_or(|cells| cells > ddmr_occupancy_grid::MAX_CELLS)
        {
            return Err(ddmr_occupancy_grid::GridError::TooLarge {
                width: w,
                height: h,
                max: ddmr_occupancy_grid::MAX_CELLS,
            }
            .into());
        }
        let mut bytes = Vec::new();
        bytes
            .try_reserve_exact(w.saturating_mul(h))
            .map_err(|_| invalid(format!("a {h} x {w} costmap does not fit in memory")))?;
        for iy in 0..h {
            let row = if flip_y { h - 1 - iy } else { iy };
            bytes.extend(view.row(row).iter().copied());
        }
        Ok(Self {
            inner: Costmap::from_costs(w, h, resolution, origin, bytes)?,
        })
    }

    /// Loads a cost layer file written by :meth:`save` (a ``mode: raw`` ROS map of costs).
    #[staticmethod]
    fn load(yaml_path: std::path::PathBuf) -> Result<Self> {
        Ok(Self {
            inner: Costmap::load(yaml_path)?,
        })
    }

    /// Loads a ROS occupancy map (trinary or scale) and inflates it; its
    /// unknown pixels are treated by ``unknown_cells``.
    #[staticmethod]
    #[pyo3(signature = (yaml_path, *, inscribed_radius = 0.1, inflation_radius = 0.55, cost_scaling_factor = 10.0,
                        unknown_cells = "lethal"))]
    fn load_inflated(
        yaml_path: std::path::PathBuf,
        inscribed_radius: f64,
        inflation_radius: f64,
        cost_scaling_factor: f64,
        unknown_cells: &str,
    ) -> Result<Self> {
        let config = inflation(inscribed_radius, inflation_radius, cost_scaling_factor, unknown_cells)?;
        Ok(Self {
            inner: Costmap::load_inflated(yaml_path, &config)?,
        })
    }

    /// Writes ``<stem>.yaml`` (``mode: raw``) and ``<stem>.pgm`` into
    /// ``directory``; returns the YAML's path.
    fn save(&self, directory: std::path::PathBuf, stem: &str) -> Result<std::path::PathBuf> {
        Ok(self.inner.save(directory, stem)?)
    }

    /// The costs as a ``(height, width)`` ``uint8`` array (a copy).
    #[pyo3(signature = (*, flip_y = false))]
    fn to_array<'py>(&self, py: Python<'py>, flip_y: bool) -> Bound<'py, PyArray2<u8>> {
        let (w, h) = (self.inner.width(), self.inner.height());
        let costs = self.inner.as_slice();
        Array2::from_shape_fn((h, w), |(row, ix)| {
            let iy = if flip_y { h - 1 - row } else { row };
            costs[iy * w + ix]
        })
        .into_pyarray(py)
    }

    /// The cost of the cell containing ``(x, y)``; ``LETHAL_OBSTACLE`` outside the map.
    fn cost_at(&self, x: f64, y: f64) -> u8 {
        self.inner.cost_at(Point::new(x, y))
    }

    /// The cost of cell ``(ix, iy)``, or ``None`` outside the grid.
    fn cell_cost(&self, ix: usize, iy: usize) -> Option<u8> {
        self.inner.cell_cost(ix, iy)
    }

    /// The :class:`Grid` of cells whose cost is at least ``threshold``.
    #[pyo3(signature = (threshold = 253))]
    fn threshold(&self, threshold: u8) -> PyGrid {
        PyGrid {
            inner: self.inner.threshold(threshold),
        }
    }

    /// How many cells have each cost: a length-256 ``int64`` array.
    fn histogram<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let h = self.inner.histogram();
        h.iter()
            .map(|&n| i64::try_from(n).unwrap_or(i64::MAX))
            .collect::<Vec<i64>>()
            .into_pyarray(py)
    }

    /// Number of columns.
    #[getter]
    fn width(&self) -> usize {
        self.inner.width()
    }

    /// Number of rows.
    #[getter]
    fn height(&self) -> usize {
        self.inner.height()
    }

    /// ``(height, width)``, as numpy's shape.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.inner.height(), self.inner.width())
    }

    /// Cell side, metres.
    #[getter]
    fn resolution(&self) -> f64 {
        self.inner.resolution()
    }

    /// Lower-left corner of cell ``(0, 0)``, metres.
    #[getter]
    fn origin(&self) -> (f64, f64) {
        point_tuple(self.inner.origin())
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!(
            "Costmap({} x {} cells at {} m)",
            self.inner.width(),
            self.inner.height(),
            self.inner.resolution()
        )
    }
}

/// Registers the classes, the function and Nav2's cost constants.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFootprint>()?;
    m.add_class::<PyCostmap>()?;
    m.add_function(wrap_pyfunction!(inflation_cost, m)?)?;
    m.add("FREE_SPACE", ddmr_occupancy_grid::FREE_SPACE)?;
    m.add(
        "INSCRIBED_INFLATED_OBSTACLE",
        ddmr_occupancy_grid::INSCRIBED_INFLATED_OBSTACLE,
    )?;
    m.add("LETHAL_OBSTACLE", ddmr_occupancy_grid::LETHAL_OBSTACLE)?;
    m.add("NO_INFORMATION", ddmr_occupancy_grid::NO_INFORMATION)?;
    Ok(())
}
