//! The repair of out-of-box candidates ([`BoundaryHandling`]), overflow-free
//! for bounds anywhere in the float range.

use rand_chacha::ChaCha8Rng;

use crate::draws::uniform_in;
use crate::{BoundaryHandling, Bounds};

/// Brings every coordinate of `x` into the box according to `mode`.
/// Consumes random numbers only in [`BoundaryHandling::Reinitialize`] mode,
/// and only for coordinates that were outside. Every repaired coordinate is
/// finite and inside its interval, whatever the bounds (the validated
/// bounds have a finite width, but twice the width, a coordinate's offset
/// from a bound and the sum of the bounds may overflow; none is formed
/// where it could).
pub(crate) fn repair(mode: BoundaryHandling, bounds: &Bounds, x: &mut [f64], rng: &mut ChaCha8Rng) {
    for ((v, &lo), &hi) in x.iter_mut().zip(bounds.lower()).zip(bounds.upper()) {
        if *v >= lo && *v <= hi {
            continue;
        }
        *v = if v.is_nan() {
            midpoint(lo, hi)
        } else if v.is_infinite() {
            if *v > 0.0 { hi } else { lo }
        } else {
            match mode {
                BoundaryHandling::Clamp => v.clamp(lo, hi),
                BoundaryHandling::Reflect => reflect(*v, lo, hi),
                BoundaryHandling::Reinitialize => uniform_in(rng, lo, hi),
            }
        };
    }
}

/// The midpoint of `[lo, hi]`: `(lo + hi) / 2` when the sum is finite (the
/// value used before the overflow-free form, kept so runs do not change),
/// `lo / 2 + hi / 2` otherwise (both halves have the same sign then, so the
/// sum cannot overflow).
fn midpoint(lo: f64, hi: f64) -> f64 {
    let m = 0.5 * (lo + hi);
    if m.is_finite() { m } else { 0.5 * lo + 0.5 * hi }
}

/// Mirrors `v` (finite) into `[lo, hi]`: the folding is periodic with period `2 (hi - lo)`.
///
/// Computed directly when `2 (hi - lo)` and `v - lo` are finite (bit for bit
/// the results of before), otherwise in half units: `(v - lo) / 2` as
/// `v / 2 - lo / 2` and the period as `hi - lo`, both finite for any finite
/// `v` and validated bounds. Halving is exact for normal numbers, so the
/// fallback only loses the last bit of subnormal values.
pub(crate) fn reflect(v: f64, lo: f64, hi: f64) -> f64 {
    let w = hi - lo;
    let offset = v - lo;
    let y = if (2.0 * w).is_finite() && offset.is_finite() {
        let mut y = offset.rem_euclid(2.0 * w);
        if y > w {
            y = 2.0 * w - y;
        }
        y
    } else {
        // Half units: period w, half period w / 2.
        let mut y = (0.5 * v - 0.5 * lo).rem_euclid(w);
        if y > 0.5 * w {
            y = w - y;
        }
        // y <= w / 2 (up to rounding), so 2 y <= w stays finite.
        2.0 * y
    };
    // Rounding in the sums above can land one ulp outside (or, with hi
    // near f64::MAX, round lo + y up to +inf): the clamp brings it back.
    (lo + y).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn reflect_folds_into_the_interval() {
        assert!((reflect(1.5, 0.0, 1.0) - 0.5).abs() < 1e-15);
        assert!((reflect(-0.25, 0.0, 1.0) - 0.25).abs() < 1e-15);
        // 3.25 = 2 * 1 + 1.25 -> folds to 1.25 -> mirrored to 0.75.
        assert!((reflect(3.25, 0.0, 1.0) - 0.75).abs() < 1e-15);
        assert!((reflect(-2.5, -1.0, 1.0) - 0.5).abs() < 1e-15);
    }

    proptest::proptest! {
        /// Reflection lands inside the interval, is the mirror image for a
        /// point less than one width outside, and is periodic with period 2 w.
        #[test]
        fn reflect_is_a_mirror(lo in -1e3f64..1e3, w in 1e-3f64..1e3, t in -5.0f64..5.0) {
            let hi = lo + w;
            let v = lo + t * w;
            let r = reflect(v, lo, hi);
            proptest::prop_assert!((lo..=hi).contains(&r));
            let tol = 1e-9 * (lo.abs() + w);
            if (-1.0..0.0).contains(&t) {
                proptest::prop_assert!((r - (2.0 * lo - v)).abs() <= tol, "{r} vs {}", 2.0 * lo - v);
            }
            if (1.0..2.0).contains(&t) {
                proptest::prop_assert!((r - (2.0 * hi - v)).abs() <= tol, "{r} vs {}", 2.0 * hi - v);
            }
            let shifted = reflect(v + 2.0 * w, lo, hi);
            proptest::prop_assert!((shifted - r).abs() <= 10.0 * tol, "{shifted} vs {r}");
        }
    }

    #[test]
    fn repair_handles_non_finite_coordinates() {
        let b = Bounds::uniform(3, -2.0, 4.0).expect("valid");
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        for mode in [
            BoundaryHandling::Clamp,
            BoundaryHandling::Reflect,
            BoundaryHandling::Reinitialize,
        ] {
            let mut x = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
            repair(mode, &b, &mut x, &mut rng);
            assert_eq!(x, [1.0, 4.0, -2.0]);
        }
    }

    /// Any finite float: half of the draws with uniformly drawn exponents
    /// (all magnitudes, subnormals and zero included), half uniform in
    /// `[-f64::MAX, f64::MAX]` (so mostly near the float range, where the
    /// width, twice the width or an offset overflow).
    fn any_finite() -> impl proptest::strategy::Strategy<Value = f64> {
        use proptest::strategy::Strategy;
        proptest::prop_oneof![
            proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
            (-1.0f64..=1.0).prop_map(|u| u * f64::MAX),
        ]
    }

    proptest::proptest! {
        /// For bounds anywhere in the float range (any finite lower and upper
        /// bound with a finite width, as `Bounds::new` accepts) and any
        /// coordinate (finite, infinite or NaN), every repaired coordinate
        /// is finite and inside the bounds, in every mode.
        #[test]
        fn repair_is_finite_and_inside_anywhere_in_the_float_range(
            a in any_finite(),
            b in any_finite(),
            v in proptest::prop_oneof![proptest::num::f64::ANY, any_finite()],
            seed in proptest::prelude::any::<u64>(),
        ) {
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            proptest::prop_assume!(lo < hi && (hi - lo).is_finite());
            let bounds = Bounds::new(vec![lo], vec![hi]).expect("valid");
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for mode in [BoundaryHandling::Clamp, BoundaryHandling::Reflect, BoundaryHandling::Reinitialize] {
                let mut x = [v];
                repair(mode, &bounds, &mut x, &mut rng);
                proptest::prop_assert!(x[0].is_finite() && lo <= x[0] && x[0] <= hi,
                    "{mode:?}: {v} in [{lo}, {hi}] -> {}", x[0]);
            }
            let r = reflect(if v.is_finite() { v } else { 0.0 }, lo, hi);
            proptest::prop_assert!(r.is_finite() && lo <= r && r <= hi, "reflect -> {r}");
        }

        /// Near the float range the fallback is still a mirror: a point just
        /// outside a bound lands as far inside it.
        #[test]
        fn reflect_mirrors_near_the_float_range(w in 1e307f64..1.7e308, t in 0.0f64..0.5, at_lower in proptest::prelude::any::<bool>()) {
            let (lo, hi) = (-0.5 * w, 0.5 * w);
            let d = t * w;
            let (v, want) = if at_lower { (lo - d, lo + d) } else { (hi + d, hi - d) };
            let r = reflect(v, lo, hi);
            proptest::prop_assert!(r.is_finite() && lo <= r && r <= hi);
            proptest::prop_assert!((r - want).abs() <= 1e-12 * w, "{v} in [{lo}, {hi}] -> {r}, want {want}");
        }
    }

    /// Two cases near the float range: reflection at [-5e307, 5e307] and the
    /// NaN midpoint of [1e308, 1.7e308] (their sum overflows).
    #[test]
    fn repair_near_the_float_range() {
        approx::assert_relative_eq!(reflect(6e307, -5e307, 5e307), 4e307, max_relative = 1e-15);
        approx::assert_relative_eq!(reflect(-6e307, -5e307, 5e307), -4e307, max_relative = 1e-15);
        // f64::MAX - lo overflows; MAX - lo = 2.2977e308 is one period (2e308)
        // plus 2.977e307, which is inside: lo + 2.977e307.
        approx::assert_relative_eq!(
            reflect(f64::MAX, -5e307, 5e307),
            -5e307 + (f64::MAX - 1.5e308),
            max_relative = 1e-12
        );
        let b = Bounds::uniform(1, 1e308, 1.7e308).expect("valid");
        let mut x = [f64::NAN];
        repair(BoundaryHandling::Reflect, &b, &mut x, &mut ChaCha8Rng::seed_from_u64(0));
        assert_eq!(x[0], 1.35e308);
    }
}
