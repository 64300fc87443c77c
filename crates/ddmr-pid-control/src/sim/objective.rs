//! The tracking costs as `metaheuristics` objectives (feature
//! `metaheuristics`): an optimizer hands each iteration's population to
//! [`TrackingCost::evaluate_batch`] / [`KanayamaCost::evaluate_batch`] in
//! one call, and a search box of the wrong dimension is an error.

use ddmr_kinematics::{Plant, Pose2, Twist};
use ddmr_metaheuristics::{Batch, Objective};

use super::{KanayamaCost, TrackingCost};

/// Rows per parallel task: one full SIMD pass of the kernel, so no task
/// pads its rows to a pass.
#[cfg(feature = "parallel")]
const ROWS_PER_TASK: usize = super::batch::PASS;

/// `batch` into `out` with `run` (a cost's `evaluate_batch`), split into
/// tasks of [`ROWS_PER_TASK`] rows on rayon's pool when the batch asks for
/// parallel evaluation and the `parallel` feature is on. A row's value does
/// not depend on its task, so both give the same bits.
///
/// A batch whose rows are not `gains` long gets, row by row, what
/// `evaluate` gives such a point (`evaluate`'s diverged cost), as the
/// trait's rule asks, instead of being read as rows of `gains`.
fn run_batch(
    batch: Batch<'_>,
    out: &mut [f64],
    gains: usize,
    evaluate: &dyn Fn(&[f64]) -> f64,
    run: &(dyn Fn(&[f64], &mut [f64]) + Sync),
) {
    if batch.dim() != gains {
        for (row, o) in batch.positions().chunks(batch.dim().max(1)).zip(out.iter_mut()) {
            *o = evaluate(row);
        }
        return;
    }
    #[cfg(feature = "parallel")]
    if batch.parallel() {
        use rayon::prelude::*;
        let dim = batch.dim();
        batch
            .positions()
            .par_chunks(ROWS_PER_TASK * dim)
            .zip(out.par_chunks_mut(ROWS_PER_TASK))
            .for_each(|(g, o)| run(g, o));
        return;
    }
    run(batch.positions(), out);
}

/// The paper's ISE as an optimizer's objective: six gains, batched.
///
/// ```
/// use ddmr::kinematics::DiffDrive;
/// use ddmr::metaheuristics::{Bounds, Budget, Optimizer, Pso};
/// use ddmr::pid_control::{Circle, SimConfig, TrackingCost};
/// use ddmr::rng::SeedableRng;
/// use ddmr::rng::ChaCha8Rng;
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
/// let config = SimConfig::default().with_duration(5.0)?;
/// let cost = TrackingCost::new(robot, &Circle::paper(), &config)?;
/// let bounds = Bounds::uniform(6, 0.0, 20.0)?;
/// let best = Pso::default().minimize(&cost, &bounds, &Budget::new(8, 5)?, &mut ChaCha8Rng::seed_from_u64(1))?;
/// assert_eq!(best.best_value, cost.evaluate(&best.best_position));
/// let wrong = Bounds::uniform(5, 0.0, 20.0)?;
/// assert!(Pso::default().minimize(&cost, &wrong, &Budget::new(8, 5)?, &mut ChaCha8Rng::seed_from_u64(1)).is_err());
/// # Ok(()) }
/// ```
impl<P> Objective for TrackingCost<P>
where
    P: Plant<State = Pose2, Input = Twist> + Sync + 'static,
{
    fn evaluate(&self, x: &[f64]) -> f64 {
        TrackingCost::evaluate(self, x)
    }

    fn dim(&self) -> Option<usize> {
        Some(TrackingCost::gain_count(self))
    }

    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        let evaluate = |x: &[f64]| TrackingCost::evaluate(self, x);
        let gains = TrackingCost::gain_count(self);
        run_batch(batch, out, gains, &evaluate, &|g, o| {
            TrackingCost::evaluate_batch(self, g, o)
        });
    }
}

/// Kanayama's pose ISE as an optimizer's objective: three gains, batched.
impl<P> Objective for KanayamaCost<P>
where
    P: Plant<State = Pose2, Input = Twist> + Sync + 'static,
{
    fn evaluate(&self, x: &[f64]) -> f64 {
        KanayamaCost::evaluate(self, x)
    }

    fn dim(&self) -> Option<usize> {
        Some(KanayamaCost::gain_count(self))
    }

    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        let evaluate = |x: &[f64]| KanayamaCost::evaluate(self, x);
        let gains = KanayamaCost::gain_count(self);
        run_batch(batch, out, gains, &evaluate, &|g, o| {
            KanayamaCost::evaluate_batch(self, g, o)
        });
    }
}
