//! The followers as registry entries ([`FOLLOWERS`]): one line makes a
//! follower appear in the experiments, the examples and Python.

use ddmr_kinematics::DiffDrive;

use crate::error::NavError;
use crate::follower::{Follower, PurePursuit, ReferenceFollower};
use crate::mppi::{Mppi, MppiConfig};

/// Builds a follower for a robot.
pub type BuildFollower = fn(&DiffDrive) -> Result<Box<dyn Follower + Send>, NavError>;

/// A follower as the experiments and bindings see it: a stable id, a label
/// for tables, and how to build it for a drive.
#[derive(Debug, Clone, Copy)]
pub struct FollowerEntry {
    /// Stable identifier (used on command lines and in results).
    pub id: &'static str,
    /// Label for tables and figures.
    pub label: &'static str,
    /// Builds the follower with its defaults for `drive`.
    pub build: BuildFollower,
}

/// The paper's PID tracker chasing the plan's timed reference
/// ([`ReferenceFollower::paper`]).
pub const PID: FollowerEntry = FollowerEntry {
    id: "pid",
    label: "PID tracker",
    build: |drive| Ok(Box::new(ReferenceFollower::paper(*drive)?)),
};

/// Pure pursuit with its default look-ahead ([`PurePursuit::DEFAULT_LOOKAHEAD`]).
pub const PURE_PURSUIT: FollowerEntry = FollowerEntry {
    id: "pure_pursuit",
    label: "pure pursuit",
    build: |drive| Ok(Box::new(PurePursuit::new(PurePursuit::DEFAULT_LOOKAHEAD, *drive)?)),
};

/// MPPI ([`Mppi`]) with Nav2's defaults ([`MppiConfig::default`]: 1000
/// rollouts of 56 steps of 0.05 s, every 0.05 s) except its top speed and
/// speed noise: [`MPPI_SPEED_FRACTION`] of the drive's top speed (wheel
/// radius times wheel-speed limit; Nav2's 0.5 m/s without a limit), so it
/// drives as fast as the navigator's plans assume, and the speed noise
/// scaled by the same factor (Nav2's 0.2 m/s is 0.4 of its 0.5 m/s), so
/// the samples explore the same share of the speed range.
pub const MPPI: FollowerEntry = FollowerEntry {
    id: "mppi",
    label: "MPPI",
    build: |drive| Ok(Box::new(Mppi::new(mppi_config(drive)?, *drive)?)),
};

/// Share of the drive's top speed the registered MPPI may drive at.
pub const MPPI_SPEED_FRACTION: f64 = 0.9;

/// The configuration of the registered MPPI for `drive` (see [`MPPI`]).
///
/// # Errors
/// [`NavError::Param`] for a drive whose top speed is not positive and finite.
///
/// ```
/// use ddmr::kinematics::DiffDrive;
/// use ddmr::navigation::{MppiConfig, mppi_config};
///
/// let drive = DiffDrive::default().with_max_wheel_speed(60.0)?;
/// let config = mppi_config(&drive)?;
/// let nav2 = MppiConfig::default();
/// // The speed noise keeps Nav2's share of the top speed.
/// let share = |c: &MppiConfig| c.vx_std() / c.vx_max();
/// assert!((share(&config) - share(&nav2)).abs() < 1e-12);
/// assert!(config.vx_max() > nav2.vx_max());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn mppi_config(drive: &DiffDrive) -> Result<MppiConfig, NavError> {
    let config = MppiConfig::default();
    match drive.max_wheel_speed() {
        Some(limit) => {
            let vx_max = MPPI_SPEED_FRACTION * limit * drive.wheel_radius();
            let scale = vx_max / config.vx_max();
            config.with_vx_max(vx_max)?.with_vx_std(config.vx_std() * scale)
        }
        None => Ok(config),
    }
}

/// Every follower of this crate.
pub const FOLLOWERS: &[FollowerEntry] = &[PID, PURE_PURSUIT, MPPI];

/// The follower registered as `id` (case-sensitive), if any.
pub fn find_follower(id: &str) -> Option<&'static FollowerEntry> {
    FOLLOWERS.iter().find(|e| e.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_and_every_entry_builds_its_follower() {
        let drive = DiffDrive::default();
        for (i, e) in FOLLOWERS.iter().enumerate() {
            assert!(FOLLOWERS[..i].iter().all(|o| o.id != e.id), "{}", e.id);
            let f = (e.build)(&drive).unwrap();
            assert_eq!(find_follower(e.id).map(|x| x.id), Some(e.id));
            // The built follower names itself as its kind does.
            assert!(!f.name().is_empty());
        }
        assert!(find_follower("nope").is_none());
    }
}
