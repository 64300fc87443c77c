//! The free cells of the inflated grid as word-aligned bit lines, row by
//! row and column by column, for the jump-point search's straight slides:
//! a slide tests 64 cells a word, its stop being the first cell that is
//! blocked, is the goal, or has a free side cell whose counterpart beside
//! the previous cell is blocked.

use ddmr_occupancy_grid::OccupancyGrid;

/// Free bits of a grid along its rows (`rows`) and along its columns
/// (`cols`): bit `i % 64` of word `line * words + i / 64` tells whether
/// position `i` of that line is free; bits past the end are 0 (blocked).
pub(super) struct FreeBits {
    rows: Lines,
    cols: Lines,
}

/// One direction's lines.
struct Lines {
    bits: Vec<u64>,
    /// Words per line.
    words: usize,
    /// Positions per line.
    len: usize,
    /// Number of lines.
    count: usize,
}

impl FreeBits {
    /// The free bits of `grid` (occupied bits inverted), both ways.
    pub(super) fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let src = grid.as_words();
        // 64 bits of the grid's packed cells from bit `at` on.
        let take = |at: usize| {
            let (i, off) = (at >> 6, at & 63);
            let lo = src.get(i).copied().unwrap_or(0) >> off;
            let hi = if off == 0 {
                0
            } else {
                src.get(i + 1).copied().unwrap_or(0) << (64 - off)
            };
            lo | hi
        };
        let row_words = w.div_ceil(64);
        let mut rows = vec![0u64; row_words * h];
        for iy in 0..h {
            for k in 0..row_words {
                let n = (w - 64 * k).min(64);
                let mask = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
                rows[iy * row_words + k] = !take(iy * w + 64 * k) & mask;
            }
        }
        let col_words = h.div_ceil(64);
        let mut cols = vec![0u64; col_words * w];
        let mut block = [0u64; 64];
        for bi in 0..col_words {
            for bj in 0..row_words {
                for (t, b) in block.iter_mut().enumerate() {
                    let r = 64 * bi + t;
                    *b = if r < h { rows[r * row_words + bj] } else { 0 };
                }
                transpose(&mut block);
                for (t, &b) in block.iter().enumerate() {
                    let c = 64 * bj + t;
                    if c < w {
                        cols[c * col_words + bi] = b;
                    }
                }
            }
        }
        Self {
            rows: Lines {
                bits: rows,
                words: row_words,
                len: w,
                count: h,
            },
            cols: Lines {
                bits: cols,
                words: col_words,
                len: h,
                count: w,
            },
        }
    }

    /// The stop of a slide along row `iy` from column `ix` (excluded),
    /// towards larger columns when `forward`: `Some(column)` of the first
    /// forced cell or `goal` (a column of this row) before any blocked cell,
    /// `None` when a blocked cell (or the map's edge) comes first.
    pub(super) fn slide_row(&self, iy: usize, ix: usize, forward: bool, goal: Option<usize>) -> Option<usize> {
        self.rows.slide(iy, ix, forward, goal)
    }

    /// [`FreeBits::slide_row`] along column `ix` from row `iy`.
    pub(super) fn slide_col(&self, ix: usize, iy: usize, forward: bool, goal: Option<usize>) -> Option<usize> {
        self.cols.slide(ix, iy, forward, goal)
    }
}

impl Lines {
    /// Word `k` of line `line` (0 outside the lines).
    #[inline]
    fn word(&self, line: Option<usize>, k: usize) -> u64 {
        match line {
            Some(l) if l < self.count && k < self.words => self.bits[l * self.words + k],
            _ => 0,
        }
    }

    fn slide(&self, line: usize, x: usize, forward: bool, goal: Option<usize>) -> Option<usize> {
        let (up, down) = (Some(line + 1), line.checked_sub(1));
        let goal_bit = |k: usize| match goal {
            Some(g) if g >> 6 == k => 1u64 << (g & 63),
            _ => 0,
        };
        if forward {
            let first = x + 1;
            let mut k = first >> 6;
            let mut mask = u64::MAX << (first & 63);
            while k < self.words {
                let f = self.word(Some(line), k);
                let (u, d) = (self.word(up, k), self.word(down, k));
                // The side cells beside the previous position (one back).
                let back = |v: u64, prev: u64| (v << 1) | (prev >> 63);
                let (pu, pd) = (
                    back(u, k.checked_sub(1).map_or(0, |p| self.word(up, p))),
                    back(d, k.checked_sub(1).map_or(0, |p| self.word(down, p))),
                );
                let stop = (!f | (u & !pu) | (d & !pd) | goal_bit(k)) & mask;
                if stop != 0 {
                    let c = 64 * k + stop.trailing_zeros() as usize;
                    return (c < self.len && (f >> (c & 63)) & 1 == 1).then_some(c);
                }
                k += 1;
                mask = u64::MAX;
            }
            None
        } else {
            let last = x.checked_sub(1)?;
            let mut k = last >> 6;
            let mut mask = u64::MAX >> (63 - (last & 63));
            loop {
                let f = self.word(Some(line), k);
                let (u, d) = (self.word(up, k), self.word(down, k));
                // The side cells beside the previous position (one ahead).
                let ahead = |v: u64, next: u64| (v >> 1) | (next << 63);
                let (nu, nd) = (ahead(u, self.word(up, k + 1)), ahead(d, self.word(down, k + 1)));
                let stop = (!f | (u & !nu) | (d & !nd) | goal_bit(k)) & mask;
                if stop != 0 {
                    let c = 64 * k + 63 - stop.leading_zeros() as usize;
                    return ((f >> (c & 63)) & 1 == 1).then_some(c);
                }
                k = k.checked_sub(1)?;
                mask = u64::MAX;
            }
        }
    }
}

/// Transposes a 64 x 64 bit matrix in place: bit `c` of row `r` goes to
/// bit `r` of row `c` (after Hacker's Delight, section 7-3: swap the
/// off-diagonal blocks of halves, then of quarters, down to single bits).
fn transpose(a: &mut [u64; 64]) {
    let mut j = 32;
    let mut m: u64 = 0x0000_0000_FFFF_FFFF;
    while j != 0 {
        let mut k = 0;
        while k < 64 {
            let t = ((a[k] >> j) ^ a[k + j]) & m;
            a[k] ^= t << j;
            a[k + j] ^= t;
            k = (k + j + 1) & !j;
        }
        j >>= 1;
        m ^= m << j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_occupancy_grid::Point;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn transposing_moves_every_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let a: [u64; 64] = std::array::from_fn(|_| rng.random());
        let mut t = a;
        transpose(&mut t);
        for (r, row) in a.iter().enumerate() {
            for (c, col) in t.iter().enumerate() {
                assert_eq!((row >> c) & 1, (col >> r) & 1, "({r}, {c})");
            }
        }
    }

    /// Slides agree with a cell-by-cell walk, both ways along rows and
    /// columns, on grids whose sides are not multiples of 64.
    #[test]
    fn slides_agree_with_a_walk() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for case in 0..40 {
            let (w, h) = (rng.random_range(1..200), rng.random_range(1..200));
            let density = [0.02, 0.1, 0.4][case % 3];
            let grid = OccupancyGrid::from_fn(w, h, 1.0, Point::origin(), |_, _| rng.random_bool(density)).unwrap();
            let bits = FreeBits::new(&grid);
            let free = |x: i64, y: i64| {
                x >= 0
                    && y >= 0
                    && (x as usize) < w
                    && (y as usize) < h
                    && !grid.is_occupied_cell(x as usize, y as usize)
            };
            for _ in 0..300 {
                let (x, y) = (rng.random_range(0..w) as i64, rng.random_range(0..h) as i64);
                let (gx, gy) = (rng.random_range(0..w) as i64, rng.random_range(0..h) as i64);
                for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                    let mut c = (x, y);
                    let want = loop {
                        c = (c.0 + dx, c.1 + dy);
                        if !free(c.0, c.1) {
                            break None;
                        }
                        let forced = if dx != 0 {
                            (free(c.0, c.1 + 1) && !free(c.0 - dx, c.1 + 1))
                                || (free(c.0, c.1 - 1) && !free(c.0 - dx, c.1 - 1))
                        } else {
                            (free(c.0 + 1, c.1) && !free(c.0 + 1, c.1 - dy))
                                || (free(c.0 - 1, c.1) && !free(c.0 - 1, c.1 - dy))
                        };
                        if c == (gx, gy) || forced {
                            break Some(if dx != 0 { c.0 } else { c.1 } as usize);
                        }
                    };
                    let got = if dx != 0 {
                        bits.slide_row(y as usize, x as usize, dx > 0, (gy == y).then_some(gx as usize))
                    } else {
                        bits.slide_col(x as usize, y as usize, dy > 0, (gx == x).then_some(gy as usize))
                    };
                    assert_eq!(
                        got, want,
                        "case {case}: from ({x}, {y}) along ({dx}, {dy}), goal ({gx}, {gy})"
                    );
                }
            }
        }
    }
}
