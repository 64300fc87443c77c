//! The exact static check of a polygon footprint: whether an occupied cell
//! centre lies inside it, found row by row with word-wide bit tests.
//!
//! In cell units relative to the centre of the pose's cell, a cell `(di,
//! dj)` is inside the grown edge `(n, offset)` rotated by `theta` when
//! `nw.x * res * di + nw.y * res * dj <= offset + tol` (`nw` the rotated
//! normal). For a fixed row `dj` each edge bounds `di` from above or below
//! (or the whole row, for an edge parallel to the rows), and the disc gate
//! `di^2 + dj^2 <= kmax` bounds it on both sides: the cells left form one
//! interval, whose bits are tested together.

use super::Edge;
use crate::distance::{DistanceField, TOUCH_TOLERANCE};
use crate::grid::OccupancyGrid;

/// The largest squared cell distance `k` (an integer, cell units) with
/// `DistanceField::touches(sqrt(k) * resolution, radius)`: the gate of the
/// exact check, which the distance field's fast accept agrees with. Capped
/// at `cap` (every cell of the map is within a gate that large).
pub(crate) fn gate(radius: f64, resolution: f64, cap: u64) -> u64 {
    let r = radius * (1.0 + TOUCH_TOLERANCE) / resolution;
    let rf = r * r;
    if rf.is_nan() || rf >= cap as f64 {
        return cap;
    }
    let touches = |k: u64| DistanceField::touches((k as f64).sqrt() * resolution, radius);
    let mut k = rf as u64;
    while k < cap && touches(k + 1) {
        k += 1;
    }
    while k > 0 && !touches(k) {
        k -= 1;
    }
    k
}

/// The largest `m >= 0` with `m * m <= n`.
#[inline]
fn isqrt(n: u64) -> u64 {
    let mut m = (n as f64).sqrt() as u64;
    while m * m > n {
        m -= 1;
    }
    while (m + 1) * (m + 1) <= n {
        m += 1;
    }
    m
}

/// One edge's bound on `di` for row `dj`: `di <= a - b * dj` (upper),
/// `di >= a - b * dj` (lower), or `a - b * dj >= 0` for the whole row.
#[derive(Debug, Clone, Copy, Default)]
struct Bound {
    kind: i8,
    a: f64,
    b: f64,
}

/// Whether the polygon with `edges` (robot frame, `radius` its
/// circumscribed radius), rotated by `theta` with its reference point at
/// the centre of cell `(ix, iy)`, contains the centre of an occupied cell
/// of `grid` within the gate of `radius`. Cells outside the map are not
/// obstacles.
pub(crate) fn polygon_hits_cells(
    edges: &[Edge],
    radius: f64,
    grid: &OccupancyGrid,
    ix: usize,
    iy: usize,
    theta: f64,
) -> bool {
    let res = grid.resolution();
    let tol = TOUCH_TOLERANCE * radius;
    let (s, c) = theta.sin_cos();
    let bound = |e: &Edge| {
        let (nx, ny) = (c * e.nx - s * e.ny, s * e.nx + c * e.ny);
        let (a, b0, bj) = (nx * res, e.offset + tol, ny * res);
        if a == 0.0 {
            Bound { kind: 0, a: b0, b: bj }
        } else {
            Bound {
                kind: if a > 0.0 { 1 } else { -1 },
                a: b0 / a,
                b: bj / a,
            }
        }
    };
    let mut small = [Bound::default(); 8];
    if edges.len() <= small.len() {
        for (slot, e) in small.iter_mut().zip(edges) {
            *slot = bound(e);
        }
        scan(&small[..edges.len()], radius, grid, ix, iy)
    } else {
        let bounds: Vec<Bound> = edges.iter().map(bound).collect();
        scan(&bounds, radius, grid, ix, iy)
    }
}

#[inline]
fn scan(bounds: &[Bound], radius: f64, grid: &OccupancyGrid, ix: usize, iy: usize) -> bool {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let cap = (w * w + h * h) as u64;
    let kmax = gate(radius, grid.resolution(), cap);
    let rows = isqrt(kmax) as i64;
    let (ix, iy) = (ix as i64, iy as i64);
    let (j0, j1) = ((iy - rows).max(0), (iy + rows).min(h - 1));
    'rows: for j in j0..=j1 {
        let dj = j - iy;
        let m = isqrt(kmax - (dj * dj) as u64) as f64;
        let (mut lo, mut hi) = (-m, m);
        let djf = dj as f64;
        for bd in bounds {
            let v = bd.a - bd.b * djf;
            match bd.kind {
                1 => hi = hi.min(v.floor()),
                -1 => lo = lo.max(v.ceil()),
                _ => {
                    if v < 0.0 {
                        continue 'rows;
                    }
                }
            }
        }
        if lo > hi {
            continue;
        }
        // Integral and within [-m, m], so the casts are exact.
        let x0 = (ix + lo as i64).max(0);
        let x1 = (ix + hi as i64).min(w - 1);
        if x0 <= x1 && grid.any_occupied_in_row(j as usize, x0 as usize, x1 as usize) {
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gate_and_isqrt_are_exact() {
        for n in 0..2000u64 {
            let m = isqrt(n);
            assert!(m * m <= n && (m + 1) * (m + 1) > n);
        }
        // 6 cells of 0.05 m touch 0.3 m (stored 0.30000000000000004).
        assert_eq!(gate(0.3, 0.05, u64::MAX), 36);
        assert_eq!(gate(0.29, 0.05, u64::MAX), 33);
        assert_eq!(gate(0.0, 0.05, u64::MAX), 0);
        assert_eq!(gate(1e300, 0.05, 50), 50);
        for k in 0..=36u64 {
            assert!(DistanceField::touches((k as f64).sqrt() * 0.05, 0.3));
        }
        assert!(!DistanceField::touches(37f64.sqrt() * 0.05, 0.3));
    }
}
