//! The successors of the start state: the robot at its start pose,
//! anywhere in its start cell, drives straight to a neighbour's centre (a
//! replan from a pose between centres goes on from there, without going
//! back to the centre of its cell first), or to the centre of its own cell
//! (the stub state, from which the moves of every other state start).

use ddmr_occupancy_grid::Point;
use ddmr_search::Successors;

use super::intervals::Interval;
use super::search::{BINS, DIRS, Problem, STUB_HEADING, State, bin_angle};
use crate::cells::Coords;

/// Where the straight drive from `p` to the centre `c` of the neighbour at
/// offset `d` of `p`'s cell `a` crosses the lines between `a` and that
/// neighbour: the fractions of the drive at which it leaves `a` and enters
/// the neighbour, and the cell beside the step it passes through in
/// between (a diagonal drive that misses the shared corner).
fn crossings(p: Point, c: Point, d: (i32, i32), a_centre: Point, side: f64) -> (f64, f64, Option<(i32, i32)>) {
    let half = 0.5 * side;
    // The fraction at which the drive reaches the boundary line along one
    // axis: the line lies between p and c, so the fraction is in [0, 1].
    let along = |step: i32, from: f64, to: f64, centre: f64| -> Option<f64> {
        (step != 0).then(|| {
            let line = centre + f64::from(step) * half;
            let span = to - from;
            if span == 0.0 {
                0.0
            } else {
                ((line - from) / span).clamp(0.0, 1.0)
            }
        })
    };
    let ux = along(d.0, p.x, c.x, a_centre.x);
    let uy = along(d.1, p.y, c.y, a_centre.y);
    match (ux, uy) {
        (Some(ux), Some(uy)) if ux < uy => (ux, uy, Some((d.0, 0))),
        (Some(ux), Some(uy)) if uy < ux => (uy, ux, Some((0, d.1))),
        (Some(u), _) | (None, Some(u)) => (u, u, None),
        (None, None) => (0.0, 0.0, None),
    }
}

impl Problem<'_, '_, '_> {
    /// The moves from the start state `s` (at the start pose, `theta` its
    /// heading): for each neighbour, a turn in place to face its centre, a
    /// wait while the start cell stays safe, and a straight drive there,
    /// free when the start cell's interval lasts until the robot leaves the
    /// cell, the neighbour's holds from its entry to the arrival, and, for
    /// a diagonal drive that crosses a cell beside the step, one of that
    /// cell's intervals holds the crossing (otherwise the move is left out:
    /// the stub state still reaches the neighbour by the centre); and the
    /// drive to the centre of the start cell, the stub state.
    pub(super) fn expand_start(&mut self, s: &State, out: &mut Successors<'_, Self>) {
        let p = self.start;
        let a_centre = self.lattice.centre(s.cell);
        let side = self.lattice.side;
        let mut next_intervals: Vec<Interval> = Vec::new();
        for k in 0..BINS {
            let d = DIRS[usize::from(k)];
            let Some(next) = self.lattice.step(s.cell, d) else {
                continue;
            };
            let c = self.lattice.centre(next);
            let v = c - p;
            let length = v.norm();
            let theta = libm::atan2(v.y, v.x);
            let turned = s.t + self.turn_time(s.theta, theta);
            let travel = length / self.speed;
            let (leave, enter, beside) = crossings(p, c, d, a_centre, side);
            let (leave, enter) = (leave * travel, enter * travel);
            let beside: Option<Coords> = beside.map(|(dx, dy)| (s.cell.0 + dx, s.cell.1 + dy));
            let (intervals, base) = self.cache.of(next, self.lattice.key(next));
            next_intervals.clear();
            next_intervals.extend_from_slice(intervals);
            for (j, iv) in next_intervals.iter().enumerate() {
                let depart = turned.max(iv.start - enter);
                if depart + leave > s.end {
                    break;
                }
                let arrive = depart + travel;
                if arrive > iv.end {
                    continue;
                }
                if let Some(b) = beside {
                    let (side_intervals, _) = self.cache.of(b, self.lattice.key(b));
                    let (from, to) = (depart + leave, depart + enter);
                    if !side_intervals.iter().any(|x| x.start <= from && to <= x.end) {
                        continue;
                    }
                }
                // Not pruned by earlier arrivals (its heading is no bin's),
                // but it prunes later ones: it faces bin `k` by `at`.
                let at = arrive + self.turn_time(theta, bin_angle(k));
                let best = &mut self.best.row(base + j)[usize::from(k)];
                *best = best.min(at);
                out.push(
                    State::arrival(next, k, (j, iv), arrive, (turned, depart), theta),
                    arrive - s.t,
                );
            }
        }
        let v = a_centre - p;
        let length = v.norm();
        if length > 0.0 {
            let theta = libm::atan2(v.y, v.x);
            let turned = s.t + self.turn_time(s.theta, theta);
            let arrive = turned + length / self.speed;
            if arrive <= s.end {
                out.push(
                    State {
                        heading: STUB_HEADING,
                        t: arrive,
                        turned,
                        depart: turned,
                        theta,
                        ..*s
                    },
                    arrive - s.t,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_axis_drive_crosses_one_line_and_a_diagonal_one_may_cross_a_cell_beside() {
        let a = Point::new(0.5, 0.5);
        // From the centre: at the half, for axis and diagonal drives alike.
        assert_eq!(crossings(a, Point::new(1.5, 0.5), (1, 0), a, 1.0), (0.5, 0.5, None));
        assert_eq!(crossings(a, Point::new(1.5, 1.5), (1, 1), a, 1.0), (0.5, 0.5, None));
        // From (0.9, 0.1) to (1.5, 1.5): x = 1 at 1/6 (y = 1/3), y = 1 at
        // 9/14 (x = 1.286): through the cell at (+1, 0).
        let (leave, enter, beside) = crossings(Point::new(0.9, 0.1), Point::new(1.5, 1.5), (1, 1), a, 1.0);
        assert!((leave - 1.0 / 6.0).abs() < 1e-12 && (enter - 9.0 / 14.0).abs() < 1e-12);
        assert_eq!(beside, Some((1, 0)));
        // From (0.1, 0.9) the same drive crosses y = 1 first: the cell at (0, +1).
        let (_, _, beside) = crossings(Point::new(0.1, 0.9), Point::new(1.5, 1.5), (1, 1), a, 1.0);
        assert_eq!(beside, Some((0, 1)));
        // An axis drive from off the centre line still crosses at x = 1 only.
        let (leave, enter, beside) = crossings(Point::new(0.2, 0.9), Point::new(-0.5, 0.5), (-1, 0), a, 1.0);
        assert!((leave - 0.2 / 0.7).abs() < 1e-12 && leave == enter && beside.is_none());
    }
}
