//! [`Capabilities`]: what a planner promises, declared by the planner.

/// What a planner promises about its plans, declared by the planner itself
/// ([`Planner::capabilities`](super::Planner::capabilities)), as OMPL's
/// `PlannerSpecs` are. The registry ([`PlannerEntry::capabilities`](super::PlannerEntry)),
/// the conformance suite, the experiments and the Python package read it,
/// so no list elsewhere says which planner does what.
///
/// Start from [`Capabilities::NONE`] and add what holds:
///
/// ```
/// use ddmr::occupancy_grid::Capabilities;
/// const RRT_LIKE: Capabilities = Capabilities::NONE.randomised().time_aware().footprint_aware();
/// assert!(RRT_LIKE.is_randomised() && !RRT_LIKE.is_complete());
/// assert_eq!(RRT_LIKE.names(), ["randomised", "time-aware", "footprint-aware"]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Capabilities {
    randomised: bool,
    anytime: bool,
    complete: bool,
    time_aware: bool,
    footprint_aware: bool,
    cost_aware: bool,
}

impl Capabilities {
    /// No promise: deterministic, one-shot, incomplete, static obstacles
    /// only, the robot's circumscribed disc, costs ignored.
    pub const NONE: Self = Self {
        randomised: false,
        anytime: false,
        complete: false,
        time_aware: false,
        footprint_aware: false,
        cost_aware: false,
    };

    /// It draws random numbers (from a caller-seeded generator: the same
    /// seed still gives the same plan).
    #[must_use]
    pub const fn randomised(mut self) -> Self {
        self.randomised = true;
        self
    }

    /// It keeps improving its path until a limit of the request stops it,
    /// so a longer time or iteration limit gives a path no longer than a
    /// shorter one's (RRT*, Informed RRT*).
    #[must_use]
    pub const fn anytime(mut self) -> Self {
        self.anytime = true;
        self
    }

    /// It is complete at its own resolution: on a static map it finds a
    /// path whenever its discretisation has one, and otherwise reports
    /// [`StopReason::Exhausted`](super::StopReason::Exhausted) (grid A*,
    /// Theta*, Hybrid A*). Probabilistically complete planners (RRT) are
    /// not.
    #[must_use]
    pub const fn complete(mut self) -> Self {
        self.complete = true;
        self
    }

    /// It checks moving obstacles at the times its path implies
    /// (`start_time + length / nominal_speed`), so its plan avoids where
    /// they will be rather than where they are.
    #[must_use]
    pub const fn time_aware(mut self) -> Self {
        self.time_aware = true;
        self
    }

    /// It checks the world's [`Footprint`](crate::Footprint) at each pose's
    /// heading ([`World::is_pose_free_at`](crate::World::is_pose_free_at)),
    /// so an oriented rectangle passes where only the rectangle fits;
    /// otherwise it plans the footprint's circumscribed disc.
    #[must_use]
    pub const fn footprint_aware(mut self) -> Self {
        self.footprint_aware = true;
        self
    }

    /// It can charge the world's cost layer ([`World::costmap`](crate::World::costmap))
    /// through a cost penalty in its configuration.
    #[must_use]
    pub const fn cost_aware(mut self) -> Self {
        self.cost_aware = true;
        self
    }

    /// See [`Capabilities::randomised`].
    pub const fn is_randomised(&self) -> bool {
        self.randomised
    }

    /// See [`Capabilities::anytime`].
    pub const fn is_anytime(&self) -> bool {
        self.anytime
    }

    /// See [`Capabilities::complete`].
    pub const fn is_complete(&self) -> bool {
        self.complete
    }

    /// See [`Capabilities::time_aware`].
    pub const fn is_time_aware(&self) -> bool {
        self.time_aware
    }

    /// See [`Capabilities::footprint_aware`].
    pub const fn is_footprint_aware(&self) -> bool {
        self.footprint_aware
    }

    /// See [`Capabilities::cost_aware`].
    pub const fn is_cost_aware(&self) -> bool {
        self.cost_aware
    }

    /// The names of the promises that hold, in the order of
    /// [`Capabilities::ALL_NAMES`], for tables and bindings.
    pub fn names(&self) -> Vec<&'static str> {
        let flags = [
            self.randomised,
            self.anytime,
            self.complete,
            self.time_aware,
            self.footprint_aware,
            self.cost_aware,
        ];
        Self::ALL_NAMES
            .iter()
            .zip(flags)
            .filter(|(_, on)| *on)
            .map(|(n, _)| *n)
            .collect()
    }

    /// Every capability's name, in declaration order.
    pub const ALL_NAMES: [&'static str; 6] = [
        "randomised",
        "anytime",
        "complete",
        "time-aware",
        "footprint-aware",
        "cost-aware",
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_builder_sets_exactly_its_own_flag() {
        let built = [
            Capabilities::NONE.randomised(),
            Capabilities::NONE.anytime(),
            Capabilities::NONE.complete(),
            Capabilities::NONE.time_aware(),
            Capabilities::NONE.footprint_aware(),
            Capabilities::NONE.cost_aware(),
        ];
        for (i, c) in built.iter().enumerate() {
            assert_eq!(c.names(), [Capabilities::ALL_NAMES[i]]);
        }
        assert!(Capabilities::NONE.names().is_empty());
        assert_eq!(Capabilities::default(), Capabilities::NONE);
        let all = built.iter().fold(Capabilities::NONE, |a, c| Capabilities {
            randomised: a.randomised | c.randomised,
            anytime: a.anytime | c.anytime,
            complete: a.complete | c.complete,
            time_aware: a.time_aware | c.time_aware,
            footprint_aware: a.footprint_aware | c.footprint_aware,
            cost_aware: a.cost_aware | c.cost_aware,
        });
        assert_eq!(all.names(), Capabilities::ALL_NAMES);
    }
}
