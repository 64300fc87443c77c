//! Every planner of the workspace behind one registry.
//!
//! Each planner crate lists its planners once, as
//! [`PlannerEntry`] values ([`ddmr_sampling_planners::PLANNERS`],
//! [`ddmr_hybrid_astar::PLANNERS`], [`ddmr_grid_planners::PLANNERS`]);
//! [`REGISTRIES`] joins them in one fixed order, and the experiments, the
//! examples and the Python package read it. A planner registered in one of
//! those crates appears everywhere with no other change; a new planner
//! crate adds its list to [`REGISTRIES`].
//!
//! Each entry builds its planner by id from shared [`PlannerSettings`] and a
//! seed, and reports what the planner declares it does
//! ([`PlannerEntry::capabilities`]):
//!
//! ```
//! use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, PlannerSettings, Point, Pose2, World};
//! use ddmr::planners::{find, planners};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let world = World::new(OccupancyGrid::new(40, 40, 0.25, Point::origin())?, 0.3)?;
//! let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 9.0, 0.0));
//! let settings = PlannerSettings::default();
//! for entry in planners() {
//!     let mut planner = (entry.build)(&settings, 7)?;
//!     let path = planner.plan(&request)?.path;
//!     // Every path ends near the goal, and none is shorter than the
//!     // straight line to where it ends.
//!     let (first, last) = (path.first().position(), path.last().position());
//!     assert!((last - Point::new(9.0, 9.0)).norm() < 0.5, "{}", entry.id);
//!     assert!(path.length() >= (last - first).norm() - 1e-9, "{}", entry.id);
//! }
//! let theta = find("ThetaStar").ok_or("registered")?;
//! assert!(theta.capabilities().is_complete() && !theta.capabilities().is_randomised());
//! # Ok(()) }
//! ```

use ddmr_occupancy_grid::{PlannerEntry, find_planner};

#[doc(no_inline)]
pub use ddmr_occupancy_grid::{Capabilities, PlannerSettings};

/// Every planner crate's registry, in this order: the sampling planners,
/// Hybrid A*, the grid planners. The order is that of the experiments'
/// tables after the paper's three planners.
pub const REGISTRIES: [&[PlannerEntry]; 3] = [
    ddmr_sampling_planners::PLANNERS,
    ddmr_hybrid_astar::PLANNERS,
    ddmr_grid_planners::PLANNERS,
];

/// Every registered planner, in [`REGISTRIES`] order.
pub fn planners() -> impl Iterator<Item = &'static PlannerEntry> {
    REGISTRIES.into_iter().flatten()
}

/// The registered planner with `id`, if any.
pub fn find(id: &str) -> Option<&'static PlannerEntry> {
    find_planner(&REGISTRIES, id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_and_found() {
        let mut ids: Vec<&str> = planners().map(|e| e.id).collect();
        let n = ids.len();
        assert_eq!(n, REGISTRIES.iter().map(|r| r.len()).sum::<usize>());
        for id in &ids {
            assert_eq!(find(id).map(|e| e.id), Some(*id));
        }
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), n, "duplicate ids");
        assert!(find("NoSuchPlanner").is_none());
    }
}
