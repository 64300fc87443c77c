//! The motion primitives: arcs of one length at a few curvatures, forward
//! and (Reeds-Shepp model) in reverse, and the length and position bin
//! derived from the map's resolution.

use core::f64::consts::{PI, SQRT_2, TAU};

use ddmr_kinematics::Direction;
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::PlanError;

use crate::config::{HybridAStarConfig, MotionModel};
use crate::curve::SegmentKind;

/// Chord of an arc of length `l` and radius `r`.
pub(super) fn chord(l: f64, r: f64) -> f64 {
    2.0 * r * libm::sin((0.5 * l / r).min(FRAC_PI_2_MAX))
}

/// Half-angles beyond a quarter turn make the chord shrink again; the
/// primitives never turn by more than a quarter circle.
pub(super) const FRAC_PI_2_MAX: f64 = core::f64::consts::FRAC_PI_2;

pub(super) fn primitive_length(config: &HybridAStarConfig, resolution: f64) -> Result<f64, PlanError> {
    let r = config.turning_radius;
    let min_chord = SQRT_2 * resolution;
    let quarter = 0.5 * PI * r;
    if let Some(l) = config.primitive_length {
        if l > quarter * (1.0 + 1e-12) {
            return Err(ParamError::new(
                "primitive_length",
                l,
                Expected::AtMost { max: quarter },
                "it is longer than a quarter circle of the turning radius (pi R / 2); shorten it or raise R",
            )
            .into());
        }
        if sharpest_chord(config, l) < min_chord * (1.0 - 1e-12) {
            return Err(ParamError::new(
                "primitive_length",
                l,
                Expected::AtLeast { min: min_chord },
                "it is too short to leave a cell: the sharpest primitive's chord must be at least a cell diagonal (sqrt(2) x resolution)",
            )
            .into());
        }
        return Ok(l);
    }
    // A sixth of a circle (30 degrees of turn) rounded to whole heading
    // bins, lengthened by whole bins until its chord spans a cell diagonal.
    #[allow(clippy::cast_precision_loss)]
    let bin = TAU / config.heading_bins as f64;
    if bin > FRAC_PI_2_MAX * (1.0 + 1e-12) {
        // Even one heading bin of turn at full lock is more than a quarter
        // circle, whatever the radius: the bins, not the radius, are at fault.
        #[allow(clippy::cast_precision_loss)]
        return Err(ParamError::new(
            "heading_bins",
            config.heading_bins as f64,
            Expected::AtLeast { min: 4.0 },
            "a heading bin wider than a quarter turn leaves no default primitive; use at least 4 heading bins (72 is usual) or set primitive_length",
        )
        .into());
    }
    let mut k = (DEFAULT_TURN / bin).round().max(1.0);
    loop {
        let l = r * bin * k;
        if l > quarter * (1.0 + 1e-12) {
            return Err(ParamError::new(
                "turning_radius",
                r,
                Expected::AtLeast { min: min_chord },
                "it is too small for the map's cells: no arc up to a quarter circle leaves a cell; raise R or use a finer map",
            )
            .into());
        }
        if sharpest_chord(config, l) >= min_chord {
            return Ok(l);
        }
        k += 1.0;
    }
}

/// The most poses one primitive is split into (bounds the work per expansion).
pub(super) const MAX_STEPS_PER_PRIMITIVE: f64 = 10_000.0;

/// Heading change of the default primitive at full lock, radians (30 degrees).
pub(super) const DEFAULT_TURN: f64 = PI / 6.0;

/// The chord of the sharpest primitive of length `length`.
pub(super) fn sharpest_chord(config: &HybridAStarConfig, length: f64) -> f64 {
    if config.curvatures > 1 {
        chord(length, config.turning_radius)
    } else {
        length
    }
}

/// The finest position bin, as a fraction of a map cell: the bin index
/// `(row * bins_across + column) * heading_bins + heading` of a grid of at
/// most [`ddmr_occupancy_grid::MAX_CELLS`] cells then stays below `2^62`.
pub(super) const MIN_BIN_PER_CELL: f64 = 1.0 / 256.0;

/// The side of a position bin: the set one, or the largest bin every
/// primitive leaves (its chord spans the bin's diagonal), but at least a cell.
pub(super) fn position_bin(config: &HybridAStarConfig, length: f64, resolution: f64) -> Result<f64, PlanError> {
    let largest = sharpest_chord(config, length) / SQRT_2;
    match config.position_bin_size {
        Some(b) if b > largest * (1.0 + 1e-9) => Err(ParamError::new(
            "position_bin_size",
            b,
            Expected::AtMost { max: largest },
            "it is too large: the sharpest primitive's chord must span a bin diagonal; use a smaller bin or longer primitives",
        )
        .into()),
        Some(b) if b < resolution * MIN_BIN_PER_CELL => Err(too_small_bin(b, resolution)),
        Some(b) => Ok(b),
        None => Ok(largest.max(resolution)),
    }
}

/// The error for a position bin too fine for the bin index.
fn too_small_bin(bin: f64, resolution: f64) -> PlanError {
    ParamError::new(
        "position_bin_size",
        bin,
        Expected::AtLeast {
            min: resolution * MIN_BIN_PER_CELL,
        },
        "it is too small: the (position, heading) bin index would overflow; use a bin of at least 1/256 of a map cell (about the primitive's chord is usual)",
    )
    .into()
}

/// Position bins per row of a `width` x `height` cell map of `resolution`
/// metres per cell with bins of side `bin`, checking that every bin index
/// (`(row * bins_across + column) * heading_bins + heading`), times the
/// `layers` of waits, fits in a `u64`.
///
/// # Errors
/// `PlanError::Param` naming `position_bin_size` when it does not.
pub(super) fn bins_across(
    config: &HybridAStarConfig,
    bin: f64,
    width: usize,
    height: usize,
    resolution: f64,
    layers: u64,
) -> Result<u64, PlanError> {
    // Bins per axis, plus one for a pose on the far edge.
    #[allow(clippy::cast_precision_loss)]
    let per_axis = |cells: usize| -> Option<u64> {
        let n = (cells as f64 * resolution / bin).ceil();
        // Finite, non-negative and below 2^53: the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        (0.0..9_007_199_254_740_992.0).contains(&n).then(|| n as u64 + 1)
    };
    let across = per_axis(width);
    let keys = across
        .zip(per_axis(height))
        .and_then(|(a, d)| a.checked_mul(d))
        .and_then(|k| k.checked_mul(u64::try_from(config.heading_bins).ok()?));
    match (across, keys) {
        (Some(a), Some(k)) if k.checked_mul(layers).is_some() => Ok(a),
        (Some(_), Some(k)) => {
            // The most waits whose layers still fit, as a total wait.
            #[allow(clippy::cast_precision_loss)]
            let max = ((u64::MAX / k).saturating_sub(1)) as f64 * config.wait_step.unwrap_or(0.0);
            Err(ParamError::new(
                "max_wait",
                config.max_wait,
                Expected::AtMost { max },
                "the (position, heading, waits) bin index would overflow; lower max_wait, raise wait_step or use coarser bins",
            )
            .into())
        }
        _ => Err(too_small_bin(bin, resolution)),
    }
}

/// One motion primitive: steering, direction and curvature.
#[derive(Debug, Clone, Copy)]
pub(super) struct Primitive {
    pub(super) kind: SegmentKind,
    pub(super) direction: Direction,
    /// Radius of the arc (unused for straight).
    pub(super) radius: f64,
    /// Signed curvature of the path (1/m), positive to the left.
    pub(super) curvature: f64,
    /// Cost per metre, before the change and switch penalties.
    pub(super) cost_per_metre: f64,
}

pub(super) fn primitives(config: &HybridAStarConfig) -> Vec<Primitive> {
    let kmax = config.max_curvature();
    let n = config.curvatures;
    let directions: &[Direction] = match config.motion_model {
        MotionModel::ReedsShepp => &[Direction::Forward, Direction::Reverse],
        MotionModel::Dubins => &[Direction::Forward],
    };
    let mut out = Vec::with_capacity(n * directions.len());
    for &direction in directions {
        let per_metre = match direction {
            Direction::Forward => config.forward_cost,
            Direction::Reverse => config.reverse_cost,
        };
        for i in 0..n {
            #[allow(clippy::cast_precision_loss)]
            let k = if n == 1 {
                0.0
            } else {
                kmax * (2.0 * i as f64 / (n - 1) as f64 - 1.0)
            };
            let k = if k.abs() < 1e-12 * kmax { 0.0 } else { k };
            let kind = if k > 0.0 {
                SegmentKind::Left
            } else if k < 0.0 {
                SegmentKind::Right
            } else {
                SegmentKind::Straight
            };
            out.push(Primitive {
                kind,
                direction,
                radius: if k == 0.0 { config.turning_radius } else { 1.0 / k.abs() },
                curvature: k,
                cost_per_metre: per_metre * (1.0 + config.steering_penalty * k.abs() / kmax),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn default_primitive_turns_thirty_degrees() {
        let planner = crate::HybridAStar::default();
        let l = planner.primitive_length_for(0.1).expect("valid");
        assert_abs_diff_eq!(l, 2.0 * PI / 6.0, epsilon = 1e-12);
        // The bin is the largest square the sharpest primitive leaves.
        let bin = planner.position_bin_for(0.1).expect("valid");
        assert_abs_diff_eq!(bin, 2.0 * 2.0 * libm::sin(PI / 12.0) / SQRT_2, epsilon = 1e-12);
        // On a coarse map the primitive grows by whole bins until it leaves a cell.
        let coarse = planner.primitive_length_for(1.0).expect("valid");
        assert!(chord(coarse, 2.0) >= SQRT_2);
        let bins = coarse / (2.0 * TAU / 72.0);
        assert_abs_diff_eq!(bins, bins.round(), epsilon = 1e-9);
    }
}
