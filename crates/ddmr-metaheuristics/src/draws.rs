//! The random draws the algorithms share: uniform numbers in `[0, 1)` and
//! in an interval, uniform indices (one, one other than a given index, a
//! distinct pair) and a uniform population in the box. Each takes the
//! caller's `ChaCha8Rng`, so a run's draws follow from its seed alone.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::Bounds;

/// A uniform draw in [0, 1).
#[inline]
pub(crate) fn unit(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// A uniform index in `0..n` (`n >= 1`). Unbiased, unlike `round(1 + (n - 1) rand)`
/// in several published codes, which picks the two end indices half as often
/// as the others.
#[inline]
pub(crate) fn index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    rng.random_range(0..n)
}

/// A uniform index in `0..n` other than `except` (`n >= 2`).
#[inline]
pub(crate) fn index_except(rng: &mut ChaCha8Rng, n: usize, except: usize) -> usize {
    let r = rng.random_range(0..n - 1);
    if r >= except { r + 1 } else { r }
}

/// A uniformly drawn ordered pair of distinct indices in `0..n` (`n >= 2`).
#[inline]
pub(crate) fn distinct_pair(rng: &mut ChaCha8Rng, n: usize) -> (usize, usize) {
    let a = rng.random_range(0..n);
    (a, index_except(rng, n, a))
}

/// `n` points drawn uniformly in the box, row-major (`n * dim` values).
pub(crate) fn random_population(bounds: &Bounds, n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let d = bounds.dim();
    let mut out = Vec::with_capacity(n * d);
    for _ in 0..n {
        for (lo, hi) in bounds.lower().iter().zip(bounds.upper()) {
            out.push(uniform_in(rng, *lo, *hi));
        }
    }
    out
}

/// A uniform draw in `[lo, hi]`.
#[inline]
pub(crate) fn uniform_in(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    // lo + (hi - lo) u can round up to exactly hi, never above it for u < 1;
    // the min() guards the last ulp anyway.
    (lo + (hi - lo) * unit(rng)).min(hi)
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn index_except_is_uniform_over_the_others() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut counts = [0usize; 5];
        let n = 50_000;
        for _ in 0..n {
            counts[index_except(&mut rng, 5, 2)] += 1;
        }
        assert_eq!(counts[2], 0);
        // Each of the other four: expected 12,500, sd about 97; 5 sd of slack.
        for (i, &c) in counts.iter().enumerate().filter(|(i, _)| *i != 2) {
            assert!((c as f64 - 12_500.0).abs() < 500.0, "index {i}: {c}");
        }
    }

    #[test]
    fn distinct_pair_covers_every_ordered_pair() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut counts = [[0usize; 4]; 4];
        for _ in 0..48_000 {
            let (a, b) = distinct_pair(&mut rng, 4);
            counts[a][b] += 1;
        }
        // 12 ordered pairs, 4,000 each expected (sd about 60).
        for (a, row) in counts.iter().enumerate() {
            for (b, &c) in row.iter().enumerate() {
                if a == b {
                    assert_eq!(c, 0);
                } else {
                    assert!((c as f64 - 4_000.0).abs() < 300.0, "({a}, {b}): {c}");
                }
            }
        }
    }
}
