//! The closed-form solutions of the base words (Reeds and Shepp, section 8,
//! formulas 8.1 to 8.11, re-derived from the circle centres) and the search
//! over all 48 words through the symmetries.

use core::f64::consts::{FRAC_PI_2, PI};

use ddmr_kinematics::normalize_angle;

use super::words::{Base, SLOTS, Word};
use crate::curve::SIGN_EPS;

/// The unit-radius problem, seen through one combination of the symmetries,
/// with the two circle-centre offsets every base word starts from.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    phi: f64,
    /// Goal's left centre minus the start's left centre `(0, 1)`, and its norm.
    ll: (f64, f64, f64),
    /// Goal's right centre minus the start's left centre, and its norm.
    lr: (f64, f64, f64),
    /// Polar angles of `ll` and `lr`, computed on first use.
    ll_theta: Option<f64>,
    lr_theta: Option<f64>,
}

impl Frame {
    pub(super) fn new(x: f64, y: f64, phi: f64, sin_phi: f64, cos_phi: f64) -> Self {
        let ll = (x - sin_phi, y - 1.0 + cos_phi);
        let lr = (x + sin_phi, y - 1.0 - cos_phi);
        Self {
            phi,
            ll: (ll.0, ll.1, (ll.0 * ll.0 + ll.1 * ll.1).sqrt()),
            lr: (lr.0, lr.1, (lr.0 * lr.0 + lr.1 * lr.1).sqrt()),
            ll_theta: None,
            lr_theta: None,
        }
    }

    /// The four frames of one problem: none, time-flip `(x, y, phi) -> (-x, y, -phi)`,
    /// reflection `(x, y, phi) -> (x, -y, -phi)`, both `(x, y, phi) -> (-x, -y, phi)`.
    pub(super) fn symmetries(x: f64, y: f64, phi: f64, s: f64, c: f64) -> [Self; 4] {
        [
            Self::new(x, y, phi, s, c),
            Self::new(-x, y, -phi, -s, c),
            Self::new(x, -y, -phi, -s, c),
            Self::new(-x, -y, phi, s, c),
        ]
    }

    pub(super) fn ll_theta(&mut self) -> f64 {
        let (xi, eta, _) = self.ll;
        *self.ll_theta.get_or_insert_with(|| libm::atan2(eta, xi))
    }

    pub(super) fn lr_theta(&mut self) -> f64 {
        let (xi, eta, _) = self.lr;
        *self.lr_theta.get_or_insert_with(|| libm::atan2(eta, xi))
    }
}

#[inline]
pub(super) fn nonneg(v: f64) -> bool {
    v >= -SIGN_EPS
}

#[inline]
pub(super) fn nonpos(v: f64) -> bool {
    v <= SIGN_EPS
}

/// `L+R-L?`: the CCC words share one solution; the last arc's sign tells
/// C|C|C from C|CC.
#[inline]
pub(super) fn solve_ccc(f: &mut Frame, bound: f64) -> Option<(f64, f64, f64)> {
    // Three tangent circles, L R L: the outer centres are 4 |sin(u/2)| apart
    // and the middle arc is driven in reverse.
    let rho = f.ll.2;
    if rho > 4.0 {
        return None;
    }
    let u = -2.0 * libm::asin((0.25 * rho).min(1.0));
    // t + v = phi + u (mod 2 pi).
    if -u + normalize_angle(f.phi + u).abs() >= bound {
        return None;
    }
    let t = normalize_angle(f.ll_theta() + 0.5 * u + PI);
    let v = normalize_angle(f.phi - t + u);
    nonneg(t).then_some((t, u, v))
}

/// Signed segment lengths (unit radius) of a base word, in the base word's
/// order; `None` when the base word does not connect the frame's goal, or
/// when it cannot be shorter than `bound`.
///
/// Every formula follows from the circle centres: a left arc from the
/// origin keeps its centre at `(0, 1)`, a cusp or tangency between two arcs
/// puts their centres 2 apart, and a straight moves the current centre
/// along the heading. Arcs are taken in (-pi, pi] (Reeds and Shepp show no
/// arc of a shortest path is longer).
#[inline]
pub(super) fn solve_base(base: Base, f: &mut Frame, bound: f64) -> Option<[f64; 5]> {
    match base {
        Base::Lsl => {
            // The straight joins the two left centres.
            let u = f.ll.2;
            // t + v = phi (mod 2 pi), so |t| + |v| >= |phi|.
            if u + f.phi.abs() >= bound {
                return None;
            }
            let t = f.ll_theta();
            let v = normalize_angle(f.phi - t);
            (nonneg(t) && nonneg(v)).then_some([t, u, v, 0.0, 0.0])
        }
        Base::Lsr => {
            // Inner tangent between the start's left and the goal's right circle.
            let rho = f.lr.2;
            if rho < 2.0 {
                return None;
            }
            let u = (rho * rho - 4.0).sqrt();
            // t - v = phi (mod 2 pi).
            if u + f.phi.abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() + libm::atan2(2.0f64, u));
            let v = normalize_angle(t - f.phi);
            (nonneg(t) && nonneg(v)).then_some([t, u, v, 0.0, 0.0])
        }
        Base::LrlCusps => {
            let (t, u, v) = solve_ccc(f, bound)?;
            nonneg(v).then_some([t, u, v, 0.0, 0.0])
        }
        Base::LrlOneCusp => {
            let (t, u, v) = solve_ccc(f, bound)?;
            nonpos(v).then_some([t, u, v, 0.0, 0.0])
        }
        Base::LrlrU => {
            // L(t) R(u) L(-u) R(v): the start's left and the goal's right
            // centres are 2 (2 cos u - 1) apart.
            let cu = 0.25 * (2.0 + f.lr.2);
            if cu > 1.0 {
                return None;
            }
            let u = libm::acos(cu);
            // t - v = phi + 2u (mod 2 pi).
            if 2.0 * u + normalize_angle(f.phi + 2.0 * u).abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() + FRAC_PI_2 + u);
            let v = normalize_angle(t - 2.0 * u - f.phi);
            (nonneg(t) && nonpos(v)).then_some([t, u, -u, v, 0.0])
        }
        Base::LrlrM => {
            // L(t) R(s) L(s) R(v), s <= 0: the centres are 2 |2 - e^{-is}| apart.
            let rho = f.lr.2;
            let cs = (20.0 - rho * rho) / 16.0;
            if !(-1.0..=1.0).contains(&cs) {
                return None;
            }
            let s = -libm::acos(cs);
            // t - v = phi (mod 2 pi).
            if -2.0 * s + f.phi.abs() >= bound {
                return None;
            }
            let (ss, cs) = libm::sincos(s);
            let t = normalize_angle(f.lr_theta() + FRAC_PI_2 - libm::atan2(ss, 2.0 - cs));
            let v = normalize_angle(t - f.phi);
            (nonneg(t) && nonneg(v)).then_some([t, s, s, v, 0.0])
        }
        Base::Lrsl => {
            // L(t) R(-pi/2) S(u) L(v): centre offset e^{it} (-2 + i (u - 2)).
            let rho = f.ll.2;
            if rho < 2.0 {
                return None;
            }
            let r = (rho * rho - 4.0).sqrt();
            let u = 2.0 - r;
            // t + v = phi - pi/2 (mod 2 pi).
            if !nonpos(u) || FRAC_PI_2 - u + normalize_angle(f.phi - FRAC_PI_2).abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.ll_theta() + libm::atan2(r, -2.0));
            let v = normalize_angle(f.phi - t - FRAC_PI_2);
            (nonneg(t) && nonpos(v)).then_some([t, -FRAC_PI_2, u, v, 0.0])
        }
        Base::Lrsr => {
            // L(t) R(-pi/2) S(u) R(v): centre offset e^{i(t + pi/2)} (u - 2).
            let rho = f.lr.2;
            if rho < 2.0 {
                return None;
            }
            let u = 2.0 - rho;
            // t - v = phi - pi/2 (mod 2 pi).
            if FRAC_PI_2 - u + normalize_angle(f.phi - FRAC_PI_2).abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() + FRAC_PI_2);
            let v = normalize_angle(t + FRAC_PI_2 - f.phi);
            (nonneg(t) && nonpos(v)).then_some([t, -FRAC_PI_2, u, v, 0.0])
        }
        Base::Lrslr => {
            // L(t) R(-pi/2) S(u) L(-pi/2) R(v): centre offset e^{it} (-2 + i (u - 4)).
            let rho = f.lr.2;
            if rho < 2.0 {
                return None;
            }
            let u = 4.0 - (rho * rho - 4.0).sqrt();
            // t - v = phi (mod 2 pi).
            if !nonpos(u) || PI - u + f.phi.abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() - libm::atan2(u - 4.0, -2.0));
            let v = normalize_angle(t - f.phi);
            (nonneg(t) && nonneg(v)).then_some([t, -FRAC_PI_2, u, -FRAC_PI_2, v])
        }
    }
}

/// Calls `visit(word, params)` for every word that connects the unit-radius
/// goal `(x, y, phi)`, in the order of [`Word::all`]; `params` are the word's
/// signed segment lengths in driving order (unit radius). `visit` returns a
/// bound: words that cannot be shorter than it may be skipped.
#[inline]
pub(super) fn search(x: f64, y: f64, phi: f64, mut visit: impl FnMut(Word, &[f64]) -> f64) {
    let (s, c) = libm::sincos(phi);
    let mut direct = Frame::symmetries(x, y, phi, s, c);
    // The reversed path's goal: the start seen from the goal, time-flipped.
    let (xb, yb) = (x * c + y * s, x * s - y * c);
    let mut back = Frame::symmetries(xb, yb, phi, s, c);
    let mut bound = f64::INFINITY;
    for (slot, &(base, backwards, _)) in SLOTS.iter().enumerate() {
        let frames = if backwards { &mut back } else { &mut direct };
        let n = base.pattern().len();
        for (sym, f) in frames.iter_mut().enumerate() {
            if let Some(mut p) = solve_base(base, f, bound) {
                let p = &mut p[..n];
                if backwards {
                    p.reverse();
                }
                if sym & 1 == 1 {
                    for v in p.iter_mut() {
                        *v = -*v;
                    }
                }
                // slot < 12 and sym < 4, so the index fits in u8.
                #[allow(clippy::cast_possible_truncation)]
                let word = Word((slot * 4 + sym) as u8);
                bound = visit(word, p);
            }
        }
    }
}
