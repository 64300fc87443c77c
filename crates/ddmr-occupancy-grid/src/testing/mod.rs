//! A planner conformance suite, after OMPL's shared planner tests: every
//! [`Planner`] crate runs [`conformance`] in one line and gets a
//! [`ConformanceReport`] naming the scenario, seed and fault of each failure.
//!
//! Enabled by the `testing` cargo feature. A planner crate adds
//! `occupancy-grid = { workspace = true, features = ["testing"] }` to its
//! `[dev-dependencies]`. Under `cargo test --workspace` that dev-dependency
//! unifies the feature into the one build of occupancy-grid, so this
//! crate's own `tests/suite/conformance.rs` runs too; alone, run
//! `cargo test -p ddmr-occupancy-grid --features testing`.
//!
//! The scenarios (see [`SCENARIOS`]):
//!
//! - `random-worlds`: [`random_query`] worlds with static blocks and moving
//!   obstacles; every returned path passes [`check_path`], an independent
//!   dense collision and timing check; errors must be
//!   [`PlanError::NoPathFound`]; at least [`ConformanceOptions::min_solved`]
//!   are solved (with [`ConformanceOptions::footprint`], for that robot
//!   footprint, paths checked pose by pose; with
//!   [`ConformanceOptions::footprint_rule`], under that rule);
//! - `open-world`: [`open_query`] must be solved;
//! - `detour`: [`detour_query`] must be solved by a complete planner (one
//!   that declares it, [`Capabilities::complete`](crate::Capabilities::complete),
//!   or is run with [`ConformanceOptions::complete`]), and any path checked;
//! - `narrow-start`: [`narrow_start_query`], a rectangle starting in a
//!   corridor it fits lengthwise but its circumscribed disc does not, under
//!   [`FootprintRule::CellSquares`](crate::FootprintRule::CellSquares),
//!   must be solved by a planner that declares itself
//!   [footprint-aware](crate::Capabilities::footprint_aware) (skipped for
//!   the others), and the path checked;
//! - `walled-off-goal`: [`walled_goal_query`] must give `NoPathFound` within
//!   the limits;
//! - `invalid-requests`: start or goal off the map or in collision, and bad
//!   numbers, give the matching [`PlanError`] variant;
//! - `iteration-limit`: with `max_iterations = 1..=n` the reported
//!   iterations never exceed the limit;
//! - `time-limit`: with a tiny `max_wall_time` (and ten million allowed
//!   iterations) on a large walled-off goal the call returns `NoPathFound`
//!   within the limit plus [`ConformanceOptions::time_tolerance`] (the stop
//!   reason is not asserted: a planner finishing its last step just after
//!   the deadline may rightly conclude `Blocked` or `Exhausted`);
//! - `determinism`: two planners from the same seed give identical results
//!   (wall time excepted).
//!
//! A panicking planner fails the scenario instead of aborting the suite.
//! For consumers of planners, [`MisbehavingPlanner`] and the adversarial path
//! builders return results that are valid [`Path`](crate::Path)s and still wrong.
//!
//! ```
//! use ddmr::occupancy_grid::testing::{ConformanceOptions, conformance};
//! use ddmr::occupancy_grid::StraightLine;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // StraightLine is deterministic and incomplete; the factory ignores the seed.
//! let options = ConformanceOptions::default().with_random_worlds(4);
//! let report = conformance(|_seed| StraightLine::new(0.02).expect("valid"), &options)?;
//! assert!(report.passed());
//! # Ok(()) }
//! ```

mod adversarial;
mod check;
mod footprint_check;
mod probes;
mod scenarios;
#[cfg(test)]
mod tests;
mod worlds;

use std::fmt;
use std::time::Duration;

pub use adversarial::{
    MisbehavingPlanner, Misbehaviour, goal_ignoring_path, huge_jump_path, single_pose_path, unchecked_straight_path,
    zero_length_segment_path,
};
pub use check::{PathCheck, PathViolation, check_path};
pub use worlds::{Query, detour_query, narrow_start_query, open_query, random_query, walled_goal_query};

use crate::{PlanError, PlanLimits, Planner};

/// The names of the suite's scenarios, in the order they run.
///
/// ```
/// use ddmr::occupancy_grid::testing::{ConformanceOptions, SCENARIOS, run_conformance};
/// use ddmr::occupancy_grid::StraightLine;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let report = run_conformance(|_| StraightLine::new(0.05).expect("valid"), &ConformanceOptions::default());
/// let names: Vec<_> = report.scenarios.iter().map(|s| s.scenario).collect();
/// assert_eq!(names, SCENARIOS);
/// # Ok(()) }
/// ```
pub const SCENARIOS: [&str; 9] = [
    "random-worlds",
    "open-world",
    "detour",
    "narrow-start",
    "walled-off-goal",
    "invalid-requests",
    "iteration-limit",
    "time-limit",
    "determinism",
];

/// What the planner under test supports, and how hard the suite pushes.
///
/// ```
/// use std::time::Duration;
/// use ddmr::occupancy_grid::testing::ConformanceOptions;
/// use ddmr::occupancy_grid::PlanLimits;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// // An A*-like planner: complete, deterministic, static obstacles only.
/// let options = ConformanceOptions::default()
///     .with_complete(true)
///     .with_moving_obstacles(false)
///     .with_limits(PlanLimits::new().with_max_iterations(200_000).with_max_wall_time(Duration::from_secs(5)));
/// assert!(!options.path_check.moving_obstacles);
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ConformanceOptions {
    /// Number of random worlds (default 16).
    pub random_worlds: usize,
    /// Seed of the first random world and planner; world `i` and its
    /// planner use `first_seed + i` (default 0).
    pub first_seed: u64,
    /// Whether the planner avoids moving obstacles (default `true`); when
    /// `false`, and the planner does not declare itself
    /// [time-aware](crate::Capabilities::time_aware), paths are checked
    /// against the static map only and no request puts the start in a
    /// moving obstacle.
    pub checks_moving_obstacles: bool,
    /// Whether the planner is complete at the suite's scale (a deterministic
    /// search like A*): it must then solve the detour world (default
    /// `false`). A planner that declares itself
    /// [complete](crate::Capabilities::complete) is held to it either way.
    pub complete: bool,
    /// Whether two planners from the same seed must agree (default `true`).
    pub deterministic: bool,
    /// How many random worlds must be solved (default 1, so the dense check
    /// has something to check).
    pub min_solved: usize,
    /// Limits of every query except the limit scenarios (default 20 000
    /// iterations and 2 s).
    pub limits: PlanLimits,
    /// The dense check's settings for returned paths.
    pub path_check: PathCheck,
    /// The iteration limits tried are `1..=max_probe_iterations` (default 8).
    pub max_probe_iterations: usize,
    /// The tiny wall-time limit of the time-limit scenario (default 2 ms).
    pub tiny_wall_time: Duration,
    /// How much longer than a wall-time limit a call may take (default
    /// 100 ms: generous, so a loaded CI machine does not flake).
    pub time_tolerance: Duration,
    /// A robot footprint for the `random-worlds` scenario (default `None`:
    /// the worlds' discs): each random world gets it
    /// ([`World::with_footprint`](crate::World::with_footprint)), a world
    /// whose start pose it does not fit (or whose request
    /// [`validate`](crate::PlanRequest::validate) rejects) is skipped, and paths are checked
    /// for the footprint (see [`PathCheck::footprint_spacing`]).
    pub footprint: Option<crate::Footprint>,
    /// The rule the `random-worlds` scenario's worlds judge footprint poses
    /// by (default [`FootprintRule::CellCentres`](crate::FootprintRule::CellCentres),
    /// see [`World::with_footprint_rule`](crate::World::with_footprint_rule)).
    /// Under [`FootprintRule::CellSquares`](crate::FootprintRule::CellSquares)
    /// the dense check holds paths to it with no tolerance on the static
    /// map: no sampled pose may overlap an occupied cell's square.
    pub footprint_rule: crate::FootprintRule,
}

impl Default for ConformanceOptions {
    fn default() -> Self {
        Self {
            random_worlds: 16,
            first_seed: 0,
            checks_moving_obstacles: true,
            complete: false,
            deterministic: true,
            min_solved: 1,
            limits: PlanLimits::new()
                .with_max_iterations(20_000)
                .with_max_wall_time(Duration::from_secs(2)),
            path_check: PathCheck::default(),
            max_probe_iterations: 8,
            tiny_wall_time: Duration::from_millis(2),
            time_tolerance: Duration::from_millis(100),
            footprint: None,
            footprint_rule: crate::FootprintRule::CellCentres,
        }
    }
}

impl ConformanceOptions {
    /// With the random worlds judged by `rule` (see the field).
    #[must_use]
    pub fn with_footprint_rule(mut self, rule: crate::FootprintRule) -> Self {
        self.footprint_rule = rule;
        self
    }

    /// With a robot footprint in the random worlds (see the field).
    #[must_use]
    pub fn with_footprint(mut self, footprint: crate::Footprint) -> Self {
        self.footprint = Some(footprint);
        self
    }

    /// With `n` random worlds.
    #[must_use]
    pub fn with_random_worlds(mut self, n: usize) -> Self {
        self.random_worlds = n;
        self
    }

    /// With another first seed.
    #[must_use]
    pub fn with_first_seed(mut self, seed: u64) -> Self {
        self.first_seed = seed;
        self
    }

    /// For a planner that does (`true`) or does not avoid moving obstacles.
    #[must_use]
    pub fn with_moving_obstacles(mut self, checks: bool) -> Self {
        self.checks_moving_obstacles = checks;
        self.path_check.moving_obstacles = checks;
        self
    }

    /// For a complete (`true`) or incomplete planner.
    #[must_use]
    pub fn with_complete(mut self, complete: bool) -> Self {
        self.complete = complete;
        self
    }

    /// For a deterministic-per-seed (`true`) or nondeterministic planner.
    #[must_use]
    pub fn with_deterministic(mut self, deterministic: bool) -> Self {
        self.deterministic = deterministic;
        self
    }

    /// Requiring `n` solved random worlds.
    #[must_use]
    pub fn with_min_solved(mut self, n: usize) -> Self {
        self.min_solved = n;
        self
    }

    /// With the limits of the ordinary queries.
    #[must_use]
    pub fn with_limits(mut self, limits: PlanLimits) -> Self {
        self.limits = limits;
        self
    }

    /// With another dense-check setting.
    #[must_use]
    pub fn with_path_check(mut self, check: PathCheck) -> Self {
        self.path_check = check;
        self
    }

    /// With another tolerance on wall-time limits.
    #[must_use]
    pub fn with_time_tolerance(mut self, tolerance: Duration) -> Self {
        self.time_tolerance = tolerance;
        self
    }
}

/// One failed check.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Failure {
    /// The scenario, one of [`SCENARIOS`].
    pub scenario: &'static str,
    /// The seed of the planner and, for random worlds, of the world.
    pub seed: Option<u64>,
    /// What went wrong.
    pub message: String,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.seed {
            Some(seed) => write!(f, "[{}, seed {seed}] {}", self.scenario, self.message),
            None => write!(f, "[{}] {}", self.scenario, self.message),
        }
    }
}

/// How one scenario went.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct ScenarioSummary {
    /// The scenario, one of [`SCENARIOS`].
    pub scenario: &'static str,
    /// Planner calls made.
    pub calls: usize,
    /// Calls that returned a path.
    pub solved: usize,
    /// Failed checks.
    pub failures: usize,
}

/// The result of [`run_conformance`]: per-scenario summaries and every
/// [`Failure`]. Its `Display` is a table followed by one line per failure.
///
/// ```
/// use ddmr::occupancy_grid::testing::{ConformanceOptions, Misbehaviour, MisbehavingPlanner, run_conformance};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let options = ConformanceOptions::default().with_random_worlds(2);
/// let report = run_conformance(|_| MisbehavingPlanner::new(Misbehaviour::IgnoresIterationLimit), &options);
/// let failure = report.failures_in("iteration-limit").next().expect("caught");
/// assert_eq!(failure.seed, Some(1));
/// assert!(failure.to_string().contains("reported 2 iterations, limit 1"));
/// assert!(report.to_string().contains("FAILED"));
/// assert_eq!(report.scenario("iteration-limit").map(|s| s.calls), Some(16));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct ConformanceReport {
    /// The planner's [`Planner::name`].
    pub planner: String,
    /// One summary per scenario, in [`SCENARIOS`] order.
    pub scenarios: Vec<ScenarioSummary>,
    /// Every failed check.
    pub failures: Vec<Failure>,
}

impl ConformanceReport {
    /// Whether every check passed.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }

    /// The failures of one scenario.
    pub fn failures_in(&self, scenario: &str) -> impl Iterator<Item = &Failure> {
        self.failures.iter().filter(move |f| f.scenario == scenario)
    }

    /// The summary of one scenario.
    pub fn scenario(&self, scenario: &str) -> Option<&ScenarioSummary> {
        self.scenarios.iter().find(|s| s.scenario == scenario)
    }
}

impl fmt::Display for ConformanceReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.passed() { "passed" } else { "FAILED" };
        writeln!(f, "conformance of `{}`: {verdict}", self.planner)?;
        for s in &self.scenarios {
            writeln!(
                f,
                "  {:<17} {:>3} calls, {:>3} solved, {} failures",
                s.scenario, s.calls, s.solved, s.failures
            )?;
        }
        for fail in &self.failures {
            writeln!(f, "  {fail}")?;
        }
        Ok(())
    }
}

/// [`conformance`]'s error: the report of a planner that failed a check.
/// Its `Debug` is the report's `Display`, so `.unwrap()` panics with every
/// failure spelled out.
#[derive(Clone, PartialEq, Eq)]
pub struct ConformanceError(pub ConformanceReport);

impl fmt::Debug for ConformanceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl fmt::Display for ConformanceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl std::error::Error for ConformanceError {}

/// Runs every scenario on planners built by `factory(seed)` and returns the
/// report, passed or not.
///
/// The factory is called once per planner call (fresh planner, so one
/// query's state cannot leak into the next), with the seed the failure
/// messages report; a randomised planner should seed its generator from it.
///
/// ```
/// use ddmr::occupancy_grid::testing::{ConformanceOptions, Misbehaviour, MisbehavingPlanner, run_conformance};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let options = ConformanceOptions::default().with_random_worlds(2);
/// let report = run_conformance(|_| MisbehavingPlanner::new(Misbehaviour::NoPathFound), &options);
/// assert!(!report.passed());
/// assert!(report.failures_in("open-world").next().is_some());
/// # Ok(()) }
/// ```
pub fn run_conformance<P: Planner, F: FnMut(u64) -> P>(factory: F, options: &ConformanceOptions) -> ConformanceReport {
    scenarios::run_all(factory, options)
}

/// Runs every scenario; `Ok` with the report when every check passed.
///
/// # Errors
/// [`ConformanceError`] with the report when any check failed.
///
/// ```
/// use ddmr::occupancy_grid::testing::{ConformanceOptions, conformance};
/// use ddmr::occupancy_grid::StraightLine;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let options = ConformanceOptions::default().with_random_worlds(4);
/// let report = conformance(|_| Box::new(StraightLine::new(0.02).expect("valid")) as Box<dyn ddmr::occupancy_grid::Planner>, &options)?;
/// assert_eq!(report.planner, "straight-line");
/// # Ok(()) }
/// ```
pub fn conformance<P: Planner, F: FnMut(u64) -> P>(
    factory: F,
    options: &ConformanceOptions,
) -> Result<ConformanceReport, ConformanceError> {
    let report = run_conformance(factory, options);
    if report.passed() {
        Ok(report)
    } else {
        Err(ConformanceError(report))
    }
}

/// `NoPathFound`'s stats, or `None` for another error.
pub(crate) fn no_path_stats(e: &PlanError) -> Option<&crate::PlanStats> {
    match e {
        PlanError::NoPathFound { stats, .. } => Some(stats),
        _ => None,
    }
}
