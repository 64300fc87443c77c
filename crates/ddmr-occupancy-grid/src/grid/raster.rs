//! Rasterising rectangles and shapes into the grid.

use super::OccupancyGrid;
use crate::Point;
use crate::error::{GridError, finite};
use crate::shape::{ObstacleShape, pose};

impl OccupancyGrid {
    /// Index range of cells whose centres lie in `[lo, hi]` along one axis.
    fn centre_range(lo: f64, hi: f64, n: usize) -> Option<(usize, usize)> {
        // Centre of cell i is at grid coordinate i + 0.5.
        let first = (lo - 0.5).ceil().max(0.0);
        let last = (hi - 0.5).floor().min(n as f64 - 1.0);
        (first <= last).then_some((first as usize, last as usize))
    }

    /// Cell index ranges whose centres lie in the world box `[a, b]`.
    fn box_cells(&self, a: Point, b: Point) -> Option<((usize, usize), (usize, usize))> {
        let (ax, ay) = self.to_grid(a);
        let (bx, by) = self.to_grid(b);
        let xr = Self::centre_range(ax.min(bx), ax.max(bx), self.width)?;
        let yr = Self::centre_range(ay.min(by), ay.max(by), self.height)?;
        Some((xr, yr))
    }

    /// How many cells [`OccupancyGrid::fill_rect`] with corners `a` and `b`
    /// sets (the cells whose centres lie in the rectangle, clipped to the
    /// map), without setting them: a caller that fills many rectangles can
    /// bound the work first.
    ///
    /// # Errors
    /// [`GridError::Param`] for a NaN/infinite coordinate.
    pub fn rect_cells(&self, a: Point, b: Point) -> Result<usize, GridError> {
        check_corners(a, b)?;
        Ok(self
            .box_cells(a, b)
            .map_or(0, |((x0, x1), (y0, y1))| (x1 - x0 + 1) * (y1 - y0 + 1)))
    }

    /// Sets every cell whose centre lies in the axis-aligned rectangle with
    /// opposite corners `a` and `b` (edges included) to `occupied`. Parts
    /// outside the map are ignored. Returns the number of cells set.
    ///
    /// # Errors
    /// [`GridError::Param`] for a NaN/infinite coordinate.
    pub fn fill_rect(&mut self, a: Point, b: Point, occupied: bool) -> Result<usize, GridError> {
        check_corners(a, b)?;
        let Some(((x0, x1), (y0, y1))) = self.box_cells(a, b) else {
            return Ok(0);
        };
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                self.set_bit(iy * self.width + ix, occupied);
            }
        }
        Ok((x1 - x0 + 1) * (y1 - y0 + 1))
    }

    /// Sets every cell whose centre lies inside (or on) `shape` placed with
    /// its reference point at `position` and rotated by `angle` to
    /// `occupied`. Returns the number of cells set.
    ///
    /// A shape smaller than a cell that covers no cell centre sets nothing;
    /// use [`crate::DistanceField`]-based inflation for conservative checks.
    ///
    /// # Errors
    /// [`GridError::Param`] for a NaN/infinite position or angle.
    pub fn rasterise(
        &mut self,
        shape: &ObstacleShape,
        position: Point,
        angle: f64,
        occupied: bool,
    ) -> Result<usize, GridError> {
        finite("position x", position.x)?;
        finite("position y", position.y)?;
        finite("angle", angle)?;
        let (lo, hi) = shape.aabb(position, angle);
        let Some(((x0, x1), (y0, y1))) = self.box_cells(lo, hi) else {
            return Ok(0);
        };
        let pose = pose(position, parry2d_f64::math::Rot2::new(angle));
        let mut n = 0;
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                let c = Point::new(
                    self.origin.x + (ix as f64 + 0.5) * self.resolution,
                    self.origin.y + (iy as f64 + 0.5) * self.resolution,
                );
                if shape.contains_with_pose(&pose, c) {
                    self.set_bit(iy * self.width + ix, occupied);
                    n += 1;
                }
            }
        }
        Ok(n)
    }

    /// Sets every cell whose centre lies inside (or on) any parry2d-f64
    /// shape (ball, cuboid, convex polygon, compound, ...) placed at `pose`
    /// to `occupied`, scanning the cells of the shape's bounding box.
    /// Returns the number of cells set.
    ///
    /// # Errors
    /// [`GridError::Param`] for a pose with a NaN/infinite component.
    pub fn rasterise_parry(
        &mut self,
        shape: &dyn parry2d_f64::shape::Shape,
        pose: &parry2d_f64::math::Pose,
        occupied: bool,
    ) -> Result<usize, GridError> {
        finite("pose x", pose.translation.x)?;
        finite("pose y", pose.translation.y)?;
        finite("pose rotation", pose.rotation.angle())?;
        let bb = shape.compute_aabb(pose);
        let (lo, hi) = (Point::new(bb.mins.x, bb.mins.y), Point::new(bb.maxs.x, bb.maxs.y));
        let Some(((x0, x1), (y0, y1))) = self.box_cells(lo, hi) else {
            return Ok(0);
        };
        let mut n = 0;
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                let c = parry2d_f64::math::Vector::new(
                    self.origin.x + (ix as f64 + 0.5) * self.resolution,
                    self.origin.y + (iy as f64 + 0.5) * self.resolution,
                );
                if shape.contains_point(pose, c) {
                    self.set_bit(iy * self.width + ix, occupied);
                    n += 1;
                }
            }
        }
        Ok(n)
    }
}

/// Checks a rectangle's corners: every coordinate finite, named.
fn check_corners(a: Point, b: Point) -> Result<(), GridError> {
    for (name, v) in [
        ("corner a x", a.x),
        ("corner a y", a.y),
        ("corner b x", b.x),
        ("corner b y", b.y),
    ] {
        finite(name, v)?;
    }
    Ok(())
}
