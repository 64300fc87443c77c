//! Population-based metaheuristics behind one [`Optimizer`] trait.
//!
//! The six optimizers with which Hassan, Abed and Al-Hussaibi, "Path Planning
//! and Trajectory Tracking Control for Two-Wheel Mobile Robot", tune their
//! PID gains (section V.B to V.D, eq. 18 to 22, Fig. 9), each with the paper's
//! parameters as defaults:
//!
//! - [`Pso`], particle swarm optimization (eq. 18, 19);
//! - [`Fpa`], the flower pollination algorithm (Yang 2012), Levy flights by Mantegna's method;
//! - [`Csa`], the crow search algorithm (Askarzadeh 2016);
//! - [`Ssa`], the salp swarm algorithm (Mirjalili et al. 2017);
//! - [`Bwoa`], the black widow optimization algorithm of eq. 20 to 22;
//! - [`Hbpo`], the paper's hybrid: BWOA, then PSO from BWOA's population,
//!   within the same total budget as the others.
//!
//! An [`Objective`] is any `Fn(&[f64]) -> f64 + Sync` (one that states its
//! dimension, [`Objective::dim`], is checked against the box); the search box is a
//! validated [`Bounds`]; a [`Budget`] sets population, iterations and
//! optional early stops. Runs draw every random number from a caller-seeded
//! `ChaCha8Rng`, so the same seed gives the same [`OptimizationResult`] bit for
//! bit, also with parallel evaluation (cargo feature `parallel`, on by
//! default, and `with_parallel(true)` on the optimizer). An [`Observer`] sees
//! every iteration; the library prints nothing.
//!
//! Each iteration's whole population reaches the objective in one
//! [`Objective::evaluate_batch`] call (a [`Batch`]), which a costly
//! objective can override (SIMD lanes, a batched simulator). For a
//! deterministic objective, [`Memo`] answers points evaluated before (a
//! candidate clamped onto a corner of the bounds again) from memory, with
//! the same results.
//!
//! ## Registry and adding an optimizer
//!
//! [`registry()`] lists every optimizer by name ([`OptimizerEntry`]: name, summary,
//! builder with the paper's parameters); [`by_name`] looks one up and
//! [`paper_optimizers`] builds them all, in the order of the paper's
//! abstract. Whatever picks optimizers (the experiments of `ddmr-experiments`,
//! the benchmarks) goes through it, so a registered optimizer runs there
//! without further edits.
//!
//! Each algorithm implements the step interface [`Step`] ([`Step::init`]
//! builds the state from the evaluated initial population, [`Step::step`]
//! advances it by one iteration, both on the [`Run`] the driver hands
//! them), and one generic driver implements [`Optimizer`] for every step:
//! budget and stop rules, evaluation count, history, [`Observer`] calls,
//! [`StopReason`] and result live there once. [`Hbpo`] is composed from
//! the BWOA and PSO steps. `Step` is public: an optimizer written outside
//! the crate runs through the same driver (see [`Step`] for a (1+1)
//! evolution strategy). Adding an optimizer to this crate takes its own
//! file (a `Default` struct with its parameters and an
//! `options: RunOptions` field, `option_builders!` for its `with_boundary`
//! and `with_parallel`, a state struct, `impl Step`, and a `mod`/`pub use`
//! line in `lib.rs`) and one line in the registry
//! (`entry::<NewAlgorithm>("summary")` in `registry.rs`); the experiments,
//! the benchmarks and the Python bindings then list it.
//!
//! Every place where a published description or code is ambiguous or
//! self-contradictory is decided in the doc comment of the algorithm concerned.
//!
//! Also here: benchmark [`functions`] with known optima ([`TestFunction`]) and
//! the [`Summary`] and [`mann_whitney_u`] statistics for comparing optimizers
//! over many seeds.
//!
//! ```
//! use ddmr::metaheuristics::{Bounds, Budget, Optimizer, TestFunction, by_name, mann_whitney_u, registry};
//! use ddmr::rng::SeedableRng;
//! use ddmr::rng::ChaCha8Rng;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let f = TestFunction::Sphere;
//! let bounds = f.bounds(4)?;
//! let budget = Budget::new(30, 100)?;
//! let objective = |x: &[f64]| f.evaluate(x);
//! let finals = |optimizer: &dyn Optimizer| -> Result<Vec<f64>, ddmr::metaheuristics::OptimizeError> {
//!     (0..5)
//!         .map(|seed| optimizer.minimize(&objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed)))
//!         .map(|r| r.map(|r| r.best_value))
//!         .collect()
//! };
//! for entry in registry() {
//!     assert_eq!(finals(entry.optimizer().as_ref())?.len(), 5);
//! }
//! let pso = finals(by_name("PSO").ok_or("no PSO")?.optimizer().as_ref())?;
//! let csa = finals(by_name("CSA").ok_or("no CSA")?.optimizer().as_ref())?;
//! let test = mann_whitney_u(&pso, &csa)?;
//! assert!(test.p_value > 0.0 && test.p_value <= 1.0);
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Depends on no other ddmr crate. In the [`ddmr`](https://docs.rs/ddmr)
//! family it tunes the controllers of
//! [`ddmr-pid-control`](https://docs.rs/ddmr-pid-control) (the tracking
//! cost lives there, the experiments in
//! [`ddmr-experiments`](https://docs.rs/ddmr-experiments)).
//!
//! Cargo features: `parallel` (default; rayon population evaluation),
//! `serde` (`Serialize`/`Deserialize` for [`Bounds`], [`Budget`],
//! [`OptimizationResult`], [`Summary`] and the other plain data types).

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod batch;
mod boundary;
mod bwoa;
mod checks;
mod csa;
mod draws;
mod driver;
mod error;
mod fpa;
pub mod functions;
mod hbpo;
mod memo;
mod observer;
mod optimizer;
mod options;
mod problem;
mod pso;
mod registry;
mod result;
mod run;
mod sampling;
#[cfg(feature = "serde")]
mod serde_raw;
mod ssa;
mod stats;

pub use batch::{Batch, evaluate_each};
pub use bwoa::Bwoa;
pub use csa::Csa;
pub use driver::Step;
pub use error::{OptimizeError, StatsError};
pub use fpa::Fpa;
pub use functions::TestFunction;
pub use hbpo::Hbpo;
pub use memo::{DEFAULT_MEMO_CAPACITY, Memo};
pub use observer::{Observer, Progress};
pub use optimizer::Optimizer;
pub use options::RunOptions;
pub use problem::{BoundaryHandling, Bounds, Budget, Objective, WithDim};
pub use pso::Pso;
pub use registry::{BoxedOptimizer, OptimizerEntry, by_name, paper_optimizers, registry};
pub use result::{HistoryPoint, OptimizationResult, StopReason};
pub use run::Run;
pub use ssa::Ssa;
pub use stats::{
    MANN_WHITNEY_EXACT_MAX, MannWhitney, MannWhitneyMethod, SHIFT_PAIRS_MAX, ShiftDecision, ShiftInterval, Summary,
    hodges_lehmann_shift, mann_whitney_u, mann_whitney_u_with, quantile,
};
