//! Obstacle shapes: discs, rectangles and convex polygons backed by
//! parry2d-f64, with exact point queries.

use parry2d_f64::math::{Pose, Rot2, Vector};
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape};

use ddmr_kinematics::validate::{Expected, ParamError};

use crate::Point;
use crate::error::{GridError, finite, positive};

mod hull;
#[cfg(feature = "serde")]
mod serde_impl;

/// The most sides [`ObstacleShape::regular_polygon`] accepts (more are
/// indistinguishable from a disc at any map resolution), and the most
/// vertices a disc's outline has.
pub const MAX_POLYGON_SIDES: usize = 4096;

/// A disc of `radius` as `segments` vertices (clamped to
/// `3..=MAX_POLYGON_SIDES`), counter-clockwise from angle 0: the outline of
/// a disc obstacle and of a disc footprint.
pub(crate) fn disc_outline(radius: f64, segments: usize) -> Vec<Point> {
    let n = segments.clamp(3, MAX_POLYGON_SIDES);
    // n <= 4096 converts exactly.
    #[allow(clippy::cast_precision_loss)]
    let step = core::f64::consts::TAU / n as f64;
    (0..n)
        .map(|i| {
            #[allow(clippy::cast_precision_loss)]
            let a = step * i as f64;
            Point::new(radius * libm::cos(a), radius * libm::sin(a))
        })
        .collect()
}

/// `value` if it is at most [`MAX_POLYGON_EXTENT`] (a disc's radius, a
/// rectangle's side): the scale beyond which parry's queries lose precision.
pub(crate) fn at_most_extent(name: &'static str, value: f64, hint: &'static str) -> Result<f64, ParamError> {
    if value <= MAX_POLYGON_EXTENT {
        Ok(value)
    } else {
        Err(ParamError::new(
            name,
            value,
            Expected::AtMost {
                max: MAX_POLYGON_EXTENT,
            },
            hint,
        ))
    }
}

/// The smallest extent (largest vertex distance from the reference point),
/// in metres, of a polygon [`ObstacleShape::convex_polygon`] accepts.
pub const MIN_POLYGON_EXTENT: f64 = 1e-100;

/// The thinnest polygon [`ObstacleShape::convex_polygon`] accepts: twice its
/// area must exceed this times its extent squared. A 100 m by 1 mm wall
/// centred on its reference point has about 8e-5; slivers near 1e-9 made
/// parry's point tests report the centroid outside.
pub const MIN_POLYGON_AREA_RATIO: f64 = 1e-6;

/// The largest extent, in metres, of a polygon
/// [`ObstacleShape::convex_polygon`] accepts.
pub const MAX_POLYGON_EXTENT: f64 = 1e100;

#[derive(Debug, Clone)]
enum Kind {
    Disc(Ball),
    Rectangle(Cuboid),
    Polygon(ConvexPolygon),
}

/// A rigid convex obstacle shape in its own frame.
///
/// The shape's reference point (its local origin) is what a
/// [`crate::MovingObstacle`] moves along its path, and the point about which
/// an orientation is applied. Distances are computed exactly with
/// parry2d-f64's point projection; [`ObstacleShape::bounding_radius`] is the
/// radius of the smallest circle about the reference point that contains the
/// shape, used for cheap rejection tests.
///
/// With the `serde` feature a shape serialises as
/// `{"Disc": {"radius": r}}`, `{"Rectangle": {"width": w, "height": h}}` or
/// `{"Polygon": {"vertices": [[x, y], ...]}}`, and deserialising runs the
/// matching constructor.
#[derive(Debug, Clone)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "serde_impl::ShapeRaw", into = "serde_impl::ShapeRaw")
)]
pub struct ObstacleShape {
    kind: Kind,
    bounding_radius: f64,
}

/// Converts a nalgebra point to parry's vector type.
#[inline]
pub(crate) fn to_vec(p: Point) -> Vector {
    Vector::new(p.x, p.y)
}

impl ObstacleShape {
    /// A disc of the given radius centred on the reference point.
    ///
    /// # Errors
    /// [`GridError::Param`] for a radius that is not positive and finite,
    /// or above [`MAX_POLYGON_EXTENT`].
    pub fn disc(radius: f64) -> Result<Self, GridError> {
        positive("radius", radius, "a disc obstacle needs a positive radius in metres")?;
        at_most_extent(
            "radius",
            radius,
            "a disc obstacle's radius is in metres at a physical scale",
        )?;
        Ok(Self {
            kind: Kind::Disc(Ball::new(radius)),
            bounding_radius: radius,
        })
    }

    /// An axis-aligned (in its own frame) rectangle of `width` x `height`
    /// metres centred on the reference point.
    ///
    /// # Errors
    /// [`GridError::Param`] for a side that is not positive and finite, or
    /// above [`MAX_POLYGON_EXTENT`].
    pub fn rectangle(width: f64, height: f64) -> Result<Self, GridError> {
        positive("width", width, "a rectangle obstacle needs a positive width in metres")?;
        positive(
            "height",
            height,
            "a rectangle obstacle needs a positive height in metres",
        )?;
        at_most_extent(
            "width",
            width,
            "a rectangle obstacle's width is in metres at a physical scale",
        )?;
        at_most_extent(
            "height",
            height,
            "a rectangle obstacle's height is in metres at a physical scale",
        )?;
        let half = Vector::new(0.5 * width, 0.5 * height);
        // The half-diagonal's square cannot overflow below the extent cap
        // (2 x (5e99)^2 is far below f64::MAX), so `length` is exact enough
        // and finite here.
        Ok(Self {
            kind: Kind::Rectangle(Cuboid::new(half)),
            bounding_radius: half.length(),
        })
    }

    /// The convex hull of `vertices`, given relative to the reference point.
    ///
    /// The hull is computed here (Andrew's monotone chain on the points
    /// scaled exactly by a power of two to about unit size, so neither tiny
    /// nor huge coordinates overflow or underflow), vertices closer than
    /// 1e-9 of the shape's extent to their neighbour are merged, and only
    /// then is the parry2d-f64 polygon built.
    ///
    /// # Errors
    /// [`GridError::Param`] for a non-finite coordinate,
    /// [`GridError::InvalidShape`] for fewer than three vertices, a hull
    /// with (almost) zero area relative to its extent (collinear or
    /// coincident points), or an extent (largest vertex distance from the
    /// reference point) outside [[`MIN_POLYGON_EXTENT`],
    /// [`MAX_POLYGON_EXTENT`]] metres, where parry's queries lose precision.
    pub fn convex_polygon(vertices: &[Point]) -> Result<Self, GridError> {
        if vertices.len() < 3 {
            return Err(GridError::InvalidShape {
                reason: "a convex polygon needs at least three vertices; pass three or more points spanning an area",
            });
        }
        for v in vertices {
            finite("vertex x", v.x)?;
            finite("vertex y", v.y)?;
        }
        let degenerate = GridError::InvalidShape {
            reason: "the vertices are collinear, coincident or a sliver (twice the area below MIN_POLYGON_AREA_RATIO = 1e-6 times the extent squared); give three or more points spanning an area",
        };
        let largest = vertices.iter().fold(0.0f64, |m, v| m.max(v.x.abs()).max(v.y.abs()));
        if largest == 0.0 {
            return Err(degenerate);
        }
        // An exact power-of-two scale that brings the largest coordinate into [0.5, 1).
        let exponent = libm::log2(largest).floor() as i32 + 1;
        let (down, up) = (2f64.powi(-exponent), 2f64.powi(exponent));
        let scaled: Vec<Point> = vertices.iter().map(|v| Point::new(v.x * down, v.y * down)).collect();
        let hull = hull::convex_hull(scaled);
        let extent_scaled = hull.iter().fold(0.0f64, |m, v| m.max(libm::hypot(v.x, v.y)));
        if hull.len() < 3 || hull::area2(&hull) <= MIN_POLYGON_AREA_RATIO * extent_scaled * extent_scaled {
            return Err(degenerate);
        }
        let extent = extent_scaled * up;
        if !(MIN_POLYGON_EXTENT..=MAX_POLYGON_EXTENT).contains(&extent) {
            return Err(GridError::InvalidShape {
                reason: "the polygon's extent is outside [MIN_POLYGON_EXTENT, MAX_POLYGON_EXTENT] (1e-100 to 1e100 m); give vertices in metres at a physical scale",
            });
        }
        let pts: Vec<Vector> = hull.iter().map(|v| Vector::new(v.x * up, v.y * up)).collect();
        let poly = ConvexPolygon::from_convex_polyline(pts).ok_or(degenerate.clone())?;
        if poly.points().len() < 3 {
            return Err(degenerate);
        }
        let extent = poly.points().iter().fold(0.0f64, |m, a| m.max(a.length()));
        Ok(Self {
            kind: Kind::Polygon(poly),
            bounding_radius: extent,
        })
    }

    /// A regular polygon with `sides` vertices on a circle of
    /// `circumradius` about the reference point, the first vertex on the
    /// local +x axis. `regular_polygon(3, r)` is an equilateral triangle.
    ///
    /// # Errors
    /// [`GridError::InvalidShape`] for fewer than three sides,
    /// [`GridError::Param`] for more than [`MAX_POLYGON_SIDES`] sides, and
    /// the radius errors of [`ObstacleShape::disc`].
    pub fn regular_polygon(sides: usize, circumradius: f64) -> Result<Self, GridError> {
        positive(
            "circumradius",
            circumradius,
            "a polygon obstacle needs a positive circumradius in metres",
        )?;
        if sides < 3 {
            return Err(GridError::InvalidShape {
                reason: "a regular polygon needs at least three sides; pass sides >= 3 (or use ObstacleShape::disc)",
            });
        }
        if sides > MAX_POLYGON_SIDES {
            #[allow(clippy::cast_precision_loss)] // only the message uses it
            return Err(ParamError::new(
                "sides",
                sides as f64,
                Expected::AtMost {
                    max: MAX_POLYGON_SIDES as f64,
                },
                "a regular polygon has at most MAX_POLYGON_SIDES (4096) sides; use ObstacleShape::disc for a round obstacle",
            )
            .into());
        }
        let step = core::f64::consts::TAU / sides as f64;
        let vertices: Vec<Point> = (0..sides)
            .map(|i| {
                let a = step * i as f64;
                Point::new(circumradius * libm::cos(a), circumradius * libm::sin(a))
            })
            .collect();
        Self::convex_polygon(&vertices)
    }

    /// Radius of the smallest circle about the reference point containing the shape.
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// A short name of the shape kind: `"disc"`, `"rectangle"` or `"polygon"`.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            Kind::Disc(_) => "disc",
            Kind::Rectangle(_) => "rectangle",
            Kind::Polygon(_) => "polygon",
        }
    }

    /// The underlying parry2d-f64 shape, for queries this crate does not wrap.
    pub fn as_parry(&self) -> &dyn Shape {
        match &self.kind {
            Kind::Disc(b) => b,
            Kind::Rectangle(c) => c,
            Kind::Polygon(p) => p,
        }
    }

    /// The shape's outline vertices in its own frame (counter-clockwise); a
    /// disc is approximated by `disc_segments` vertices, clamped to
    /// `3..=`[`MAX_POLYGON_SIDES`]. For plotting.
    pub fn outline(&self, disc_segments: usize) -> Vec<Point> {
        match &self.kind {
            Kind::Disc(b) => disc_outline(b.radius, disc_segments),
            Kind::Rectangle(c) => {
                let h = c.half_extents;
                vec![
                    Point::new(-h.x, -h.y),
                    Point::new(h.x, -h.y),
                    Point::new(h.x, h.y),
                    Point::new(-h.x, h.y),
                ]
            }
            Kind::Polygon(p) => p.points().iter().map(|v| Point::new(v.x, v.y)).collect(),
        }
    }

    /// Exact distance from `p` to the shape placed at `pose` (0 inside).
    #[inline]
    pub(crate) fn distance_with_pose(&self, pose: &Pose, p: Point) -> f64 {
        let q = to_vec(p);
        match &self.kind {
            Kind::Disc(b) => b.distance_to_point(pose, q, true),
            Kind::Rectangle(c) => c.distance_to_point(pose, q, true),
            Kind::Polygon(poly) => poly.distance_to_point(pose, q, true),
        }
    }

    /// Whether `p` lies inside (or on the boundary of) the shape placed at `pose`.
    #[inline]
    pub(crate) fn contains_with_pose(&self, pose: &Pose, p: Point) -> bool {
        let q = to_vec(p);
        match &self.kind {
            Kind::Disc(b) => b.contains_point(pose, q),
            Kind::Rectangle(c) => c.contains_point(pose, q),
            Kind::Polygon(poly) => poly.contains_point(pose, q),
        }
    }

    /// Exact distance from `p` to the shape with its reference point at
    /// `position`, rotated by `angle` radians (0 when `p` is inside).
    pub fn distance_to_point(&self, position: Point, angle: f64, p: Point) -> f64 {
        self.distance_with_pose(&pose(position, Rot2::new(angle)), p)
    }

    /// Whether `p` lies inside or on the shape with its reference point at
    /// `position`, rotated by `angle` radians.
    pub fn contains_point(&self, position: Point, angle: f64, p: Point) -> bool {
        self.contains_with_pose(&pose(position, Rot2::new(angle)), p)
    }

    /// Axis-aligned bounding box `(min, max)` of the shape placed at
    /// `position` and rotated by `angle`.
    pub fn aabb(&self, position: Point, angle: f64) -> (Point, Point) {
        let bb = self.as_parry().compute_aabb(&pose(position, Rot2::new(angle)));
        (Point::new(bb.mins.x, bb.mins.y), Point::new(bb.maxs.x, bb.maxs.y))
    }
}

/// A parry pose from a position and a precomputed rotation.
#[inline]
pub(crate) fn pose(position: Point, rotation: Rot2) -> Pose {
    Pose::from_parts(to_vec(position), rotation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn disc_distance_is_centre_distance_minus_radius() {
        let s = ObstacleShape::disc(2.0).unwrap();
        assert_abs_diff_eq!(
            s.distance_to_point(Point::new(1.0, 1.0), 0.3, Point::new(4.0, 5.0)),
            3.0,
            epsilon = 1e-12
        );
        assert_eq!(
            s.distance_to_point(Point::new(1.0, 1.0), 0.0, Point::new(1.5, 1.0)),
            0.0
        );
        assert_abs_diff_eq!(s.bounding_radius(), 2.0);
    }

    #[test]
    fn rotated_rectangle_distance() {
        // 4 x 2 rectangle rotated by 90 degrees: extends 1 m in x, 2 m in y.
        let s = ObstacleShape::rectangle(4.0, 2.0).unwrap();
        let a = core::f64::consts::FRAC_PI_2;
        assert_abs_diff_eq!(
            s.distance_to_point(Point::origin(), a, Point::new(3.0, 0.0)),
            2.0,
            epsilon = 1e-9
        );
        assert_abs_diff_eq!(
            s.distance_to_point(Point::origin(), a, Point::new(0.0, 5.0)),
            3.0,
            epsilon = 1e-9
        );
        assert!(s.contains_point(Point::origin(), a, Point::new(0.9, 1.9)));
        assert!(!s.contains_point(Point::origin(), a, Point::new(1.1, 0.0)));
        assert_abs_diff_eq!(s.bounding_radius(), 5f64.sqrt(), epsilon = 1e-12);
    }

    #[test]
    fn triangle_contains_and_bounds() {
        let s = ObstacleShape::regular_polygon(3, 2.0).unwrap();
        assert!(s.contains_point(Point::new(10.0, 0.0), 0.0, Point::new(10.0, 0.0)));
        // The edge opposite the +x vertex is at x = -1 (r cos 120 deg).
        assert_abs_diff_eq!(
            s.distance_to_point(Point::origin(), 0.0, Point::new(-3.0, 0.0)),
            2.0,
            epsilon = 1e-9
        );
        let (lo, hi) = s.aabb(Point::origin(), 0.0);
        assert_abs_diff_eq!(lo.x, -1.0, epsilon = 1e-9);
        assert_abs_diff_eq!(hi.x, 2.0, epsilon = 1e-9);
        assert_abs_diff_eq!(hi.y, 3f64.sqrt(), epsilon = 1e-9);
    }

    #[test]
    fn bad_shapes_are_rejected() {
        assert!(matches!(
            ObstacleShape::disc(0.0),
            Err(GridError::Param(ParamError {
                name: "radius",
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            ObstacleShape::disc(f64::NAN),
            Err(GridError::Param(ParamError {
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(
            ObstacleShape::rectangle(1.0, -1.0),
            Err(GridError::Param(ParamError {
                name: "height",
                expected: Expected::Positive,
                ..
            }))
        ));
        let line = [Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(2.0, 2.0)];
        assert!(matches!(
            ObstacleShape::convex_polygon(&line),
            Err(GridError::InvalidShape { .. })
        ));
        assert!(matches!(
            ObstacleShape::convex_polygon(&line[..2]),
            Err(GridError::InvalidShape { .. })
        ));
        assert!(matches!(
            ObstacleShape::regular_polygon(2, 1.0),
            Err(GridError::InvalidShape { .. })
        ));
        let bad = [
            Point::new(0.0, 0.0),
            Point::new(f64::INFINITY, 0.0),
            Point::new(0.0, 1.0),
        ];
        assert!(matches!(
            ObstacleShape::convex_polygon(&bad),
            Err(GridError::Param(ParamError {
                expected: Expected::Finite,
                ..
            }))
        ));
    }
}
