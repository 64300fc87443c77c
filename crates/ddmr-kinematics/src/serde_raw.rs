//! Unvalidated mirrors of the validated types, for `serde(try_from)`:
//! deserialising fills one of these and then runs the type's constructor.

use crate::{DiffDrive, Direction, Integrator, KinematicsError, Path, Pose2};

/// The fields of a [`Path`] as they appear in serialised data.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PathRaw {
    poses: Vec<Pose2>,
    directions: Vec<Direction>,
    times: Vec<f64>,
}

impl TryFrom<PathRaw> for Path {
    type Error = KinematicsError;

    fn try_from(raw: PathRaw) -> Result<Self, Self::Error> {
        Path::new(raw.poses, raw.directions, raw.times)
    }
}

/// The fields of a [`DiffDrive`] as they appear in serialised data.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DiffDriveRaw {
    wheel_radius: f64,
    track_width: f64,
    #[serde(default)]
    max_wheel_speed: Option<f64>,
    #[serde(default)]
    integrator: Integrator,
}

impl TryFrom<DiffDriveRaw> for DiffDrive {
    type Error = KinematicsError;

    fn try_from(raw: DiffDriveRaw) -> Result<Self, Self::Error> {
        let robot = DiffDrive::new(raw.wheel_radius, raw.track_width)?.with_integrator(raw.integrator);
        match raw.max_wheel_speed {
            Some(limit) => robot.with_max_wheel_speed(limit),
            None => Ok(robot),
        }
    }
}
