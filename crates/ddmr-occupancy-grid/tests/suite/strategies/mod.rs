//! Shared proptest strategies and brute-force oracles for the occupancy-grid tests.
#![allow(dead_code)]

use ddmr_occupancy_grid::{LinearMotion, MotionPolicy, ObstacleShape, OccupancyGrid, Point};
use proptest::prelude::*;

/// A random small grid: 1 to 24 cells a side, 0.05 to 2 m cells, origin in
/// a 20 m box, occupancy density 1 % to 50 %.
pub fn small_grid() -> impl Strategy<Value = OccupancyGrid> {
    (
        1usize..24,
        1usize..24,
        0.05f64..2.0,
        -10.0f64..10.0,
        -10.0f64..10.0,
        0.01f64..0.5,
    )
        .prop_flat_map(|(w, h, res, ox, oy, density)| {
            (
                Just((w, h, res, ox, oy)),
                proptest::collection::vec(proptest::bool::weighted(density), w * h),
            )
        })
        .prop_map(|((w, h, res, ox, oy), cells)| {
            OccupancyGrid::from_cells(w, h, res, Point::new(ox, oy), &cells).expect("valid geometry")
        })
}

/// A pair of fractions of the map's extent; values outside [0, 1) fall
/// outside the map.
pub fn fraction_pair(lo: f64, hi: f64) -> impl Strategy<Value = (f64, f64)> {
    (lo..hi, lo..hi)
}

/// The world point at fractions `(u, v)` of the grid's extent.
pub fn at(grid: &OccupancyGrid, (u, v): (f64, f64)) -> Point {
    let (lo, hi) = grid.bounds();
    Point::new(lo.x + u * (hi.x - lo.x), lo.y + v * (hi.y - lo.y))
}

/// Brute force: distance in metres from cell (ix, iy)'s centre to the
/// nearest occupied cell centre (infinite if none).
pub fn brute_distance(grid: &OccupancyGrid, ix: usize, iy: usize) -> f64 {
    let mut best = f64::INFINITY;
    for jy in 0..grid.height() {
        for jx in 0..grid.width() {
            if grid.is_occupied_cell(jx, jy) {
                let dx = jx as f64 - ix as f64;
                let dy = jy as f64 - iy as f64;
                best = best.min((dx * dx + dy * dy).sqrt() * grid.resolution());
            }
        }
    }
    best
}

/// Whether the closed segment from `a` to `b` meets the closed box
/// `[x0, x1] x [y0, y1]` (Liang-Barsky clipping).
pub fn segment_meets_box(a: (f64, f64), b: (f64, f64), x0: f64, x1: f64, y0: f64, y1: f64) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [(-dx, a.0 - x0), (dx, x1 - a.0), (-dy, a.1 - y0), (dy, y1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    t0 <= t1
}

/// Brute force: whether the segment (in grid coordinates) meets any
/// occupied cell, each cell's square grown by `margin` (negative shrinks).
pub fn segment_meets_occupied(grid: &OccupancyGrid, a: (f64, f64), b: (f64, f64), margin: f64) -> bool {
    for iy in 0..grid.height() {
        for ix in 0..grid.width() {
            if grid.is_occupied_cell(ix, iy) {
                let (x, y) = (ix as f64, iy as f64);
                if segment_meets_box(a, b, x - margin, x + 1.0 + margin, y - margin, y + 1.0 + margin) {
                    return true;
                }
            }
        }
    }
    false
}

/// A world point expressed in grid coordinates (cells, origin at 0).
pub fn grid_coords(grid: &OccupancyGrid, p: Point) -> (f64, f64) {
    (
        (p.x - grid.origin().x) / grid.resolution(),
        (p.y - grid.origin().y) / grid.resolution(),
    )
}

/// One of the three shape kinds, with sizes from 0.2 to 5 m.
#[derive(Debug, Clone)]
pub enum ShapeSpec {
    /// A disc of this radius.
    Disc(f64),
    /// A width x height rectangle.
    Rect(f64, f64),
    /// A regular polygon: sides, circumradius.
    Regular(usize, f64),
}

impl ShapeSpec {
    /// The same kind with every length multiplied by `k`.
    pub fn scaled(&self, k: f64) -> ShapeSpec {
        match *self {
            ShapeSpec::Disc(r) => ShapeSpec::Disc(r * k),
            ShapeSpec::Rect(w, h) => ShapeSpec::Rect(w * k, h * k),
            ShapeSpec::Regular(n, r) => ShapeSpec::Regular(n, r * k),
        }
    }

    /// The shape.
    pub fn build(&self) -> ObstacleShape {
        match *self {
            ShapeSpec::Disc(r) => ObstacleShape::disc(r),
            ShapeSpec::Rect(w, h) => ObstacleShape::rectangle(w, h),
            ShapeSpec::Regular(n, r) => ObstacleShape::regular_polygon(n, r),
        }
        .expect("valid sizes")
    }

    /// The shape's outline vertices in its own frame (None for a disc).
    pub fn vertices(&self) -> Option<Vec<Point>> {
        match *self {
            ShapeSpec::Disc(_) => None,
            ShapeSpec::Rect(w, h) => Some(vec![
                Point::new(-w / 2.0, -h / 2.0),
                Point::new(w / 2.0, -h / 2.0),
                Point::new(w / 2.0, h / 2.0),
                Point::new(-w / 2.0, h / 2.0),
            ]),
            ShapeSpec::Regular(n, r) => Some(
                (0..n)
                    .map(|i| {
                        let a = core::f64::consts::TAU * i as f64 / n as f64;
                        Point::new(r * libm::cos(a), r * libm::sin(a))
                    })
                    .collect(),
            ),
        }
    }

    /// Independent distance from `p` to the shape at `position`, rotated by
    /// `angle` (0 inside): closed form for the disc, minimum point-edge
    /// distance with a half-plane inside test for polygons.
    pub fn distance(&self, position: Point, angle: f64, p: Point) -> f64 {
        let (s, c) = libm::sincos(angle);
        let d = p - position;
        let local = Point::new(c * d.x + s * d.y, -s * d.x + c * d.y);
        match (self, self.vertices()) {
            (ShapeSpec::Disc(r), _) => (local.coords.norm() - r).max(0.0),
            (_, Some(v)) => {
                let n = v.len();
                let mut inside = true;
                let mut best = f64::INFINITY;
                for i in 0..n {
                    let (a, b) = (v[i], v[(i + 1) % n]);
                    let e = b - a;
                    let w = local - a;
                    if e.x * w.y - e.y * w.x < 0.0 {
                        inside = false;
                    }
                    let t = (w.dot(&e) / e.dot(&e)).clamp(0.0, 1.0);
                    best = best.min((w - e * t).norm());
                }
                if inside { 0.0 } else { best }
            }
            _ => unreachable!("polygons have vertices"),
        }
    }
}

/// A random shape spec.
pub fn shape_spec() -> impl Strategy<Value = ShapeSpec> {
    prop_oneof![
        (0.2f64..5.0).prop_map(ShapeSpec::Disc),
        (0.2f64..5.0, 0.2f64..5.0).prop_map(|(w, h)| ShapeSpec::Rect(w, h)),
        (3usize..8, 0.2f64..5.0).prop_map(|(n, r)| ShapeSpec::Regular(n, r)),
    ]
}

/// A motion policy.
pub fn policy() -> impl Strategy<Value = MotionPolicy> {
    prop_oneof![
        Just(MotionPolicy::StopAtTarget),
        Just(MotionPolicy::PingPong),
        Just(MotionPolicy::Loop)
    ]
}

/// A point in a 100 m box centred on the origin.
pub fn point() -> impl Strategy<Value = Point> {
    (-50.0f64..50.0, -50.0f64..50.0).prop_map(|(x, y)| Point::new(x, y))
}

/// A motion between two random points at 0.05 to 5 m/s with a random policy.
pub fn motion() -> impl Strategy<Value = LinearMotion> {
    (point(), point(), 0.05f64..5.0, policy())
        .prop_map(|(a, b, v, p)| LinearMotion::new(a, b, v).expect("finite").with_policy(p))
}
