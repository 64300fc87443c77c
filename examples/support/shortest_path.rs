//! The shortest possible path length on a map, to judge planners' lengths
//! by (shared by `examples/real_maps.rs` and `benches/nav2_planners.rs`;
//! included with `#[path]`).
//!
//! Every planner of the workspace accepts a position when the robot disc
//! there clears the static map at cell level: when its cell is free in the
//! world's inflated grid ([`World::is_free_static`]). The set of such
//! positions is a union of grid squares, and the shortest path through its
//! closure is exact to compute: it is a polygonal line that bends only at
//! convex corners of the blocked region (grid points with exactly one
//! blocked cell among their four, or two diagonal ones), so it is the
//! shortest path in the visibility graph of those corners plus the start and
//! the goal. No path a planner returns can be shorter (up to corners its
//! sampled collision checks may clip by less than their spacing).
//!
//! The search is A* over the corners inside the ellipse `|x - start| + |x -
//! goal| <= upper bound` (any known path's length), with straight-line
//! distance as the heuristic, and only edges tangent to the blocked region
//! at their corner ends (a shortest path never turns anywhere else).

use ddmr_occupancy_grid::{Point, World};

/// A corner of the blocked region: grid point `(x, y)` (in cells) and the
/// quadrant `(qx, qy)` of a blocked cell beside it. A shortest path only
/// leaves it along directions `w` with `(w.x qx) (w.y qy) <= 0`: tangent to
/// the blocked cell, not into it or straight past its far side.
#[derive(Clone, Copy)]
struct Corner {
    x: f64,
    y: f64,
    qx: f64,
    qy: f64,
}

/// The blocked region of a world's inflated grid and its corners.
pub struct Corners<'w> {
    world: &'w World,
    width: i64,
    height: i64,
    corners: Vec<Corner>,
}

impl<'w> Corners<'w> {
    /// Every corner of `world`'s inflated grid (one pass over the grid).
    pub fn new(world: &'w World) -> Self {
        let g = world.inflated_grid();
        let (width, height) = (g.width() as i64, g.height() as i64);
        let blocked =
            |x: i64, y: i64| x < 0 || y < 0 || x >= width || y >= height || g.is_occupied_cell(x as usize, y as usize);
        let mut corners = Vec::new();
        for y in 0..=height {
            for x in 0..=width {
                // The cells around grid point (x, y), by quadrant.
                let q = [
                    (blocked(x, y), 1.0, 1.0),
                    (blocked(x - 1, y), -1.0, 1.0),
                    (blocked(x - 1, y - 1), -1.0, -1.0),
                    (blocked(x, y - 1), 1.0, -1.0),
                ];
                let n = q.iter().filter(|c| c.0).count();
                let diagonal = n == 2 && q[0].0 == q[2].0;
                if n == 1 || diagonal {
                    let &(_, qx, qy) = q.iter().find(|c| c.0).expect("one is blocked");
                    corners.push(Corner {
                        x: x as f64,
                        y: y as f64,
                        qx,
                        qy,
                    });
                }
            }
        }
        Self {
            world,
            width,
            height,
            corners,
        }
    }

    /// Number of corners.
    pub fn len(&self) -> usize {
        self.corners.len()
    }

    fn blocked(&self, x: i64, y: i64) -> bool {
        x < 0
            || y < 0
            || x >= self.width
            || y >= self.height
            || self.world.inflated_grid().is_occupied_cell(x as usize, y as usize)
    }

    /// Whether the closed segment from `p` to `q` (in cells) lies in the
    /// closure of the free cells: the open pieces between successive grid
    /// line crossings each lie in one free cell, or on a grid line beside
    /// a free cell (pieces shorter than 1e-9 cells are skipped).
    fn visible(&self, p: [f64; 2], q: [f64; 2]) -> bool {
        let d = [q[0] - p[0], q[1] - p[1]];
        let len = d[0].abs().max(d[1].abs());
        if len == 0.0 {
            return true;
        }
        let crossings = |a: f64, b: f64| -> Box<dyn Iterator<Item = f64>> {
            let da = b - a;
            if da > 0.0 {
                Box::new((a.floor() as i64 + 1..=b.ceil() as i64 - 1).map(move |k| (k as f64 - a) / da))
            } else if da < 0.0 {
                Box::new(
                    (b.floor() as i64 + 1..=a.ceil() as i64 - 1)
                        .rev()
                        .map(move |k| (k as f64 - a) / da),
                )
            } else {
                Box::new(std::iter::empty())
            }
        };
        let mut xs = crossings(p[0], q[0]).peekable();
        let mut ys = crossings(p[1], q[1]).peekable();
        let on_x_line = d[0] == 0.0 && p[0].fract() == 0.0;
        let on_y_line = d[1] == 0.0 && p[1].fract() == 0.0;
        let mut t0 = 0.0;
        loop {
            let t1 = match (xs.peek(), ys.peek()) {
                (Some(&a), Some(&b)) if a <= b => xs.next().unwrap_or(1.0),
                (Some(_), Some(_)) | (None, Some(_)) => ys.next().unwrap_or(1.0),
                (Some(_), None) => xs.next().unwrap_or(1.0),
                (None, None) => 1.0,
            };
            if (t1 - t0) * len > 1e-9 {
                let t = 0.5 * (t0 + t1);
                let m = [p[0] + d[0] * t, p[1] + d[1] * t];
                let (cx, cy) = (m[0].floor() as i64, m[1].floor() as i64);
                let free = if on_x_line {
                    !self.blocked(cx - 1, cy) || !self.blocked(cx, cy)
                } else if on_y_line {
                    !self.blocked(cx, cy - 1) || !self.blocked(cx, cy)
                } else {
                    !self.blocked(cx, cy)
                };
                if !free {
                    return false;
                }
            }
            if t1 >= 1.0 {
                return true;
            }
            t0 = t1;
        }
    }

    /// The length in metres of the shortest path from `start` to `goal`
    /// through the closure of the free cells, searching only what a path
    /// of length `upper_bound` (metres) leaves possible; `None` if there is
    /// none that short.
    pub fn shortest(&self, start: Point, goal: Point, upper_bound: f64) -> Option<f64> {
        let g = self.world.inflated_grid();
        let (res, o) = (g.resolution(), g.origin());
        let cell = |p: Point| [(p.x - o.x) / res, (p.y - o.y) / res];
        let (s, t) = (cell(start), cell(goal));
        let dist = |a: [f64; 2], b: [f64; 2]| libm::hypot(a[0] - b[0], a[1] - b[1]);
        let bound = upper_bound / res * (1.0 + 1e-9) + 1e-9;
        // Vertex 0 is the start, 1 the goal; then the corners in the ellipse.
        let mut pts = vec![s, t];
        let mut quadrant = vec![None, None];
        for c in &self.corners {
            let v = [c.x, c.y];
            if dist(v, s) + dist(v, t) <= bound {
                pts.push(v);
                quadrant.push(Some((c.qx, c.qy)));
            }
        }
        let tangent = |i: usize, w: [f64; 2]| quadrant[i].is_none_or(|(qx, qy)| (w[0] * qx) * (w[1] * qy) <= 0.0);
        let n = pts.len();
        let mut best = vec![f64::INFINITY; n];
        let mut closed = vec![false; n];
        best[0] = 0.0;
        let mut open = std::collections::BinaryHeap::new();
        open.push((std::cmp::Reverse(Ordered(dist(s, t))), 0usize));
        while let Some((_, u)) = open.pop() {
            if closed[u] {
                continue;
            }
            closed[u] = true;
            if u == 1 {
                return Some(best[1] * res);
            }
            let pu = pts[u];
            for v in 1..n {
                if closed[v] {
                    continue;
                }
                let pv = pts[v];
                let c = best[u] + dist(pu, pv);
                if c >= best[v] || c + dist(pv, t) > bound {
                    continue;
                }
                let w = [pv[0] - pu[0], pv[1] - pu[1]];
                if !tangent(u, w) || !tangent(v, [-w[0], -w[1]]) || !self.visible(pu, pv) {
                    continue;
                }
                best[v] = c;
                open.push((std::cmp::Reverse(Ordered(c + dist(pv, t))), v));
            }
        }
        None
    }
}

/// An `f64` ordered by `total_cmp`, for the open list.
#[derive(PartialEq)]
struct Ordered(f64);

impl Eq for Ordered {}

impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}
