//! The SIPP search problem: states `(cell, heading bin, safe interval)` at
//! their earliest arrival time, expanded by moves in the 8 directions, each
//! an in-place turn to its heading, a wait in the cell's interval as long
//! as it needs, and a drive to the neighbour.

use std::f64::consts::{FRAC_PI_4, PI, SQRT_2};

use ddmr_kinematics::angle_diff;
use ddmr_occupancy_grid::Point;
use ddmr_search::{Node, SearchProblem, Successors};

use super::intervals::{Interval, IntervalCache};
use super::lattice::Lattice;
use crate::cells::{Coords, TIE_BREAK};

/// The heading bins: bin `k` heads `k pi / 4`, along [`DIRS`]`[k]`.
pub(super) const BINS: u8 = 8;

/// The heading "bin" of the start state: the robot at its start pose,
/// anywhere in its start cell, with any heading.
pub(super) const FREE_HEADING: u8 = BINS;

/// The heading "bin" of the stub state: the robot at the centre of its
/// start cell after driving there straight from the start, with the
/// heading of that drive.
pub(super) const STUB_HEADING: u8 = BINS + 1;

/// The cell offset a move in each heading bin goes to.
pub(super) const DIRS: [(i32, i32); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];

/// The heading of bin `k` in `(-pi, pi]`.
pub(super) fn bin_angle(k: u8) -> f64 {
    let a = f64::from(k) * FRAC_PI_4;
    if a > PI { a - 2.0 * PI } else { a }
}

/// A search state: a cell in one of its safe intervals with the heading it
/// was entered with, reached at `t`; in the previous cell the robot turned
/// to that heading until `turned` and left at `depart` (after a wait when
/// `depart` is later than `turned`). `theta` is the heading on arrival:
/// the bin's angle, but for the moves straight from the start pose (the
/// drive from an off-centre start to a neighbour's centre is not along a
/// bin) and for the start and stub states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct State {
    pub(super) cell: Coords,
    pub(super) heading: u8,
    pub(super) interval: u32,
    /// The end of the safe interval (infinite for the last one).
    pub(super) end: f64,
    pub(super) t: f64,
    pub(super) turned: f64,
    pub(super) depart: f64,
    pub(super) theta: f64,
}

/// The intervals of a cell, at most this many (the key keeps 28 bits).
const MAX_INTERVALS: usize = 1 << 28;

impl State {
    /// The arrival in `cell`'s safe interval `j` (`interval`, below
    /// [`MAX_INTERVALS`]) with heading bin `heading` at `t`, heading
    /// `theta`, after the turn in the previous cell until `turned` and the
    /// departure from it at `depart`.
    pub(super) fn arrival(
        cell: Coords,
        heading: u8,
        (j, interval): (usize, &Interval),
        t: f64,
        (turned, depart): (f64, f64),
        theta: f64,
    ) -> Self {
        Self {
            cell,
            heading,
            // Below MAX_INTERVALS (a cell has at most one interval more
            // than the timeline's 2^20 steps), so the cast is exact.
            interval: j as u32,
            end: interval.end,
            t,
            turned,
            depart,
            theta,
        }
    }
}

/// The search: the cells, the lazily computed intervals, the static
/// cost-to-go (in cells) and the goal.
pub(super) struct Problem<'s, 'w, 't> {
    pub(super) lattice: &'s Lattice,
    pub(super) goal_cell: Coords,
    pub(super) cache: IntervalCache<'t, 'w>,
    /// The static cost-to-go from the goal's cell, in cells.
    pub(super) ctg: &'s [f64],
    /// The largest cost-to-go of a goal cell, in cells.
    pub(super) goal_ctg: f64,
    pub(super) goal: Point,
    pub(super) tolerance: f64,
    pub(super) speed: f64,
    pub(super) turn_rate: f64,
    /// Where the robot starts (in the start cell, not always its centre).
    pub(super) start: Point,
    /// How long a goal cell must stay safe after the arrival and the
    /// finish ([`SippConfig::goal_hold`](super::SippConfig::goal_hold)),
    /// `None` for ever.
    pub(super) goal_hold: Option<f64>,
    /// The end of the prediction horizon.
    pub(super) horizon_end: f64,
    /// The longest turn to the goal heading at the end (zero without a
    /// goal heading tolerance).
    pub(super) final_turn: f64,
    /// The earliest arrival per heading found so far in each safe interval.
    pub(super) best: Arrivals,
    /// The turn times between heading bins ([`turn_table`] of an eighth
    /// of a turn at the turn rate).
    pub(super) turns: [[f64; BINS as usize]; BINS as usize],
}

/// The earliest arrival per heading found so far in each safe interval, by
/// the interval's index in the interval cache: a row per interval some move
/// reached, found through a slot per interval index (most intervals are
/// never reached, so the rows stay few).
#[derive(Debug, Default)]
pub(super) struct Arrivals {
    /// Per interval index, its row plus one (0 when it has none yet).
    slots: Vec<usize>,
    rows: Vec<[f64; BINS as usize]>,
}

impl Arrivals {
    /// The arrivals in the interval of index `i`, all infinite at first.
    #[inline]
    pub(super) fn row(&mut self, i: usize) -> &mut [f64; BINS as usize] {
        if self.slots.len() <= i {
            self.slots.resize(i + 1, 0);
        }
        let slot = self.slots[i];
        let row = if slot == 0 {
            self.rows.push([f64::INFINITY; BINS as usize]);
            self.slots[i] = self.rows.len();
            self.rows.len() - 1
        } else {
            slot - 1
        };
        &mut self.rows[row]
    }
}

impl Problem<'_, '_, '_> {
    /// Whether `cell` is a goal cell: the goal's own, or one whose centre
    /// is within the tolerance of the goal, statically connected to it.
    pub(super) fn is_goal_cell(&self, cell: Coords) -> bool {
        let key = self.lattice.key(cell) as usize;
        cell == self.goal_cell
            || ((self.lattice.centre(cell) - self.goal).norm() <= self.tolerance && self.ctg[key].is_finite())
    }

    /// The larger of the straight-line and the static cost-to-go lower
    /// bounds on the distance to a goal cell from `cell`, metres.
    fn distance_bound(&self, cell: Coords) -> f64 {
        let ctg = self.ctg[self.lattice.key(cell) as usize];
        if !ctg.is_finite() {
            return f64::INFINITY;
        }
        let straight = ((self.lattice.centre(cell) - self.goal).norm() - self.tolerance).max(0.0);
        let around = (ctg - self.goal_ctg).max(0.0) * self.lattice.side;
        straight.max(around)
    }

    /// How long the finish after state `s` takes at most: the turn to face
    /// the goal and the drive there when the cell's centre is outside the
    /// tolerance, then the turn to the goal heading.
    fn finish_time(&self, s: &State) -> f64 {
        let d = self.goal - self.lattice.centre(s.cell);
        let drive = if d.norm() > self.tolerance {
            self.turn_time(s.theta, libm::atan2(d.y, d.x)) + d.norm() / self.speed
        } else {
            0.0
        };
        drive + self.final_turn
    }

    /// The length of a move along `d`, metres.
    pub(super) fn move_length(&self, d: (i32, i32)) -> f64 {
        if d.0 != 0 && d.1 != 0 {
            SQRT_2 * self.lattice.side
        } else {
            self.lattice.side
        }
    }

    /// The time to turn from `from` to `to` radians in place.
    pub(super) fn turn_time(&self, from: f64, to: f64) -> f64 {
        angle_diff(to, from).abs() / self.turn_rate
    }

    /// The time to turn from the arrival heading of `s` to bin `k`: whole
    /// eighths of a turn from a bin (`on_bin`: `s` heads along its bin;
    /// [`turns`](Self::turns)), the exact angle from any other heading.
    fn turn_from(&self, s: &State, on_bin: bool, k: u8) -> f64 {
        if on_bin {
            self.turns[usize::from(k)][usize::from(s.heading)]
        } else {
            self.turn_time(s.theta, bin_angle(k))
        }
    }
}

impl SearchProblem for Problem<'_, '_, '_> {
    type State = State;
    type Key = u64;
    type Finish = ();

    /// The cell in the low bits (the hasher multiplies, so the low bits of
    /// a key pick its bucket), then the heading, then the interval.
    fn key(&self, s: &State) -> u64 {
        u64::from(self.lattice.key(s.cell)) | (u64::from(s.heading) << 32) | (u64::from(s.interval) << 36)
    }

    /// The larger of the straight-line and the static cost-to-go lower
    /// bounds on the distance to a goal cell, over the speed.
    fn heuristic(&self, s: &State) -> f64 {
        self.distance_bound(s.cell) / self.speed * TIE_BREAK
    }

    fn is_goal(&self, s: &State) -> bool {
        self.is_goal_cell(s.cell)
            && match self.goal_hold {
                None => s.end == f64::INFINITY,
                Some(hold) => {
                    s.end == f64::INFINITY || s.end >= (s.t + self.finish_time(s) + hold).min(self.horizon_end)
                }
            }
    }

    fn expand(&mut self, node: &Node<State>, out: &mut Successors<'_, Self>) {
        let s = *node.state();
        if s.heading == FREE_HEADING {
            self.expand_start(&s, out);
            return;
        }
        let on_bin = s.heading < BINS && s.theta == bin_angle(s.heading);
        // Half a move along an axis and along a diagonal, in time (the odd
        // bins are the diagonals).
        let halves = [
            0.5 * self.move_length(DIRS[0]) / self.speed,
            0.5 * self.move_length(DIRS[1]) / self.speed,
        ];
        // The neighbours in each direction that are free ([`DIRS`]: the
        // even bins are the axes, the diagonal `k` has the axes `k - 1`
        // and `k + 1` beside it, as [`Lattice::step`] tests them).
        let mut free = [false; BINS as usize];
        for (free, (dx, dy)) in free.iter_mut().zip(DIRS) {
            *free = self.lattice.is_free((s.cell.0 + dx, s.cell.1 + dy));
        }
        for k in 0..BINS {
            // Turn in place to bin `k` (the shorter way), then drive ahead:
            // the robot is in this cell for the first half of the move and
            // in the next for its second, so this interval must last until
            // the midpoint and one of the next cell's from the midpoint to
            // arrival. It waits in this cell, after the turn, as long as the
            // next cell needs.
            let (i, d) = (usize::from(k), DIRS[usize::from(k)]);
            if !(free[i] && (k % 2 == 0 || (free[(i + 7) % 8] && free[(i + 1) % 8]))) {
                continue;
            }
            let next = (s.cell.0 + d.0, s.cell.1 + d.1);
            let turned = s.t + self.turn_from(&s, on_bin, k);
            let half = halves[usize::from(k % 2)];
            let now = turned + half;
            if now > s.end {
                continue;
            }
            let key = self.lattice.key(next);
            let (intervals, base) = self.cache.of(next, key);
            for (j, iv) in intervals.iter().enumerate().take(MAX_INTERVALS) {
                let mid = now.max(iv.start);
                if mid > s.end {
                    break;
                }
                let arrive = mid + half;
                if arrive > iv.end || dominated(self.best.row(base + j), &self.turns[usize::from(k)], k, arrive) {
                    continue;
                }
                // Exactly the end of the turn when it does not wait.
                let depart = if mid == now { turned } else { mid - half };
                out.push(
                    State::arrival(next, k, (j, iv), arrive, (turned, depart), bin_angle(k)),
                    arrive - s.t,
                );
            }
        }
    }
}

/// The turn times between heading bins, `[k][h]` from `h` to `k`: whole
/// eighths of a turn of `eighth` seconds each, the shorter way.
pub(super) fn turn_table(eighth: f64) -> [[f64; BINS as usize]; BINS as usize] {
    let mut table = [[0.0; BINS as usize]; BINS as usize];
    for (k, row) in (0u8..).zip(table.iter_mut()) {
        for (h, turn) in (0u8..).zip(row.iter_mut()) {
            let bins = (k + BINS - h) % BINS;
            *turn = f64::from(bins.min(BINS - bins)) * eighth;
        }
    }
    table
}

/// Whether arriving in a safe interval with heading `k` at `t` is no better
/// than an arrival found before in it with some heading `h` at `best[h]`,
/// from which turning to `k` (taking `turn[h]`, row `k` of [`turn_table`])
/// by `best[h] + turn[h] <= t` does as well (and turning on to any other
/// heading no later, turns obeying the triangle inequality); records the arrival otherwise. Such states are
/// pruned: every successor of theirs is one of the other's, no later.
fn dominated(best: &mut [f64; BINS as usize], turn: &[f64; BINS as usize], k: u8, t: f64) -> bool {
    let mut any = false;
    for (&at, &turn) in best.iter().zip(turn) {
        any |= at + turn <= t;
    }
    if !any {
        best[usize::from(k)] = t;
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrivals_start_infinite_and_keep_a_row_per_interval() {
        let mut arrivals = Arrivals::default();
        assert!(arrivals.row(7).iter().all(|t| *t == f64::INFINITY));
        arrivals.row(7)[3] = 1.5;
        arrivals.row(2)[3] = 2.5;
        assert_eq!((arrivals.row(7)[3], arrivals.row(2)[3]), (1.5, 2.5));
        assert!(arrivals.row(0).iter().all(|t| *t == f64::INFINITY));
        // Rows only for the three intervals reached, slots for all eight.
        assert_eq!((arrivals.rows.len(), arrivals.slots.len()), (3, 8));
    }

    #[test]
    fn the_turn_table_turns_the_shorter_way() {
        let eighth = FRAC_PI_4 / 1.3;
        let table = turn_table(eighth);
        for k in 0..BINS {
            for h in 0..BINS {
                // The angle between the bins' headings, in eighths.
                let eighths = (angle_diff(bin_angle(k), bin_angle(h)).abs() / FRAC_PI_4).round();
                assert_eq!(table[usize::from(k)][usize::from(h)], eighths * eighth, "{h} to {k}");
                assert_eq!(
                    table[usize::from(k)][usize::from(h)],
                    table[usize::from(h)][usize::from(k)]
                );
            }
        }
    }
}
