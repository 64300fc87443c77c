//! [`Prediction`]: what the navigator believes about the obstacles' and
//! the goal's future motion.

/// What the navigator believes about the future motion of the moving
/// obstacles and of the goal, when it plans and when it checks the
/// remaining path. The simulated world itself always moves by its true
/// motions, and collisions are always checked against the truth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Prediction {
    /// The true motions are known (the paper's setting: every obstacle's
    /// start, target and speed are given). Default. An oracle: the upper
    /// bound of what [`Prediction::Observed`] can achieve.
    #[default]
    Exact,
    /// Every obstacle and the goal keep their current velocity forever
    /// (what a robot that measures positions and velocities can assume).
    ConstantVelocity,
    /// Obstacles and goal stay where they are now (a planner on a frozen
    /// snapshot of the world).
    Static,
    /// The navigator sees the obstacles and the goal only through noisy
    /// position measurements at the sensing rate, within the sensing range
    /// ([`NavConfig::sensing_period`](crate::NavConfig::sensing_period), [`NavConfig::sensing_range`](crate::NavConfig::sensing_range),
    /// [`NavConfig::sensing_noise`](crate::NavConfig::sensing_noise)), estimates each one's position and
    /// velocity with a constant-velocity Kalman filter, and predicts it
    /// moving on at the estimated velocity with a radius that grows with the
    /// look-ahead time ([`Tracker`](crate::Tracker) documents the filter and
    /// the growth rule). The realistic setting; [`Prediction::Exact`] is its
    /// upper bound.
    Observed,
}
