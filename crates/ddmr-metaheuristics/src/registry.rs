//! The optimizers of this crate by name: one [`OptimizerEntry`] per algorithm, with
//! the paper's parameters.

use crate::driver::Step;
use crate::options::WithRunOptions;
use crate::{Bwoa, Csa, Fpa, Hbpo, Optimizer, Pso, RunOptions, Ssa};

/// A boxed optimizer that can be shared between threads.
pub type BoxedOptimizer = Box<dyn Optimizer + Send + Sync>;

/// One registered optimizer: its name and how to build it with its default
/// (the paper's) parameters, with the default or given [`RunOptions`].
///
/// ```
/// use ddmr::metaheuristics::RunOptions;
/// let hbpo = ddmr::metaheuristics::by_name("HBPO").expect("registered");
/// assert_eq!(hbpo.name, "HBPO");
/// assert_eq!(hbpo.optimizer().name(), "HBPO");
/// assert_eq!(hbpo.optimizer_with(RunOptions::new().with_parallel(true)).name(), "HBPO");
/// assert!(ddmr::metaheuristics::by_name("GA").is_none());
/// ```
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct OptimizerEntry {
    /// The optimizer's short name, as its [`Optimizer::name`] returns it.
    pub name: &'static str,
    /// What it is, in a few words.
    pub summary: &'static str,
    /// Builds it with its default parameters.
    pub build: fn() -> BoxedOptimizer,
    /// Builds it with its default parameters and the given run options
    /// (boundary handling, parallel evaluation).
    pub build_with: fn(RunOptions) -> BoxedOptimizer,
}

impl OptimizerEntry {
    /// Builds the optimizer with its default parameters (`(self.build)()`).
    #[must_use]
    pub fn optimizer(&self) -> BoxedOptimizer {
        (self.build)()
    }

    /// Builds the optimizer with its default parameters and `options`
    /// (`(self.build_with)(options)`); with [`RunOptions::default`] it is
    /// [`OptimizerEntry::optimizer`].
    #[must_use]
    pub fn optimizer_with(&self, options: RunOptions) -> BoxedOptimizer {
        (self.build_with)(options)
    }
}

fn build<T: Optimizer + Default + Send + Sync + 'static>() -> BoxedOptimizer {
    Box::new(T::default())
}

fn build_with<T: Optimizer + WithRunOptions + Default + Send + Sync + 'static>(options: RunOptions) -> BoxedOptimizer {
    Box::new(T::default().with_run_options(options))
}

/// The entry of an algorithm of this crate, named by its step.
const fn entry<T: Step + WithRunOptions + Default + Send + Sync + 'static>(summary: &'static str) -> OptimizerEntry {
    OptimizerEntry {
        name: T::NAME,
        summary,
        build: build::<T>,
        build_with: build_with::<T>,
    }
}

/// Every optimizer of the crate, in the order of the paper's abstract. A new
/// optimizer is registered with one line here.
const REGISTRY: &[OptimizerEntry] = &[
    entry::<Pso>("particle swarm optimization (paper eq. 18, 19)"),
    entry::<Fpa>("flower pollination algorithm (Yang 2012)"),
    entry::<Csa>("crow search algorithm (Askarzadeh 2016)"),
    entry::<Ssa>("salp swarm algorithm (Mirjalili et al. 2017)"),
    entry::<Bwoa>("black widow optimization algorithm (paper eq. 20 to 22)"),
    entry::<Hbpo>("the paper's hybrid: BWOA, then PSO from BWOA's population (Fig. 9)"),
];

/// Every registered optimizer, in registration order (the paper's abstract:
/// PSO, FPA, CSA, SSA, BWOA, HBPO). Names are unique.
///
/// ```
/// let names: Vec<&str> = ddmr::metaheuristics::registry().iter().map(|e| e.name).collect();
/// assert_eq!(names, ["PSO", "FPA", "CSA", "SSA", "BWOA", "HBPO"]);
/// ```
#[must_use]
pub fn registry() -> &'static [OptimizerEntry] {
    REGISTRY
}

/// The registered optimizer called `name` (exact, case-sensitive), if any.
#[must_use]
pub fn by_name(name: &str) -> Option<&'static OptimizerEntry> {
    REGISTRY.iter().find(|e| e.name == name)
}

/// Every registered optimizer built with its default parameters, in
/// registration order: the paper's six optimizers with its parameters.
#[must_use]
pub fn paper_optimizers() -> Vec<BoxedOptimizer> {
    REGISTRY.iter().map(OptimizerEntry::optimizer).collect()
}
