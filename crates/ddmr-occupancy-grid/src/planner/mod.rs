//! The `Planner` trait shared by every planner, with its request
//! ([`PlanRequest`], [`PlanLimits`]), result ([`Plan`], [`PlanStats`],
//! [`StopReason`]), the planner registry types and the baseline
//! [`StraightLine`] planner. The path type is the workspace's one
//! [`Path`](ddmr_kinematics::Path).

mod capabilities;
mod plan;
mod registry;
mod request;
mod straight;

pub use capabilities::Capabilities;
pub use plan::{Plan, PlanStats, StopReason};
pub use registry::{BuildPlanner, PlannerEntry, PlannerSettings, STRAIGHT_LINE, find_planner};
pub use request::{PlanLimits, PlanRequest};
pub use straight::StraightLine;

use crate::error::PlanError;

/// A path planner: turns a [`PlanRequest`] into a [`Plan`].
///
/// Randomised planners own their `rand_chacha::ChaCha8Rng` (seeded by the
/// caller at construction), so `plan` takes `&mut self` and the same seed
/// gives the same plan.
pub trait Planner {
    /// Plans from `request.start` to `request.goal` in `request.world`.
    ///
    /// # Errors
    /// [`PlanError`]: an invalid request (see [`PlanRequest::validate`]) or
    /// [`PlanError::NoPathFound`] when the limits are reached.
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError>;

    /// A short name for tables and plots.
    fn name(&self) -> &str {
        "planner"
    }

    /// What this planner promises ([`Capabilities`]); none by default.
    /// The registry, the conformance suite, the experiments and the
    /// Python package read it.
    fn capabilities(&self) -> Capabilities {
        Capabilities::NONE
    }
}

/// A boxed planner plans like the planner inside, so a navigator or an
/// experiment can hold `Box<dyn Planner + Send>` chosen at run time.
impl<P: Planner + ?Sized> Planner for Box<P> {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        (**self).plan(request)
    }

    fn name(&self) -> &str {
        (**self).name()
    }

    fn capabilities(&self) -> Capabilities {
        (**self).capabilities()
    }
}

/// A planner borrowed mutably plans like the planner itself.
impl<P: Planner + ?Sized> Planner for &mut P {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        (**self).plan(request)
    }

    fn name(&self) -> &str {
        (**self).name()
    }

    fn capabilities(&self) -> Capabilities {
        (**self).capabilities()
    }
}

#[cfg(test)]
mod tests;
