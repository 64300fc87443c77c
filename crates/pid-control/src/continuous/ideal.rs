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
//! also evaluates it a little past the switch, where `k` exceeds 1). The solver walks the limit's boundary (a
//! square in wheel space) from the unsaturated command's direction outward
//! and bisects the first sign change of `cross(a, u(a))` where `a` and
//! `u(a)` point the same way; none is an error.

use ddmr_kinematics::{DiffDrive, Twist, WheelSpeeds};

use crate::lanes::{atan2, sin_cos};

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

/// The unsaturated solution, or the factor that vanished.
pub(super) fn unsaturated(p1: f64, p2: f64, kd1: f64, kd2: f64, r: &Rates) -> Result<Twist, f64> {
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

/// The command `u(a)` the applied speeds `a` produce.
fn command(p1: f64, p2: f64, kd1: f64, kd2: f64, r: &Rates, a: Twist) -> Twist {
    Twist::new(
        p1 + kd1 * (r.rho_ref + r.rho_per_v * a.v),
        p2 + kd2 * (r.phi_ref + r.phi_per_v * a.v - a.omega),
    )
}

/// The point of the limit's square in wheel space in direction `psi`.
fn on_limit(psi: f64, limit: f64) -> WheelSpeeds {
    let (s, c) = sin_cos(psi);
    let m = c.abs().max(s.abs());
    WheelSpeeds {
        right: limit * c / m,
        left: limit * s / m,
    }
}

/// Steps of the walk around the limit's boundary.
const WALK: usize = 256;

/// The saturated solution nearest in direction to `unsaturated`, if any.
#[allow(clippy::too_many_arguments)]
pub(super) fn saturated(
    p1: f64,
    p2: f64,
    kd1: f64,
    kd2: f64,
    r: &Rates,
    plant: &DiffDrive,
    limit: f64,
    unsaturated: Twist,
) -> Option<Twist> {
    // The sign of cross(a, u(a)) in wheel space, and whether a and u(a)
    // point the same way.
    let eval = |psi: f64| {
        let a_w = on_limit(psi, limit);
        let a = plant.to_twist(a_w);
        let u_w = plant.to_wheels(command(p1, p2, kd1, kd2, r, a));
        let cross = a_w.right * u_w.left - a_w.left * u_w.right;
        let dot = a_w.right * u_w.right + a_w.left * u_w.left;
        (cross, dot > 0.0, a)
    };
    let w0 = plant.to_wheels(unsaturated);
    let psi0 = atan2(w0.left, w0.right);
    let step = core::f64::consts::TAU / WALK as f64;
    for j in 0..WALK {
        // Outward from psi0: +1, -1, +2, -2, ...
        let k = (j / 2 + 1) as f64;
        let (lo, hi) = if j % 2 == 0 {
            (psi0 + (k - 1.0) * step, psi0 + k * step)
        } else {
            (psi0 - k * step, psi0 - (k - 1.0) * step)
        };
        let (mut a, mut b) = (lo, hi);
        let (fa, _, _) = eval(a);
        let (fb, _, _) = eval(b);
        if (fa < 0.0) == (fb < 0.0) {
            continue;
        }
        let neg_at_a = fa < 0.0;
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            let (fm, _, _) = eval(m);
            if (fm < 0.0) == neg_at_a {
                a = m;
            } else {
                b = m;
            }
        }
        let (_, ok, twist) = eval(0.5 * (a + b));
        if ok {
            return Some(twist);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rates() -> Rates {
        Rates {
            rho_ref: 0.05,
            rho_per_v: -0.8,
            phi_ref: 0.02,
            phi_per_v: 0.3,
        }
    }

    #[test]
    fn the_unsaturated_solution_solves_the_loop() {
        let r = rates();
        let (p1, p2, kd1, kd2) = (0.7, -0.4, 0.6, 2.0);
        let a = unsaturated(p1, p2, kd1, kd2, &r).unwrap();
        let u = command(p1, p2, kd1, kd2, &r, a);
        assert!((u.v - a.v).abs() < 1e-14 && (u.omega - a.omega).abs() < 1e-14);
        // kd1 cos(e_theta) = -1: no solution.
        let singular = Rates { rho_per_v: 1.0, ..r };
        assert!(unsaturated(p1, p2, 1.0, kd2, &singular).is_err());
    }

    #[test]
    fn the_saturated_solution_lies_on_the_limit_along_its_command() {
        let plant = DiffDrive::default();
        let r = rates();
        let limit = 5.0;
        for (p1, p2, kd1, kd2) in [(3.0, 1.0, 0.5, 0.5), (-2.0, 4.0, 0.2, 3.0), (0.5, -6.0, 0.0, 0.0)] {
            let free = unsaturated(p1, p2, kd1, kd2, &r).unwrap();
            assert!(plant.to_wheels(free).max_abs() > limit, "pick saturating cases");
            let a = saturated(p1, p2, kd1, kd2, &r, &plant, limit, free).unwrap();
            let a_w = plant.to_wheels(a);
            assert!((a_w.max_abs() - limit).abs() < 1e-9 * limit);
            // a = sat(u(a)): scaling u(a) onto the limit gives a back.
            let u_w = plant.to_wheels(command(p1, p2, kd1, kd2, &r, a));
            let k = limit / u_w.max_abs();
            assert!(k <= 1.0 + 1e-9, "{k}");
            assert!((u_w.right * k - a_w.right).abs() < 1e-9 && (u_w.left * k - a_w.left).abs() < 1e-9);
            if kd1 == 0.0 && kd2 == 0.0 {
                // No loop: plain scaling of the command.
                let s = plant.with_max_wheel_speed(limit).unwrap().saturate_twist(free);
                assert!((s.v - a.v).abs() < 1e-9 && (s.omega - a.omega).abs() < 1e-9);
            }
        }
    }
}
