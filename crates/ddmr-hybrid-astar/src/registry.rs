//! This crate's planner as a registry entry ([`PLANNERS`]).

use ddmr_occupancy_grid::PlannerEntry;

use crate::{HybridAStar, HybridAStarConfig};

/// Hybrid A* with its documented defaults (MATLAB's `plannerHybridAStar`
/// and Nav2 Smac's costs, Reeds-Shepp motion), and the same with the wait
/// primitive on (`HybridAStarWait`: 0.5 s waits, at most 10 s in all). It
/// checks the world's footprint (a disc, or an oriented polygon at each
/// pose's heading) and samples its primitives at the map resolution, so it
/// ignores the settings' validation and connection distances.
pub const PLANNERS: &[PlannerEntry] = &[HYBRID_ASTAR, HYBRID_ASTAR_WAIT];

/// Hybrid A* with its defaults: it never waits.
pub const HYBRID_ASTAR: PlannerEntry = PlannerEntry::new("HybridAStar", "HA*", |_, _| {
    Ok(Box::new(HybridAStar::new(HybridAStarConfig::default())))
});

/// Hybrid A* with the wait primitive: waits of [`WAIT_STEP`] s, at most
/// [`MAX_WAIT`] s in all, the other settings the defaults.
pub const HYBRID_ASTAR_WAIT: PlannerEntry = PlannerEntry::new("HybridAStarWait", "HA* (waits)", |_, _| {
    Ok(Box::new(HybridAStar::new(waiting())))
});

/// The wait step of [`HYBRID_ASTAR_WAIT`], seconds.
pub const WAIT_STEP: f64 = 0.5;

/// The total waiting cap of [`HYBRID_ASTAR_WAIT`], seconds.
pub const MAX_WAIT: f64 = 10.0;

/// The defaults with waits of [`WAIT_STEP`] up to [`MAX_WAIT`] (valid
/// values, as the tests check through the setters).
fn waiting() -> HybridAStarConfig {
    HybridAStarConfig {
        wait_step: Some(WAIT_STEP),
        max_wait: MAX_WAIT,
        ..HybridAStarConfig::default()
    }
}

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
        let w = &PLANNERS[1];
        assert_eq!((w.id, w.label), ("HybridAStarWait", "HA* (waits)"));
        assert_eq!(w.capabilities().names(), e.capabilities().names());
        let p = (w.build)(&PlannerSettings::default(), 3).unwrap();
        assert_eq!(p.name(), "Hybrid A* (waits)");
        let checked = HybridAStarConfig::default()
            .with_wait_step(Some(WAIT_STEP))
            .and_then(|c| c.with_max_wait(MAX_WAIT))
            .unwrap();
        assert_eq!(waiting(), checked);
    }
}
