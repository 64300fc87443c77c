//! [`MppiConfig`]: the optimiser's and the critics' settings, named and
//! defaulted as Nav2's `nav2_mppi_controller` names them where they apply.

use ddmr_params::validate::{Expected, ParamError, at_most, non_negative, positive};

use crate::error::NavError;

/// Most rollout states (`batch_size x time_steps`) one cycle simulates:
/// pid-control's [`MAX_ROLLOUT_STATES`](ddmr_pid_control::rollout::MAX_ROLLOUT_STATES).
pub const MAX_MPPI_STATES: usize = ddmr_pid_control::rollout::MAX_ROLLOUT_STATES;

/// Most time steps of a rollout.
pub const MAX_TIME_STEPS: usize = 10_000;

/// A weight: zero or positive and finite.
fn weight(name: &'static str, w: f64) -> Result<f64, ParamError> {
    non_negative(name, w, "a critic weight must be zero (off) or positive")
}

ddmr_params::settings! {
    /// The settings of [`Mppi`](crate::Mppi). Names and defaults follow
    /// Nav2's MPPI controller (its README's parameter tables) where they
    /// apply to a differential-drive robot; the differences are documented
    /// on each setting and in `docs/mppi.md`.
    ///
    /// Every setter validates its value (finite; positive or non-negative as
    /// the setting needs) and returns `Result<Self, NavError>` naming the
    /// field; [`Mppi::new`](crate::Mppi::new) checks what spans several
    /// settings (`batch_size x time_steps`, the velocity bounds).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct MppiConfig {
        type Error = NavError;
        type Mirror = MppiConfigRaw;

        /// Rollouts sampled per cycle (default 1000, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] for zero.
        batch_size: usize = 1000 => {
            get "Rollouts per cycle.";
            set with_batch_size valid count(usize::MAX);
        }
        /// Steps of each rollout (default 56, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] for zero or more than [`MAX_TIME_STEPS`].
        time_steps: usize = 56 => {
            get "Steps per rollout.";
            set with_time_steps valid count(MAX_TIME_STEPS);
        }
        /// Duration of one rollout step, seconds (default 0.05, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        model_dt: f64 = 0.05 => {
            get "The rollout step, seconds.";
            set with_model_dt valid positive("the rollout step must be greater than zero (seconds), e.g. 0.05");
        }
        /// Time between two optimisations, seconds (default 0.05: Nav2's
        /// controller server runs at 20 Hz by default). Between them the
        /// follower plays the optimised sequence at the current time.
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        control_period: f64 = 0.05 => {
            get "The time between two optimisations, seconds.";
            set with_control_period valid positive("the control period must be greater than zero (seconds), e.g. 0.05");
        }
        /// Optimisation passes per cycle (default 1, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] for zero or more than 100.
        iteration_count: usize = 1 => {
            get "Optimisation passes per cycle.";
            set with_iteration_count valid count(100);
        }
        /// Softmax temperature (default 0.3, Nav2's): lower picks the
        /// cheapest rollouts harder.
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        temperature: f64 = 0.3 => {
            get "The softmax temperature.";
            set with_temperature valid positive("the temperature must be greater than zero, e.g. 0.3");
        }
        /// Weight of the control-cost term (default 0.015, Nav2's `gamma`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        gamma: f64 = 0.015 => {
            get "The control-cost weight.";
            set with_gamma valid non_negative("gamma must be zero or positive, e.g. 0.015");
        }
        /// Sampling standard deviation of the linear speed, m/s (default 0.2, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        vx_std: f64 = 0.2 => {
            get "The linear-speed noise, m/s.";
            set with_vx_std valid non_negative("a standard deviation must be zero or positive (m/s), e.g. 0.2");
        }
        /// Sampling standard deviation of the turn rate, rad/s (default 0.4, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        wz_std: f64 = 0.4 => {
            get "The turn-rate noise, rad/s.";
            set with_wz_std valid non_negative("a standard deviation must be zero or positive (rad/s), e.g. 0.4");
        }
        /// Highest forward speed, m/s (default 0.5, Nav2's; the registry's
        /// `mppi` entry raises it to the navigator's speeds).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        vx_max: f64 = 0.5 => {
            get "The highest forward speed, m/s.";
            set with_vx_max valid positive("the top speed must be greater than zero (m/s), e.g. 0.5");
        }
        /// Lowest speed (backwards when negative), m/s (default -0.35, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or negative and finite.
        vx_min: f64 = -0.35 => {
            get "The lowest (reverse) speed, m/s.";
            set with_vx_min valid at_most(0.0, "the reverse limit must be zero or negative (m/s), e.g. -0.35");
        }
        /// Highest turn rate either way, rad/s (default 1.9, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        wz_max: f64 = 1.9 => {
            get "The highest turn rate, rad/s.";
            set with_wz_max valid positive("the turn-rate limit must be greater than zero (rad/s), e.g. 1.9");
        }
        /// Highest forward acceleration, m/s² (default 3, Nav2's `ax_max`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        ax_max: f64 = 3.0 => {
            get "The acceleration limit, m/s².";
            set with_ax_max valid positive("the acceleration limit must be greater than zero (m/s²), e.g. 3");
        }
        /// Highest deceleration, m/s², as a positive number (default 3: Nav2's `ax_min` is -3).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        ax_brake: f64 = 3.0 => {
            get "The deceleration limit, m/s².";
            set with_ax_brake valid positive("the deceleration limit must be greater than zero (m/s²), e.g. 3");
        }
        /// Highest angular acceleration, rad/s² (default 3.5, Nav2's `az_max`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless positive and finite.
        az_max: f64 = 3.5 => {
            get "The angular acceleration limit, rad/s².";
            set with_az_max valid positive("the angular acceleration limit must be greater than zero (rad/s²), e.g. 3.5");
        }
        /// Seed of the sampling noise (default 0); the same seed gives the
        /// same commands, bit for bit.
        seed: u64 = 0 => {
            get "The noise seed.";
            set with_seed(seed);
        }
        /// Smooths the optimised sequence with a Savitzky-Golay filter (default on, as Nav2).
        smoothing: bool = true => {
            get "Whether the sequence is smoothed.";
            set with_smoothing(on);
        }
        /// Constraint critic weight (default 4, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        constraint_weight: f64 = 4.0 => {
            get "The constraint critic's weight.";
            set with_constraint_weight valid weight;
        }
        /// Cost of a rollout that touches an obstacle (static or moving; default 10000, Nav2's obstacles critic `collision_cost`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        collision_cost: f64 = 10_000.0 => {
            get "The cost of a colliding rollout.";
            set with_collision_cost valid weight;
        }
        /// Weight of the closeness to static obstacles from the distance field
        /// (default 20, Nav2's obstacles critic `critical_weight`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        critical_weight: f64 = 20.0 => {
            get "The static-obstacle closeness weight.";
            set with_critical_weight valid weight;
        }
        /// Gap below which a state pays `critical_weight` or
        /// `moving_obstacle_weight`, metres (default 0.1 as Nav2's
        /// `collision_margin_distance`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        collision_margin_distance: f64 = 0.1 => {
            get "The near-collision gap, metres.";
            set with_collision_margin_distance valid non_negative("a distance must be zero or positive (metres), e.g. 0.1");
        }
        /// Weight of the cost layer (default 3.81, Nav2's cost critic `cost_weight`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        cost_weight: f64 = 3.81 => {
            get "The cost-layer weight.";
            set with_cost_weight valid weight;
        }
        /// Weight of the predicted moving obstacles at each state's time
        /// (default 20, as `critical_weight`; no Nav2 counterpart).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        moving_obstacle_weight: f64 = 20.0 => {
            get "The moving-obstacle weight.";
            set with_moving_obstacle_weight valid weight;
        }
        /// Gap to a predicted moving obstacle below which a state pays, metres
        /// (default 0.5; no Nav2 counterpart).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        moving_obstacle_margin: f64 = 0.5 => {
            get "The moving-obstacle margin, metres.";
            set with_moving_obstacle_margin valid non_negative("a distance must be zero or positive (metres), e.g. 0.5");
        }
        /// Whether the moving-obstacle critic keeps the prediction's growth
        /// (the dilation that widens with look-ahead time under the observed
        /// prediction, and stops `NavConfig::growth_horizon` after the
        /// prediction's time; default true). Off, the obstacles are checked
        /// at their predicted positions with their own shapes.
        moving_obstacle_growth: bool = true => {
            get "Whether the prediction's growth is kept.";
            set with_moving_obstacle_growth(on);
        }
        /// Path-follow critic weight (default 5, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        path_follow_weight: f64 = 5.0 => {
            get "The path-follow weight.";
            set with_path_follow_weight valid weight;
        }
        /// How far beyond the furthest point of the path a rollout reaches
        /// the path-follow and path-angle critics aim, metres (default 0.3:
        /// Nav2's `offset_from_furthest` counts path points, 6 of them, which
        /// on its usual 0.05 m costmap are 0.3 m).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        offset_from_furthest: f64 = 0.3 => {
            get "The aim's offset beyond the furthest point reached, metres.";
            set with_offset_from_furthest valid non_negative("a distance must be zero or positive (metres), e.g. 0.3");
        }
        /// Path-align critic weight (default 10, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        path_align_weight: f64 = 10.0 => {
            get "The path-align weight.";
            set with_path_align_weight valid weight;
        }
        /// Every how many states the path-align critic measures (default 4, Nav2's `trajectory_point_step`).
        ///
        /// # Errors
        /// [`NavError::Param`] for zero or more than 1000.
        trajectory_point_step: usize = 4 => {
            get "The path-align critic's stride.";
            set with_trajectory_point_step valid count(1000);
        }
        /// Path-angle critic weight (default 2, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        path_angle_weight: f64 = 2.0 => {
            get "The path-angle weight.";
            set with_path_angle_weight valid weight;
        }
        /// Angle to the look-ahead point above which the path-angle critic
        /// acts, radians (default pi/4, Nav2's `max_angle_to_furthest`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        max_angle_to_furthest: f64 = core::f64::consts::FRAC_PI_4 => {
            get "The path-angle critic's threshold, radians.";
            set with_max_angle_to_furthest valid non_negative("an angle must be zero or positive (radians), e.g. 0.785");
        }
        /// Goal critic weight (default 5, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        goal_weight: f64 = 5.0 => {
            get "The goal weight.";
            set with_goal_weight valid weight;
        }
        /// Goal-angle critic weight (default 3, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        goal_angle_weight: f64 = 3.0 => {
            get "The goal-angle weight.";
            set with_goal_angle_weight valid weight;
        }
        /// Distance to the goal within which the goal critics act and the path
        /// critics stop, metres (default 1.4, Nav2's goal critic `threshold_to_consider`).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        threshold_to_consider: f64 = 1.4 => {
            get "The goal critics' range, metres.";
            set with_threshold_to_consider valid non_negative("a distance must be zero or positive (metres), e.g. 1.4");
        }
        /// Prefer-forward critic weight (default 5, Nav2's).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        prefer_forward_weight: f64 = 5.0 => {
            get "The prefer-forward weight.";
            set with_prefer_forward_weight valid weight;
        }
        /// Twirling critic weight (default 0: off, as in Nav2's example
        /// configuration, which lists the critic for omnidirectional robots
        /// only; Nav2's weight when on is 10).
        ///
        /// # Errors
        /// [`NavError::Param`] unless zero or positive and finite.
        twirling_weight: f64 = 0.0 => {
            get "The twirling weight.";
            set with_twirling_weight valid weight;
        }
    }
}

/// Checks a count: at least 1, at most `max`.
fn count(name: &'static str, n: usize, max: usize) -> Result<usize, ParamError> {
    if n == 0 || n > max {
        let expected = if n == 0 {
            Expected::AtLeast { min: 1.0 }
        } else {
            Expected::AtMost { max: max as f64 }
        };
        return Err(ParamError::new(
            name,
            n as f64,
            expected,
            "a count must be at least 1 and within its cap",
        ));
    }
    Ok(n)
}

impl MppiConfig {
    /// Checks what spans several settings: `batch_size x time_steps` within
    /// [`MAX_MPPI_STATES`] (checked arithmetic), and a control period no
    /// longer than the rollout horizon.
    ///
    /// # Errors
    /// [`NavError::Param`] naming `batch_size` or `control_period`.
    pub fn check(&self) -> Result<(), NavError> {
        let states = self.batch_size.checked_mul(self.time_steps);
        if states.is_none_or(|n| n > MAX_MPPI_STATES) {
            return Err(ParamError::new(
                "batch_size",
                self.batch_size as f64,
                Expected::AtMost {
                    max: (MAX_MPPI_STATES / self.time_steps) as f64,
                },
                "batch_size x time_steps exceeds 2^24 rollout states; lower either",
            )
            .into());
        }
        let horizon = self.time_steps as f64 * self.model_dt;
        if self.control_period > horizon {
            return Err(ParamError::new(
                "control_period",
                self.control_period,
                Expected::AtMost { max: horizon },
                "the control period must not exceed the rollout horizon (time_steps x model_dt)",
            )
            .into());
        }
        Ok(())
    }
}
