//! Unvalidated mirrors of the cost-layer types, for `serde(try_from)`.

use super::{Costmap, InflationConfig, UnknownCells};
use crate::{GridError, Point};

/// The fields of an [`InflationConfig`].
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InflationConfigRaw {
    inscribed_radius: f64,
    inflation_radius: f64,
    cost_scaling_factor: f64,
    #[serde(default)]
    unknown: UnknownCells,
}

impl TryFrom<InflationConfigRaw> for InflationConfig {
    type Error = GridError;

    fn try_from(raw: InflationConfigRaw) -> Result<Self, Self::Error> {
        Ok(
            InflationConfig::new(raw.inscribed_radius, raw.inflation_radius, raw.cost_scaling_factor)?
                .with_unknown(raw.unknown),
        )
    }
}

/// The fields of a [`Costmap`].
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CostmapRaw {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    costs: Vec<u8>,
}

impl TryFrom<CostmapRaw> for Costmap {
    type Error = GridError;

    fn try_from(raw: CostmapRaw) -> Result<Self, Self::Error> {
        Costmap::from_costs(raw.width, raw.height, raw.resolution, raw.origin, raw.costs)
    }
}
