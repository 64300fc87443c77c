//! `serde` support for [`ObstacleShape`]: it travels as the arguments of
//! its constructor, which runs again on deserialisation.

use super::{Kind, ObstacleShape};
use crate::Point;
use crate::error::GridError;

/// An [`ObstacleShape`] as its constructor's arguments.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum ShapeRaw {
    /// [`ObstacleShape::disc`].
    Disc {
        /// Radius, metres.
        radius: f64,
    },
    /// [`ObstacleShape::rectangle`].
    Rectangle {
        /// Side along the shape's x axis, metres.
        width: f64,
        /// Side along the shape's y axis, metres.
        height: f64,
    },
    /// [`ObstacleShape::convex_polygon`].
    Polygon {
        /// Vertices relative to the reference point, metres.
        vertices: Vec<Point>,
    },
}

impl From<ObstacleShape> for ShapeRaw {
    fn from(shape: ObstacleShape) -> Self {
        match &shape.kind {
            Kind::Disc(b) => Self::Disc { radius: b.radius },
            Kind::Rectangle(c) => Self::Rectangle {
                width: 2.0 * c.half_extents.x,
                height: 2.0 * c.half_extents.y,
            },
            Kind::Polygon(p) => Self::Polygon {
                vertices: p.points().iter().map(|v| Point::new(v.x, v.y)).collect(),
            },
        }
    }
}

impl TryFrom<ShapeRaw> for ObstacleShape {
    type Error = GridError;

    fn try_from(raw: ShapeRaw) -> Result<Self, Self::Error> {
        match raw {
            ShapeRaw::Disc { radius } => Self::disc(radius),
            ShapeRaw::Rectangle { width, height } => Self::rectangle(width, height),
            ShapeRaw::Polygon { vertices } => Self::convex_polygon(&vertices),
        }
    }
}
