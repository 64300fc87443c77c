//! The planner registries the bindings build planners from, `planners()`
//! listing them, and the `Sync` wrapper a registry planner is kept in.

use ddmr_occupancy_grid::{PlanRequest, Planner, PlannerEntry, STRAIGHT_LINE};
use pyo3::prelude::*;

/// Every registry the bindings build planners from, in this order: the
/// workspace's one registry ([`ddmr_planners::REGISTRIES`]), then the
/// straight-line baseline.
pub(super) fn registries() -> [&'static [PlannerEntry]; 4] {
    const BASELINE: &[PlannerEntry] = &[STRAIGHT_LINE];
    let [a, b, c] = ddmr_planners::REGISTRIES;
    [a, b, c, BASELINE]
}

/// A boxed registry planner that can also be shared (`Sync`) while its
/// `plan` runs without the GIL: a registry planner is `Send` only, so it is
/// kept behind a mutex that only `plan` (holding `&mut self`) locks.
pub(super) struct Shared {
    pub(super) planner: std::sync::Mutex<Box<dyn Planner + Send>>,
    pub(super) name: String,
}

impl Planner for Shared {
    fn plan(
        &mut self,
        request: &PlanRequest<'_>,
    ) -> std::result::Result<ddmr_occupancy_grid::Plan, ddmr_occupancy_grid::PlanError> {
        match self.planner.get_mut() {
            Ok(p) => p.plan(request),
            Err(poisoned) => poisoned.into_inner().plan(request),
        }
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn capabilities(&self) -> ddmr_occupancy_grid::Capabilities {
        match self.planner.lock() {
            Ok(p) => p.capabilities(),
            Err(poisoned) => poisoned.into_inner().capabilities(),
        }
    }
}

/// Every registered planner as ``(id, label, randomised)`` tuples, in
/// registry order (sampling planners, Hybrid A*, grid A* and Theta*, the
/// straight-line baseline).
#[pyfunction]
pub(crate) fn planners() -> Vec<(&'static str, &'static str, bool)> {
    registries()
        .iter()
        .flat_map(|r| r.iter())
        .map(|e| (e.id, e.label, e.capabilities().is_randomised()))
        .collect()
}
