//! Reference trajectories: the paper's circle (eq. 25) and infinity (eq. 26),
//! a parameterised step and a polyline path at a speed profile.

mod circle;
mod infinity;
mod path;
mod step;

pub use circle::Circle;
pub use infinity::Infinity;
pub use path::PathReference;
pub use step::Step;

use ddmr_kinematics::{Pose2, Twist};

/// The reference's state at one instant: pose (position and heading) and
/// the analytic time derivatives.
///
/// `v` is the signed speed along `pose.theta` (negative when the reference
/// drives backwards), `omega` the heading rate; `accel` and `alpha` are
/// their time derivatives. For [`Circle`], [`Infinity`], [`Step`] (between
/// jumps) and a [`PathReference`] with tangent headings they form a
/// unicycle reference: the position moves with velocity
/// `v (cos theta, sin theta)`. A [`PathReference`] with the poses' own
/// headings moves along its segments at speed `|v|` while the heading turns
/// between the poses' headings at rate `omega`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ReferenceSample {
    /// Reference position and heading.
    pub pose: Pose2,
    /// Linear speed along the heading, m/s.
    pub v: f64,
    /// Heading rate, rad/s.
    pub omega: f64,
    /// dv/dt, m/s².
    pub accel: f64,
    /// d omega/dt, rad/s².
    pub alpha: f64,
}

impl ReferenceSample {
    /// The reference's body twist `(v, omega)`, the feedforward input of
    /// [`Kanayama`](crate::Kanayama).
    #[must_use]
    pub fn twist(&self) -> Twist {
        Twist::new(self.v, self.omega)
    }
}

/// A reference trajectory: where the robot should be at time `t`.
///
/// One required method; the time span has defaults (starts at `t = 0`,
/// no natural duration).
pub trait Reference {
    /// The reference state at time `t` (seconds). Must not panic for any
    /// finite `t`.
    fn sample(&self, t: f64) -> ReferenceSample;

    /// The reference's natural length in seconds (one period, or the time
    /// it takes to reach its end), or `None` when it has none.
    fn duration(&self) -> Option<f64> {
        None
    }

    /// The time at which the reference starts, seconds (default 0).
    fn start_time(&self) -> f64 {
        0.0
    }
}

impl<R: Reference + ?Sized> Reference for &R {
    fn sample(&self, t: f64) -> ReferenceSample {
        (**self).sample(t)
    }
    fn duration(&self) -> Option<f64> {
        (**self).duration()
    }
    fn start_time(&self) -> f64 {
        (**self).start_time()
    }
}

impl<R: Reference + ?Sized> Reference for Box<R> {
    fn sample(&self, t: f64) -> ReferenceSample {
        (**self).sample(t)
    }
    fn duration(&self) -> Option<f64> {
        (**self).duration()
    }
    fn start_time(&self) -> f64 {
        (**self).start_time()
    }
}

#[cfg(test)]
mod tests;
