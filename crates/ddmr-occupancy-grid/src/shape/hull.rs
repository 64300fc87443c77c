//! The planar convex hull behind [`super::ObstacleShape::convex_polygon`],
//! on points already scaled to about unit size.

use crate::Point;

/// Twice the signed area of the triangle `o, a, b` (positive when
/// counter-clockwise).
fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// The convex hull of `points`, counter-clockwise, without collinear
/// vertices (Andrew's monotone chain), after merging vertices closer than
/// 1e-9 to their predecessor. Fewer than three points back means the points
/// span no area. The points must be finite.
pub(super) fn convex_hull(mut points: Vec<Point>) -> Vec<Point> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(2 * points.len());
    let add = |hull: &mut Vec<Point>, p: Point, floor: usize| {
        while hull.len() >= floor && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    };
    // Lower chain left to right, then upper chain right to left.
    for &p in &points {
        add(&mut hull, p, 2);
    }
    let floor = hull.len() + 1;
    for &p in points.iter().rev().skip(1) {
        add(&mut hull, p, floor);
    }
    hull.pop(); // the first point, repeated at the end
    // Merge near-coincident neighbours, which parry cannot give edge normals.
    let mut merged: Vec<Point> = Vec::with_capacity(hull.len());
    for p in hull {
        if merged.last().is_none_or(|&q: &Point| (p - q).norm() > 1e-9) {
            merged.push(p);
        }
    }
    while merged.len() > 1 && (merged[0] - merged[merged.len() - 1]).norm() <= 1e-9 {
        merged.pop();
    }
    merged
}

/// Twice the (signed, counter-clockwise positive) area of a polygon.
pub(super) fn area2(poly: &[Point]) -> f64 {
    (0..poly.len())
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            a.x * b.y - b.x * a.y
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_drops_interior_duplicate_and_collinear_points() {
        let pts = vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.5, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
            Point::new(0.5, 0.5),
            Point::new(0.0, 0.0),
        ];
        let h = convex_hull(pts);
        assert_eq!(
            h,
            vec![
                Point::new(0.0, 0.0),
                Point::new(1.0, 0.0),
                Point::new(1.0, 1.0),
                Point::new(0.0, 1.0)
            ]
        );
        assert_eq!(area2(&h), 2.0);
        assert!(convex_hull(vec![Point::new(0.1, 0.2); 5]).len() < 3);
        // Every vertex of a heptagon, none of the interior points.
        let mut pts: Vec<Point> = (0..7)
            .map(|i| {
                let a = core::f64::consts::TAU * f64::from(i) / 7.0;
                Point::new(0.9 * libm::cos(a), 0.9 * libm::sin(a))
            })
            .collect();
        pts.extend([Point::new(0.1, 0.3), Point::origin(), Point::new(-0.2, -0.4)]);
        let h = convex_hull(pts.clone());
        assert_eq!(h.len(), 7);
        assert!(pts[..7].iter().all(|p| h.contains(p)));
        assert!(
            h.iter()
                .enumerate()
                .all(|(i, &b)| cross(h[(i + h.len() - 1) % h.len()], b, h[(i + 1) % h.len()]) > 0.0)
        );
        assert!(convex_hull(vec![Point::new(0.0, 0.0), Point::new(0.5, 0.5), Point::new(1.0, 1.0)]).len() < 3);
    }
}
