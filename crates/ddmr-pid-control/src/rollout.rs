//! Open-loop rollouts of a differential-drive robot under batches of
//! control sequences, on the lane kernel: the model a sampling-based
//! predictive controller (MPPI) simulates thousands of times per cycle.
//!
//! Every rollout starts at the same pose and applies its own sequence of
//! twists, one per step of `dt` seconds, each limited by the drive's
//! wheel-speed saturation and integrated along the exact arc
//! ([`Integrator::Exact`](ddmr_kinematics::Integrator::Exact), whatever
//! integrator the drive is set to). The heading is kept as a unit vector
//! turned by each step's rotation (renormalised every step), so no angle is
//! wrapped and no libm function is called. Rollouts are packed into passes
//! of [`ROLLOUT_PASS`] lanes compiled for AVX-512, AVX2 or the baseline;
//! the operations are correctly rounded IEEE 754 ones, so a rollout's
//! states are the same bits in any pass width, batch size, thread count and
//! on any x86-64 CPU.

use ddmr_kinematics::{DiffDrive, Pose2};

use crate::ControlError;
use crate::lanes::{Arr, Lanes};
use crate::sim::batch::plant::{PoseLanes, plant_step};

/// Rollouts per lane pass.
pub const ROLLOUT_PASS: usize = 8;

/// Most states (`batch x steps`) a [`RolloutStates`] holds: 2^24, about
/// 16.8 million (four arrays of `f64`, 512 MiB).
pub const MAX_ROLLOUT_STATES: usize = 1 << 24;

/// The states of a batch of rollouts, step-major: the state after step
/// `k` of rollout `i` is at index `k * batch + i` of [`RolloutStates::x`],
/// [`RolloutStates::y`], [`RolloutStates::cos`] and [`RolloutStates::sin`]
/// (position in metres, heading as a unit vector).
#[derive(Debug, Clone, PartialEq)]
pub struct RolloutStates {
    batch: usize,
    steps: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl RolloutStates {
    /// Room for `batch` rollouts of `steps` steps.
    ///
    /// # Errors
    /// [`ControlError::Param`] naming `batch` or `steps` when one is zero,
    /// or `batch` when `batch x steps` overflows or exceeds
    /// [`MAX_ROLLOUT_STATES`].
    pub fn new(batch: usize, steps: usize) -> Result<Self, ControlError> {
        use ddmr_kinematics::validate::{Expected, ParamError};
        for (name, n) in [("batch", batch), ("steps", steps)] {
            if n == 0 {
                return Err(ParamError::new(
                    name,
                    0.0,
                    Expected::AtLeast { min: 1.0 },
                    "a rollout batch needs at least one rollout of at least one step",
                )
                .into());
            }
        }
        let n = batch.checked_mul(steps).filter(|&n| n <= MAX_ROLLOUT_STATES);
        let Some(n) = n else {
            return Err(ParamError::new(
                "batch",
                batch as f64,
                Expected::AtMost {
                    max: (MAX_ROLLOUT_STATES / steps) as f64,
                },
                "batch x steps exceeds 2^24 rollout states; lower the batch or the number of steps",
            )
            .into());
        };
        Ok(Self {
            batch,
            steps,
            x: vec![0.0; n],
            y: vec![0.0; n],
            cos: vec![0.0; n],
            sin: vec![0.0; n],
        })
    }

    /// Rollouts in the batch.
    pub fn batch(&self) -> usize {
        self.batch
    }

    /// Steps per rollout.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// x of every state, metres (`[k * batch + i]`).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// y of every state, metres.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Cosine of every state's heading.
    pub fn cos(&self) -> &[f64] {
        &self.cos
    }

    /// Sine of every state's heading.
    pub fn sin(&self) -> &[f64] {
        &self.sin
    }

    /// Simulates every rollout from `start` under the twists `v` (m/s) and
    /// `omega` (rad/s), step-major as the states (`[k * batch + i]` is
    /// rollout `i`'s twist during step `k`), each held for `dt` seconds.
    ///
    /// # Errors
    /// [`ControlError::WrongLength`] when `v` or `omega` does not hold
    /// `batch x steps` values; [`ControlError::Param`] for a `dt` that is
    /// not positive and finite or a non-finite start.
    pub fn simulate(
        &mut self,
        drive: &DiffDrive,
        start: &Pose2,
        dt: f64,
        v: &[f64],
        omega: &[f64],
    ) -> Result<(), ControlError> {
        crate::error::positive("dt", dt, "the rollout step must be greater than zero (seconds)")?;
        for (name, value) in [("start.x", start.x), ("start.y", start.y), ("start.theta", start.theta)] {
            crate::error::finite(name, value)?;
        }
        let n = self.x.len();
        for (name, got) in [("v", v.len()), ("omega", omega.len())] {
            if got != n {
                return Err(ControlError::WrongLength {
                    name,
                    expected: n,
                    got,
                    hint: "pass one twist per rollout and step, step-major",
                });
            }
        }
        let full = self.batch / ROLLOUT_PASS * ROLLOUT_PASS;
        let mut i = 0;
        while i < full {
            pass_wide(drive, start, dt, v, omega, i, self);
            i += ROLLOUT_PASS;
        }
        for i in full..self.batch {
            run::<f64>(drive, start, dt, v, omega, i, self);
        }
        Ok(())
    }
}

/// [`run`] on [`ROLLOUT_PASS`] lanes, compiled for the best instruction
/// set the CPU has (the same bits in every version: no fused operations).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn pass_wide(
    drive: &DiffDrive,
    start: &Pose2,
    dt: f64,
    v: &[f64],
    omega: &[f64],
    first: usize,
    out: &mut RolloutStates,
) {
    run::<Arr<ROLLOUT_PASS>>(drive, start, dt, v, omega, first, out);
}

/// Rollouts `first..first + L::WIDTH`.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn run<L: Lanes>(
    drive: &DiffDrive,
    start: &Pose2,
    dt: f64,
    v: &[f64],
    omega: &[f64],
    first: usize,
    out: &mut RolloutStates,
) {
    let batch = out.batch;
    let mut pose = PoseLanes::<L>::new(start.x, start.y, start.theta);
    for k in 0..out.steps {
        let at = k * batch + first;
        let (vk, wk) = (L::load(&v[at..]), L::load(&omega[at..]));
        pose = plant_step(drive, &pose, vk, wk, dt, false).renormalised();
        pose.x.store(&mut out.x[at..]);
        pose.y.store(&mut out.y[at..]);
        pose.c.store(&mut out.cos[at..]);
        pose.s.store(&mut out.sin[at..]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_kinematics::{Plant, Twist};

    fn controls(batch: usize, steps: usize) -> (Vec<f64>, Vec<f64>) {
        let n = batch * steps;
        let v = (0..n).map(|j| 0.2 + 0.9 * ((j * 7919) % 101) as f64 / 101.0).collect();
        let w = (0..n)
            .map(|j| -1.5 + 3.0 * ((j * 104_729) % 97) as f64 / 97.0)
            .collect();
        (v, w)
    }

    /// Each rollout is the scalar plant's exact-arc path (within rounding:
    /// the heading is a vector here, an angle there), and its own bits
    /// whatever batch it sits in and whatever lane width runs it.
    #[test]
    fn rollouts_match_the_scalar_plant_and_each_other() {
        let drive = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
        let start = Pose2::new(1.0, -2.0, 0.7);
        let (batch, steps, dt) = (19, 30, 0.05);
        let (v, w) = controls(batch, steps);
        let mut states = RolloutStates::new(batch, steps).unwrap();
        states.simulate(&drive, &start, dt, &v, &w).unwrap();
        for i in 0..batch {
            let mut pose = start;
            let mut alone = RolloutStates::new(1, steps).unwrap();
            let column = |c: &[f64]| (0..steps).map(|k| c[k * batch + i]).collect::<Vec<_>>();
            alone.simulate(&drive, &start, dt, &column(&v), &column(&w)).unwrap();
            for k in 0..steps {
                let at = k * batch + i;
                pose = drive.step(&pose, &drive.saturate_twist(Twist::new(v[at], w[at])), dt);
                assert!((states.x[at] - pose.x).abs() < 1e-12, "{i} {k}");
                assert!((states.y[at] - pose.y).abs() < 1e-12, "{i} {k}");
                assert!((states.cos[at] - libm::cos(pose.theta)).abs() < 1e-12);
                assert!((states.sin[at] - libm::sin(pose.theta)).abs() < 1e-12);
                assert_eq!(states.x[at].to_bits(), alone.x[k].to_bits());
                assert_eq!(states.sin[at].to_bits(), alone.sin[k].to_bits());
            }
        }
    }

    #[test]
    fn sizes_and_inputs_are_validated() {
        assert!(matches!(RolloutStates::new(0, 5), Err(ControlError::Param(e)) if e.name == "batch"));
        assert!(matches!(RolloutStates::new(5, 0), Err(ControlError::Param(e)) if e.name == "steps"));
        assert!(matches!(RolloutStates::new(usize::MAX, 2), Err(ControlError::Param(e)) if e.name == "batch"));
        assert!(RolloutStates::new(MAX_ROLLOUT_STATES / 4 + 1, 4).is_err());
        let mut s = RolloutStates::new(2, 2).unwrap();
        let d = DiffDrive::default();
        let p = Pose2::new(0.0, 0.0, 0.0);
        assert!(matches!(
            s.simulate(&d, &p, 0.1, &[0.0; 3], &[0.0; 4]),
            Err(ControlError::WrongLength { name: "v", .. })
        ));
        assert!(s.simulate(&d, &p, f64::NAN, &[0.0; 4], &[0.0; 4]).is_err());
        assert!(
            s.simulate(&d, &Pose2::new(f64::NAN, 0.0, 0.0), 0.1, &[0.0; 4], &[0.0; 4])
                .is_err()
        );
    }
}
