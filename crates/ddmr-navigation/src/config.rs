//! The navigator's settings: time step, speed, replanning triggers,
//! margins, prediction model and planner limits.

use ddmr_occupancy_grid::PlanLimits;
use ddmr_params::validate;

use crate::error::{NavError, non_negative, positive};

mod prediction;

pub use prediction::Prediction;

ddmr_params::settings! {
    /// The navigator's settings. `Default` gives the values documented on each
    /// builder (and in `docs/paper-reproduction.md`).
    ///
    /// Every builder that takes a number validates it and returns
    /// `Result<Self, NavError>`; the error names the field.
    ///
    /// Declared with [`ddmr_params::settings!`] ([`SETTINGS`](Self::SETTINGS)
    /// lists the settings). With the `serde` feature it serialises as a flat
    /// record of its fields; deserialising starts from `Default` (fields may be
    /// left out) and runs every `with_*` setter.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct NavConfig {
        type Error = NavError;
        type Mirror = NavConfigRaw;

        /// Fixed simulation step in seconds (default 0.01 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a step
        /// that is not positive and finite.
        dt: f64 = NavConfig::DEFAULT_DT => {
            get "The simulation step, seconds.";
            set with_dt valid positive("the simulation step must be greater than zero (seconds), e.g. 0.01");
        }
        /// Speed along the planned path in m/s (default 1 m/s). The planner
        /// times its path at this speed (`PlanRequest::nominal_speed`) and the
        /// default follower's reference moves at it.
        ///
        /// # Errors
        /// [`NavError::Param`] for a speed
        /// that is not positive and finite.
        nominal_speed: f64 = NavConfig::DEFAULT_NOMINAL_SPEED => {
            get "The nominal speed, m/s.";
            set with_nominal_speed valid positive("the nominal speed must be greater than zero (m/s), e.g. 1.0");
        }
        /// Limit on simulated time in seconds after the start (default 600 s);
        /// the run ends as timed out when it is reached.
        ///
        /// # Errors
        /// [`NavError::Param`] for a limit
        /// that is not positive and finite.
        time_limit: f64 = NavConfig::DEFAULT_TIME_LIMIT => {
            get "The limit on simulated time, seconds.";
            set with_time_limit valid positive("the time limit must be greater than zero (simulated seconds)");
        }
        /// Simulated time at the start, seconds (default 0; the world's motions
        /// start at t = 0). The navigator also requires the clock to resolve its
        /// steps from here to the end of the run (see
        /// [`Navigator::with_parts`](crate::Navigator::with_parts)).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite time.
        start_time: f64 = 0.0 => {
            get "The start time, seconds.";
            set with_start_time valid non_negative("the start time must be zero or positive (seconds); the world's motions start at t = 0");
        }
        /// Switches replanning on or off (default on). Off, the robot follows
        /// its first plan to the end whatever happens.
        replanning: bool = true => {
            get "Whether replanning is on.";
            set with_replanning(on);
        }
        /// Period of unconditional replanning in seconds, `None` for none
        /// (default 10 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// period that is not positive and finite.
        replan_period: Option<f64> = Some(NavConfig::DEFAULT_REPLAN_PERIOD) => {
            get "The period of unconditional replanning, seconds.";
            set with_replan_period valid optional validate::positive("the replanning period must be greater than zero (seconds), or None for no periodic replanning");
        }
        /// How far ahead in time the remaining path is checked against the
        /// predicted obstacles, seconds (default 5 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// horizon that is not positive and finite.
        horizon: f64 = NavConfig::DEFAULT_HORIZON => {
            get "The look-ahead horizon, seconds.";
            set with_horizon valid positive("the look-ahead horizon must be greater than zero (seconds), e.g. 5");
        }
        /// How often the replanning triggers are evaluated, seconds (default
        /// 0.1 s; rounded to a whole number of steps, at least one).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// period that is not positive and finite.
        monitor_period: f64 = NavConfig::DEFAULT_MONITOR_PERIOD => {
            get "The period of the replanning checks, seconds.";
            set with_monitor_period valid positive("the monitoring period must be greater than zero (seconds), e.g. 0.1");
        }
        /// Shortest simulated time between two plans, seconds (default 0.5 s):
        /// no trigger fires sooner after the last plan, which bounds the
        /// planning effort when the world keeps invalidating plans.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite interval.
        min_replan_interval: f64 = NavConfig::DEFAULT_MIN_REPLAN_INTERVAL => {
            get "The shortest time between two plans, seconds.";
            set with_min_replan_interval valid non_negative("the minimum replanning interval must be zero or positive (seconds)");
        }
        /// How much sooner a periodic replan must arrive to replace a plan
        /// that is still valid, seconds; `None` (default) always replaces
        /// it. Valid: no predicted collision on the rest of the plan, its
        /// end still at the (predicted) goal, not past its end. A new plan
        /// replaces a valid one only when it arrives at least this much
        /// earlier than the robot would on the current one
        /// ([`TrackedPath::arrival_time`](crate::TrackedPath::arrival_time)),
        /// so that two plans of about the same arrival (sampling planners'
        /// random ones, a lattice planner's equal-cost ties) do not swap
        /// at every period. A plan that is kept is not recorded.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite gain.
        replan_improvement: Option<f64> = None => {
            get "How much sooner a periodic replan must arrive to replace a valid plan, seconds.";
            set with_replan_improvement valid optional validate::non_negative("the replan improvement must be zero or positive (seconds), e.g. 1, or None to always replace");
        }
        /// Distance in metres between the (predicted) goal and the end of the
        /// current plan beyond which the navigator replans; `None` (default)
        /// uses the goal's own tolerance.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// tolerance that is not positive and finite.
        goal_moved_tolerance: Option<f64> = None => {
            get "The goal-moved tolerance, metres (`None`: the goal's own).";
            set with_goal_moved_tolerance valid optional validate::positive("the goal-moved tolerance must be greater than zero (metres), or None for the goal's tolerance");
        }
        /// Extra clearance in metres added to the robot when planning (default
        /// 0.3 m; a disc's radius grows by it, a polygon footprint is padded by
        /// it on every side, [`World::with_padding`](ddmr_occupancy_grid::World::with_padding)),
        /// so that tracking errors do not turn a grazing plan
        /// into a collision. Collisions are always checked with the true
        /// radius; the predicted-collision check uses the plan's radius minus
        /// half the margin.
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// negative or non-finite margin.
        safety_margin: f64 = NavConfig::DEFAULT_SAFETY_MARGIN => {
            get "The planning safety margin, metres.";
            set with_safety_margin valid non_negative("the safety margin must be zero or positive (metres), e.g. 0.3");
        }
        /// Spacing in metres of the states checked along the remaining path by
        /// the predicted-collision trigger (default 0.1 m).
        ///
        /// # Errors
        /// [`NavError::Param`] for a
        /// spacing that is not positive and finite.
        check_spacing: f64 = NavConfig::DEFAULT_CHECK_SPACING => {
            get "The spacing of the predicted-collision check, metres.";
            set with_check_spacing valid positive("the check spacing must be greater than zero (metres), e.g. 0.1");
        }
        /// Number of fixed-point iterations of the arrival-time estimate when
        /// aiming at a moving goal (default 5; 0 aims at the goal's current
        /// position).
        intercept_iterations: usize = NavConfig::DEFAULT_INTERCEPT_ITERATIONS => {
            get "The number of arrival-time iterations.";
            set with_intercept_iterations(iterations);
        }
        /// The planner's goal tolerance as a fraction of the goal's tolerance
        /// (default 0.5), leaving room for the follower's stand-off and
        /// tracking error.
        ///
        /// # Errors
        /// [`NavError::Param`] outside (0, 1].
        planning_tolerance_fraction: f64 = NavConfig::DEFAULT_PLANNING_TOLERANCE_FRACTION => {
            get "The planner's goal tolerance as a fraction of the goal's.";
            set with_planning_tolerance_fraction(fraction) = validate::positive(
                "planning_tolerance_fraction",
                fraction,
                "must be in (0, 1]: the planner must end within the goal's tolerance",
            )
            .and_then(|f| {
                validate::in_range(
                    "planning_tolerance_fraction",
                    f,
                    0.0,
                    1.0,
                    "must be in (0, 1]: the planner must end within the goal's tolerance",
                )
            });
        }
        /// What the navigator assumes about future motions (default [`Prediction::Exact`]).
        prediction: Prediction = Prediction::Exact => {
            get "The prediction model.";
            set with_prediction(prediction);
        }
        /// Period of the observations under [`Prediction::Observed`], seconds
        /// (default 0.1 s, a 10 Hz sensor; rounded to a whole number of steps,
        /// at least one). The first observation is at the start time.
        ///
        /// # Errors
        /// [`NavError::Param`] for a period that is not positive and finite.
        sensing_period: f64 = NavConfig::DEFAULT_SENSING_PERIOD => {
            get "The sensing period, seconds.";
            set with_sensing_period valid positive("the sensing period must be greater than zero (seconds), e.g. 0.1");
        }
        /// Sensing range in metres, measured from the robot's centre to the
        /// obstacle's surface (its exact distance, `MovingObstacle::distance_at`),
        /// under [`Prediction::Observed`]; `None` (default) sees every
        /// obstacle. The goal is always seen (a beacon).
        ///
        /// # Errors
        /// [`NavError::Param`] for a range that is not positive and finite.
        sensing_range: Option<f64> = None => {
            get "The sensing range, metres (`None`: unlimited).";
            set with_sensing_range valid optional validate::positive("the sensing range must be greater than zero (metres), or None for an unlimited range");
        }
        /// Standard deviation of the Gaussian noise added to each coordinate
        /// of an observed position, metres (default 0: exact positions). The
        /// noise is drawn from a ChaCha8 generator seeded with
        /// [`NavConfig::sensing_seed`] at the start of every run.
        ///
        /// # Errors
        /// [`NavError::Param`] for a negative or non-finite value, or one above
        /// [`NavConfig::MAX_SENSING_NOISE`].
        sensing_noise: f64 = 0.0 => {
            get "The position noise's standard deviation, metres.";
            set with_sensing_noise(std) = non_negative(
                "sensing_noise",
                std,
                "the sensing noise is a standard deviation in metres, zero or positive",
            )
            .and_then(|v| {
                validate::at_most(
                    "sensing_noise",
                    v,
                    NavConfig::MAX_SENSING_NOISE,
                    "a position noise above 1 km carries no information; lower it",
                )
                .map_err(NavError::from)
            });
        }
        /// Seed of the sensing noise's generator (default 0): the same seed
        /// gives the same record, bit for bit.
        sensing_seed: u64 = 0 => {
            get "The seed of the sensing noise.";
            set with_sensing_seed(seed);
        }
        /// Spectral density `q` of the white-acceleration process noise of the
        /// tracking filter, m²/s³ (default 1: accelerations of about 1 m/s²
        /// over a second are unsurprising).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive, finite and at most
        /// [`NavConfig::MAX_PROCESS_NOISE`].
        process_noise: f64 = NavConfig::DEFAULT_PROCESS_NOISE => {
            get "The filter's process noise density, m²/s³.";
            set with_process_noise(q) = positive(
                "process_noise",
                q,
                "the process noise density must be greater than zero (m²/s³), e.g. 1",
            )
            .and_then(|v| {
                validate::at_most(
                    "process_noise",
                    v,
                    NavConfig::MAX_PROCESS_NOISE,
                    "a process noise density above 1e6 m²/s³ makes every estimate meaningless; lower it",
                )
                .map_err(NavError::from)
            });
        }
        /// A track not observed for longer than this is dropped (its obstacle
        /// is no longer predicted) until it is seen again, seconds (default 1 s).
        ///
        /// # Errors
        /// [`NavError::Param`] for a timeout that is not positive and finite.
        track_timeout: f64 = NavConfig::DEFAULT_TRACK_TIMEOUT => {
            get "The track timeout, seconds.";
            set with_track_timeout valid positive("the track timeout must be greater than zero (seconds), e.g. 1");
        }
        /// Number of standard deviations of the estimate's position and velocity
        /// by which a predicted obstacle is widened (default 2; see
        /// [`Tracker`](crate::Tracker)).
        ///
        /// # Errors
        /// [`NavError::Param`] for a negative or non-finite value, or one above 100.
        growth_sigmas: f64 = NavConfig::DEFAULT_GROWTH_SIGMAS => {
            get "The widening, in standard deviations.";
            set with_growth_sigmas valid validate::in_range(0.0, 100.0, "the widening is a number of standard deviations in [0, 100], e.g. 2");
        }
        /// Least growth rate of an observed obstacle's predicted radius, m/s
        /// (default 0.05 m/s), for the accelerations the filter's model leaves out.
        ///
        /// # Errors
        /// [`NavError::Param`] for a negative or non-finite value, or one above 100 m/s.
        growth_floor: f64 = NavConfig::DEFAULT_GROWTH_FLOOR => {
            get "The least growth rate of a predicted radius, m/s.";
            set with_growth_floor valid validate::in_range(0.0, 100.0, "the growth floor is a rate in m/s in [0, 100], e.g. 0.05");
        }
        /// How far ahead an observed obstacle's predicted radius keeps
        /// growing, seconds (default 0.5 s): a prediction made at `now`
        /// stops widening at `now + growth_horizon` and keeps that radius
        /// (`None`: it widens without end). The prediction is replaced at
        /// every observation, so the horizon bounds how much of the arena a
        /// far look-ahead can claim, not how far ahead the robot looks.
        /// Without a bound, discs that widen at a few tenths of a metre per
        /// second cover a crowded arena within seconds of look-ahead, and
        /// plans fail or wait until the run times out; how the default was
        /// chosen (on worlds apart from the benchmark's) is in
        /// docs/dynamic-worlds.md.
        ///
        /// # Errors
        /// [`NavError::Param`] for a horizon that is not positive and finite.
        growth_horizon: Option<f64> = Some(NavConfig::DEFAULT_GROWTH_HORIZON) => {
            get "How far ahead a predicted radius keeps growing, seconds (`None`: without end).";
            set with_growth_horizon valid optional validate::positive("the growth horizon must be greater than zero (seconds), e.g. 1, or None for growth without end");
        }
        /// Whether an observed obstacle is predicted on an arc at its
        /// estimated turn rate (on, the default) or on a straight line at
        /// its estimated velocity (off). The turn rate is estimated from
        /// the change of the filtered velocity's direction between
        /// observations ([`Tracker`](crate::Tracker)); how the default was
        /// chosen (on worlds apart from the benchmark's) is in
        /// docs/dynamic-worlds.md.
        turn_prediction: bool = true => {
            get "Whether observed obstacles are predicted on arcs at their estimated turn rates.";
            set with_turn_prediction(on);
        }
        /// Switches the safety layer on or off (default on). Every step it
        /// checks the commanded twist against the current prediction of the
        /// obstacles and brakes when it would lead into one within the
        /// stopping distance ([`crate::Navigator`] describes it). Off, every
        /// result is bit-identical to a navigator without the layer.
        safety_layer: bool = true => {
            get "Whether the safety layer is on.";
            set with_safety_layer(on);
        }
        /// How far ahead the safety layer looks when it evades, seconds
        /// (default 3 s; `None`: it only brakes). When braking along the
        /// commanded course would not keep the robot clear, the layer tries a
        /// fan of twists within the drive's and the acceleration limits,
        /// simulates each this long against the prediction and the static
        /// map, and applies the one that stays clear longest (among those
        /// clear equally long, the widest gap less a penalty for straying
        /// from the command).
        ///
        /// # Errors
        /// [`NavError::Param`] for a horizon that is not positive and finite
        /// or above 60 s.
        safety_evasion_horizon: Option<f64> = Some(NavConfig::DEFAULT_SAFETY_EVASION_HORIZON) => {
            get "The safety layer's evasion horizon, seconds (`None`: brake only).";
            set with_safety_evasion_horizon valid optional validate::in_range(f64::MIN_POSITIVE, 60.0, "the evasion horizon is in seconds, in (0, 60], e.g. 2; or None to brake only");
        }
        /// The safety layer's reaction time, seconds (default 0.1 s): the
        /// commanded twist is assumed to act this long before braking starts.
        ///
        /// # Errors
        /// [`NavError::Param`] for a negative or non-finite time, or one above 60 s.
        safety_reaction_time: f64 = NavConfig::DEFAULT_SAFETY_REACTION_TIME => {
            get "The safety layer's reaction time, seconds.";
            set with_safety_reaction_time valid validate::in_range(0.0, 60.0, "the reaction time is in seconds, in [0, 60], e.g. 0.1");
        }
        /// Clearance the safety layer keeps, metres, added to the true robot
        /// radius (default 0.05 m).
        ///
        /// # Errors
        /// [`NavError::Param`] for a negative or non-finite margin.
        safety_stop_margin: f64 = NavConfig::DEFAULT_SAFETY_STOP_MARGIN => {
            get "The safety layer's margin, metres.";
            set with_safety_stop_margin valid non_negative("the safety layer's margin must be zero or positive (metres), e.g. 0.05");
        }
        /// What the safety layer assumes about the obstacles' motion; `None`
        /// (default) uses [`NavConfig::prediction`]. (E.g. a planner on a
        /// frozen snapshot, [`Prediction::Static`], guarded by a layer that
        /// uses the observed velocities, [`Prediction::Observed`].)
        safety_prediction: Option<Prediction> = None => {
            get "The safety layer's prediction model (`None`: the planning one).";
            set with_safety_prediction(prediction);
        }
        /// Largest change of the linear speed, m/s² (`None`, the default: no
        /// limit). The commanded twist moves from the last applied one by at
        /// most this times the step.
        ///
        /// # Errors
        /// [`NavError::Param`] for a limit that is not positive and finite.
        max_linear_accel: Option<f64> = None => {
            get "The linear acceleration limit, m/s².";
            set with_max_linear_accel valid optional validate::positive("the linear acceleration limit must be greater than zero (m/s²), or None for none");
        }
        /// Largest change of the angular speed, rad/s² (`None`, the default: no limit).
        ///
        /// # Errors
        /// [`NavError::Param`] for a limit that is not positive and finite.
        max_angular_accel: Option<f64> = None => {
            get "The angular acceleration limit, rad/s².";
            set with_max_angular_accel valid optional validate::positive("the angular acceleration limit must be greater than zero (rad/s²), or None for none");
        }
        /// Limits passed to the planner on every call (default: the planner's
        /// own). A wall-time limit makes runs depend on the machine's speed.
        plan_limits: PlanLimits = PlanLimits::default() => {
            get "The planner limits.";
            set with_plan_limits(limits);
        }
    }
}

impl NavConfig {
    /// Default simulation step, seconds (pid-control's default step).
    pub const DEFAULT_DT: f64 = 0.01;
    /// Default nominal speed along the path, m/s: the paper's mean linear
    /// velocity (section V.D, Fig. 15a).
    pub const DEFAULT_NOMINAL_SPEED: f64 = 1.0;
    /// Default limit on simulated time, seconds.
    pub const DEFAULT_TIME_LIMIT: f64 = 600.0;
    /// Default period of unconditional replanning, seconds.
    pub const DEFAULT_REPLAN_PERIOD: f64 = 10.0;
    /// Default look-ahead horizon of the predicted-collision check, seconds.
    pub const DEFAULT_HORIZON: f64 = 5.0;
    /// Default period of the replanning checks, seconds.
    pub const DEFAULT_MONITOR_PERIOD: f64 = 0.1;
    /// Default shortest time between two plans, seconds.
    pub const DEFAULT_MIN_REPLAN_INTERVAL: f64 = 0.5;
    /// Default horizon of the safety layer's evasion, seconds.
    pub const DEFAULT_SAFETY_EVASION_HORIZON: f64 = 3.0;
    /// Default safety margin added to the robot radius when planning, metres.
    pub const DEFAULT_SAFETY_MARGIN: f64 = 0.3;
    /// Default spacing of the states checked along the remaining path, metres.
    pub const DEFAULT_CHECK_SPACING: f64 = 0.1;
    /// Default number of fixed-point iterations of the arrival-time estimate.
    pub const DEFAULT_INTERCEPT_ITERATIONS: usize = 5;
    /// Default planner goal tolerance, as a fraction of the goal's tolerance.
    pub const DEFAULT_PLANNING_TOLERANCE_FRACTION: f64 = 0.5;

    /// Default sensing period, seconds (a 10 Hz sensor).
    pub const DEFAULT_SENSING_PERIOD: f64 = 0.1;
    /// Largest sensing noise, metres.
    pub const MAX_SENSING_NOISE: f64 = 1e3;
    /// Default spectral density of the filter's white-acceleration noise, m²/s³.
    pub const DEFAULT_PROCESS_NOISE: f64 = 1.0;
    /// Largest process noise density, m²/s³.
    pub const MAX_PROCESS_NOISE: f64 = 1e6;
    /// Default track timeout, seconds.
    pub const DEFAULT_TRACK_TIMEOUT: f64 = 1.0;
    /// Default widening of a predicted obstacle, in standard deviations.
    pub const DEFAULT_GROWTH_SIGMAS: f64 = 2.0;
    /// Default least growth rate of a predicted radius, m/s.
    pub const DEFAULT_GROWTH_FLOOR: f64 = 0.05;
    /// Default look-ahead over which an observed obstacle's predicted radius
    /// grows, seconds.
    pub const DEFAULT_GROWTH_HORIZON: f64 = 0.5;
    /// Default reaction time of the safety layer, seconds.
    pub const DEFAULT_SAFETY_REACTION_TIME: f64 = 0.1;
    /// Default clearance the safety layer keeps beyond the robot radius, metres.
    pub const DEFAULT_SAFETY_STOP_MARGIN: f64 = 0.05;

    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of whole steps in the time limit (at least one).
    pub(crate) fn steps(&self) -> usize {
        // The small slack keeps 1.0 / 0.1 = 9.999... + rounding from adding a step.
        let n = (self.time_limit / self.dt - 1e-9).ceil();
        if n >= 1.0 { n.min(usize::MAX as f64) as usize } else { 1 }
    }

    /// The prediction model of the safety layer.
    pub(crate) fn safety_model(&self) -> Prediction {
        self.safety_prediction.unwrap_or(self.prediction)
    }

    /// Whether a run keeps a [`Tracker`](crate::Tracker).
    pub(crate) fn observes(&self) -> bool {
        self.prediction == Prediction::Observed || (self.safety_layer && self.safety_model() == Prediction::Observed)
    }

    /// The sensing period in whole steps (at least one).
    pub(crate) fn sensing_steps(&self) -> usize {
        let n = (self.sensing_period / self.dt).round();
        if n >= 1.0 { n.min(usize::MAX as f64) as usize } else { 1 }
    }

    /// The monitoring period in whole steps (at least one).
    pub(crate) fn monitor_steps(&self) -> usize {
        let n = (self.monitor_period / self.dt).round();
        if n >= 1.0 { n.min(usize::MAX as f64) as usize } else { 1 }
    }
}

#[cfg(test)]
mod tests;
