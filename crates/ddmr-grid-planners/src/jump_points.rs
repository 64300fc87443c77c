//! Jump-point search (Harabor and Grastien, "Online Graph Pruning for
//! Pathfinding on Grid Maps", AAAI 2011) for [`GridAStar`](crate::GridAStar)
//! on a static map without costs: the same 8-connected graph without corner
//! cutting, the same shortest lengths, far fewer nodes.
//!
//! On a grid of uniform step costs many shortest paths are the same moves in
//! another order. Jump-point search keeps one order: a node reached along a
//! direction expands only its *natural* successors (straight on; for a
//! diagonal also its two axis parts) and the *forced* ones an obstacle makes
//! necessary, and instead of stopping at the next cell it slides along the
//! direction until a cell where the order must change (a jump point): the
//! goal cell, a cell of a straight run with a forced neighbour, or a cell of
//! a diagonal run from which a straight slide meets a jump point. Only jump
//! points enter the open list.
//!
//! Without corner cutting (a diagonal step needs both cells beside it free)
//! the rules are those of the variant that forbids it: a diagonal run has no
//! forced neighbours (the cells beside each step are free), and a straight
//! run along `(dx, 0)` stops at a cell whose side cell `(0, ±1)` is free
//! where the side cell of the previous cell was blocked (the end of a wall
//! beside the run); such a jump point expands straight on, both sides and
//! both forward diagonals.

use crate::cells::{Cell, CellSpace, Coords, NEIGHBOURS};
use crate::free_bits::FreeBits;
use ddmr_search::{Node, SearchProblem, Successors};
use std::f64::consts::SQRT_2;

/// A jump point reached at path length `s` from the start cell's centre,
/// with the direction of the run that reached it (`(0, 0)` for the start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Jump {
    pub(super) cell: Coords,
    pub(super) s: f64,
    dir: (i32, i32),
}

impl Jump {
    /// The start cell, reached along no direction.
    pub(super) fn start(cell: Coords) -> Self {
        Self {
            cell,
            s: 0.0,
            dir: (0, 0),
        }
    }
}

/// The jump-point search from the start cell to the goal cell (the goal
/// cell's expansion ends it, see [`SearchProblem::is_goal`]).
pub(super) struct JumpPoints<'s, 'a, 'w> {
    pub(super) space: &'s CellSpace<'a, 'w>,
    /// The free cells as bit lines, for the straight slides.
    pub(super) bits: FreeBits,
}

impl JumpPoints<'_, '_, '_> {
    /// The successor directions of a node reached along `dir`: all eight at
    /// the start; for a diagonal its two axis parts and itself; for a
    /// straight run straight on, both sides and both forward diagonals
    /// (sides and diagonals only matter at a forced stop, and a straight
    /// run stops nowhere else but the goal).
    fn directions(dir: (i32, i32)) -> impl Iterator<Item = (i32, i32)> {
        let (dx, dy) = dir;
        let list: [(i32, i32); 8] = if dir == (0, 0) {
            NEIGHBOURS
        } else if dx != 0 && dy != 0 {
            [(dx, 0), (0, dy), (dx, dy), (0, 0), (0, 0), (0, 0), (0, 0), (0, 0)]
        } else if dx != 0 {
            [(dx, 0), (0, 1), (0, -1), (dx, 1), (dx, -1), (0, 0), (0, 0), (0, 0)]
        } else {
            [(0, dy), (1, 0), (-1, 0), (1, dy), (-1, dy), (0, 0), (0, 0), (0, 0)]
        };
        list.into_iter().filter(|&d| d != (0, 0))
    }

    /// The first jump point of the straight run from `c` along `d`, and the
    /// number of steps to it; `None` when the run ends at a blocked cell:
    /// the first cell that is the goal or has a free side cell whose
    /// counterpart beside the previous cell is blocked (word-wide, see
    /// [`FreeBits`]).
    fn slide_straight(&self, (x, y): Coords, (dx, dy): (i32, i32)) -> Option<(Coords, u32)> {
        let goal = self.space.goal_cell;
        // Cells of a validated request are inside the map: the casts are exact.
        let (ux, uy) = (x as usize, y as usize);
        if dx != 0 {
            let stop = self
                .bits
                .slide_row(uy, ux, dx > 0, (goal.1 == y).then_some(goal.0 as usize))?;
            Some(((stop as i32, y), stop.abs_diff(ux) as u32))
        } else {
            let stop = self
                .bits
                .slide_col(ux, uy, dy > 0, (goal.0 == x).then_some(goal.1 as usize))?;
            Some(((x, stop as i32), stop.abs_diff(uy) as u32))
        }
    }

    /// The first jump point of the run from `c` along `d` (straight or
    /// diagonal) and the number of steps to it.
    fn jump(&self, c: Coords, d: (i32, i32)) -> Option<(Coords, u32)> {
        if d.0 == 0 || d.1 == 0 {
            return self.slide_straight(c, d);
        }
        let mut x = c;
        let mut k = 0;
        loop {
            x = self.space.step(x, d)?;
            k += 1;
            if x == self.space.goal_cell
                || self.slide_straight(x, (d.0, 0)).is_some()
                || self.slide_straight(x, (0, d.1)).is_some()
            {
                return Some((x, k));
            }
        }
    }
}

impl SearchProblem for JumpPoints<'_, '_, '_> {
    type State = Jump;
    type Key = Cell;
    type Finish = std::convert::Infallible;

    fn key(&self, j: &Jump) -> Cell {
        self.space.key(j.cell)
    }

    /// The octile distance to the goal cell, as grid A*'s (inflated by the
    /// same tie-breaking factor).
    #[inline]
    fn heuristic(&self, j: &Jump) -> f64 {
        self.space.octile_to_goal(j.cell)
    }

    fn is_goal(&self, j: &Jump) -> bool {
        j.cell == self.space.goal_cell
    }

    fn expand(&mut self, node: &Node<Jump>, out: &mut Successors<'_, Self>) {
        let Jump { cell, s, dir } = *node.state();
        let res = self.space.resolution();
        for d in Self::directions(dir) {
            let Some((n, k)) = self.jump(cell, d) else { continue };
            let unit = if d.0 != 0 && d.1 != 0 { SQRT_2 * res } else { res };
            let len = f64::from(k) * unit;
            if out.improves(&self.space.key(n), len) {
                out.push(
                    Jump {
                        cell: n,
                        s: s + len,
                        dir: d,
                    },
                    len,
                );
            }
        }
    }
}

/// The cells from jump point `a` to jump point `b` (a straight or diagonal
/// run), `a` excluded, `b` included, each with its path length from the
/// start cell's centre, `a` being reached at `s_a`.
pub(super) fn run_cells(a: Coords, s_a: f64, b: Coords, res: f64, out: &mut Vec<(Coords, f64)>) {
    let (dx, dy) = ((b.0 - a.0).signum(), (b.1 - a.1).signum());
    let unit = if dx != 0 && dy != 0 { SQRT_2 * res } else { res };
    let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs());
    for k in 1..=steps {
        out.push(((a.0 + k * dx, a.1 + k * dy), s_a + f64::from(k) * unit));
    }
}
