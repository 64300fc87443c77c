//! Sampling: standard normal draws from a seeded ChaCha8 stream through a
//! tabulated inverse distribution function, and the sampled control
//! sequences within the speed and acceleration bounds.

use std::sync::OnceLock;

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::config::MppiConfig;

/// Quantiles in the inverse-CDF table.
const TABLE: usize = 4096;

/// `q((j + 0.5) / TABLE)` for `j` in `0..TABLE`, the standard normal
/// quantiles at the cells' midpoints, each found by bisection on libm's
/// `erfc` (the same bits on every CPU).
fn quantiles() -> &'static [f64; TABLE] {
    static Q: OnceLock<Box<[f64; TABLE]>> = OnceLock::new();
    Q.get_or_init(|| {
        let mut q = Box::new([0.0; TABLE]);
        for (j, out) in q.iter_mut().enumerate() {
            let p = (j as f64 + 0.5) / TABLE as f64;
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
            *out = 0.5 * (lo + hi);
        }
        q
    })
}

/// Standard normal draws: a 32-bit uniform `u` through the inverse
/// distribution function, interpolated linearly between the [`TABLE`]
/// midpoint quantiles (held at the outermost ones beyond them, so draws lie
/// within about ±3.5). Only `+ - *` and comparisons after the table, so the
/// draws are the same bits on every CPU.
#[derive(Debug, Clone)]
pub(crate) struct Normal {
    q: &'static [f64; TABLE],
}

impl Normal {
    pub(crate) fn new() -> Self {
        Self { q: quantiles() }
    }

    /// The draw for the uniform `bits` (32 bits).
    #[inline]
    pub(crate) fn draw(&self, bits: u32) -> f64 {
        // Position in quantile units: u * TABLE - 0.5 with u in [0, 1).
        let pos = (f64::from(bits) + 0.5) * (TABLE as f64 / 4_294_967_296.0) - 0.5;
        let pos = pos.clamp(0.0, (TABLE - 1) as f64);
        let j = (pos as usize).min(TABLE - 2);
        let frac = pos - j as f64;
        self.q[j] + (self.q[j + 1] - self.q[j]) * frac
    }

    /// Fills `out` with draws from `rng` (two per 64-bit output).
    pub(crate) fn fill(&self, rng: &mut ChaCha8Rng, out: &mut [f64]) {
        let mut pairs = out.chunks_exact_mut(2);
        for pair in &mut pairs {
            let bits = rng.next_u64();
            pair[0] = self.draw(bits as u32);
            pair[1] = self.draw((bits >> 32) as u32);
        }
        for last in pairs.into_remainder() {
            *last = self.draw(rng.next_u64() as u32);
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
    /// `(pv, pw)` within the acceleration limits.
    #[inline]
    pub(crate) fn apply(&self, pv: f64, pw: f64, v: f64, w: f64) -> (f64, f64) {
        let lo = (pv - self.dv_down).max(self.vx_min);
        let hi = (pv + self.dv_up).min(self.vx_max);
        let v = if lo <= hi {
            v.clamp(lo, hi)
        } else {
            pv.clamp(self.vx_min, self.vx_max)
        };
        let lo = (pw - self.dw).max(-self.wz_max);
        let hi = (pw + self.dw).min(self.wz_max);
        let w = if lo <= hi {
            w.clamp(lo, hi)
        } else {
            pw.clamp(-self.wz_max, self.wz_max)
        };
        (v, w)
    }
}

/// The sampled twists of a batch, step-major (`[k * batch + i]`): the
/// nominal sequence `(uv, uw)` plus `(sv, sw)` times the standard normal
/// draws `noise` (`2 x batch x steps` values: for each state, the speed's
/// draw then the turn rate's), each twist bounded from the previous one
/// (from `start` at step 0).
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample(
    bounds: &Bounds,
    start: (f64, f64),
    uv: &[f64],
    uw: &[f64],
    (sv, sw): (f64, f64),
    noise: &[f64],
    batch: usize,
    v: &mut [f64],
    w: &mut [f64],
) {
    let steps = uv.len();
    for k in 0..steps {
        for i in 0..batch {
            let at = k * batch + i;
            let (pv, pw) = if k == 0 { start } else { (v[at - batch], w[at - batch]) };
            let nv = uv[k] + sv * noise[2 * at];
            let nw = uw[k] + sw * noise[2 * at + 1];
            let (bv, bw) = bounds.apply(pv, pw, nv, nw);
            v[at] = bv;
            w[at] = bw;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn draws_are_standard_normal() {
        let n = Normal::new();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut out = vec![0.0; 400_001];
        n.fill(&mut rng, &mut out);
        let mean = out.iter().sum::<f64>() / out.len() as f64;
        let var = out.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / out.len() as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var.sqrt() - 1.0).abs() < 0.01, "{var}");
        // The share within one sigma: 0.6827.
        let inside = out.iter().filter(|x| x.abs() < 1.0).count() as f64 / out.len() as f64;
        assert!((inside - 0.6827).abs() < 0.005, "{inside}");
        // The table's median and symmetry.
        assert!(n.draw(1 << 31).abs() < 1e-3);
        assert!((n.draw(0) + n.draw(u32::MAX)).abs() < 1e-12);
        assert!(n.draw(0) < -3.3 && n.draw(0) > -3.7);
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
