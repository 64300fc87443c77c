//! The limits every fixed-step run obeys: a clock that resolves its step
//! and a memory cap on what is recorded.

use ddmr_kinematics::validate::{Expected, ParamError};

/// The relative resolution a time step must keep everywhere in a run.
///
/// The rule: every time `t` of a run with step `dt` satisfies
/// `|t| * f64::EPSILON <= STEP_RESOLUTION * dt`, i.e. `|t|` is at most
/// [`max_resolved_time`]`(dt)` (about `4.5e9 * dt`: 4.5e7 s at the default
/// 0.01 s). The spacing of `f64` values near `t` is at most
/// `|t| * f64::EPSILON`, so `t + dt` then differs from `t` and carries `dt`
/// to about six significant digits; beyond it the clock would stall
/// (`t + dt == t` from about 1e15 s at `dt = 0.01`) or step unevenly.
pub const STEP_RESOLUTION: f64 = 1e-6;

/// The most samples one run may hold in memory: a [`Trace`](crate::Trace)
/// (136 bytes a sample, so at most 13.6 GB) or the sampled reference of a
/// [`TrackingCost`](crate::TrackingCost) or
/// [`KanayamaCost`](crate::KanayamaCost) (56 bytes a sample, at most
/// 5.6 GB). A longer run is [`ControlError::TooManySamples`](crate::ControlError::TooManySamples).
pub const MAX_TRACE_SAMPLES: usize = 100_000_000;

/// Samples reserved up front by a run; longer runs grow as they record, so
/// a cap that another limit makes unreachable never reserves memory.
pub(crate) const INITIAL_RESERVE: usize = 1 << 16;

/// The largest `|t|` at which a step `dt` is resolved
/// ([`STEP_RESOLUTION`]): `dt * STEP_RESOLUTION / f64::EPSILON`.
#[must_use]
pub fn max_resolved_time(dt: f64) -> f64 {
    dt * STEP_RESOLUTION / f64::EPSILON
}

const START_HINT: &str = "with this step the run's times must stay within +-dt * 1e-6 / f64::EPSILON (about 4.5e9 dt) so that t + dt advances; start nearer t = 0 or use a larger step";
const LENGTH_HINT: &str = "with this step the run's end must stay below dt * 1e-6 / f64::EPSILON (about 4.5e9 dt) so that t + dt advances; shorten it, start earlier or use a larger step";

/// Checks that a run of step `dt` over `[start, start + length]` resolves
/// its step at every time ([`STEP_RESOLUTION`]).
///
/// `start` and `length` are validated finite (and `length` not negative,
/// `dt` positive) by the caller; a non-finite end is rejected here.
///
/// # Errors
/// A [`ParamError`] naming `start_name` (with [`Expected::InRange`]
/// `±`[`max_resolved_time`]) when the start is out of range, else naming
/// `length_name` (with [`Expected::AtMost`] the longest resolved length)
/// when the end is.
pub fn check_time_interval(
    start_name: &'static str,
    start: f64,
    length_name: &'static str,
    length: f64,
    dt: f64,
) -> Result<(), ParamError> {
    let bound = max_resolved_time(dt);
    // A NaN start is rejected too (`is_nan`), though callers pass finite ones.
    if start.is_nan() || start.abs() > bound {
        return Err(ParamError::new(
            start_name,
            start,
            Expected::InRange {
                low: -bound,
                high: bound,
            },
            START_HINT,
        ));
    }
    let end = start + length;
    if !(end.is_finite() && end.abs() <= bound) {
        return Err(ParamError::new(
            length_name,
            length,
            Expected::AtMost { max: bound - start },
            LENGTH_HINT,
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_keeps_the_step_resolved() {
        for dt in [1e-300, 1e-9, 0.01, 1.0, 1e10] {
            let t = max_resolved_time(dt);
            assert!(t + dt > t, "{dt}");
            // The float spacing at the bound is within a millionth of dt.
            let ulp = f64::from_bits(t.to_bits() + 1) - t;
            assert!(ulp <= dt * STEP_RESOLUTION, "{dt}: {ulp}");
            assert!(check_time_interval("s", t, "l", 0.0, dt).is_ok());
            assert!(check_time_interval("s", -t, "l", t, dt).is_ok());
        }
    }

    #[test]
    fn out_of_range_names_the_value() {
        let e = check_time_interval("start_time", 1e300, "duration", 1.0, 0.01).unwrap_err();
        assert_eq!((e.name, e.value), ("start_time", 1e300));
        let e = check_time_interval("start_time", f64::NAN, "duration", 1.0, 0.01).unwrap_err();
        assert_eq!(e.name, "start_time");
        let e = check_time_interval("start_time", 0.0, "duration", 1e8, 0.01).unwrap_err();
        assert_eq!((e.name, e.value), ("duration", 1e8));
        assert!(e.to_string().contains("at most"), "{e}");
        // An end that overflows is out of range even for a huge step.
        let e = check_time_interval("start_time", 1e308, "duration", 1e308, f64::MAX).unwrap_err();
        assert_eq!(e.name, "duration");
    }
}
