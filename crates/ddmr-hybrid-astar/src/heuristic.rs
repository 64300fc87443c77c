//! The obstacle-aware 2-D part of the heuristic: Dijkstra from the goal on
//! the (optionally downsampled) inflated static grid.
//!
//! Dolgov et al. (2010, section 3.1) use a "non-holonomic-without-obstacles"
//! and a "holonomic-with-obstacles" heuristic and take their maximum; this is
//! the second. A coarse cell is free when any of its map cells is free in the
//! grid inflated by the robot radius (an optimistic map, so the coarse
//! distances never exceed what the fine map allows). Dijkstra
//! ([`ddmr_search::CostToGo`]) runs on the 16-connected grid (straight, diagonal and knight's moves); its distance is
//! divided by `sqrt(10 - 4 sqrt(5))` (about 1.027), the most a 16-connected
//! grid path overestimates a straight line, then reduced by two coarse cell
//! diagonals for the offsets of the query point and the goal from their
//! cell centres and for the grid's staircasing. The result is a lower bound
//! on the collision-free path length up to that discretisation.

use std::time::Instant;

use ddmr_occupancy_grid::{OccupancyGrid, Point};
use ddmr_search::CostToGo;

/// Rows of the coarse pass between two looks at the clock (16 rows of a
/// 4096-cell map are well under a millisecond).
const ROW_CLOCK_INTERVAL: usize = 16;

/// Whether `deadline` has passed.
fn expired(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// `sqrt(10 - 4 sqrt(5))`: the largest ratio of a 16-connected grid
/// distance (moves of length 1, sqrt(2) and sqrt(5)) to the Euclidean one,
/// reached between the axis and the knight's move, at slope `sqrt(5) - 2`.
const DETOUR: f64 = 1.027_486_296_744_13;

/// Cost-to-go from every coarse cell to the goal, metres.
#[derive(Debug, Clone)]
pub(crate) struct ObstacleHeuristic {
    width: usize,
    height: usize,
    inv_cell: f64,
    origin: Point,
    slack: f64,
    dist: Vec<f64>,
    /// Bytes the construction held at once (distances, free and settled flags, queue).
    peak_bytes: usize,
}

impl ObstacleHeuristic {
    /// Runs Dijkstra from the coarse cell holding `goal` over the coarse
    /// version of `inflated` (`factor` map cells per coarse cell and axis).
    ///
    /// `None` when `deadline` passes first: the coarse pass and Dijkstra
    /// look at the clock every [`ROW_CLOCK_INTERVAL`] rows or 1,024 settled cells.
    pub fn new(inflated: &OccupancyGrid, goal: Point, factor: usize, deadline: Option<Instant>) -> Option<Self> {
        let factor = factor.clamp(1, 64);
        let (w, h) = (inflated.width(), inflated.height());
        let cw = w.div_ceil(factor);
        let ch = h.div_ceil(factor);
        let free = coarse_free(inflated, factor, cw, ch, deadline)?;
        #[allow(clippy::cast_precision_loss)]
        let cell = inflated.resolution() * factor as f64;
        let origin = inflated.origin();
        let gx = ((goal.x - origin.x) / cell).floor();
        let gy = ((goal.y - origin.y) / cell).floor();
        #[allow(clippy::cast_precision_loss)]
        let inside = gx >= 0.0 && gy >= 0.0 && gx < cw as f64 && gy < ch as f64;
        let (mut dist, queue_bytes) = if inside {
            // In range, so the casts are exact floors.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let start = gy as usize * cw + gx as usize;
            // A blocked goal cell gives a field infinite everywhere.
            let field = CostToGo::compute(&free, cw, ch, start, deadline).ok()?;
            let bytes = field.peak_bytes();
            (field.into_distances(), bytes)
        } else {
            (vec![f64::INFINITY; cw * ch], 0)
        };
        // Cells to metres, a chunk at a time between looks at the clock.
        for chunk in dist.chunks_mut(1 << 16) {
            if expired(deadline) {
                return None;
            }
            for d in chunk {
                *d *= cell;
            }
        }
        Some(Self {
            width: cw,
            height: ch,
            inv_cell: 1.0 / cell,
            origin,
            slack: 2.0 * core::f64::consts::SQRT_2 * cell,
            peak_bytes: dist.len() * (core::mem::size_of::<f64>() + 1) + queue_bytes,
            dist,
        })
    }

    /// Bytes the construction held at once.
    pub fn peak_bytes(&self) -> usize {
        self.peak_bytes
    }

    /// The 16-connected coarse distance (metres) at the cell holding `p`;
    /// infinite when unreachable or outside the grid.
    #[inline]
    pub fn raw(&self, x: f64, y: f64) -> f64 {
        let fx = (x - self.origin.x) * self.inv_cell;
        let fy = (y - self.origin.y) * self.inv_cell;
        #[allow(clippy::cast_precision_loss)]
        if fx >= 0.0 && fy >= 0.0 && fx < self.width as f64 && fy < self.height as f64 {
            // In range and non-negative: truncation is the floor.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            return self.dist[fy as usize * self.width + fx as usize];
        }
        f64::INFINITY
    }

    /// Lower bound on the collision-free path length from `(x, y)` to the goal, metres.
    #[inline]
    pub fn lower_bound(&self, x: f64, y: f64) -> f64 {
        let d = self.raw(x, y);
        if d.is_infinite() {
            return d;
        }
        (d / DETOUR - self.slack).max(0.0)
    }
}

/// `free[cy * cw + cx]`: whether any map cell of the coarse cell is free;
/// `None` if `deadline` passes first.
///
/// A coarse cell is blocked when all its map cells are occupied: for each
/// band of `factor` map rows the rows' bits are copied into word-aligned
/// rows and ANDed, and a coarse cell is blocked when its `factor` columns
/// of the result are all set.
fn coarse_free(
    grid: &OccupancyGrid,
    factor: usize,
    cw: usize,
    ch: usize,
    deadline: Option<Instant>,
) -> Option<Vec<bool>> {
    debug_assert_eq!(ch, grid.height().div_ceil(factor));
    let (w, h) = (grid.width(), grid.height());
    let words = grid.as_words();
    let row_words = w.div_ceil(64);
    let mut band = vec![0u64; row_words];
    let mut free = vec![false; cw * ch];
    for cy in 0..ch {
        band.fill(u64::MAX);
        for iy in cy * factor..((cy + 1) * factor).min(h) {
            if iy.is_multiple_of(ROW_CLOCK_INTERVAL) && expired(deadline) {
                return None;
            }
            let start = iy * w;
            for (k, acc) in band.iter_mut().enumerate() {
                // Bits [start + 64 k, start + 64 k + 64) of the bit array;
                // those past the row's end are masked below.
                let bit = start + 64 * k;
                let (wi, off) = (bit >> 6, bit & 63);
                let mut v = words[wi] >> off;
                if off != 0 && wi + 1 < words.len() {
                    v |= words[wi + 1] << (64 - off);
                }
                *acc &= v;
            }
        }
        for (cx, slot) in free[cy * cw..(cy + 1) * cw].iter_mut().enumerate() {
            let x0 = cx * factor;
            let n = factor.min(w - x0);
            // Bits [x0, x0 + n) of the band; n <= 64.
            let (wi, off) = (x0 >> 6, x0 & 63);
            let mut bits = band[wi] >> off;
            if off != 0 && off + n > 64 {
                bits |= band[wi + 1] << (64 - off);
            }
            let mask = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
            *slot = bits & mask != mask;
        }
    }
    Some(free)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ddmr_search::{DIAG, KNIGHT};

    #[test]
    fn open_grid_distances_use_knight_moves() {
        let g = OccupancyGrid::new(20, 10, 0.5, Point::origin()).expect("valid grid");
        let h = ObstacleHeuristic::new(&g, Point::new(0.25, 0.25), 1, None).expect("no deadline");
        // From cell (7, 3): three (2, 1) knight's moves and one straight step of 0.5 m.
        assert_abs_diff_eq!(h.raw(3.75, 1.75), 0.5 * (3.0 * KNIGHT + 1.0), epsilon = 1e-12);
        // From cell (5, 5): five diagonals.
        assert_abs_diff_eq!(h.raw(2.75, 2.75), 0.5 * 5.0 * DIAG, epsilon = 1e-12);
        // The detour factor bounds the ratio to the straight line over the whole grid.
        for ix in 0..20 {
            for iy in 0..10 {
                let (x, y) = (0.25 + 0.5 * f64::from(ix), 0.25 + 0.5 * f64::from(iy));
                let e = libm::hypot(x - 0.25f64, y - 0.25);
                assert!(h.raw(x, y) <= DETOUR * e + 1e-12, "{ix} {iy}");
            }
        }
        // The bound never exceeds the straight-line distance between the points.
        for (x, y) in [(9.9, 4.9), (5.0, 0.1), (0.1, 4.9), (3.3, 2.2)] {
            let e = libm::hypot(x - 0.25f64, y - 0.25);
            assert!(h.lower_bound(x, y) <= e + 1e-12, "{x} {y}");
        }
    }

    #[test]
    fn wall_forces_a_detour_and_blocks_when_closed() {
        let mut g = OccupancyGrid::new(40, 40, 0.25, Point::origin()).expect("valid grid");
        g.fill_rect(Point::new(4.75, 0.0), Point::new(5.25, 8.0), true)
            .expect("in the map");
        let h = ObstacleHeuristic::new(&g, Point::new(8.0, 1.0), 1, None).expect("no deadline");
        // Going round the wall's top (y = 8) from (2, 1) to (8, 1): about 2 * hypot(3, 7).
        let detour = 2.0 * libm::hypot(3.0f64, 7.0);
        let lb = h.lower_bound(2.0, 1.0);
        assert!(lb <= detour && lb > 0.8 * detour, "{lb} vs {detour}");
        let mut closed = g.clone();
        closed
            .fill_rect(Point::new(4.5, 0.0), Point::new(5.5, 10.0), true)
            .expect("in the map");
        let h = ObstacleHeuristic::new(&closed, Point::new(8.0, 1.0), 2, None).expect("no deadline");
        assert!(h.lower_bound(2.0, 1.0).is_infinite());
        assert!(h.lower_bound(8.5, 9.0).is_finite());
    }

    /// Fine 8-connected Dijkstra without corner cutting: the length of a real
    /// polyline through free cell centres, so an upper bound on the shortest
    /// free path, which the heuristic must never exceed.
    fn fine_paths(g: &OccupancyGrid, goal: (usize, usize)) -> Vec<f64> {
        let (w, h) = (g.width(), g.height());
        let mut dist = vec![f64::INFINITY; w * h];
        let mut done = vec![false; w * h];
        dist[goal.1 * w + goal.0] = 0.0;
        while let Some(i) = (0..w * h)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
        {
            done[i] = true;
            let (x, y) = ((i % w) as isize, (i / w) as isize);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (nx, ny) = (x + dx, y + dy);
                let occ = |a: isize, b: isize| g.is_occupied_cell(a as usize, b as usize) || a < 0 || b < 0;
                if nx < 0 || ny < 0 || occ(nx, ny) || occ(x + dx, y) || occ(x, y + dy) {
                    continue;
                }
                let j = ny as usize * w + nx as usize;
                if j >= w * h {
                    continue;
                }
                let nd = dist[i] + g.resolution() * if dx != 0 && dy != 0 { DIAG } else { 1.0 };
                if nd < dist[j] {
                    dist[j] = nd;
                }
            }
        }
        dist
    }

    #[test]
    fn lower_bound_never_exceeds_a_real_path() {
        let mut seed = 12345u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for trial in 0..6 {
            let mut g = OccupancyGrid::new(40, 30, 0.25, Point::origin()).expect("valid grid");
            for _ in 0..12 {
                let x = (next() % 40) as f64 * 0.25;
                let y = (next() % 30) as f64 * 0.25;
                let (bw, bh) = (0.25 * (1 + next() % 12) as f64, 0.25 * (1 + next() % 6) as f64);
                g.fill_rect(
                    Point::new(x, y),
                    Point::new((x + bw).min(9.99), (y + bh).min(7.49)),
                    true,
                )
                .expect("in the map");
            }
            let goal = (3usize, 4usize);
            g.set_cell(goal.0, goal.1, false).expect("in the map");
            let fine = fine_paths(&g, goal);
            let centre = g.cell_center(goal.0, goal.1).expect("in the map");
            for factor in [1, 2, 3] {
                let h = ObstacleHeuristic::new(&g, centre, factor, None).expect("no deadline");
                for iy in 0..30 {
                    for ix in 0..40 {
                        let d = fine[iy * 40 + ix];
                        if d.is_finite() {
                            let p = g.cell_center(ix, iy).expect("in the map");
                            let lb = h.lower_bound(p.x, p.y);
                            assert!(
                                lb <= d + 1e-9,
                                "trial {trial} factor {factor} cell ({ix}, {iy}): {lb} > {d}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn downsampling_is_optimistic() {
        // A wall with a one-cell gap stays passable after downsampling.
        let mut g = OccupancyGrid::new(64, 64, 0.1, Point::origin()).expect("valid grid");
        g.fill_rect(Point::new(3.0, 0.0), Point::new(3.1, 6.4), true)
            .expect("in the map");
        g.set_cell(30, 40, false).expect("in the map");
        for factor in [1, 3, 4, 8] {
            let h = ObstacleHeuristic::new(&g, Point::new(5.0, 4.0), factor, None).expect("no deadline");
            assert!(h.lower_bound(1.0, 4.0).is_finite(), "factor {factor}");
        }
    }
}
