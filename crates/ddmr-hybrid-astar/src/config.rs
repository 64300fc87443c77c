//! Settings of the Hybrid A* planner and its smoother, validated by their builders.

use ddmr_kinematics::ParamError;
use ddmr_kinematics::validate::{self, non_negative, positive};

use crate::HybridAStarError;

mod getters;
#[cfg(feature = "serde")]
mod serde_raw;
mod smoother;

pub use smoother::SmootherConfig;

/// Which curves the planner drives: forward and reverse (Reeds-Shepp) or forward only (Dubins).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum MotionModel {
    /// Forward and reverse primitives; Reeds-Shepp heuristic and analytic expansion.
    #[default]
    ReedsShepp,
    /// Forward primitives only; Dubins heuristic and analytic expansion.
    Dubins,
}

/// Whether a penalty is off (serde skips it then, so a configuration
/// without one serialises without the field).
#[cfg(feature = "serde")]
#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// `value` if it lies in `low..=high` (a count checked with [`validate::in_range`]).
fn count_in_range(
    name: &'static str,
    value: usize,
    low: usize,
    high: usize,
    hint: &'static str,
) -> Result<usize, ParamError> {
    // Counts up to 2^53 convert exactly; larger ones still compare above `high`.
    #[allow(clippy::cast_precision_loss)]
    validate::in_range(name, value as f64, low as f64, high as f64, hint)?;
    Ok(value)
}

/// Settings of [`HybridAStar`](crate::HybridAStar).
///
/// The defaults follow MATLAB's `plannerHybridAStar` (forward cost 1,
/// reverse cost 3, no direction-switching cost, an analytic expansion
/// every 5 expansions) and Nav2's Smac Hybrid-A* planner (72 heading bins,
/// three curvatures per gear, primitives that end on whole heading bins, a
/// Reeds-Shepp / Dubins distance heuristic maxed with an obstacle-aware 2-D
/// one), with a turning radius of 2 m. Where they differ or are silent:
/// primitives turn by 30 degrees at full lock (a sixth of a circle), and a
/// state bin is as large as the primitives always leave; both were chosen
/// on random cluttered maps for the trade-off between speed, success and
/// path length (see `docs/paper-reproduction.md`, which lists every choice).
///
/// ```
/// use ddmr_hybrid_astar::HybridAStarConfig;
/// # fn main() -> Result<(), ddmr_hybrid_astar::HybridAStarError> {
/// let config = HybridAStarConfig::default()
///     .with_turning_radius(1.0)?
///     .with_heading_bins(36)?
///     .with_reverse_cost(2.0)?;
/// assert_eq!(config.heading_bins(), 36);
/// assert!(HybridAStarConfig::default().with_turning_radius(0.0).is_err());
/// # Ok(()) }
/// ```
///
/// With the `serde` feature it serialises as a flat record of its fields;
/// deserialising starts from `Default` (fields may be left out) and runs
/// every `with_*` check.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "crate::config::serde_raw::HybridAStarConfigRaw")
)]
pub struct HybridAStarConfig {
    pub(crate) turning_radius: f64,
    pub(crate) heading_bins: usize,
    pub(crate) primitive_length: Option<f64>,
    pub(crate) curvatures: usize,
    pub(crate) position_bin_size: Option<f64>,
    pub(crate) motion_model: MotionModel,
    pub(crate) forward_cost: f64,
    pub(crate) reverse_cost: f64,
    pub(crate) direction_switch_cost: f64,
    pub(crate) steering_penalty: f64,
    pub(crate) steering_change_penalty: f64,
    pub(crate) clearance_cost: f64,
    pub(crate) clearance_distance: f64,
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_zero"))]
    pub(crate) cost_penalty: f64,
    pub(crate) heuristic_weight: f64,
    pub(crate) heuristic_downsample: Option<usize>,
    pub(crate) analytic_expansion_interval: usize,
    pub(crate) analytic_expansion_radius: Option<f64>,
    pub(crate) analytic_expansion_max_length: Option<f64>,
    pub(crate) path_spacing: Option<f64>,
    pub(crate) record_tree: bool,
    pub(crate) smoother: Option<SmootherConfig>,
}

impl Default for HybridAStarConfig {
    fn default() -> Self {
        Self {
            turning_radius: 2.0,
            heading_bins: 72,
            primitive_length: None,
            curvatures: 3,
            position_bin_size: None,
            motion_model: MotionModel::ReedsShepp,
            forward_cost: 1.0,
            reverse_cost: 3.0,
            direction_switch_cost: 0.0,
            steering_penalty: 0.05,
            steering_change_penalty: 0.0,
            clearance_cost: 0.0,
            clearance_distance: 1.0,
            cost_penalty: 0.0,
            heuristic_weight: 1.0,
            heuristic_downsample: None,
            analytic_expansion_interval: 5,
            analytic_expansion_radius: None,
            analytic_expansion_max_length: None,
            path_spacing: None,
            record_tree: false,
            smoother: None,
        }
    }
}

impl HybridAStarConfig {
    /// The defaults (same as `Default`).
    pub fn new() -> Self {
        Self::default()
    }

    /// Minimum turning radius `R` in metres (default 2). The primitives' curvatures lie in `[-1/R, 1/R]`.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a value that is not finite and positive.
    pub fn with_turning_radius(mut self, radius: f64) -> Result<Self, HybridAStarError> {
        self.turning_radius = positive(
            "turning_radius",
            radius,
            "the minimum turning radius is in metres, e.g. 2.0",
        )?;
        Ok(self)
    }

    /// Number of heading bins per full turn (default 72, i.e. 5 degrees).
    /// With fewer than 4 a bin is wider than a quarter turn, so the default
    /// primitive length (whole heading bins, at most a quarter circle) does
    /// not exist: planning then fails with a parameter error naming
    /// `heading_bins` unless [`with_primitive_length`](Self::with_primitive_length) sets one.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] outside `1..=65536`.
    pub fn with_heading_bins(mut self, bins: usize) -> Result<Self, HybridAStarError> {
        self.heading_bins = count_in_range(
            "heading_bins",
            bins,
            1,
            1 << 16,
            "use between 1 and 65536 heading bins; 72 (5 degrees) is usual",
        )?;
        Ok(self)
    }

    /// Arc length of every motion primitive in metres; `None` (the default)
    /// picks the arc that turns by 30 degrees at full lock (`pi R / 6`),
    /// rounded to a whole number of heading bins, and lengthened by whole
    /// bins if needed until its chord spans a cell diagonal.
    ///
    /// The length is checked against the map when planning: a primitive
    /// whose sharpest arc cannot leave a cell is rejected with
    /// `PlanError::InvalidParameter`, as is one longer than a quarter circle
    /// of the turning radius (MATLAB's bound).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for `Some` of a non-finite or non-positive length.
    pub fn with_primitive_length(mut self, length: Option<f64>) -> Result<Self, HybridAStarError> {
        if let Some(l) = length {
            positive("primitive_length", l, "the primitive arc length is in metres, e.g. 0.5")?;
        }
        self.primitive_length = length;
        Ok(self)
    }

    /// Number of curvatures per gear, evenly spaced in `[-1/R, 1/R]`
    /// (default 3: full left, straight, full right, as Nav2; MATLAB uses 5).
    /// An odd count includes driving straight; 1 is straight only.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] outside `1..=63`.
    pub fn with_curvatures(mut self, curvatures: usize) -> Result<Self, HybridAStarError> {
        self.curvatures = count_in_range(
            "curvatures",
            curvatures,
            1,
            63,
            "use between 1 and 63 curvatures per gear; an odd number includes straight",
        )?;
        Ok(self)
    }

    /// Side of the square position bins, metres; `None` (the default) uses
    /// the largest bin that every primitive leaves (the sharpest primitive's
    /// chord over `sqrt(2)`), and at least one map cell. Each (position bin,
    /// heading bin) keeps one state, so larger bins prune more. A set size
    /// larger than that is rejected when planning, as is one smaller than
    /// 1/256 of a map cell (finer bins would overflow the 64-bit bin index).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for `Some` of a non-finite or non-positive size.
    pub fn with_position_bin_size(mut self, size: Option<f64>) -> Result<Self, HybridAStarError> {
        if let Some(b) = size {
            positive("position_bin_size", b, "the bin side is in metres, e.g. 0.5")?;
        }
        self.position_bin_size = size;
        Ok(self)
    }

    /// Forward and reverse, or forward only (default [`MotionModel::ReedsShepp`]).
    #[must_use]
    pub fn with_motion_model(mut self, model: MotionModel) -> Self {
        self.motion_model = model;
        self
    }

    /// Cost per metre driven forward (default 1, MATLAB's `ForwardCost`).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a value that is not finite and positive.
    pub fn with_forward_cost(mut self, cost: f64) -> Result<Self, HybridAStarError> {
        self.forward_cost = positive(
            "forward_cost",
            cost,
            "the cost per metre forward must be positive, e.g. 1",
        )?;
        Ok(self)
    }

    /// Cost per metre driven in reverse (default 3, MATLAB's `ReverseCost`).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a value that is not finite and positive.
    pub fn with_reverse_cost(mut self, cost: f64) -> Result<Self, HybridAStarError> {
        self.reverse_cost = positive(
            "reverse_cost",
            cost,
            "the cost per metre in reverse must be positive, e.g. 3",
        )?;
        Ok(self)
    }

    /// Cost added at every change between forward and reverse (default 0,
    /// MATLAB's `DirectionSwitchingCost`), in cost units (metres at forward cost 1).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a non-finite or negative cost.
    pub fn with_direction_switch_cost(mut self, cost: f64) -> Result<Self, HybridAStarError> {
        self.direction_switch_cost = non_negative("direction_switch_cost", cost, "use a cost of zero or more")?;
        Ok(self)
    }

    /// Relative extra cost of turning: a primitive of curvature `k` costs
    /// `(1 + penalty |k| R)` times its straight cost (default 0.05; Nav2's
    /// `non_straight_penalty` of 1.2 corresponds to 0.2).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a non-finite or negative penalty.
    pub fn with_steering_penalty(mut self, penalty: f64) -> Result<Self, HybridAStarError> {
        self.steering_penalty = non_negative("steering_penalty", penalty, "use a penalty of zero or more")?;
        Ok(self)
    }

    /// Relative extra cost of a primitive whose curvature differs from its
    /// parent's: its cost is multiplied by `(1 + penalty)` (default 0, as
    /// Nav2's `change_penalty`).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a non-finite or negative penalty.
    pub fn with_steering_change_penalty(mut self, penalty: f64) -> Result<Self, HybridAStarError> {
        self.steering_change_penalty =
            non_negative("steering_change_penalty", penalty, "use a penalty of zero or more")?;
        Ok(self)
    }

    /// Optional cost of driving close to static obstacles: a primitive ending
    /// with a clearance margin `c` (distance-field value minus the robot
    /// radius) below `distance` costs `weight (1 - c / distance)` extra per
    /// metre (default weight 0: off; distance 1 m).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a non-finite value, a negative weight
    /// or a distance that is not positive.
    pub fn with_clearance_cost(mut self, weight: f64, distance: f64) -> Result<Self, HybridAStarError> {
        self.clearance_cost = non_negative("clearance_cost", weight, "use a weight of zero (off) or more")?;
        self.clearance_distance = positive(
            "clearance_distance",
            distance,
            "the distance below which the clearance cost applies is in metres, e.g. 1.0",
        )?;
        Ok(self)
    }

    /// Nav2 Smac's `cost_penalty` `p` (default 0: costs ignored): a
    /// primitive of length `L` whose end pose's cell costs `c` in the
    /// world's cost layer ([`World::costmap`](ddmr_occupancy_grid::World::costmap))
    /// costs `L (1 + p c / 252)` times its other factors (reverse cost,
    /// steering penalties). This is nav2_smac_planner's
    /// `NodeHybrid::getTraversalCost`, which multiplies the primitive's
    /// travel cost by `travel_distance_reward + cost_penalty *
    /// normalized_cost` with `normalized_cost = child cost / 252` (the
    /// reward 1 by default) before its turn and reverse penalties; Nav2
    /// suggests 1.7 to 6 (default 2). The heuristic stays a lower bound, as
    /// the factor is at least 1. The analytic expansion's curve is not
    /// charged, as in Nav2; as with Nav2's `analytic_expansion_max_cost`
    /// (its default 200) a shot that passes a cell costlier than 200 and
    /// then a cheaper one is refused (costly cells are allowed only on the
    /// final approach).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] (naming `cost_penalty`) for a value that
    /// is not finite and non-negative.
    pub fn with_cost_penalty(mut self, penalty: f64) -> Result<Self, HybridAStarError> {
        self.cost_penalty = non_negative(
            "cost_penalty",
            penalty,
            "pass 0 to ignore costs, or a weight such as Nav2's default 2.0",
        )?;
        Ok(self)
    }

    /// Multiplier on the heuristic (default 1: admissible). Values above 1
    /// trade optimality for speed (weighted A*).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a non-finite or negative weight.
    pub fn with_heuristic_weight(mut self, weight: f64) -> Result<Self, HybridAStarError> {
        self.heuristic_weight = non_negative(
            "heuristic_weight",
            weight,
            "use 1 for an admissible search, more for speed",
        )?;
        Ok(self)
    }

    /// Cells of the map per cell of the 2-D heuristic grid along each axis;
    /// `None` (the default) picks the largest factor whose coarse cell is at
    /// most a quarter of the turning radius.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for `Some` outside `1..=64`.
    pub fn with_heuristic_downsample(mut self, factor: Option<usize>) -> Result<Self, HybridAStarError> {
        if let Some(f) = factor {
            count_in_range(
                "heuristic_downsample",
                f,
                1,
                64,
                "use a factor between 1 (full resolution) and 64",
            )?;
        }
        self.heuristic_downsample = factor;
        Ok(self)
    }

    /// Try the analytic Reeds-Shepp / Dubins shot to the goal every `n`
    /// expansions (default 5, MATLAB's `AnalyticExpansionInterval`); 0 never tries it.
    #[must_use]
    pub fn with_analytic_expansion_interval(mut self, n: usize) -> Self {
        self.analytic_expansion_interval = n;
        self
    }

    /// Within this straight-line distance of the goal (metres) the shot is
    /// tried at every expansion; `None` (the default) uses five turning radii.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for `Some` of a non-finite or negative distance.
    pub fn with_analytic_expansion_radius(mut self, radius: Option<f64>) -> Result<Self, HybridAStarError> {
        if let Some(r) = radius {
            non_negative(
                "analytic_expansion_radius",
                r,
                "use a distance of zero or more, in metres",
            )?;
        }
        self.analytic_expansion_radius = radius;
        Ok(self)
    }

    /// Longest analytic shot accepted, metres (default `None`: any length, as
    /// MATLAB; Nav2 limits it to keep shots out of costly areas).
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for `Some` of a non-finite or non-positive length.
    pub fn with_analytic_expansion_max_length(mut self, length: Option<f64>) -> Result<Self, HybridAStarError> {
        if let Some(l) = length {
            positive("analytic_expansion_max_length", l, "use a length in metres, e.g. 10")?;
        }
        self.analytic_expansion_max_length = length;
        Ok(self)
    }

    /// Spacing of the returned poses along the path, metres; `None` (the
    /// default) uses the map's cell size. Collision checks use the same poses.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for `Some` of a non-finite or non-positive spacing.
    pub fn with_path_spacing(mut self, spacing: Option<f64>) -> Result<Self, HybridAStarError> {
        if let Some(s) = spacing {
            positive(
                "path_spacing",
                s,
                "the spacing between path poses is in metres, e.g. 0.1",
            )?;
        }
        self.path_spacing = spacing;
        Ok(self)
    }

    /// Whether to return the search tree's edges in `PlanStats::tree_edges` (default false).
    #[must_use]
    pub fn with_tree_recording(mut self, record: bool) -> Self {
        self.record_tree = record;
        self
    }

    /// Smooth the found path (default `None`: return the search's path as is).
    #[must_use]
    pub fn with_smoother(mut self, smoother: Option<SmootherConfig>) -> Self {
        self.smoother = smoother;
        self
    }
}
