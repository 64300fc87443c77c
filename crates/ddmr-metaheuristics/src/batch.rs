//! A whole population handed to an objective at once ([`Batch`]) and the
//! default way to evaluate it, one point at a time ([`evaluate_each`]).

use core::slice::ChunksExact;

use crate::{Objective, OptimizeError};

/// A population of candidates for [`Objective::evaluate_batch`]:
/// [`Batch::len`] points of [`Batch::dim`] coordinates each, stored
/// row-major (point `i` is `positions[i * dim..(i + 1) * dim]`), and whether
/// the caller asked for parallel evaluation.
///
/// Every optimizer of this crate hands each iteration's candidates to its
/// objective as one batch, so an objective that can evaluate several points
/// faster together than one by one (SIMD lanes, a GPU, a vectorised
/// simulator) overrides [`Objective::evaluate_batch`].
///
/// ```
/// use ddmr::metaheuristics::Batch;
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let positions = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
/// let batch = Batch::new(&positions, 2)?;
/// assert_eq!(batch.len(), 3);
/// assert_eq!(batch.row(1), Some(&[3.0, 4.0][..]));
/// assert!(Batch::new(&positions, 4).is_err()); // 6 values are not rows of 4
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Batch<'a> {
    positions: &'a [f64],
    dim: usize,
    parallel: bool,
}

impl<'a> Batch<'a> {
    /// The points of `positions`, `dim` coordinates each, for serial
    /// evaluation ([`Batch::with_parallel`] asks for parallel evaluation).
    ///
    /// # Errors
    /// [`OptimizeError::BatchShape`] when `dim` is zero or does not divide
    /// `positions.len()`.
    pub fn new(positions: &'a [f64], dim: usize) -> Result<Self, OptimizeError> {
        if dim == 0 || !positions.len().is_multiple_of(dim) {
            return Err(OptimizeError::BatchShape {
                values: positions.len(),
                dim,
            });
        }
        Ok(Self {
            positions,
            dim,
            parallel: false,
        })
    }

    /// Asks (`true`) or does not ask for parallel evaluation. Only a request:
    /// [`evaluate_each`] honours it with rayon when this crate's `parallel`
    /// feature is on; an overriding objective decides for itself. Values must
    /// not depend on it.
    #[must_use]
    pub fn with_parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// All coordinates, row-major.
    #[must_use]
    pub fn positions(&self) -> &'a [f64] {
        self.positions
    }

    /// Coordinates per point.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.positions.len() / self.dim
    }

    /// Whether the batch holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Point `i`, if there is one.
    #[must_use]
    pub fn row(&self, i: usize) -> Option<&'a [f64]> {
        let start = i.checked_mul(self.dim)?;
        self.positions.get(start..start.checked_add(self.dim)?)
    }

    /// The points in order.
    pub fn rows(&self) -> ChunksExact<'a, f64> {
        self.positions.chunks_exact(self.dim)
    }

    /// Whether the caller asked for parallel evaluation.
    #[must_use]
    pub fn parallel(&self) -> bool {
        self.parallel
    }
}

/// Evaluates every point of `batch` with [`Objective::evaluate`] into `out`
/// (point `i` into `out[i]`): the default of [`Objective::evaluate_batch`],
/// and the fallback an overriding objective can call for the cases it does
/// not handle itself.
///
/// Serial, or with rayon when the batch asks for it and the `parallel`
/// feature is on; each value is written to its own slot, so both give the
/// same values. When `out` and the batch differ in length, only the first
/// `min(out.len(), batch.len())` points are evaluated and any further
/// entries of `out` are set to `+inf`.
///
/// ```
/// use ddmr::metaheuristics::{Batch, evaluate_each};
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let f = |x: &[f64]| x[0] * x[1];
/// let mut out = [0.0; 2];
/// evaluate_each(&f, Batch::new(&[2.0, 3.0, 4.0, 5.0], 2)?, &mut out);
/// assert_eq!(out, [6.0, 20.0]);
/// # Ok(()) }
/// ```
pub fn evaluate_each<O: Objective + ?Sized>(objective: &O, batch: Batch<'_>, out: &mut [f64]) {
    let n = out.len().min(batch.len());
    let (head, tail) = out.split_at_mut(n);
    tail.fill(f64::INFINITY);
    let positions = &batch.positions[..n * batch.dim];
    #[cfg(feature = "parallel")]
    if batch.parallel {
        use rayon::prelude::*;
        positions
            .par_chunks_exact(batch.dim)
            .zip(head.par_iter_mut())
            .for_each(|(x, f)| *f = objective.evaluate(x));
        return;
    }
    for (x, f) in positions.chunks_exact(batch.dim).zip(head.iter_mut()) {
        *f = objective.evaluate(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_and_shape() {
        let p = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let b = Batch::new(&p, 3).unwrap();
        assert_eq!(b.len(), 2);
        assert!(!b.is_empty());
        assert_eq!(b.rows().collect::<Vec<_>>(), vec![&p[..3], &p[3..]]);
        assert_eq!(b.row(2), None);
        assert_eq!(b.row(usize::MAX), None);
        assert_eq!(
            Batch::new(&p, 0).unwrap_err(),
            OptimizeError::BatchShape { values: 6, dim: 0 }
        );
        assert!(Batch::new(&[], 2).unwrap().is_empty());
    }

    #[test]
    fn a_short_or_long_output_is_filled_not_a_panic() {
        let f = |x: &[f64]| x[0];
        let b = Batch::new(&[1.0, 2.0, 3.0], 1).unwrap();
        let mut long = [0.0; 5];
        evaluate_each(&f, b, &mut long);
        assert_eq!(long, [1.0, 2.0, 3.0, f64::INFINITY, f64::INFINITY]);
        let mut short = [0.0; 2];
        evaluate_each(&f, b, &mut short);
        assert_eq!(short, [1.0, 2.0]);
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn parallel_and_serial_give_the_same_values() {
        let f = |x: &[f64]| x.iter().map(|v| libm::sin(*v)).sum::<f64>();
        let p: Vec<f64> = (0..300).map(|i| f64::from(i) * 0.37).collect();
        let (mut a, mut b) = (vec![0.0; 100], vec![0.0; 100]);
        evaluate_each(&f, Batch::new(&p, 3).unwrap(), &mut a);
        evaluate_each(&f, Batch::new(&p, 3).unwrap().with_parallel(true), &mut b);
        assert_eq!(a, b);
        assert_eq!(a[7], f(&p[21..24]));
    }
}
