//! [`CostToGo`]: the cost-to-go from one cell of a dense grid of free and
//! blocked cells to every other, over the 16-connected neighbourhood
//! (straight, diagonal and knight's moves), by Dijkstra with a bucket queue.
//!
//! Hybrid A*'s obstacle heuristic (Dolgov et al. 2010, "holonomic with
//! obstacles") runs it from the goal on the coarse inflated map; any
//! planner that wants an exact static cost-to-go on a grid can too. A
//! knight's move needs one of the two cells it passes between free, so no
//! move jumps a wall.
//!
//! ```
//! use ddmr::search::{CostToGo, KNIGHT};
//! # fn main() -> Result<(), ddmr::search::CostToGoError> {
//! // A 5 x 3 open grid, from cell (0, 0).
//! let field = CostToGo::compute(&[true; 15], 5, 3, 0, None)?;
//! assert_eq!(field.distance(2, 1), Some(KNIGHT));
//! assert_eq!(field.distance(4, 0), Some(4.0));
//! assert_eq!(field.distance(5, 0), None); // outside
//! # Ok(()) }
//! ```

use std::time::Instant;

/// Settled cells between two looks at the clock.
const CLOCK_INTERVAL: usize = 1024;

/// Cells filled, marked or copied between two looks at the clock: the
/// grids of a large map take tens of milliseconds to touch (their pages
/// are first faulted in here), so they are filled in chunks.
const FILL_CHUNK: usize = 1 << 16;

/// `n` copies of `value`, written a chunk at a time with a look at the
/// clock before each; `None` when `deadline` passes first.
fn filled<T: Copy>(n: usize, value: T, deadline: Option<Instant>) -> Option<Vec<T>> {
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        if expired(deadline) {
            return None;
        }
        let k = FILL_CHUNK.min(n - out.len());
        out.extend(std::iter::repeat_n(value, k));
    }
    Some(out)
}

/// Whether `deadline` has passed.
fn expired(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// Why [`CostToGo::compute`] gave no field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CostToGoError {
    /// `free` does not hold `width * height` cells, or the grid with its
    /// two-cell border has more than `u32::MAX` cells.
    Size {
        /// Cells in `free`.
        cells: usize,
        /// The width passed.
        width: usize,
        /// The height passed.
        height: usize,
    },
    /// The start cell is outside the grid.
    Start {
        /// The start index passed.
        start: usize,
        /// Cells in the grid.
        cells: usize,
    },
    /// The deadline passed before the field was complete.
    Deadline,
}

impl std::fmt::Display for CostToGoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Size { cells, width, height } => write!(
                f,
                "free has {cells} cells for a {width} x {height} grid: pass width * height cells, \
                 with (width + 4) * (height + 4) at most {}",
                u32::MAX
            ),
            Self::Start { start, cells } => {
                write!(
                    f,
                    "start cell {start} is outside the grid of {cells} cells: pass a row-major index below {cells}"
                )
            }
            Self::Deadline => write!(
                f,
                "the deadline passed before the cost-to-go was complete: allow more time"
            ),
        }
    }
}

impl std::error::Error for CostToGoError {}

/// The cost-to-go, in cells, from a start cell to every cell of a dense
/// `width x height` grid (row-major, `free[y * width + x]`), over the
/// 16-connected neighbourhood: moves of length 1, `sqrt 2` ([`DIAG`]) and
/// `sqrt 5` ([`KNIGHT`]). A blocked or unreachable cell is infinitely far.
/// The result does not depend on the order in which a bucket's cells are
/// settled: each distance is the smallest sum over settled neighbours.
#[derive(Debug, Clone, PartialEq)]
pub struct CostToGo {
    width: usize,
    height: usize,
    dist: Vec<f64>,
    peak_bytes: usize,
}

impl CostToGo {
    /// Runs Dijkstra from `start` (a row-major index) over the free cells.
    /// A blocked start gives a field that is infinite everywhere, the start
    /// included.
    ///
    /// # Errors
    /// [`CostToGoError::Size`] when `free.len() != width * height` or the
    /// padded grid exceeds `u32::MAX` cells, [`CostToGoError::Start`] when
    /// `start` is outside, [`CostToGoError::Deadline`] when `deadline`
    /// passes first (the clock is read every 1,024 settled cells).
    pub fn compute(
        free: &[bool],
        width: usize,
        height: usize,
        start: usize,
        deadline: Option<Instant>,
    ) -> Result<Self, CostToGoError> {
        let size = CostToGoError::Size {
            cells: free.len(),
            width,
            height,
        };
        let padded = (width.checked_add(2 * PAD))
            .zip(height.checked_add(2 * PAD))
            .and_then(|(w, h)| w.checked_mul(h));
        if width.checked_mul(height) != Some(free.len()) || padded.is_none_or(|n| n > u32::MAX as usize) {
            return Err(size);
        }
        if start >= free.len() {
            return Err(CostToGoError::Start {
                start,
                cells: free.len(),
            });
        }
        let mut dist = filled(free.len(), f64::INFINITY, deadline).ok_or(CostToGoError::Deadline)?;
        let queue_bytes = if free[start] {
            dijkstra(free, width, height, start, &mut dist, deadline).ok_or(CostToGoError::Deadline)?
        } else {
            0
        };
        Ok(Self {
            width,
            height,
            dist,
            peak_bytes: queue_bytes,
        })
    }

    /// The grid's width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The grid's height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The cost-to-go of cell `(x, y)` in cells (infinite when blocked or
    /// unreachable), or `None` outside the grid.
    pub fn distance(&self, x: usize, y: usize) -> Option<f64> {
        (x < self.width && y < self.height).then(|| self.dist[y * self.width + x])
    }

    /// Every cell's cost-to-go, row-major.
    pub fn distances(&self) -> &[f64] {
        &self.dist
    }

    /// Every cell's cost-to-go, row-major, by value.
    pub fn into_distances(self) -> Vec<f64> {
        self.dist
    }

    /// Bytes the computation held at most besides `free` and the returned
    /// distances (the padded flag and distance grids and the bucket ring).
    pub fn peak_bytes(&self) -> usize {
        self.peak_bytes
    }
}

/// One move of the 16-connected neighbourhood: offset, length in cells and
/// the two cells a knight's move passes between (at least one must be free).
struct Move {
    dx: isize,
    dy: isize,
    len: f64,
    via: Option<[(isize, isize); 2]>,
}

const fn step(dx: isize, dy: isize, len: f64) -> Move {
    Move { dx, dy, len, via: None }
}

const fn knight(dx: isize, dy: isize) -> Move {
    // The segment to (dx, dy) with |dx| = 1, |dy| = 2 passes through (0, dy/2)
    // and (dx, dy/2); with |dx| = 2, |dy| = 1 through (dx/2, 0) and (dx/2, dy).
    let via = if dx.abs() == 1 {
        [(0, dy / 2), (dx, dy / 2)]
    } else {
        [(dx / 2, 0), (dx / 2, dy)]
    };
    Move {
        dx,
        dy,
        len: KNIGHT,
        via: Some(via),
    }
}

/// A diagonal move, in cells.
pub const DIAG: f64 = core::f64::consts::SQRT_2;
/// A knight's move, in cells: `sqrt 5`.
pub const KNIGHT: f64 = 2.236_067_977_499_79;

const MOVES: [Move; 16] = [
    step(1, 0, 1.0),
    step(-1, 0, 1.0),
    step(0, 1, 1.0),
    step(0, -1, 1.0),
    step(1, 1, DIAG),
    step(1, -1, DIAG),
    step(-1, 1, DIAG),
    step(-1, -1, DIAG),
    knight(1, 2),
    knight(-1, 2),
    knight(1, -2),
    knight(-1, -2),
    knight(2, 1),
    knight(-2, 1),
    knight(2, -1),
    knight(-2, -1),
];

/// The border of blocked cells around the padded grid [`dijkstra`] works
/// on: two cells, a knight's move, so no move leaves the padded grid.
const PAD: usize = 2;

/// A padded cell's flags: free in the coarse map, settled by Dijkstra.
const FREE: u8 = 1;
const SETTLED: u8 = 2;

/// A move in the padded grid: index offset, length in cells and, for a
/// knight's move, the offsets of the two cells it passes between.
#[derive(Clone, Copy)]
struct PaddedMove {
    offset: isize,
    len: f64,
    via: Option<[isize; 2]>,
}

/// 16-connected Dijkstra in coarse cell units, with a bucket queue: every
/// move is at least one cell long, so with buckets one unit wide no cell can
/// improve another of its own bucket and each bucket is final when reached;
/// a move lands one to three buckets ahead (a ring of four suffices).
/// Returns the bytes it held at most (padded grids and bucket ring), or
/// `None` if `deadline` passes first.
///
/// It works on the grid padded by [`PAD`] blocked cells on each side, so a
/// move needs no bounds check (a cell outside the map is blocked, as it is
/// unreachable). A cell's distance is the smallest over the neighbours
/// settled in earlier buckets of their distance plus the move, whatever the
/// order within a bucket, so the result does not depend on that order.
fn dijkstra(
    free: &[bool],
    w: usize,
    h: usize,
    start: usize,
    dist: &mut [f64],
    deadline: Option<Instant>,
) -> Option<usize> {
    const RING: usize = 4;
    let pw = w + 2 * PAD;
    let padded = |i: usize| (i / w + PAD) * pw + i % w + PAD;
    let mut flags = filled(pw * (h + 2 * PAD), 0u8, deadline)?;
    for (i, _) in free.iter().enumerate().filter(|&(_, &f)| f) {
        if i.is_multiple_of(FILL_CHUNK) && expired(deadline) {
            return None;
        }
        flags[padded(i)] = FREE;
    }
    let mut pdist = filled(flags.len(), f64::INFINITY, deadline)?;
    // Grid sizes are far below isize::MAX.
    #[allow(clippy::cast_possible_wrap)]
    let row = pw as isize;
    let moves: [PaddedMove; 16] = core::array::from_fn(|k| {
        let m = &MOVES[k];
        PaddedMove {
            offset: m.dy * row + m.dx,
            len: m.len,
            via: m.via.map(|v| v.map(|(vx, vy)| vy * row + vx)),
        }
    });
    let mut ring: [Vec<u32>; RING] = Default::default();
    let origin = padded(start);
    pdist[origin] = 0.0;
    // The padded grid holds at most u32::MAX cells ([`CostToGo::compute`]
    // checks it).
    #[allow(clippy::cast_possible_truncation)]
    ring[0].push(origin as u32);
    let mut bucket = 0usize;
    let mut idle = 0;
    let mut settled_count = 0usize;
    while idle < RING {
        let slot = bucket % RING;
        let mut cells = core::mem::take(&mut ring[slot]);
        if cells.is_empty() {
            idle += 1;
            bucket += 1;
            ring[slot] = cells;
            continue;
        }
        idle = 0;
        for &idx in &cells {
            let i = idx as usize;
            if flags[i] & SETTLED != 0 {
                continue;
            }
            flags[i] |= SETTLED;
            settled_count += 1;
            if settled_count.is_multiple_of(CLOCK_INTERVAL) && expired(deadline) {
                return None;
            }
            let d = pdist[i];
            for m in &moves {
                // A settled cell lies inside the border, so every move
                // stays in the padded grid.
                let j = i.wrapping_add_signed(m.offset);
                if flags[j] != FREE {
                    continue;
                }
                if let Some([a, b]) = m.via
                    && flags[i.wrapping_add_signed(a)] & FREE == 0
                    && flags[i.wrapping_add_signed(b)] & FREE == 0
                {
                    continue;
                }
                let nd = d + m.len;
                if nd < pdist[j] {
                    pdist[j] = nd;
                    // nd is finite and non-negative, one to three buckets ahead.
                    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                    let b = nd as usize;
                    #[allow(clippy::cast_possible_truncation)]
                    ring[b % RING].push(j as u32);
                }
            }
        }
        cells.clear();
        ring[slot] = cells;
        bucket += 1;
    }
    let rows_per_look = (FILL_CHUNK / w).max(1);
    for (y, out) in dist.chunks_exact_mut(w).enumerate() {
        if y.is_multiple_of(rows_per_look) && expired(deadline) {
            return None;
        }
        let from = (y + PAD) * pw + PAD;
        out.copy_from_slice(&pdist[from..from + w]);
    }
    let ring_bytes: usize = ring.iter().map(|r| r.capacity() * core::mem::size_of::<u32>()).sum();
    Some(ring_bytes + flags.len() * (1 + core::mem::size_of::<f64>()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bucket-queue Dijkstra on the padded grid agrees with a brute
    /// force (Bellman-Ford relaxation of the same 16 moves until nothing
    /// changes) on random coarse maps, edges and knight's moves included.
    #[test]
    fn dijkstra_matches_brute_force_relaxation() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for case in 0..200 {
            let (w, h) = (1 + (next() % 40) as usize, 1 + (next() % 40) as usize);
            let density = next() % 60;
            let free: Vec<bool> = (0..w * h).map(|_| next() % 100 >= density).collect();
            let start = (next() % (w * h) as u64) as usize;
            if !free[start] {
                continue;
            }
            let fast = CostToGo::compute(&free, w, h, start, None)
                .expect("no deadline")
                .into_distances();
            let mut slow = vec![f64::INFINITY; w * h];
            slow[start] = 0.0;
            let open = |x: isize, y: isize| {
                x >= 0 && y >= 0 && x < w as isize && y < h as isize && free[y as usize * w + x as usize]
            };
            let mut changed = true;
            while changed {
                changed = false;
                for i in 0..w * h {
                    if !slow[i].is_finite() {
                        continue;
                    }
                    let (x, y) = ((i % w) as isize, (i / w) as isize);
                    for m in &MOVES {
                        let (nx, ny) = (x + m.dx, y + m.dy);
                        if !open(nx, ny)
                            || m.via
                                .is_some_and(|[a, b]| !open(x + a.0, y + a.1) && !open(x + b.0, y + b.1))
                        {
                            continue;
                        }
                        let j = ny as usize * w + nx as usize;
                        if slow[i] + m.len < slow[j] - 1e-12 {
                            slow[j] = slow[i] + m.len;
                            changed = true;
                        }
                    }
                }
            }
            for (i, (a, b)) in fast.iter().zip(&slow).enumerate() {
                assert!(a == b || (a - b).abs() <= 1e-9, "case {case}, cell {i}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn bad_sizes_and_starts_are_typed_errors() {
        assert_eq!(
            CostToGo::compute(&[true; 5], 2, 3, 0, None),
            Err(CostToGoError::Size {
                cells: 5,
                width: 2,
                height: 3
            })
        );
        assert!(matches!(
            CostToGo::compute(&[], usize::MAX, 2, 0, None),
            Err(CostToGoError::Size { .. })
        ));
        assert!(matches!(
            CostToGo::compute(&[true; 6], 2, 3, 6, None),
            Err(CostToGoError::Start { start: 6, cells: 6 })
        ));
        let past = Some(Instant::now());
        let free = vec![true; 100 * 100];
        assert_eq!(
            CostToGo::compute(&free, 100, 100, 0, past),
            Err(CostToGoError::Deadline)
        );
        let blocked = CostToGo::compute(&[false, true], 2, 1, 0, None).expect("valid");
        assert!(blocked.distances().iter().all(|d| d.is_infinite()));
        for e in [
            CostToGoError::Size {
                cells: 1,
                width: 2,
                height: 3,
            },
            CostToGoError::Start { start: 9, cells: 4 },
            CostToGoError::Deadline,
        ] {
            assert!(e.to_string().contains(": "), "{e}");
        }
    }

    #[test]
    fn a_wall_is_not_jumped_by_a_knight() {
        // 3 x 3 with the middle column blocked: (0, 0) cannot reach (2, 1).
        let free = [true, false, true, true, false, true, true, false, true];
        let field = CostToGo::compute(&free, 3, 3, 0, None).expect("valid");
        assert_eq!(field.distance(0, 2), Some(2.0));
        assert!(field.distance(2, 1).is_some_and(f64::is_infinite));
    }
}
