//! The read side of [`HybridAStarConfig`]: one getter per setting, and the
//! quantities the planner derives from them.

use super::{HybridAStarConfig, MotionModel, SmootherConfig};

impl HybridAStarConfig {
    /// The minimum turning radius, metres.
    pub fn turning_radius(&self) -> f64 {
        self.turning_radius
    }

    /// Heading bins per turn.
    pub fn heading_bins(&self) -> usize {
        self.heading_bins
    }

    /// The primitive length if set (`None`: chosen from the map when planning).
    pub fn primitive_length(&self) -> Option<f64> {
        self.primitive_length
    }

    /// Curvatures per gear.
    pub fn curvatures(&self) -> usize {
        self.curvatures
    }

    /// The position bin side if set (`None`: chosen from the primitives).
    pub fn position_bin_size(&self) -> Option<f64> {
        self.position_bin_size
    }

    /// The motion model.
    pub fn motion_model(&self) -> MotionModel {
        self.motion_model
    }

    /// Cost per metre forward.
    pub fn forward_cost(&self) -> f64 {
        self.forward_cost
    }

    /// Cost per metre in reverse.
    pub fn reverse_cost(&self) -> f64 {
        self.reverse_cost
    }

    /// Cost per change of gear.
    pub fn direction_switch_cost(&self) -> f64 {
        self.direction_switch_cost
    }

    /// Relative extra cost of full-lock steering.
    pub fn steering_penalty(&self) -> f64 {
        self.steering_penalty
    }

    /// Relative extra cost of changing the curvature.
    pub fn steering_change_penalty(&self) -> f64 {
        self.steering_change_penalty
    }

    /// Weight and distance of the clearance cost.
    pub fn clearance_cost(&self) -> (f64, f64) {
        (self.clearance_cost, self.clearance_distance)
    }

    /// Nav2 Smac's cost penalty (0: off).
    pub fn cost_penalty(&self) -> f64 {
        self.cost_penalty
    }

    /// The heuristic's multiplier.
    pub fn heuristic_weight(&self) -> f64 {
        self.heuristic_weight
    }

    /// The 2-D heuristic grid's downsampling factor if set.
    pub fn heuristic_downsample(&self) -> Option<usize> {
        self.heuristic_downsample
    }

    /// Expansions between analytic shots (0: never).
    pub fn analytic_expansion_interval(&self) -> usize {
        self.analytic_expansion_interval
    }

    /// The smoother's settings, if smoothing is on.
    pub fn smoother(&self) -> Option<&SmootherConfig> {
        self.smoother.as_ref()
    }

    /// The sharpest curvature, `1 / R`.
    pub(crate) fn max_curvature(&self) -> f64 {
        1.0 / self.turning_radius
    }

    /// The cheapest cost per metre of any primitive: the heuristic's scale.
    pub(crate) fn min_cost_per_metre(&self) -> f64 {
        match self.motion_model {
            MotionModel::ReedsShepp => self.forward_cost.min(self.reverse_cost),
            MotionModel::Dubins => self.forward_cost,
        }
    }
}
