//! [`IntervalCache`]: the safe intervals of the lattice cells the search
//! meets, computed on first use from the [`Timeline`](super::Timeline)'s
//! steps near each block of cells.

use std::collections::HashMap;
use std::time::Instant;

use ddmr_occupancy_grid::Point;

use super::{CLOCK_CELLS, Step, Timeline};
use crate::cells::CellHash;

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
/// found once for all its cells.
const BLOCK: i32 = 4;

/// The safe intervals of the cells met so far, computed on first use. The
/// tree descent is shared by the cells of a block: it finds the steps whose
/// circles come near a disc holding the block's cells and their reach, and
/// each cell then refines only those.
pub(in crate::sipp) struct IntervalCache<'t, 'w> {
    timeline: &'t Timeline<'w>,
    reach: f64,
    /// The lattice's origin and cell side, for the blocks' centres.
    origin: Point,
    resolution: f64,
    /// Where the robot starts and how fast it goes: no state reaches a
    /// point before it could drive there straight.
    from: Point,
    speed: f64,
    /// Per lattice cell (by key): where its intervals are in the arena and
    /// how many, [`UNKNOWN`] before they are computed.
    cells: Vec<(u32, u32)>,
    arena: Vec<Interval>,
    blocks: HashMap<u64, (u32, u32), CellHash>,
    steps: Vec<Step>,
    spans: Vec<(f64, f64)>,
    computed: usize,
    deadline: Option<Instant>,
    /// Whether the deadline passed or the arena filled during a computation.
    pub(in crate::sipp) stopped: bool,
}

impl<'t, 'w> IntervalCache<'t, 'w> {
    /// An empty cache for the cells of a lattice at `origin` with cells of
    /// side `resolution`, of the given `reach` (robot radius plus half the
    /// cell diagonal), for a robot starting at the centre `from` of its
    /// start cell at the timeline's start, at `speed` (positive).
    pub(in crate::sipp) fn new(
        timeline: &'t Timeline<'w>,
        reach: f64,
        (origin, resolution): (Point, f64),
        (from, speed): (Point, f64),
        cells: usize,
        deadline: Option<Instant>,
    ) -> Self {
        Self {
            timeline,
            reach,
            origin,
            resolution,
            from,
            speed,
            cells: vec![(0, UNKNOWN); cells],
            arena: Vec::with_capacity(4096),
            blocks: HashMap::with_capacity_and_hasher(256, CellHash),
            steps: Vec::with_capacity(4096),
            spans: Vec::new(),
            computed: 0,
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

    /// The steps near the block of cell `(ix, iy)` (inside the grid), as a
    /// range of `steps`; `None` when the arena is full or the wall-time limit passed.
    fn block_steps(&mut self, (ix, iy): (i32, i32)) -> Option<(usize, usize)> {
        let (bx, by) = (ix.div_euclid(BLOCK), iy.div_euclid(BLOCK));
        // Non-negative coordinates: the casts keep them.
        let id = u64::from(bx as u32) | (u64::from(by as u32) << 32);
        if let Some(&(at, len)) = self.blocks.get(&id) {
            return Some((at as usize, (at + len) as usize));
        }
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
        let start = self.steps.len();
        let first = self.timeline.first_step(self.earliest(centre, margin));
        if !self
            .timeline
            .candidates(centre, (self.reach + margin, self.reach), first, &mut self.steps)
        {
            self.steps.truncate(start);
            return None;
        }
        let len = self.steps.len() - start;
        match (u32::try_from(start), u32::try_from(len)) {
            (Ok(at), Ok(n)) if at.checked_add(n).is_some() => {
                self.blocks.insert(id, (at, n));
                Some((start, start + len))
            }
            _ => {
                self.steps.truncate(start);
                None
            }
        }
    }

    /// The safe intervals of the cell `cell` (inside the lattice) whose key
    /// is `key` and centre `centre`, in time order, and the index of the
    /// first in the arena (every interval computed has its own); empty
    /// when the cell is never safe, or when the computation stopped (then
    /// [`stopped`](Self::stopped) is set).
    pub(in crate::sipp) fn of(&mut self, cell: (i32, i32), key: u32, centre: Point) -> (&[Interval], usize) {
        let Some(&(at, len)) = self.cells.get(key as usize) else {
            return (&[], 0);
        };
        if len != UNKNOWN {
            return (&self.arena[at as usize..(at + len) as usize], at as usize);
        }
        if self.stopped {
            return (&[], 0);
        }
        self.computed += 1;
        if self.computed.is_multiple_of(CLOCK_CELLS) && self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.stopped = true;
            return (&[], 0);
        }
        let Some((from, to)) = self.block_steps(cell) else {
            self.stopped = true;
            return (&[], 0);
        };
        self.spans.clear();
        let first = self.timeline.first_step(self.earliest(centre, 0.0));
        if !self
            .timeline
            .unsafe_spans(centre, self.reach, first, &self.steps[from..to], &mut self.spans)
        {
            self.stopped = true;
            return (&[], 0);
        }
        self.spans
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let start = self.arena.len();
        // `from`: where the next safe interval may begin.
        let mut from = self.timeline.t0;
        for &(lo, hi) in &self.spans {
            if lo > from {
                self.arena.push(Interval { start: from, end: lo });
            }
            from = from.max(hi);
            if from == f64::INFINITY {
                break;
            }
        }
        if from < f64::INFINITY {
            self.arena.push(Interval {
                start: from,
                end: f64::INFINITY,
            });
        }
        let len = self.arena.len() - start;
        match (u32::try_from(start), u32::try_from(len)) {
            (Ok(at), Ok(n)) if n != UNKNOWN && at.checked_add(n).is_some() => {
                self.cells[key as usize] = (at, n);
                (&self.arena[start..], start)
            }
            _ => {
                self.arena.truncate(start);
                self.stopped = true;
                (&[], 0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use ddmr_occupancy_grid::{
        Interpolation, Keyframe, MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, Track, TrackEnd, World,
    };

    use super::super::Circle;
    use super::*;

    /// A 6 m x 6 m map at 0.1 m with a ping-pong and a looping disc, a
    /// turned rectangle, a growing disc and a pentagon on a jumping
    /// Catmull-Rom track.
    fn world() -> World {
        let grid = OccupancyGrid::new(60, 60, 0.1, Point::origin()).expect("valid grid");
        let disc = ObstacleShape::disc(0.4).expect("valid radius");
        let line = |a: (f64, f64), b: (f64, f64), v: f64| {
            MovingObstacle::new(disc.clone(), Point::new(a.0, a.1), Point::new(b.0, b.1), v).expect("valid motion")
        };
        let keyframes = [(0.0, 1.0, 5.0), (2.0, 4.0, 4.0), (5.0, 5.0, 1.0)]
            .map(|(t, x, y)| Keyframe { t, x, y })
            .to_vec();
        let track = Track::new(keyframes, Interpolation::CatmullRom, TrackEnd::Jump)
            .and_then(|t| t.with_time_offset(0.3))
            .expect("valid track");
        let pentagon = ObstacleShape::regular_polygon(5, 0.35).expect("valid polygon");
        World::new(grid, 0.2)
            .expect("valid radius")
            .with_obstacle(line((0.5, 0.5), (5.5, 4.0), 0.9).with_policy(MotionPolicy::PingPong))
            .with_obstacle(line((5.0, 0.5), (1.0, 5.5), 1.7).with_policy(MotionPolicy::Loop))
            .with_obstacle(
                MovingObstacle::new(
                    ObstacleShape::rectangle(0.7, 0.3).expect("valid"),
                    Point::new(3.0, 0.5),
                    Point::new(3.0, 5.5),
                    0.6,
                )
                .and_then(|o| o.with_orientation(0.4))
                .expect("valid motion")
                .with_policy(MotionPolicy::Loop),
            )
            .with_obstacle(
                line((0.5, 3.0), (5.5, 3.0), 0.5)
                    .with_growth(0.05, 1.0)
                    .expect("valid growth"),
            )
            .with_obstacle(MovingObstacle::with_motion(pentagon, track))
    }

    #[test]
    fn a_blocks_steps_hold_every_step_near_each_of_its_cells() {
        let world = world();
        let timeline = Timeline::new(&world, 0.4, 0.1, 150, None).expect("a timeline");
        let side = 0.2;
        let reach = world.robot_radius() + 0.5 * std::f64::consts::SQRT_2 * side;
        let from = Point::new(0.9, 2.7);
        let mut cache = IntervalCache::new(&timeline, reach, (Point::origin(), side), (from, 1.0), 900, None);
        // Every step of every track, as a block's record for this reach.
        let mut all = Vec::new();
        for (k, track) in timeline.tracks.iter().enumerate() {
            for j in 0..timeline.n {
                let Circle { x, y, r } = track.tree[track.size + j];
                let whole = track.disc && !track.restarts[j];
                all.push(Step {
                    x,
                    y,
                    lim2: (r + reach) * (r + reach),
                    meta: ((k as u32) << 2) | (u32::from(track.restarts[j]) << 1) | u32::from(whole),
                    j: j as u32,
                });
            }
        }
        let (mut near, mut spans) = (0, 0);
        for y in 0..30 {
            for x in 0..30 {
                let centre = Point::new((f64::from(x) + 0.5) * side, (f64::from(y) + 0.5) * side);
                let (lo, hi) = cache.block_steps((x, y)).expect("room for the steps");
                let first = timeline.first_step(cache.earliest(centre, 0.0));
                let (mut mine, mut every) = (Vec::new(), Vec::new());
                assert!(timeline.unsafe_spans(centre, reach, first, &cache.steps[lo..hi], &mut mine));
                assert!(timeline.unsafe_spans(centre, reach, first, &all, &mut every));
                assert_eq!(mine, every, "cell ({x}, {y})");
                near += cache.steps[lo..hi].iter().filter(|s| s.near(centre)).count();
                spans += every.len();
            }
        }
        // The case is not empty: many steps near, many spans.
        assert!(near > 1000 && spans > 100, "{near} steps near, {spans} spans");
    }
}
