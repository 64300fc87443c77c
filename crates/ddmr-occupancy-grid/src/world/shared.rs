//! The part of a [`World`](super::World) that its copies share: the static
//! grid, its distance field and the inflated grids made from that field.
//!
//! A world is cloned wherever a variant of it is needed (a navigator pads
//! the robot for planning, a Python user tries radii, the experiments
//! build one navigator per run). Copying the grid and the field and
//! thresholding the field again would cost about ten million instructions
//! on the paper's 1000 x 1000 maps for every navigation run, so copies
//! share the static map behind an [`Arc`], and an inflation by a radius met
//! before is taken from a small cache.

use std::sync::{Arc, Mutex};

use crate::distance::DistanceField;
use crate::grid::OccupancyGrid;

/// Inflated grids kept per static map (the most recently made ones).
const INFLATIONS_KEPT: usize = 8;

/// The static map and what is derived from it alone.
#[derive(Debug)]
pub(super) struct StaticMap {
    pub(super) grid: OccupancyGrid,
    pub(super) field: DistanceField,
    /// Inflated grids by the radius's bits, oldest first.
    inflations: Mutex<Vec<(u64, Arc<OccupancyGrid>)>>,
}

impl StaticMap {
    /// The map of `grid`, with its distance field.
    pub(super) fn new(grid: OccupancyGrid) -> Self {
        let field = grid.distance_field();
        Self {
            grid,
            field,
            inflations: Mutex::new(Vec::new()),
        }
    }

    /// [`DistanceField::threshold`] by `radius`, from the cache when this
    /// radius (bit for bit) was asked for before. The grid is the same
    /// either way: a threshold depends on the field and the radius only.
    pub(super) fn inflated(&self, radius: f64) -> Arc<OccupancyGrid> {
        let key = radius.to_bits();
        // A poisoned lock only means another thread panicked while holding
        // it; the list itself is always whole, so it is used as it is.
        let lookup =
            |list: &Vec<(u64, Arc<OccupancyGrid>)>| list.iter().find(|(k, _)| *k == key).map(|(_, g)| Arc::clone(g));
        if let Some(g) = lookup(
            &self
                .inflations
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner),
        ) {
            return g;
        }
        // Computed outside the lock: two threads may both compute it, and
        // both get the same grid.
        let grid = Arc::new(self.field.threshold(radius));
        let mut list = self
            .inflations
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(g) = lookup(&list) {
            return g;
        }
        if list.len() == INFLATIONS_KEPT {
            list.remove(0);
        }
        list.push((key, Arc::clone(&grid)));
        grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Point;

    #[test]
    fn cached_inflations_equal_fresh_ones_and_the_cache_stays_small() {
        let mut grid = OccupancyGrid::new(40, 30, 0.1, Point::origin()).expect("valid grid");
        grid.set_point(Point::new(2.0, 1.5), true).expect("inside");
        let map = StaticMap::new(grid);
        let radii: Vec<f64> = (0..20).map(|i| 0.05 * f64::from(i)).collect();
        for round in 0..2 {
            for &r in &radii {
                let got = map.inflated(r);
                assert_eq!(*got, map.field.threshold(r), "radius {r}, round {round}");
            }
        }
        // The same radius twice in a row shares one grid.
        assert!(Arc::ptr_eq(&map.inflated(0.3), &map.inflated(0.3)));
        assert!(map.inflations.lock().expect("not poisoned").len() <= INFLATIONS_KEPT);
    }
}
