//! `Path`, `Plan`, `PlanStats` and `Planner`: every registered planner,
//! configured by keyword arguments.

mod path;
mod plan;
mod planner;
mod registry;

pub(crate) use path::PyPath;
pub(crate) use plan::{PyPlan, PyPlanStats};
pub(crate) use planner::PyPlanner;
pub(crate) use registry::planners;
