//! Adversarial-but-valid planner results, for consumers of [`Planner`]s
//! (navigators, trackers) to test that they reject or survive them: the
//! path builders [`single_pose_path`], [`zero_length_segment_path`],
//! [`huge_jump_path`], [`goal_ignoring_path`] and [`unchecked_straight_path`],
//! and the [`MisbehavingPlanner`] test double.
//!
//! Every path here satisfies [`Path`]'s invariants (non-empty, finite, times
//! non-decreasing): the type system cannot reject them, so a consumer must.
//!
//! ```
//! use ddmr::occupancy_grid::testing::{huge_jump_path, open_query, single_pose_path, zero_length_segment_path};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let q = open_query()?;
//! let request = q.request();
//! assert_eq!(single_pose_path(&request)?.len(), 1);
//! assert_eq!(zero_length_segment_path(&request)?.arc_lengths()[1], 0.0);
//! assert!(!q.world.path_is_free(&huge_jump_path(&request, 1e6)?, 0.05));
//! # Ok(()) }
//! ```

use ddmr_kinematics::Path;

use crate::{Plan, PlanError, PlanRequest, PlanStats, Planner, Point, StopReason};

/// A path holding only the request's start pose at its start time.
///
/// # Errors
/// [`PlanError::Kinematics`] for a non-finite start (validate the request first).
///
/// ```
/// use ddmr::occupancy_grid::testing::{open_query, single_pose_path};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// let request = q.request();
/// let path = single_pose_path(&request)?;
/// assert_eq!((path.len(), path.length()), (1, 0.0));
/// # Ok(()) }
/// ```
pub fn single_pose_path(request: &PlanRequest<'_>) -> Result<Path, PlanError> {
    Ok(Path::stationary(request.start, request.start_time)?)
}

/// Start, start again (a zero-length segment with equal times), goal, timed
/// at the nominal speed. No collision check.
///
/// # Errors
/// As [`single_pose_path`].
///
/// ```
/// use ddmr::occupancy_grid::testing::{open_query, zero_length_segment_path};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// let request = q.request();
/// let path = zero_length_segment_path(&request)?;
/// assert_eq!(path.times()[0], path.times()[1]);
/// # Ok(()) }
/// ```
pub fn zero_length_segment_path(request: &PlanRequest<'_>) -> Result<Path, PlanError> {
    let (s, g) = (request.start_point(), request.goal_point());
    Ok(Path::from_points(
        &[s, s, g],
        request.start_time,
        request.nominal_speed,
    )?)
}

/// Start, a point `jump` metres away along +x and +y (far outside any
/// reasonable map), goal, timed at the nominal speed: valid, finite and
/// absurd.
///
/// # Errors
/// As [`single_pose_path`]; [`PlanError::Kinematics`] if `jump` makes the length overflow.
///
/// ```
/// use ddmr::occupancy_grid::testing::{open_query, huge_jump_path};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// let request = q.request();
/// let path = huge_jump_path(&request, 1e6)?;
/// assert!(path.length() > 2e6);
/// # Ok(()) }
/// ```
pub fn huge_jump_path(request: &PlanRequest<'_>, jump: f64) -> Result<Path, PlanError> {
    let (s, g) = (request.start_point(), request.goal_point());
    let far = Point::new(s.x + jump, s.y + jump);
    Ok(Path::from_points(
        &[s, far, g],
        request.start_time,
        request.nominal_speed,
    )?)
}

/// A straight path from the start to the inset map corner farthest from the
/// goal: well timed, in the map, ignoring the goal. No collision check.
///
/// # Errors
/// As [`single_pose_path`].
///
/// ```
/// use ddmr::occupancy_grid::testing::{open_query, goal_ignoring_path};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// let request = q.request();
/// let path = goal_ignoring_path(&request)?;
/// assert!(!request.is_goal_reached(&path.last()));
/// # Ok(()) }
/// ```
pub fn goal_ignoring_path(request: &PlanRequest<'_>) -> Result<Path, PlanError> {
    let (lo, hi) = request.world.bounds();
    let inset = request.world.grid().resolution();
    let g = request.goal_point();
    let corners = [
        Point::new(lo.x + inset, lo.y + inset),
        Point::new(hi.x - inset, lo.y + inset),
        Point::new(lo.x + inset, hi.y - inset),
        Point::new(hi.x - inset, hi.y - inset),
    ];
    let far = corners
        .into_iter()
        .max_by(|a, b| (a - g).norm().total_cmp(&(b - g).norm()))
        .unwrap_or(lo);
    Ok(Path::from_points(
        &[request.start_point(), far],
        request.start_time,
        request.nominal_speed,
    )?)
}

/// The straight segment from start to goal, well timed, with no collision
/// check at all: it goes through whatever is in the way.
///
/// # Errors
/// As [`single_pose_path`].
///
/// ```
/// use ddmr::occupancy_grid::testing::{open_query, unchecked_straight_path};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// let request = q.request();
/// let path = unchecked_straight_path(&request)?;
/// assert_eq!(path.last().position(), request.goal_point());
/// # Ok(()) }
/// ```
pub fn unchecked_straight_path(request: &PlanRequest<'_>) -> Result<Path, PlanError> {
    let (s, g) = (request.start_point(), request.goal_point());
    Ok(Path::from_points(&[s, g], request.start_time, request.nominal_speed)?)
}

/// How a [`MisbehavingPlanner`] misbehaves.
///
/// ```
/// use ddmr::occupancy_grid::testing::{Misbehaviour, MisbehavingPlanner, open_query};
/// use ddmr::occupancy_grid::Planner;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// for m in Misbehaviour::ALL {
///     // Every misbehaviour still rejects an invalid request properly...
///     let mut bad = q.request();
///     bad.start.x = -5.0;
///     assert!(MisbehavingPlanner::new(m).plan(&bad).is_err());
/// }
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Misbehaviour {
    /// Returns [`single_pose_path`].
    SinglePose,
    /// Returns [`zero_length_segment_path`].
    ZeroLengthSegment,
    /// Returns [`huge_jump_path`] with a 1e6 m jump.
    HugeJump,
    /// Returns [`goal_ignoring_path`].
    IgnoresGoal,
    /// Returns [`unchecked_straight_path`] (through obstacles).
    ThroughObstacles,
    /// Always returns [`PlanError::NoPathFound`] with [`StopReason::Exhausted`].
    NoPathFound,
    /// Returns [`unchecked_straight_path`] reporting one iteration more than
    /// `max_iterations` (1000 without a limit).
    IgnoresIterationLimit,
    /// Returns [`unchecked_straight_path`] timed at twice the nominal speed.
    WrongTiming,
}

impl Misbehaviour {
    /// Every misbehaviour.
    pub const ALL: [Self; 8] = [
        Self::SinglePose,
        Self::ZeroLengthSegment,
        Self::HugeJump,
        Self::IgnoresGoal,
        Self::ThroughObstacles,
        Self::NoPathFound,
        Self::IgnoresIterationLimit,
        Self::WrongTiming,
    ];
}

/// A [`Planner`] test double that returns adversarial results.
///
/// It validates the request first (so invalid requests still get the right
/// [`PlanError`]) unless built with [`MisbehavingPlanner::without_validation`],
/// then misbehaves as its [`Misbehaviour`] says. Deterministic.
///
/// ```
/// use ddmr::occupancy_grid::testing::{Misbehaviour, MisbehavingPlanner, open_query};
/// use ddmr::occupancy_grid::Planner;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let q = open_query()?;
/// let request = q.request();
/// let mut planner = MisbehavingPlanner::new(Misbehaviour::IgnoresGoal);
/// let plan = planner.plan(&request)?;
/// // The path is a valid `Path`; a consumer must notice that it misses the goal.
/// assert!(!request.is_goal_reached(&plan.path.last()));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MisbehavingPlanner {
    misbehaviour: Misbehaviour,
    validates: bool,
}

impl MisbehavingPlanner {
    /// A planner misbehaving as `misbehaviour`, validating requests first.
    pub fn new(misbehaviour: Misbehaviour) -> Self {
        Self {
            misbehaviour,
            validates: true,
        }
    }

    /// The same planner, skipping request validation (then it misbehaves
    /// on invalid requests too, or returns [`PlanError::Kinematics`] for
    /// non-finite ones).
    #[must_use]
    pub fn without_validation(mut self) -> Self {
        self.validates = false;
        self
    }

    /// How it misbehaves.
    pub fn misbehaviour(&self) -> Misbehaviour {
        self.misbehaviour
    }
}

impl Planner for MisbehavingPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        if self.validates {
            request.validate()?;
        }
        let stats = PlanStats {
            iterations: 1,
            nodes: 1,
            ..PlanStats::default()
        };
        let path = match self.misbehaviour {
            Misbehaviour::SinglePose => single_pose_path(request)?,
            Misbehaviour::ZeroLengthSegment => zero_length_segment_path(request)?,
            Misbehaviour::HugeJump => huge_jump_path(request, 1e6)?,
            Misbehaviour::IgnoresGoal => goal_ignoring_path(request)?,
            Misbehaviour::ThroughObstacles => unchecked_straight_path(request)?,
            Misbehaviour::NoPathFound => return Err(PlanError::no_path(StopReason::Exhausted, stats)),
            Misbehaviour::IgnoresIterationLimit => {
                let iterations = request.limits.max_iterations.map_or(1000, |n| n.saturating_add(1));
                let stats = PlanStats { iterations, ..stats };
                return Ok(Plan::new(unchecked_straight_path(request)?, stats));
            }
            Misbehaviour::WrongTiming => {
                let (s, g) = (request.start_point(), request.goal_point());
                Path::from_points(&[s, g], request.start_time, 2.0 * request.nominal_speed)?
            }
        };
        Ok(Plan::new(path, stats))
    }

    fn name(&self) -> &str {
        match self.misbehaviour {
            Misbehaviour::SinglePose => "misbehaving: single pose",
            Misbehaviour::ZeroLengthSegment => "misbehaving: zero-length segment",
            Misbehaviour::HugeJump => "misbehaving: huge jump",
            Misbehaviour::IgnoresGoal => "misbehaving: ignores goal",
            Misbehaviour::ThroughObstacles => "misbehaving: through obstacles",
            Misbehaviour::NoPathFound => "misbehaving: no path found",
            Misbehaviour::IgnoresIterationLimit => "misbehaving: ignores iteration limit",
            Misbehaviour::WrongTiming => "misbehaving: wrong timing",
        }
    }
}
