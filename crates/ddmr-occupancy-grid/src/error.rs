//! The crate's error types: [`GridError`] for building grids, shapes and
//! worlds, [`PlanError`] for planning requests and planner failures.

use ddmr_kinematics::validate::{self, ParamError};

use crate::{PlanStats, StopReason};

/// Why a grid, shape, obstacle, goal or world could not be built or edited.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// A parameter out of its domain (NaN, infinite, zero, negative...).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A grid with zero cells along one axis.
    #[error("a grid needs at least one cell along each axis, got {width} x {height}; pass width >= 1 and height >= 1")]
    EmptyGrid {
        /// Requested number of columns.
        width: usize,
        /// Requested number of rows.
        height: usize,
    },
    /// A grid with more cells than [`crate::MAX_CELLS`].
    #[error(
        "a {width} x {height} grid has more than the {max} cells this crate accepts; use a coarser resolution or a smaller map"
    )]
    TooLarge {
        /// Requested number of columns.
        width: usize,
        /// Requested number of rows.
        height: usize,
        /// The limit, [`crate::MAX_CELLS`].
        max: usize,
    },
    /// A cell index outside the grid.
    #[error("cell ({ix}, {iy}) is outside the {width} x {height} grid; valid indices are 0..{width} and 0..{height}")]
    CellOutOfRange {
        /// Column index.
        ix: usize,
        /// Row index.
        iy: usize,
        /// Number of columns.
        width: usize,
        /// Number of rows.
        height: usize,
    },
    /// A slice of cell values whose length does not match width x height.
    #[error(
        "expected {expected} cell values (width x height), got {got}; pass one value per cell, row by row from the bottom row"
    )]
    SizeMismatch {
        /// width x height.
        expected: usize,
        /// The slice's length.
        got: usize,
    },
    /// A serialised grid's cell bit set does not fit its width and height.
    #[error(
        "a grid of {cells} cells needs {expected} 64-bit words of cell bits with no bit set past the last cell, got {got} words; serialise the grid with this crate rather than editing `bits` by hand"
    )]
    CellBits {
        /// Words needed, `ceil(width * height / 64)`.
        expected: usize,
        /// Words given.
        got: usize,
        /// `width * height`.
        cells: usize,
    },
    /// A polygon that is not a usable convex shape.
    #[error("invalid shape: {reason}")]
    InvalidShape {
        /// What is wrong with it.
        reason: &'static str,
    },
    /// An inflation configuration whose inflation radius is smaller than
    /// the inscribed radius (Nav2 warns about the same setting: the
    /// exponential decay would start beyond the end of the inflation).
    #[error(
        "the inflation radius {inflation_radius} m is smaller than the inscribed radius {inscribed_radius} m; raise inflation_radius to at least the robot's inscribed radius (set inflation_radius before a larger inscribed radius, or use InflationConfig::new)"
    )]
    InflationRadius {
        /// The inflation radius, metres.
        inflation_radius: f64,
        /// The inscribed radius, metres.
        inscribed_radius: f64,
    },
    /// Two layers that must cover the same cells (an occupancy grid and its
    /// unknown-cell mask) differ in size, resolution or origin.
    #[error(
        "the {what} differs between the occupancy grid and the unknown-cell mask; build the mask with the grid's width, height, resolution and origin"
    )]
    GeometryMismatch {
        /// Which part of the geometry differs: `"size"`, `"resolution"` or `"origin"`.
        what: &'static str,
    },
    /// A keyframe track that cannot be interpolated (see
    /// [`Track::new`](crate::Track::new)).
    #[error("keyframe {index} of the track: {reason} (got {value})")]
    InvalidTrack {
        /// Index of the offending keyframe (0 for a whole-track problem).
        index: usize,
        /// The offending value (a time, a coordinate, a count or a duration).
        value: f64,
        /// What is wrong and how to fix it.
        reason: &'static str,
    },
}

/// Why a planning request was rejected or a planner gave up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The start position lies outside the world's map.
    #[error(
        "start ({x}, {y}) is outside the map [{min_x}, {max_x}] x [{min_y}, {max_y}]; move the start inside the map"
    )]
    StartOutsideMap {
        /// Start x in metres.
        x: f64,
        /// Start y in metres.
        y: f64,
        /// Map's lower x bound.
        min_x: f64,
        /// Map's lower y bound.
        min_y: f64,
        /// Map's upper x bound.
        max_x: f64,
        /// Map's upper y bound.
        max_y: f64,
    },
    /// The goal position lies outside the world's map.
    #[error("goal ({x}, {y}) is outside the map [{min_x}, {max_x}] x [{min_y}, {max_y}]; move the goal inside the map")]
    GoalOutsideMap {
        /// Goal x in metres.
        x: f64,
        /// Goal y in metres.
        y: f64,
        /// Map's lower x bound.
        min_x: f64,
        /// Map's lower y bound.
        min_y: f64,
        /// Map's upper x bound.
        max_x: f64,
        /// Map's upper y bound.
        max_y: f64,
    },
    /// The robot disc at the start collides with a static or moving obstacle at the start time.
    #[error(
        "start ({x}, {y}) at t = {t} s is in collision (clearance {clearance} m, robot radius {robot_radius} m); move the start or shrink the robot radius"
    )]
    StartInCollision {
        /// Start x in metres.
        x: f64,
        /// Start y in metres.
        y: f64,
        /// The request's start time in seconds.
        t: f64,
        /// Distance from the start to the nearest obstacle, metres.
        clearance: f64,
        /// The world's robot radius, metres.
        robot_radius: f64,
    },
    /// The robot disc at the goal collides with the static map.
    #[error(
        "goal ({x}, {y}) is in collision with the static map (clearance {clearance} m, robot radius {robot_radius} m); move the goal or shrink the robot radius"
    )]
    GoalInCollision {
        /// Goal x in metres.
        x: f64,
        /// Goal y in metres.
        y: f64,
        /// Distance from the goal to the nearest static obstacle, metres.
        clearance: f64,
        /// The world's robot radius, metres.
        robot_radius: f64,
    },
    /// A request or planner parameter out of its domain.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A path that breaks [`Path`](ddmr_kinematics::Path)'s invariants, or
    /// another kinematic quantity rejected by ddmr-kinematics.
    #[error(transparent)]
    Kinematics(#[from] ddmr_kinematics::KinematicsError),
    /// A planning error known by its message alone: what a serialised
    /// error (written as its message, e.g. in a navigation record's
    /// outcome) reads back as. Its message is the original's.
    #[error("{message}")]
    Recorded {
        /// The original error's message.
        message: String,
    },
    /// The planner stopped without reaching the goal.
    #[error(
        "no path found: {reason} after {} iterations ({} nodes, {:?}); raise the limits, enlarge the goal tolerance, or check that the goal is reachable",
        .stats.iterations, .stats.nodes, .stats.wall_time
    )]
    NoPathFound {
        /// Why the search stopped.
        reason: StopReason,
        /// The search statistics when it stopped.
        stats: Box<PlanStats>,
    },
}

impl PlanError {
    /// [`PlanError::NoPathFound`] with `reason` and `stats`.
    pub fn no_path(reason: StopReason, stats: PlanStats) -> Self {
        Self::NoPathFound {
            reason,
            stats: Box::new(stats),
        }
    }
}

// The crate-internal checks return `GridError` so call sites can use `?`
// directly; the checks themselves live in `ddmr_kinematics::validate`.

/// Checks that `value` is finite, naming it in the error.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, GridError> {
    Ok(validate::finite(name, value)?)
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64, hint: &'static str) -> Result<f64, GridError> {
    Ok(validate::positive(name, value, hint)?)
}

/// Checks that `value` is finite and zero or positive.
pub(crate) fn non_negative(name: &'static str, value: f64, hint: &'static str) -> Result<f64, GridError> {
    Ok(validate::non_negative(name, value, hint)?)
}
