//! The analytic expansion: the obstacle-free Reeds-Shepp or Dubins curve
//! from an expanded state to the goal, and the goal region's slack that
//! keeps the curve-length heuristic a lower bound.

use core::f64::consts::{PI, TAU};

use ddmr_kinematics::{Pose2, angle_diff, normalize_angle};

use super::problem::{Problem, State};
use crate::collision::Verdict;
use crate::config::{HybridAStarConfig, MotionModel};
use crate::curve::{Chain, Run};
use crate::{dubins, reeds_shepp};

/// An analytic shot that reached the goal: its sample runs.
pub(super) struct Shot {
    pub(super) runs: [Run; 5],
    pub(super) count: usize,
    pub(super) target: Pose2,
}

impl MotionModel {
    /// The segments of the model's shortest curve (Reeds-Shepp or Dubins).
    pub(super) fn shortest_chain(self, from: Pose2, to: Pose2, r: f64) -> Option<Chain> {
        match self {
            Self::ReedsShepp => reeds_shepp::shortest_path(from, to, r).map(|p| p.chain),
            Self::Dubins => dubins::shortest_path(from, to, r).map(|p| p.chain),
        }
    }

    /// The length of the model's shortest curve.
    pub(super) fn shortest_length(self, from: Pose2, to: Pose2, r: f64) -> Option<f64> {
        match self {
            Self::ReedsShepp => reeds_shepp::shortest_length(from, to, r),
            Self::Dubins => dubins::shortest_length(from, to, r),
        }
    }

    /// The length of the model's shortest curve of the unit-radius problem.
    pub(super) fn unit_shortest_length(self, x: f64, y: f64, phi: f64) -> f64 {
        match self {
            Self::ReedsShepp => reeds_shepp::unit_shortest_length(x, y, phi),
            Self::Dubins => dubins::unit_shortest_length(x, y, phi),
        }
    }
}

impl Problem<'_, '_, '_> {
    /// The analytic curve from `node` to the goal, if it is collision-free,
    /// and whether (with waiting on) a candidate was clear of the static map
    /// but hit a moving obstacle.
    pub(super) fn analytic_shot(&self, node: &State) -> (Option<Shot>, bool) {
        let goal = self.request.goal;
        let mut targets = [goal, goal];
        let mut n = 1;
        if self.request.goal_heading_tolerance.is_none() {
            // Heading free: also aim along the line from the node to the goal.
            let bearing = libm::atan2(goal.y - node.pose.y, goal.x - node.pose.x);
            if angle_diff(bearing, goal.theta).abs() > 1e-9 {
                targets[1] = Pose2::new(goal.x, goal.y, bearing);
                n = 2;
            }
        }
        let r = self.config.turning_radius;
        let mut candidates: Vec<(f64, Chain, Pose2)> = targets[..n]
            .iter()
            .filter_map(|&t| {
                let chain = self.config.motion_model.shortest_chain(node.pose, t, r)?;
                Some((chain.length(), chain, t))
            })
            .collect();
        candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
        let t0 = self.state_time(node);
        let mut blocked = false;
        for (len, chain, target) in candidates {
            if self.config.analytic_expansion_max_length.is_some_and(|m| len > m) {
                continue;
            }
            let Ok((runs, count)) = chain.runs(self.spacing) else {
                continue;
            };
            if self.too_costly(&runs[..count]) {
                continue;
            }
            if self.waits.is_none() {
                if self.checker.runs_free(&runs[..count], t0) {
                    return (Some(Shot { runs, count, target }), false);
                }
                continue;
            }
            match self.checker.verdict(&runs[..count], t0) {
                Verdict::Free => return (Some(Shot { runs, count, target }), blocked),
                Verdict::Static => {}
                Verdict::Moving => blocked = true,
            }
        }
        (None, blocked)
    }
}

/// Nav2 Smac's default `analytic_expansion_max_cost`: with a cost penalty,
/// an analytic shot through a cell costlier than this is refused.
pub(super) const ANALYTIC_MAX_COST: u8 = 200;

impl Problem<'_, '_, '_> {
    /// With a cost penalty, whether a shot passes a sample costlier than
    /// [`ANALYTIC_MAX_COST`] and then a cheaper one: the shot is not charged
    /// its costs, so without this check one straight through a narrow,
    /// costly gap would end the search. Costlier samples are allowed only
    /// as the shot's final approach (a goal inside costly space). This is
    /// Nav2 Smac's rule (nav2_smac_planner's
    /// `AnalyticExpansion::getAnalyticPath`: with a sample above
    /// `analytic_expansion_max_cost`, scanning back from the goal, a sample
    /// above it after one at or below it fails the shot) with its default
    /// limit 200 and `analytic_expansion_max_cost_override` off.
    fn too_costly(&self, runs: &[Run]) -> bool {
        let Some((costs, _)) = self.costs else {
            return false;
        };
        let mut high = false;
        // Each run starts where the one before ends, the first at the
        // expanded state, which Nav2 does not check either.
        for run in runs {
            for k in 1..=run.count {
                let p = run.pose(k);
                let costly = costs.cost_at(ddmr_kinematics::Point::new(p.x, p.y)) > ANALYTIC_MAX_COST;
                if high && !costly {
                    return true;
                }
                high |= costly;
            }
        }
        false
    }
}

/// The largest obstacle-free curve length from a pose of the goal region
/// (within `tolerance` of the goal position and `heading_tolerance` of its
/// heading) to the goal, sampled on the region's boundary: any path ending
/// in the region is at most this much shorter than one ending at the goal.
pub(super) fn goal_region_slack(
    config: &HybridAStarConfig,
    goal: Pose2,
    tolerance: f64,
    heading_tolerance: f64,
) -> f64 {
    let r = config.turning_radius;
    let dh = heading_tolerance.min(PI);
    let len = |q: Pose2| config.motion_model.shortest_length(q, goal, r);
    let mut worst: f64 = 0.0;
    let rings: &[f64] = if tolerance > 0.0 { &[0.0, 0.5, 1.0] } else { &[0.0] };
    for &ring in rings {
        let dirs = if ring == 0.0 { 1 } else { 24 };
        for i in 0..dirs {
            let a = TAU * f64::from(i) / f64::from(dirs);
            for dth in [-dh, 0.0, dh] {
                let q = Pose2::new(
                    goal.x + ring * tolerance * libm::cos(a),
                    goal.y + ring * tolerance * libm::sin(a),
                    normalize_angle(goal.theta + dth),
                );
                if let Some(l) = len(q) {
                    worst = worst.max(l);
                }
            }
        }
    }
    worst
}
