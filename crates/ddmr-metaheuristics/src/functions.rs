//! Benchmark functions with known optima, for tests and benchmarks.
//!
//! Definitions and standard bounds as in X. Yao, Y. Liu and G. Lin,
//! "Evolutionary programming made faster", IEEE Trans. Evolutionary
//! Computation 3(2), 1999, Table I (f1, f5, f8, f9, f10, f11).

use core::f64::consts::{E, PI};

use crate::{Bounds, OptimizeError};

/// Sphere, `sum x_i^2`; minimum 0 at the origin.
#[must_use]
pub fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// Rosenbrock, `sum 100 (x_{i+1} - x_i^2)^2 + (x_i - 1)^2`; minimum 0 at `(1, ..., 1)`.
/// In one dimension it is 0 everywhere (the sum is empty).
#[must_use]
pub fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2))
        .sum()
}

/// Rastrigin, `10 D + sum (x_i^2 - 10 cos(2 pi x_i))`; minimum 0 at the origin.
#[must_use]
pub fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64 + x.iter().map(|v| v * v - 10.0 * libm::cos(2.0 * PI * v)).sum::<f64>()
}

/// Ackley, `-20 exp(-0.2 sqrt(mean x_i^2)) - exp(mean cos(2 pi x_i)) + 20 + e`;
/// minimum 0 at the origin.
#[must_use]
pub fn ackley(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let sq = x.iter().map(|v| v * v).sum::<f64>() / n;
    let cs = x.iter().map(|v| libm::cos(2.0 * PI * v)).sum::<f64>() / n;
    -20.0 * libm::exp(-0.2 * sq.sqrt()) - libm::exp(cs) + 20.0 + E
}

/// Griewank, `sum x_i^2 / 4000 - prod cos(x_i / sqrt(i)) + 1` (i from 1);
/// minimum 0 at the origin.
#[must_use]
pub fn griewank(x: &[f64]) -> f64 {
    let s = x.iter().map(|v| v * v).sum::<f64>() / 4000.0;
    let p: f64 = x
        .iter()
        .enumerate()
        .map(|(i, v)| libm::cos(v / ((i + 1) as f64).sqrt()))
        .product();
    s - p + 1.0
}

/// Schwefel's problem 2.26, `-sum x_i sin(sqrt(|x_i|))`; minimum
/// `-418.982887... D` at `x_i = 420.968746...` on `[-500, 500]^D`.
#[must_use]
pub fn schwefel_2_26(x: &[f64]) -> f64 {
    -x.iter().map(|v| v * libm::sin(v.abs().sqrt())).sum::<f64>()
}

/// The minimiser of one coordinate of [`schwefel_2_26`] on `[-500, 500]`:
/// the root of `sin(sqrt x) + sqrt(x) cos(sqrt x) / 2 = 0` near 420.97.
pub const SCHWEFEL_ARGMIN: f64 = 420.968_746_359_982;

/// One of the benchmark functions, with its standard bounds and known optimum.
///
/// ```
/// use ddmr::metaheuristics::TestFunction;
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let f = TestFunction::Schwefel226;
/// let (x, value) = f.optimum(2);
/// assert!((f.evaluate(&x) - value).abs() < 1e-9);
/// assert!(f.bounds(2)?.contains(&x));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TestFunction {
    /// [`sphere`] on `[-100, 100]^D`.
    Sphere,
    /// [`rosenbrock`] on `[-30, 30]^D`.
    Rosenbrock,
    /// [`rastrigin`] on `[-5.12, 5.12]^D`.
    Rastrigin,
    /// [`ackley`] on `[-32, 32]^D`.
    Ackley,
    /// [`griewank`] on `[-600, 600]^D`.
    Griewank,
    /// [`schwefel_2_26`] on `[-500, 500]^D`.
    Schwefel226,
}

impl TestFunction {
    /// All six, in declaration order.
    pub const ALL: [Self; 6] = [
        Self::Sphere,
        Self::Rosenbrock,
        Self::Rastrigin,
        Self::Ackley,
        Self::Griewank,
        Self::Schwefel226,
    ];

    /// A short name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Rosenbrock => "rosenbrock",
            Self::Rastrigin => "rastrigin",
            Self::Ackley => "ackley",
            Self::Griewank => "griewank",
            Self::Schwefel226 => "schwefel-2.26",
        }
    }

    /// The function's value at `x`.
    #[must_use]
    pub fn evaluate(self, x: &[f64]) -> f64 {
        match self {
            Self::Sphere => sphere(x),
            Self::Rosenbrock => rosenbrock(x),
            Self::Rastrigin => rastrigin(x),
            Self::Ackley => ackley(x),
            Self::Griewank => griewank(x),
            Self::Schwefel226 => schwefel_2_26(x),
        }
    }

    /// The standard half-width `a` of the box `[-a, a]^D`.
    #[must_use]
    pub fn half_width(self) -> f64 {
        match self {
            Self::Sphere => 100.0,
            Self::Rosenbrock => 30.0,
            Self::Rastrigin => 5.12,
            Self::Ackley => 32.0,
            Self::Griewank => 600.0,
            Self::Schwefel226 => 500.0,
        }
    }

    /// The standard box in `dim` dimensions.
    ///
    /// # Errors
    /// [`OptimizeError::EmptyBounds`] for `dim == 0`.
    pub fn bounds(self, dim: usize) -> Result<Bounds, OptimizeError> {
        Bounds::uniform(dim, -self.half_width(), self.half_width())
    }

    /// The global minimiser and minimum in `dim` dimensions.
    #[must_use]
    pub fn optimum(self, dim: usize) -> (Vec<f64>, f64) {
        match self {
            Self::Rosenbrock => (vec![1.0; dim], 0.0),
            Self::Schwefel226 => {
                let x = vec![SCHWEFEL_ARGMIN; dim];
                let v = schwefel_2_26(&x);
                (x, v)
            }
            _ => (vec![0.0; dim], 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_abs_diff_eq;

    use super::*;

    #[test]
    fn optima_are_zero_where_expected() {
        for f in [TestFunction::Sphere, TestFunction::Rastrigin, TestFunction::Griewank] {
            assert_abs_diff_eq!(f.evaluate(&[0.0; 7]), 0.0, epsilon = 1e-15);
        }
        assert_abs_diff_eq!(ackley(&[0.0; 7]), 0.0, epsilon = 1e-14);
        assert_abs_diff_eq!(rosenbrock(&[1.0; 7]), 0.0, epsilon = 1e-15);
    }

    #[test]
    fn closed_form_values_away_from_the_optimum() {
        // Rastrigin at integer points: cos(2 pi k) = 1, so f = sum k^2.
        assert_abs_diff_eq!(rastrigin(&[1.0, -2.0, 3.0]), 14.0, epsilon = 1e-12);
        // Rosenbrock at the origin: (0 - 1)^2 per term.
        assert_abs_diff_eq!(rosenbrock(&[0.0, 0.0, 0.0]), 2.0, epsilon = 1e-15);
        // Rosenbrock at (-1, 1): 100 * 0 + 4.
        assert_abs_diff_eq!(rosenbrock(&[-1.0, 1.0]), 4.0, epsilon = 1e-15);
        // Griewank at (pi * sqrt(1) ... ): one cos(pi) = -1 factor.
        assert_abs_diff_eq!(griewank(&[PI]), PI * PI / 4000.0 + 2.0, epsilon = 1e-14);
        // Ackley at (1, 1): -20 exp(-0.2) - e + 20 + e.
        assert_abs_diff_eq!(ackley(&[1.0, 1.0]), 20.0 - 20.0 * libm::exp(-0.2f64), epsilon = 1e-12);
    }

    #[test]
    fn schwefel_optimum_matches_the_literature() {
        // -418.9829 D at x_i = 420.9687 (Yao et al. 1999, f8: -12569.5 for D = 30).
        let (x, v) = TestFunction::Schwefel226.optimum(30);
        assert_abs_diff_eq!(v, -418.982_887_272_433_8 * 30.0, epsilon = 1e-8);
        assert_abs_diff_eq!(v, -12_569.486_618, epsilon = 1e-5);
        // It is a stationary point: the one-dimensional derivative vanishes.
        let s = x[0].sqrt();
        assert_abs_diff_eq!(libm::sin(s) + 0.5 * s * libm::cos(s), 0.0, epsilon = 1e-12);
        // And nothing on a dense grid of one coordinate does better.
        let best = (0..=1_000_000)
            .map(|k| -500.0 + 1e-3 * f64::from(k))
            .map(|t| schwefel_2_26(&[t]))
            .fold(f64::INFINITY, f64::min);
        assert!(best >= v / 30.0 - 1e-9, "{best}");
    }

    #[test]
    fn optimum_positions_are_inside_the_bounds() {
        for f in TestFunction::ALL {
            let (x, v) = f.optimum(4);
            assert!(f.bounds(4).expect("valid").contains(&x), "{}", f.name());
            assert_abs_diff_eq!(f.evaluate(&x), v, epsilon = 1e-12);
        }
    }
}
