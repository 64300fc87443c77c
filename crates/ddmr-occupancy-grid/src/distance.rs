//! The exact Euclidean distance transform of an occupancy grid.

use crate::Point;
use crate::grid::OccupancyGrid;

/// For every cell, the exact Euclidean distance in metres from its centre
/// to the centre of the nearest occupied cell (0 for occupied cells,
/// `f64::INFINITY` everywhere when the grid has no occupied cell).
///
/// Computed with the linear-time algorithm of Felzenszwalb and Huttenlocher,
/// "Distance Transforms of Sampled Functions", Theory of Computing 8 (2012):
/// a 1-D pass per column (distance to the nearest occupied cell in that
/// column) followed by a 1-D pass per row that takes the lower envelope of
/// the parabolas `(x - q)^2 + g(q)^2`. Squared distances are integers in
/// cell units, so the result equals a brute-force minimum exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceField {
    width: usize,
    height: usize,
    resolution: f64,
    inv_resolution: f64,
    origin: Point,
    width_f: f64,
    height_f: f64,
    dist: Vec<f64>,
}

const NONE: u32 = u32::MAX;

impl DistanceField {
    /// The distance field of `grid`, O(width x height).
    pub fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let words = grid.as_words();
        let occ = |i: usize| (words[i >> 6] >> (i & 63)) & 1 == 1;

        // Pass 1, along columns but scanned row by row for contiguous access:
        // g = |y - y'| to the nearest occupied cell (x, y') in the same column.
        let mut g = vec![NONE; w * h];
        let mut last = vec![NONE; w];
        for y in 0..h {
            let row = y * w;
            for x in 0..w {
                if occ(row + x) {
                    last[x] = y as u32;
                }
                if last[x] != NONE {
                    g[row + x] = y as u32 - last[x];
                }
            }
        }
        last.fill(NONE);
        for y in (0..h).rev() {
            let row = y * w;
            for x in 0..w {
                if occ(row + x) {
                    last[x] = y as u32;
                }
                if last[x] != NONE {
                    let d = last[x] - y as u32;
                    if d < g[row + x] {
                        g[row + x] = d;
                    }
                }
            }
        }

        // Pass 2, along rows: lower envelope of parabolas over the cells with
        // a finite column distance.
        let res = grid.resolution();
        let mut dist = vec![f64::INFINITY; w * h];
        let mut v = vec![0usize; w];
        let mut fv = vec![0f64; w];
        let mut z = vec![0f64; w + 1];
        for y in 0..h {
            let row = y * w;
            let mut k = 0usize;
            for q in 0..w {
                let gq = g[row + q];
                if gq == NONE {
                    continue;
                }
                let fq = f64::from(gq) * f64::from(gq);
                let qf = q as f64;
                if k == 0 {
                    v[0] = q;
                    fv[0] = fq;
                    z[0] = f64::NEG_INFINITY;
                    z[1] = f64::INFINITY;
                    k = 1;
                    continue;
                }
                let mut s;
                loop {
                    let p = v[k - 1] as f64;
                    s = ((fq + qf * qf) - (fv[k - 1] + p * p)) / (2.0 * (qf - p));
                    // z[0] = -inf, so k never drops to 0 here.
                    if s <= z[k - 1] {
                        k -= 1;
                    } else {
                        break;
                    }
                }
                v[k] = q;
                fv[k] = fq;
                z[k] = s;
                z[k + 1] = f64::INFINITY;
                k += 1;
            }
            if k == 0 {
                continue;
            }
            let mut j = 0;
            for (q, out) in dist[row..row + w].iter_mut().enumerate() {
                let qf = q as f64;
                while z[j + 1] < qf {
                    j += 1;
                }
                let d = qf - v[j] as f64;
                *out = (d * d + fv[j]).sqrt() * res;
            }
        }

        Self {
            width: w,
            height: h,
            resolution: res,
            inv_resolution: 1.0 / res,
            origin: grid.origin(),
            width_f: w as f64,
            height_f: h as f64,
            dist,
        }
    }

    /// Clearance of the point `p`: the field's value at the cell containing
    /// `p` (so it is quantised to cells), 0 inside an occupied cell and
    /// outside the map, `f64::INFINITY` when the grid has no occupied cell.
    #[inline]
    pub fn clearance(&self, p: Point) -> f64 {
        let fx = (p.x - self.origin.x) * self.inv_resolution;
        let fy = (p.y - self.origin.y) * self.inv_resolution;
        if fx >= 0.0 && fy >= 0.0 && fx < self.width_f && fy < self.height_f {
            self.dist[fy as usize * self.width + fx as usize]
        } else {
            0.0
        }
    }

    /// The value at cell `(ix, iy)`, or `None` outside the grid.
    #[inline]
    pub fn cell_distance(&self, ix: usize, iy: usize) -> Option<f64> {
        (ix < self.width && iy < self.height).then(|| self.dist[iy * self.width + ix])
    }

    /// Row-major values, `[iy * width + ix]`, in metres.
    pub fn as_slice(&self) -> &[f64] {
        &self.dist
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Cell side in metres.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Lower-left corner of cell `(0, 0)`.
    pub fn origin(&self) -> Point {
        self.origin
    }

    /// The largest finite value (0 for an all-occupied grid, and 0 when no
    /// cell is occupied, where every value is infinite).
    pub fn max_finite(&self) -> f64 {
        self.dist.iter().copied().filter(|d| d.is_finite()).fold(0.0, f64::max)
    }

    /// The grid of cells within `radius` by [`DistanceField::touches`]: an
    /// inflation by `radius` in which a cell centre exactly `radius` from an
    /// occupied cell's centre is marked (a NaN radius marks nothing).
    pub fn threshold(&self, radius: f64) -> OccupancyGrid {
        let mut g = OccupancyGrid::blank(self.width, self.height, self.resolution, self.origin);
        g.set_where(|i| Self::touches(self.dist[i], radius));
        g
    }

    /// Whether a distance `value` of this field (a cell-centre distance
    /// `sqrt(di^2 + dj^2) * resolution`) is within `radius`, touching
    /// included: `value <= radius` up to a relative [`TOUCH_TOLERANCE`], so
    /// that a centre exactly one radius away counts as touching although
    /// rounding may store it a few ulps above (6 x 0.05 m is stored as
    /// 0.30000000000000004, and touches a 0.3 m radius). Infinite and NaN
    /// values, and NaN radii, never touch.
    ///
    /// Planners that read [`DistanceField::clearance`] directly should use
    /// this test so they agree with [`crate::World::is_free_static`].
    #[inline]
    pub fn touches(value: f64, radius: f64) -> bool {
        value.is_finite() && value <= radius + radius * TOUCH_TOLERANCE
    }
}

/// The relative tolerance of [`DistanceField::touches`]: a cell-centre
/// distance within `radius * (1 + TOUCH_TOLERANCE)` touches. Far above the
/// rounding of a distance (a few 1e-16) and far below the gap between
/// distinct cell distances for radii under 10^4 cells (at least 1 / (2 r^2)
/// relative, r in cells).
pub const TOUCH_TOLERANCE: f64 = 1e-9;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn single_occupied_cell_gives_euclidean_distances() {
        let mut g = OccupancyGrid::new(7, 5, 0.5, Point::origin()).unwrap();
        g.set_cell(2, 1, true).unwrap();
        let f = g.distance_field();
        for iy in 0..5 {
            for ix in 0..7 {
                let dx = ix as f64 - 2.0;
                let dy = iy as f64 - 1.0;
                assert_abs_diff_eq!(
                    f.cell_distance(ix, iy).unwrap(),
                    0.5 * libm::hypot(dx, dy),
                    epsilon = 1e-12
                );
            }
        }
        assert_eq!(f.clearance(Point::new(-0.1, 0.0)), 0.0);
        assert_abs_diff_eq!(f.clearance(Point::new(3.3, 0.6)), 2.0, epsilon = 1e-12);
    }

    #[test]
    fn empty_grid_is_infinite() {
        let g = OccupancyGrid::new(3, 3, 1.0, Point::origin()).unwrap();
        let f = g.distance_field();
        assert!(f.as_slice().iter().all(|d| d.is_infinite()));
        assert_eq!(f.max_finite(), 0.0);
        assert_eq!(f.threshold(10.0).count_occupied(), 0);
        assert_eq!(f.threshold(f64::MAX).count_occupied(), 0);
    }

    #[test]
    fn touching_is_tolerant_only_at_ties() {
        assert!(DistanceField::touches(6.0 * 0.05, 0.3));
        assert!(DistanceField::touches(0.0, 0.0));
        assert!(!DistanceField::touches(0.3 * (1.0 + 1e-8), 0.3));
        assert!(!DistanceField::touches(f64::INFINITY, f64::MAX));
        assert!(!DistanceField::touches(0.1, f64::NAN));
        assert!(!DistanceField::touches(f64::NAN, 1.0));
    }
}
