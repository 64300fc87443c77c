use core::f64::consts::PI;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wide::{f64x4, f64x8};

use super::*;
use crate::lanes::Arr;

/// Distance in units in the last place between two finite doubles.
fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    key(a).abs_diff(key(b))
}

fn draws(seed: u64, n: usize, lo: f64, hi: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(lo..hi)).collect()
}

#[test]
fn floor_is_exact() {
    for x in draws(1, 20_000, -1e15, 1e15)
        .into_iter()
        .chain(draws(2, 20_000, -3.0, 3.0))
    {
        assert_eq!(floor(x), x.floor(), "{x}");
    }
    for x in [
        0.0,
        -0.0,
        0.5,
        -0.5,
        1.0,
        -1.0,
        2.5,
        -2.5,
        4_503_599_627_370_495.5,
        -4_503_599_627_370_495.5,
        2_251_799_813_685_248.5,
        1e300,
        -1e300,
    ] {
        assert_eq!(floor(x), x.floor(), "{x}");
    }
}

#[test]
fn sin_and_cos_are_within_two_ulps_or_1e_16_of_std() {
    let mut worst = 0u64;
    for x in draws(3, 100_000, -8.0, 8.0)
        .into_iter()
        .chain(draws(4, 50_000, -1e4, 1e4))
        .chain(draws(5, 2_000, -1e-6, 1e-6))
    {
        let (s, c) = sin_cos(x);
        for (got, want) in [(s, libm::sin(x)), (c, libm::cos(x))] {
            // Near a zero of sin or cos, compare absolutely: the argument's
            // own rounding dominates there.
            if want.abs() > 1e-3 {
                worst = worst.max(ulps(got, want));
            } else {
                assert!((got - want).abs() < 1e-16 * x.abs().max(1.0), "{x}: {got} vs {want}");
            }
        }
    }
    assert!(worst <= 2, "worst error {worst} ulps");
}

#[test]
fn sin_cos_of_special_values() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    let (s, c) = sin_cos(PI / 2.0);
    assert!((s - 1.0).abs() < 1e-16 && c.abs() < 1e-16);
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "{x}");
    }
    // Beyond 2^51 the reduction means nothing: NaN, never a panic.
    let (s, c) = sin_cos(1e300);
    assert!(s.is_nan() && c.is_nan());
    let (s, c) = sin_cos(1e9);
    assert!((s - libm::sin(1e9f64)).abs() < 1e-6 && (c - libm::cos(1e9f64)).abs() < 1e-6);
}

#[test]
fn atan2_is_within_two_ulps_of_std() {
    let ys = draws(6, 100_000, -10.0, 10.0);
    let xs = draws(7, 100_000, -10.0, 10.0);
    let mut worst = 0u64;
    for (&y, &x) in ys.iter().zip(&xs) {
        let scale = [1.0, 1e-8, 1e8][(y.to_bits() % 3) as usize];
        let (y, x) = (y * scale, x);
        worst = worst.max(ulps(atan2(y, x), libm::atan2(y, x)));
    }
    assert!(worst <= 2, "worst error {worst} ulps");
    for (y, x) in [
        (0.0, 1.0),
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, -1.0),
        (1.0, 1.0),
        (-1.0, -1.0),
        (f64::INFINITY, 1.0),
        (1.0, f64::INFINITY),
        (3.0, -1e-300),
    ] {
        assert!(ulps(atan2(y, x), libm::atan2(y, x)) <= 2, "atan2({y}, {x})");
    }
    assert_eq!(atan2(0.0, 0.0), 0.0);
    assert!(atan2(f64::NAN, 1.0).is_nan());
}

#[test]
fn wrap_angle_agrees_with_normalize_angle() {
    use ddmr_kinematics::normalize_angle;
    // Within one turn of the range: the same arithmetic, the same bits.
    for a in draws(8, 50_000, -3.0 * PI, 3.0 * PI) {
        assert_eq!(wrap_angle(a).to_bits(), normalize_angle(a).to_bits(), "{a}");
    }
    // Far off: the same angle in (-pi, pi], up to the reduction's rounding.
    for a in draws(9, 50_000, -1e6, 1e6) {
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "{a} -> {w}");
        assert!((w - normalize_angle(a)).abs() < 1e-9, "{a}");
    }
    assert!(wrap_angle(f64::INFINITY).is_nan() && wrap_angle(f64::NAN).is_nan());
    assert_eq!(wrap_angle(-PI), PI);
}

/// Runs `f` on every lane of an `f64x4` and an `f64x8` built from `xs`
/// and checks each lane against the `f64` instantiation, bit for bit.
fn lanes_match<F4, F8, F1>(xs: &[f64], f1: F1, f4: F4, f8: F8)
where
    F1: Fn(f64) -> f64,
    F4: Fn(f64x4) -> f64x4,
    F8: Fn(f64x8) -> f64x8,
{
    for chunk in xs.chunks_exact(8) {
        let v8 = f8(f64x8::load(chunk)).to_array();
        let v4 = [
            f4(f64x4::load(&chunk[..4])).to_array(),
            f4(f64x4::load(&chunk[4..])).to_array(),
        ]
        .concat();
        for (i, &x) in chunk.iter().enumerate() {
            let one = f1(x);
            assert_eq!(v8[i].to_bits(), one.to_bits(), "f64x8 lane {i} at {x}");
            assert_eq!(v4[i].to_bits(), one.to_bits(), "f64x4 lane {} at {x}", i % 4);
        }
    }
}

#[test]
fn lanes_match_scalar() {
    let mut xs = draws(10, 8_000, -10.0, 10.0);
    xs.extend(draws(11, 8_000, -1e9, 1e9));
    xs.extend([
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        1e300,
        -1e-300,
        PI,
    ]);
    while !xs.len().is_multiple_of(16) {
        xs.push(1.0);
    }
    lanes_match(&xs, |x| sin_cos(x).0, |x| sin_cos(x).0, |x| sin_cos(x).0);
    lanes_match(&xs, |x| sin_cos(x).1, |x| sin_cos(x).1, |x| sin_cos(x).1);
    lanes_match(&xs, wrap_angle, wrap_angle, wrap_angle);
    lanes_match(&xs, floor, floor, floor);
    // The arrays the batched kernels run on, at both widths they use.
    for chunk in xs.chunks_exact(16) {
        let a16 = Arr::<16>::load(chunk);
        let (s16, c16) = sin_cos(a16);
        let w16 = wrap_angle(a16);
        let t16 = atan2(a16, a16 * Arr::splat(0.7) - Arr::splat(1.0));
        let (s4, _) = sin_cos(Arr::<4>::load(&chunk[4..8]));
        for (i, &x) in chunk.iter().enumerate() {
            let (s, c) = sin_cos(x);
            assert_eq!(s16.0[i].to_bits(), s.to_bits(), "Arr<16> sin lane {i} at {x}");
            assert_eq!(c16.0[i].to_bits(), c.to_bits(), "Arr<16> cos lane {i} at {x}");
            assert_eq!(w16.0[i].to_bits(), wrap_angle(x).to_bits(), "Arr<16> wrap at {x}");
            assert_eq!(
                t16.0[i].to_bits(),
                atan2(x, 0.7 * x - 1.0).to_bits(),
                "Arr<16> atan2 at {x}"
            );
        }
        for i in 0..4 {
            assert_eq!(s4.0[i].to_bits(), sin_cos(chunk[4 + i]).0.to_bits());
        }
    }
    let ys: Vec<f64> = xs.iter().rev().copied().collect();
    lanes_match(
        &xs,
        |x| atan2(x, 0.7 * x - 1.0),
        |x| atan2(x, x * f64x4::splat(0.7) - f64x4::splat(1.0)),
        |x| atan2(x, x * f64x8::splat(0.7) - f64x8::splat(1.0)),
    );
    // Two-argument case with unrelated lanes.
    for (cx, cy) in xs.chunks_exact(4).zip(ys.chunks_exact(4)) {
        let v = atan2(f64x4::load(cy), f64x4::load(cx)).to_array();
        for i in 0..4 {
            assert_eq!(v[i].to_bits(), atan2(cy[i], cx[i]).to_bits());
        }
    }
}

#[test]
fn round_shift_gives_the_nearest_integer_and_its_quadrant_bits() {
    let ties = [0.5, 1.5, 2.5, 3.5, -0.5, -1.5, -2.5, -3.5, 0.0, -0.0, 1e-300, -1e-300];
    let big = [
        2f64.powi(50) + 3.0,
        -(2f64.powi(50) + 1.0),
        2f64.powi(51) - 1.0,
        -(2f64.powi(51) - 1.0),
    ];
    for y in draws(6, 100_000, -1e6, 1e6)
        .into_iter()
        .chain(draws(7, 10_000, -2f64.powi(50), 2f64.powi(50)))
        .chain(ties)
        .chain(big)
    {
        let shifted = y + ROUND_SHIFT;
        let q = shifted - ROUND_SHIFT;
        assert_eq!(q, y.round_ties_even(), "{y}");
        // `q mod 4` (Euclidean) in the two lowest bits, as `sin_cos` reads them.
        let quadrant = q.rem_euclid(4.0);
        assert_eq!((shifted.to_bits() & 3) as f64, quadrant, "{y}");
        assert_eq!(shifted.bit_set(0), quadrant == 1.0 || quadrant == 3.0, "{y}");
        assert_eq!(shifted.bit_set(1), quadrant >= 2.0, "{y}");
    }
}

#[test]
fn sinc_sin_cos_is_accurate_and_lane_independent() {
    // Around the small-angle bound, near zero, and in mixed batches (one
    // large lane sends the pass to the general path).
    let mut xs = draws(12, 20_000, -0.8, 0.8);
    xs.extend(draws(13, 2_000, -1e-6, 1e-6));
    for k in 0..200 {
        let x = SMALL_ANGLE + f64::from(k - 100) * f64::EPSILON;
        xs.extend([x, -x]);
    }
    xs.extend([0.0, -0.0, 3.0, -40.0, f64::NAN, f64::INFINITY]);
    while !xs.len().is_multiple_of(16) {
        xs.push(0.1);
    }
    for chunk in xs.chunks_exact(16) {
        let (k16, s16, c16) = sinc_sin_cos(Arr::<16>::load(chunk));
        for (i, &x) in chunk.iter().enumerate() {
            let (k1, s1, c1) = sinc_sin_cos(x);
            for (got, want) in [(k16.0[i], k1), (s16.0[i], s1), (c16.0[i], c1)] {
                assert_eq!(got.to_bits(), want.to_bits(), "lane {i} at {x}");
            }
            if !x.is_finite() {
                assert!(k1.is_nan() && s1.is_nan() && c1.is_nan(), "{x}");
                continue;
            }
            let sinc = if x == 0.0 { 1.0 } else { libm::sin(x) / x };
            assert!(ulps(k1, sinc) <= 2, "sinc({x}) = {k1}, std {sinc}");
            assert!(
                ulps(s1, libm::sin(x)) <= 2 || (s1 - libm::sin(x)).abs() <= 1e-16,
                "sin({x})"
            );
            assert!(
                ulps(c1, libm::cos(x)) <= 2 || (c1 - libm::cos(x)).abs() <= 1e-16,
                "cos({x})"
            );
        }
    }
}
