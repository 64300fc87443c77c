//! The SIPP search problem: states `(cell, heading bin, safe interval)` at
//! their earliest arrival time, expanded by in-place turns and by moves
//! that wait in their cell's interval as long as they need.

use std::f64::consts::{FRAC_PI_4, PI, SQRT_2};

use ddmr_kinematics::angle_diff;
use ddmr_occupancy_grid::Point;
use ddmr_search::{Node, SearchProblem, Successors};

use super::intervals::IntervalCache;
use crate::cells::{CellSpace, Coords, TIE_BREAK};

/// The heading bins: bin `k` heads `k pi / 4`, along [`DIRS`]`[k]`.
pub(super) const BINS: u8 = 8;

/// The heading "bin" of the start state: the heading the robot has after
/// its start stub, any angle; it turns from it to a bin.
pub(super) const FREE_HEADING: u8 = BINS;

/// The cell offset a move in each heading bin goes to.
pub(super) const DIRS: [(i32, i32); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];

/// The heading of bin `k` in `(-pi, pi]`.
pub(super) fn bin_angle(k: u8) -> f64 {
    let a = f64::from(k) * FRAC_PI_4;
    if a > PI { a - 2.0 * PI } else { a }
}

/// A search state: a cell in one of its safe intervals with a heading,
/// reached at `t`, having left the previous cell at `depart` (after a
/// wait there when `depart` is later than the previous state's time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct State {
    pub(super) cell: Coords,
    pub(super) heading: u8,
    pub(super) interval: u32,
    /// The end of the safe interval (infinite for the last one).
    pub(super) end: f64,
    pub(super) t: f64,
    pub(super) depart: f64,
}

/// The intervals of a cell, at most this many (the key keeps 28 bits).
const MAX_INTERVALS: usize = 1 << 28;

/// The search: the cells, the lazily computed intervals, the static
/// cost-to-go (in cells) and the goal.
pub(super) struct Problem<'s, 'a, 'w, 't> {
    pub(super) space: &'s CellSpace<'a, 'w>,
    pub(super) cache: IntervalCache<'t, 'w>,
    /// The static cost-to-go from the goal's cell, in cells.
    pub(super) ctg: &'s [f64],
    /// The largest cost-to-go of a goal cell, in cells.
    pub(super) goal_ctg: f64,
    pub(super) goal: Point,
    pub(super) tolerance: f64,
    pub(super) speed: f64,
    pub(super) turn_rate: f64,
    /// The heading of the start state ([`FREE_HEADING`]).
    pub(super) start_heading: f64,
}

impl Problem<'_, '_, '_, '_> {
    /// Whether `cell` is a goal cell: the goal's own, or one whose centre
    /// is within the tolerance of the goal, statically connected to it.
    pub(super) fn is_goal_cell(&self, cell: Coords) -> bool {
        let key = self.space.key(cell) as usize;
        cell == self.space.goal_cell
            || ((self.space.centre(cell) - self.goal).norm() <= self.tolerance && self.ctg[key].is_finite())
    }

    /// The larger of the straight-line and the static cost-to-go lower
    /// bounds on the distance to a goal cell from `cell`, metres.
    fn distance_bound(&self, cell: Coords) -> f64 {
        let ctg = self.ctg[self.space.key(cell) as usize];
        if !ctg.is_finite() {
            return f64::INFINITY;
        }
        let straight = ((self.space.centre(cell) - self.goal).norm() - self.tolerance).max(0.0);
        let around = (ctg - self.goal_ctg).max(0.0) * self.space.resolution();
        straight.max(around)
    }

    /// The length of a move along `d`, metres.
    fn move_length(&self, d: (i32, i32)) -> f64 {
        if d.0 != 0 && d.1 != 0 {
            SQRT_2 * self.space.resolution()
        } else {
            self.space.resolution()
        }
    }

    /// The time to turn from `from` to `to` radians in place.
    fn turn_time(&self, from: f64, to: f64) -> f64 {
        angle_diff(to, from).abs() / self.turn_rate
    }
}

impl SearchProblem for Problem<'_, '_, '_, '_> {
    type State = State;
    type Key = u64;
    type Finish = ();

    /// The cell in the low bits (the hasher multiplies, so the low bits of
    /// a key pick its bucket), then the heading, then the interval.
    fn key(&self, s: &State) -> u64 {
        u64::from(self.space.key(s.cell)) | (u64::from(s.heading) << 32) | (u64::from(s.interval) << 36)
    }

    /// The larger of the straight-line and the static cost-to-go lower
    /// bounds on the distance to a goal cell, over the speed.
    fn heuristic(&self, s: &State) -> f64 {
        self.distance_bound(s.cell) / self.speed * TIE_BREAK
    }

    fn is_goal(&self, s: &State) -> bool {
        s.end == f64::INFINITY && self.is_goal_cell(s.cell)
    }

    fn expand(&mut self, node: &Node<State>, out: &mut Successors<'_, Self>) {
        let s = *node.state();
        // Turns in place, within the interval.
        let mut turn = |to: u8, dt: f64| {
            let t = s.t + dt;
            if t <= s.end {
                out.push(
                    State {
                        heading: to,
                        t,
                        depart: s.t,
                        ..s
                    },
                    dt,
                );
            }
        };
        if s.heading == FREE_HEADING {
            for k in 0..BINS {
                turn(k, self.turn_time(self.start_heading, bin_angle(k)));
            }
            return;
        }
        let quarter = FRAC_PI_4 / self.turn_rate;
        turn((s.heading + 1) % BINS, quarter);
        turn((s.heading + BINS - 1) % BINS, quarter);
        // The move ahead: the robot is in this cell for its first half and
        // in the next for its second, so this interval must last until the
        // midpoint and one of the next cell's from the midpoint to arrival.
        let d = DIRS[usize::from(s.heading)];
        let Some(next) = self.space.step(s.cell, d) else {
            return;
        };
        let half = 0.5 * self.move_length(d) / self.speed;
        let centre = self.space.centre(next);
        let key = self.space.key(next);
        let intervals = self.cache.of(next, key, centre);
        for (j, iv) in intervals.iter().enumerate().take(MAX_INTERVALS) {
            let now = s.t + half;
            let mid = now.max(iv.start);
            if mid > s.end {
                break;
            }
            let arrive = mid + half;
            if arrive > iv.end {
                continue;
            }
            out.push(
                State {
                    cell: next,
                    heading: s.heading,
                    // At most MAX_INTERVALS, so the cast is exact.
                    interval: j as u32,
                    end: iv.end,
                    t: arrive,
                    // Exactly the arrival in this cell when it does not wait.
                    depart: if mid == now { s.t } else { mid - half },
                },
                arrive - s.t,
            );
        }
    }
}
