//! The scenario file format and the scenario it builds.

use std::path::{Path, PathBuf};

use ddmr_kinematics::Pose2;
use ddmr_occupancy_grid::{
    Goal, LinearMotion, MAX_CELLS, MovingObstacle, OccupancyGrid, Point, RosMapOptions, Track, World,
};
use ddmr_params::validate::{self, Expected, ParamError};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;

/// The most cells along one side of an arena (the grid's own cap on the
/// total number of cells applies too).
pub const MAX_ARENA_CELLS_PER_SIDE: f64 = 1e5;

/// The longest time limit a scenario accepts, seconds (a day).
pub const MAX_TIME_LIMIT: f64 = 86_400.0;

/// The most map cells the walls together may cover, each wall's cells
/// counted (overlaps counted again): filling them is the work a file's
/// `walls` ask for, bounded before any is done. The largest grid's
/// cell count ([`MAX_CELLS`]).
pub const MAX_WALL_CELLS: usize = MAX_CELLS;

/// The largest scenario file [`Scenario::load`] reads, bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// A rectangle of free space to plan in: lower-left corner, size and cell side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Lower-left corner `[x, y]`, metres.
    pub origin: [f64; 2],
    /// Width and height `[w, h]`, metres.
    pub size: [f64; 2],
    /// Cell side, metres.
    pub resolution: f64,
}

/// A filled rectangle of the static map, corners `min` and `max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Lower-left corner `[x, y]`, metres.
    pub min: [f64; 2],
    /// Upper-right corner `[x, y]`, metres.
    pub max: [f64; 2],
}

/// The goal of a scenario: a fixed point `at`, or a `motion` (linear) or a
/// `track` (keyframes), exactly one of them, reached within `tolerance`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    /// A fixed goal `[x, y]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    /// A goal moving on a straight line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<LinearMotion>,
    /// A goal moving on a keyframe track.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<Track>,
    /// Reach tolerance, metres.
    pub tolerance: f64,
}

/// A scenario file, as written: the JSON format documented in the crate's
/// overview. Plain data; [`ScenarioFile::build`] validates it into a
/// [`Scenario`]. Obstacles, tracks and goal motions are validated while
/// the file is read, so a bad keyframe is reported with its line and
/// column; unknown fields are errors.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// A name for reports (default: empty).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// An empty rectangular map; exactly one of `arena` and `map`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arena: Option<Arena>,
    /// A ROS `map_server` YAML file, relative to the scenario file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<PathBuf>,
    /// Filled rectangles added to the static map.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<Wall>,
    /// The robot's radius, metres.
    pub robot_radius: f64,
    /// The start pose `[x, y, theta]` (metres, radians).
    pub start: [f64; 3],
    /// The goal.
    pub goal: GoalSpec,
    /// The run's time limit, seconds.
    pub time_limit: f64,
    /// The moving obstacles (each with a `shape` and a `motion` or a `track`).
    #[serde(default)]
    pub obstacles: Vec<MovingObstacle>,
}

/// A validated scenario: the world, the start pose, the goal and the time limit.
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    world: World,
    start: Pose2,
    goal: Goal,
    time_limit: f64,
}

impl Scenario {
    /// Reads and builds the scenario file at `path` (its `map`, if any, is
    /// relative to the file's folder).
    ///
    /// # Errors
    /// [`ScenarioError::Io`] when the file cannot be read or exceeds
    /// [`MAX_FILE_BYTES`], and every error of [`Scenario::from_json`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let io = |message: String| ScenarioError::Io {
            action: "read",
            path: path.display().to_string(),
            message,
        };
        let size = std::fs::metadata(path).map_err(|e| io(e.to_string()))?.len();
        if size > MAX_FILE_BYTES {
            return Err(io(format!(
                "{size} bytes is more than the {MAX_FILE_BYTES} a scenario file may have"
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| io(e.to_string()))?;
        Self::from_json(&text, path.parent())
    }

    /// Parses and builds a scenario from JSON text; `base` is the folder a
    /// `map` path is relative to.
    ///
    /// # Errors
    /// [`ScenarioError::Json`] for malformed JSON, an unknown or missing
    /// field, or a value a constructor rejects (line and column named), and
    /// every error of [`ScenarioFile::build`].
    pub fn from_json(text: &str, base: Option<&Path>) -> Result<Self, ScenarioError> {
        let file: ScenarioFile = serde_json::from_str(text)?;
        file.build(base)
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The world: static map, robot radius, moving obstacles.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The start pose.
    pub fn start(&self) -> Pose2 {
        self.start
    }

    /// The goal.
    pub fn goal(&self) -> &Goal {
        &self.goal
    }

    /// The time limit, seconds.
    pub fn time_limit(&self) -> f64 {
        self.time_limit
    }

    /// The parts: `(world, start, goal, time_limit)`.
    pub fn into_parts(self) -> (World, Pose2, Goal, f64) {
        (self.world, self.start, self.goal, self.time_limit)
    }
}

fn point(name: &'static str, [x, y]: [f64; 2]) -> Result<Point, ScenarioError> {
    validate::finite(name, x)?;
    validate::finite(name, y)?;
    Ok(Point::new(x, y))
}

impl ScenarioFile {
    /// The file as pretty-printed JSON.
    ///
    /// # Errors
    /// [`ScenarioError::Json`] if a value cannot be written (a non-finite
    /// number in a field not validated on construction).
    pub fn to_json(&self) -> Result<String, ScenarioError> {
        Ok(serde_json::to_string_pretty(self)?)
    }

    /// Validates the file into a [`Scenario`]; `base` is the folder a `map`
    /// path is relative to (the current directory when `None`).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] when neither or both of `arena` and `map`
    /// are given, or the goal has not exactly one of `at`, `motion` and
    /// `track`, or the start or the goal lies outside the map;
    /// [`ScenarioError::Param`] for a non-finite, non-positive or too large
    /// arena size, resolution, robot radius, start or time limit, and for
    /// walls that together cover more than [`MAX_WALL_CELLS`] cells;
    /// [`ScenarioError::Grid`] for a grid too large, a wall or a goal the
    /// grid rejects; [`ScenarioError::Map`] for a map file that cannot be read.
    pub fn build(&self, base: Option<&Path>) -> Result<Scenario, ScenarioError> {
        let mut grid = match (&self.arena, &self.map) {
            (Some(a), None) => arena_grid(a)?,
            (None, Some(map)) => {
                let path = base.map_or_else(|| map.clone(), |b| b.join(map));
                OccupancyGrid::load_ros_map(path, RosMapOptions::new())?
            }
            _ => {
                return Err(ScenarioError::Invalid {
                    field: "arena",
                    reason: "give exactly one of `arena` (origin, size, resolution) and `map` (a ROS map YAML file)",
                });
            }
        };
        let mut walls = Vec::with_capacity(self.walls.len());
        let mut cells = 0usize;
        for w in &self.walls {
            let (lo, hi) = (point("walls.min", w.min)?, point("walls.max", w.max)?);
            cells = cells.saturating_add(grid.rect_cells(lo, hi)?);
            if cells > MAX_WALL_CELLS {
                return Err(ParamError::new(
                    "walls",
                    cells as f64,
                    Expected::AtMost {
                        max: MAX_WALL_CELLS as f64,
                    },
                    "the walls together cover more than 2^28 map cells (overlaps counted again): merge overlapping walls or clip them to the map",
                )
                .into());
            }
            walls.push((lo, hi));
        }
        for (lo, hi) in walls {
            grid.fill_rect(lo, hi, true)?;
        }
        let world = World::new(grid, self.robot_radius)?.with_obstacles(self.obstacles.iter().cloned());
        let [x, y, theta] = self.start;
        for v in [x, y, theta] {
            validate::finite("start", v)?;
        }
        let start = Pose2::new(x, y, theta);
        if !world.contains(start.position()) {
            return Err(ScenarioError::Invalid {
                field: "start",
                reason: "the start lies outside the map; enlarge the arena or move the start",
            });
        }
        let goal = self.goal()?;
        if !world.contains(goal.position_at(0.0)) {
            return Err(ScenarioError::Invalid {
                field: "goal",
                reason: "the goal lies outside the map at time 0; enlarge the arena or move the goal",
            });
        }
        validate::positive(
            "time_limit",
            self.time_limit,
            "the time limit is in seconds, greater than zero, e.g. 100",
        )?;
        if self.time_limit > MAX_TIME_LIMIT {
            return Err(ParamError::new(
                "time_limit",
                self.time_limit,
                Expected::AtMost { max: MAX_TIME_LIMIT },
                "a scenario lasts at most a day (86,400 s)",
            )
            .into());
        }
        Ok(Scenario {
            name: self.name.clone(),
            world,
            start,
            goal,
            time_limit: self.time_limit,
        })
    }

    fn goal(&self) -> Result<Goal, ScenarioError> {
        let g = &self.goal;
        let goal = match (&g.at, &g.motion, &g.track) {
            (Some(at), None, None) => Goal::fixed(point("goal.at", *at)?, g.tolerance)?,
            (None, Some(m), None) => Goal::with_motion(*m, g.tolerance)?,
            (None, None, Some(t)) => Goal::with_motion(t.clone(), g.tolerance)?,
            _ => {
                return Err(ScenarioError::Invalid {
                    field: "goal",
                    reason: "give exactly one of `at` ([x, y]), `motion` (start, target, speed) and `track` (keyframes)",
                });
            }
        };
        Ok(goal)
    }
}

fn arena_grid(a: &Arena) -> Result<OccupancyGrid, ScenarioError> {
    let origin = point("arena.origin", a.origin)?;
    let res = validate::positive(
        "arena.resolution",
        a.resolution,
        "the cell side is in metres, greater than zero, e.g. 0.05",
    )?;
    let mut cells = [0usize; 2];
    for (k, &side) in a.size.iter().enumerate() {
        validate::positive(
            "arena.size",
            side,
            "the arena's width and height are in metres, greater than zero",
        )?;
        let n = (side / res).ceil();
        if n.is_nan() || n > MAX_ARENA_CELLS_PER_SIDE {
            return Err(ParamError::new(
                "arena.size",
                side,
                Expected::AtMost {
                    max: MAX_ARENA_CELLS_PER_SIDE * res,
                },
                "an arena side holds at most 100,000 cells; use a coarser resolution",
            )
            .into());
        }
        // At most 1e5, so the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        {
            cells[k] = (n as usize).max(1);
        }
    }
    Ok(OccupancyGrid::new(cells[0], cells[1], res, origin)?)
}
