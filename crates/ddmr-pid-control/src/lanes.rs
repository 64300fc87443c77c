//! Several closed-loop simulations side by side: a small lane abstraction
//! over `f64` (one lane) and fixed-size lane arrays ([`Arr`]) that the
//! compiler vectorises, and the elementary functions the simulations need,
//! written once for all of them. The batched kernels are compiled for
//! AVX-512, AVX2 and the x86-64 baseline and one is picked at run time
//! (`multiversion`); no `unsafe` here, no target flags asked of users.
//!
//! # Why the results are the same on every CPU and in every lane
//! Everything here is built from IEEE 754 operations that are correctly
//! rounded by definition: `+ - * /`, `sqrt`, comparisons, selects and sign
//! manipulation. No fused multiply-add (Rust never contracts `a * b + c`
//! by itself, even in a function compiled with FMA enabled, and `mul_add`
//! is not used), no libm call, no approximate reciprocal. Each such
//! operation gives the same bits on SSE2, AVX2, AVX-512 or scalar code, so
//! a lane's result is the same in an `f64` run, in any lane of any width,
//! in a batch of any size, with any thread count and on any x86-64 CPU.
//! The `lanes_match_scalar` tests check it bit for bit, on [`Arr`] and on
//! the `wide` crate's explicit SSE/AVX vectors.
//!
//! Inlining: the lane operations and the kernels are `inline(always)` in
//! optimised builds, so each dispatched version is compiled whole for its
//! instruction set (a call to a function compiled for the baseline would
//! fall back to SSE2); in debug builds they are only `inline`, because a
//! whole kernel inlined without optimisation needs a larger stack frame
//! than a test thread has.
//!
//! `sin`, `cos` and `atan2` are polynomial and rational approximations with
//! the coefficients of Cephes (S. L. Moshier, *Methods and Programs for
//! Mathematical Functions*, 1989): within a few units in the last place of
//! the correctly rounded value on the ranges the simulations use (tested
//! against the standard library below).

mod math;

pub(crate) use math::{atan2, sin_cos, sinc_sin_cos, wrap_angle};

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A vector of `WIDTH` independent `f64` lanes.
pub(crate) trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// A per-lane boolean.
    type Mask: Copy;
    /// Number of lanes.
    const WIDTH: usize;

    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// The lanes from `v[..WIDTH]`.
    fn load(v: &[f64]) -> Self;
    /// Writes the lanes to `out[..WIDTH]`.
    fn store(self, out: &mut [f64]);

    /// Correctly rounded square root.
    fn sqrt(self) -> Self;
    /// Absolute value (clears the sign bit).
    fn abs(self) -> Self;

    /// `self < o`, false for NaN.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o`, false for NaN.
    fn le(self, o: Self) -> Self::Mask;
    /// `self > o`, false for NaN.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self == o`, false for NaN.
    fn eq(self, o: Self) -> Self::Mask;
    /// Lanes that are neither infinite nor NaN.
    fn finite(self) -> Self::Mask;
    /// Where `m`, `a`; elsewhere `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;

    /// Lane-wise and.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Lane-wise or.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Lane-wise not.
    fn not(a: Self::Mask) -> Self::Mask;
    /// Lane-wise exclusive or.
    fn xor(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Lanes whose IEEE 754 bit pattern has bit `bit` (0 = the lowest
    /// mantissa bit) set.
    fn bit_set(self, bit: u32) -> Self::Mask;
    /// Whether any lane is set.
    fn any(m: Self::Mask) -> bool;
    /// The mask with every lane `v`.
    fn mask(v: bool) -> Self::Mask;

    /// `self` clamped into `[lo, hi]` by comparisons: NaN stays NaN, as
    /// with `f64::clamp`.
    #[inline]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        Self::select(self.lt(lo), lo, Self::select(self.gt(hi), hi, self))
    }

    /// The larger of two non-NaN values (`o` when they are equal).
    #[inline]
    fn max_of(self, o: Self) -> Self {
        Self::select(self.gt(o), self, o)
    }
}

impl Lanes for f64 {
    type Mask = bool;
    const WIDTH: usize = 1;

    #[inline]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline]
    fn load(v: &[f64]) -> Self {
        v[0]
    }
    #[inline]
    fn store(self, out: &mut [f64]) {
        out[0] = self;
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline]
    fn not(a: bool) -> bool {
        !a
    }
    #[inline]
    fn xor(a: bool, b: bool) -> bool {
        a ^ b
    }
    #[inline]
    fn bit_set(self, bit: u32) -> bool {
        (self.to_bits() >> bit) & 1 == 1
    }
    #[inline]
    fn any(m: bool) -> bool {
        m
    }
    #[inline]
    fn mask(v: bool) -> bool {
        v
    }
}

/// `Lanes` for a `wide` vector type of `$n` lanes (tests only: they check
/// that the lane math gives the same bits on explicit SSE/AVX vectors as on
/// [`Arr`] and `f64`). Masks are vectors whose lanes are all-ones or
/// all-zeros bit patterns, as `wide` returns them.
#[cfg(test)]
macro_rules! wide_lanes {
    ($t:ty, $n:expr) => {
        impl Lanes for $t {
            type Mask = $t;
            const WIDTH: usize = $n;

            #[inline]
            fn splat(v: f64) -> Self {
                <$t>::splat(v)
            }
            #[inline]
            fn load(v: &[f64]) -> Self {
                let mut a = [0.0; $n];
                a.copy_from_slice(&v[..$n]);
                <$t>::from_array(a)
            }
            #[inline]
            fn store(self, out: &mut [f64]) {
                out[..$n].copy_from_slice(&self.to_array());
            }
            #[inline]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline]
            fn lt(self, o: Self) -> Self {
                self.simd_lt(o)
            }
            #[inline]
            fn le(self, o: Self) -> Self {
                self.simd_le(o)
            }
            #[inline]
            fn gt(self, o: Self) -> Self {
                self.simd_gt(o)
            }
            #[inline]
            fn eq(self, o: Self) -> Self {
                self.simd_eq(o)
            }
            #[inline]
            fn finite(self) -> Self {
                <$t>::is_finite(self)
            }
            #[inline]
            fn select(m: Self, a: Self, b: Self) -> Self {
                wide::Select::select(m, a, b)
            }
            #[inline]
            fn and(a: Self, b: Self) -> Self {
                a & b
            }
            #[inline]
            fn or(a: Self, b: Self) -> Self {
                a | b
            }
            #[inline]
            fn not(a: Self) -> Self {
                !a
            }
            #[inline]
            fn xor(a: Self, b: Self) -> Self {
                a ^ b
            }
            #[inline]
            fn bit_set(self, bit: u32) -> Self {
                let set = self.to_array().map(|v| (v.to_bits() >> bit) & 1 == 1);
                <$t>::from_array(set.map(|b| if b { f64::from_bits(u64::MAX) } else { 0.0 }))
            }
            #[inline]
            fn any(m: Self) -> bool {
                m.any()
            }
            #[inline]
            fn mask(v: bool) -> Self {
                if v {
                    <$t>::ZERO.simd_eq(<$t>::ZERO)
                } else {
                    <$t>::ZERO
                }
            }
        }
    };
}

#[cfg(test)]
wide_lanes!(wide::f64x4, 4);
#[cfg(test)]
wide_lanes!(wide::f64x8, 8);

/// `N` lanes as a plain array: every operation is an element-wise loop
/// that the compiler vectorises for whatever instruction set the enclosing
/// function is compiled for (the dispatched kernels compile it for AVX2 and
/// AVX-512 as well as the baseline), with the same correctly rounded
/// operation in every lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Arr<const N: usize>(pub(crate) [f64; N]);

/// A per-lane boolean for [`Arr`]: all bits set or none, so selects are
/// bit operations the compiler vectorises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ArrMask<const N: usize>([u64; N]);

macro_rules! arr_binop {
    ($tr:ident, $f:ident, $assign:tt) => {
        impl<const N: usize> $tr for Arr<N> {
            type Output = Self;
            #[cfg_attr(not(debug_assertions), inline(always))]
            #[cfg_attr(debug_assertions, inline)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for (a, b) in r.iter_mut().zip(o.0) {
                    *a $assign b;
                }
                Arr(r)
            }
        }
    };
}
arr_binop!(Add, add, +=);
arr_binop!(Sub, sub, -=);
arr_binop!(Mul, mul, *=);
arr_binop!(Div, div, /=);

impl<const N: usize> Neg for Arr<N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn neg(self) -> Self {
        Arr(self.0.map(|a| -a))
    }
}

/// An element-wise comparison of two [`Arr`]s.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn cmp<const N: usize>(a: Arr<N>, b: Arr<N>, f: impl Fn(f64, f64) -> bool) -> ArrMask<N> {
    let mut m = [0u64; N];
    for ((m, x), y) in m.iter_mut().zip(a.0).zip(b.0) {
        *m = if f(x, y) { u64::MAX } else { 0 };
    }
    ArrMask(m)
}

impl<const N: usize> Lanes for Arr<N> {
    type Mask = ArrMask<N>;
    const WIDTH: usize = N;

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn splat(v: f64) -> Self {
        Arr([v; N])
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn load(v: &[f64]) -> Self {
        let mut a = [0.0; N];
        a.copy_from_slice(&v[..N]);
        Arr(a)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn store(self, out: &mut [f64]) {
        out[..N].copy_from_slice(&self.0);
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn sqrt(self) -> Self {
        Arr(self.0.map(f64::sqrt))
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn abs(self) -> Self {
        Arr(self.0.map(f64::abs))
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn lt(self, o: Self) -> ArrMask<N> {
        cmp(self, o, |a, b| a < b)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn le(self, o: Self) -> ArrMask<N> {
        cmp(self, o, |a, b| a <= b)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn gt(self, o: Self) -> ArrMask<N> {
        cmp(self, o, |a, b| a > b)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn eq(self, o: Self) -> ArrMask<N> {
        cmp(self, o, |a, b| a == b)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn finite(self) -> ArrMask<N> {
        // |x| <= MAX is false for infinities and NaN.
        cmp(self.abs(), Self::splat(f64::MAX), |a, b| a <= b)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn select(m: ArrMask<N>, a: Self, b: Self) -> Self {
        let mut r = b.0;
        for ((r, m), a) in r.iter_mut().zip(m.0).zip(a.0) {
            *r = f64::from_bits((a.to_bits() & m) | (r.to_bits() & !m));
        }
        Arr(r)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn and(a: ArrMask<N>, b: ArrMask<N>) -> ArrMask<N> {
        let mut r = a.0;
        for (r, b) in r.iter_mut().zip(b.0) {
            *r &= b;
        }
        ArrMask(r)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn or(a: ArrMask<N>, b: ArrMask<N>) -> ArrMask<N> {
        let mut r = a.0;
        for (r, b) in r.iter_mut().zip(b.0) {
            *r |= b;
        }
        ArrMask(r)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn not(a: ArrMask<N>) -> ArrMask<N> {
        ArrMask(a.0.map(|b| !b))
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn xor(a: ArrMask<N>, b: ArrMask<N>) -> ArrMask<N> {
        let mut r = a.0;
        for (r, b) in r.iter_mut().zip(b.0) {
            *r ^= b;
        }
        ArrMask(r)
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn bit_set(self, bit: u32) -> ArrMask<N> {
        ArrMask(self.0.map(|v| if (v.to_bits() >> bit) & 1 == 1 { u64::MAX } else { 0 }))
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn any(m: ArrMask<N>) -> bool {
        m.0.iter().fold(0, |acc, &b| acc | b) != 0
    }
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn mask(v: bool) -> ArrMask<N> {
        ArrMask([if v { u64::MAX } else { 0 }; N])
    }
}
