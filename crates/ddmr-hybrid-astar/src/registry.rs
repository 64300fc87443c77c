//! This crate's planner as a registry entry ([`PLANNERS`]).

use ddmr_occupancy_grid::PlannerEntry;

use crate::{HybridAStar, HybridAStarConfig};

/// Hybrid A* with its documented defaults (MATLAB's `plannerHybridAStar`
/// and Nav2 Smac's costs, Reeds-Shepp motion). It checks the world's
/// footprint (a disc, or an oriented polygon at each pose's heading) and
/// samples its primitives at the map resolution, so it ignores the
/// settings' validation and connection distances.
pub const PLANNERS: &[PlannerEntry] = &[PlannerEntry::new("HybridAStar", "HA*", |_, _| {
    Ok(Box::new(HybridAStar::new(HybridAStarConfig::default())))
})];

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_occupancy_grid::PlannerSettings;

    #[test]
    fn the_entry_builds_the_default_planner() {
        let e = &PLANNERS[0];
        assert_eq!((e.id, e.label), ("HybridAStar", "HA*"));
        assert_eq!(
            e.capabilities().names(),
            ["complete", "time-aware", "footprint-aware", "cost-aware"]
        );
        let p = (e.build)(
            &PlannerSettings::default()
                .with_validation_distance(0.01)
                .and_then(|s| s.with_max_connection_distance(1.0))
                .unwrap(),
            3,
        )
        .unwrap();
        assert_eq!(p.name(), "Hybrid A*");
    }
}
