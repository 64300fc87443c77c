//! Segment collision checks: sampled (MATLAB semantics) and exact voxel
//! traversal.

use super::OccupancyGrid;
use crate::Point;

impl OccupancyGrid {
    /// Whether the segment from `a` to `b` is free, checked with MATLAB's
    /// `validatorOccupancyMap` semantics: the states `a + (b - a) i / n`,
    /// `i = 0..=n`, `n = ceil(|b - a| / validation_distance)` (both ends
    /// included, at most `validation_distance` apart) must all be free.
    ///
    /// A `validation_distance` that is NaN, not positive or finer than 1/64
    /// of a cell falls back to [`OccupancyGrid::segment_is_free_exact`],
    /// the limit of ever-finer sampling, so the call never loops for long.
    ///
    /// Speed: every state lies on the segment, so when every cell the
    /// segment touches is free, every state is free too; the exact traversal
    /// (one bit test per cell crossed) runs first and answers most free
    /// segments without sampling. Only segments touching an occupied cell
    /// are sampled, to keep MATLAB's answer for states that skip past it.
    pub fn segment_is_free(&self, a: Point, b: Point, validation_distance: f64) -> bool {
        if validation_distance.is_nan() || validation_distance < self.resolution / 64.0 {
            return self.segment_is_free_exact(a, b);
        }
        if self.segment_is_free_exact(a, b) {
            return true;
        }
        self.segment_is_free_sampled(a, b, validation_distance)
    }

    /// The sampled check alone (no exact-traversal shortcut), for a
    /// validation distance already known to be at least 1/64 of a cell.
    pub(crate) fn segment_is_free_sampled(&self, a: Point, b: Point, validation_distance: f64) -> bool {
        let (ax, ay) = self.to_grid(a);
        let (bx, by) = self.to_grid(b);
        let len = libm::hypot(b.x - a.x, b.y - a.y);
        if !len.is_finite() {
            return false;
        }
        let n = ((len / validation_distance).ceil() as usize).max(1);
        let inv_n = 1.0 / n as f64;
        let (dx, dy) = (bx - ax, by - ay);
        for i in 0..=n {
            let s = i as f64 * inv_n;
            let (fx, fy) = (ax + dx * s, ay + dy * s);
            if !(fx >= 0.0 && fy >= 0.0 && fx < self.width_f && fy < self.height_f)
                || self.bit(fy as usize * self.width + fx as usize)
            {
                return false;
            }
        }
        true
    }

    /// Whether every cell the closed segment from `a` to `b` touches is
    /// free, by Amanatides and Woo's voxel traversal ("A Fast Voxel
    /// Traversal Algorithm for Ray Tracing", Eurographics 1987). When the
    /// segment passes exactly through a cell corner, both cells beside the
    /// corner are checked as well (a supercover), so a free answer is never
    /// optimistic. Either end outside the map gives `false`.
    pub fn segment_is_free_exact(&self, a: Point, b: Point) -> bool {
        let (ax, ay) = self.to_grid(a);
        let (bx, by) = self.to_grid(b);
        let inside = |x: f64, y: f64| x >= 0.0 && y >= 0.0 && x < self.width_f && y < self.height_f;
        if !inside(ax, ay) || !inside(bx, by) {
            return false;
        }
        let (mut ix, mut iy) = (ax as usize, ay as usize);
        let (ex, ey) = (bx as usize, by as usize);
        if self.bit(iy * self.width + ix) {
            return false;
        }
        let (dx, dy) = (bx - ax, by - ay);
        let step_x: isize = if dx > 0.0 { 1 } else { -1 };
        let step_y: isize = if dy > 0.0 { 1 } else { -1 };
        let t_delta_x = if dx == 0.0 { f64::INFINITY } else { 1.0 / dx.abs() };
        let t_delta_y = if dy == 0.0 { f64::INFINITY } else { 1.0 / dy.abs() };
        let mut t_max_x = if dx > 0.0 {
            (ix as f64 + 1.0 - ax) / dx
        } else if dx < 0.0 {
            (ax - ix as f64) / -dx
        } else {
            f64::INFINITY
        };
        let mut t_max_y = if dy > 0.0 {
            (iy as f64 + 1.0 - ay) / dy
        } else if dy < 0.0 {
            (ay - iy as f64) / -dy
        } else {
            f64::INFINITY
        };
        // Exactly |ex - ix| + |ey - iy| unit steps reach the end cell; counting
        // them (rather than comparing t to 1) keeps rounding from overshooting.
        let steps = ex.abs_diff(ix) + ey.abs_diff(iy);
        for _ in 0..steps {
            let step_in_x = if ix == ex {
                false
            } else if iy == ey {
                true
            } else {
                t_max_x <= t_max_y
            };
            if step_in_x {
                if t_max_x == t_max_y && iy != ey {
                    // Through a corner: the cell beside it in y is touched too.
                    let ny = iy.wrapping_add_signed(step_y);
                    if self.is_occupied_cell(ix, ny) {
                        return false;
                    }
                }
                ix = ix.wrapping_add_signed(step_x);
                t_max_x += t_delta_x;
            } else {
                iy = iy.wrapping_add_signed(step_y);
                t_max_y += t_delta_y;
            }
            if self.is_occupied_cell(ix, iy) {
                return false;
            }
        }
        true
    }
}
