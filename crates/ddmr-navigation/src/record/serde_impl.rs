//! The record's serde helpers: errors as messages, samples as arrays.

use ddmr_kinematics::{Pose2, Twist};
use ddmr_occupancy_grid::PlanError;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::TrajectorySample;

/// Writes a value as its `Display` message (a planning error in a
/// serialised [`Outcome::NoPath`](super::Outcome::NoPath)).
pub(super) fn serialize_display<T: std::fmt::Display, S: Serializer>(
    value: &T,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.collect_str(value)
}

/// `true`: the default of a collision's `moving` flag in a record written
/// without it.
pub(super) fn yes() -> bool {
    true
}

/// Reads a planning error written as its message.
pub(super) fn recorded<'de, D: Deserializer<'de>>(deserializer: D) -> Result<PlanError, D::Error> {
    Ok(PlanError::Recorded {
        message: String::deserialize(deserializer)?,
    })
}

/// Reads a clearance: a number, or `null` for an infinite one (JSON has
/// no infinity, so serde_json writes one as `null`; a clearance is never
/// NaN).
pub(super) fn clearance<'de, D: Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::INFINITY))
}

/// A clearance in a sample row, read as [`clearance`] reads one.
#[derive(Serialize, Deserialize)]
#[serde(transparent)]
pub(super) struct Clearance(#[serde(deserialize_with = "clearance")] f64);

/// A [`TrajectorySample`] as written: `[t, x, y, theta, v, omega, clearance]`.
pub(super) type SampleRow = (f64, f64, f64, f64, f64, f64, Clearance);

impl From<TrajectorySample> for SampleRow {
    fn from(s: TrajectorySample) -> Self {
        (
            s.t,
            s.pose.x,
            s.pose.y,
            s.pose.theta,
            s.twist.v,
            s.twist.omega,
            Clearance(s.clearance),
        )
    }
}

impl From<SampleRow> for TrajectorySample {
    fn from((t, x, y, theta, v, omega, Clearance(clearance)): SampleRow) -> Self {
        // The fields as written, bit for bit (no re-wrapping of the heading).
        Self {
            t,
            pose: Pose2 { x, y, theta },
            twist: Twist { v, omega },
            clearance,
        }
    }
}
