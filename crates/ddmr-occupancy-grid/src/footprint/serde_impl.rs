//! `serde` support for [`Footprint`]: it travels as the arguments of its
//! constructor, which runs again on deserialisation.

use super::{Footprint, Kind};
use crate::Point;
use crate::error::GridError;

/// A [`Footprint`] as its constructor's arguments.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum FootprintRaw {
    /// [`Footprint::disc`].
    Disc {
        /// Radius, metres.
        radius: f64,
    },
    /// [`Footprint::polygon`].
    Polygon {
        /// Vertices in the robot's frame, metres.
        vertices: Vec<Point>,
    },
}

impl From<Footprint> for FootprintRaw {
    fn from(footprint: Footprint) -> Self {
        match footprint.kind {
            Kind::Disc(b) => Self::Disc { radius: b.radius },
            Kind::Polygon { vertices, .. } => Self::Polygon { vertices },
        }
    }
}

impl TryFrom<FootprintRaw> for Footprint {
    type Error = GridError;

    fn try_from(raw: FootprintRaw) -> Result<Self, Self::Error> {
        match raw {
            FootprintRaw::Disc { radius } => Footprint::disc(radius),
            FootprintRaw::Polygon { vertices } => Footprint::polygon(&vertices),
        }
    }
}
