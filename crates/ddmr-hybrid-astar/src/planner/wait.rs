//! The wait primitive's settings as the search uses them.
//!
//! With [`wait_step`](crate::HybridAStarConfig::wait_step) set, a state
//! carries the number `k` of waits on its way from the start, and its time
//! is `start time + s / nominal speed + k * wait step` instead of the arc
//! length over the speed alone. The state's bin key gains `k` as a layer:
//! (position bin, heading bin, `k`). Within one layer a bin keeps its
//! cheapest state, as without waits (the cheapest of two states with as
//! many waits drove the shortest way, so it is the earlier one: the
//! time-aware Hybrid A*'s usual approximation that earlier is better);
//! across layers nothing is pruned, so a later arrival at a bin (by
//! waiting) is never dropped for an earlier one whose way on may be
//! blocked, and a wait's successor (same pose, one layer up) is never
//! dropped as a duplicate of the state it waited at. The layers are
//! bounded by [`max_wait`](crate::HybridAStarConfig::max_wait).
//!
//! A wait is offered only at a state some of whose primitives (or its
//! analytic shot) were clear of the static map but hit a moving obstacle:
//! elsewhere waiting cannot open a way that driving does not. It is kept
//! when the robot at the pose stays clear of every moving obstacle over
//! the whole wait (`Checker::wait_free`). A wait of `w` seconds costs
//! `w * nominal speed * forward cost`, what driving forward for as long
//! costs, so `g` is (for unpenalised forward driving) the arrival time
//! times the speed, and the heuristic, which ignores waiting, stays a
//! lower bound.

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{PlanError, PlanRequest};

use crate::config::HybridAStarConfig;

/// The most waits one plan may chain (the layer index is a `u16`).
const MAX_WAITS: f64 = 65_535.0;

/// The wait primitive, when waiting is on.
#[derive(Debug, Clone, Copy)]
pub(super) struct Waits {
    /// Duration of one wait, seconds.
    pub(super) step: f64,
    /// The most waits along one plan.
    pub(super) max: u16,
    /// The cost of one wait.
    pub(super) cost: f64,
    /// Layers per bin: `max + 1`.
    pub(super) layers: u64,
}

impl Waits {
    /// The wait primitive of `config` for `request`, `None` when waiting is
    /// off (no step, a zero cap, a cap below one step, or a static world).
    ///
    /// # Errors
    /// `PlanError::InvalidParameter` naming `max_wait` when it allows more
    /// than 65535 waits.
    pub(super) fn new(config: &HybridAStarConfig, request: &PlanRequest<'_>) -> Result<Option<Self>, PlanError> {
        let Some(step) = config.wait_step.filter(|&s| s > 0.0) else {
            return Ok(None);
        };
        let count = (config.max_wait / step).floor();
        if count > MAX_WAITS {
            return Err(ParamError::new(
                "max_wait",
                config.max_wait,
                Expected::AtMost { max: MAX_WAITS * step },
                "at most 65535 waits of wait_step may be chained; lower max_wait or raise wait_step",
            )
            .into());
        }
        if count < 1.0 || request.world.obstacles().is_empty() {
            return Ok(None);
        }
        // 1 <= count <= 65535: the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let max = count as u16;
        Ok(Some(Self {
            step,
            max,
            cost: step * request.nominal_speed * config.forward_cost,
            layers: u64::from(max) + 1,
        }))
    }
}
