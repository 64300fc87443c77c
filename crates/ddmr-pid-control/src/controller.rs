//! Tracking controllers: the paper's two-loop PID (section V.A, eq. 11 to 17)
//! and Kanayama et al.'s feedforward tracker, behind one [`Controller`] trait.

use ddmr_kinematics::{DiffDrive, Pose2, Twist, normalize_angle};

use crate::error::{finite, non_negative};
use crate::{AntiWindup, ControlError, Pid, PidGains, ReferenceSample};

mod kanayama;

pub use kanayama::{Kanayama, KanayamaGains};

/// The default stand-off distance `d_o` of eq. 14, metres.
///
/// The paper calls `d_o` "a small positive constant" and gives no value. We
/// use 5 cm, about half the paper robot's track width (0.105 m): the robot
/// then trails the reference point by roughly its own half-size, which
/// keeps the line-of-sight angle of eq. 12 well conditioned.
pub const DEFAULT_STANDOFF: f64 = 0.05;

/// Below this distance (metres) the line-of-sight angle of eq. 12 is not
/// used; the heading error falls back to `theta_r - theta` (eq. 16 read
/// literally with the reference's own heading).
pub const LINE_OF_SIGHT_MIN_DISTANCE: f64 = 1e-9;

/// Magnitude cap on a controller's `v` (m/s) and `omega` (rad/s) before the
/// wheel saturation, so that overflowing gains cannot turn into NaN wheel
/// speeds.
pub const COMMAND_CAP: f64 = 1e9;

/// A tracking controller: from the robot's pose and the reference's state,
/// the body twist to apply over the next `dt` seconds.
///
/// One required method; [`Controller::reset`] defaults to doing nothing.
/// Implementations must return finite twists for finite inputs.
pub trait Controller {
    /// One control step.
    fn command(&mut self, pose: &Pose2, reference: &ReferenceSample, dt: f64) -> Twist;

    /// Forgets any internal state (integrators, previous samples).
    fn reset(&mut self) {}

    /// The stand-off `d_o` of the paper's distance error `e_d` (eq. 14)
    /// this controller regulates, if it uses one; [`simulate`](crate::simulate)
    /// records `e_d` with it unless the [`SimConfig`](crate::SimConfig)
    /// overrides it. Default: `None` (the simulation then uses
    /// [`DEFAULT_STANDOFF`]).
    fn error_standoff(&self) -> Option<f64> {
        None
    }
}

/// A memoryless controller: its command is a function of the pose and the
/// reference's state alone, `u = f(pose, reference)`, with no internal
/// state and no dependence on the step `dt`. Such a law is as well defined
/// in continuous time as in discrete time, and
/// [`simulate_continuous_law`](crate::simulate_continuous_law) runs it
/// there, evaluated at every stage of the solver.
///
/// Implementations must make [`Controller::command`]`(pose, reference,
/// dt)` return `law(pose, reference)` for every `dt` (so that
/// [`simulate`](crate::simulate) and the continuous loop run the same law),
/// return finite twists for finite inputs, and leave
/// [`Controller::reset`] doing nothing. [`Kanayama`] is one; the paper's
/// [`TrackingController`] is not (its PIDs integrate and differentiate:
/// [`simulate_continuous`](crate::simulate_continuous) integrates their
/// states as part of the loop).
pub trait ControlLaw: Controller {
    /// The twist for a robot at `pose` tracking `reference`.
    fn law(&self, pose: &Pose2, reference: &ReferenceSample) -> Twist;
}

impl<C: ControlLaw + ?Sized> ControlLaw for &mut C {
    fn law(&self, pose: &Pose2, reference: &ReferenceSample) -> Twist {
        (**self).law(pose, reference)
    }
}

impl<C: ControlLaw + ?Sized> ControlLaw for Box<C> {
    fn law(&self, pose: &Pose2, reference: &ReferenceSample) -> Twist {
        (**self).law(pose, reference)
    }
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn command(&mut self, pose: &Pose2, reference: &ReferenceSample, dt: f64) -> Twist {
        (**self).command(pose, reference, dt)
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn error_standoff(&self) -> Option<f64> {
        (**self).error_standoff()
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn command(&mut self, pose: &Pose2, reference: &ReferenceSample, dt: f64) -> Twist {
        (**self).command(pose, reference, dt)
    }
    fn reset(&mut self) {
        (**self).reset();
    }
    fn error_standoff(&self) -> Option<f64> {
        (**self).error_standoff()
    }
}

/// The paper's error signals for a robot at `pose` chasing the point
/// `reference` with stand-off `standoff`:
///
/// - `e_d = sqrt(dx² + dy²) - d_o` (eq. 11, 13, 14), with
///   `(dx, dy) = (x_r - x, y_r - y)`;
/// - `e_theta = wrap(atan2(dy, dx) - theta)` (eq. 12, 16), the line-of-sight
///   angle to the reference point minus the robot's heading, wrapped into
///   (-pi, pi]. The line of sight has no direction when the robot sits on
///   the point; closer than [`LINE_OF_SIGHT_MIN_DISTANCE`] the reference's
///   own heading is used instead, `e_theta = wrap(theta_r - theta)`.
///
/// Finite inputs always give finite outputs.
#[inline]
#[must_use]
pub fn paper_errors(pose: &Pose2, reference: &Pose2, standoff: f64) -> (f64, f64) {
    let dx = reference.x - pose.x;
    let dy = reference.y - pose.y;
    let d = (dx * dx + dy * dy).sqrt();
    let target = if d > LINE_OF_SIGHT_MIN_DISTANCE {
        libm::atan2(dy, dx)
    } else {
        reference.theta
    };
    (d - standoff, normalize_angle(target - pose.theta))
}

#[inline]
fn cap(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(-COMMAND_CAP, COMMAND_CAP)
    }
}

/// The six gains of the paper's two PID loops, in the order of its tables
/// (III, VI, VIII): `[kp1, ki1, kd1, kp2, ki2, kd2]`, loop 1 the linear
/// velocity (eq. 15), loop 2 the angular velocity (eq. 17).
///
/// There is no `Default`: no one set of gains suits every reference. Start
/// from one of the paper's tuned presets (Tables III, VI, VIII, the HBPO
/// row, for the reference they were tuned on), from your own values, or
/// from [`TrackingGains::ZERO`] where the gains are filled in later.
///
/// The presets are the published numbers, not gains tuned for this crate's
/// simulation. Their large derivative gains make a plain discrete PID
/// unstable at `dt = 0.01` s on the circle and the infinity curve
/// (`v_k ≈ -kd v_(k-1)`); with a derivative filter
/// ([`crate::Pid::with_derivative_filter`], 0.01 s) and `dt = 1e-4` s they
/// track (see `docs/paper-reproduction.md` and the `paper_gains` example).
///
/// ```
/// use ddmr::pid_control::TrackingGains;
/// let g = TrackingGains::paper_hbpo_circle();
/// assert_eq!(g.to_array(), [17.1237, 58.1017, 71.6045, 28.426, 0.0, 82.329]);
/// assert_eq!(TrackingGains::from([0.0; 6]), TrackingGains::ZERO);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackingGains {
    /// `[kp, ki, kd]` of the distance loop (eq. 15).
    pub linear: [f64; 3],
    /// `[kp, ki, kd]` of the heading loop (eq. 17).
    pub angular: [f64; 3],
}

impl TrackingGains {
    /// Every gain zero: both loops output nothing (a placeholder, e.g. for a
    /// controller template whose gains are replaced before use).
    pub const ZERO: Self = Self::new([0.0; 3], [0.0; 3]);

    /// The paper's HBPO-tuned gains for its step response, Table III (the
    /// paper does not define its step reference; ours is
    /// [`crate::Step::default`]):
    /// `[73.0033, 24.0381, 0, 45.6146, 0, 100]`.
    #[must_use]
    pub const fn paper_hbpo_step() -> Self {
        Self::new([73.0033, 24.0381, 0.0], [45.6146, 0.0, 100.0])
    }

    /// The paper's HBPO-tuned gains for the circle reference
    /// ([`crate::Circle::paper`]), Table VI:
    /// `[17.1237, 58.1017, 71.6045, 28.4260, 0, 82.3290]`.
    #[must_use]
    pub const fn paper_hbpo_circle() -> Self {
        Self::new([17.1237, 58.1017, 71.6045], [28.4260, 0.0, 82.3290])
    }

    /// The paper's HBPO-tuned gains for the infinity (lemniscate) reference
    /// ([`crate::Infinity::paper`]), Table VIII:
    /// `[3.1741, 85.5424, 69.1278, 100, 63.8467, 0.5572]`.
    #[must_use]
    pub const fn paper_hbpo_infinity() -> Self {
        Self::new([3.1741, 85.5424, 69.1278], [100.0, 63.8467, 0.5572])
    }

    /// Gains from the two loops' `[kp, ki, kd]`.
    #[must_use]
    pub const fn new(linear: [f64; 3], angular: [f64; 3]) -> Self {
        Self { linear, angular }
    }

    /// The gains as `[kp1, ki1, kd1, kp2, ki2, kd2]`.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        let [a, b, c] = self.linear;
        let [d, e, f] = self.angular;
        [a, b, c, d, e, f]
    }
}

impl From<[f64; 6]> for TrackingGains {
    /// `[kp1, ki1, kd1, kp2, ki2, kd2]`.
    fn from([a, b, c, d, e, f]: [f64; 6]) -> Self {
        Self {
            linear: [a, b, c],
            angular: [d, e, f],
        }
    }
}

impl From<TrackingGains> for [f64; 6] {
    fn from(g: TrackingGains) -> Self {
        g.to_array()
    }
}

impl TryFrom<&[f64]> for TrackingGains {
    type Error = ControlError;

    /// Exactly six values, `[kp1, ki1, kd1, kp2, ki2, kd2]`.
    fn try_from(v: &[f64]) -> Result<Self, ControlError> {
        let arr: [f64; 6] = v.try_into().map_err(|_| ControlError::WrongLength {
            name: "tracking gains",
            expected: 6,
            got: v.len(),
            hint: "pass [kp1, ki1, kd1, kp2, ki2, kd2] as in the paper's tables",
        })?;
        Ok(arr.into())
    }
}

/// What one step of the [`TrackingController`] computed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingOutput {
    /// The commanded twist, after the wheel saturation.
    pub twist: Twist,
    /// The distance error `e_d` (eq. 14), metres.
    pub e_d: f64,
    /// The heading error `e_theta` (eq. 16), radians in (-pi, pi].
    pub e_theta: f64,
}

/// The paper's trajectory-tracking controller (section V.A): two PIDs.
///
/// 1. `e_d` = distance to the reference point minus `d_o` (eq. 14), through
///    the linear PID to `v` (eq. 15);
/// 2. `e_theta` = line-of-sight angle to the point minus the heading,
///    wrapped (eq. 12, 16), through the angular PID to `omega` (eq. 17);
/// 3. the drive's wheel limit, curvature-preserving
///    ([`DiffDrive::saturate_twist`]; no limit unless
///    [`TrackingController::with_drive`] sets a drive that has one).
///
/// Near the reference point: `d_o` > 0 makes the loop regulate the distance
/// to `d_o` rather than to 0, so in steady state the robot trails the point
/// and the line of sight stays defined. Closer than `d_o`, `e_d < 0` and the
/// robot backs away while still turning towards the point; past the point
/// (the point behind it) it turns round. On the point itself (closer than
/// [`LINE_OF_SIGHT_MIN_DISTANCE`]) the heading loop aligns with the
/// reference's heading instead, see [`paper_errors`]. The angular PID
/// differentiates wrapped differences ([`Pid::with_angle_input`]), so the
/// line of sight crossing ±pi behind the robot causes no derivative spike.
/// `v` and `omega` are capped at ±[`COMMAND_CAP`] and never NaN.
///
/// ```
/// use ddmr::pid_control::{Circle, Controller, Reference, TrackingController, TrackingGains};
/// use ddmr::kinematics::{DiffDrive, Plant, Pose2};
/// # fn main() -> Result<(), ddmr::pid_control::ControlError> {
/// let robot = DiffDrive::default();
/// let mut ctrl = TrackingController::new(TrackingGains::new([2.0, 0.5, 0.0], [6.0, 0.0, 0.1]))?;
/// let circle = Circle::paper();
/// let mut pose = Pose2::new(2.0, -0.1, 1.5);
/// for k in 0..3000 {
///     let r = circle.sample(k as f64 * 0.01);
///     pose = robot.step(&pose, &ctrl.command(&pose, &r, 0.01), 0.01);
/// }
/// let r = circle.sample(30.0);
/// assert!((pose.distance(&r.pose) - ctrl.standoff()).abs() < 0.02);
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingController {
    linear: Pid,
    angular: Pid,
    standoff: f64,
    drive: DiffDrive,
}

impl TrackingController {
    /// The paper's controller with `gains`, plain PIDs (no limits, no
    /// anti-windup, no derivative filter), `d_o = `[`DEFAULT_STANDOFF`] and
    /// no wheel limit.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming the first NaN or infinite gain.
    pub fn new(gains: TrackingGains) -> Result<Self, ControlError> {
        let linear = Pid::new(PidGains::from(gains.linear))?;
        let angular = Pid::new(PidGains::from(gains.angular))?.with_angle_input(true);
        Ok(Self::from_pids(linear, angular))
    }

    /// The controller from two configured PIDs (to add output limits,
    /// anti-windup or derivative filters). The angular PID is switched to
    /// angle input.
    #[must_use]
    pub fn from_pids(linear: Pid, angular: Pid) -> Self {
        Self {
            linear,
            angular: angular.with_angle_input(true),
            standoff: DEFAULT_STANDOFF,
            drive: DiffDrive::default(),
        }
    }

    /// Sets the stand-off distance `d_o` of eq. 14 (metres, zero allowed).
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `standoff`.
    pub fn with_standoff(mut self, standoff: f64) -> Result<Self, ControlError> {
        self.standoff = non_negative(
            "standoff",
            standoff,
            "pass d_o in metres, a small distance such as 0.05",
        )?;
        Ok(self)
    }

    /// Applies `drive`'s wheel limit (if any) to every command.
    #[must_use]
    pub fn with_drive(mut self, drive: DiffDrive) -> Self {
        self.drive = drive;
        self
    }

    /// Sets both PIDs' anti-windup scheme. The wheel saturation counts as
    /// an output limit ([`Pid::track_applied`]), so with a limited drive
    /// the integrators stop winding up while the wheels are saturated.
    ///
    /// # Errors
    /// Those of [`Pid::with_anti_windup`].
    pub fn with_anti_windup(mut self, anti_windup: AntiWindup) -> Result<Self, ControlError> {
        self.linear = self.linear.with_anti_windup(anti_windup)?;
        self.angular = self.angular.with_anti_windup(anti_windup)?;
        Ok(self)
    }

    /// Replaces both loops' gains and resets the PIDs' state.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming the first NaN or infinite gain;
    /// the controller is then unchanged.
    pub fn set_gains(&mut self, gains: TrackingGains) -> Result<(), ControlError> {
        for (name, g) in [
            ("kp1", gains.linear[0]),
            ("ki1", gains.linear[1]),
            ("kd1", gains.linear[2]),
        ]
        .into_iter()
        .chain([
            ("kp2", gains.angular[0]),
            ("ki2", gains.angular[1]),
            ("kd2", gains.angular[2]),
        ]) {
            finite(name, g)?;
        }
        self.linear.set_gains(PidGains::from(gains.linear))?;
        self.angular.set_gains(PidGains::from(gains.angular))?;
        self.reset();
        Ok(())
    }

    /// The six gains.
    #[must_use]
    pub fn gains(&self) -> TrackingGains {
        TrackingGains::new(self.linear.gains().into(), self.angular.gains().into())
    }

    /// The stand-off distance `d_o`, metres.
    #[must_use]
    pub fn standoff(&self) -> f64 {
        self.standoff
    }

    /// The drive whose wheel limit saturates the commands.
    #[must_use]
    pub fn drive(&self) -> &DiffDrive {
        &self.drive
    }

    /// The distance loop's PID.
    #[must_use]
    pub fn linear_pid(&self) -> &Pid {
        &self.linear
    }

    /// The heading loop's PID.
    #[must_use]
    pub fn angular_pid(&self) -> &Pid {
        &self.angular
    }

    /// One step, returning the twist and the two error signals.
    #[inline]
    pub fn step(&mut self, pose: &Pose2, reference: &Pose2, dt: f64) -> TrackingOutput {
        let (e_d, e_theta) = paper_errors(pose, reference, self.standoff);
        let v = cap(self.linear.update(e_d, dt));
        let omega = cap(self.angular.update(e_theta, dt));
        let twist = self.drive.saturate_twist(Twist::new(v, omega));
        // The wheel limit is a saturation outside the PIDs: let their anti-windup see it.
        self.linear.track_applied(twist.v);
        self.angular.track_applied(twist.omega);
        TrackingOutput { twist, e_d, e_theta }
    }
}

impl Controller for TrackingController {
    fn command(&mut self, pose: &Pose2, reference: &ReferenceSample, dt: f64) -> Twist {
        self.step(pose, &reference.pose, dt).twist
    }

    fn reset(&mut self) {
        self.linear.reset();
        self.angular.reset();
    }

    fn error_standoff(&self) -> Option<f64> {
        Some(self.standoff)
    }
}

#[cfg(test)]
mod tests;
