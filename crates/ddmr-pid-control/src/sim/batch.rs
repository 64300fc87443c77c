//! The tracking costs on a [`DiffDrive`], several gain vectors per pass in
//! SIMD lanes ([`crate::lanes`]).
//!
//! Each lane runs the same closed loop as the scalar cost: the controller
//! step of [`TrackingController`](crate::TrackingController) or
//! [`Kanayama`](crate::Kanayama) (PIDs with the template's
//! options, the controller's wheel saturation and the anti-windup feedback),
//! the plant's own saturation and integrator, the trapezoidal ISE and the
//! divergence test. The arithmetic differs from the scalar path in the
//! elementary functions (`atan2`, `sin`, `cos` of [`crate::lanes`]), in a
//! few divisions by constants turned into multiplications, and in how the
//! heading is kept: as a unit vector turned by each step's rotation (so the
//! plant takes the sine and cosine of half a step's turn, not of the
//! heading, and `sinc` comes from the same polynomial). The PID's heading
//! error is `atan2` of a cross and a dot product instead of a wrapped
//! angle difference; Kanayama's law takes its error's sine and cosine from
//! the two heading vectors, and its ISE the wrapped difference of the
//! angles, which the plant then keeps as well. Mathematically the same
//! loop; in floating point within 2e-10 relative of the scalar path (PID;
//! 1e-13 for Kanayama) on runs whose cost the model fixes
//! (docs/benchmarks.md). The lanes never interact, so a lane's cost is the
//! same in any lane, batch size or width (`f64` or 16-lane arrays,
//! whichever instruction set runs them), bit for bit.
//!
//! This module holds the closed loop of one pass; `plant` the pose in lanes
//! and the plant's step, `controllers` the two control laws in lanes (`pid`
//! their PID loop), `dispatch` the packing of rows into passes and the
//! kernel's per-instruction-set versions.

use ddmr_kinematics::{DiffDrive, Integrator};

use super::cost::SampledReference;
use crate::DIVERGED_COST;
use crate::lanes::Lanes;
use controllers::{LaneController, Target};
use plant::{PoseLanes, plant_step};

mod controllers;
mod dispatch;
mod pid;
pub(crate) mod plant;
#[cfg(test)]
mod tests;

#[cfg(feature = "parallel")]
pub(super) use dispatch::PASS;
pub(super) use dispatch::{Law, cost, costs};

/// Steps between two renormalisations of the heading vector.
const RENORMALISE_EVERY: usize = 64;

/// Steps between two tests of whether every lane of a pass has diverged.
const DEAD_CHECK_EVERY: usize = 8;

/// `NaN` lanes.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn is_nan<L: Lanes>(x: L) -> L::Mask {
    L::not(x.eq(x))
}

/// The ISE of every lane's closed loop (as `SampledReference::ise`), `None` when the
/// plant does not integrate exactly: Euler and RK4 plants (teaching
/// choices, not what the experiments use) take the scalar path, which keeps
/// the kernel, and its compile time, small.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn ise_lanes<L: Lanes, C: LaneController<L>>(
    reference: &SampledReference,
    plant: &DiffDrive,
    ctrl: &mut C,
) -> Option<L> {
    if plant.integrator() != Integrator::Exact {
        return None;
    }
    let dt = reference.dt;
    let n = reference.samples.len() - 1;
    let mut pose = PoseLanes::new(reference.initial.x, reference.initial.y, reference.initial.theta);
    let limit = L::splat(reference.divergence * reference.divergence);
    let mut alive = L::mask(true);
    let mut sum = L::splat(0.0);
    let target = |k: usize| Target {
        sample: &reference.samples[k],
        heading: reference.headings[k],
    };
    for k in 0..n {
        let (v, omega, e1, e2) = ctrl.step(&pose, target(k));
        let sq = e1 * e1 + e2 * e2;
        sum = sum + if k == 0 { L::splat(0.5) * sq } else { sq };
        pose = plant_step(plant, &pose, v, omega, dt, C::ANGLE);
        // Every lane at the same steps, so a lane's bits never depend on
        // the others.
        if k % RENORMALISE_EVERY == RENORMALISE_EVERY - 1 {
            pose = pose.renormalised();
        }
        let next = &reference.samples[k + 1].pose;
        let dx = pose.x - L::splat(next.x);
        let dy = pose.y - L::splat(next.y);
        let d2 = dx * dx + dy * dy;
        // Alive while `d2 <= limit` (false beyond the limit and for NaN).
        // The scalar loop also stops on a non-finite heading; here the
        // heading vector can only become NaN (its lanes are products of
        // finite factors of magnitude about 1 or NaN), and a NaN heading
        // makes the position NaN by the next step and the cost NaN at the
        // end, so the lane costs `DIVERGED_COST` either way.
        alive = L::and(alive, d2.le(limit));
        // Whether every lane has stopped is asked every few steps only (a
        // dead lane's value is never used, so this costs at most a few
        // wasted steps, never a different result).
        if k % DEAD_CHECK_EVERY == DEAD_CHECK_EVERY - 1 && !L::any(alive) {
            return Some(L::splat(DIVERGED_COST));
        }
    }
    let (e1, e2) = ctrl.final_errors(&pose, target(n));
    let cost = (sum + L::splat(0.5) * (e1 * e1 + e2 * e2)) * L::splat(dt);
    Some(L::select(L::and(alive, cost.finite()), cost, L::splat(DIVERGED_COST)))
}
