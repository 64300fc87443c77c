//! The allocation-free cost functions for optimisers.

use core::any::Any;

use ddmr_kinematics::{DiffDrive, Plant, Pose2, Twist, normalize_angle};

use super::SimConfig;
use super::batch::{self, Law};
use crate::controller::paper_errors;
use crate::{ControlError, Controller, Kanayama, KanayamaGains, Reference, ReferenceSample, TrackingController};

/// The penalty returned by the cost functions for a run that diverges, a
/// gain vector of the wrong length, or non-finite gains.
pub const DIVERGED_COST: f64 = f64::INFINITY;

/// The reference sampled once at every simulation step, so each cost
/// evaluation reads it instead of recomputing trigonometry: `n + 1`
/// samples of 56 bytes, at most [`MAX_TRACE_SAMPLES`](crate::MAX_TRACE_SAMPLES).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SampledReference {
    pub(super) samples: Vec<ReferenceSample>,
    /// Each sample's heading as `(cos, sin)`, for the lane kernel (from
    /// the lanes' own `sin_cos`, the same bits on every CPU).
    pub(super) headings: Vec<(f64, f64)>,
    pub(super) dt: f64,
    pub(super) initial: Pose2,
    pub(super) divergence: f64,
}

impl SampledReference {
    fn new<R: Reference + ?Sized>(reference: &R, config: &SimConfig) -> Result<Self, ControlError> {
        let (t0, n, total) = config.recorded_span(reference)?;
        let mut samples = Vec::new();
        samples
            .try_reserve_exact(total)
            .map_err(|_| ControlError::OutOfMemory { samples: total })?;
        samples.extend((0..=n).map(|k| reference.sample(t0 + k as f64 * config.dt)));
        let mut headings = Vec::new();
        headings
            .try_reserve_exact(total)
            .map_err(|_| ControlError::OutOfMemory { samples: total })?;
        headings.extend(samples.iter().map(|r| {
            let (s, c) = crate::lanes::sin_cos(r.pose.theta);
            (c, s)
        }));
        Ok(Self {
            samples,
            headings,
            dt: config.dt,
            initial: config.initial,
            divergence: config.divergence_distance,
        })
    }

    /// Trapezoidal `∫ (e1² + e2²) dt` of a closed loop whose controller
    /// step `control` returns the command and its two error signals;
    /// `final_errors` gives the errors at the last sample. No allocation.
    #[inline]
    fn ise<P, F, G>(&self, plant: &P, mut control: F, final_errors: G) -> f64
    where
        P: Plant<State = Pose2, Input = Twist> + ?Sized,
        F: FnMut(&Pose2, &ReferenceSample) -> (Twist, f64, f64),
        G: Fn(&Pose2, &ReferenceSample) -> (f64, f64),
    {
        let dt = self.dt;
        let n = self.samples.len() - 1;
        let mut pose = self.initial;
        let mut sum = 0.0;
        for (k, r) in self.samples[..n].iter().enumerate() {
            let (twist, e1, e2) = control(&pose, r);
            let sq = e1 * e1 + e2 * e2;
            sum += if k == 0 { 0.5 * sq } else { sq };
            pose = plant.step(&pose, &twist, dt);
            let next = &self.samples[k + 1].pose;
            let dx = pose.x - next.x;
            let dy = pose.y - next.y;
            let d2 = dx * dx + dy * dy;
            if d2.is_nan() || d2 > self.divergence * self.divergence || !pose.theta.is_finite() {
                return DIVERGED_COST;
            }
        }
        let (e1, e2) = final_errors(&pose, &self.samples[n]);
        sum += 0.5 * (e1 * e1 + e2 * e2);
        let cost = sum * dt;
        if cost.is_finite() { cost } else { DIVERGED_COST }
    }
}

/// The paper's tuning objective: the ISE of eq. 24 (`∫e_d² + ∫e_theta²`)
/// of the [`TrackingController`] with six gains on one reference, ready for
/// any optimiser.
///
/// The reference is sampled once at construction; [`TrackingCost::evaluate`]
/// then runs the closed loop without allocating. The controller is a copy
/// of a template ([`TrackingCost::with_template`]; default: plain PIDs,
/// the configuration's `d_o`, no controller-side wheel limit, so the
/// plant's own limit applies) with the candidate gains. The ISE is the
/// trapezoidal sum over the `n + 1` samples, equal (up to rounding) to
/// `simulate(..).metrics().ise` with the same set-up. Divergence, NaN, or a
/// malformed gain vector cost [`DIVERGED_COST`] (+infinity), the penalty an
/// optimizer ranks last; nothing panics. [`TrackingCost::try_evaluate`]
/// gives the same values for six gains and an error naming both lengths
/// for any other number.
///
/// ```
/// use ddmr::pid_control::{Circle, SimConfig, TrackingCost};
/// use ddmr::kinematics::DiffDrive;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
/// let cost = TrackingCost::new(robot, &Circle::paper(), &SimConfig::default())?;
/// let good = cost.evaluate(&[5.0, 0.0, 0.0, 10.0, 0.0, 0.0]);
/// let poor = cost.evaluate(&[0.2, 0.0, 0.0, 0.5, 0.0, 0.0]);
/// assert!(good < poor);
/// assert_eq!(cost.evaluate(&[f64::NAN; 6]), f64::INFINITY);
/// let objective = cost.as_fn(); // impl Fn(&[f64]) -> f64
/// assert_eq!(objective(&[1.0; 5]), f64::INFINITY); // wrong length
/// assert_eq!(cost.try_evaluate(&[5.0, 0.0, 0.0, 10.0, 0.0, 0.0])?, good);
/// let wrong = cost.try_evaluate(&[1.0; 5]).unwrap_err().to_string();
/// assert!(wrong.contains("needs 6 values, got 5"), "{wrong}");
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingCost<P> {
    plant: P,
    grid: SampledReference,
    template: TrackingController,
}

impl<P: Plant<State = Pose2, Input = Twist> + 'static> TrackingCost<P> {
    /// The cost of tracking `reference` with `plant`, set up by `config`.
    /// The reference is sampled at all `n + 1` times up front.
    ///
    /// # Errors
    /// Those of [`SimConfig::span`]; [`ControlError::TooManySamples`] beyond
    /// [`MAX_TRACE_SAMPLES`](crate::MAX_TRACE_SAMPLES) samples;
    /// [`ControlError::OutOfMemory`] if they cannot be allocated.
    pub fn new<R: Reference + ?Sized>(plant: P, reference: &R, config: &SimConfig) -> Result<Self, ControlError> {
        let standoff = config.standoff.unwrap_or(crate::controller::DEFAULT_STANDOFF);
        let template = TrackingController::new(crate::TrackingGains::ZERO)?.with_standoff(standoff)?;
        Ok(Self {
            plant,
            grid: SampledReference::new(reference, config)?,
            template,
        })
    }

    /// Uses `template`'s PID options, stand-off and drive; only its gains
    /// are replaced at each evaluation.
    #[must_use]
    pub fn with_template(mut self, template: TrackingController) -> Self {
        self.template = template;
        self
    }

    /// Number of simulation steps per evaluation.
    #[must_use]
    pub fn steps(&self) -> usize {
        self.grid.samples.len() - 1
    }

    /// The number of gains [`TrackingCost::evaluate`] takes: 6,
    /// `[kp1, ki1, kd1, kp2, ki2, kd2]` (any other length costs
    /// [`DIVERGED_COST`], and is an error of [`TrackingCost::try_evaluate`]).
    /// An optimizer's search box must have this many dimensions; with the
    /// `metaheuristics` feature, `ddmr_metaheuristics::Objective::dim`
    /// states it (as `Some(6)`), so a wrong box is an error, not a run on a
    /// cost that is infinite everywhere.
    #[must_use]
    pub const fn gain_count(&self) -> usize {
        6
    }

    /// [`TrackingCost::evaluate`] for a gain vector of the right length
    /// (the same bits); non-finite gains and divergence still cost
    /// [`DIVERGED_COST`].
    ///
    /// # Errors
    /// [`ControlError::WrongLength`] naming the expected (6) and given
    /// lengths unless `gains` has [`TrackingCost::gain_count`] values.
    pub fn try_evaluate(&self, gains: &[f64]) -> Result<f64, ControlError> {
        crate::TrackingGains::try_from(gains)?;
        Ok(self.evaluate(gains))
    }

    /// The ISE (eq. 24) of `gains` = `[kp1, ki1, kd1, kp2, ki2, kd2]`;
    /// [`DIVERGED_COST`] for a wrong length, non-finite gains or divergence.
    ///
    /// On a [`DiffDrive`] plant this is the lane kernel of
    /// [`TrackingCost::evaluate_batch`] run one lane wide, so the two give
    /// the same bits for the same gains; on other plants it is
    /// [`TrackingCost::evaluate_reference`].
    #[must_use]
    pub fn evaluate(&self, gains: &[f64]) -> f64 {
        if let Some(drive) = lane_plant(&self.plant)
            && let Some(cost) = batch::cost(&self.grid, drive, Law::Tracking(&self.template), gains)
        {
            return cost;
        }
        self.evaluate_reference(gains)
    }

    /// [`TrackingCost::evaluate`] for typed gains.
    #[must_use]
    pub fn evaluate_gains(&self, gains: &crate::TrackingGains) -> f64 {
        self.evaluate(&gains.to_array())
    }

    /// The costs of several gain vectors at once: row `i` of `gains`
    /// (row-major, [`TrackingCost::gain_count`] values per row) into `out[i]`.
    ///
    /// On a [`DiffDrive`] plant with exact integration (the default), the
    /// rows run side by side in SIMD lanes, 16 rows per pass, in a kernel
    /// compiled for AVX-512, AVX2 and the x86-64 baseline and picked at run
    /// time; each row gets exactly the value [`TrackingCost::evaluate`]
    /// gives it, whatever its position, the batch size or the CPU (the
    /// kernel uses only correctly rounded operations, see
    /// docs/architecture.md, "Batched tracking costs"). Its values agree with the
    /// scalar [`TrackingCost::evaluate_reference`] to about 1e-12 relative
    /// on runs that stay stable (the elementary functions differ in the
    /// last bits). On other plants each row is evaluated on its own.
    ///
    /// `out.len()` rows are evaluated; rows missing from `gains` (when it is
    /// shorter than `out.len() * dim`) cost [`DIVERGED_COST`].
    ///
    /// ```
    /// use ddmr::pid_control::{Circle, SimConfig, TrackingCost};
    /// use ddmr::kinematics::DiffDrive;
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
    /// let cost = TrackingCost::new(robot, &Circle::paper(), &SimConfig::default())?;
    /// let gains = [5.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.5, 0.0, 0.0];
    /// let mut out = [0.0; 2];
    /// cost.evaluate_batch(&gains, &mut out);
    /// assert_eq!(out[0], cost.evaluate(&gains[..6]));
    /// assert_eq!(out[1], cost.evaluate(&gains[6..]));
    /// # Ok(()) }
    /// ```
    pub fn evaluate_batch(&self, gains: &[f64], out: &mut [f64]) {
        evaluate_rows(
            self.gain_count(),
            lane_plant(&self.plant).map(|d| (&self.grid, d, Law::Tracking(&self.template))),
            gains,
            out,
            |g| self.evaluate_reference(g),
        );
    }

    /// The ISE by the generic scalar loop, on any plant, with the standard
    /// library's `atan2`, `sin` and `cos`: the reference the lane kernel is
    /// tested against.
    #[must_use]
    pub fn evaluate_reference(&self, gains: &[f64]) -> f64 {
        let Ok(gains) = crate::TrackingGains::try_from(gains) else {
            return DIVERGED_COST;
        };
        let mut ctrl = self.template;
        if ctrl.set_gains(gains).is_err() {
            return DIVERGED_COST;
        }
        let dt = self.grid.dt;
        let standoff = ctrl.standoff();
        self.grid.ise(
            &self.plant,
            |pose, r| {
                let out = ctrl.step(pose, &r.pose, dt);
                (out.twist, out.e_d, out.e_theta)
            },
            |pose, r| paper_errors(pose, &r.pose, standoff),
        )
    }

    /// The cost as a closure `Fn(&[f64]) -> f64` (borrowing `self`).
    pub fn as_fn(&self) -> impl Fn(&[f64]) -> f64 + '_ {
        move |g| self.evaluate(g)
    }
}

/// A tuning objective for [`Kanayama`]'s three gains `[kx, ky, ktheta]`:
/// `∫ |p - p_r|² dt + ∫ wrap(theta_r - theta)² dt`, the ISE of the pose
/// error (Kanayama tracks the reference pose itself, so the paper's `e_d`
/// with its stand-off does not apply). Same conventions as
/// [`TrackingCost`]: allocation-free evaluation, +infinity for divergence,
/// negative or non-finite gains, or a wrong length.
#[derive(Debug, Clone, PartialEq)]
pub struct KanayamaCost<P> {
    plant: P,
    grid: SampledReference,
    template: Kanayama,
}

impl<P: Plant<State = Pose2, Input = Twist> + 'static> KanayamaCost<P> {
    /// The cost of tracking `reference` with `plant`, set up by `config`.
    /// The reference is sampled at all `n + 1` times up front.
    ///
    /// # Errors
    /// Those of [`SimConfig::span`]; [`ControlError::TooManySamples`] beyond
    /// [`MAX_TRACE_SAMPLES`](crate::MAX_TRACE_SAMPLES) samples;
    /// [`ControlError::OutOfMemory`] if they cannot be allocated.
    pub fn new<R: Reference + ?Sized>(plant: P, reference: &R, config: &SimConfig) -> Result<Self, ControlError> {
        Ok(Self {
            plant,
            grid: SampledReference::new(reference, config)?,
            template: Kanayama::new(KanayamaGains::default())?,
        })
    }

    /// Uses `template`'s drive (wheel limit); its gains are replaced.
    #[must_use]
    pub fn with_template(mut self, template: Kanayama) -> Self {
        self.template = template;
        self
    }

    /// The number of gains [`KanayamaCost::evaluate`] takes: 3,
    /// `[kx, ky, ktheta]` (any other length costs [`DIVERGED_COST`], and is
    /// an error of [`KanayamaCost::try_evaluate`]); see
    /// [`TrackingCost::gain_count`].
    #[must_use]
    pub const fn gain_count(&self) -> usize {
        3
    }

    /// [`KanayamaCost::evaluate`] for a gain vector of the right length
    /// (the same bits); negative or non-finite gains and divergence still
    /// cost [`DIVERGED_COST`].
    ///
    /// # Errors
    /// [`ControlError::WrongLength`] naming the expected (3) and given
    /// lengths unless `gains` has [`KanayamaCost::gain_count`] values.
    pub fn try_evaluate(&self, gains: &[f64]) -> Result<f64, ControlError> {
        if gains.len() != self.gain_count() {
            return Err(ControlError::WrongLength {
                name: "Kanayama gains",
                expected: self.gain_count(),
                got: gains.len(),
                hint: "pass [kx, ky, ktheta]",
            });
        }
        Ok(self.evaluate(gains))
    }

    /// The pose ISE of `gains` = `[kx, ky, ktheta]`; on a [`DiffDrive`]
    /// plant by the lane kernel, as [`TrackingCost::evaluate`].
    #[must_use]
    pub fn evaluate(&self, gains: &[f64]) -> f64 {
        if let Some(drive) = lane_plant(&self.plant)
            && let Some(cost) = batch::cost(&self.grid, drive, Law::Kanayama(&self.template), gains)
        {
            return cost;
        }
        self.evaluate_reference(gains)
    }

    /// Several gain vectors at once, as [`TrackingCost::evaluate_batch`]
    /// ([`KanayamaCost::gain_count`] values per row).
    pub fn evaluate_batch(&self, gains: &[f64], out: &mut [f64]) {
        evaluate_rows(
            self.gain_count(),
            lane_plant(&self.plant).map(|d| (&self.grid, d, Law::Kanayama(&self.template))),
            gains,
            out,
            |g| self.evaluate_reference(g),
        );
    }

    /// The pose ISE by the generic scalar loop with the standard library's
    /// elementary functions, as [`TrackingCost::evaluate_reference`].
    #[must_use]
    pub fn evaluate_reference(&self, gains: &[f64]) -> f64 {
        let Ok(arr) = <[f64; 3]>::try_from(gains) else {
            return DIVERGED_COST;
        };
        let Ok(ctrl) = Kanayama::new(KanayamaGains::from(arr)) else {
            return DIVERGED_COST;
        };
        let mut ctrl = ctrl.with_drive(*self.template.drive());
        let dt = self.grid.dt;
        let errors =
            |pose: &Pose2, r: &ReferenceSample| (pose.distance(&r.pose), normalize_angle(r.pose.theta - pose.theta));
        self.grid.ise(
            &self.plant,
            |pose, r| {
                let (e1, e2) = errors(pose, r);
                (ctrl.command(pose, r, dt), e1, e2)
            },
            errors,
        )
    }

    /// The cost as a closure `Fn(&[f64]) -> f64` (borrowing `self`).
    pub fn as_fn(&self) -> impl Fn(&[f64]) -> f64 + '_ {
        move |g| self.evaluate(g)
    }
}

/// The plant as a [`DiffDrive`], the one plant the lane kernel simulates.
fn lane_plant<P: 'static>(plant: &P) -> Option<&DiffDrive> {
    (plant as &dyn Any).downcast_ref::<DiffDrive>()
}

/// `out.len()` rows of `gains` (`dim` values each; missing rows cost
/// [`DIVERGED_COST`]): by the lane kernel when there is one and it knows the
/// plant's integrator, otherwise row by row with `one`.
fn evaluate_rows(
    dim: usize,
    lanes: Option<(&SampledReference, &DiffDrive, Law<'_>)>,
    gains: &[f64],
    out: &mut [f64],
    one: impl Fn(&[f64]) -> f64,
) {
    let rows = out.len().min(gains.len() / dim);
    let (head, tail) = out.split_at_mut(rows);
    tail.fill(DIVERGED_COST);
    if let Some((reference, drive, law)) = lanes
        && batch::costs(reference, drive, law, gains, head)
    {
        return;
    }
    for (g, f) in gains.chunks_exact(dim).zip(head.iter_mut()) {
        *f = one(g);
    }
}
