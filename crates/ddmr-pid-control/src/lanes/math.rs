//! `floor`, angle wrapping, `sin`/`cos` and `atan2` on [`Lanes`], from
//! correctly rounded operations only (see the parent module).
//!
//! The coefficients are those of Cephes' `sin.c`, `cos.c` and `atan.c`
//! (Moshier 1989): degree-13 and degree-14 polynomials for sine and cosine
//! on |z| <= pi/4, after a three-part (Cody-Waite) reduction by multiples
//! of pi/2; for the arctangent, a rational function of degree (4, 5) on
//! |t| <= 0.66.

// The coefficients are written with all the digits Cephes publishes, so
// they can be checked against the source; the compiler rounds them once.
#![allow(clippy::excessive_precision)]

use core::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI, TAU};

use super::Lanes;

/// `2^52`: at and above this magnitude every double is an integer, and
/// below it adding and subtracting `±2^52` rounds to the nearest integer
/// (ties to even) in the default rounding mode.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// Nearest integer (ties to even); exact for every finite `x`.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn round<L: Lanes>(x: L) -> L {
    let t = L::select(x.lt(L::splat(0.0)), L::splat(-TWO_52), L::splat(TWO_52));
    L::select(x.abs().lt(L::splat(TWO_52)), (x + t) - t, x)
}

/// `floor(x)`, exact for every finite `x` (the sign of a zero aside).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn floor<L: Lanes>(x: L) -> L {
    let r = round(x);
    r - L::select(r.gt(x), L::splat(1.0), L::splat(0.0))
}

/// Horner's rule, highest coefficient first (Cephes' `polevl`).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn poly<L: Lanes>(x: L, c: &[f64]) -> L {
    let mut acc = L::splat(c[0]);
    for &k in &c[1..] {
        acc = acc * x + L::splat(k);
    }
    acc
}

/// Horner's rule with an implicit leading coefficient 1 (Cephes' `p1evl`).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn poly1<L: Lanes>(x: L, c: &[f64]) -> L {
    let mut acc = x + L::splat(c[0]);
    for &k in &c[1..] {
        acc = acc * x + L::splat(k);
    }
    acc
}

/// Whether each lane lies in (-pi, pi].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn wrapped<L: Lanes>(a: L) -> L::Mask {
    L::and(a.gt(L::splat(-PI)), a.le(L::splat(PI)))
}

/// The angle wrapped into (-pi, pi], as `ddmr_kinematics::normalize_angle`:
/// unchanged inside, one turn added or taken away when that suffices
/// (exactly the same arithmetic), otherwise by whole turns; NaN for
/// non-finite lanes.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn wrap_angle<L: Lanes>(a: L) -> L {
    let inside = wrapped(a);
    if !L::any(L::not(inside)) {
        return a;
    }
    let once = L::select(a.gt(L::splat(PI)), a - L::splat(TAU), a + L::splat(TAU));
    let once_ok = wrapped(once);
    let near = L::select(inside, a, once);
    let near_ok = L::or(inside, once_ok);
    if !L::any(L::not(near_ok)) {
        return near;
    }
    // Rare: more than one turn away (or not finite).
    let k = floor((a + L::splat(PI)) / L::splat(TAU));
    let mut r = a - k * L::splat(TAU);
    r = L::select(r.le(L::splat(-PI)), r + L::splat(TAU), r);
    r = L::select(r.gt(L::splat(PI)), r - L::splat(TAU), r);
    let far = L::select(a.finite(), r, L::splat(f64::NAN));
    L::select(near_ok, near, far)
}

/// `1.5 * 2^52`: adding it to a value of magnitude below `2^51` rounds
/// that value to the nearest integer (ties to even), whose low bits then
/// sit in the lowest mantissa bits of the sum.
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;
/// Beyond this magnitude [`sin_cos`] returns NaN (`2^51`).
const SIN_COS_LIMIT: f64 = 2_251_799_813_685_248.0;
// pi/2 in three parts (twice Cephes' DP1, DP2, DP3: the first two have
// trailing zero bits, so `q * P1` and `q * P2` are exact for moderate `q`).
const P1: f64 = 2.0 * 7.853_981_256_484_985_351_56e-1;
const P2: f64 = 2.0 * 3.774_894_707_930_798_176_68e-8;
const P3: f64 = 2.0 * 2.695_151_429_079_059_526_45e-15;
const SIN_COEF: [f64; 6] = [
    1.589_623_015_765_465_680_60e-10,
    -2.505_074_776_285_780_728_66e-8,
    2.755_731_362_138_572_452_13e-6,
    -1.984_126_982_958_953_859_96e-4,
    8.333_333_333_322_118_588_78e-3,
    -1.666_666_666_666_663_072_95e-1,
];
const COS_COEF: [f64; 6] = [
    -1.135_853_652_138_768_173_00e-11,
    2.087_570_084_197_473_167_78e-9,
    -2.755_731_417_929_673_881_12e-7,
    2.480_158_728_885_170_453_48e-5,
    -1.388_888_888_887_305_641_16e-3,
    4.166_666_666_666_659_292_18e-2,
];

/// `(sin x, cos x)`. `x` is reduced by the nearest multiple `q` of pi/2
/// (three-part Cody-Waite, so `|z| <= pi/4`), Cephes' polynomials give
/// `sin z` and `cos z`, and `q mod 4` picks and signs them. Accurate to a
/// few ulps for `|x|` up to about `2^30`, less accurate up to `2^51`, NaN
/// beyond and for non-finite lanes.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn sin_cos<L: Lanes>(x: L) -> (L, L) {
    // Unguarded rounding: beyond 2^51 the result is replaced by NaN below.
    // `x * 2/pi + ROUND_SHIFT` lies in (2^52, 2^53), where the doubles are
    // the integers, so it rounds `x * 2/pi` to the nearest integer `q`
    // (ties to even) and its two lowest mantissa bits are `q mod 4`.
    let shifted = x * L::splat(FRAC_2_PI) + L::splat(ROUND_SHIFT);
    let q = shifted - L::splat(ROUND_SHIFT);
    let z = ((x - q * L::splat(P1)) - q * L::splat(P2)) - q * L::splat(P3);
    let (ps, pc) = sin_cos_kernel(z);
    // Quadrant 0: (ps, pc); 1: (pc, -ps); 2: (-ps, -pc); 3: (-pc, ps).
    let odd = shifted.bit_set(0);
    let high = shifted.bit_set(1);
    let s = L::select(odd, pc, ps);
    let c = L::select(odd, ps, pc);
    let s = L::select(high, -s, s);
    let c = L::select(L::xor(odd, high), -c, c);
    let usable = x.abs().lt(L::splat(SIN_COS_LIMIT));
    if !L::any(L::not(usable)) {
        return (s, c);
    }
    let nan = L::splat(f64::NAN);
    (L::select(usable, s, nan), L::select(usable, c, nan))
}

/// Cephes' polynomials for `(sin z, cos z)` on `|z| <= pi/4`.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn sin_cos_kernel<L: Lanes>(z: L) -> (L, L) {
    let zz = z * z;
    let ps = z + z * zz * poly(zz, &SIN_COEF);
    let pc = L::splat(1.0) - L::splat(0.5) * zz + zz * zz * poly(zz, &COS_COEF);
    (ps, pc)
}

/// Below this magnitude Cephes' polynomials hold without reduction (they
/// are fitted on `|x| <= pi/4`; this bound keeps clear of the edge).
const SMALL_ANGLE: f64 = 0.75;

/// `(sin(x) / x, sin x, cos x)` for an angle that is usually small (half
/// a heading change in one time step). Below [`SMALL_ANGLE`] all three
/// come from one evaluation of Cephes' polynomials: `sin(x) / x` is
/// `1 + x^2 P(x^2)` where `sin x = x + x^3 P(x^2)`, so it needs no
/// division and no separate series, and `sin x` is then `x` times it. A
/// lane at or above the bound takes `sin_cos` and a division (`1` at 0 is
/// never reached there). Each lane's value depends on its own argument
/// only: every lane below the bound gets the polynomial form whether or
/// not another lane is above it.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn sinc_sin_cos<L: Lanes>(x: L) -> (L, L, L) {
    let xx = x * x;
    let sinc = L::splat(1.0) + xx * poly(xx, &SIN_COEF);
    let c = L::splat(1.0) - L::splat(0.5) * xx + xx * xx * poly(xx, &COS_COEF);
    let s = x * sinc;
    let small = x.abs().lt(L::splat(SMALL_ANGLE));
    if !L::any(L::not(small)) {
        return (sinc, s, c);
    }
    let (fs, fc) = sin_cos(x);
    let fsinc = fs / L::select(small, L::splat(1.0), x);
    (
        L::select(small, sinc, fsinc),
        L::select(small, s, fs),
        L::select(small, c, fc),
    )
}

const MOREBITS: f64 = 6.123_233_995_736_765_886_130e-17;
const ATAN_P: [f64; 5] = [
    -8.750_608_600_031_904_122_785e-1,
    -1.615_753_718_733_365_076_637e1,
    -7.500_855_792_314_704_667_340e1,
    -1.228_866_684_490_136_173_410e2,
    -6.485_021_904_942_025_371_773e1,
];
const ATAN_Q: [f64; 5] = [
    2.485_846_490_142_306_297_962e1,
    1.650_270_098_316_988_542_046e2,
    4.328_810_604_912_902_668_951e2,
    4.853_903_996_359_136_964_868e2,
    1.945_506_571_482_613_964_425e2,
];

/// `atan2(y, x)` in [-pi, pi], as `f64::atan2` up to a few ulps for finite
/// inputs; `0` when both are zero.
///
/// With `lo = min(|x|, |y|)` and `hi = max(|x|, |y|)`, `atan(lo / hi)` is
/// Cephes' rational function on `t = lo / hi` when `t <= 0.66`, and
/// `pi/4 + atan((lo - hi) / (lo + hi))` above (one division either way);
/// the octant is then restored with pi/2 and pi and their low parts.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn atan2<L: Lanes>(y: L, x: L) -> L {
    let zero = L::splat(0.0);
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay.gt(ax);
    let hi = L::select(steep, ay, ax);
    let lo = L::select(steep, ax, ay);
    let mid = lo.gt(L::splat(0.66) * hi);
    let num = L::select(mid, lo - hi, lo);
    let den = L::select(mid, lo + hi, L::select(hi.eq(zero), L::splat(1.0), hi));
    let t = num / den;
    let z = t * t;
    let r = z * poly(z, &ATAN_P) / poly1(z, &ATAN_Q);
    let mut a = t * r + t;
    a = L::select(mid, L::splat(FRAC_PI_4) + (a + L::splat(0.5 * MOREBITS)), a);
    a = L::select(steep, (L::splat(FRAC_PI_2) - a) + L::splat(MOREBITS), a);
    a = L::select(x.lt(zero), (L::splat(PI) - a) + L::splat(2.0 * MOREBITS), a);
    L::select(y.lt(zero), -a, a)
}

#[cfg(test)]
mod tests;
