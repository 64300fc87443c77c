//! [`IntervalCache`]: the safe intervals of the lattice cells the search
//! meets, computed a block of cells at a time on first use of one of them,
//! from the [`Timeline`](super::Timeline)'s steps near the block.

use std::time::Instant;

use ddmr_occupancy_grid::Point;

use super::lanes::{LANES, Lanes};
use super::{Step, Timeline};
use crate::cells::Coords;
use crate::sipp::lattice::centre;

/// A safe interval: the cell is safe for every time in `[start, end]`
/// (`end` infinite for the last one when the cell is safe at the horizon).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(in crate::sipp) struct Interval {
    pub(in crate::sipp) start: f64,
    pub(in crate::sipp) end: f64,
}

/// The interval count of a cell not computed yet.
const UNKNOWN: u32 = u32::MAX;

/// The side of a block of cells, in cells: the steps near a block are
/// found once for all its cells, and its cells' spans computed side by
/// side ([`LANES`] of them).
const BLOCK: i32 = 4;

/// The safe intervals of the cells met so far, computed on first use a
/// block at a time. The scan of the steps is shared by the cells of a block: it
/// finds the steps whose circles come near a disc holding the block's
/// cells and their reach, and the cells then refine only those, side by
/// side ([`Timeline::block_spans`]).
pub(in crate::sipp) struct IntervalCache<'t, 'w> {
    timeline: &'t Timeline<'w>,
    reach: f64,
    /// The lattice's origin and cell side, for the cells' centres.
    origin: Point,
    resolution: f64,
    /// The lattice's width and height, in cells.
    size: (usize, usize),
    /// Where the robot starts and how fast it goes: no state reaches a
    /// point before it could drive there straight.
    from: Point,
    speed: f64,
    /// Per lattice cell (by key): where its intervals are in the arena and
    /// how many, [`UNKNOWN`] before they are computed.
    cells: Vec<(u32, u32)>,
    arena: Vec<Interval>,
    /// The steps near the block being computed, and its cells' spans.
    steps: Vec<Step>,
    spans: [Vec<(f64, f64)>; LANES],
    deadline: Option<Instant>,
    /// Whether the deadline passed or the arena filled during a computation.
    pub(in crate::sipp) stopped: bool,
}

/// Appends to `arena` the safe intervals from `t0` left by the unsafe
/// `spans` (sorted here): the gaps between their union's pieces, the last
/// without end when no span reaches the horizon's end.
fn push_intervals(spans: &mut [(f64, f64)], t0: f64, arena: &mut Vec<Interval>) {
    spans.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    // `from`: where the next safe interval may begin.
    let mut from = t0;
    for &(lo, hi) in spans.iter() {
        if lo > from {
            arena.push(Interval { start: from, end: lo });
        }
        from = from.max(hi);
        if from == f64::INFINITY {
            break;
        }
    }
    if from < f64::INFINITY {
        arena.push(Interval {
            start: from,
            end: f64::INFINITY,
        });
    }
}

impl<'t, 'w> IntervalCache<'t, 'w> {
    /// An empty cache for the cells of a lattice of `size` (width, height)
    /// cells at `origin` with cells of side `resolution`, of the given
    /// `reach` (robot radius plus half the cell diagonal), for a robot
    /// starting at the centre `from` of its start cell at the timeline's
    /// start, at `speed` (positive).
    pub(in crate::sipp) fn new(
        timeline: &'t Timeline<'w>,
        reach: f64,
        (origin, resolution): (Point, f64),
        (from, speed): (Point, f64),
        size: (usize, usize),
        deadline: Option<Instant>,
    ) -> Self {
        Self {
            timeline,
            reach,
            origin,
            resolution,
            size,
            from,
            speed,
            cells: vec![(0, UNKNOWN); size.0.saturating_mul(size.1)],
            // About four intervals per lattice cell (the bench's crossing
            // computes 3,600 cells of 10,000 with about 9 each).
            arena: Vec::with_capacity(size.0.saturating_mul(size.1).saturating_mul(4).clamp(4096, 1 << 18)),
            steps: Vec::with_capacity(1024),
            spans: std::array::from_fn(|_| Vec::with_capacity(64)),
            deadline,
            stopped: false,
        }
    }

    /// A time before which the search needs no state within `margin` of
    /// `p`: a move is timed from the robot's arrival in a cell, so the
    /// robot is in a cell no earlier than it could drive from the start
    /// cell's centre to within half a cell diagonal of that cell's centre.
    /// Unsafe spans that end before it are left out: they change no
    /// decision of the search.
    fn earliest(&self, p: Point, margin: f64) -> f64 {
        let slack = margin + 0.5 * std::f64::consts::SQRT_2 * self.resolution;
        self.timeline.t0 + ((p - self.from).norm() - slack).max(0.0) / self.speed
    }

    /// Fills `steps` with the steps near the block `(bx, by)`; `false` when
    /// the wall-time limit passed.
    fn block_steps(&mut self, (bx, by): Coords) -> bool {
        let half = f64::from(BLOCK) / 2.0;
        let centre = Point::new(
            self.origin.x + (f64::from(bx * BLOCK) + half) * self.resolution,
            self.origin.y + (f64::from(by * BLOCK) + half) * self.resolution,
        );
        // Every cell centre of the block is within `(half - 0.5)` cell
        // diagonals of its centre: the margin adds a tenth of a diagonal,
        // far above any rounding, so each cell's steps are among the
        // block's.
        let margin = (half - 0.4) * std::f64::consts::SQRT_2 * self.resolution;
        self.steps.clear();
        let first = self.timeline.first_step(self.earliest(centre, margin));
        self.timeline
            .candidates(centre, (self.reach + margin, self.reach), first, &mut self.steps)
    }

    /// Computes the safe intervals of the cells of the block holding `cell`
    /// (inside the lattice) not computed yet; `false` when the wall-time
    /// limit passed or the arena filled.
    fn block(&mut self, (ix, iy): Coords) -> bool {
        let (bx, by) = (ix.div_euclid(BLOCK), iy.div_euclid(BLOCK));
        if !self.block_steps((bx, by)) {
            return false;
        }
        let mut lanes = Lanes {
            x: [0.0; LANES],
            y: [0.0; LANES],
            first: [u32::MAX; LANES],
        };
        let mut keys = [None; LANES];
        for (l, (dx, dy)) in (0..BLOCK).flat_map(|dy| (0..BLOCK).map(move |dx| (dx, dy))).enumerate() {
            let c = (bx * BLOCK + dx, by * BLOCK + dy);
            // A cell inside the lattice: non-negative coordinates below
            // its width and height, its key below the cell count.
            let (x, y) = (c.0 as usize, c.1 as usize);
            if c.0 < 0 || c.1 < 0 || x >= self.size.0 || y >= self.size.1 {
                continue;
            }
            let key = y * self.size.0 + x;
            if self.cells[key].1 != UNKNOWN {
                continue;
            }
            let p = centre(self.origin, self.resolution, c);
            (lanes.x[l], lanes.y[l]) = (p.x, p.y);
            // At most the step count, below 2^20 + 1.
            lanes.first[l] = self.timeline.first_step(self.earliest(p, 0.0)) as u32;
            keys[l] = Some(key);
        }
        for spans in &mut self.spans {
            spans.clear();
        }
        if !self
            .timeline
            .block_spans(&lanes, self.reach, &self.steps, &mut self.spans)
        {
            return false;
        }
        for (key, spans) in keys.iter().zip(&mut self.spans) {
            let Some(key) = *key else {
                continue;
            };
            let start = self.arena.len();
            push_intervals(spans, self.timeline.t0, &mut self.arena);
            let len = self.arena.len() - start;
            match (u32::try_from(start), u32::try_from(len)) {
                (Ok(at), Ok(n)) if n != UNKNOWN && at.checked_add(n).is_some() => self.cells[key] = (at, n),
                _ => {
                    self.arena.truncate(start);
                    return false;
                }
            }
        }
        true
    }

    /// The safe intervals of the cell `cell` (inside the lattice) whose key
    /// is `key`, in time order, and the index of the first in the arena
    /// (every interval computed has its own); empty when the cell is never
    /// safe, or when the computation stopped (then
    /// [`stopped`](Self::stopped) is set).
    #[inline]
    pub(in crate::sipp) fn of(&mut self, cell: Coords, key: u32) -> (&[Interval], usize) {
        match self.cells.get(key as usize) {
            Some(&(at, len)) if len != UNKNOWN => (&self.arena[at as usize..(at + len) as usize], at as usize),
            Some(_) => self.compute(cell, key),
            None => (&[], 0),
        }
    }

    /// [`of`](Self::of) for a cell not computed yet.
    #[inline(never)]
    fn compute(&mut self, cell: Coords, key: u32) -> (&[Interval], usize) {
        if self.stopped {
            return (&[], 0);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) || !self.block(cell) {
            self.stopped = true;
            return (&[], 0);
        }
        match self.cells[key as usize] {
            (at, len) if len != UNKNOWN => (&self.arena[at as usize..(at + len) as usize], at as usize),
            _ => (&[], 0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{all_steps, world};
    use super::*;

    #[test]
    fn a_blocks_steps_hold_every_step_near_each_of_its_cells() {
        let world = world();
        let timeline = Timeline::new(&world, 0.4, 0.1, 150, None).expect("a timeline");
        let side = 0.2;
        let reach = world.robot_radius() + 0.5 * std::f64::consts::SQRT_2 * side;
        let from = Point::new(0.9, 2.7);
        let mut cache = IntervalCache::new(&timeline, reach, (Point::origin(), side), (from, 1.0), (30, 30), None);
        let all = all_steps(&timeline, reach);
        let (mut near, mut spans) = (0, 0);
        for y in 0..30 {
            for x in 0..30 {
                let centre = Point::new((f64::from(x) + 0.5) * side, (f64::from(y) + 0.5) * side);
                assert!(cache.block_steps((x / BLOCK, y / BLOCK)));
                let first = timeline.first_step(cache.earliest(centre, 0.0));
                let (mut mine, mut every) = (Vec::new(), Vec::new());
                assert!(timeline.unsafe_spans(centre, reach, first, &cache.steps, &mut mine));
                assert!(timeline.unsafe_spans(centre, reach, first, &all, &mut every));
                assert_eq!(mine, every, "cell ({x}, {y})");
                near += cache.steps.iter().filter(|s| s.near(centre)).count();
                spans += every.len();
            }
        }
        // The case is not empty: many steps near, many spans.
        assert!(near > 1000 && spans > 100, "{near} steps near, {spans} spans");
    }

    #[test]
    fn every_cells_intervals_are_those_of_its_spans_one_cell_at_a_time() {
        let world = world();
        for (t0, from, (width, height), side) in [
            (0.4, Point::new(0.9, 2.7), (30, 30), 0.2),
            (0.0, Point::new(5.1, 0.3), (23, 17), 0.25),
            (2.5, Point::new(3.0, 3.0), (61, 58), 0.1),
        ] {
            let timeline = Timeline::new(&world, t0, 0.1, 150, None).expect("a timeline");
            let reach = world.robot_radius() + 0.5 * std::f64::consts::SQRT_2 * side;
            let origin = Point::new(-0.05, 0.1);
            let mut cache = IntervalCache::new(&timeline, reach, (origin, side), (from, 1.0), (width, height), None);
            let all = all_steps(&timeline, reach);
            let mut bounded = 0;
            // Every other row backwards first, so blocks are met from
            // different cells.
            let rows = (0..height)
                .rev()
                .filter(|y| y % 2 == 1)
                .chain((0..height).filter(|y| y % 2 == 0));
            for y in rows {
                for x in 0..width {
                    let c = (x as i32, y as i32);
                    let p = crate::sipp::lattice::centre(origin, side, c);
                    let first = timeline.first_step(cache.earliest(p, 0.0));
                    let mut spans = Vec::new();
                    assert!(timeline.unsafe_spans(p, reach, first, &all, &mut spans));
                    let mut expected = Vec::new();
                    push_intervals(&mut spans, t0, &mut expected);
                    let (got, _) = cache.of(c, (y * width + x) as u32);
                    let bits = |v: &[Interval]| {
                        v.iter()
                            .map(|i| (i.start.to_bits(), i.end.to_bits()))
                            .collect::<Vec<_>>()
                    };
                    assert_eq!(bits(got), bits(&expected), "cell {c:?}");
                    bounded += expected.iter().filter(|i| i.end.is_finite()).count();
                }
            }
            assert!(!cache.stopped);
            assert!(bounded > 100, "{bounded} intervals with an end");
        }
    }
}
