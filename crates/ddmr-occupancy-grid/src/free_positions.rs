//! Finding free positions in a [`World`]: the nearest position free of the
//! static map, and seeded rejection sampling of a position free at a time.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::Point;
use crate::grid::OccupancyGrid;
use crate::world::World;

/// How many uniform draws [`World::sample_free`] makes before it gives up.
///
/// A map whose free area is a fraction `f` of the whole fails with
/// probability `(1 - f)^10000`: about 4.5e-5 for `f` = 0.1 %.
pub const SAMPLE_FREE_ATTEMPTS: usize = 10_000;

/// Guards the ring search's lower bound against rounding (in cells).
const RING_SLACK: f64 = 1e-9;

impl World {
    /// The position nearest to `p` where the robot disc is clear of the
    /// static map (moving obstacles are ignored; see [`World::sample_free`]
    /// for a time-dependent query).
    ///
    /// Exact on the grid, whose static check is resolved per cell (see
    /// [`World`]): `p` itself when [`World::is_free_static`] holds there,
    /// otherwise the centre of the free cell (of [`World::inflated_grid`])
    /// nearest to `p`, ties going to the lowest row, then the lowest column.
    /// (Other points of that cell, nearer its edge, are free too; the
    /// centre is the cell's point farthest from its occupied neighbours.)
    /// `p` may lie outside the map (a goal just off the edge is pulled onto
    /// it). `None` when no cell is free or a coordinate of `p` is NaN or
    /// infinite.
    ///
    /// Cells are searched in square rings of growing size around the cell
    /// of `p` (clamped onto the grid), stopping once a ring cannot hold a
    /// nearer centre: cost proportional to the cells inside the answer's
    /// distance, at most every cell of the map once.
    ///
    /// ```
    /// use ddmr::occupancy_grid::{OccupancyGrid, Point, World};
    /// # fn main() -> Result<(), ddmr::occupancy_grid::GridError> {
    /// let mut grid = OccupancyGrid::new(10, 10, 1.0, Point::origin())?;
    /// for iy in 0..10 {
    ///     grid.set_cell(4, iy, true)?; // a wall at x in [4, 5)
    /// }
    /// let world = World::new(grid, 0.0)?;
    /// let p = Point::new(4.2, 3.7); // inside the wall
    /// assert_eq!(world.nearest_free(p), Some(Point::new(3.5, 3.5)));
    /// let q = Point::new(1.2, 1.3); // already free
    /// assert_eq!(world.nearest_free(q), Some(q));
    /// # Ok(()) }
    /// ```
    pub fn nearest_free(&self, p: Point) -> Option<Point> {
        if !p.x.is_finite() || !p.y.is_finite() {
            return None;
        }
        if self.is_free_static(p) {
            return Some(p);
        }
        let grid = self.inflated_grid();
        let (w, h) = (grid.width(), grid.height());
        let origin = grid.origin();
        let inv = 1.0 / grid.resolution();
        let cx = clamp_index((p.x - origin.x) * inv, w);
        let cy = clamp_index((p.y - origin.y) * inv, h);
        let res = grid.resolution();
        // (squared distance, ix, iy) of the best free centre so far.
        let mut best: Option<(f64, usize, usize)> = None;
        // Every cell is within Chebyshev distance max(w, h) - 1 of (cx, cy).
        for k in 0..w.max(h) {
            // A centre on ring k is at least k - 1/2 cells from p along the
            // axis of its offset k (also when p is outside and was clamped).
            if let Some((d2, ..)) = best {
                let bound = ((k as f64 - 0.5 - RING_SLACK).max(0.0)) * res;
                if bound * bound > d2 {
                    break;
                }
            }
            for_ring(cx, cy, k, w, h, &mut |ix, iy| consider(grid, p, &mut best, ix, iy));
        }
        best.and_then(|(_, ix, iy)| grid.cell_center(ix, iy))
    }

    /// A position drawn uniformly in the map where the robot disc is free at
    /// time `t` ([`World::is_free_at`]: the static map and every moving
    /// obstacle), by rejection sampling with at most
    /// [`SAMPLE_FREE_ATTEMPTS`] draws; `None` when none of them is free.
    ///
    /// Every random number comes from `rng` (two per draw), so the same seed
    /// gives the same point.
    ///
    /// ```
    /// use ddmr::occupancy_grid::{OccupancyGrid, Point, World};
    /// use ddmr::rng::SeedableRng;
    /// use ddmr::rng::ChaCha8Rng;
    /// # fn main() -> Result<(), ddmr::occupancy_grid::GridError> {
    /// let world = World::new(OccupancyGrid::new(20, 20, 0.5, Point::origin())?, 0.3)?;
    /// let a = world.sample_free(&mut ChaCha8Rng::seed_from_u64(7), 0.0);
    /// let b = world.sample_free(&mut ChaCha8Rng::seed_from_u64(7), 0.0);
    /// assert_eq!(a, b);
    /// assert!(a.is_some_and(|p| world.is_free_at(p, 0.0)));
    /// # Ok(()) }
    /// ```
    pub fn sample_free(&self, rng: &mut ChaCha8Rng, t: f64) -> Option<Point> {
        let (lo, hi) = self.bounds();
        let (wx, wy) = (hi.x - lo.x, hi.y - lo.y);
        (0..SAMPLE_FREE_ATTEMPTS).find_map(|_| {
            let x = lo.x + wx * rng.random::<f64>();
            let y = lo.y + wy * rng.random::<f64>();
            let p = Point::new(x, y);
            // A draw that rounds onto the upper edge is outside and rejected.
            self.is_free_at(p, t).then_some(p)
        })
    }
}

/// Keeps cell `(ix, iy)` in `best` (squared distance, ix, iy) if it is free
/// and its centre is nearer `p` (ties: lower row, then lower column).
fn consider(grid: &OccupancyGrid, p: Point, best: &mut Option<(f64, usize, usize)>, ix: usize, iy: usize) {
    if grid.is_occupied_cell(ix, iy) {
        return;
    }
    let Some(c) = grid.cell_center(ix, iy) else {
        return;
    };
    let d2 = (c - p).norm_squared();
    if best.is_none_or(|(b, bx, by)| d2 < b || (d2 == b && (iy, ix) < (by, bx))) {
        *best = Some((d2, ix, iy));
    }
}

/// The index of the cell holding grid coordinate `f` (finite or not),
/// clamped into `0..n` (`n >= 1`).
fn clamp_index(f: f64, n: usize) -> usize {
    if f.is_nan() || f <= 0.0 {
        0
    } else {
        // Saturating cast: huge values go to the last cell.
        (f as usize).min(n - 1)
    }
}

/// Calls `f` on every in-grid cell at Chebyshev distance exactly `k` from `(cx, cy)`.
fn for_ring(cx: usize, cy: usize, k: usize, w: usize, h: usize, f: &mut impl FnMut(usize, usize)) {
    let (cx, cy, k) = (cx as isize, cy as isize, k as isize);
    let (w, h) = (w as isize, h as isize);
    let mut visit = |x: isize, y: isize| {
        if (0..w).contains(&x) && (0..h).contains(&y) {
            f(x as usize, y as usize);
        }
    };
    if k == 0 {
        visit(cx, cy);
        return;
    }
    for y in [cy - k, cy + k] {
        if (0..h).contains(&y) {
            for x in (cx - k).max(0)..=(cx + k).min(w - 1) {
                visit(x, y);
            }
        }
    }
    for x in [cx - k, cx + k] {
        if (0..w).contains(&x) {
            for y in (cy - k + 1).max(0)..=(cy + k - 1).min(h - 1) {
                visit(x, y);
            }
        }
    }
}
