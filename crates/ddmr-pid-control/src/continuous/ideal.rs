//! The ideal-derivative loop's algebraic equations and their solution.
//!
//! With the ideal derivative the commands are
//! `v = P1 + kd1 e_d'` and `omega = P2 + kd2 e_theta'`, and the error rates
//! depend on the applied speeds `(v_s, omega_s)`:
//! `e_d' = rho_r' - cos(e_theta) v_s` and
//! `e_theta' = phi_r' + sin(e_theta) / rho v_s - omega_s`, where `rho_r'`
//! and `phi_r'` are the distance's and bearing's rates from the
//! reference's motion alone (differentiate `rho = |p_r - p|` and
//! `phi = atan2(y_r - y, x_r - x)` along eq. 4).
//!
//! Unsaturated, `(v_s, omega_s) = (v, omega)` and the equations are
//! triangular: `v (1 + kd1 cos e_theta) = P1 + kd1 rho_r'`, then
//! `omega (1 + kd2) = P2 + kd2 (phi_r' + sin(e_theta) v / rho)`. They have
//! no solution where a factor vanishes (possible for `kd1 >= 1`).
//!
//! Saturated, the applied speeds lie on the wheel limit and point along
//! the command they produce: `a = k u(a)`, `k = limit / m(u(a))`, with `m`
//! the faster wheel's speed (`k <= 1` where the mode applies; the solver
//! also evaluates it a little past the switch, where `k` exceeds 1). In
//! wheel space `u` is affine, `u_w = c + A a_w`, so the condition is
//! `c + A a_w = lambda a_w` with `lambda = 1/k > 0` and `a_w` on the
//! limit's square `max(|a_r|, |a_l|) = limit`. On the side `a_f = s limit`
//! (`s = ±1`, `f` the right or left wheel, `o` the other) the first row
//! gives `lambda`, and the second a quadratic in the free wheel `q = a_o`:
//! `A_fo q² + (c_f + s limit (A_ff - A_oo)) q - s limit (c_o + A_of s limit) = 0`.
//! Its roots with `|q| <= limit` and `lambda > 0` on the four sides are
//! every solution; the one nearest in direction (wheel-space angle) to the
//! unsaturated command is taken. None is an error.

use ddmr_kinematics::{DiffDrive, Twist, WheelSpeeds};

use crate::lanes::{atan2, wrap_angle};

/// The error rates' parts: `e_d' = rho_ref + rho_per_v v_s` and
/// `e_theta' = phi_ref + phi_per_v v_s - omega_s`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Rates {
    pub rho_ref: f64,
    pub rho_per_v: f64,
    pub phi_ref: f64,
    pub phi_per_v: f64,
}

/// Below this magnitude a factor of the unsaturated loop counts as zero.
const SINGULAR: f64 = 1e-12;

/// The loop at one state: both PIDs' proportional-plus-integral parts, their
/// derivative gains and the error rates' parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Loop {
    /// `kp1 e_d + ki1 ∫e_d`.
    pub p1: f64,
    /// `kp2 e_theta + ki2 ∫e_theta`.
    pub p2: f64,
    /// The linear PID's derivative gain.
    pub kd1: f64,
    /// The angular PID's derivative gain.
    pub kd2: f64,
    /// The error rates' parts.
    pub rates: Rates,
}

impl Loop {
    /// The unsaturated solution, or the factor that vanished.
    pub(super) fn unsaturated(&self) -> Result<Twist, f64> {
        let Self {
            p1,
            p2,
            kd1,
            kd2,
            rates: r,
        } = *self;
        let f1 = 1.0 - kd1 * r.rho_per_v;
        if f1.is_nan() || f1.abs() <= SINGULAR {
            return Err(f1);
        }
        let v = (p1 + kd1 * r.rho_ref) / f1;
        let f2 = 1.0 + kd2;
        if f2.is_nan() || f2.abs() <= SINGULAR {
            return Err(f2);
        }
        let omega = (p2 + kd2 * (r.phi_ref + r.phi_per_v * v)) / f2;
        Ok(Twist::new(v, omega))
    }
}

/// The roots of `alpha q² + beta q + gamma = 0` (in the cancellation-free
/// form, so that `alpha = 0` gives the linear root); `NAN` for none.
fn quadratic_roots(alpha: f64, beta: f64, gamma: f64) -> [f64; 2] {
    let disc = beta * beta - 4.0 * alpha * gamma;
    if disc.is_nan() || disc < 0.0 {
        return [f64::NAN; 2];
    }
    let s = -0.5 * (beta + disc.sqrt().copysign(beta));
    if s == 0.0 {
        // beta = 0 and alpha gamma = 0: a double root at 0 when alpha is
        // not zero; otherwise every q (or none) solves it, left to the
        // other sides' roots.
        return [if alpha == 0.0 { f64::NAN } else { 0.0 }, f64::NAN];
    }
    [s / alpha, gamma / s]
}

/// The saturated solution of `l` nearest in direction to `unsaturated`, if
/// any (the closed form of the module overview).
pub(super) fn saturated(l: &Loop, plant: &DiffDrive, limit: f64, unsaturated: Twist) -> Option<Twist> {
    let Loop {
        p1,
        p2,
        kd1,
        kd2,
        rates: ref r,
    } = *l;
    // u_w = c + A a_w: the constant part, and the linear part's columns
    // from the unit wheel vectors (no cancellation against c).
    let c = plant.to_wheels(Twist::new(p1 + kd1 * r.rho_ref, p2 + kd2 * r.phi_ref));
    let linear = |right: f64, left: f64| {
        let a = plant.to_twist(WheelSpeeds { right, left });
        plant.to_wheels(Twist::new(kd1 * r.rho_per_v * a.v, kd2 * (r.phi_per_v * a.v - a.omega)))
    };
    let (col_r, col_l) = (linear(1.0, 0.0), linear(0.0, 1.0));
    let a = [[col_r.right, col_l.right], [col_r.left, col_l.left]];
    let c = [c.right, c.left];
    let w0 = plant.to_wheels(unsaturated);
    let psi0 = atan2(w0.left, w0.right);
    // The nearest candidate: the smallest angle from psi0, the positive
    // side first on a tie (as the walk went).
    let mut best: Option<(f64, bool, [f64; 2])> = None;
    for f in 0..2 {
        let o = 1 - f;
        for side in [1.0, -1.0] {
            let sl = side * limit;
            let alpha = a[f][o];
            let beta = c[f] + sl * (a[f][f] - a[o][o]);
            let gamma = -sl * (c[o] + a[o][f] * sl);
            for q in quadratic_roots(alpha, beta, gamma) {
                // Roots a rounding error past a corner belong to it.
                if q.is_nan() || q.abs() > limit * (1.0 + 1e-12) {
                    continue;
                }
                let q = q.clamp(-limit, limit);
                let lambda = (c[f] + a[f][f] * sl + a[f][o] * q) / sl;
                if lambda.is_nan() || lambda <= 0.0 {
                    continue;
                }
                let mut w = [0.0; 2];
                w[f] = sl;
                w[o] = q;
                let d = wrap_angle(atan2(w[1], w[0]) - psi0);
                let key = (d.abs(), d < 0.0);
                if best.is_none_or(|(bd, bn, _)| key.0 < bd || (key.0 == bd && bn && !key.1)) {
                    best = Some((key.0, key.1, w));
                }
            }
        }
    }
    best.map(|(_, _, w)| {
        plant.to_twist(WheelSpeeds {
            right: w[0],
            left: w[1],
        })
    })
}

#[cfg(test)]
mod tests;
