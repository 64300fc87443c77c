//! Unvalidated mirrors of the validated types, for `serde(try_from)`:
//! deserialising fills one of these and then runs the type's constructor,
//! so serialised data cannot build a value the constructors would reject.

use crate::{
    Costmap, Footprint, GridError, LinearMotion, MotionPolicy, MovingObstacle, OccupancyGrid, PlanError,
    PlannerSettings, Point, World,
};

/// The fields of a [`PlannerSettings`].
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PlannerSettingsRaw {
    validation_distance: f64,
    max_connection_distance: f64,
}

impl TryFrom<PlannerSettingsRaw> for PlannerSettings {
    type Error = PlanError;

    fn try_from(raw: PlannerSettingsRaw) -> Result<Self, Self::Error> {
        PlannerSettings::default()
            .with_validation_distance(raw.validation_distance)?
            .with_max_connection_distance(raw.max_connection_distance)
    }
}

/// The fields of a [`LinearMotion`] (its length is recomputed).
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LinearMotionRaw {
    start: Point,
    target: Point,
    speed: f64,
    #[serde(default)]
    policy: MotionPolicy,
}

impl TryFrom<LinearMotionRaw> for LinearMotion {
    type Error = GridError;

    fn try_from(raw: LinearMotionRaw) -> Result<Self, Self::Error> {
        Ok(LinearMotion::new(raw.start, raw.target, raw.speed)?.with_policy(raw.policy))
    }
}

/// The serialised form of an [`OccupancyGrid`]: its geometry and the
/// occupied cells as a bit set.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GridRaw {
    width: usize,
    height: usize,
    resolution: f64,
    origin: Point,
    bits: Vec<u64>,
}

impl TryFrom<GridRaw> for OccupancyGrid {
    type Error = GridError;

    fn try_from(raw: GridRaw) -> Result<Self, Self::Error> {
        OccupancyGrid::new(raw.width, raw.height, raw.resolution, raw.origin)?.with_bits(raw.bits)
    }
}

/// The fields of a [`World`] (the distance field and inflated grid are
/// recomputed).
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorldRaw {
    grid: OccupancyGrid,
    robot_radius: f64,
    #[serde(default)]
    footprint: Option<Footprint>,
    #[serde(default)]
    footprint_rule: crate::FootprintRule,
    #[serde(default)]
    obstacles: Vec<MovingObstacle>,
    #[serde(default)]
    costmap: Option<Costmap>,
}

impl TryFrom<WorldRaw> for World {
    type Error = GridError;

    fn try_from(raw: WorldRaw) -> Result<Self, Self::Error> {
        let world = World::new(raw.grid, raw.robot_radius)?;
        let world = match raw.footprint {
            Some(footprint) => world.with_footprint(footprint),
            None => world,
        };
        let world = world
            .with_footprint_rule(raw.footprint_rule)
            .with_obstacles(raw.obstacles);
        match raw.costmap {
            Some(costmap) => world.with_costmap(costmap),
            None => Ok(world),
        }
    }
}
