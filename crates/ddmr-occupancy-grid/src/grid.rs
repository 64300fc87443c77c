//! The bit-packed binary occupancy grid.

use ddmr_kinematics::validate::{Expected, ParamError};

use crate::Point;
use crate::distance::DistanceField;
use crate::error::{GridError, finite, non_negative, positive};

mod raster;
mod segment;

/// The largest number of cells a grid may have (2^28, about 268 million:
/// 32 MiB of bits, or a 16 km x 16 km map at 1 m). Larger requests, for
/// example from a corrupt map file, are rejected with [`GridError::TooLarge`]
/// instead of exhausting memory.
pub const MAX_CELLS: usize = 1 << 28;

/// A binary occupancy map: `width` x `height` square cells of side
/// `resolution` metres, stored one bit per cell (1 = occupied).
///
/// Cell `(ix, iy)` covers the world rectangle
/// `[origin.x + ix * res, origin.x + (ix + 1) * res) x [origin.y + iy * res, ...)`:
/// `origin` is the lower-left corner of cell `(0, 0)`, x grows with `ix`
/// (columns) and y with `iy` (rows), as in ROS `map_server` and MATLAB's
/// `binaryOccupancyMap` with its grid origin at the bottom left.
///
/// Every query treats points outside the map as occupied; conversions return
/// `None` outside and never wrap around.
///
/// With the `serde` feature a grid serialises compactly as `width`,
/// `height`, `resolution`, `origin` and `bits`: the occupied cells as a bit
/// set, cell `iy * width + ix` being bit `i % 64` of word `i / 64`.
/// Deserialising runs [`OccupancyGrid::new`]'s checks and rejects a bit
/// vector of the wrong length or with bits set past the last cell.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::GridRaw"))]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: f64,
    #[cfg_attr(feature = "serde", serde(skip))]
    inv_resolution: f64,
    origin: Point,
    #[cfg_attr(feature = "serde", serde(skip))]
    width_f: f64,
    #[cfg_attr(feature = "serde", serde(skip))]
    height_f: f64,
    bits: Vec<u64>,
}

/// Whether the map's far edge along one axis, `origin + cells x
/// resolution`, is finite; the error names the value that makes it
/// overflow: the resolution when `cells x resolution` does, else the origin.
#[allow(clippy::cast_precision_loss)] // cell counts are at most MAX_CELLS
fn extent_is_finite(axis: &'static str, cells: usize, resolution: f64, origin: f64) -> Result<(), ParamError> {
    let extent = cells as f64 * resolution;
    if !extent.is_finite() {
        return Err(ParamError::new(
            "resolution",
            resolution,
            Expected::AtMost {
                max: f64::MAX / cells as f64,
            },
            "the map's cells x resolution overflows: pass the cell size in metres per cell, e.g. 0.05",
        ));
    }
    if !(origin + extent).is_finite() {
        return Err(ParamError::new(
            if axis == "x" { "origin x" } else { "origin y" },
            origin,
            Expected::AtMost { max: f64::MAX - extent },
            "the map's far edge, origin + cells x resolution, overflows: pass the origin in metres",
        ));
    }
    Ok(())
}

impl OccupancyGrid {
    /// An all-free grid.
    ///
    /// # Errors
    /// [`GridError::EmptyGrid`] for a zero size, [`GridError::TooLarge`]
    /// beyond [`MAX_CELLS`], [`GridError::Param`]
    /// for the resolution, [`GridError::Param`] for the origin, and
    /// [`GridError::Param`] when the map's far corner overflows.
    pub fn new(width: usize, height: usize, resolution: f64, origin: Point) -> Result<Self, GridError> {
        if width == 0 || height == 0 {
            return Err(GridError::EmptyGrid { width, height });
        }
        let cells = width.checked_mul(height).filter(|&c| c <= MAX_CELLS);
        let Some(cells) = cells else {
            return Err(GridError::TooLarge {
                width,
                height,
                max: MAX_CELLS,
            });
        };
        positive(
            "resolution",
            resolution,
            "the cell size is in metres per cell, e.g. 0.05 or 0.1",
        )?;
        finite("origin x", origin.x)?;
        finite("origin y", origin.y)?;
        let inv_resolution = 1.0 / resolution;
        finite("1 / resolution", inv_resolution)?;
        extent_is_finite("x", width, resolution, origin.x)?;
        extent_is_finite("y", height, resolution, origin.y)?;
        Ok(Self {
            width,
            height,
            resolution,
            inv_resolution,
            origin,
            width_f: width as f64,
            height_f: height as f64,
            bits: vec![0; cells.div_ceil(64)],
        })
    }

    /// An all-free grid with the geometry of an already validated grid
    /// (used by derived grids such as inflations; no checks needed).
    pub(crate) fn blank(width: usize, height: usize, resolution: f64, origin: Point) -> Self {
        Self {
            width,
            height,
            resolution,
            inv_resolution: 1.0 / resolution,
            origin,
            width_f: width as f64,
            height_f: height as f64,
            bits: vec![0; (width * height).div_ceil(64)],
        }
    }

    /// This grid with its occupied cells replaced by the bit set `bits`
    /// (the serialised form; see the type's documentation).
    ///
    /// # Errors
    /// [`GridError::CellBits`] for a vector of the wrong length or with
    /// bits set past the last cell.
    #[cfg(feature = "serde")]
    pub(crate) fn with_bits(mut self, bits: Vec<u64>) -> Result<Self, GridError> {
        let cells = self.width * self.height;
        let past_end = match bits.last() {
            Some(&last) if !cells.is_multiple_of(64) => last >> (cells % 64) != 0,
            _ => false,
        };
        if bits.len() != self.bits.len() || past_end {
            return Err(GridError::CellBits {
                expected: self.bits.len(),
                got: bits.len(),
                cells,
            });
        }
        self.bits = bits;
        Ok(self)
    }

    /// A grid whose cell `(ix, iy)` is occupied when `occupied(ix, iy)` is true.
    ///
    /// # Errors
    /// As [`OccupancyGrid::new`].
    pub fn from_fn(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point,
        mut occupied: impl FnMut(usize, usize) -> bool,
    ) -> Result<Self, GridError> {
        let mut g = Self::new(width, height, resolution, origin)?;
        for iy in 0..height {
            for ix in 0..width {
                if occupied(ix, iy) {
                    g.set_bit(iy * width + ix, true);
                }
            }
        }
        Ok(g)
    }

    /// A grid from row-major cell values (`cells[iy * width + ix]`, row 0 at
    /// the bottom), `true` = occupied.
    ///
    /// # Errors
    /// [`GridError::SizeMismatch`] when `cells.len() != width * height`, and
    /// the errors of [`OccupancyGrid::new`].
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution: f64,
        origin: Point,
        cells: &[bool],
    ) -> Result<Self, GridError> {
        let mut g = Self::new(width, height, resolution, origin)?;
        if cells.len() != width * height {
            return Err(GridError::SizeMismatch {
                expected: width * height,
                got: cells.len(),
            });
        }
        for (i, &c) in cells.iter().enumerate() {
            if c {
                g.set_bit(i, true);
            }
        }
        Ok(g)
    }

    /// Number of columns (cells along x).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows (cells along y).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Cell side in metres.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// World coordinates of the lower-left corner of cell `(0, 0)`.
    pub fn origin(&self) -> Point {
        self.origin
    }

    /// Lower-left and upper-right corners of the map in world coordinates.
    pub fn bounds(&self) -> (Point, Point) {
        (
            self.origin,
            Point::new(
                self.origin.x + self.width_f * self.resolution,
                self.origin.y + self.height_f * self.resolution,
            ),
        )
    }

    /// Whether `p` lies inside the map (lower and left edges included).
    #[inline]
    pub fn contains(&self, p: Point) -> bool {
        let fx = (p.x - self.origin.x) * self.inv_resolution;
        let fy = (p.y - self.origin.y) * self.inv_resolution;
        fx >= 0.0 && fy >= 0.0 && fx < self.width_f && fy < self.height_f
    }

    /// Continuous grid coordinates of `p` (cell units, `(0, 0)` at the origin).
    #[inline]
    pub(crate) fn to_grid(&self, p: Point) -> (f64, f64) {
        (
            (p.x - self.origin.x) * self.inv_resolution,
            (p.y - self.origin.y) * self.inv_resolution,
        )
    }

    /// The cell containing `p`, or `None` outside the map (or for NaN).
    #[inline]
    pub fn world_to_cell(&self, p: Point) -> Option<(usize, usize)> {
        let (fx, fy) = self.to_grid(p);
        if fx >= 0.0 && fy >= 0.0 && fx < self.width_f && fy < self.height_f {
            // In range and non-negative, so the truncating casts are floors.
            Some((fx as usize, fy as usize))
        } else {
            None
        }
    }

    /// The world coordinates of the centre of cell `(ix, iy)`, or `None`
    /// for an index outside the grid.
    #[inline]
    pub fn cell_center(&self, ix: usize, iy: usize) -> Option<Point> {
        (ix < self.width && iy < self.height).then(|| {
            Point::new(
                self.origin.x + (ix as f64 + 0.5) * self.resolution,
                self.origin.y + (iy as f64 + 0.5) * self.resolution,
            )
        })
    }

    #[inline]
    fn bit(&self, idx: usize) -> bool {
        (self.bits[idx >> 6] >> (idx & 63)) & 1 == 1
    }

    #[inline]
    pub(crate) fn set_bit(&mut self, idx: usize, occupied: bool) {
        let mask = 1u64 << (idx & 63);
        if occupied {
            self.bits[idx >> 6] |= mask;
        } else {
            self.bits[idx >> 6] &= !mask;
        }
    }

    /// Whether the point is in a free cell of the map. Outside the map (and
    /// NaN) is occupied. A couple of multiply-adds, two compares and one bit test.
    #[inline]
    pub fn is_free(&self, p: Point) -> bool {
        let fx = (p.x - self.origin.x) * self.inv_resolution;
        let fy = (p.y - self.origin.y) * self.inv_resolution;
        if fx >= 0.0 && fy >= 0.0 && fx < self.width_f && fy < self.height_f {
            !self.bit(fy as usize * self.width + fx as usize)
        } else {
            false
        }
    }

    /// Whether cell `(ix, iy)` is occupied; indices outside the grid are occupied.
    #[inline]
    pub fn is_occupied_cell(&self, ix: usize, iy: usize) -> bool {
        if ix < self.width && iy < self.height {
            self.bit(iy * self.width + ix)
        } else {
            true
        }
    }

    /// Sets cell `(ix, iy)` to occupied (`true`) or free (`false`).
    ///
    /// # Errors
    /// [`GridError::CellOutOfRange`] for an index outside the grid.
    pub fn set_cell(&mut self, ix: usize, iy: usize, occupied: bool) -> Result<(), GridError> {
        if ix < self.width && iy < self.height {
            self.set_bit(iy * self.width + ix, occupied);
            Ok(())
        } else {
            Err(GridError::CellOutOfRange {
                ix,
                iy,
                width: self.width,
                height: self.height,
            })
        }
    }

    /// Marks the cell containing `p` occupied or free.
    ///
    /// # Errors
    /// [`GridError::Param`] for a NaN/infinite coordinate; a finite point
    /// outside the map returns `Ok(false)` and changes nothing, a point
    /// inside returns `Ok(true)`.
    pub fn set_point(&mut self, p: Point, occupied: bool) -> Result<bool, GridError> {
        finite("point x", p.x)?;
        finite("point y", p.y)?;
        Ok(match self.world_to_cell(p) {
            Some((ix, iy)) => {
                self.set_bit(iy * self.width + ix, occupied);
                true
            }
            None => false,
        })
    }

    /// Marks occupied every cell whose row-major index `i = iy * width + ix`
    /// satisfies `pred(i)`, word by word.
    pub(crate) fn set_where(&mut self, pred: impl Fn(usize) -> bool) {
        let n = self.width * self.height;
        for (w, word) in self.bits.iter_mut().enumerate() {
            let base = w * 64;
            let mut bits = 0u64;
            for b in 0..64.min(n - base) {
                if pred(base + b) {
                    bits |= 1 << b;
                }
            }
            *word |= bits;
        }
    }

    /// Whether any cell `(ix, iy)` with `x0 <= ix <= x1` is occupied, word
    /// by word. The caller keeps `x0 <= x1 < width` and `iy < height`.
    #[inline]
    pub(crate) fn any_occupied_in_row(&self, iy: usize, x0: usize, x1: usize) -> bool {
        debug_assert!(x0 <= x1 && x1 < self.width && iy < self.height);
        let (start, end) = (iy * self.width + x0, iy * self.width + x1);
        let (ws, we) = (start >> 6, end >> 6);
        let lo = !0u64 << (start & 63);
        let hi = !0u64 >> (63 - (end & 63));
        if ws == we {
            return self.bits[ws] & lo & hi != 0;
        }
        self.bits[ws] & lo != 0 || self.bits[ws + 1..we].iter().any(|&w| w != 0) || self.bits[we] & hi != 0
    }

    /// Sets every cell to free.
    pub fn clear(&mut self) {
        self.bits.fill(0);
    }

    /// Number of occupied cells.
    pub fn count_occupied(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The exact Euclidean distance field of this grid (see [`DistanceField`]).
    pub fn distance_field(&self) -> DistanceField {
        DistanceField::new(self)
    }

    /// A copy with every cell whose centre lies within `radius` metres of an
    /// occupied cell's centre marked occupied (the occupied cells included;
    /// exactly `radius` away counts, see [`DistanceField::touches`]).
    ///
    /// # Errors
    /// [`GridError::Param`] for a bad radius.
    pub fn inflate(&self, radius: f64) -> Result<OccupancyGrid, GridError> {
        non_negative(
            "radius",
            radius,
            "the inflation radius is in metres, e.g. the robot radius",
        )?;
        Ok(self.distance_field().threshold(radius))
    }

    /// The raw bit words, row-major, bit `i % 64` of word `i / 64` for cell
    /// index `i = iy * width + ix`.
    pub fn as_words(&self) -> &[u64] {
        &self.bits
    }

    /// Bytes used by the cell storage: one bit per cell, rounded up to 64 bits.
    pub fn storage_bytes(&self) -> usize {
        self.bits.len() * 8
    }
}

#[cfg(test)]
mod tests;
