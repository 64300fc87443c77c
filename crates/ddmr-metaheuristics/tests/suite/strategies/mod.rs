//! Shared helpers and proptest strategies for the metaheuristics tests.
#![allow(dead_code)]

use ddmr_metaheuristics::{BoundaryHandling, Bounds, Bwoa, Csa, Fpa, Hbpo, Optimizer, Pso, Ssa};
use proptest::prelude::*;

/// Names of the six optimizers, in the order of [`optimizer`].
pub const NAMES: [&str; 6] = ["PSO", "FPA", "CSA", "SSA", "BWOA", "HBPO"];

/// Optimizer `kind` (index into [`NAMES`]) with the paper's parameters and the given settings.
pub fn optimizer(kind: usize, boundary: BoundaryHandling, parallel: bool) -> Box<dyn Optimizer> {
    match kind {
        0 => Box::new(Pso::default().with_boundary(boundary).with_parallel(parallel)),
        1 => Box::new(Fpa::default().with_boundary(boundary).with_parallel(parallel)),
        2 => Box::new(Csa::default().with_boundary(boundary).with_parallel(parallel)),
        3 => Box::new(Ssa::default().with_boundary(boundary).with_parallel(parallel)),
        4 => Box::new(Bwoa::default().with_boundary(boundary).with_parallel(parallel)),
        _ => Box::new(Hbpo::default().with_boundary(boundary).with_parallel(parallel)),
    }
}

/// All six with default settings (clamping, serial).
pub fn all_optimizers() -> Vec<Box<dyn Optimizer>> {
    (0..6).map(|k| optimizer(k, BoundaryHandling::Clamp, false)).collect()
}

/// One of the three boundary modes.
pub fn boundary() -> impl Strategy<Value = BoundaryHandling> {
    prop_oneof![
        Just(BoundaryHandling::Clamp),
        Just(BoundaryHandling::Reflect),
        Just(BoundaryHandling::Reinitialize),
    ]
}

/// A box of 1 to 5 dimensions, each with a lower bound in ±1000 and a width
/// from 1e-3 to 1e3, so that it may or may not contain the origin.
pub fn bounds() -> impl Strategy<Value = Bounds> {
    proptest::collection::vec((-1000.0f64..1000.0, -3.0f64..3.0), 1..=5).prop_map(|dims| {
        let lower: Vec<f64> = dims.iter().map(|d| d.0).collect();
        let upper: Vec<f64> = dims.iter().map(|d| d.0 + libm::pow(10f64, d.1)).collect();
        Bounds::new(lower, upper).expect("valid by construction")
    })
}

/// An objective whose minimiser is usually outside the box (so every
/// algorithm pushes against the bounds): a tilted sphere centred at `c`.
pub fn pushing_objective(c: f64) -> impl Fn(&[f64]) -> f64 + Sync {
    move |x: &[f64]| x.iter().map(|v| (v - c).powi(2) + v).sum::<f64>()
}
