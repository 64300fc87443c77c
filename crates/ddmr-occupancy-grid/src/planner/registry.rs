//! Planner registries: each planner crate lists its planners once, as
//! [`PlannerEntry`] values, and experiments, benchmarks and bindings build
//! them by id instead of matching on a closed enum.
//!
//! ```
//! use ddmr::occupancy_grid::{PlannerEntry, PlannerSettings, STRAIGHT_LINE, find_planner};
//! # fn main() -> Result<(), ddmr::occupancy_grid::PlanError> {
//! let registry: &[&[PlannerEntry]] = &[&[STRAIGHT_LINE]];
//! let entry = find_planner(registry, "StraightLine").expect("registered");
//! let settings = PlannerSettings::default().with_validation_distance(0.05)?;
//! let planner = (entry.build)(&settings, 7)?;
//! assert_eq!(planner.name(), "straight-line");
//! # Ok(()) }
//! ```

use ddmr_kinematics::validate;

use super::{Capabilities, Planner, StraightLine};
use crate::error::PlanError;

/// What a caller fixes for every planner it builds from a registry: the
/// per-world distances. Planner-specific settings are each entry's
/// documented defaults. The defaults are the paper's world 1 (0.01 m
/// validation distance, 1 m connection distance).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "crate::serde_raw::PlannerSettingsRaw"))]
pub struct PlannerSettings {
    validation_distance: f64,
    max_connection_distance: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            validation_distance: 0.01,
            max_connection_distance: 1.0,
        }
    }
}

impl PlannerSettings {
    /// Spacing of collision checks along an edge or primitive, metres.
    ///
    /// # Errors
    /// [`PlanError::Param`] unless positive and finite.
    pub fn with_validation_distance(mut self, metres: f64) -> Result<Self, PlanError> {
        self.validation_distance = validate::positive(
            "validation_distance",
            metres,
            "pass the spacing of collision checks in metres",
        )?;
        Ok(self)
    }

    /// Longest straight edge a sampling planner may grow, metres (planners
    /// without straight edges ignore it).
    ///
    /// # Errors
    /// [`PlanError::Param`] unless positive and finite.
    pub fn with_max_connection_distance(mut self, metres: f64) -> Result<Self, PlanError> {
        self.max_connection_distance = validate::positive(
            "max_connection_distance",
            metres,
            "pass the longest edge in metres (the paper uses 1 m)",
        )?;
        Ok(self)
    }

    /// Spacing of collision checks, metres.
    pub fn validation_distance(&self) -> f64 {
        self.validation_distance
    }

    /// Longest straight edge, metres.
    pub fn max_connection_distance(&self) -> f64 {
        self.max_connection_distance
    }
}

/// Builds a registered planner for `settings`, seeded with `seed` (a
/// deterministic planner ignores the seed).
pub type BuildPlanner = fn(&PlannerSettings, u64) -> Result<Box<dyn Planner + Send>, PlanError>;

/// One registered planner.
#[derive(Clone, Copy)]
#[non_exhaustive]
pub struct PlannerEntry {
    /// Stable identifier, used as the key in result files (`"Rrt"`,
    /// `"HybridAStar"`): never change it once published.
    pub id: &'static str,
    /// Short name for tables and plots (`"RRT"`, `"HA*"`).
    pub label: &'static str,
    /// The constructor.
    pub build: BuildPlanner,
}

impl PlannerEntry {
    /// An entry; see the fields.
    pub const fn new(id: &'static str, label: &'static str, build: BuildPlanner) -> Self {
        Self { id, label, build }
    }

    /// What the planner declares it does ([`Planner::capabilities`]) when
    /// built with the default [`PlannerSettings`]: the registry keeps no
    /// copy of its own, so the declaration has one home, the planner.
    /// [`Capabilities::NONE`] if the default settings do not build it.
    pub fn capabilities(&self) -> Capabilities {
        (self.build)(&PlannerSettings::default(), 0).map_or(Capabilities::NONE, |p| p.capabilities())
    }

    /// A file-name-friendly form of the label: lower case, `*` spelt
    /// `star`, every other run of characters that are not ASCII letters or
    /// digits one `_` (`"RRT*"` -> `"rrtstar"`, `"RRT* (k-nearest)"` ->
    /// `"rrtstar_k_nearest"`).
    pub fn slug(&self) -> String {
        let mut slug = String::with_capacity(self.label.len() + 8);
        for c in self.label.replace('*', "star").chars() {
            if c.is_ascii_alphanumeric() {
                slug.push(c.to_ascii_lowercase());
            } else if !slug.is_empty() && !slug.ends_with('_') {
                slug.push('_');
            }
        }
        while slug.ends_with('_') {
            slug.pop();
        }
        slug
    }
}

impl std::fmt::Debug for PlannerEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlannerEntry")
            .field("id", &self.id)
            .field("label", &self.label)
            .field("capabilities", &self.capabilities())
            .finish_non_exhaustive()
    }
}

/// The baseline [`StraightLine`] planner's entry (not part of the paper's
/// comparisons).
pub const STRAIGHT_LINE: PlannerEntry = PlannerEntry::new("StraightLine", "straight", |s, _| {
    Ok(Box::new(StraightLine::new(s.validation_distance())?))
});

/// The entry with `id` in any of `registries`, searched in order.
pub fn find_planner<'a>(registries: &[&'a [PlannerEntry]], id: &str) -> Option<&'a PlannerEntry> {
    registries.iter().flat_map(|r| r.iter()).find(|e| e.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_and_settings() {
        let reg: &[&[PlannerEntry]] = &[&[STRAIGHT_LINE]];
        assert!(find_planner(reg, "Nope").is_none());
        assert_eq!(find_planner(reg, "StraightLine").map(|e| e.label), Some("straight"));
        let d = PlannerSettings::default();
        assert!(d.with_validation_distance(0.0).is_err());
        assert!(d.with_max_connection_distance(f64::NAN).is_err());
        let s = d.with_validation_distance(0.2).unwrap();
        assert_eq!((s.validation_distance(), s.max_connection_distance()), (0.2, 1.0));
        let rrt_star = PlannerEntry::new("RrtStar", "RRT*", STRAIGHT_LINE.build);
        assert_eq!(rrt_star.slug(), "rrtstar");
        for (label, slug) in [
            ("RRT* (k-nearest)", "rrtstar_k_nearest"),
            ("grid A*", "grid_astar"),
            ("Informed RRT*", "informed_rrtstar"),
            (" (odd)  label! ", "odd_label"),
        ] {
            assert_eq!(PlannerEntry::new("X", label, STRAIGHT_LINE.build).slug(), slug);
        }
        assert!(format!("{rrt_star:?}").contains("RrtStar"));
    }
}
