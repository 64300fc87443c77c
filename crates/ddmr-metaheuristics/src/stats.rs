//! Statistics for comparing optimizers over many seeds: a five-number
//! [`Summary`], the two-sided Mann-Whitney U (Wilcoxon rank-sum) test, and
//! the Hodges-Lehmann shift with its confidence interval, decided against
//! a margin of practical equivalence ([`hodges_lehmann_shift`]).

use crate::StatsError;

/// Mean, sample standard deviation, median, quartiles, best (minimum) and
/// worst (maximum) of a sample of final objective values: the one summary
/// type of the workspace (the experiments' tables use it too).
///
/// ```
/// use ddmr::metaheuristics::Summary;
/// # fn main() -> Result<(), ddmr::metaheuristics::StatsError> {
/// let s = Summary::of(&[3.0, 1.0, 2.0, 10.0])?;
/// assert_eq!((s.median, s.best, s.worst), (2.5, 1.0, 10.0));
/// assert_eq!((s.q1, s.q3), (1.75, 4.75));
/// // Failed runs (NaN or infinite) left out:
/// let s = Summary::of_finite(&[f64::NAN, 1.0, f64::INFINITY, 3.0]).expect("two finite values");
/// assert_eq!((s.n, s.median), (2, 2.0));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (divisor `n - 1`; 0 for a single value,
    /// `+inf` when a value is infinite or the deviation exceeds `f64::MAX`).
    pub sd: f64,
    /// Median (mean of the two middle values for an even count).
    pub median: f64,
    /// First quartile ([`quantile`] 0.25: linear interpolation, R's and
    /// NumPy's default).
    pub q1: f64,
    /// Third quartile ([`quantile`] 0.75).
    pub q3: f64,
    /// Smallest value.
    pub best: f64,
    /// Largest value.
    pub worst: f64,
}

impl Summary {
    /// Summarises `values` (infinite values, e.g. failed runs, are allowed
    /// if they all have the same sign).
    ///
    /// Finite values never overflow the statistics: when the plain sum (or
    /// sum of squares) is not finite, the mean (or standard deviation) is
    /// computed from the values scaled down, so `[f64::MAX, f64::MAX]` has
    /// mean `f64::MAX` and standard deviation 0. Samples whose plain sums
    /// are finite get the plain computation's bits.
    ///
    /// # Errors
    /// [`StatsError::EmptySample`], [`StatsError::NanValue`], or
    /// [`StatsError::MixedInfinities`] for a sample with both `+inf` and
    /// `-inf` (its mean and median would be NaN).
    pub fn of(values: &[f64]) -> Result<Self, StatsError> {
        check_sample("sample", values)?;
        let positive = values.iter().position(|&v| v == f64::INFINITY);
        let negative = values.iter().position(|&v| v == f64::NEG_INFINITY);
        if let (Some(positive), Some(negative)) = (positive, negative) {
            return Err(StatsError::MixedInfinities {
                sample: "sample",
                positive,
                negative,
            });
        }
        let n = values.len();
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let any_infinite = positive.is_some() || negative.is_some();
        let mean = mean_of(values, any_infinite);
        let sd = if any_infinite {
            f64::INFINITY
        } else if n > 1 {
            sd_of(values, mean)
        } else {
            0.0
        };
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            midpoint(sorted[n / 2 - 1], sorted[n / 2])
        };
        Ok(Self {
            n,
            mean,
            sd,
            median,
            q1: quantile_sorted(&sorted, 0.25),
            q3: quantile_sorted(&sorted, 0.75),
            best: sorted[0],
            worst: sorted[n - 1],
        })
    }
}

impl Summary {
    /// Summarises the finite values of `values`, leaving out NaN and
    /// infinite ones (failed runs); `None` when none is finite.
    pub fn of_finite(values: &[f64]) -> Option<Self> {
        let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        Self::of(&finite).ok()
    }
}

/// The `q`-quantile (0 <= q <= 1) of the finite values of `values`, by linear
/// interpolation between order statistics (type 7 of Hyndman and Fan 1996,
/// the default of R and NumPy); `None` when nothing finite remains or `q` is
/// outside [0, 1].
///
/// ```
/// // numpy.quantile([1, 2, 3, 4, 10], [0.25, 0.9]) = [2, 7.6]
/// let x = [10.0, 1.0, 3.0, 2.0, 4.0];
/// assert_eq!(ddmr::metaheuristics::quantile(&x, 0.25), Some(2.0));
/// assert!((ddmr::metaheuristics::quantile(&x, 0.9).unwrap() - 7.6).abs() < 1e-12);
/// assert_eq!(ddmr::metaheuristics::quantile(&[f64::NAN], 0.5), None);
/// ```
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() || !(0.0..=1.0).contains(&q) {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(quantile_sorted(&v, q))
}

/// The mean of a non-empty sample without NaN; when the plain sum of
/// finite values overflows, the sum of the values each divided by `n`,
/// kept within the sample's range (its rounding could step past `f64::MAX`).
#[allow(clippy::cast_precision_loss)] // sample sizes far below 2^53
fn mean_of(values: &[f64], any_infinite: bool) -> f64 {
    let n = values.len() as f64;
    let plain = values.iter().sum::<f64>() / n;
    if plain.is_finite() || any_infinite {
        return plain;
    }
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    });
    values.iter().map(|v| v / n).sum::<f64>().clamp(lo, hi)
}

/// The sample standard deviation of at least two finite values around
/// their finite `mean`; computed on the values divided by the largest
/// magnitude when the plain sum of squares overflows.
#[allow(clippy::cast_precision_loss)] // sample sizes far below 2^53
fn sd_of(values: &[f64], mean: f64) -> f64 {
    let dof = (values.len() - 1) as f64;
    let plain = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / dof).sqrt();
    if plain.is_finite() {
        return plain;
    }
    let scale = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let scaled: Vec<f64> = values.iter().map(|v| v / scale).collect();
    let scaled_mean = mean_of(&scaled, false);
    let scaled_sd = (scaled.iter().map(|u| (u - scaled_mean).powi(2)).sum::<f64>() / dof).sqrt();
    // Infinite only when the deviation itself exceeds `f64::MAX`.
    scaled_sd * scale
}

/// The midpoint of `a <= b`, which overflows only if one of them is
/// infinite (two infinities of opposite sign give NaN).
fn midpoint(a: f64, b: f64) -> f64 {
    let plain = 0.5 * (a + b);
    if plain.is_finite() || a.is_infinite() || b.is_infinite() {
        plain
    } else {
        0.5 * a + 0.5 * b
    }
}

/// Type-7 quantile of a sorted, non-empty slice.
fn quantile_sorted(v: &[f64], q: f64) -> f64 {
    #[allow(clippy::cast_precision_loss)] // sample sizes far below 2^53
    let h = q * (v.len() - 1) as f64;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0 <= h <= len - 1
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    #[allow(clippy::cast_precision_loss)]
    let frac = h - lo as f64;
    if frac == 0.0 {
        // Exact at an order statistic, also for infinite values.
        return v[lo];
    }
    if v[lo].is_infinite() || v[hi].is_infinite() {
        // Between two equal infinities, a finite value and an infinite one,
        // or -inf and +inf (NaN: the interpolation is undefined there).
        return if v[lo] == f64::NEG_INFINITY && v[hi] == f64::INFINITY {
            f64::NAN
        } else if v[lo].is_infinite() {
            v[lo]
        } else {
            v[hi]
        };
    }
    let plain = v[lo] + frac * (v[hi] - v[lo]);
    if plain.is_finite() {
        plain
    } else {
        // The difference of two finite values overflowed.
        (1.0 - frac) * v[lo] + frac * v[hi]
    }
}

fn check_sample(sample: &'static str, values: &[f64]) -> Result<(), StatsError> {
    if values.is_empty() {
        return Err(StatsError::EmptySample { sample });
    }
    if let Some(index) = values.iter().position(|v| v.is_nan()) {
        return Err(StatsError::NanValue { sample, index });
    }
    Ok(())
}

/// The size limit of the exact Mann-Whitney method: `n_a x n_b <= 10,000`
/// (e.g. 100 x 100, 50 x 200 or 10 x 1,000).
///
/// Counting the null distribution of U costs `O(min(n_a, n_b) n_a n_b)`
/// operations and `n_a n_b + 1` counts: about 2 ms at 100 x 100 in a release
/// build, but 50 ms at 250 x 250, 3 s at 1,000 x 1,000, and no answer in
/// 20 s at 20,000 x 20,000. Beyond 120 values in all the counts are kept in
/// f64, and their sum, hence the p-value, loses precision with size
/// (relative error about 6e-14 at 100 x 100, 2e-9 at 200 x 200, 3e-3 at
/// 250 x 250). [`MannWhitneyMethod::Exact`] beyond this limit is
/// [`StatsError::ExactTooLarge`]; [`MannWhitneyMethod::Auto`] uses the exact
/// method only below 50 values per sample (R's `wilcox.test` rule), well
/// inside the limit.
pub const MANN_WHITNEY_EXACT_MAX: usize = 10_000;

/// How the Mann-Whitney p-value is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum MannWhitneyMethod {
    /// Exact when there are no ties and both samples have fewer than 50
    /// values, asymptotic otherwise (the rule of R's `wilcox.test`).
    #[default]
    Auto,
    /// The exact null distribution of U (untied data with `n_a x n_b <=`
    /// [`MANN_WHITNEY_EXACT_MAX`] only).
    Exact,
    /// The normal approximation with tie and continuity corrections.
    Asymptotic,
}

/// The outcome of a two-sided Mann-Whitney U test.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct MannWhitney {
    /// U of the first sample: its rank sum minus `n_a (n_a + 1) / 2` (R's `W`,
    /// SciPy's `U1`); ties get average ranks.
    pub u: f64,
    /// The two-sided p-value, in `[0, 1]`.
    pub p_value: f64,
    /// The method actually used (`Exact` or `Asymptotic`).
    pub method: MannWhitneyMethod,
}

/// Two-sided Mann-Whitney U test of `a` against `b`, method chosen by
/// [`MannWhitneyMethod::Auto`].
///
/// ```
/// use ddmr::metaheuristics::mann_whitney_u;
/// # fn main() -> Result<(), ddmr::metaheuristics::StatsError> {
/// // Two well-separated samples of 5: the exact two-sided p-value is 2 / C(10, 5).
/// let t = mann_whitney_u(&[1.0, 2.0, 3.0, 4.0, 5.0], &[6.0, 7.0, 8.0, 9.0, 10.0])?;
/// assert_eq!(t.u, 0.0);
/// assert!((t.p_value - 2.0 / 252.0).abs() < 1e-15);
/// # Ok(()) }
/// ```
///
/// # Errors
/// [`StatsError::EmptySample`] or [`StatsError::NanValue`].
pub fn mann_whitney_u(a: &[f64], b: &[f64]) -> Result<MannWhitney, StatsError> {
    mann_whitney_u_with(a, b, MannWhitneyMethod::Auto)
}

/// Two-sided Mann-Whitney U test with an explicit method.
///
/// The exact p-value is `min(1, 2 P(U <= min(u, n_a n_b - u)))` under the null
/// distribution, counted exactly with 128-bit integers. The asymptotic one is
/// `2 (1 - Phi((|u - n_a n_b / 2| - 1/2) / sigma))`, `sigma^2 = n_a n_b / 12
/// ((n + 1) - sum(t^3 - t) / (n (n - 1)))` over tie groups of size `t`, as in
/// R's `wilcox.test(correct = TRUE)` and SciPy's `mannwhitneyu`; it is 1 when
/// all values are tied.
///
/// # Errors
/// [`StatsError::EmptySample`], [`StatsError::NanValue`],
/// [`StatsError::ExactTooLarge`] when `Exact` is asked for samples with
/// `n_a x n_b >` [`MANN_WHITNEY_EXACT_MAX`] (checked before any work), or
/// [`StatsError::ExactWithTies`] when `Exact` is asked for tied data.
pub fn mann_whitney_u_with(a: &[f64], b: &[f64], method: MannWhitneyMethod) -> Result<MannWhitney, StatsError> {
    check_sample("a", a)?;
    check_sample("b", b)?;
    let (na, nb) = (a.len(), b.len());
    if method == MannWhitneyMethod::Exact && na.checked_mul(nb).is_none_or(|p| p > MANN_WHITNEY_EXACT_MAX) {
        return Err(StatsError::ExactTooLarge {
            na,
            nb,
            cap: MANN_WHITNEY_EXACT_MAX,
        });
    }
    let n = na + nb;
    let mut pooled: Vec<(f64, bool)> = a
        .iter()
        .map(|&v| (v, true))
        .chain(b.iter().map(|&v| (v, false)))
        .collect();
    pooled.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut rank_sum_a = 0.0;
    let mut tie_term = 0.0;
    let mut tied_values = 0usize;
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && pooled[j].0 == pooled[i].0 {
            j += 1;
        }
        let t = (j - i) as f64;
        // Ranks i+1 ..= j share their average.
        let avg = (i + 1 + j) as f64 / 2.0;
        rank_sum_a += avg * pooled[i..j].iter().filter(|p| p.1).count() as f64;
        if j - i > 1 {
            tie_term += t * t * t - t;
            tied_values += j - i;
        }
        i = j;
    }
    // Sizes in f64 (exact below 2^53), so no product of sizes can overflow.
    let (naf, nbf) = (na as f64, nb as f64);
    let u = rank_sum_a - naf * (naf + 1.0) / 2.0;
    let method = match method {
        MannWhitneyMethod::Auto if tied_values == 0 && na < 50 && nb < 50 => MannWhitneyMethod::Exact,
        MannWhitneyMethod::Auto => MannWhitneyMethod::Asymptotic,
        MannWhitneyMethod::Exact if tied_values > 0 => return Err(StatsError::ExactWithTies { ties: tied_values }),
        m => m,
    };
    let p_value = if method == MannWhitneyMethod::Exact {
        exact_two_sided(u, na, nb)
    } else {
        let mean = naf * nbf / 2.0;
        let nf = n as f64;
        let var = naf * nbf / 12.0 * ((nf + 1.0) - tie_term / (nf * (nf - 1.0)));
        if var <= 0.0 {
            1.0
        } else {
            let d = u - mean;
            let z = (d.abs() - 0.5).max(0.0) / var.sqrt();
            // 2 (1 - Phi(z)) = erfc(z / sqrt 2). libm's erfc (a port of
            // FreeBSD's msun, pure Rust) is correct to about 1 ulp and gives
            // the same bits on every platform, so p-values stay reproducible.
            libm::erfc(z / core::f64::consts::SQRT_2).min(1.0)
        }
    };
    Ok(MannWhitney { u, p_value, method })
}

/// Exact two-sided p-value of an untied U. The counts of U = k over all
/// `C(na + nb, na)` rank assignments are the coefficients of the Gaussian
/// binomial `[na + nb, na]_q`, built as `prod_{i=1}^{na} (1 - q^{nb+i}) / (1 - q^i)`.
/// For very large samples (beyond what 128-bit counts hold) it falls back to f64 counts.
fn exact_two_sided(u: f64, na: usize, nb: usize) -> f64 {
    let (na, nb) = if na <= nb { (na, nb) } else { (nb, na) };
    let max_u = na * nb;
    // U is an integer for untied data; the distribution is symmetric about max_u / 2.
    let k = (u.round() as usize).min(max_u);
    let k = k.min(max_u - k);
    if na + nb <= 120 {
        let c = gaussian_binomial::<i128>(na, nb);
        let total: i128 = c.iter().sum();
        let tail: i128 = c[..=k].iter().sum();
        (2.0 * tail as f64 / total as f64).min(1.0)
    } else {
        let c = gaussian_binomial::<f64>(na, nb);
        let total: f64 = c.iter().sum();
        let tail: f64 = c[..=k].iter().sum();
        (2.0 * tail / total).min(1.0)
    }
}

fn gaussian_binomial<T>(na: usize, nb: usize) -> Vec<T>
where
    T: Copy + Default + core::ops::AddAssign + core::ops::SubAssign + From<u8>,
{
    let max_u = na * nb;
    let mut c = vec![T::default(); max_u + 1];
    c[0] = T::from(1);
    for i in 1..=na {
        // Multiply by (1 - q^(nb + i)): downwards so each term uses the old coefficient.
        let s = nb + i;
        for k in (s..=max_u).rev() {
            let prev = c[k - s];
            c[k] -= prev;
        }
        // Divide by (1 - q^i): the series 1 + q^i + q^2i + ..., i.e. prefix sums with stride i.
        for k in i..=max_u {
            let prev = c[k - i];
            c[k] += prev;
        }
    }
    c
}

mod shift;

pub use shift::{SHIFT_PAIRS_MAX, ShiftDecision, ShiftInterval, hodges_lehmann_shift};

#[cfg(test)]
mod erfc_reference;

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;

    use super::*;

    #[test]
    fn erfc_matches_tabulated_values() {
        // Reference values of erfc to 16+ digits (Abramowitz and Stegun, Table 7.1, extended).
        let table = [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_1),
            (1.5, 0.033_894_853_524_689_27),
            (2.0, 0.004_677_734_981_047_266),
            (3.0, 2.209_049_699_858_544e-5),
            (5.0, 1.537_459_794_428_035e-12),
            (-1.0, 1.842_700_792_949_715),
        ];
        for (x, want) in table {
            assert_relative_eq!(libm::erfc(x), want, max_relative = 1e-15);
        }
    }

    #[test]
    fn gaussian_binomial_counts_sum_to_the_binomial() {
        // [4 + 3, 3]_q has C(7, 3) = 35 terms; coefficients of U for n = (3, 4).
        let c = gaussian_binomial::<i128>(3, 4);
        assert_eq!(c, vec![1, 1, 2, 3, 4, 4, 5, 4, 4, 3, 2, 1, 1]);
        assert_eq!(c.iter().sum::<i128>(), 35);
        let big = gaussian_binomial::<i128>(49, 49);
        // C(98, 49)
        assert_eq!(big.iter().sum::<i128>(), 25_477_612_258_980_856_902_730_428_600);
    }
}
