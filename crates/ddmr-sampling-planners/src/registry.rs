//! This crate's planners as registry entries ([`PLANNERS`]): experiments
//! and bindings find them by id. Adding a planner to this crate is its own
//! file plus one line here.

use ddmr_occupancy_grid::{PlanError, PlannerEntry};

use crate::{BiRrt, BiRrtConfig, ConfigError, InformedRrtStar, Rrt, RrtConfig, RrtStar, RrtStarConfig};

/// A sampling planner's configuration with the settings' two distances.
macro_rules! with_distances {
    ($config:expr, $settings:expr) => {
        $config
            .with_max_connection_distance($settings.max_connection_distance())?
            .with_validation_distance($settings.validation_distance())?
    };
}

/// RRT, BiRRT, RRT*, k-nearest RRT* and Informed RRT* with their
/// documented defaults (MATLAB's goal bias and node limit, OMPL's rewire
/// factor) and the settings' distances.
pub const PLANNERS: &[PlannerEntry] = &[
    PlannerEntry::new("Rrt", "RRT", |s, seed| {
        Ok(Box::new(Rrt::with_seed(with_distances!(RrtConfig::default(), s), seed)))
    }),
    PlannerEntry::new("BiRrt", "BiRRT", |s, seed| {
        Ok(Box::new(BiRrt::with_seed(
            with_distances!(BiRrtConfig::default(), s),
            seed,
        )))
    }),
    PlannerEntry::new("RrtStar", "RRT*", |s, seed| {
        Ok(Box::new(RrtStar::with_seed(
            with_distances!(RrtStarConfig::default(), s),
            seed,
        )))
    }),
    PlannerEntry::new("RrtStarKNearest", "RRT* (k-nearest)", |s, seed| {
        Ok(Box::new(RrtStar::with_seed(
            with_distances!(RrtStarConfig::default(), s).with_k_nearest(true),
            seed,
        )))
    }),
    PlannerEntry::new("InformedRrtStar", "Informed RRT*", |s, seed| {
        Ok(Box::new(InformedRrtStar::with_seed(
            with_distances!(RrtStarConfig::default(), s),
            seed,
        )))
    }),
];

/// A configuration error is a planning parameter error.
impl From<ConfigError> for PlanError {
    fn from(e: ConfigError) -> Self {
        match e {
            ConfigError::Param(p) => PlanError::Param(p),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_occupancy_grid::{Planner, PlannerSettings, find_planner};

    fn settings() -> PlannerSettings {
        PlannerSettings::default()
            .with_validation_distance(0.05)
            .and_then(|s| s.with_max_connection_distance(1.0))
            .unwrap()
    }

    #[test]
    fn ids_are_unique_and_builds_apply_the_distances() {
        let mut ids: Vec<_> = PLANNERS.iter().map(|e| e.id).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), PLANNERS.len());
        let e = find_planner(&[PLANNERS], "RrtStar").unwrap();
        assert_eq!(e.label, "RRT*");
        let p = (e.build)(&settings(), 1).unwrap();
        assert_eq!(p.name(), "RRT*");
        // Settings are valid by construction; a bad distance is caught there.
        assert!(settings().with_validation_distance(-1.0).is_err());
    }

    #[test]
    fn the_planners_declare_what_they_do() {
        let one_shot = ["randomised", "time-aware", "footprint-aware"];
        let anytime = ["randomised", "anytime", "time-aware", "footprint-aware"];
        for e in PLANNERS {
            let expected: &[&str] = if e.id.contains("Star") { &anytime } else { &one_shot };
            assert_eq!(e.capabilities().names(), expected, "{}", e.id);
        }
        let first = RrtStarConfig::default().with_stop_at_first_solution(true);
        assert_eq!(RrtStar::with_seed(first, 0).capabilities().names(), one_shot);
        assert_eq!(InformedRrtStar::with_seed(first, 0).capabilities().names(), one_shot);
    }
}
