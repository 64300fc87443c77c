//! Kanayama et al.'s feedforward tracker (1990).

use ddmr_kinematics::{DiffDrive, Pose2, Twist};

use super::{ControlLaw, Controller, cap};
use crate::error::non_negative;
use crate::{ControlError, ReferenceSample};

/// Gains of Kanayama's tracking law: `kx` (1/s), `ky` (1/m²), `ktheta` (1/m).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KanayamaGains {
    /// Gain on the along-track error, 1/s.
    pub kx: f64,
    /// Gain on the cross-track error, 1/m².
    pub ky: f64,
    /// Gain on the heading error, 1/m.
    pub ktheta: f64,
}

impl Default for KanayamaGains {
    /// `kx = 2`, `ky = 25`, `ktheta = 10 = 2 sqrt(ky)`: the linearised
    /// cross-track error is critically damped with natural frequency
    /// `5 v_r` rad/s (Kanayama et al. 1990, section IV).
    fn default() -> Self {
        Self {
            kx: 2.0,
            ky: 25.0,
            ktheta: 10.0,
        }
    }
}

impl KanayamaGains {
    /// Gains from their three values.
    #[must_use]
    pub const fn new(kx: f64, ky: f64, ktheta: f64) -> Self {
        Self { kx, ky, ktheta }
    }
}

impl From<[f64; 3]> for KanayamaGains {
    /// `[kx, ky, ktheta]`.
    fn from([kx, ky, ktheta]: [f64; 3]) -> Self {
        Self { kx, ky, ktheta }
    }
}

impl From<KanayamaGains> for [f64; 3] {
    fn from(g: KanayamaGains) -> Self {
        [g.kx, g.ky, g.ktheta]
    }
}

/// Kanayama, Kimura, Miyazaki and Noguchi (1990), "A stable tracking control
/// method for an autonomous mobile robot": feedforward of the reference's
/// twist `(v_r, omega_r)` plus feedback on the pose error in the robot frame
/// `(e_x, e_y, e_theta)` ([`Pose2::relative`]):
///
/// `v = v_r cos(e_theta) + kx e_x`,
/// `omega = omega_r + v_r (ky e_y + ktheta sin(e_theta))`,
///
/// then the drive's wheel limit (curvature-preserving). Asymptotically
/// stable for positive gains and a reference with `v_r > 0`; it converges to
/// the reference pose itself, with no stand-off.
///
/// ```
/// use ddmr::pid_control::{Circle, Controller, Kanayama, KanayamaGains, Reference};
/// use ddmr::kinematics::{DiffDrive, Plant, Pose2};
/// # fn main() -> Result<(), ddmr::pid_control::ControlError> {
/// let robot = DiffDrive::default();
/// let mut ctrl = Kanayama::new(KanayamaGains::default())?;
/// let circle = Circle::paper();
/// let mut pose = Pose2::new(1.5, 0.0, 1.0);
/// for k in 0..4000 {
///     let r = circle.sample(k as f64 * 0.01);
///     pose = robot.step(&pose, &ctrl.command(&pose, &r, 0.01), 0.01);
/// }
/// assert!(pose.distance(&circle.sample(40.0).pose) < 0.01);
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kanayama {
    gains: KanayamaGains,
    drive: DiffDrive,
}

impl Kanayama {
    /// The controller with `gains` and no wheel limit.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming
    /// `kx`, `ky` or `ktheta`.
    pub fn new(gains: KanayamaGains) -> Result<Self, ControlError> {
        const HINT: &str = "Kanayama's law is stable for positive gains; pass a value >= 0";
        non_negative("kx", gains.kx, HINT)?;
        non_negative("ky", gains.ky, HINT)?;
        non_negative("ktheta", gains.ktheta, HINT)?;
        Ok(Self {
            gains,
            drive: DiffDrive::default(),
        })
    }

    /// Applies `drive`'s wheel limit (if any) to every command.
    #[must_use]
    pub fn with_drive(mut self, drive: DiffDrive) -> Self {
        self.drive = drive;
        self
    }

    /// The gains.
    #[must_use]
    pub fn gains(&self) -> KanayamaGains {
        self.gains
    }

    /// The drive whose wheel limit saturates the commands.
    #[must_use]
    pub fn drive(&self) -> &DiffDrive {
        &self.drive
    }
}

impl Controller for Kanayama {
    #[inline]
    fn command(&mut self, pose: &Pose2, reference: &ReferenceSample, _dt: f64) -> Twist {
        self.law(pose, reference)
    }
}

impl ControlLaw for Kanayama {
    #[inline]
    fn law(&self, pose: &Pose2, reference: &ReferenceSample) -> Twist {
        let e = pose.relative(&reference.pose);
        let KanayamaGains { kx, ky, ktheta } = self.gains;
        let (s, c) = libm::sincos(e.theta);
        let v = reference.v * c + kx * e.x;
        let omega = reference.omega + reference.v * (ky * e.y + ktheta * s);
        self.drive.saturate_twist(Twist::new(cap(v), cap(omega)))
    }
}
