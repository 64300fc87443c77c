//! `Memo` from adversarial inputs: any capacity, points with NaN, ±0,
//! infinities and subnormals, batches with any number of rows. A memoised
//! value is the wrapped objective's value bit for bit (NaN stays NaN), the
//! table never holds more than its capacity, and nothing panics.

use ddmr_metaheuristics::{Batch, Memo, Objective};
use proptest::prelude::*;

#[path = "../../../../tests/support/adversarial_floats.rs"]
mod adversarial_floats;

/// The shared adversarial values, with ordinary ones in `-3.0..3.0`.
fn nasty() -> impl Strategy<Value = f64> {
    adversarial_floats::nasty(-3.0..3.0)
}

/// A sum that overflows, gives NaN for NaN and tells -0.0 from 0.0.
fn objective(x: &[f64]) -> f64 {
    x.iter().map(|v| v * 1e300 + 1.0 / v).sum()
}

proptest! {
    #[test]
    fn memo_answers_as_the_objective(
        capacity in prop_oneof![Just(0usize), Just(1), Just(3), Just(usize::MAX)],
        points in prop::collection::vec(prop::collection::vec(nasty(), 2), 0..12),
        repeat in prop::collection::vec(any::<prop::sample::Index>(), 0..12),
    ) {
        let memo = Memo::new(|x: &[f64]| objective(x)).with_capacity(capacity);
        let mut asked: Vec<&Vec<f64>> = points.iter().collect();
        if !points.is_empty() {
            asked.extend(repeat.iter().map(|i| &points[i.index(points.len())]));
        }
        for p in &asked {
            let (got, want) = (memo.evaluate(p), objective(p));
            prop_assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()), "{p:?}: {got} vs {want}");
        }
        prop_assert!(memo.len() <= capacity, "{} points kept, capacity {capacity}", memo.len());
        prop_assert_eq!(memo.hits() + memo.misses(), asked.len() as u64);
        // The same points as one batch.
        let flat: Vec<f64> = asked.iter().flat_map(|p| p.iter().copied()).collect();
        if let Ok(batch) = Batch::new(&flat, 2) {
            let mut out = vec![0.0; batch.len()];
            memo.evaluate_batch(batch, &mut out);
            for (p, got) in asked.iter().zip(&out) {
                let want = objective(p);
                prop_assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()), "{p:?}: {got} vs {want}");
            }
        }
        memo.clear();
        prop_assert!(memo.is_empty());
    }
}
