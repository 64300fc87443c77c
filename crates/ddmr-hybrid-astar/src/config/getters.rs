//! The read side of [`HybridAStarConfig`] that `settings!` does not
//! generate: the getters of the clearance cost (two settings) and of the
//! smoother (lent), and the quantities the planner derives from the settings.

use super::{HybridAStarConfig, MotionModel, SmootherConfig};

impl HybridAStarConfig {
    /// Weight and distance of the clearance cost (two settings, set together
    /// by [`with_clearance_cost`](Self::with_clearance_cost)).
    pub fn clearance_cost(&self) -> (f64, f64) {
        (self.clearance_cost, self.clearance_distance)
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
