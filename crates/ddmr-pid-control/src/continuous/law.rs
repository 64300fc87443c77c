//! A memoryless control law's closed loop as an [`OdeSystem`]: the pose
//! is the only state.

use ddmr_kinematics::{DiffDrive, Pose2};

use super::quadrature::Signals;
use crate::ControlLaw;
use crate::controller::LINE_OF_SIGHT_MIN_DISTANCE;
// The crate's own atan2, sin and cos, as the paper's loop uses them.
use crate::lanes::{atan2, sin_cos, wrap_angle};
use crate::ode::{Mode, OdeSystem};
use crate::{Reference, ReferenceSample};

/// Where each quantity sits in the state vector.
pub(super) mod index {
    pub const X: usize = 0;
    pub const Y: usize = 1;
    pub const THETA: usize = 2;
}

/// The number of states.
pub(super) const LAW_STATES: usize = 3;

/// The law, the plant whose wheel limit applies and the reference.
pub(super) struct LawSystem<'a, C: ?Sized, R: ?Sized> {
    law: &'a C,
    reference: &'a R,
    plant: DiffDrive,
    /// The stand-off of the recorded distance error `e_d`.
    standoff: f64,
}

impl<'a, C: ControlLaw + ?Sized, R: Reference + ?Sized> LawSystem<'a, C, R> {
    pub(super) fn new(plant: &DiffDrive, law: &'a C, reference: &'a R, standoff: f64) -> Self {
        Self {
            law,
            reference,
            plant: *plant,
            standoff,
        }
    }

    /// The state at the start: the pose.
    pub(super) fn initial_state(pose: Pose2) -> [f64; LAW_STATES] {
        let mut y = [0.0; LAW_STATES];
        y[index::X] = pose.x;
        y[index::Y] = pose.y;
        y[index::THETA] = pose.theta;
        y
    }

    fn pose(y: &[f64; LAW_STATES]) -> Pose2 {
        Pose2::new(y[index::X], y[index::Y], y[index::THETA])
    }

    /// The paper's error signals at `(t, y)`, as
    /// [`paper_errors`](crate::paper_errors) forms them.
    fn signals_from(&self, r: &ReferenceSample, y: &[f64; LAW_STATES]) -> Signals {
        let (dx, dy) = (r.pose.x - y[index::X], r.pose.y - y[index::Y]);
        let rho = (dx * dx + dy * dy).sqrt();
        let bearing = if rho > LINE_OF_SIGHT_MIN_DISTANCE {
            atan2(dy, dx)
        } else {
            r.pose.theta
        };
        Signals {
            e_d: rho - self.standoff,
            e_theta: wrap_angle(bearing - y[index::THETA]),
            rho,
            heading: wrap_angle(r.pose.theta - y[index::THETA]),
        }
    }

    /// The error signals at `(t, y)`.
    pub(super) fn signals(&self, t: f64, y: &[f64; LAW_STATES]) -> Signals {
        self.signals_from(&self.reference.sample(t), y)
    }

    /// The signals at the pose `[x, y, theta]`: the law's states are the pose.
    pub(super) fn pose_signals(&self, t: f64, pose: &[f64; LAW_STATES]) -> Signals {
        self.signals(t, pose)
    }
}

impl<C: ControlLaw + ?Sized, R: Reference + ?Sized> OdeSystem<LAW_STATES> for LawSystem<'_, C, R> {
    fn rhs(&self, t: f64, y: &[f64; LAW_STATES], _mode: Mode) -> [f64; LAW_STATES] {
        let r = self.reference.sample(t);
        let command = self.law.law(&Self::pose(y), &r);
        // The wheel limit, evaluated at every stage as in the paper's loop.
        let tw = self.plant.saturate_twist(command);
        let (s, c) = sin_cos(y[index::THETA]);
        let mut d = [0.0; LAW_STATES];
        d[index::X] = tw.v * c;
        d[index::Y] = tw.v * s;
        d[index::THETA] = tw.omega;
        d
    }

    /// The pose, as in the PID loop's system: its size is no precision.
    fn is_absolute(&self, i: usize) -> bool {
        i <= index::THETA
    }

    fn switching(&self, t: f64, y: &[f64; LAW_STATES]) -> Option<f64> {
        let limit = self.plant.max_wheel_speed()?;
        let command = self.law.law(&Self::pose(y), &self.reference.sample(t));
        Some(limit - self.plant.to_wheels(command).max_abs())
    }
}
