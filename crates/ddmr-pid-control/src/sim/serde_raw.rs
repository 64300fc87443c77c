//! Unvalidated mirror of [`SimConfig`] for `serde(try_from)`: deserialising
//! starts from `Default` (fields may be left out) and runs every `with_*`
//! setter, so a value a setter rejects is rejected with its message.

use ddmr_kinematics::{DiffDrive, Pose2};

use crate::ControlError;
use crate::sim::SimConfig;

/// The serialised fields of a [`SimConfig`].
#[derive(serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct SimConfigRaw {
    dt: f64,
    duration: Option<f64>,
    start_time: Option<f64>,
    initial: Pose2,
    standoff: Option<f64>,
    wheel_model: Option<DiffDrive>,
    divergence_distance: f64,
}

impl Default for SimConfigRaw {
    fn default() -> Self {
        let c = SimConfig::default();
        Self {
            dt: c.dt,
            duration: c.duration,
            start_time: c.start_time,
            initial: c.initial,
            standoff: c.standoff,
            wheel_model: c.wheel_model,
            divergence_distance: c.divergence_distance,
        }
    }
}

impl TryFrom<SimConfigRaw> for SimConfig {
    type Error = ControlError;

    fn try_from(r: SimConfigRaw) -> Result<Self, Self::Error> {
        let mut config = SimConfig::default()
            .with_dt(r.dt)?
            .with_initial_pose(r.initial)?
            .with_divergence_distance(r.divergence_distance)?;
        if let Some(standoff) = r.standoff {
            config = config.with_standoff(standoff)?;
        }
        if let Some(drive) = r.wheel_model {
            config = config.with_wheel_model(drive);
        }
        if let Some(duration) = r.duration {
            config = config.with_duration(duration)?;
        }
        if let Some(start_time) = r.start_time {
            config = config.with_start_time(start_time)?;
        }
        Ok(config)
    }
}
