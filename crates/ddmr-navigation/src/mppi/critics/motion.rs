//! Critics of the twists alone: wheel-limit constraint, prefer forward,
//! twirling.

use super::{Critic, CriticData};

/// Nav2's constraint critic for a differential drive: `weight` times the
/// sum over steps of how far the sampled twist's faster wheel exceeds the
/// drive's wheel-speed limit (rad/s), times the step (the rollout applies
/// the saturated twist; this steers the sampling back within the limit).
/// Nothing without a wheel limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintCritic {
    weight: f64,
}

impl ConstraintCritic {
    /// The critic with `weight`.
    pub fn new(weight: f64) -> Self {
        Self { weight }
    }
}

impl Critic for ConstraintCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        let Some((limit, r, track)) = d.wheels else {
            return;
        };
        let (inv_r, half) = (1.0 / r, 0.5 * track);
        wheel_excess(
            d.batch(),
            (d.v, d.omega),
            (inv_r, half, limit),
            self.weight * d.model_dt,
            costs,
        );
    }
    fn name(&self) -> &str {
        "constraint"
    }
}

/// Adds `k` times each twist's wheel-speed excess over `limit` to its
/// rollout's cost, step by step (the constraint critic's loop, compiled
/// for the CPU's widest lanes: no operation is fused, so every version
/// gives the same bits).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn wheel_excess(
    batch: usize,
    (v, omega): (&[f64], &[f64]),
    (inv_r, half, limit): (f64, f64, f64),
    k: f64,
    costs: &mut [f64],
) {
    for (vs, ws) in v.chunks_exact(batch).zip(omega.chunks_exact(batch)) {
        for ((c, &v), &w) in costs.iter_mut().zip(vs).zip(ws) {
            let right = (v + half * w) * inv_r;
            let left = (v - half * w) * inv_r;
            // Adding k x 0 leaves a (non-negative) cost's bits as they
            // are; without a branch the loop runs over the rollouts side by side.
            let over = right.abs().max(left.abs()) - limit;
            *c += k * if over > 0.0 { over } else { 0.0 };
        }
    }
}

/// Nav2's prefer-forward critic: `weight` times the sum over steps of the
/// reverse speed (`max(-v, 0)`, m/s) times the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreferForwardCritic {
    weight: f64,
}

impl PreferForwardCritic {
    /// The critic with `weight`.
    pub fn new(weight: f64) -> Self {
        Self { weight }
    }
}

impl Critic for PreferForwardCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        reverse_speed(d.batch(), d.v, self.weight * d.model_dt, costs);
    }
    fn name(&self) -> &str {
        "prefer_forward"
    }
}

/// Adds `k` times each step's reverse speed to its rollout's cost (the
/// prefer-forward critic's loop, compiled for the CPU's widest lanes; the
/// same bits in every version).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn reverse_speed(batch: usize, v: &[f64], k: f64, costs: &mut [f64]) {
    for row in v.chunks_exact(batch) {
        for (c, &v) in costs.iter_mut().zip(row) {
            *c += k * if v < 0.0 { -v } else { 0.0 };
        }
    }
}

/// Nav2's twirling critic: `weight` times the mean absolute turn rate over
/// the steps (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwirlingCritic {
    weight: f64,
}

impl TwirlingCritic {
    /// The critic with `weight`.
    pub fn new(weight: f64) -> Self {
        Self { weight }
    }
}

impl Critic for TwirlingCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        let batch = d.batch();
        let k = self.weight / d.steps() as f64;
        for row in d.omega.chunks_exact(batch) {
            for (c, &w) in costs.iter_mut().zip(row) {
                *c += k * w.abs();
            }
        }
    }
    fn name(&self) -> &str {
        "twirling"
    }
}
