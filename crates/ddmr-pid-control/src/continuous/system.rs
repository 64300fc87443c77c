//! The closed loop as an [`OdeSystem`]: states, right-hand side, modes.

use core::cell::Cell;

use ddmr_kinematics::{DiffDrive, Pose2, Twist};

use super::ideal::{self, Loop, Rates};
use super::quadrature::Signals;
use super::{ContinuousConfig, Derivative, HeadingError};
use crate::controller::{COMMAND_CAP, LINE_OF_SIGHT_MIN_DISTANCE};
// The crate's own atan2, sin and cos (correctly rounded operations only):
// the same bits on every x86-64 CPU, where libm picks FMA code on some.
use crate::lanes::{atan2, sin_cos, wrap_angle as normalize_angle};
use crate::ode::{Mode, OdeSystem};
use crate::{Reference, ReferenceSample, TrackingController, TrackingGains};

/// Where each quantity sits in the state vector.
pub(super) mod index {
    pub const X: usize = 0;
    pub const Y: usize = 1;
    pub const THETA: usize = 2;
    pub const INT_D: usize = 3;
    pub const INT_H: usize = 4;
    pub const FILTER_D: usize = 5;
    pub const FILTER_H: usize = 6;
}

/// The number of states.
pub(super) const STATES: usize = index::FILTER_H + 1;

/// The loop's parameters and the reference.
pub(super) struct LoopSystem<'a, R: ?Sized> {
    reference: &'a R,
    plant: DiffDrive,
    gains: TrackingGains,
    standoff: f64,
    derivative: Derivative,
    heading: HeadingError,
    /// The first time and factor where the ideal loop had no solution.
    failure: Cell<Option<(f64, f64)>>,
    /// The last right-hand side's point and what it found there: the
    /// solver asks for the switching function (and the run for the error
    /// signals) at the point of its last stage, so they are not computed
    /// twice.
    last: Cell<Evaluated>,
    /// The last reference sample and its time's bits: a Dormand-Prince
    /// step evaluates its last two stages at the same time.
    sample: Cell<(u64, ReferenceSample)>,
}

/// A point (the time and the states) and its wheel margin and error
/// signals; a NaN time matches no point (the solver's times are finite).
#[derive(Clone, Copy)]
struct Evaluated {
    t: f64,
    key: [f64; STATES],
    margin: Option<f64>,
    signals: Signals,
}

impl Evaluated {
    const NONE: Self = Self {
        t: f64::NAN,
        key: [0.0; STATES],
        margin: None,
        signals: Signals {
            e_d: f64::NAN,
            e_theta: f64::NAN,
            rho: f64::NAN,
            heading: f64::NAN,
        },
    };

    fn matches(&self, t: f64, y: &[f64; STATES]) -> bool {
        self.t.to_bits() == t.to_bits() && self.key.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

/// The error signals at a state, with the rates the ideal derivative needs.
struct Errors {
    /// The signals the metrics integrate.
    signals: Signals,
    /// Distance and bearing rates from the reference's motion alone, and
    /// the factors of the robot's own motion in them (ideal derivative
    /// only).
    rates: Rates,
}

#[inline]
fn cap(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(-COMMAND_CAP, COMMAND_CAP)
    }
}

impl<'a, R: Reference + ?Sized> LoopSystem<'a, R> {
    pub(super) fn new(
        plant: &DiffDrive,
        controller: &TrackingController,
        reference: &'a R,
        config: &ContinuousConfig,
    ) -> Self {
        Self {
            reference,
            plant: *plant,
            gains: controller.gains(),
            standoff: controller.standoff(),
            derivative: config.derivative,
            heading: config.heading,
            failure: Cell::new(None),
            last: Cell::new(Evaluated::NONE),
            // NaN's bits: no finite time matches.
            sample: Cell::new((f64::NAN.to_bits(), ReferenceSample::default())),
        }
    }

    /// The state at the start: the pose, zero integrals, the filter states
    /// as the derivative asks.
    pub(super) fn initial_state(&self, pose: Pose2, t0: f64) -> [f64; STATES] {
        let mut y = [0.0; STATES];
        y[index::X] = pose.x;
        y[index::Y] = pose.y;
        y[index::THETA] = pose.theta;
        if let Derivative::Filtered {
            start_at_error: true, ..
        } = self.derivative
        {
            let e = self.errors(t0, &y);
            y[index::FILTER_D] = e.signals.e_d;
            y[index::FILTER_H] = e.signals.e_theta;
        }
        y
    }

    /// Where the ideal loop first had no solution, if it did.
    pub(super) fn loop_failure(&self) -> Option<(f64, f64)> {
        self.failure.get()
    }

    /// The error signals at `(t, y)`.
    pub(super) fn signals(&self, t: f64, y: &[f64; STATES]) -> Signals {
        let last = self.last.get();
        if last.matches(t, y) {
            last.signals
        } else {
            self.errors(t, y).signals
        }
    }

    #[inline]
    fn remember(&self, t: f64, y: &[f64; STATES], margin: Option<f64>, e: &Errors) {
        self.last.set(Evaluated {
            t,
            key: *y,
            margin,
            signals: e.signals,
        });
    }

    /// The reference at `t`, sampled once per distinct time.
    #[inline]
    fn reference_at(&self, t: f64) -> ReferenceSample {
        let (bits, cached) = self.sample.get();
        if bits == t.to_bits() {
            return cached;
        }
        let r = self.reference.sample(t);
        self.sample.set((t.to_bits(), r));
        r
    }

    /// The error signals of the robot at `pose` (`[x, y, theta]`) against
    /// the reference sample `r`, with the offset to the reference point,
    /// the bearing and whether the line of sight has a direction.
    #[inline(always)]
    fn pose_errors(&self, r: &ReferenceSample, pose: [f64; 3]) -> (Signals, (f64, f64), f64, bool) {
        let [x, yy, theta] = pose;
        let dx = r.pose.x - x;
        let dy = r.pose.y - yy;
        let rho = (dx * dx + dy * dy).sqrt();
        let line_of_sight = rho > LINE_OF_SIGHT_MIN_DISTANCE;
        let bearing = if line_of_sight { atan2(dy, dx) } else { r.pose.theta };
        let e_theta = match self.heading {
            HeadingError::Wrapped => normalize_angle(bearing - theta),
            HeadingError::Unwrapped => bearing - theta,
        };
        let signals = Signals {
            e_d: rho - self.standoff,
            e_theta,
            rho,
            heading: normalize_angle(r.pose.theta - theta),
        };
        (signals, (dx, dy), bearing, line_of_sight)
    }

    /// The error signals at the pose `[x, y, theta]` at `t`: those of
    /// [`signals`](Self::signals) at any state with that pose.
    pub(super) fn pose_signals(&self, t: f64, pose: &[f64; 3]) -> Signals {
        self.pose_errors(&self.reference_at(t), *pose).0
    }

    #[inline(always)]
    fn errors(&self, t: f64, y: &[f64; STATES]) -> Errors {
        let r = self.reference_at(t);
        let theta = y[index::THETA];
        let (signals, (dx, dy), bearing, line_of_sight) = self.pose_errors(&r, [y[index::X], y[index::Y], theta]);
        let rho = signals.rho;
        let rates = if self.derivative != Derivative::Ideal {
            Rates::default()
        } else if line_of_sight {
            let (sr, cr) = sin_cos(r.pose.theta);
            let (xr_dot, yr_dot) = (r.v * cr, r.v * sr);
            let (s, c) = sin_cos(bearing - theta);
            Rates {
                rho_ref: (dx * xr_dot + dy * yr_dot) / rho,
                rho_per_v: -c,
                phi_ref: (dx * yr_dot - dy * xr_dot) / (rho * rho),
                phi_per_v: s / rho,
            }
        } else {
            // Too close for a bearing: the heading error is the reference's
            // heading's, whose rate does not depend on v.
            Rates {
                rho_ref: 0.0,
                rho_per_v: -1.0,
                phi_ref: r.omega,
                phi_per_v: 0.0,
            }
        };
        Errors { signals, rates }
    }

    /// The proportional-plus-integral parts of both loops.
    #[inline]
    fn pi_terms(&self, e: &Errors, y: &[f64; STATES]) -> (f64, f64) {
        let g = &self.gains;
        (
            g.linear[0] * e.signals.e_d + g.linear[1] * y[index::INT_D],
            g.angular[0] * e.signals.e_theta + g.angular[1] * y[index::INT_H],
        )
    }

    /// The ideal-derivative loop's equations at a state, from its
    /// proportional-plus-integral parts and error rates.
    #[inline]
    fn ideal_loop(&self, (p1, p2): (f64, f64), rates: Rates) -> Loop {
        Loop {
            p1,
            p2,
            kd1: self.gains.linear[2],
            kd2: self.gains.angular[2],
            rates,
        }
    }

    /// The command before the wheel limit (filtered derivative), or the
    /// unsaturated solution of the algebraic loop (ideal derivative).
    #[inline(always)]
    fn command(&self, t: f64, e: &Errors, y: &[f64; STATES]) -> Option<Twist> {
        let (p1, p2) = self.pi_terms(e, y);
        let g = &self.gains;
        match self.derivative {
            Derivative::Filtered { n, .. } => Some(Twist::new(
                cap(p1 + g.linear[2] * n * (e.signals.e_d - y[index::FILTER_D])),
                cap(p2 + g.angular[2] * n * (e.signals.e_theta - y[index::FILTER_H])),
            )),
            Derivative::Ideal => match self.ideal_loop((p1, p2), e.rates).unsaturated() {
                Ok(tw) => Some(Twist::new(cap(tw.v), cap(tw.omega))),
                Err(factor) => {
                    self.fail(t, factor);
                    None
                }
            },
        }
    }

    fn fail(&self, t: f64, factor: f64) {
        if self.failure.get().is_none() {
            self.failure.set(Some((t, factor)));
        }
    }

    /// How far the command's fastest wheel is below the limit (negative
    /// when saturated); `None` without a limit.
    #[inline(always)]
    fn margin(&self, command: Twist) -> Option<f64> {
        let limit = self.plant.max_wheel_speed()?;
        Some(limit - self.plant.to_wheels(command).max_abs())
    }

    /// The twist the wheels produce. The saturation is evaluated at every
    /// stage (not held over a step as a mode): it is continuous, so a
    /// state that slides along the limit stays a smooth problem for the
    /// error control, while the switches are still located to end steps at
    /// the kink.
    #[inline(always)]
    fn applied(&self, t: f64, e: &Errors, y: &[f64; STATES], keep: bool) -> Option<Twist> {
        let command = self.command(t, e, y)?;
        let margin = self.margin(command);
        if keep {
            self.remember(t, y, margin, e);
        }
        if !margin.is_some_and(|m| m < 0.0) {
            return Some(command);
        }
        let limit = self.plant.max_wheel_speed()?;
        match self.derivative {
            Derivative::Filtered { .. } => {
                // Scaled onto the limit, as DiffDrive::saturate_twist.
                let m = self.plant.to_wheels(command).max_abs();
                let k = if m > 0.0 { limit / m } else { 1.0 };
                Some(Twist::new(command.v * k, command.omega * k))
            }
            Derivative::Ideal => {
                match ideal::saturated(
                    &self.ideal_loop(self.pi_terms(e, y), e.rates),
                    &self.plant,
                    limit,
                    command,
                ) {
                    Some(tw) => Some(tw),
                    None => {
                        self.fail(t, f64::NAN);
                        None
                    }
                }
            }
        }
    }
}

impl<R: Reference + ?Sized> LoopSystem<'_, R> {
    /// The right-hand side at `(t, y)`; `keep` remembers the point's wheel
    /// margin and error signals (see [`remember`](Self::remember)).
    #[inline(always)]
    fn derivatives(&self, t: f64, y: &[f64; STATES], keep: bool) -> [f64; STATES] {
        let e = self.errors(t, y);
        let Some(tw) = self.applied(t, &e, y, keep) else {
            return [f64::NAN; STATES];
        };
        let (s, c) = sin_cos(y[index::THETA]);
        let mut d = [0.0; STATES];
        d[index::X] = tw.v * c;
        d[index::Y] = tw.v * s;
        d[index::THETA] = tw.omega;
        d[index::INT_D] = e.signals.e_d;
        d[index::INT_H] = e.signals.e_theta;
        if let Derivative::Filtered { n, .. } = self.derivative {
            d[index::FILTER_D] = n * (e.signals.e_d - y[index::FILTER_D]);
            d[index::FILTER_H] = n * (e.signals.e_theta - y[index::FILTER_H]);
        }
        d
    }
}

impl<R: Reference + ?Sized> OdeSystem<STATES> for LoopSystem<'_, R> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; STATES], _mode: Mode) -> [f64; STATES] {
        self.derivatives(t, y, false)
    }

    /// The same, kept for the solver's next question at this point
    /// ([`switching`](OdeSystem::switching)) and the metrics' ([`signals`](LoopSystem::signals)).
    #[inline(always)]
    fn rhs_kept(&self, t: f64, y: &[f64; STATES], _mode: Mode) -> [f64; STATES] {
        self.derivatives(t, y, true)
    }

    /// The pose (x, y, heading): its size says where the robot is and how
    /// often it has turned, not how precisely it must be known, so its
    /// error is held to the absolute tolerance. Under ode45's relative
    /// rule the heading's tolerance grows with every turn of a closed
    /// reference (1e-3 of 8 rad after one period of the circle, of 500 rad
    /// after 1,000 s), and the position's with the distance from the
    /// origin, both far past the errors the metrics integrate.
    fn is_absolute(&self, i: usize) -> bool {
        i <= index::THETA
    }

    fn switching(&self, t: f64, y: &[f64; STATES]) -> Option<f64> {
        let last = self.last.get();
        if last.matches(t, y) {
            return last.margin;
        }
        let e = self.errors(t, y);
        self.margin(self.command(t, &e, y)?)
    }
}
