//! [`StraightLine`]: the baseline planner.

use ddmr_kinematics::Path;

use super::{Capabilities, Plan, PlanRequest, PlanStats, Planner, StopReason};
use crate::error::PlanError;

/// The simplest [`Planner`]: the straight segment from start to goal,
/// checked with [`World::segment_is_free_at`](crate::World::segment_is_free_at) at the request's timing. A
/// baseline for experiments and a reference implementation of the trait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    validation_distance: f64,
}

impl StraightLine {
    /// A straight-line planner checking states every `validation_distance`
    /// metres (the paper uses 0.01 m in world 1 and 1 m in world 2).
    ///
    /// # Errors
    /// [`PlanError::Param`] for a
    /// validation distance that is not positive and finite.
    pub fn new(validation_distance: f64) -> Result<Self, PlanError> {
        let validation_distance = ddmr_kinematics::validate::positive(
            "validation_distance",
            validation_distance,
            "pass the distance in metres between checked states",
        )?;
        Ok(Self { validation_distance })
    }
}

impl Planner for StraightLine {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let clock = std::time::Instant::now();
        request.validate()?;
        let (a, b) = (request.start_point(), request.goal_point());
        let t_b = request.time_at((b - a).norm());
        let mut stats = PlanStats {
            iterations: 1,
            nodes: 1,
            ..PlanStats::default()
        };
        if !request
            .world
            .segment_is_free_at(a, request.start_time, b, t_b, self.validation_distance)
        {
            stats.wall_time = clock.elapsed();
            return Err(PlanError::no_path(StopReason::Blocked, stats));
        }
        stats.nodes = 2;
        stats.tree_edges.push((a, b));
        let path = Path::from_points(&[a, b], request.start_time, request.nominal_speed)?;
        stats.wall_time = clock.elapsed();
        Ok(Plan::new(path, stats))
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities::NONE.time_aware()
    }

    fn name(&self) -> &str {
        "straight-line"
    }
}
