//! The informed set of Informed RRT* in the plane: the ellipse of the points
//! `x` with `|x - start| + |x - goal| <= c` (Gammell, Srinivasa and
//! Barfoot's prolate hyperspheroid for `n = 2`), and uniform samples of it
//! intersected with the map's rectangle.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::tree::dist;

/// Rejection tries per sample before [`InformedSet::sample`] falls back to
/// a uniform point of the set's bounding box.
pub(crate) const MAX_TRIES: usize = 64;

/// The closed ellipse with foci `f1`, `f2` and transverse (major) diameter
/// `diameter`; its conjugate (minor) diameter is
/// `sqrt(diameter^2 - |f1 - f2|^2)`, zero when the diameter is no longer
/// than the focal distance (the segment between the foci).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ellipse {
    f1: [f64; 2],
    f2: [f64; 2],
    diameter: f64,
    centre: [f64; 2],
    /// Unit vector along the major axis (from `f1` to `f2`).
    axis: [f64; 2],
    /// Semi-major and semi-minor axes.
    a: f64,
    b: f64,
}

impl Ellipse {
    /// The ellipse of the points whose distances to `f1` and `f2` sum to at
    /// most `diameter` (a diameter below the focal distance is raised to it).
    pub(crate) fn new(f1: [f64; 2], f2: [f64; 2], diameter: f64) -> Self {
        let c_min = dist(f1, f2);
        let diameter = diameter.max(c_min);
        let axis = if c_min > 0.0 {
            [(f2[0] - f1[0]) / c_min, (f2[1] - f1[1]) / c_min]
        } else {
            [1.0, 0.0]
        };
        let a = 0.5 * diameter;
        // (d^2 - c^2) as (d - c)(d + c): no cancellation for d close to c.
        let b = 0.5 * ((diameter - c_min) * (diameter + c_min)).sqrt();
        Self {
            f1,
            f2,
            diameter,
            centre: [0.5 * (f1[0] + f2[0]), 0.5 * (f1[1] + f2[1])],
            axis,
            a,
            b,
        }
    }

    /// Semi-major and semi-minor axes.
    #[cfg(test)]
    pub(crate) fn semi_axes(&self) -> (f64, f64) {
        (self.a, self.b)
    }

    /// The area, `pi a b`.
    pub(crate) fn area(&self) -> f64 {
        core::f64::consts::PI * self.a * self.b
    }

    /// Whether `p` is in the closed ellipse (by the sum of focal distances).
    #[inline]
    pub(crate) fn contains(&self, p: [f64; 2]) -> bool {
        dist(p, self.f1) + dist(p, self.f2) <= self.diameter
    }

    /// The point of the ellipse for the point `u` of the unit disc (the
    /// affine map that takes the disc onto the ellipse, so it carries a
    /// uniform distribution to a uniform distribution).
    #[inline]
    pub(crate) fn map_unit_disc(&self, u: [f64; 2]) -> [f64; 2] {
        let (x, y) = (self.a * u[0], self.b * u[1]);
        let [c, s] = self.axis;
        [self.centre[0] + c * x - s * y, self.centre[1] + s * x + c * y]
    }

    /// A uniform sample of the ellipse: a uniform point of the unit disc
    /// (radius `sqrt(u)`, angle `2 pi v`: two draws) mapped onto it.
    #[inline]
    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng) -> [f64; 2] {
        let r = rng.random::<f64>().sqrt();
        let (s, c) = libm::sincos(core::f64::consts::TAU * rng.random::<f64>());
        self.map_unit_disc([r * c, r * s])
    }

    /// The axis-aligned bounding box: lower-left and upper-right corners.
    pub(crate) fn bounding_box(&self) -> ([f64; 2], [f64; 2]) {
        let [c, s] = self.axis;
        let hx = libm::hypot(self.a * c, self.b * s);
        let hy = libm::hypot(self.a * s, self.b * c);
        (
            [self.centre[0] - hx, self.centre[1] - hy],
            [self.centre[0] + hx, self.centre[1] + hy],
        )
    }
}

/// The ellipse intersected with an axis-aligned rectangle, sampled
/// uniformly by rejection from the smaller of two proposals that contain
/// it: the ellipse itself (rejecting points outside the rectangle) or the
/// rectangle cut to the ellipse's bounding box (rejecting points outside
/// the ellipse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InformedSet {
    ellipse: Ellipse,
    /// The rectangle cut to the ellipse's bounding box.
    lo: [f64; 2],
    hi: [f64; 2],
    /// Whether proposals come from the ellipse (else from the box).
    from_ellipse: bool,
}

impl InformedSet {
    /// The part of `ellipse` inside the rectangle `[lo, hi]`; `None` when
    /// the ellipse's bounding box misses the rectangle.
    pub(crate) fn new(ellipse: Ellipse, lo: [f64; 2], hi: [f64; 2]) -> Option<Self> {
        let (elo, ehi) = ellipse.bounding_box();
        let lo = [lo[0].max(elo[0]), lo[1].max(elo[1])];
        let hi = [hi[0].min(ehi[0]), hi[1].min(ehi[1])];
        if !(lo[0] < hi[0] && lo[1] < hi[1]) {
            return None;
        }
        let box_area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
        Some(Self {
            ellipse,
            lo,
            hi,
            from_ellipse: ellipse.area() <= box_area,
        })
    }

    /// An upper bound on the set's area: the smaller of the ellipse's and
    /// the box's.
    pub(crate) fn area_bound(&self) -> f64 {
        let box_area = (self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1]);
        self.ellipse.area().min(box_area)
    }

    /// The ellipse.
    #[cfg(test)]
    pub(crate) fn ellipse(&self) -> &Ellipse {
        &self.ellipse
    }

    /// Whether `p` is in the set.
    #[cfg(test)]
    pub(crate) fn contains(&self, p: [f64; 2]) -> bool {
        self.in_box(p) && self.ellipse.contains(p)
    }

    #[inline]
    fn in_box(&self, p: [f64; 2]) -> bool {
        p[0] >= self.lo[0] && p[0] <= self.hi[0] && p[1] >= self.lo[1] && p[1] <= self.hi[1]
    }

    #[inline]
    fn in_box_sample(&self, rng: &mut ChaCha8Rng) -> [f64; 2] {
        let u: f64 = rng.random();
        let v: f64 = rng.random();
        [
            self.lo[0] + (self.hi[0] - self.lo[0]) * u,
            self.lo[1] + (self.hi[1] - self.lo[1]) * v,
        ]
    }

    /// A uniform sample of the set, by at most [`MAX_TRIES`] rejection
    /// tries; if all are rejected (the set is a sliver of its proposal), a
    /// uniform point of the box, which contains the set, so no point that
    /// could improve the solution is ever excluded.
    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng) -> [f64; 2] {
        for _ in 0..MAX_TRIES {
            if self.from_ellipse {
                let p = self.ellipse.sample(rng);
                if self.in_box(p) {
                    return p;
                }
            } else {
                let p = self.in_box_sample(rng);
                if self.ellipse.contains(p) {
                    return p;
                }
            }
        }
        self.in_box_sample(rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use rand::SeedableRng;

    fn rng(seed: u64) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(seed)
    }

    #[test]
    fn axes_follow_the_cost() {
        let e = Ellipse::new([0.0, 0.0], [8.0, 0.0], 10.0);
        let (a, b) = e.semi_axes();
        assert_abs_diff_eq!(a, 5.0, epsilon = 1e-12);
        assert_abs_diff_eq!(b, 3.0, epsilon = 1e-12);
        assert_abs_diff_eq!(e.area(), core::f64::consts::PI * 15.0, epsilon = 1e-12);
        // The vertices and co-vertices are on the boundary.
        for p in [[-1.0, 0.0], [9.0, 0.0], [4.0, 3.0], [4.0, -3.0]] {
            assert!(e.contains(p) || (dist(p, [0.0, 0.0]) + dist(p, [8.0, 0.0]) - 10.0).abs() < 1e-12);
            // Pushed 1 % outwards from the centre (4, 0): outside.
            assert!(!e.contains([4.0 + 1.01 * (p[0] - 4.0), 1.01 * p[1]]));
            assert!(e.contains([4.0 + 0.99 * (p[0] - 4.0), 0.99 * p[1]]));
        }
        // A diameter below the focal distance is the segment between the foci.
        let flat = Ellipse::new([1.0, 1.0], [4.0, 5.0], 4.0);
        assert_eq!(flat.semi_axes().1, 0.0);
        assert!(flat.contains([2.5, 3.0]));
        let rot = Ellipse::new([1.0, 1.0], [4.0, 5.0], 7.0);
        let (lo, hi) = rot.bounding_box();
        let mut r = rng(1);
        for _ in 0..2000 {
            let p = rot.sample(&mut r);
            assert!(p[0] >= lo[0] - 1e-12 && p[0] <= hi[0] + 1e-12 && p[1] >= lo[1] - 1e-12 && p[1] <= hi[1] + 1e-12);
        }
    }

    #[test]
    fn every_sample_lies_in_the_ellipse() {
        let mut r = rng(2);
        for (f2, d) in [
            ([10.0, 0.0], 10.0001),
            ([3.0, 4.0], 9.0),
            ([-2.0, 7.0], 30.0),
            ([0.0, 0.0], 2.0),
        ] {
            let e = Ellipse::new([0.0, 0.0], f2, d);
            for _ in 0..20_000 {
                let p = e.sample(&mut r);
                assert!(
                    dist(p, [0.0, 0.0]) + dist(p, f2) <= d * (1.0 + 1e-12),
                    "{p:?} for {f2:?} {d}"
                );
            }
        }
    }

    /// Pearson's chi-square over `bins` equally likely cells; with 19
    /// degrees of freedom the 99.9 % quantile is 43.8.
    fn chi_square(counts: &[usize], n: usize) -> f64 {
        let expected = n as f64 / counts.len() as f64;
        counts.iter().map(|&c| (c as f64 - expected).powi(2) / expected).sum()
    }

    #[test]
    fn samples_are_uniform_over_the_ellipse() {
        // Map each sample back to the unit disc: uniform there means the
        // squared radius and the angle are independent and uniform, so the
        // 4 x 5 cells (quarter of the angle, fifth of the squared radius)
        // are equally likely.
        let e = Ellipse::new([1.0, 2.0], [7.0, -1.0], 9.0);
        let (a, b) = e.semi_axes();
        let (c, s) = (e.axis[0], e.axis[1]);
        let n = 200_000;
        let mut counts = [0usize; 20];
        let mut r = rng(3);
        for _ in 0..n {
            let p = e.sample(&mut r);
            let (dx, dy) = (p[0] - e.centre[0], p[1] - e.centre[1]);
            let (u, v) = ((c * dx + s * dy) / a, (-s * dx + c * dy) / b);
            let r2 = (u * u + v * v).min(1.0 - 1e-15);
            let quarter = ((libm::atan2(v, u) + core::f64::consts::PI) / core::f64::consts::FRAC_PI_2).floor() as usize;
            counts[quarter.min(3) * 5 + (r2 * 5.0) as usize] += 1;
        }
        let chi = chi_square(&counts, n);
        assert!(chi < 43.8, "chi-square {chi}: {counts:?}");
    }

    #[test]
    fn the_cut_set_is_sampled_uniformly_from_either_proposal() {
        // The ellipse x^2 / 25 + y^2 / 9 <= 1 (foci at -4 and 4, diameter 10)
        // cut at x <= 3 by the rectangle: the kept area fraction has the
        // closed form (pi + 2 (asin t + t sqrt(1 - t^2))) / (2 pi), t = 3/5,
        // and the samples' share beyond x = 0 is (area of the right part) /
        // (kept area).
        let e = Ellipse::new([-4.0, 0.0], [4.0, 0.0], 10.0);
        let t: f64 = 0.6;
        let half = core::f64::consts::FRAC_PI_2 * 15.0; // each half of the ellipse
        let right = 15.0 * (libm::asin(t) + t * (1.0 - t * t).sqrt()); // 0 <= x <= 3
        let want = right / (half + right);
        for (lo, hi, from_ellipse) in [([-20.0, -20.0], [3.0, 20.0], true), ([-5.0, -1.0], [3.0, 1.0], false)] {
            let set = InformedSet::new(e, lo, hi).unwrap();
            assert_eq!(set.from_ellipse, from_ellipse);
            let mut r = rng(4);
            let n = 100_000;
            let mut beyond = 0usize;
            let mut in_band = 0usize;
            for _ in 0..n {
                let p = set.sample(&mut r);
                assert!(set.contains(p), "{p:?}");
                beyond += usize::from(p[0] > 0.0);
                in_band += usize::from(p[1].abs() <= 1.0);
            }
            if from_ellipse {
                let got = beyond as f64 / n as f64;
                // Binomial standard deviation about 0.0016; allow five.
                assert!((got - want).abs() < 0.008, "{got} vs {want}");
                assert!(in_band < n);
            } else {
                // Inside the band |y| <= 1 only: every sample is there.
                assert_eq!(in_band, n);
            }
        }
        assert!(InformedSet::new(e, [6.0, 0.0], [8.0, 1.0]).is_none());
    }

    #[test]
    fn a_sliver_falls_back_to_its_bounding_box() {
        // An ellipse barely wider than its major axis, cut to a thin box
        // along a tilted axis: most proposals miss, yet every sample lies
        // in the box, and the same seed gives the same samples.
        let e = Ellipse::new([0.0, 0.0], [100.0, 100.0], 141.43);
        let set = InformedSet::new(e, [49.0, 50.9], [51.0, 51.0]).unwrap();
        let (mut r1, mut r2) = (rng(5), rng(5));
        for _ in 0..1000 {
            let p = set.sample(&mut r1);
            assert!(set.in_box(p));
            assert_eq!(p, set.sample(&mut r2));
        }
        assert_eq!(set.ellipse().semi_axes().0, 0.5 * 141.43);
    }
}
