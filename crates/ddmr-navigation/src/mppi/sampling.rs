//! Sampling: standard normal draws from a seeded counter-based integer
//! generator (SplitMix64) through a tabulated inverse distribution
//! function, and the sampled control sequences within the speed and
//! acceleration bounds.

use std::sync::OnceLock;

use super::config::MppiConfig;

/// Cells of the inverse-CDF table.
const TABLE: usize = 4096;

/// Bits of a draw that pick the table cell; the draw's other
/// `16 - CELL_BITS` bits place it within the cell.
const CELL_BITS: u32 = 12;

/// Sub-positions within a cell (`2^(16 - CELL_BITS)`).
const SUB: u32 = 1 << (16 - CELL_BITS);

/// For each cell `j`, the standard normal quantile at `j / TABLE` and the
/// difference to the next one (`q(0)` extrapolated linearly from `q(1 /
/// TABLE)` and `q(2 / TABLE)`; the upper half mirrors the lower, so the
/// table is exactly odd), each quantile found by bisection on libm's
/// `erfc` (the same bits on every CPU).
fn quantiles() -> &'static [[f64; 2]; TABLE] {
    static Q: OnceLock<Box<[[f64; 2]; TABLE]>> = OnceLock::new();
    Q.get_or_init(|| {
        let quantile = |p: f64| {
            let (mut lo, mut hi) = (-10.0_f64, 10.0_f64);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                let cdf = 0.5 * libm::erfc(-mid * core::f64::consts::FRAC_1_SQRT_2);
                if cdf < p {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        // Knots 0..=TABLE; knot TABLE / 2 is the median, 0.
        let mut knots = vec![0.0; TABLE + 1];
        for (j, k) in knots.iter_mut().enumerate().take(TABLE / 2).skip(1) {
            *k = quantile(j as f64 / TABLE as f64);
        }
        knots[0] = 2.0 * knots[1] - knots[2];
        for j in 0..TABLE / 2 {
            knots[TABLE - j] = -knots[j];
        }
        let mut q = Box::new([[0.0; 2]; TABLE]);
        for (j, cell) in q.iter_mut().enumerate() {
            *cell = [knots[j], knots[j + 1] - knots[j]];
        }
        q
    })
}

/// The SplitMix64 output function (Steele, Lea and Flood, "Fast splittable
/// pseudorandom number generators", OOPSLA 2014): a bijection of `u64`
/// whose outputs on consecutive multiples of the golden-ratio increment
/// pass BigCrush.
#[inline]
fn mix(z: u64) -> u64 {
    let z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    let z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// SplitMix64's increment, the odd integer nearest `2^64 / golden ratio`.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// Standard normal draws: 16-bit uniforms from a SplitMix64 stream (four
/// a 64-bit output) through the inverse distribution function, linearly
/// interpolated between quantiles at `j / 4096` (so draws lie within
/// about ±3.54): integer operations, then one multiplication and one
/// addition, so the draws are the same bits on every CPU, in any batch
/// layout and thread count.
#[derive(Debug, Clone)]
pub(crate) struct Normal {
    q: &'static [[f64; 2]; TABLE],
    /// The stream's position: the next output is `mix(state + GOLDEN)`.
    state: u64,
}

impl Normal {
    /// The stream of `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Self {
            q: quantiles(),
            state: mix(seed ^ 0x6D70_7069_6E6F_6973),
        }
    }

    /// The next 64 random bits.
    #[inline]
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// The draw for the uniform `bits` (the low 16 bits).
    #[cfg(test)]
    pub(crate) fn draw(&self, bits: u64) -> f64 {
        draw(self.q, bits)
    }

    /// Fills `out` with draws, four from each 64-bit output (the unused
    /// rest of the last output dropped): the outputs of a chunk first,
    /// then their draws ([`draws`], in vector lanes).
    pub(crate) fn fill(&mut self, out: &mut [f64]) {
        let mut words = [0u64; WORDS];
        for chunk in out.chunks_mut(4 * WORDS) {
            let n = chunk.len().div_ceil(4);
            for w in &mut words[..n] {
                *w = self.next_u64();
            }
            draws(self.q, &words[..n], chunk);
        }
    }
}

/// The draw for the uniform `bits` (the low 16 bits): the table's
/// quantile at the cell of the top [`CELL_BITS`] bits, plus its difference
/// to the next times the sub-position's midpoint (exact in f64).
#[inline(always)]
fn draw(q: &[[f64; 2]; TABLE], bits: u64) -> f64 {
    let b = (bits & 0xFFFF) as u32;
    let [q, dq] = q[(b >> (16 - CELL_BITS)) as usize];
    let frac = (f64::from(b & (SUB - 1)) + 0.5) * (1.0 / f64::from(SUB));
    q + dq * frac
}

/// 64-bit outputs [`Normal::fill`] draws from at a time.
const WORDS: usize = 64;

/// The draws of `words` into `out`, four from each word (its 16-bit
/// pieces from the lowest, each through [`draw`]); `out` may end within
/// the last word.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn draws(q: &[[f64; 2]; TABLE], words: &[u64], out: &mut [f64]) {
    let full = out.len() / 4;
    let mut quads = out.chunks_exact_mut(4);
    for (quad, &bits) in (&mut quads).zip(words) {
        for (k, o) in quad.iter_mut().enumerate() {
            *o = draw(q, bits >> (16 * k));
        }
    }
    let rest = quads.into_remainder();
    if let Some(&bits) = words.get(full) {
        for (k, o) in rest.iter_mut().enumerate() {
            *o = draw(q, bits >> (16 * k));
        }
    }
}

/// The bounds every sampled twist keeps.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub(crate) vx_min: f64,
    pub(crate) vx_max: f64,
    pub(crate) wz_max: f64,
    /// Largest speed change per step up and down, and turn-rate change.
    pub(crate) dv_up: f64,
    pub(crate) dv_down: f64,
    pub(crate) dw: f64,
}

impl Bounds {
    pub(crate) fn new(cfg: &MppiConfig) -> Self {
        let dt = cfg.model_dt();
        Self {
            vx_min: cfg.vx_min(),
            vx_max: cfg.vx_max(),
            wz_max: cfg.wz_max(),
            dv_up: cfg.ax_max() * dt,
            dv_down: cfg.ax_brake() * dt,
            dw: cfg.az_max() * dt,
        }
    }

    /// `v` and `w` within the bounds, reached from the previous twist
    /// `(pv, pw)` within the acceleration limits (where the limits leave
    /// no room, the previous twist within the bounds).
    #[inline]
    pub(crate) fn apply(&self, pv: f64, pw: f64, v: f64, w: f64) -> (f64, f64) {
        let lo = (pv - self.dv_down).max(self.vx_min);
        let hi = (pv + self.dv_up).min(self.vx_max);
        let v = if lo <= hi {
            clamp(v, lo, hi)
        } else {
            clamp(pv, self.vx_min, self.vx_max)
        };
        let lo = (pw - self.dw).max(-self.wz_max);
        let hi = (pw + self.dw).min(self.wz_max);
        let w = if lo <= hi {
            clamp(w, lo, hi)
        } else {
            clamp(pw, -self.wz_max, self.wz_max)
        };
        (v, w)
    }
}

/// `x` clamped to `[lo, hi]` for `lo <= hi` by `max` and `min` (which
/// compile to one instruction each and no branch: the noise makes the
/// clamping unpredictable), without [`f64::clamp`]'s check of the bounds.
#[inline]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}

/// The sampled twists of a batch, step-major (`[k * batch + i]`): the
/// nominal sequence `(uv, uw)` plus `(sv, sw)` times standard normal draws
/// from `normal` (for each step, `2 x batch` draws into `row`: the speeds'
/// draws, then the turn rates'), each twist bounded from the previous one
/// (from `start` at step 0).
#[allow(clippy::too_many_arguments)]
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
pub(crate) fn sample(
    bounds: &Bounds,
    start: (f64, f64),
    (uv, uw): (&[f64], &[f64]),
    (sv, sw): (f64, f64),
    normal: &mut Normal,
    row: &mut Vec<f64>,
    v: &mut [f64],
    w: &mut [f64],
) {
    let steps = uv.len();
    let batch = v.len() / steps.max(1);
    row.resize(2 * batch, 0.0);
    for k in 0..steps {
        normal.fill(row);
        let (nv, nw) = row.split_at(batch);
        let at = k * batch;
        let (done_v, this_v) = v.split_at_mut(at);
        let (done_w, this_w) = w.split_at_mut(at);
        let (this_v, this_w) = (&mut this_v[..batch], &mut this_w[..batch]);
        let (mv, mw) = (uv[k], uw[k]);
        if k == 0 {
            for (((ov, ow), &nv), &nw) in this_v.iter_mut().zip(this_w.iter_mut()).zip(nv).zip(nw) {
                (*ov, *ow) = bounds.apply(start.0, start.1, mv + sv * nv, mw + sw * nw);
            }
        } else {
            let (pv, pw) = (&done_v[at - batch..], &done_w[at - batch..]);
            for (((((ov, ow), &nv), &nw), &pv), &pw) in
                this_v.iter_mut().zip(this_w.iter_mut()).zip(nv).zip(nw).zip(pv).zip(pw)
            {
                (*ov, *ow) = bounds.apply(pv, pw, mv + sv * nv, mw + sw * nw);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_standard_normal() {
        let mut n = Normal::new(7);
        let mut out = vec![0.0; 400_001];
        n.fill(&mut out);
        let mean = out.iter().sum::<f64>() / out.len() as f64;
        let var = out.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / out.len() as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var.sqrt() - 1.0).abs() < 0.01, "{var}");
        // The share within one sigma: 0.6827.
        let inside = out.iter().filter(|x| x.abs() < 1.0).count() as f64 / out.len() as f64;
        assert!((inside - 0.6827).abs() < 0.005, "{inside}");
        // The table's median and symmetry.
        assert!(n.draw(1 << 15).abs() < 1e-3);
        assert!((n.draw(0) + n.draw(0xFFFF)).abs() < 1e-12);
        assert!(n.draw(0) < -3.3 && n.draw(0) > -3.7);
        // Every cell's draws increase with the bits (a monotone inverse CDF).
        let draws: Vec<f64> = (0..=0xFFFF_u64).map(|b| n.draw(b)).collect();
        assert!(draws.windows(2).all(|p| p[0] < p[1]));
        // The draw of the bits 0x8000 + m mirrors that of 0x7FFF - m.
        for m in [0_u64, 1, 17, 4000, 0x7FFF] {
            assert!((n.draw(0x8000 + m) + n.draw(0x7FFF - m)).abs() < 1e-12, "{m}");
        }
        // The same seed, the same stream; another seed, another.
        let (mut a, mut b, mut c) = (Normal::new(3), Normal::new(3), Normal::new(4));
        let (mut x, mut y, mut z) = (vec![0.0; 9], vec![0.0; 9], vec![0.0; 9]);
        a.fill(&mut x);
        b.fill(&mut y);
        c.fill(&mut z);
        assert_eq!(x, y);
        assert_ne!(x, z);
    }

    #[test]
    fn fill_in_chunks_is_the_stream_draw_by_draw() {
        for n in [0, 1, 3, 4, 5, 255, 256, 257, 1001, 2 * 2000] {
            let (mut chunked, mut single) = (Normal::new(11), Normal::new(11));
            let mut out = vec![0.0; n];
            chunked.fill(&mut out);
            let mut expected = Vec::with_capacity(n);
            while expected.len() < n {
                let bits = single.next_u64();
                for k in 0..4 {
                    if expected.len() < n {
                        expected.push(single.draw(bits >> (16 * k)));
                    }
                }
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&out), bits(&expected), "{n}");
            // Both streams are at the same place after.
            assert_eq!(chunked.next_u64(), single.next_u64(), "{n}");
        }
    }

    /// SplitMix64's published first outputs for the state 1234567.
    #[test]
    fn the_generator_is_splitmix64() {
        let mut state: u64 = 1_234_567;
        let mut next = || {
            state = state.wrapping_add(GOLDEN);
            mix(state)
        };
        assert_eq!(next(), 6_457_827_717_110_365_317);
        assert_eq!(next(), 3_203_168_211_198_807_973);
    }

    #[test]
    fn bounds_hold_from_any_start() {
        let cfg = MppiConfig::default();
        let b = Bounds::new(&cfg);
        for (pv, pw, v, w) in [(0.0, 0.0, 5.0, 5.0), (0.5, 1.9, -9.0, -9.0), (2.0, 3.0, 0.0, 0.0)] {
            let (a, c) = b.apply(pv, pw, v, w);
            assert!((cfg.vx_min()..=cfg.vx_max()).contains(&a), "{a}");
            assert!(c.abs() <= cfg.wz_max(), "{c}");
            if (cfg.vx_min()..=cfg.vx_max()).contains(&pv) {
                assert!(a - pv <= b.dv_up + 1e-12 && pv - a <= b.dv_down + 1e-12);
            }
        }
        // 3 m/s² over 0.05 s: 0.15 m/s per step.
        assert_eq!(b.apply(0.0, 0.0, 1.0, 0.0).0, 3.0 * 0.05);
    }
}
