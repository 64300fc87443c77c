//! `serde` support for [`HybridAStarConfig`] and [`SmootherConfig`]: they
//! serialise as flat records of their fields; deserialising starts from
//! `Default` (so fields may be left out) and runs every `with_*` setter,
//! so a value a setter rejects is rejected with its message.

use serde::Deserialize;

use super::{HybridAStarConfig, MotionModel, SmootherConfig};
use crate::HybridAStarError;

/// Copies the named fields between two structs with the same field names.
macro_rules! copy_fields {
    ($from:expr, $to:ident { $($f:ident),* $(,)? }) => {{
        let from = $from;
        $to { $($f: from.$f,)* }
    }};
}

/// The serialised fields of a [`HybridAStarConfig`].
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct HybridAStarConfigRaw {
    turning_radius: f64,
    heading_bins: usize,
    primitive_length: Option<f64>,
    curvatures: usize,
    position_bin_size: Option<f64>,
    motion_model: MotionModel,
    forward_cost: f64,
    reverse_cost: f64,
    direction_switch_cost: f64,
    steering_penalty: f64,
    steering_change_penalty: f64,
    clearance_cost: f64,
    clearance_distance: f64,
    cost_penalty: f64,
    heuristic_weight: f64,
    heuristic_downsample: Option<usize>,
    analytic_expansion_interval: usize,
    analytic_expansion_radius: Option<f64>,
    analytic_expansion_max_length: Option<f64>,
    path_spacing: Option<f64>,
    record_tree: bool,
    smoother: Option<SmootherConfig>,
}

impl Default for HybridAStarConfigRaw {
    fn default() -> Self {
        copy_fields!(
            HybridAStarConfig::default(),
            HybridAStarConfigRaw {
                turning_radius,
                heading_bins,
                primitive_length,
                curvatures,
                position_bin_size,
                motion_model,
                forward_cost,
                reverse_cost,
                direction_switch_cost,
                steering_penalty,
                steering_change_penalty,
                clearance_cost,
                clearance_distance,
                cost_penalty,
                heuristic_weight,
                heuristic_downsample,
                analytic_expansion_interval,
                analytic_expansion_radius,
                analytic_expansion_max_length,
                path_spacing,
                record_tree,
                smoother,
            }
        )
    }
}

impl TryFrom<HybridAStarConfigRaw> for HybridAStarConfig {
    type Error = HybridAStarError;

    fn try_from(r: HybridAStarConfigRaw) -> Result<Self, Self::Error> {
        Ok(HybridAStarConfig::default()
            .with_turning_radius(r.turning_radius)?
            .with_heading_bins(r.heading_bins)?
            .with_primitive_length(r.primitive_length)?
            .with_curvatures(r.curvatures)?
            .with_position_bin_size(r.position_bin_size)?
            .with_motion_model(r.motion_model)
            .with_forward_cost(r.forward_cost)?
            .with_reverse_cost(r.reverse_cost)?
            .with_direction_switch_cost(r.direction_switch_cost)?
            .with_steering_penalty(r.steering_penalty)?
            .with_steering_change_penalty(r.steering_change_penalty)?
            .with_clearance_cost(r.clearance_cost, r.clearance_distance)?
            .with_cost_penalty(r.cost_penalty)?
            .with_heuristic_weight(r.heuristic_weight)?
            .with_heuristic_downsample(r.heuristic_downsample)?
            .with_analytic_expansion_interval(r.analytic_expansion_interval)
            .with_analytic_expansion_radius(r.analytic_expansion_radius)?
            .with_analytic_expansion_max_length(r.analytic_expansion_max_length)?
            .with_path_spacing(r.path_spacing)?
            .with_tree_recording(r.record_tree)
            .with_smoother(r.smoother))
    }
}

/// The serialised fields of a [`SmootherConfig`].
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct SmootherConfigRaw {
    iterations: usize,
    step: f64,
    w_obstacle: f64,
    w_curvature: f64,
    w_smooth: f64,
    obstacle_distance: f64,
}

impl Default for SmootherConfigRaw {
    fn default() -> Self {
        copy_fields!(
            SmootherConfig::default(),
            SmootherConfigRaw {
                iterations,
                step,
                w_obstacle,
                w_curvature,
                w_smooth,
                obstacle_distance,
            }
        )
    }
}

impl TryFrom<SmootherConfigRaw> for SmootherConfig {
    type Error = HybridAStarError;

    fn try_from(r: SmootherConfigRaw) -> Result<Self, Self::Error> {
        SmootherConfig::default()
            .with_iterations(r.iterations)?
            .with_step(r.step)?
            .with_weights(r.w_obstacle, r.w_curvature, r.w_smooth)?
            .with_obstacle_distance(r.obstacle_distance)
    }
}
