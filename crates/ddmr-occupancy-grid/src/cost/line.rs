//! The cost integrated along a straight segment, cell by cell.

use super::{Costmap, LETHAL_OBSTACLE};
use crate::Point;

impl Costmap {
    /// The cost integrated along the straight segment from `a` to `b`:
    /// the sum over the cells it crosses of the length inside the cell
    /// (metres) times the cell's cost, so a segment of length `L` through
    /// cells of one cost `c` gives `c * L`. Cells outside the map count
    /// as [`LETHAL_OBSTACLE`], as [`Costmap::cost_at`] does; a segment
    /// through a cell's corner point gives the two cells it passes between
    /// nothing. 0 for `a == b`; infinite for a non-finite end.
    ///
    /// An exact cell traversal (Amanatides and Woo, "A Fast Voxel
    /// Traversal Algorithm for Ray Tracing", Eurographics 1987): one step
    /// per cell boundary crossed, at most the cells between the two ends
    /// plus two. A segment with an end off the map is first clipped to the
    /// map (Liang and Barsky), and its parts outside count as lethal by
    /// their length, so the steps never exceed the map's cells across,
    /// however far away the ends are.
    ///
    /// ```
    /// use ddmr::occupancy_grid::{Costmap, Point};
    /// # fn main() -> Result<(), ddmr::occupancy_grid::GridError> {
    /// // Three cells of 1 m in a row costing 0, 100 and 10.
    /// let costs = Costmap::from_costs(3, 1, 1.0, Point::origin(), vec![0, 100, 10])?;
    /// // From x = 0.5 to 2.5: half a metre at 0, a metre at 100, half a metre at 10.
    /// let c = costs.cost_along(Point::new(0.5, 0.5), Point::new(2.5, 0.5));
    /// assert!((c - 105.0).abs() < 1e-9);
    /// # Ok(()) }
    /// ```
    pub fn cost_along(&self, a: Point, b: Point) -> f64 {
        let inv = self.inv_resolution;
        let (ax, ay) = ((a.x - self.origin.x) * inv, (a.y - self.origin.y) * inv);
        let (bx, by) = ((b.x - self.origin.x) * inv, (b.y - self.origin.y) * inv);
        if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
            return f64::INFINITY;
        }
        let len = (b - a).norm();
        if len == 0.0 {
            return 0.0;
        }
        #[allow(clippy::cast_precision_loss)] // at most MAX_CELLS cells a side
        let (w, h) = (self.width as f64, self.height as f64);
        let on_map = |x: f64, y: f64| (0.0..=w).contains(&x) && (0.0..=h).contains(&y);
        if !(on_map(ax, ay) && on_map(bx, by)) {
            return self.cost_along_clipped([ax, ay, bx, by], len, w, h);
        }
        self.traverse([ax, ay, bx, by]) * len
    }

    /// [`Costmap::cost_along`] for a segment (in cell units) with an end
    /// off the map: the part inside the map traversed, the rest lethal.
    fn cost_along_clipped(&self, [ax, ay, bx, by]: [f64; 4], len: f64, w: f64, h: f64) -> f64 {
        let outside = f64::from(LETHAL_OBSTACLE);
        let (dx, dy) = (bx - ax, by - ay);
        // The caller's length squares the sides and overflows above about
        // 1e154 m; hypot does not.
        let len = if len.is_finite() {
            len
        } else {
            libm::hypot(dx, dy) / self.inv_resolution
        };
        if !(dx.is_finite() && dy.is_finite() && len.is_finite()) {
            // Ends so far apart that the map's part is negligible.
            return outside * len;
        }
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [(-dx, ax), (dx, w - ax), (-dy, ay), (dy, h - ay)] {
            if p == 0.0 {
                if q < 0.0 {
                    return outside * len;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        if t0 >= t1 {
            return outside * len;
        }
        // On the map's edge up to rounding: clamped onto it.
        let inside = [
            (ax + t0 * dx).clamp(0.0, w),
            (ay + t0 * dy).clamp(0.0, h),
            (ax + t1 * dx).clamp(0.0, w),
            (ay + t1 * dy).clamp(0.0, h),
        ];
        self.traverse(inside) * ((t1 - t0) * len) + outside * ((1.0 - (t1 - t0)) * len)
    }

    /// The cells' costs along the segment `[ax, ay, bx, by]` (cell units,
    /// both ends on the map or on its edge), weighted by the fraction of
    /// the segment in each cell.
    fn traverse(&self, [ax, ay, bx, by]: [f64; 4]) -> f64 {
        let (dx, dy) = (bx - ax, by - ay);
        let (mut ix, mut iy) = (floor(ax), floor(ay));
        let (end_x, end_y) = (floor(bx), floor(by));
        let axis = |i: i64, f: f64, d: f64| -> (i64, f64, f64) {
            if d > 0.0 {
                (1, ((i + 1) as f64 - f) / d, 1.0 / d)
            } else if d < 0.0 {
                (-1, (i as f64 - f) / d, -1.0 / d)
            } else {
                (0, f64::INFINITY, f64::INFINITY)
            }
        };
        let (sx, mut next_x, delta_x) = axis(ix, ax, dx);
        let (sy, mut next_y, delta_y) = axis(iy, ay, dy);
        // Every step moves one cell towards the end's along an axis, so
        // this many steps reach it; the bound only guards rounding.
        let steps = (end_x - ix).unsigned_abs() + (end_y - iy).unsigned_abs() + 2;
        let (mut t, mut sum) = (0.0, 0.0);
        for _ in 0..=steps {
            let t_next = next_x.min(next_y).min(1.0);
            sum += (t_next - t) * f64::from(self.cost_of(ix, iy));
            if t_next >= 1.0 {
                break;
            }
            if next_x <= next_y {
                ix += sx;
                next_x += delta_x;
            }
            if next_y <= t_next {
                iy += sy;
                next_y += delta_y;
            }
            t = t_next;
        }
        sum
    }

    /// The cost of cell `(ix, iy)`, [`LETHAL_OBSTACLE`] outside the map.
    #[inline]
    fn cost_of(&self, ix: i64, iy: i64) -> u8 {
        match (usize::try_from(ix), usize::try_from(iy)) {
            (Ok(x), Ok(y)) if x < self.width && y < self.height => self.costs[y * self.width + x],
            _ => LETHAL_OBSTACLE,
        }
    }
}

/// `x.floor()` as an integer (saturating far outside any map).
#[inline]
fn floor(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x { t - 1 } else { t }
}
