//! The crate's error types.

/// Why a search box, a budget or an optimizer's parameter was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimizeError {
    /// The search box has no dimension.
    #[error("the bounds have no dimension; pass at least one (lower, upper) pair")]
    EmptyBounds,
    /// The lower and upper bound vectors differ in length.
    #[error("{lower} lower bounds but {upper} upper bounds; pass one of each per dimension")]
    BoundsLengthMismatch {
        /// Number of lower bounds.
        lower: usize,
        /// Number of upper bounds.
        upper: usize,
    },
    /// A bound is NaN or infinite.
    #[error("bounds of dimension {dimension} must be finite, got [{lower}, {upper}]; pass finite numbers")]
    NonFiniteBound {
        /// Index of the dimension.
        dimension: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A lower bound is not strictly below its upper bound.
    #[error(
        "bounds of dimension {dimension} are [{lower}, {upper}]; the lower bound must be strictly below the upper one \
         (fix the order, or drop a dimension that is held constant)"
    )]
    EmptyInterval {
        /// Index of the dimension.
        dimension: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// The population size is zero.
    #[error("the population size must be at least 1, got 0; the paper uses 30")]
    ZeroPopulation,
    /// The population is too large to hold: `population x dimension`
    /// coordinates exceed [`crate::Budget::MAX_POPULATION_VALUES`] (or overflow).
    #[error(
        "a population of {population} in {dimension} dimension(s) needs {population} x {dimension} coordinates, \
         above the cap of {cap} (Budget::MAX_POPULATION_VALUES); shrink the population"
    )]
    PopulationTooLarge {
        /// The population size.
        population: usize,
        /// The number of dimensions (1 when rejected by [`crate::Budget::new`],
        /// before the bounds are known).
        dimension: usize,
        /// The cap, [`crate::Budget::MAX_POPULATION_VALUES`].
        cap: usize,
    },
    /// The number of iterations is zero.
    #[error("the number of iterations must be at least 1, got 0; the paper uses 100")]
    ZeroIterations,
    /// The evaluation limit cannot even pay for the initial population.
    #[error(
        "max_evaluations is {max_evaluations} but the initial population alone needs {population} evaluations; \
         raise the limit or shrink the population"
    )]
    MaxEvaluationsBelowPopulation {
        /// The requested limit.
        max_evaluations: usize,
        /// The population size.
        population: usize,
    },
    /// The target value is NaN.
    #[error("the target value must not be NaN; pass the objective value at which the run may stop")]
    NanTarget,
    /// The stall limit is zero.
    #[error("the stall limit must be at least 1 iteration, got 0; leave it unset to disable it")]
    ZeroStallLimit,
    /// The population is too small for the algorithm's update rules.
    #[error("{algorithm} needs a population of at least {minimum}, got {population}; raise the population size")]
    PopulationTooSmall {
        /// The algorithm's short name.
        algorithm: &'static str,
        /// The smallest population it accepts.
        minimum: usize,
        /// The population that was requested.
        population: usize,
    },
    /// An algorithm parameter was rejected by its `with_*` setter: its
    /// name, the value, what was expected
    /// ([`Expected`](ddmr_params::Expected)) and how to fix it.
    #[error(transparent)]
    Param(#[from] ddmr_params::ParamError),
    /// A [`Batch`](crate::Batch) whose values are not whole rows of its dimension.
    #[error(
        "a batch of {values} value(s) cannot be split into points of {dim} coordinate(s); \
         pass a dimension of at least 1 that divides the number of values"
    )]
    BatchShape {
        /// Number of values given.
        values: usize,
        /// The dimension given.
        dim: usize,
    },
    /// The objective states a dimension ([`crate::Objective::dim`]) other
    /// than that of the search box; detected before any evaluation.
    #[error(
        "the objective takes {objective} value(s) but the bounds have {bounds} dimension(s); \
         pass one (lower, upper) pair per objective parameter"
    )]
    DimensionMismatch {
        /// The dimension the objective states.
        objective: usize,
        /// The dimension of the bounds.
        bounds: usize,
    },
    /// Every value of the initial population was non-finite (NaN or
    /// infinite), so the run could not rank any candidate and its result
    /// would be meaningless.
    #[error(
        "all {evaluations} evaluations of the initial population were NaN or infinite; \
         check that the objective is finite somewhere inside the bounds (e.g. that a simulation \
         does not diverge everywhere), or widen or move the bounds"
    )]
    AllNonFinite {
        /// The number of evaluations made (the population size).
        evaluations: usize,
    },
    /// A [`Step`](crate::Step) called a [`Run`](crate::Run) method with a
    /// slice of the wrong length; that call evaluated or repaired nothing,
    /// and the run ended after the step.
    #[error(
        "{call} was given {given} value(s) but the run expects {expected}; pass whole rows of \
         Run::dim() coordinates, one per fitness slot (and one selection flag per slot)"
    )]
    StepShape {
        /// The call and the slice concerned.
        call: &'static str,
        /// The slice's length.
        given: usize,
        /// The length the run's dimension and the fitness slice ask for.
        expected: usize,
    },
}

/// Why a statistic could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StatsError {
    /// A sample has no values.
    #[error("sample {sample} is empty; pass at least one value")]
    EmptySample {
        /// Which sample ("a", "b" or "sample").
        sample: &'static str,
    },
    /// A sample holds a NaN.
    #[error("sample {sample} holds NaN at index {index}; drop or replace failed runs before comparing")]
    NanValue {
        /// Which sample.
        sample: &'static str,
        /// Index of the first NaN.
        index: usize,
    },
    /// A sample to summarise holds both `+inf` and `-inf`: its mean and
    /// median are undefined (`inf - inf`).
    #[error(
        "sample {sample} holds +inf at index {positive} and -inf at index {negative}, so its mean and median \
         are undefined; leave failed runs out (Summary::of_finite) or give them all the same sign"
    )]
    MixedInfinities {
        /// Which sample.
        sample: &'static str,
        /// Index of the first `+inf`.
        positive: usize,
        /// Index of the first `-inf`.
        negative: usize,
    },
    /// The exact Mann-Whitney distribution was requested for samples beyond
    /// its size limit, `n_a x n_b <= ` [`crate::MANN_WHITNEY_EXACT_MAX`].
    #[error(
        "the exact Mann-Whitney p-value is limited to n_a x n_b <= {cap} (MANN_WHITNEY_EXACT_MAX), \
         got {na} x {nb}; use MannWhitneyMethod::Asymptotic or Auto"
    )]
    ExactTooLarge {
        /// Size of sample a.
        na: usize,
        /// Size of sample b.
        nb: usize,
        /// The limit, [`crate::MANN_WHITNEY_EXACT_MAX`].
        cap: usize,
    },
    /// The exact Mann-Whitney distribution was requested for tied data.
    #[error(
        "the exact Mann-Whitney p-value needs untied data, but the samples hold {ties} tied values; \
         use MannWhitneyMethod::Asymptotic or Auto"
    )]
    ExactWithTies {
        /// Number of values that share a rank with another.
        ties: usize,
    },
    /// A sample for the Hodges-Lehmann shift holds an infinite value (the
    /// difference of two infinities is undefined).
    #[error(
        "sample {sample} holds an infinite value at index {index}; leave failed runs out before estimating a shift"
    )]
    InfiniteValue {
        /// Which sample.
        sample: &'static str,
        /// Index of the first infinite value.
        index: usize,
    },
    /// A confidence level outside `(0, 1)`.
    #[error("confidence {confidence} is not in (0, 1); pass e.g. 0.90 or 0.95")]
    Confidence {
        /// The level given.
        confidence: f64,
    },
    /// A margin of equivalence that is negative or not finite.
    #[error("margin {margin} is not a finite non-negative number; pass the largest difference that does not matter")]
    Margin {
        /// The margin given.
        margin: f64,
    },
    /// More pairwise differences than [`crate::SHIFT_PAIRS_MAX`].
    #[error("the Hodges-Lehmann shift forms n_a x n_b differences, at most {cap} (SHIFT_PAIRS_MAX), got {na} x {nb}")]
    TooManyPairs {
        /// Size of sample a.
        na: usize,
        /// Size of sample b.
        nb: usize,
        /// The limit, [`crate::SHIFT_PAIRS_MAX`].
        cap: usize,
    },
}
