//! The controllers in lanes: the paper's two-PID tracker and Kanayama's
//! law, their error signals and their last stage (the command caps and the
//! controller-side wheel saturation).

use ddmr_kinematics::DiffDrive;

use super::is_nan;
use super::pid::PidLanes;
use super::plant::{PoseLanes, saturate, wheel_speeds};
use crate::ReferenceSample;
use crate::controller::{COMMAND_CAP, LINE_OF_SIGHT_MIN_DISTANCE};
use crate::lanes::{Lanes, atan2, wrap_angle};

/// `TrackingController`'s `cap`: NaN to 0, then into ±[`COMMAND_CAP`].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(super) fn cap<L: Lanes>(x: L) -> L {
    if !L::any(L::not(x.abs().le(L::splat(COMMAND_CAP)))) {
        return x;
    }
    let c = x.clamp(L::splat(-COMMAND_CAP), L::splat(COMMAND_CAP));
    L::select(is_nan(x), L::splat(0.0), c)
}

/// `saturate(drive, cap(v), cap(omega))` (a controller's last stage), with
/// one test where the two caps and the saturation would take three: when
/// every lane's wheel speeds are within the limit, the command is within
/// [`COMMAND_CAP`] too (for any drive whose limit bounds `|v|` and
/// `|omega|` well below it), so both caps and the saturation pass it
/// unchanged. Otherwise the three run as they are. The same values either
/// way.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(super) fn cap_and_saturate<L: Lanes>(drive: &DiffDrive, v: L, omega: L) -> (L, L) {
    if let Some(limit) = drive.max_wheel_speed() {
        let (r, d) = (drive.wheel_radius(), drive.track_width());
        // Wheel speeds within `limit` bound `|v|` by `r limit` and
        // `|omega|` by `2 r limit / d`, up to a few roundings: a factor 2
        // covers them.
        if 2.0 * r * limit < COMMAND_CAP && 4.0 * r * limit / d < COMMAND_CAP {
            let (right, left) = wheel_speeds(drive, v, omega);
            let limit = L::splat(limit);
            // False for NaN lanes, which take the general path.
            let within = L::and(right.abs().le(limit), left.abs().le(limit));
            if !L::any(L::not(within)) {
                return (v, omega);
            }
        }
    }
    saturate(drive, cap(v), cap(omega))
}

/// The angle from the heading `(c, s)` to the direction `(dx, dy)`, in
/// `[-pi, pi]`: `atan2` of their cross and dot products (the wrapped
/// difference of the two angles, without forming either).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn relative_angle<L: Lanes>(c: L, s: L, dx: L, dy: L) -> L {
    atan2(c * dy - s * dx, c * dx + s * dy)
}

/// A reference sample with its heading's `(cos, sin)`.
#[derive(Clone, Copy)]
pub(super) struct Target<'a> {
    pub(super) sample: &'a ReferenceSample,
    pub(super) heading: (f64, f64),
}

/// A controller in lanes: the command and the two error signals of the ISE.
pub(super) trait LaneController<L: Lanes> {
    /// Whether the controller reads the heading angle ([`PoseLanes`]'s
    /// `theta`), so the plant must keep it.
    const ANGLE: bool;
    /// One step: `(v, omega, e1, e2)`.
    fn step(&mut self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L, L, L);
    /// The error signals at the last sample.
    fn final_errors(&self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L);
}

/// [`crate::paper_errors`] in lanes: the heading error is the angle from
/// the robot's heading to the line of sight, or to the reference's heading
/// when the reference is closer than [`LINE_OF_SIGHT_MIN_DISTANCE`].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
pub(super) fn paper_errors<L: Lanes>(pose: &PoseLanes<L>, r: Target<'_>, standoff: f64) -> (L, L) {
    let dx = L::splat(r.sample.pose.x) - pose.x;
    let dy = L::splat(r.sample.pose.y) - pose.y;
    let d = (dx * dx + dy * dy).sqrt();
    let far = d.gt(L::splat(LINE_OF_SIGHT_MIN_DISTANCE));
    let mut e = relative_angle(pose.c, pose.s, dx, dy);
    if L::any(L::not(far)) {
        let (c, s) = r.heading;
        e = L::select(far, e, relative_angle(pose.c, pose.s, L::splat(c), L::splat(s)));
    }
    (d - L::splat(standoff), e)
}

/// The paper's two-PID controller in lanes.
pub(super) struct TrackingLanes<L: Lanes> {
    pub(super) linear: PidLanes<L>,
    pub(super) angular: PidLanes<L>,
    pub(super) standoff: f64,
    pub(super) drive: DiffDrive,
    pub(super) dt: f64,
    pub(super) inv_dt: L,
}

impl<L: Lanes> LaneController<L> for TrackingLanes<L> {
    const ANGLE: bool = false;

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn step(&mut self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L, L, L) {
        let (e_d, e_theta) = paper_errors(pose, r, self.standoff);
        let v = self.linear.update(e_d, self.dt, self.inv_dt);
        let omega = self.angular.update(e_theta, self.dt, self.inv_dt);
        let (v, omega) = cap_and_saturate(&self.drive, v, omega);
        self.linear.track_applied(v);
        self.angular.track_applied(omega);
        (v, omega, e_d, e_theta)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn final_errors(&self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L) {
        paper_errors(pose, r, self.standoff)
    }
}

/// Kanayama's controller in lanes, with the pose errors of [`crate::KanayamaCost`].
pub(super) struct KanayamaLanes<L> {
    pub(super) gains: [L; 3],
    pub(super) drive: DiffDrive,
}

/// Distance and wrapped heading error to the reference pose (needs the
/// heading angle: [`LaneController::ANGLE`]).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn pose_errors<L: Lanes>(pose: &PoseLanes<L>, r: Target<'_>) -> (L, L) {
    let dx = L::splat(r.sample.pose.x) - pose.x;
    let dy = L::splat(r.sample.pose.y) - pose.y;
    (
        (dx * dx + dy * dy).sqrt(),
        wrap_angle(L::splat(r.sample.pose.theta) - pose.theta),
    )
}

impl<L: Lanes> LaneController<L> for KanayamaLanes<L> {
    const ANGLE: bool = true;

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn step(&mut self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L, L, L) {
        let (c, s) = (pose.c, pose.s);
        let dx = L::splat(r.sample.pose.x) - pose.x;
        let dy = L::splat(r.sample.pose.y) - pose.y;
        let ex = c * dx + s * dy;
        let ey = -s * dx + c * dy;
        // The heading error's sine and cosine from the two heading vectors,
        // the error itself (for the ISE) from the two angles.
        let (rc, rs) = (L::splat(r.heading.0), L::splat(r.heading.1));
        let se = c * rs - s * rc;
        let ce = c * rc + s * rs;
        let e_theta = wrap_angle(L::splat(r.sample.pose.theta) - pose.theta);
        let [kx, ky, kt] = self.gains;
        let rv = L::splat(r.sample.v);
        let v = rv * ce + kx * ex;
        let omega = L::splat(r.sample.omega) + rv * (ky * ey + kt * se);
        let (v, omega) = cap_and_saturate(&self.drive, v, omega);
        (v, omega, (dx * dx + dy * dy).sqrt(), e_theta)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn final_errors(&self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L) {
        pose_errors(pose, r)
    }
}
