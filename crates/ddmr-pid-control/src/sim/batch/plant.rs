//! The plant in lanes: the pose with its heading as a unit vector, the
//! drive's wheel-speed saturation and one exact-arc step.

use ddmr_kinematics::DiffDrive;

use crate::lanes::{Lanes, sin_cos, sinc_sin_cos, wrap_angle};

/// A pose in lanes, its heading as a unit vector `(cos theta, sin theta)`:
/// the controllers need the heading's cosine and sine or its difference to
/// another angle, so the kernel turns the vector by each step's rotation
/// instead of adding to an angle, wrapping it and taking its sine and
/// cosine again. A controller whose error signal is an angle difference
/// (Kanayama's) also keeps the angle, wrapped into `(-pi, pi]` as the
/// scalar plant keeps it ([`LaneController::ANGLE`](super::controllers::LaneController::ANGLE)); for the others
/// `theta` stays the start's and is never read.
#[derive(Clone, Copy)]
pub(crate) struct PoseLanes<L> {
    pub(crate) x: L,
    pub(crate) y: L,
    pub(crate) c: L,
    pub(crate) s: L,
    pub(crate) theta: L,
}

impl<L: Lanes> PoseLanes<L> {
    /// The pose at `(x, y)` heading `theta` (its cosine and sine from the
    /// lanes' own `sin_cos`, the same bits on every CPU).
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    pub(crate) fn new(x: f64, y: f64, theta: f64) -> Self {
        let (s, c) = sin_cos(theta);
        Self {
            x: L::splat(x),
            y: L::splat(y),
            c: L::splat(c),
            s: L::splat(s),
            theta: L::splat(theta),
        }
    }

    /// The heading vector scaled back to unit length by one Newton step
    /// (`(3 - |h|^2) / 2`): rounding lets the length drift by about an
    /// ulp per step, and this leaves it within an ulp or two of 1.
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    pub(crate) fn renormalised(self) -> Self {
        let k = L::splat(1.5) - L::splat(0.5) * (self.c * self.c + self.s * self.s);
        Self {
            c: self.c * k,
            s: self.s * k,
            ..self
        }
    }
}

/// The right and left wheel speeds of a twist, as `DiffDrive`'s inverse
/// kinematics computes them (the division by the wheel radius as a
/// multiplication by its inverse).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn wheel_speeds<L: Lanes>(drive: &DiffDrive, v: L, omega: L) -> (L, L) {
    let inv_r = L::splat(1.0 / drive.wheel_radius());
    let half = L::splat(0.5) * omega * L::splat(drive.track_width());
    ((v + half) * inv_r, (v - half) * inv_r)
}

/// [`DiffDrive::saturate_twist`] in lanes (the same operations, with the
/// division by the wheel radius as a multiplication by its inverse): a
/// twist within the limit passes unchanged.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn saturate<L: Lanes>(drive: &DiffDrive, v: L, omega: L) -> (L, L) {
    let Some(limit) = drive.max_wheel_speed() else {
        return (v, omega);
    };
    let (r, d) = (drive.wheel_radius(), drive.track_width());
    let (right, left) = wheel_speeds(drive, v, omega);
    let m = right.abs().max_of(left.abs());
    let limit = L::splat(limit);
    let over = m.gt(limit);
    if !L::any(over) {
        return (v, omega);
    }
    let k = limit / L::select(over, m, L::splat(1.0));
    let (right, left) = (right * k, left * k);
    let scaled_v = L::splat(0.5 * r) * (right + left);
    let scaled_omega = L::splat(r / d) * (right - left);
    // Within the limit the twist passes unchanged, as in `saturate_twist`.
    (L::select(over, scaled_v, v), L::select(over, scaled_omega, omega))
}

/// One step of the plant: its own saturation, then the exact arc
/// ([`Integrator::Exact`](ddmr_kinematics::Integrator::Exact), the default; the kernel is only run for it, see
/// [`ise_lanes`](super::ise_lanes)): the chord `v dt sinc(phi / 2)` along the heading turned
/// by half the step's rotation `phi = omega dt`, and the heading turned by
/// the other half. With `angle`, the heading angle too, as the scalar
/// plant updates it (`wrap(theta + phi)`).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(crate) fn plant_step<L: Lanes>(
    drive: &DiffDrive,
    p: &PoseLanes<L>,
    v: L,
    omega: L,
    dt: f64,
    angle: bool,
) -> PoseLanes<L> {
    let (v, omega) = saturate(drive, v, omega);
    let dtl = L::splat(dt);
    let phi = omega * dtl;
    let half = L::splat(0.5) * phi;
    let (sinc, sh, ch) = sinc_sin_cos(half);
    let chord = v * dtl * sinc;
    let mc = p.c * ch - p.s * sh;
    let ms = p.s * ch + p.c * sh;
    PoseLanes {
        x: p.x + chord * mc,
        y: p.y + chord * ms,
        c: mc * ch - ms * sh,
        s: ms * ch + mc * sh,
        theta: if angle { wrap_angle(p.theta + phi) } else { p.theta },
    }
}
