//! Planner configurations, built and validated by builders.
//!
//! The parameter names follow MATLAB's `plannerRRT`/`plannerBiRRT`
//! (`MaxConnectionDistance`, `MaxIterations`, `MaxNumTreeNodes`, `GoalBias`,
//! `EnableConnectHeuristic`) and the validator's `ValidationDistance`, so the
//! paper's settings (section IV.D: 1 m connection distance, 0.01 m validation
//! distance in world 1 and 1 m in world 2) carry over one to one.
//!
//! Every builder validates in [`build`](RrtConfigBuilder::build): a
//! non-positive or non-finite distance, a bias outside [0, 1] or a zero count
//! is a [`ConfigError`] that names the field.

use std::time::Duration;

use ddmr_kinematics::validate;

use crate::ConfigError;

/// Fields shared by the three planners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Common {
    pub(crate) max_connection_distance: f64,
    pub(crate) validation_distance: f64,
    pub(crate) max_iterations: usize,
    pub(crate) max_nodes: usize,
    pub(crate) max_wall_time: Option<Duration>,
    pub(crate) shortcut: bool,
}

impl Default for Common {
    fn default() -> Self {
        Self {
            max_connection_distance: 1.0,
            validation_distance: 0.01,
            max_iterations: 10_000,
            max_nodes: 10_000,
            max_wall_time: None,
            shortcut: false,
        }
    }
}

impl Common {
    fn validate(&self) -> Result<(), ConfigError> {
        positive(
            "max_connection_distance",
            self.max_connection_distance,
            "it is the longest edge the tree may grow (the paper uses 1 m)",
        )?;
        positive(
            "validation_distance",
            self.validation_distance,
            "it is the spacing of collision checks along an edge (the paper uses 0.01 m or 1 m)",
        )?;
        count(
            "max_iterations",
            self.max_iterations,
            "MATLAB's default is 10000; raise it for large maps",
        )?;
        count(
            "max_nodes",
            self.max_nodes,
            "MATLAB's default MaxNumTreeNodes is 10000; it bounds each tree's size",
        )?;
        if self.max_wall_time == Some(Duration::ZERO) {
            return Err(ConfigError::ZeroWallTime);
        }
        Ok(())
    }
}

fn positive(field: &'static str, value: f64, hint: &'static str) -> Result<(), ConfigError> {
    validate::positive(field, value, hint)?;
    Ok(())
}

fn probability(field: &'static str, value: f64) -> Result<(), ConfigError> {
    validate::in_range(
        field,
        value,
        0.0,
        1.0,
        "it is a probability (0.05 is MATLAB's and OMPL's default)",
    )?;
    Ok(())
}

fn count(field: &'static str, value: usize, hint: &'static str) -> Result<(), ConfigError> {
    validate::count_at_least(field, value, 1, hint)?;
    Ok(())
}

/// Builder setters for the shared fields.
macro_rules! common_setters {
    () => {
        /// Longest edge the tree may grow, in metres (MATLAB's
        /// `MaxConnectionDistance`, OMPL's `range`); default 1 m as in the
        /// paper. Must be positive and finite.
        #[must_use]
        pub fn max_connection_distance(mut self, metres: f64) -> Self {
            self.common.max_connection_distance = metres;
            self
        }

        /// Spacing of the collision checks along an edge, in metres
        /// (MATLAB's `ValidationDistance`); default 0.01 m as in the paper's
        /// world 1. Must be positive and finite.
        #[must_use]
        pub fn validation_distance(mut self, metres: f64) -> Self {
            self.common.validation_distance = metres;
            self
        }

        /// Most iterations (samples drawn) per plan; default 10 000
        /// (MATLAB's `MaxIterations`). A request's own
        /// [`PlanLimits`](occupancy_grid::PlanLimits) can lower it further.
        #[must_use]
        pub fn max_iterations(mut self, iterations: usize) -> Self {
            self.common.max_iterations = iterations;
            self
        }

        /// Most nodes per tree, root included; default 10 000 (MATLAB's
        /// `MaxNumTreeNodes`). Growth stops when a tree is full.
        #[must_use]
        pub fn max_nodes(mut self, nodes: usize) -> Self {
            self.common.max_nodes = nodes;
            self
        }

        /// Wall-time limit per plan; default `None` (no limit). A request's
        /// own limit, when shorter, wins. A time limit makes the result
        /// depend on the machine's speed, so leave it off where bit-for-bit
        /// reproducibility matters.
        #[must_use]
        pub fn max_wall_time(mut self, limit: Option<std::time::Duration>) -> Self {
            self.common.max_wall_time = limit;
            self
        }

        /// Post-process the path by greedy space-time shortcutting; default
        /// off, since the paper compares raw lengths. From each kept point
        /// the path jumps to the farthest later point whose straight
        /// connection is free at the times the robot would now get there
        /// (split into pieces no longer than the connection distance); if
        /// moving obstacles make that impossible, the raw path is kept.
        /// [`Plan::raw_length`](occupancy_grid::Plan) always reports the
        /// length before shortcutting.
        #[must_use]
        pub fn shortcut(mut self, on: bool) -> Self {
            self.common.shortcut = on;
            self
        }
    };
}

/// Getters for the shared fields.
macro_rules! common_getters {
    () => {
        /// Longest edge the tree may grow, in metres.
        pub fn max_connection_distance(&self) -> f64 {
            self.common.max_connection_distance
        }

        /// Spacing of the collision checks along an edge, in metres.
        pub fn validation_distance(&self) -> f64 {
            self.common.validation_distance
        }

        /// Most iterations per plan.
        pub fn max_iterations(&self) -> usize {
            self.common.max_iterations
        }

        /// Most nodes per tree.
        pub fn max_nodes(&self) -> usize {
            self.common.max_nodes
        }

        /// Wall-time limit per plan, if any.
        pub fn max_wall_time(&self) -> Option<std::time::Duration> {
            self.common.max_wall_time
        }

        /// Whether the path is shortcut after planning.
        pub fn shortcut(&self) -> bool {
            self.common.shortcut
        }
    };
}

/// Configuration of [`Rrt`](crate::Rrt), built by [`RrtConfig::builder`].
///
/// ```
/// use sampling_planners::{ConfigError, RrtConfig};
/// let config = RrtConfig::builder().max_connection_distance(1.0).goal_bias(0.1).build()?;
/// assert_eq!(config.goal_bias(), 0.1);
/// assert!(matches!(
///     RrtConfig::builder().goal_bias(1.5).build(),
///     Err(ConfigError::Param(e)) if e.name == "goal_bias"
/// ));
/// # Ok::<(), ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConfig {
    pub(crate) common: Common,
    pub(crate) goal_bias: f64,
}

impl Default for RrtConfig {
    /// The paper's world-1 settings: 1 m connections, 0.01 m validation,
    /// goal bias 0.05 (MATLAB's default), 10 000 iterations and nodes, no
    /// shortcutting.
    fn default() -> Self {
        Self {
            common: Common::default(),
            goal_bias: 0.05,
        }
    }
}

impl RrtConfig {
    /// A builder starting from [`RrtConfig::default`].
    pub fn builder() -> RrtConfigBuilder {
        let d = Self::default();
        RrtConfigBuilder {
            common: d.common,
            goal_bias: d.goal_bias,
        }
    }

    common_getters!();

    /// Probability of sampling the goal instead of a uniform point.
    pub fn goal_bias(&self) -> f64 {
        self.goal_bias
    }
}

/// Builder of [`RrtConfig`]; [`build`](Self::build) validates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConfigBuilder {
    common: Common,
    goal_bias: f64,
}

impl RrtConfigBuilder {
    common_setters!();

    /// Probability of sampling the goal instead of a uniform point
    /// (MATLAB's `GoalBias`, OMPL's `goal_bias`); default 0.05. Must lie in
    /// [0, 1].
    #[must_use]
    pub fn goal_bias(mut self, probability: f64) -> Self {
        self.goal_bias = probability;
        self
    }

    /// Validates and returns the configuration.
    ///
    /// # Errors
    /// [`ConfigError`] naming the first invalid field.
    pub fn build(self) -> Result<RrtConfig, ConfigError> {
        self.common.validate()?;
        probability("goal_bias", self.goal_bias)?;
        Ok(RrtConfig {
            common: self.common,
            goal_bias: self.goal_bias,
        })
    }
}

/// Configuration of [`BiRrt`](crate::BiRrt), built by [`BiRrtConfig::builder`].
///
/// ```
/// use sampling_planners::{BiRrtConfig, ConfigError};
/// let config = BiRrtConfig::builder().validation_distance(1.0).connect_heuristic(false).build()?;
/// assert!(!config.connect_heuristic());
/// assert!(matches!(
///     BiRrtConfig::builder().max_connection_distance(-1.0).build(),
///     Err(ConfigError::Param(e)) if e.name == "max_connection_distance"
/// ));
/// # Ok::<(), ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiRrtConfig {
    pub(crate) common: Common,
    pub(crate) connect_heuristic: bool,
}

impl Default for BiRrtConfig {
    /// The paper's world-1 settings (1 m connections, 0.01 m validation),
    /// 10 000 iterations and nodes per tree, and the greedy connect heuristic
    /// on, as in RRT-Connect (Kuffner and LaValle 2000) and OMPL's
    /// `RRTConnect`. (MATLAB's `EnableConnectHeuristic` defaults to off.)
    fn default() -> Self {
        Self {
            common: Common::default(),
            connect_heuristic: true,
        }
    }
}

impl BiRrtConfig {
    /// A builder starting from [`BiRrtConfig::default`].
    pub fn builder() -> BiRrtConfigBuilder {
        let d = Self::default();
        BiRrtConfigBuilder {
            common: d.common,
            connect_heuristic: d.connect_heuristic,
        }
    }

    common_getters!();

    /// Whether the other tree greedily extends until it reaches the new node
    /// or is trapped (CONNECT), rather than by one step (EXTEND).
    pub fn connect_heuristic(&self) -> bool {
        self.connect_heuristic
    }
}

/// Builder of [`BiRrtConfig`]; [`build`](Self::build) validates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiRrtConfigBuilder {
    common: Common,
    connect_heuristic: bool,
}

impl BiRrtConfigBuilder {
    common_setters!();

    /// Greedy CONNECT (on, the default) or a single EXTEND step (off) when
    /// the second tree grows toward the first tree's new node (MATLAB's
    /// `EnableConnectHeuristic`).
    #[must_use]
    pub fn connect_heuristic(mut self, on: bool) -> Self {
        self.connect_heuristic = on;
        self
    }

    /// Validates and returns the configuration.
    ///
    /// # Errors
    /// [`ConfigError`] naming the first invalid field.
    pub fn build(self) -> Result<BiRrtConfig, ConfigError> {
        self.common.validate()?;
        Ok(BiRrtConfig {
            common: self.common,
            connect_heuristic: self.connect_heuristic,
        })
    }
}

/// Configuration of [`RrtStar`](crate::RrtStar), built by [`RrtStarConfig::builder`].
///
/// ```
/// use sampling_planners::{ConfigError, RrtStarConfig};
/// let config = RrtStarConfig::builder().max_iterations(2000).stop_at_first_solution(true).build()?;
/// assert!(config.stop_at_first_solution());
/// assert!(matches!(
///     RrtStarConfig::builder().rewire_factor(0.0).build(),
///     Err(ConfigError::Param(e)) if e.name == "rewire_factor"
/// ));
/// # Ok::<(), ConfigError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtStarConfig {
    pub(crate) common: Common,
    pub(crate) goal_bias: f64,
    pub(crate) rewire_factor: f64,
    pub(crate) stop_at_first_solution: bool,
}

impl Default for RrtStarConfig {
    /// The RRT defaults plus rewire factor 1.1 (OMPL's default) and the
    /// search running until its limits.
    fn default() -> Self {
        Self {
            common: Common::default(),
            goal_bias: 0.05,
            rewire_factor: 1.1,
            stop_at_first_solution: false,
        }
    }
}

impl RrtStarConfig {
    /// A builder starting from [`RrtStarConfig::default`].
    pub fn builder() -> RrtStarConfigBuilder {
        let d = Self::default();
        RrtStarConfigBuilder {
            common: d.common,
            goal_bias: d.goal_bias,
            rewire_factor: d.rewire_factor,
            stop_at_first_solution: d.stop_at_first_solution,
        }
    }

    common_getters!();

    /// Probability of sampling the goal instead of a uniform point.
    pub fn goal_bias(&self) -> f64 {
        self.goal_bias
    }

    /// Multiplier on the smallest asymptotically optimal rewiring constant.
    pub fn rewire_factor(&self) -> f64 {
        self.rewire_factor
    }

    /// Whether the search stops at its first solution.
    pub fn stop_at_first_solution(&self) -> bool {
        self.stop_at_first_solution
    }
}

/// Builder of [`RrtStarConfig`]; [`build`](Self::build) validates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtStarConfigBuilder {
    common: Common,
    goal_bias: f64,
    rewire_factor: f64,
    stop_at_first_solution: bool,
}

impl RrtStarConfigBuilder {
    common_setters!();

    /// Probability of sampling the goal instead of a uniform point; default
    /// 0.05. Must lie in [0, 1].
    #[must_use]
    pub fn goal_bias(mut self, probability: f64) -> Self {
        self.goal_bias = probability;
        self
    }

    /// Multiplier on Karaman and Frazzoli's (2011, Theorem 38) smallest
    /// rewiring constant `gamma* = 2 (1 + 1/d)^(1/d) (mu(X_free) / zeta_d)^(1/d)`;
    /// default 1.1 (OMPL's `rewire_factor`). Values of 1 or more keep the
    /// asymptotic optimality guarantee. Must be positive and finite.
    #[must_use]
    pub fn rewire_factor(mut self, factor: f64) -> Self {
        self.rewire_factor = factor;
        self
    }

    /// Stop at the first path found instead of improving it until the
    /// limits; default off. Useful to compare first-solution lengths with RRT.
    #[must_use]
    pub fn stop_at_first_solution(mut self, on: bool) -> Self {
        self.stop_at_first_solution = on;
        self
    }

    /// Validates and returns the configuration.
    ///
    /// # Errors
    /// [`ConfigError`] naming the first invalid field.
    pub fn build(self) -> Result<RrtStarConfig, ConfigError> {
        self.common.validate()?;
        probability("goal_bias", self.goal_bias)?;
        positive(
            "rewire_factor",
            self.rewire_factor,
            "it scales the rewiring radius; 1.1 is OMPL's default and values of 1 or more keep optimality",
        )?;
        Ok(RrtStarConfig {
            common: self.common,
            goal_bias: self.goal_bias,
            rewire_factor: self.rewire_factor,
            stop_at_first_solution: self.stop_at_first_solution,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_kinematics::validate::{Expected, ParamError};

    #[test]
    fn defaults_are_valid_and_match_the_paper() {
        let c = RrtConfig::builder().build().unwrap();
        assert_eq!(c, RrtConfig::default());
        assert_eq!(c.max_connection_distance(), 1.0);
        assert_eq!(c.validation_distance(), 0.01);
        assert_eq!(c.goal_bias(), 0.05);
        assert_eq!(BiRrtConfig::builder().build().unwrap(), BiRrtConfig::default());
        assert_eq!(RrtStarConfig::builder().build().unwrap(), RrtStarConfig::default());
    }

    #[test]
    fn every_bad_distance_names_its_field() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = RrtConfig::builder().max_connection_distance(bad).build().unwrap_err();
            assert!(e.to_string().contains("max_connection_distance"), "{e}");
            let e = BiRrtConfig::builder().validation_distance(bad).build().unwrap_err();
            assert!(e.to_string().contains("validation_distance"), "{e}");
            let e = RrtStarConfig::builder().rewire_factor(bad).build().unwrap_err();
            assert!(e.to_string().contains("rewire_factor"), "{e}");
        }
        assert!(matches!(
            RrtConfig::builder().validation_distance(-0.5).build(),
            Err(ConfigError::Param(ParamError { name: "validation_distance", value, expected: Expected::Positive, .. })) if value == -0.5
        ));
        assert!(matches!(
            RrtConfig::builder().max_connection_distance(f64::NAN).build(),
            Err(ConfigError::Param(ParamError {
                name: "max_connection_distance",
                expected: Expected::Finite,
                ..
            }))
        ));
    }

    #[test]
    fn goal_bias_must_be_a_probability() {
        for ok in [0.0, 0.5, 1.0] {
            assert!(RrtConfig::builder().goal_bias(ok).build().is_ok());
            assert!(RrtStarConfig::builder().goal_bias(ok).build().is_ok());
        }
        for bad in [-0.01, 1.01, f64::NAN] {
            let e = RrtConfig::builder().goal_bias(bad).build().unwrap_err();
            assert!(e.to_string().contains("goal_bias"), "{e}");
            let e = RrtStarConfig::builder().goal_bias(bad).build().unwrap_err();
            assert!(e.to_string().contains("goal_bias"), "{e}");
        }
    }

    #[test]
    fn zero_counts_and_zero_wall_time_are_rejected() {
        assert!(matches!(
            RrtConfig::builder().max_iterations(0).build(),
            Err(ConfigError::Param(ParamError {
                name: "max_iterations",
                ..
            }))
        ));
        assert!(matches!(
            BiRrtConfig::builder().max_nodes(0).build(),
            Err(ConfigError::Param(ParamError { name: "max_nodes", .. }))
        ));
        assert!(matches!(
            RrtStarConfig::builder().max_wall_time(Some(Duration::ZERO)).build(),
            Err(ConfigError::ZeroWallTime)
        ));
        let c = RrtStarConfig::builder()
            .max_wall_time(Some(Duration::from_millis(5)))
            .shortcut(true)
            .build()
            .unwrap();
        assert_eq!(c.max_wall_time(), Some(Duration::from_millis(5)));
        assert!(c.shortcut());
    }
}
