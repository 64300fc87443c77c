//! The [`Plant`] trait: the narrow interface a controller drives.

use crate::KinematicsError;
use crate::validate::{Expected, ParamError};

/// A discrete-time model that a controller drives: given a state, an input
/// held constant for `dt` seconds, it returns the next state.
///
/// One required method; [`Plant::rollout`] and [`Plant::wheel_model`] are
/// provided. Implementations
/// must be pure (the same arguments give the same result), which keeps
/// closed-loop simulations and optimiser runs reproducible.
///
/// ```
/// use ddmr::kinematics::{DiffDrive, Plant, Pose2, Twist};
/// let robot = DiffDrive::default();
/// let next = robot.step(&Pose2::default(), &Twist::new(1.0, 0.0), 0.5);
/// assert!((next.x - 0.5).abs() < 1e-12);
/// ```
pub trait Plant {
    /// The plant's state (for [`DiffDrive`](crate::DiffDrive), a [`Pose2`](crate::Pose2)).
    type State: Clone;
    /// The input held over one step (for [`DiffDrive`](crate::DiffDrive), a [`Twist`](crate::Twist)).
    type Input;

    /// Advances `state` by `dt` seconds under `input`.
    fn step(&self, state: &Self::State, input: &Self::Input, dt: f64) -> Self::State;

    /// Applies the same input for `steps` steps of `dt`, returning every
    /// state including the initial one (`steps + 1` states).
    ///
    /// # Errors
    /// [`KinematicsError::Param`] naming `steps` beyond
    /// [`MAX_ROLLOUT_STEPS`]: a rollout holds every state in memory, so a
    /// longer one is split by the caller rather than aborting the process.
    fn rollout(
        &self,
        initial: &Self::State,
        input: &Self::Input,
        dt: f64,
        steps: usize,
    ) -> Result<Vec<Self::State>, KinematicsError> {
        if steps > MAX_ROLLOUT_STEPS {
            #[allow(clippy::cast_precision_loss)] // the message only
            return Err(ParamError::new(
                "steps",
                steps as f64,
                Expected::AtMost {
                    max: MAX_ROLLOUT_STEPS as f64,
                },
                "a rollout holds every state in memory; roll out in shorter pieces from the last state",
            )
            .into());
        }
        // Reserve a modest amount and grow: `steps` is only an upper bound
        // of what the caller will keep.
        let mut out = Vec::with_capacity(steps.min(ROLLOUT_RESERVE) + 1);
        let mut s = initial.clone();
        out.push(s.clone());
        for _ in 0..steps {
            s = self.step(&s, input, dt);
            out.push(s.clone());
        }
        Ok(out)
    }

    /// The differential drive whose wheels this plant moves, if it has
    /// one: simulations report wheel speeds through it (and its wheel
    /// limit). Default: `None`; [`DiffDrive`](crate::DiffDrive) returns
    /// itself.
    ///
    /// ```
    /// use ddmr::kinematics::{DiffDrive, Plant};
    /// # fn main() -> Result<(), ddmr::kinematics::KinematicsError> {
    /// let robot = DiffDrive::default().with_max_wheel_speed(20.0)?;
    /// assert_eq!(robot.wheel_model(), Some(&robot));
    /// # Ok(()) }
    /// ```
    fn wheel_model(&self) -> Option<&crate::DiffDrive> {
        None
    }
}

/// The most steps [`Plant::rollout`] takes (1e7: 240 MB of poses).
pub const MAX_ROLLOUT_STEPS: usize = 10_000_000;

/// States reserved up front by [`Plant::rollout`].
const ROLLOUT_RESERVE: usize = 1 << 16;
