//! A [`Duration`] written as its seconds, one `f64` (`0.0125`), rather than
//! serde's `{secs, nanos}`: for `#[serde(with = "ddmr_occupancy_grid::serde_secs")]`
//! on a `Duration` field.
//!
//! Reading rounds to the nearest nanosecond, so a duration written and
//! read back is the same duration while its seconds keep nanosecond
//! resolution in an `f64` (below about 10^6 s, 11 days). Reading rejects
//! a negative, non-finite or out-of-range number, naming it.
//!
//! ```
//! use std::time::Duration;
//! #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
//! struct Timed {
//!     #[serde(with = "ddmr::occupancy_grid::serde_secs")]
//!     wall_time: Duration,
//! }
//! let t = Timed { wall_time: Duration::from_micros(12_500) };
//! let json = serde_json::to_string(&t).unwrap();
//! assert_eq!(json, r#"{"wall_time":0.0125}"#);
//! assert_eq!(serde_json::from_str::<Timed>(&json).unwrap(), t);
//! assert!(serde_json::from_str::<Timed>(r#"{"wall_time":-1.0}"#).is_err());
//! ```

use std::time::Duration;

use serde::{Deserialize, Deserializer, Serializer};

/// Writes `d` as its seconds, [`Duration::as_secs_f64`].
///
/// # Errors
/// The serializer's.
pub fn serialize<S: Serializer>(d: &Duration, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_f64(d.as_secs_f64())
}

/// Reads a duration from its seconds, rounded to the nearest nanosecond.
///
/// # Errors
/// The deserializer's, or a custom error naming the number unless it is
/// finite, not negative and below 2^64 seconds.
pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Duration, D::Error> {
    let secs = f64::deserialize(deserializer)?;
    from_secs(secs).ok_or_else(|| {
        serde::de::Error::custom(format_args!(
            "a duration must be a finite, non-negative number of seconds below 2^64, got {secs}"
        ))
    })
}

/// `secs` seconds to the nearest nanosecond, or `None` unless finite, not
/// negative and below 2^64 seconds.
fn from_secs(secs: f64) -> Option<Duration> {
    // 2^64 exactly: every whole number below it fits a u64.
    const LIMIT: f64 = 18_446_744_073_709_551_616.0;
    if !(0.0..LIMIT).contains(&secs) {
        return None;
    }
    let whole = secs.trunc();
    // In [0, 1e9]: the fraction is below 1 and the product rounds to at most 1e9.
    let nanos = ((secs - whole) * 1e9).round();
    // Both in range (checked above): the casts are exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    Duration::from_secs(whole as u64).checked_add(Duration::from_nanos(nanos as u64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_round_trip_to_the_nanosecond() {
        let cases = [
            Duration::ZERO,
            Duration::from_nanos(1),
            Duration::from_nanos(999_999_999),
            Duration::new(1, 1),
            Duration::new(86_400 * 11, 123_456_789),
            Duration::from_micros(12_500),
        ];
        for d in cases {
            assert_eq!(from_secs(d.as_secs_f64()), Some(d), "{d:?}");
        }
        // A state-by-state sweep of awkward fractions.
        for n in (0..2_000_000_u64).step_by(7919) {
            let d = Duration::new(n % 5000, u32::try_from(n * 499 % 1_000_000_000).unwrap());
            assert_eq!(from_secs(d.as_secs_f64()), Some(d), "{d:?}");
        }
        assert_eq!(from_secs(0.9999999999), Some(Duration::from_secs(1)));
    }

    #[test]
    fn bad_seconds_are_rejected() {
        for s in [-1e-9, -1.0, f64::NAN, f64::INFINITY, 1.9e19] {
            assert_eq!(from_secs(s), None, "{s}");
        }
        assert!(from_secs(1.8e19).is_some());
    }
}
