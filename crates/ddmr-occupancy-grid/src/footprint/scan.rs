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

/// `floor(v)` clamped to `[-m - 1, m + 1]` (NaN gives `m + 1`: no bound),
/// by a truncating cast rather than `f64::floor`, which baseline x86-64
/// (no SSE4.1 `roundsd`) runs as a library call.
#[inline]
fn floor_within(v: f64, m: i64) -> i64 {
    let lim = (m + 1) as f64;
    if v.is_nan() || v >= lim {
        return m + 1;
    }
    if v <= -lim {
        return -m - 1;
    }
    let t = v as i64;
    if (t as f64) > v { t - 1 } else { t }
}

/// One edge's bound on `di` for row `dj`: `di <= a - b * dj` (upper),
/// `di >= a - b * dj` (lower), or `a - b * dj >= 0` for the whole row (an
/// edge parallel to the rows).
#[derive(Debug, Clone, Copy, Default)]
struct Bound {
    a: f64,
    b: f64,
}

/// The bounds of a polygon's edges for one pose, grouped by kind: upper
/// bounds first, then lower bounds, then whole-row conditions.
struct Bounds<'a> {
    all: &'a [Bound],
    uppers: usize,
    lowers: usize,
}

/// Whether the polygon with `edges` (robot frame, `radius` its
/// circumscribed radius), rotated by `theta` with its reference point at
/// the centre of cell `(ix, iy)`, contains the centre of an occupied cell
/// of `grid` within the gate of `radius`. Cells outside the map are not
/// obstacles. No edges: the gate's disc alone.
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
    let (s, c) = if edges.is_empty() {
        (0.0, 1.0)
    } else {
        libm::sincos(theta)
    };
    // (kind, bound): 0 upper, 1 lower, 2 whole row.
    let bound = |e: &Edge| {
        let (nx, ny) = (c * e.nx - s * e.ny, s * e.nx + c * e.ny);
        let (a, b0, bj) = (nx * res, e.offset + tol, ny * res);
        if a > 0.0 {
            (0, Bound { a: b0 / a, b: bj / a })
        } else if a < 0.0 {
            (1, Bound { a: b0 / a, b: bj / a })
        } else {
            (2, Bound { a: b0, b: bj })
        }
    };
    let mut small = [Bound::default(); 8];
    let mut heap = Vec::new();
    let slots: &mut [Bound] = if edges.len() <= small.len() {
        &mut small[..edges.len()]
    } else {
        heap.resize(edges.len(), Bound::default());
        &mut heap
    };
    let (mut front, mut back) = (0, edges.len());
    let mut rows = Vec::new();
    let mut lowers = 0;
    for e in edges {
        match bound(e) {
            (0, b) => {
                slots[front] = b;
                front += 1;
            }
            (1, b) => {
                back -= 1;
                slots[back] = b;
                lowers += 1;
            }
            (_, b) => rows.push(b),
        }
    }
    // Uppers at the front, lowers at the back; whole-row bounds (rare) in between.
    for (i, b) in rows.into_iter().enumerate() {
        slots[front + i] = b;
    }
    slots[front..].rotate_right(lowers);
    let bounds = Bounds {
        all: slots,
        uppers: front,
        lowers,
    };
    scan(&bounds, radius, grid, ix, iy)
}

#[inline]
fn scan(bounds: &Bounds<'_>, radius: f64, grid: &OccupancyGrid, ix: usize, iy: usize) -> bool {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let cap = (w * w + h * h) as u64;
    let kmax = gate(radius, grid.resolution(), cap);
    let rows = isqrt(kmax) as i64;
    let (ix, iy) = (ix as i64, iy as i64);
    let (j0, j1) = ((iy - rows).max(0), (iy + rows).min(h - 1));
    let uppers = &bounds.all[..bounds.uppers];
    let lowers = &bounds.all[bounds.uppers..bounds.uppers + bounds.lowers];
    let whole = &bounds.all[bounds.uppers + bounds.lowers..];
    // The gate's half-width in row dj, isqrt(kmax - dj^2), kept up to date
    // incrementally (it rises to the centre row, then falls).
    let kmax = kmax as i64;
    let mut m = isqrt((kmax - (j0 - iy) * (j0 - iy)) as u64) as i64;
    'rows: for j in j0..=j1 {
        let dj = j - iy;
        let rem = kmax - dj * dj;
        while (m + 1) * (m + 1) <= rem {
            m += 1;
        }
        while m * m > rem {
            m -= 1;
        }
        let djf = dj as f64;
        for bd in whole {
            if bd.a - bd.b * djf < 0.0 {
                continue 'rows;
            }
        }
        let mut hi = m;
        for bd in uppers {
            hi = hi.min(floor_within(bd.a - bd.b * djf, m));
        }
        let mut lo = -m;
        for bd in lowers {
            lo = lo.max(-floor_within(bd.b * djf - bd.a, m));
        }
        if lo > hi {
            continue;
        }
        let x0 = (ix + lo).max(0);
        let x1 = (ix + hi).min(w - 1);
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
        for v in [
            -3.5,
            -3.0,
            -0.5,
            -0.0,
            0.0,
            0.2,
            2.0,
            2.7,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(floor_within(v, 4), (v.floor().clamp(-5.0, 5.0)) as i64, "{v}");
        }
        assert_eq!(floor_within(f64::NAN, 4), 5);
    }
}
