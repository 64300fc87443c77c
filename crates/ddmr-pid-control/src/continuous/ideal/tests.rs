//! The closed-form saturated solve against the boundary walk it replaced,
//! and against a brute-force scan of the limit's square.

use rand::{RngExt, SeedableRng};

use super::*;
use crate::lanes::sin_cos;

/// The command `u(a)` of loop `l` the applied speeds `a` produce.
fn command(l: &Loop, a: Twist) -> Twist {
    let r = &l.rates;
    Twist::new(
        l.p1 + l.kd1 * (r.rho_ref + r.rho_per_v * a.v),
        l.p2 + l.kd2 * (r.phi_ref + r.phi_per_v * a.v - a.omega),
    )
}

/// The loop of the PI parts, derivative gains and rates given.
fn ideal(p1: f64, p2: f64, kd1: f64, kd2: f64, rates: Rates) -> Loop {
    Loop {
        p1,
        p2,
        kd1,
        kd2,
        rates,
    }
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

/// The solve this module had before the closed form, kept as the tests'
/// reference: it walks the limit's boundary from the unsaturated command's
/// direction outward in 256 steps and bisects the first sign change of
/// `cross(a, u(a))` where `a` and `u(a)` point the same way.
fn saturated_by_walk(l: &Loop, plant: &DiffDrive, limit: f64, unsaturated: Twist) -> Option<Twist> {
    // The sign of cross(a, u(a)) in wheel space, and whether a and u(a)
    // point the same way.
    let eval = |psi: f64| {
        let a_w = on_limit(psi, limit);
        let a = plant.to_twist(a_w);
        let u_w = plant.to_wheels(command(l, a));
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
    let l = ideal(p1, p2, kd1, kd2, r);
    let a = l.unsaturated().unwrap();
    let u = command(&l, a);
    assert!((u.v - a.v).abs() < 1e-14 && (u.omega - a.omega).abs() < 1e-14);
    // kd1 cos(e_theta) = -1: no solution.
    let singular = Rates { rho_per_v: 1.0, ..r };
    assert!(ideal(p1, p2, 1.0, kd2, singular).unsaturated().is_err());
}

#[test]
fn the_saturated_solution_lies_on_the_limit_along_its_command() {
    let plant = DiffDrive::default();
    let r = rates();
    let limit = 5.0;
    for (p1, p2, kd1, kd2) in [(3.0, 1.0, 0.5, 0.5), (-2.0, 4.0, 0.2, 3.0), (0.5, -6.0, 0.0, 0.0)] {
        let l = ideal(p1, p2, kd1, kd2, r);
        let free = l.unsaturated().unwrap();
        assert!(plant.to_wheels(free).max_abs() > limit, "pick saturating cases");
        let a = saturated(&l, &plant, limit, free).unwrap();
        let a_w = plant.to_wheels(a);
        assert!((a_w.max_abs() - limit).abs() < 1e-9 * limit);
        // a = sat(u(a)): scaling u(a) onto the limit gives a back.
        let u_w = plant.to_wheels(command(&l, a));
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

/// A random loop: PI terms, derivative gains up to the paper's (about
/// 100), error rates over the ranges of the set-up sweep's cells, a wheel limit.
fn random_loop(rng: &mut rand_chacha::ChaCha8Rng) -> (Loop, f64) {
    let big = rng.random_range(0..3) == 0;
    let kd_max = if big { 100.0 } else { 3.0 };
    let r = Rates {
        rho_ref: rng.random_range(-1.0..1.0),
        rho_per_v: rng.random_range(-1.0..1.0),
        phi_ref: rng.random_range(-2.0..2.0),
        phi_per_v: rng.random_range(-5.0..5.0),
    };
    let l = ideal(
        rng.random_range(-50.0..50.0),
        rng.random_range(-50.0..50.0),
        rng.random_range(0.0..kd_max),
        rng.random_range(0.0..kd_max),
        r,
    );
    (l, rng.random_range(2.0..50.0))
}

/// A random loop, its wheel limit and its unsaturated solution.
type Case = (Loop, f64, Twist);

/// `count` random loops (seeded) whose unsaturated solution exists and
/// exceeds the wheel limit.
fn saturating_loops(plant: &DiffDrive, seed: u64, count: usize) -> Vec<Case> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut cases = Vec::with_capacity(count);
    while cases.len() < count {
        let (l, limit) = random_loop(&mut rng);
        if let Ok(free) = l.unsaturated()
            && plant.to_wheels(free).max_abs() > limit
        {
            cases.push((l, limit, free));
        }
    }
    cases
}

/// Whether `a` lies on the limit and along the command it produces.
fn solves(l: &Loop, plant: &DiffDrive, limit: f64, a: Twist) -> bool {
    let a_w = plant.to_wheels(a);
    let u_w = plant.to_wheels(command(l, a));
    let cross = a_w.right * u_w.left - a_w.left * u_w.right;
    let dot = a_w.right * u_w.right + a_w.left * u_w.left;
    let norms = libm::hypot(a_w.right, a_w.left) * libm::hypot(u_w.right, u_w.left);
    (a_w.max_abs() - limit).abs() <= 1e-9 * limit && cross.abs() <= 1e-9 * norms && dot > 0.0
}

/// The wheel-space angle of `a` from the unsaturated command's.
fn angle_from(plant: &DiffDrive, a: Twist, free: Twist) -> f64 {
    let (w, w0) = (plant.to_wheels(a), plant.to_wheels(free));
    wrap_angle(atan2(w.left, w.right) - atan2(w0.left, w0.right)).abs()
}

#[test]
fn the_closed_form_agrees_with_the_boundary_walk() {
    let plant = DiffDrive::default();
    let (mut cases, mut same) = (0, 0);
    for (l, limit, free) in saturating_loops(&plant, 15, 2_000) {
        cases += 1;
        let closed = saturated(&l, &plant, limit, free);
        let walk = saturated_by_walk(&l, &plant, limit, free);
        if let Some(a) = closed {
            assert!(solves(&l, &plant, limit, a), "{a:?} does not solve case {cases}");
        }
        match (closed, walk) {
            (Some(a), Some(b)) => {
                // The walk takes the first bracket outward; the closed form
                // the nearest root, which the walk can step over (a pair of
                // roots in one bracket).
                assert!(
                    angle_from(&plant, a, free) <= angle_from(&plant, b, free) + 1e-9,
                    "case {cases}: {a:?} vs {b:?}"
                );
                let scale = limit * plant.wheel_radius();
                if (a.v - b.v).abs() <= 1e-9 * scale && (a.omega - b.omega).abs() <= 1e-7 * scale {
                    same += 1;
                }
            }
            (None, Some(b)) => panic!("case {cases}: the walk found {b:?}, the closed form none"),
            _ => {}
        }
    }
    assert!(same >= 1_900, "only {same} of {cases} the same");
}

#[test]
fn the_closed_form_finds_the_nearest_solution_of_a_brute_force_scan() {
    let plant = DiffDrive::default();
    let mut cases = 0;
    const SCAN: usize = 20_000;
    let width = core::f64::consts::TAU / SCAN as f64;
    for (l, limit, free) in saturating_loops(&plant, 16, 200) {
        cases += 1;
        // Every bracket of a sign change of cross(a, u(a)) with a and u(a)
        // the same way round the whole square; the nearest to the command.
        let eval = |psi: f64| {
            let a_w = on_limit(psi, limit);
            let a = plant.to_twist(a_w);
            let u_w = plant.to_wheels(command(&l, a));
            (
                a_w.right * u_w.left - a_w.left * u_w.right,
                a_w.right * u_w.right + a_w.left * u_w.left > 0.0,
                a,
            )
        };
        let mut nearest = f64::INFINITY;
        let mut prev = eval(0.0);
        for j in 1..=SCAN {
            let next = eval(j as f64 * width);
            if (prev.0 < 0.0) != (next.0 < 0.0) && prev.1 && next.1 {
                nearest = nearest.min(angle_from(&plant, prev.2, free));
            }
            prev = next;
        }
        match saturated(&l, &plant, limit, free) {
            Some(a) => {
                assert!(solves(&l, &plant, limit, a), "case {cases}");
                assert!(angle_from(&plant, a, free) <= nearest + 2.0 * width, "case {cases}");
            }
            None => assert!(
                nearest.is_infinite(),
                "case {cases}: the scan found a solution at {nearest}"
            ),
        }
    }
}

#[test]
fn a_loop_without_a_saturated_solution_has_none() {
    // kd1 = kd2 = 5 with e_theta = 0 and no bearing term: u(a) = b -
    // 5 a, so u(a) = lambda a needs |b_w| = (lambda + 5) limit > 5 limit;
    // a command below that has no saturated solution.
    let plant = DiffDrive::default();
    let r = Rates {
        rho_ref: 0.0,
        rho_per_v: -1.0,
        phi_ref: 0.0,
        phi_per_v: 0.0,
    };
    let limit = 10.0;
    let b = plant.to_twist(WheelSpeeds {
        right: 30.0,
        left: 20.0,
    });
    let l = ideal(b.v, b.omega, 5.0, 5.0, r);
    let free = Twist::new(b.v, b.omega);
    assert!(saturated(&l, &plant, limit, free).is_none());
    assert!(saturated_by_walk(&l, &plant, limit, free).is_none());
    // Above 5 limit there is one: a = b_w / (lambda + 5) on the limit.
    let b = plant.to_twist(WheelSpeeds {
        right: 80.0,
        left: 20.0,
    });
    let a = saturated(
        &ideal(b.v, b.omega, 5.0, 5.0, r),
        &plant,
        limit,
        Twist::new(b.v, b.omega),
    )
    .unwrap();
    let w = plant.to_wheels(a);
    assert!((w.right - 10.0).abs() < 1e-12 && (w.left - 2.5).abs() < 1e-12, "{w:?}");
}
