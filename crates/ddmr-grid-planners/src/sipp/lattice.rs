//! SIPP's lattice: square cells of `k x k` cells of the inflated grid,
//! aligned with the map's origin, searched 8-connected without cutting
//! corners.
//!
//! A lattice cell is free when every grid cell under it is inside the map
//! and free in the inflated grid, so the robot disc centred anywhere in
//! the lattice cell clears the static map: the check is conservative with
//! respect to the inflated grid, and a move between two centres (or,
//! diagonally, through the corner the two cells beside it share) stays in
//! free lattice cells. With `k = 1` the lattice is the inflated grid.

use ddmr_occupancy_grid::{OccupancyGrid, Point};

use crate::cells::Coords;

/// Whether any of the `len` bits from bit `from` is set in `words` (bit
/// `i % 64` of word `i / 64`; bits past the end count as set).
#[inline]
fn any_set(words: &[u64], from: usize, len: usize) -> bool {
    let bit = from & 63;
    if len < 64 - bit {
        // Within one word (`len` below 64 bits).
        let mask = ((1u64 << len) - 1) << bit;
        return len > 0 && words.get(from >> 6).is_none_or(|w| w & mask != 0);
    }
    let end = from.saturating_add(len);
    let mut i = from;
    while i < end {
        let bit = i & 63;
        let take = (64 - bit).min(end - i);
        let mask = if take == 64 {
            u64::MAX
        } else {
            ((1u64 << take) - 1) << bit
        };
        match words.get(i >> 6) {
            Some(w) if w & mask == 0 => i += take,
            _ => return true,
        }
    }
    false
}

/// The centre of the cell `(x, y)` of a lattice at `origin` with cells of
/// side `side`.
#[inline]
pub(super) fn centre(origin: Point, side: f64, (x, y): Coords) -> Point {
    Point::new(
        origin.x + (f64::from(x) + 0.5) * side,
        origin.y + (f64::from(y) + 0.5) * side,
    )
}

/// The lattice cells' static state, and their geometry.
pub(super) struct Lattice {
    pub(super) width: usize,
    pub(super) height: usize,
    /// The lattice cell side, metres.
    pub(super) side: f64,
    pub(super) origin: Point,
    pub(super) free: Vec<bool>,
}

impl Lattice {
    /// The lattice of `k x k` grid cells (`k >= 1`) over `grid`; `None`
    /// when `k` is too large for a single lattice cell.
    pub(super) fn new(grid: &OccupancyGrid, k: usize) -> Option<Self> {
        let k = k.max(1);
        let (gw, gh) = (grid.width(), grid.height());
        let (width, height) = (gw / k, gh / k);
        if width == 0 || height == 0 {
            return None;
        }
        // A lattice column is free when its k grid columns are, row by row
        // (the k cells of a grid row are k consecutive bits).
        let words = grid.as_words();
        let mut free = vec![true; width * height];
        let mut row_free = vec![true; width];
        for ly in 0..height {
            row_free.fill(true);
            for gy in ly * k..(ly + 1) * k {
                for (lx, f) in row_free.iter_mut().enumerate() {
                    if *f {
                        *f = !any_set(words, gy * gw + lx * k, k);
                    }
                }
            }
            free[ly * width..(ly + 1) * width].copy_from_slice(&row_free);
        }
        #[allow(clippy::cast_precision_loss)]
        let side = k as f64 * grid.resolution();
        Some(Self {
            width,
            height,
            side,
            origin: grid.origin(),
            free,
        })
    }

    /// The lattice cell holding `p`, when inside the lattice.
    pub(super) fn cell_of(&self, p: Point) -> Option<Coords> {
        let x = ((p.x - self.origin.x) / self.side).floor();
        let y = ((p.y - self.origin.y) / self.side).floor();
        #[allow(clippy::cast_precision_loss)]
        let inside = x >= 0.0 && y >= 0.0 && x < self.width as f64 && y < self.height as f64;
        // Inside the lattice, below the map's cell count: an i32 each.
        inside.then_some((x as i32, y as i32))
    }

    /// The key (row-major index) of a cell inside the lattice.
    #[inline]
    pub(super) fn key(&self, (x, y): Coords) -> u32 {
        // Inside the lattice: non-negative, below the map's cell count.
        (y as usize * self.width + x as usize) as u32
    }

    /// Whether `(x, y)` is inside the lattice and free.
    #[inline]
    pub(super) fn is_free(&self, (x, y): Coords) -> bool {
        match (usize::try_from(x), usize::try_from(y)) {
            (Ok(x), Ok(y)) => x < self.width && y < self.height && self.free[y * self.width + x],
            _ => false,
        }
    }

    /// The neighbour of `c` at offset `(dx, dy)` when it is free and, for a
    /// diagonal, both cells beside the step are free too.
    #[inline]
    pub(super) fn step(&self, (x, y): Coords, (dx, dy): (i32, i32)) -> Option<Coords> {
        let n = (x + dx, y + dy);
        let ok = self.is_free(n) && (dx == 0 || dy == 0 || (self.is_free((x + dx, y)) && self.is_free((x, y + dy))));
        ok.then_some(n)
    }

    /// The centre of the lattice cell `(x, y)`.
    #[inline]
    pub(super) fn centre(&self, c: Coords) -> Point {
        centre(self.origin, self.side, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn any_set_matches_a_bit_by_bit_scan() {
        let words = [0x8000_0000_0000_0001u64, 0, 0x10, u64::MAX];
        let bit = |i: usize| i >= 256 || (words[i / 64] >> (i % 64)) & 1 == 1;
        for from in 0..260 {
            for len in 0..140 {
                let scan = (from..from + len).any(bit);
                assert_eq!(any_set(&words, from, len), scan, "from {from}, len {len}");
            }
        }
    }

    #[test]
    fn a_lattice_cell_is_free_when_all_its_grid_cells_are() {
        let mut grid = OccupancyGrid::new(37, 23, 0.1, Point::origin()).expect("valid grid");
        for (x, y) in [(0, 0), (5, 3), (36, 22), (17, 11), (31, 2), (8, 20)] {
            grid.set_cell(x, y, true).expect("inside");
        }
        for k in 1..=9 {
            let lattice = Lattice::new(&grid, k).expect("a lattice");
            for ly in 0..lattice.height {
                for lx in 0..lattice.width {
                    let scan = (ly * k..(ly + 1) * k)
                        .all(|gy| (lx * k..(lx + 1) * k).all(|gx| !grid.is_occupied_cell(gx, gy)));
                    assert_eq!(lattice.free[ly * lattice.width + lx], scan, "k {k}, ({lx}, {ly})");
                }
            }
        }
    }
}
