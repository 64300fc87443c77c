//! A constant-velocity Kalman filter of one point in the plane.

use ddmr_occupancy_grid::Point;

/// Standard deviation of the velocity of a new track, m/s: a track starts at
/// rest with this uncertainty (faster than any obstacle of the paper's
/// worlds), so its second observation decides its velocity.
pub const INITIAL_VELOCITY_STD: f64 = 2.0;

/// Least standard deviation of a position measurement the filter assumes,
/// metres (a noiseless sensor still gets this much, which keeps the
/// innovation covariance positive).
pub const MIN_MEASUREMENT_STD: f64 = 1e-3;

/// The estimate of one point moving at a constant velocity in the plane:
/// state `(x, y, vx, vy)`, from position measurements.
///
/// The model is the white-acceleration (nearly constant velocity) model: over
/// `dt` seconds the state moves by `F = [[1, dt], [0, 1]]` per axis and gains
/// the process noise `Q = q [[dt³/3, dt²/2], [dt²/2, dt]]` (`q` the spectral
/// density, m²/s³); a measurement is the position plus independent Gaussian
/// noise of variance `r` per axis. The two axes are independent and share
/// `q` and `r`, so the 4 x 4 covariance is block-diagonal with the same
/// 2 x 2 block `[[var(x), cov(x, vx)], [cov(x, vx), var(vx)]]` for both
/// axes; the filter keeps that block once ([`Estimate::covariance`]).
///
/// A track starts at its first measurement with zero velocity, position
/// variance `r` and velocity variance [`INITIAL_VELOCITY_STD`]².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    position: Point,
    velocity: Point,
    /// `[var(pos), cov(pos, vel), var(vel)]` per axis.
    cov: [f64; 3],
    /// Time of the estimate, seconds.
    t: f64,
    /// Time of the last measurement, seconds.
    seen: f64,
}

impl Estimate {
    /// A new track at measurement `z` taken at time `t` with variance `r` per axis.
    pub fn new(z: Point, t: f64, r: f64) -> Self {
        Self {
            position: z,
            velocity: Point::new(0.0, 0.0),
            cov: [r, 0.0, INITIAL_VELOCITY_STD * INITIAL_VELOCITY_STD],
            t,
            seen: t,
        }
    }

    /// The estimated position at [`Estimate::time`].
    pub fn position(&self) -> Point {
        self.position
    }

    /// The estimated velocity, m/s.
    pub fn velocity(&self) -> Point {
        self.velocity
    }

    /// The per-axis covariance block `[[var(x), cov(x, vx)], [cov(x, vx), var(vx)]]`
    /// (the same for the y axis).
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        let [pp, pv, vv] = self.cov;
        [[pp, pv], [pv, vv]]
    }

    /// Time of the estimate, seconds.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Time of the last measurement, seconds.
    pub fn last_seen(&self) -> f64 {
        self.seen
    }

    /// The estimate carried forward to time `t` (no measurement) with process
    /// noise density `q`; unchanged for `t` at or before [`Estimate::time`].
    #[must_use]
    pub fn predicted(&self, t: f64, q: f64) -> Self {
        let dt = t - self.t;
        if dt.is_nan() || dt <= 0.0 {
            return *self;
        }
        let [pp, pv, vv] = self.cov;
        let dt2 = dt * dt;
        Self {
            position: Point::new(
                self.position.x + self.velocity.x * dt,
                self.position.y + self.velocity.y * dt,
            ),
            velocity: self.velocity,
            cov: [
                pp + 2.0 * dt * pv + dt2 * vv + q * dt2 * dt / 3.0,
                pv + dt * vv + q * dt2 / 2.0,
                vv + q * dt,
            ],
            t,
            seen: self.seen,
        }
    }

    /// Carries the estimate to `t` and corrects it with measurement `z` of
    /// variance `r` per axis.
    pub fn update(&mut self, z: Point, t: f64, q: f64, r: f64) {
        *self = self.predicted(t, q);
        let [pp, pv, vv] = self.cov;
        let s = pp + r;
        let (k0, k1) = (pp / s, pv / s);
        let (ex, ey) = (z.x - self.position.x, z.y - self.position.y);
        self.position = Point::new(self.position.x + k0 * ex, self.position.y + k0 * ey);
        self.velocity = Point::new(self.velocity.x + k1 * ex, self.velocity.y + k1 * ey);
        self.cov = [(1.0 - k0) * pp, (1.0 - k0) * pv, vv - k1 * pv];
        self.seen = t;
    }

    /// Normalised estimation error squared of the true state `(p, v)`: the
    /// error weighted by the inverse covariance, summed over both axes
    /// (chi-squared with 4 degrees of freedom for a consistent filter).
    pub fn nees(&self, p: Point, v: Point) -> f64 {
        let [pp, pv, vv] = self.cov;
        let det = pp * vv - pv * pv;
        let axis = |e: f64, f: f64| (vv * e * e - 2.0 * pv * e * f + pp * f * f) / det;
        axis(p.x - self.position.x, v.x - self.velocity.x) + axis(p.y - self.position.y, v.y - self.velocity.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn normal(rng: &mut ChaCha8Rng) -> f64 {
        let u1 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(core::f64::consts::TAU * u2)
    }

    #[test]
    fn noiseless_constant_velocity_converges_to_the_true_velocity() {
        // x(t) = 1 + 0.7 t, y(t) = -2 - 0.4 t, measured every 0.1 s.
        let truth = |t: f64| Point::new(1.0 + 0.7 * t, -2.0 - 0.4 * t);
        let r = MIN_MEASUREMENT_STD * MIN_MEASUREMENT_STD;
        let mut track = Estimate::new(truth(0.0), 0.0, r);
        assert_eq!(track.velocity(), Point::new(0.0, 0.0));
        // The second measurement: the gain on velocity is pv / (pp + r) with
        // pv = dt var0 + q dt²/2 and pp = r + dt² var0 + q dt³/3, so the
        // velocity is the finite difference times pv dt / (pp + r), near 1.
        track.update(truth(0.1), 0.1, 1.0, r);
        let dt = 0.1;
        let var0 = INITIAL_VELOCITY_STD * INITIAL_VELOCITY_STD;
        let pv = dt * var0 + dt * dt / 2.0;
        let pp = r + dt * dt * var0 + dt * dt * dt / 3.0;
        let expected = 0.7 * dt * pv / (pp + r);
        assert!(
            (track.velocity().x - expected).abs() < 1e-12,
            "{:?} vs {expected}",
            track.velocity()
        );
        for k in 2..=40 {
            let t = f64::from(k) * 0.1;
            track.update(truth(t), t, 1.0, r);
        }
        assert!((track.velocity().x - 0.7).abs() < 1e-3, "{:?}", track.velocity());
        assert!((track.velocity().y + 0.4).abs() < 1e-3, "{:?}", track.velocity());
        let p = track.predicted(5.0, 1.0).position();
        assert!((p - truth(5.0)).norm() < 1e-3, "{p:?}");
    }

    /// NEES over 200 fixed seeds: the mean is below the 99.9 % bound of a
    /// chi-squared mean with 4 x 200 degrees of freedom (the model's process
    /// noise exceeds the truth's zero acceleration, so the filter is
    /// conservative), and every error stays within 4.5 reported standard
    /// deviations on each component.
    #[test]
    fn noisy_estimates_are_consistent_with_their_covariance() {
        let sigma = 0.1;
        let r = sigma * sigma;
        let (v, dt) = (Point::new(0.8, -0.3), 0.1);
        let mut total = 0.0;
        let seeds = 200u64;
        for seed in 0..seeds {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let truth = |t: f64| Point::new(3.0 + v.x * t, 4.0 + v.y * t);
            let noisy = |rng: &mut ChaCha8Rng, t: f64| {
                let p = truth(t);
                Point::new(p.x + sigma * normal(rng), p.y + sigma * normal(rng))
            };
            let mut track = Estimate::new(noisy(&mut rng, 0.0), 0.0, r);
            for k in 1..=50 {
                let t = f64::from(k) * dt;
                track.update(noisy(&mut rng, t), t, 1.0, r);
            }
            let [[pp, _], [_, vv]] = track.covariance();
            let (ep, ev) = (track.position() - truth(5.0), track.velocity() - v);
            for e in [ep.x, ep.y] {
                assert!(
                    e.abs() < 4.5 * pp.sqrt(),
                    "seed {seed}: position error {e}, sd {}",
                    pp.sqrt()
                );
            }
            for e in [ev.x, ev.y] {
                assert!(
                    e.abs() < 4.5 * vv.sqrt(),
                    "seed {seed}: velocity error {e}, sd {}",
                    vv.sqrt()
                );
            }
            total += track.nees(truth(5.0), v);
        }
        let mean = total / seeds as f64;
        // chi2(800) / 200 has mean 4 and sd sqrt(2 * 800) / 200 = 0.2.
        assert!(mean < 4.0 + 3.1 * 0.2, "mean NEES {mean}");
        // And not absurdly conservative: the covariance is informative.
        assert!(mean > 0.5, "mean NEES {mean}");
    }

    #[test]
    fn prediction_grows_the_covariance() {
        let t = Estimate::new(Point::new(0.0, 0.0), 1.0, 0.01);
        assert_eq!(t.predicted(0.5, 1.0), t);
        let p = t.predicted(2.0, 1.0);
        let c = p.covariance();
        assert!(c[0][0] > 0.01 && c[1][1] > INITIAL_VELOCITY_STD * INITIAL_VELOCITY_STD);
        assert_eq!(p.time(), 2.0);
        assert_eq!(p.last_seen(), 1.0);
    }
}
