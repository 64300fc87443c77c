//! The heading-aware reach bound, one of the heuristic's lower bounds.

use core::f64::consts::{FRAC_PI_2, PI};

use ddmr_kinematics::{Pose2, angle_diff};

/// A lower bound on the length of any path of curvature at most `1 / r`
/// from `p` to within `tol` of the point `(gx, gy)`, whatever the final heading.
///
/// In the frame whose x axis points from `p` to the goal, the heading starts
/// `b` away from that axis (from the axis or its reverse when reversing is
/// allowed) and closes in on it at most `1 / r` per metre, so the progress
/// towards the goal per metre is at most `cos(max(0, b - s / r))`. Driving
/// `l` metres therefore covers at most `I(l) = r (sin b - sin(b - l / r))`
/// for `l <= r b`, and `r sin b + l - r b` beyond; the bound is the least
/// `l` with `I(l) >= d`. It grows with `d` and `b`, so the tolerance is
/// handled by shrinking `d` by `tol` and `b` by the angle `asin(tol / d)`
/// the tolerance disc subtends. In open space this exceeds the straight-line
/// distance by `r (b - sin b)`: the cost of turning towards the goal.
#[inline]
pub(super) fn reach_bound(p: &Pose2, gx: f64, gy: f64, tol: f64, r: f64, reverse: bool) -> f64 {
    let (dx, dy) = (gx - p.x, gy - p.y);
    let d = libm::hypot(dx, dy);
    if d <= tol {
        return 0.0;
    }
    let mut b = angle_diff(libm::atan2(dy, dx), p.theta).abs();
    if reverse && b > FRAC_PI_2 {
        b = PI - b;
    }
    let b = (b - libm::asin((tol / d).min(1.0))).max(0.0);
    let d = d - tol;
    let sb = libm::sin(b);
    if d > r * sb {
        r * (b - sb) + d
    } else {
        r * (b - libm::asin((sb - d / r).clamp(-1.0, 1.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{dubins, reeds_shepp};
    use approx::assert_abs_diff_eq;
    use core::f64::consts::TAU;

    #[test]
    fn reach_bound_is_below_every_curve_to_the_point() {
        // Against the shortest Reeds-Shepp / Dubins path over 720 final headings.
        let mut seed = 777u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            #[allow(clippy::cast_precision_loss)]
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            u
        };
        for _ in 0..200 {
            let p = Pose2::new(0.0, 0.0, 0.0);
            let (gx, gy) = (12.0 * next() - 6.0, 12.0 * next() - 6.0);
            let r = 0.5 + 2.0 * next();
            let tol = if next() < 0.5 { 0.0 } else { 0.5 * next() };
            for reverse in [true, false] {
                let best = (0..720)
                    .map(|i| {
                        let goal = Pose2::new(gx, gy, TAU * f64::from(i) / 720.0);
                        if reverse {
                            reeds_shepp::shortest_length(p, goal, r)
                        } else {
                            dubins::shortest_length(p, goal, r)
                        }
                        .expect("valid")
                    })
                    .fold(f64::INFINITY, f64::min);
                let bound = reach_bound(&p, gx, gy, tol, r, reverse);
                assert!(
                    bound <= best + 1e-9,
                    "({gx}, {gy}) r {r} tol {tol} reverse {reverse}: bound {bound} > {best}"
                );
                assert!(bound >= (libm::hypot(gx, gy) - tol).max(0.0) - 1e-12);
            }
        }
    }

    #[test]
    fn reach_bound_prices_the_turn() {
        // Straight ahead: the distance. Abeam, far: the distance plus r (pi/2 - 1).
        let p = Pose2::default();
        assert_abs_diff_eq!(reach_bound(&p, 10.0, 0.0, 0.0, 2.0, false), 10.0, epsilon = 1e-12);
        assert_abs_diff_eq!(
            reach_bound(&p, 0.0, 10.0, 0.0, 2.0, false),
            10.0 + 2.0 * (FRAC_PI_2 - 1.0),
            epsilon = 1e-12
        );
        // Behind: forward only pays the half turn, with reverse nothing.
        assert_abs_diff_eq!(
            reach_bound(&p, -10.0, 0.0, 0.0, 2.0, false),
            10.0 + 2.0 * PI,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(reach_bound(&p, -10.0, 0.0, 0.0, 2.0, true), 10.0, epsilon = 1e-12);
        assert_eq!(reach_bound(&p, 0.3, 0.0, 0.5, 2.0, true), 0.0);
    }
}
