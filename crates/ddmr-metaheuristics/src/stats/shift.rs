//! The Hodges-Lehmann shift between two samples, its distribution-free
//! confidence interval, and a three-way decision of the interval against a
//! margin of practical equivalence.
//!
//! The estimate is the median of the `n_a n_b` differences `a_i - b_j`
//! (J. L. Hodges, E. L. Lehmann, "Estimates of location based on rank
//! tests", Ann. Math. Statist. 34, 1963); the interval runs from the
//! `k`-th smallest to the `k`-th largest difference, `k` from the null
//! distribution of the Mann-Whitney U (D. F. Bauer, "Constructing
//! confidence sets using rank statistics", JASA 67, 1972; R's
//! `wilcox.test(conf.int = TRUE)` builds the same interval). Checking a
//! `1 - 2 alpha` interval against `[-margin, margin]` is the two one-sided
//! tests procedure at level `alpha` for equivalence (D. J. Schuirmann,
//! J. Pharmacokin. Biopharm. 15, 1987).

use super::{MANN_WHITNEY_EXACT_MAX, MannWhitneyMethod, check_sample, gaussian_binomial};
use crate::StatsError;

/// The most pairwise differences [`hodges_lehmann_shift`] forms (`n_a x
/// n_b`, 32 MB of f64), checked before allocating: 2,000 x 2,000.
pub const SHIFT_PAIRS_MAX: usize = 4_000_000;

/// The Hodges-Lehmann shift of `a` against `b` and its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct ShiftInterval {
    /// The median of the differences `a_i - b_j`.
    pub estimate: f64,
    /// The interval's lower end (`-inf` when the samples are too small for
    /// the confidence asked).
    pub lower: f64,
    /// The interval's upper end (`+inf` when the samples are too small).
    pub upper: f64,
    /// The interval's coverage under the null distribution of U: at least
    /// the confidence asked (exact method; approximate for the asymptotic
    /// one), 1 for the unbounded interval.
    pub coverage: f64,
    /// How `k` was found: `Exact` (untied data, `n_a x n_b <=`
    /// [`MANN_WHITNEY_EXACT_MAX`]) or `Asymptotic` (normal approximation).
    pub method: MannWhitneyMethod,
}

/// Where a shift's interval lies relative to `[-margin, margin]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum ShiftDecision {
    /// The whole interval lies below `-margin`: `a` is lower than `b` by
    /// more than the margin.
    Lower,
    /// The whole interval lies within `[-margin, margin]`: practically
    /// equivalent.
    Equivalent,
    /// The whole interval lies above `margin`.
    Higher,
    /// The interval straddles `-margin` or `margin`: the data decide
    /// nothing at this confidence.
    Inconclusive,
}

impl ShiftInterval {
    /// The decision against a margin of practical equivalence.
    ///
    /// # Errors
    /// [`StatsError::Margin`] unless `margin` is finite and non-negative.
    pub fn decide(&self, margin: f64) -> Result<ShiftDecision, StatsError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(StatsError::Margin { margin });
        }
        Ok(if self.upper < -margin {
            ShiftDecision::Lower
        } else if self.lower > margin {
            ShiftDecision::Higher
        } else if self.lower >= -margin && self.upper <= margin {
            ShiftDecision::Equivalent
        } else {
            ShiftDecision::Inconclusive
        })
    }
}

/// The Hodges-Lehmann shift of `a` against `b` with a two-sided interval
/// of at least `confidence` (e.g. 0.90 for two one-sided tests at 5 %).
///
/// ```
/// use ddmr::metaheuristics::{ShiftDecision, hodges_lehmann_shift};
/// # fn main() -> Result<(), ddmr::metaheuristics::StatsError> {
/// let a = [10.1, 10.3, 10.2, 10.4, 10.0];
/// let b = [11.2, 11.0, 11.1, 11.4, 11.3];
/// let s = hodges_lehmann_shift(&a, &b, 0.90)?;
/// assert!((s.estimate + 1.0).abs() < 1e-12);
/// assert!(s.lower <= s.estimate && s.estimate <= s.upper);
/// assert_eq!(s.decide(0.5)?, ShiftDecision::Lower);
/// assert_eq!(s.decide(2.0)?, ShiftDecision::Equivalent);
/// # Ok(()) }
/// ```
///
/// # Errors
/// [`StatsError::EmptySample`], [`StatsError::NanValue`],
/// [`StatsError::InfiniteValue`] (a difference of infinities is undefined),
/// [`StatsError::Confidence`] unless `0 < confidence < 1`, or
/// [`StatsError::TooManyPairs`] beyond [`SHIFT_PAIRS_MAX`] differences.
pub fn hodges_lehmann_shift(a: &[f64], b: &[f64], confidence: f64) -> Result<ShiftInterval, StatsError> {
    check_sample("a", a)?;
    check_sample("b", b)?;
    for (sample, values) in [("a", a), ("b", b)] {
        if let Some(index) = values.iter().position(|v| v.is_infinite()) {
            return Err(StatsError::InfiniteValue { sample, index });
        }
    }
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(StatsError::Confidence { confidence });
    }
    let (na, nb) = (a.len(), b.len());
    let pairs = na
        .checked_mul(nb)
        .filter(|&p| p <= SHIFT_PAIRS_MAX)
        .ok_or(StatsError::TooManyPairs {
            na,
            nb,
            cap: SHIFT_PAIRS_MAX,
        })?;
    let mut d: Vec<f64> = Vec::with_capacity(pairs);
    for &x in a {
        d.extend(b.iter().map(|&y| x - y));
    }
    d.sort_by(f64::total_cmp);
    let estimate = if pairs % 2 == 1 {
        d[pairs / 2]
    } else {
        0.5 * (d[pairs / 2 - 1] + d[pairs / 2])
    };
    let alpha = 1.0 - confidence;
    let tied = has_ties(a, b);
    let (k, coverage, method) = if !tied && pairs <= MANN_WHITNEY_EXACT_MAX {
        let (k, coverage) = exact_k(na, nb, alpha);
        (k, coverage, MannWhitneyMethod::Exact)
    } else {
        let (k, coverage) = asymptotic_k(na, nb, alpha);
        (k, coverage, MannWhitneyMethod::Asymptotic)
    };
    let (lower, upper) = if k == 0 {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (d[k - 1], d[pairs - k])
    };
    Ok(ShiftInterval {
        estimate,
        lower,
        upper,
        coverage,
        method,
    })
}

/// Whether any value occurs twice in the pooled samples.
fn has_ties(a: &[f64], b: &[f64]) -> bool {
    let mut pooled: Vec<f64> = a.iter().chain(b).copied().collect();
    pooled.sort_by(f64::total_cmp);
    pooled.windows(2).any(|w| w[0] == w[1])
}

/// The largest `k` (1-based order statistic) with `P(U <= k - 1) <= alpha /
/// 2` under the exact null distribution, and the coverage `1 - 2 P(U <= k -
/// 1)`; `k = 0` (coverage 1) when even `k = 1` is too wide a tail.
fn exact_k(na: usize, nb: usize, alpha: f64) -> (usize, f64) {
    let (na, nb) = if na <= nb { (na, nb) } else { (nb, na) };
    let c = gaussian_binomial::<f64>(na, nb);
    let total: f64 = c.iter().sum();
    let mut tail = 0.0;
    let mut k = 0;
    for (u, count) in c.iter().enumerate() {
        let next = tail + count / total;
        // The lower tail up to U = u, for the interval starting at the
        // (u + 1)-th difference; at most half the distribution. The slack
        // keeps a tail of exactly alpha / 2 (1 / 20 for 3 x 3 at 90 %)
        // inside, where `1 - 0.9` rounds below 0.1.
        if next > alpha / 2.0 + 1e-12 || 2 * u >= na * nb {
            break;
        }
        tail = next;
        k = u + 1;
    }
    (k, if k == 0 { 1.0 } else { 1.0 - 2.0 * tail })
}

/// `k` from the normal approximation of U with continuity correction:
/// `k = floor(n_a n_b / 2 + 1/2 - z sigma)`, `z` the `1 - alpha / 2`
/// quantile; and the approximate coverage.
fn asymptotic_k(na: usize, nb: usize, alpha: f64) -> (usize, f64) {
    let (naf, nbf) = (na as f64, nb as f64);
    let mean = naf * nbf / 2.0;
    let sigma = (naf * nbf * (naf + nbf + 1.0) / 12.0).sqrt();
    let z = upper_normal_quantile(alpha / 2.0);
    let k = (mean + 0.5 - z * sigma).floor();
    if k < 1.0 {
        return (0, 1.0);
    }
    // The tail P(U <= k - 1) in the same approximation.
    let zk = (mean - (k - 0.5)) / sigma;
    let coverage = 1.0 - libm::erfc(zk / core::f64::consts::SQRT_2);
    (k as usize, coverage)
}

/// The `z` with `P(Z > z) = p` for a standard normal `Z`, `0 < p < 1/2`,
/// by bisection on libm's `erfc` (the same bits on every platform).
fn upper_normal_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 40.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if 0.5 * libm::erfc(mid / core::f64::consts::SQRT_2) > p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= f64::EPSILON * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_interval_matches_r_wilcox_test() {
        // R: wilcox.test(a, b, conf.int = TRUE, conf.level = 0.9) gives the
        // differences' order statistics k = 5 and 21 of 25 for 5 x 5
        // (P(U <= 4) = 12 / 252 = 0.0476 <= 0.05 < P(U <= 5) = 19 / 252).
        let (k, coverage) = exact_k(5, 5, 0.10);
        assert_eq!(k, 5);
        assert!((coverage - (1.0 - 24.0 / 252.0)).abs() < 1e-14);
        // 3 x 3 at 90 %: P(U = 0) = 1 / 20 = 0.05 exactly: the full range.
        assert_eq!(exact_k(3, 3, 0.10).0, 1);
        // 2 x 2: P(U = 0) = 1 / 6, no bounded interval.
        assert_eq!(exact_k(2, 2, 0.10), (0, 1.0));
    }

    #[test]
    fn asymptotic_k_is_close_to_the_exact_one() {
        for (na, nb) in [(20, 20), (30, 40), (45, 45)] {
            let (ke, _) = exact_k(na, nb, 0.10);
            let (ka, _) = asymptotic_k(na, nb, 0.10);
            assert!(ke.abs_diff(ka) <= 1, "{na} x {nb}: exact {ke}, asymptotic {ka}");
        }
    }

    #[test]
    fn normal_quantile_matches_tables() {
        assert!((upper_normal_quantile(0.05) - 1.644_853_626_951_472_2).abs() < 1e-12);
        assert!((upper_normal_quantile(0.025) - 1.959_963_984_540_054).abs() < 1e-12);
    }

    #[test]
    fn a_pure_shift_is_recovered_and_covered() {
        let b: Vec<f64> = (0..12).map(|i| libm::sin(f64::from(i) * 1.7) * 3.0).collect();
        let a: Vec<f64> = b.iter().map(|v| v + 0.25).collect();
        let s = hodges_lehmann_shift(&a, &b, 0.9).expect("finite samples");
        assert!((s.estimate - 0.25).abs() < 1e-12, "{s:?}");
        assert!(s.lower < 0.25 && 0.25 < s.upper, "{s:?}");
        assert!(s.coverage >= 0.9);
    }

    #[test]
    fn decisions_follow_the_interval() {
        let s = ShiftInterval {
            estimate: 0.0,
            lower: -1.0,
            upper: 2.0,
            coverage: 0.9,
            method: MannWhitneyMethod::Exact,
        };
        assert_eq!(s.decide(0.5), Ok(ShiftDecision::Inconclusive));
        assert_eq!(s.decide(2.0), Ok(ShiftDecision::Equivalent));
        assert_eq!(ShiftInterval { lower: 0.6, ..s }.decide(0.5), Ok(ShiftDecision::Higher));
        assert_eq!(
            ShiftInterval {
                lower: -3.0,
                upper: -0.6,
                ..s
            }
            .decide(0.5),
            Ok(ShiftDecision::Lower)
        );
        assert!(matches!(s.decide(f64::NAN), Err(StatsError::Margin { .. })));
        assert!(matches!(s.decide(-1.0), Err(StatsError::Margin { .. })));
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        assert!(matches!(
            hodges_lehmann_shift(&[], &[1.0], 0.9),
            Err(StatsError::EmptySample { .. })
        ));
        assert!(matches!(
            hodges_lehmann_shift(&[1.0, f64::INFINITY], &[1.0], 0.9),
            Err(StatsError::InfiniteValue { sample: "a", index: 1 })
        ));
        for c in [0.0, 1.0, f64::NAN] {
            assert!(matches!(
                hodges_lehmann_shift(&[1.0], &[2.0], c),
                Err(StatsError::Confidence { .. })
            ));
        }
    }
}
