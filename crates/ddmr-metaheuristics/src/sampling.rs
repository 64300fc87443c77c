//! Fast, platform-independent samplers for the Levy flights of FPA: a
//! ziggurat standard normal and inlined `ln`/`exp` kernels.
//!
//! A Levy step needs two normals and a power per dimension; with the system
//! libm (Box-Muller's `sin`/`cos`/`ln` plus `powf`) that alone cost about
//! 80 ns per dimension. These kernels use only `+ - * /`, `sqrt` and bit
//! operations, so they inline, pipeline, and give the same bits on every
//! IEEE 754 platform.

use std::sync::OnceLock;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

const LN2_HI: f64 = 6.931_471_803_691_238e-1; // 0x3FE62E42FEE00000: k * LN2_HI is exact
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// Natural logarithm of a positive, finite, normal `x`, to about 1 ulp.
///
/// `x = 2^e m` with `m` in `[sqrt(1/2), sqrt(2))`, and `ln m = 2 atanh(s)`,
/// `s = (m - 1) / (m + 1)`, by its odd series to `s^21` (`|s| <= 0.1716`, so the
/// first omitted term is below 1e-17 of the result). Subnormal, zero,
/// negative and non-finite inputs are not supported (the callers never pass them).
#[inline]
pub(crate) fn ln(x: f64) -> f64 {
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > core::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    // Horner's scheme from the highest term, the same operations in the
    // same order as the nested form `1 + z (1/3 + z (1/5 + ...))`.
    let mut p = 1.0 / 21.0;
    for d in [19.0, 17.0, 15.0, 13.0, 11.0, 9.0, 7.0, 5.0, 3.0] {
        p = p * z + 1.0 / d;
    }
    let p = p * z + 1.0;
    let ef = e as f64;
    ef * LN2_HI + (2.0 * s * p + ef * LN2_LO)
}

/// `e^y` for `y` in about `[-708, 709]`, to about 1 ulp: `y = k ln 2 + r`,
/// `|r| <= ln(2) / 2`, and `e^r` by its Taylor series to `r^13`. Outside that
/// range it returns 0 or `+inf`.
#[inline]
pub(crate) fn exp(y: f64) -> f64 {
    if y > 709.0 {
        return f64::INFINITY;
    }
    if y < -708.0 {
        return 0.0;
    }
    let t = y * core::f64::consts::LOG2_E;
    // Round to nearest without a libm call.
    let k = (if t >= 0.0 { t + 0.5 } else { t - 0.5 }) as i64;
    let kf = k as f64;
    let r = (y - kf * LN2_HI) - kf * LN2_LO;
    let mut p = 1.0 / 6_227_020_800.0; // 1/13!
    for d in [
        479_001_600.0, // 12!
        39_916_800.0,
        3_628_800.0,
        362_880.0,
        40_320.0,
        5_040.0,
        720.0,
        120.0,
        24.0,
        6.0,
        2.0,
        1.0,
        1.0,
    ] {
        p = p * r + 1.0 / d;
    }
    p * f64::from_bits(((k + 1023) as u64) << 52)
}

/// The standard normal density without its constant, `exp(-x^2 / 2)`.
#[inline]
fn gauss(x: f64) -> f64 {
    exp(-0.5 * x * x)
}

/// `x^a` for a fixed exponent `a` and positive normal `x`, by tables: with
/// `x = 2^e m`, `m = c_j (1 + t)` where `c_j` is the centre of the `j`-th of
/// 128 slices of `[1, 2)` (so `|t| <= 1/256`), `x^a = (2^a)^e c_j^a (1 + t)^a`,
/// the last factor by its binomial series to `t^6` (first omitted term below
/// 1e-17). Exponents outside the table fall back to `powf`.
#[derive(Debug, Clone)]
pub(crate) struct Power {
    a: f64,
    /// `2^(a e)` for `e` in `E_MIN..=E_MAX`.
    pow2: [f64; (E_MAX - E_MIN + 1) as usize],
    /// `1 / c_j`, rounded.
    inv_c: [f64; 128],
    /// `(1 / inv_c[j])^a`, so the identity `m = (1 / inv_c) (1 + t)` holds for the stored value.
    c_pow: [f64; 128],
    /// Binomial coefficients `C(a, k)`, `k = 1..=6`.
    binom: [f64; 6],
}

const E_MIN: i64 = -64;
const E_MAX: i64 = 3;

impl Power {
    pub(crate) fn new(a: f64) -> Self {
        let mut pow2 = [0.0; (E_MAX - E_MIN + 1) as usize];
        for (k, p) in pow2.iter_mut().enumerate() {
            // (2^e)^a with 2^e exact; 2^(a e) would amplify the rounding of a e.
            *p = libm::pow(2f64.powi((E_MIN + k as i64) as i32), a);
        }
        let mut inv_c = [0.0; 128];
        let mut c_pow = [0.0; 128];
        for j in 0..128 {
            inv_c[j] = 1.0 / (1.0 + (j as f64 + 0.5) / 128.0);
            c_pow[j] = libm::pow(inv_c[j], -a);
        }
        let mut binom = [0.0; 6];
        let mut c = 1.0;
        for (k, b) in binom.iter_mut().enumerate() {
            c *= (a - k as f64) / (k + 1) as f64;
            *b = c;
        }
        Self {
            a,
            pow2,
            inv_c,
            c_pow,
            binom,
        }
    }

    /// `x^a` for positive, finite, normal `x`.
    #[inline]
    pub(crate) fn pow(&self, x: f64) -> f64 {
        let bits = x.to_bits();
        let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
        if !(E_MIN..=E_MAX).contains(&e) {
            return libm::pow(x, self.a);
        }
        let j = ((bits >> 45) & 0x7f) as usize;
        let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
        let t = m * self.inv_c[j] - 1.0;
        let b = &self.binom;
        // Estrin-like split to shorten the dependency chain.
        let t2 = t * t;
        let lo = 1.0 + t * b[0];
        let mid = b[1] + t * b[2];
        let hi = b[3] + t * b[4] + t2 * b[5];
        let series = lo + t2 * (mid + t2 * hi);
        self.pow2[(e - E_MIN) as usize] * self.c_pow[j] * series
    }
}

const LAYERS: usize = 256;
/// Right end of the base layer (Marsaglia and Tsang 2000, 256 layers).
const R: f64 = 3.654_152_885_361_009;

/// `erfc(R / sqrt 2)`, the tail mass that sizes every layer, frozen as the
/// bits the tables were first built with (a hand-written erfc, since
/// replaced by `libm::erfc`, which differs from it by 4 ulp here): changing
/// it would move every layer boundary by an ulp and so every seeded normal
/// draw, breaking bit-for-bit reproduction of earlier runs. The test
/// `frozen_tail_mass_is_erfc` checks it against libm.
const ERFC_R_OVER_SQRT2: f64 = f64::from_bits(0x3f30_e911_1884_f978);

#[derive(Debug)]
struct Tables {
    /// `x[0] = v / f(R)`, `x[1] = R`, ..., `x[256] = 0`: right ends of the layers.
    x: [f64; LAYERS + 1],
    /// `f(x[i])`, with `f(x[256]) = 1`.
    f: [f64; LAYERS + 1],
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        // Area of each layer: the base rectangle plus the tail beyond R.
        let v = R * gauss(R) + (core::f64::consts::PI / 2.0).sqrt() * ERFC_R_OVER_SQRT2;
        let mut x = [0.0; LAYERS + 1];
        x[0] = v / gauss(R);
        x[1] = R;
        for i in 1..LAYERS {
            let a = v / x[i] + gauss(x[i]);
            x[i + 1] = if a < 1.0 { (-2.0 * ln(a)).sqrt() } else { 0.0 };
        }
        x[LAYERS] = 0.0;
        let mut f = [0.0; LAYERS + 1];
        for (fi, xi) in f.iter_mut().zip(&x) {
            *fi = gauss(*xi);
        }
        f[LAYERS] = 1.0;
        Tables { x, f }
    })
}

/// A uniform draw in [0, 1) from the top 53 bits of a word.
#[inline]
fn unit_from(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Standard normal draws by the ziggurat method (G. Marsaglia and W. W.
/// Tsang, "The Ziggurat Method for Generating Random Variables", J. Stat.
/// Software 5(8), 2000), 256 layers. One 64-bit word per draw in about 99%
/// of cases: its low 8 bits pick the layer, its top 53 bits the abscissa
/// and sign. A copyable handle to the shared tables, so the hot path neither
/// checks their initialisation nor makes a call.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Normal {
    t: &'static Tables,
}

impl Normal {
    pub(crate) fn new() -> Self {
        Self { t: tables() }
    }

    /// One draw.
    #[cfg(test)]
    pub(crate) fn sample(self, rng: &mut ChaCha8Rng) -> f64 {
        self.sample_word(rng.next_u64(), rng)
    }

    /// One draw started from the random word `bits`; the rare rejected
    /// draws continue with words from `rng`.
    #[inline(always)]
    pub(crate) fn sample_word(self, bits: u64, rng: &mut ChaCha8Rng) -> f64 {
        let i = (bits & 0xff) as usize;
        let u = 2.0 * unit_from(bits) - 1.0;
        let x = u * self.t.x[i];
        if x.abs() < self.t.x[i + 1] {
            return x;
        }
        self.edge(rng, i, u, x)
    }

    /// The rare case (about 1%): the tail beyond `R`, or a point in a wedge
    /// that is tested against the density, then fresh draws if rejected.
    #[cold]
    #[inline(never)]
    fn edge(self, rng: &mut ChaCha8Rng, mut i: usize, mut u: f64, mut x: f64) -> f64 {
        let t = self.t;
        loop {
            if i == 0 {
                // The tail beyond R (Marsaglia 1964): exponential proposals.
                loop {
                    let a = -ln(1.0 - unit_from(rng.next_u64())) / R;
                    let b = -ln(1.0 - unit_from(rng.next_u64()));
                    if 2.0 * b >= a * a {
                        return if u < 0.0 { -(R + a) } else { R + a };
                    }
                }
            }
            let y = t.f[i] + (t.f[i + 1] - t.f[i]) * unit_from(rng.next_u64());
            if y < gauss(x) {
                return x;
            }
            let bits = rng.next_u64();
            i = (bits & 0xff) as usize;
            u = 2.0 * unit_from(bits) - 1.0;
            x = u * t.x[i];
            if x.abs() < t.x[i + 1] {
                return x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use rand::SeedableRng;

    use super::*;

    #[test]
    fn ln_matches_std_over_many_decades() {
        let mut x = 1e-300;
        while x < 1e300 {
            for m in [1.0, 1.1, 1.41, 1.415, 1.9, 2.7] {
                let v = x * m;
                assert_relative_eq!(ln(v), libm::log(v), max_relative = 4e-16, epsilon = 1e-300);
            }
            x *= 7.3;
        }
        assert_eq!(ln(1.0), 0.0);
        assert_relative_eq!(ln(core::f64::consts::E), 1.0, max_relative = 3e-16);
    }

    #[test]
    fn exp_matches_std_over_its_range() {
        let mut y = -708.0;
        while y < 709.0 {
            assert_relative_eq!(exp(y), libm::exp(y), max_relative = 6e-16);
            y += 0.137;
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(800.0), f64::INFINITY);
        assert_eq!(exp(-800.0), 0.0);
    }

    #[test]
    fn table_power_matches_powf() {
        for a in [-1.0 / 1.5, -1.0 / 0.3, -1.0 / 1.99, 0.5] {
            let p = Power::new(a);
            let mut x = 1e-30;
            while x < 1e3 {
                for m in [1.0, 1.003, 1.25, 1.4999, 1.99] {
                    let v = x * m;
                    // Rounding of t = m / c - 1 is amplified by |a|: up to 2.6e-15 measured at a = -1/0.3.
                    assert_relative_eq!(p.pow(v), libm::pow(v, a), max_relative = 4e-15);
                }
                x *= 1.37;
            }
            // Outside the table's exponents: the powf fallback.
            assert_relative_eq!(p.pow(1e-100), libm::pow(1e-100f64, a), max_relative = 1e-15);
            assert_relative_eq!(p.pow(1e10), libm::pow(1e10f64, a), max_relative = 1e-15);
        }
    }

    #[test]
    fn ziggurat_tables_close_at_the_top() {
        let t = tables();
        // Each layer has the same area v; the top one spans [f(x[255]), 1].
        let v = t.x[1] * (t.f[2] - t.f[1]);
        let top = t.x[255] * (1.0 - t.f[255]);
        assert_relative_eq!(top, v, max_relative = 1e-6);
        assert!(t.x.windows(2).all(|w| w[0] > w[1]));
    }

    #[test]
    fn frozen_tail_mass_is_erfc() {
        let x = R / core::f64::consts::SQRT_2;
        assert_relative_eq!(ERFC_R_OVER_SQRT2, libm::erfc(x), max_relative = 1e-15);
        assert_eq!(ERFC_R_OVER_SQRT2, 2.580_324_876_539_012_5e-4);
    }

    /// Standard normal CDF via erfc.
    fn phi(z: f64) -> f64 {
        0.5 * libm::erfc(-z / core::f64::consts::SQRT_2)
    }

    #[test]
    fn normal_draws_have_the_normal_distribution() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let n = 400_000usize;
        let normal = Normal::new();
        let mut xs: Vec<f64> = (0..n).map(|_| normal.sample(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let kurt = xs.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n as f64 / (var * var);
        // Standard errors: mean 0.0016, variance 0.0022, kurtosis about 0.008.
        assert!(mean.abs() < 0.008, "mean {mean}");
        assert!((var - 1.0).abs() < 0.011, "variance {var}");
        assert!((kurt - 3.0).abs() < 0.05, "kurtosis {kurt}");
        // Kolmogorov-Smirnov distance; the 0.1% critical value for n = 400,000 is 1.95 / sqrt(n) = 0.0031.
        xs.sort_by(f64::total_cmp);
        let d = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let c = phi(x);
                (c - i as f64 / n as f64)
                    .abs()
                    .max((c - (i + 1) as f64 / n as f64).abs())
            })
            .fold(0.0, f64::max);
        assert!(d < 0.0031, "KS distance {d}");
        // The tail beyond R, drawn by the separate tail sampler: P(|x| > R) = 2.58e-4, about 103 of 400,000.
        let tail = xs.iter().filter(|x| x.abs() > R).count();
        assert!((60..=150).contains(&tail), "{tail} draws beyond R");
        let expected = 2.0 * (1.0 - phi(R)) * n as f64;
        assert!(
            (tail as f64 - expected).abs() < 5.0 * expected.sqrt(),
            "{tail} vs {expected}"
        );
    }
}
