//! The adversarial `f64` strategy the crates' `tests/suite/adversarial_inputs.rs`
//! share (included by path, `#[path = ...] mod adversarial_floats;`): NaN,
//! both infinities, both zeros, the smallest subnormals and normals, the
//! largest finite values, values whose square overflows or underflows, an
//! ordinary range the caller names, and any bit pattern.

use proptest::prelude::*;

/// NaN, ±inf, ±0, subnormals, huge and tiny values, `ordinary` values and
/// any `f64`.
pub fn nasty(ordinary: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(-5e-324),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1e154),
        Just(1e-154),
        Just(1e-300),
        ordinary,
        prop::num::f64::ANY,
    ]
}
