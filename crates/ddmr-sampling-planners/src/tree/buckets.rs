//! Uniform square buckets over an RRT* tree's points ([`NeighbourBuckets`]), for the
//! neighbourhood of a new node: every point within a radius of it, or its
//! `k` nearest (k-nearest RRT*).
//!
//! Ours rather than the k-d tree (kiddo) that answers the tree's other
//! query, for speed: these queries lie next to the tree (a new node is at
//! most one connection distance from its nearest node), where the buckets read
//! only the few buckets around the query, without a k-d tree's descent
//! and, for the `k` nearest, without its binary heap (which took more than
//! half of k-nearest RRT*'s time). The nearest node to a uniform sample,
//! which may lie far from every node, stays with the k-d tree: there a
//! query visits many empty buckets (measured: RRT 8 % slower with it).
//!
//! The answers are exact and do not depend on the bucket layout or on the
//! guesses: a point is in a radius query's answer when its squared distance
//! (`0 + dx^2 + dy^2`, as kiddo's `SquaredEuclidean` computed it, so the
//! answers are the same) is at most the squared radius, and the `k` nearest
//! are the `k` smallest by squared distance and then by index.
//!
//! Each bucket holds its points' coordinates and indices contiguously, so a
//! query streams through them instead of chasing links. The buckets are
//! rebuilt with four times the buckets whenever the points outnumber its
//! buckets four to one, or one bucket holds more than [`CROWDED`] points
//! while there are fewer than two buckets per point (at most
//! [`MAX_BUCKETS`]), which keeps few points per bucket at any size and
//! where points cluster, at an amortised constant cost per insert.
//! The buckets' extent covers the map's rectangle and grows (with a rebuild)
//! to take any point outside it.

/// Buckets of the first layout.
const FIRST_BUCKETS: usize = 16;

/// Points per bucket, on average, above which the buckets are rebuilt finer.
const MAX_LOAD: usize = 4;

/// Points in one bucket above which the buckets are rebuilt finer, while
/// there are fewer than two buckets per point.
const CROWDED: usize = 16;

/// The most buckets a layout has (24 MiB of empty buckets, reached at four
/// million points): beyond it, buckets just fill up.
pub(crate) const MAX_BUCKETS: usize = 1 << 20;

/// Squared distance as kiddo's `SquaredEuclidean` computes it (the same
/// bits, so the answers match a k-d tree query's).
#[inline]
pub(crate) fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    let dx = a[0] - b[0];
    let dy = a[1] - b[1];
    0.0 + dx * dx + dy * dy
}

/// The neighbour buckets: a uniform layout of square buckets over the plane.
#[derive(Debug, Clone)]
pub(crate) struct NeighbourBuckets {
    /// Lower-left corner of the extent.
    lo: [f64; 2],
    /// Bucket side, metres (positive, finite).
    side: f64,
    /// Buckets per row and per column (each at least 1).
    n: [usize; 2],
    /// Each bucket's points, row-major.
    buckets: Vec<Vec<Entry>>,
    /// Points held.
    len: usize,
    /// [`NeighbourBuckets::nearest_k`]'s guess of the density of points around its
    /// queries, per square metre (0 until the first query).
    density: f64,
}

/// A point in a bucket.
#[derive(Debug, Clone, Copy)]
struct Entry {
    p: [f64; 2],
    id: u32,
}

impl NeighbourBuckets {
    /// Empty buckets over the rectangle at `lo` of size `span`.
    pub(crate) fn new(lo: [f64; 2], span: [f64; 2]) -> Self {
        let mut g = Self {
            lo,
            side: 1.0,
            n: [1, 1],
            buckets: Vec::new(),
            len: 0,
            density: 0.0,
        };
        g.layout(lo, span, FIRST_BUCKETS);
        g.buckets.resize_with(g.n[0] * g.n[1], Vec::new);
        g
    }

    /// Sets the extent and bucket side for about `buckets` buckets over
    /// the rectangle `lo`, `span` (sanitised: a degenerate or non-finite
    /// rectangle gets a 1 m side).
    fn layout(&mut self, lo: [f64; 2], span: [f64; 2], buckets: usize) {
        let finite = lo.iter().chain(&span).all(|v| v.is_finite());
        let (lo, span) = if finite {
            (lo, [span[0].max(0.0), span[1].max(0.0)])
        } else {
            ([0.0; 2], [1.0; 2])
        };
        let area = span[0] * span[1];
        let mut side = if area > 0.0 {
            (area / buckets as f64).sqrt()
        } else {
            span[0].max(span[1]) / buckets as f64
        };
        if !(side.is_finite() && side > 0.0) {
            side = 1.0;
        }
        // At most MAX_BUCKETS in all: widen the side until the counts fit.
        loop {
            let nx = (span[0] / side).ceil().max(1.0);
            let ny = (span[1] / side).ceil().max(1.0);
            if nx * ny <= MAX_BUCKETS as f64 {
                self.n = [nx as usize, ny as usize];
                break;
            }
            side *= 2.0;
        }
        self.lo = lo;
        self.side = side;
    }

    /// The extent's upper-right corner.
    fn hi(&self) -> [f64; 2] {
        [
            self.lo[0] + self.n[0] as f64 * self.side,
            self.lo[1] + self.n[1] as f64 * self.side,
        ]
    }

    /// Whether `p` lies inside the extent (a NaN coordinate counts as inside:
    /// it lands in bucket 0 and is never within any distance).
    fn covers(&self, p: [f64; 2]) -> bool {
        let hi = self.hi();
        !(p[0] < self.lo[0] || p[1] < self.lo[1] || p[0] > hi[0] || p[1] > hi[1])
    }

    /// The bucket column (or row, `axis` 1) of coordinate `v`, clamped
    /// into the layout (a point on the upper edge, or off it by rounding).
    #[inline]
    fn cell(&self, v: f64, axis: usize) -> usize {
        let c = (v - self.lo[axis]) / self.side;
        // Truncation is the floor for c >= 0 (and `as` saturates); below
        // zero and NaN go to 0. The `min` keeps it in the layout.
        if c >= 0.0 {
            (c as usize).min(self.n[axis] - 1)
        } else {
            0
        }
    }

    /// Puts point `id` at `p` into its bucket; the points it holds now.
    fn link(&mut self, id: usize, p: [f64; 2]) -> usize {
        let b = self.cell(p[1], 1) * self.n[0] + self.cell(p[0], 0);
        self.buckets[b].push(Entry { p, id: id as u32 });
        self.buckets[b].len()
    }

    /// Re-buckets `points` into about `buckets` buckets over an extent
    /// holding the current one and `p`.
    fn rebuild(&mut self, points: &[[f64; 2]], p: [f64; 2], buckets: usize) {
        let hi = self.hi();
        let mut lo = self.lo;
        let mut up = hi;
        if p[0].is_finite() && p[1].is_finite() {
            // Grow past `p` by the current size, so that a run of points
            // walking outward rebuilds only logarithmically often.
            let size = [hi[0] - lo[0], hi[1] - lo[1]];
            for a in 0..2 {
                if p[a] < lo[a] {
                    lo[a] = p[a] - size[a];
                }
                if p[a] > up[a] {
                    up[a] = p[a] + size[a];
                }
            }
        }
        self.layout(lo, [up[0] - lo[0], up[1] - lo[1]], buckets.clamp(1, MAX_BUCKETS));
        // Emptied buckets keep their allocations for the new layout.
        for b in &mut self.buckets {
            b.clear();
        }
        self.buckets.resize_with(self.n[0] * self.n[1], Vec::new);
        for (id, &q) in points.iter().enumerate() {
            self.link(id, q);
        }
    }

    /// Adds point `points[id]` (`id == points.len() - 1`: the tree pushed it
    /// already).
    pub(crate) fn insert(&mut self, points: &[[f64; 2]], id: usize) {
        let p = points[id];
        self.len += 1;
        let buckets = self.buckets.len();
        if points.len() > MAX_LOAD * buckets && buckets < MAX_BUCKETS {
            self.rebuild(points, p, buckets.saturating_mul(MAX_LOAD));
        } else if !self.covers(p) {
            self.rebuild(points, p, buckets);
        } else if self.link(id, p) > CROWDED && buckets < self.len.saturating_mul(2) && buckets < MAX_BUCKETS {
            // Points crowd into part of the map (Informed RRT*'s ellipse):
            // finer buckets, up to two per point.
            self.rebuild(points, p, buckets.saturating_mul(MAX_LOAD));
        }
    }

    /// Appends the [`key`] of every point of the buckets in columns
    /// `x0..=x1` and rows `y0..=y1` (already clamped into the layout) whose
    /// squared distance is at most `r2`.
    #[inline]
    fn scan(&self, q: [f64; 2], r2: f64, [x0, x1, y0, y1]: [usize; 4], out: &mut Vec<u128>) {
        for y in y0..=y1 {
            self.scan_row(q, r2, y, x0, x1, out);
        }
    }

    /// [`NeighbourBuckets::scan`] of columns `x0..=x1` of row `y`.
    #[inline]
    fn scan_row(&self, q: [f64; 2], r2: f64, y: usize, x0: usize, x1: usize, out: &mut Vec<u128>) {
        for bucket in &self.buckets[y * self.n[0] + x0..=y * self.n[0] + x1] {
            for e in bucket {
                let d2 = dist2(q, e.p);
                if d2 <= r2 {
                    out.push(key(d2, e.id));
                }
            }
        }
    }

    /// Appends the [`key`] of every point within `radius` of `q` (squared
    /// distance at most `radius * radius`), scanning in each row of buckets
    /// only the columns the disc reaches there; `false` (with nothing
    /// appended) if the disc covers every bucket.
    fn scan_disc(&self, q: [f64; 2], radius: f64, out: &mut Vec<u128>) -> bool {
        // A margin far above the rounding of the bucket edges, far below a
        // bucket: a point's bucket may differ from its coordinates' by rounding.
        let margin = self.margin(q);
        let reach = radius + margin;
        let (x0, x1) = (self.cell(q[0] - reach, 0), self.cell(q[0] + reach, 0));
        let (y0, y1) = (self.cell(q[1] - reach, 1), self.cell(q[1] + reach, 1));
        if x0 == 0 && y0 == 0 && x1 + 1 == self.n[0] && y1 + 1 == self.n[1] {
            return false;
        }
        let r2 = radius * radius;
        for y in y0..=y1 {
            // The row's distance from `q` across, less the margin, bounds
            // how far along it the disc reaches.
            let bottom = self.lo[1] + y as f64 * self.side;
            let dy = ((bottom - q[1]).max(q[1] - (bottom + self.side)) - margin).max(0.0);
            if dy > reach {
                continue;
            }
            let half = (reach * reach - dy * dy).max(0.0).sqrt() + margin;
            let (a, b) = (self.cell(q[0] - half, 0).max(x0), self.cell(q[0] + half, 0).min(x1));
            if a <= b {
                self.scan_row(q, r2, y, a, b, out);
            }
        }
        true
    }

    /// Every point within `radius` of `q` (squared distance at most
    /// `radius * radius`), as its [`key`], in no particular order,
    /// appended to `out`.
    pub(crate) fn within(&self, q: [f64; 2], radius: f64, out: &mut Vec<u128>) {
        let r2 = radius * radius;
        if r2.is_nan() {
            return;
        }
        if !self.scan_disc(q, radius, out) {
            self.scan(q, r2, [0, self.n[0] - 1, 0, self.n[1] - 1], out);
        }
    }

    /// The slack for rounding in bucket edges near `q`.
    fn margin(&self, q: [f64; 2]) -> f64 {
        1e-9 * (1.0 + self.side + self.lo[0].abs() + self.lo[1].abs() + q[0].abs() + q[1].abs())
    }

    /// The `k` points nearest to `q` (all of them if there are fewer): the
    /// `k` smallest [`key`]s, by squared distance and then by index, in no
    /// particular order, into `out` (cleared first).
    ///
    /// It asks for the points within a radius guessed from the density of
    /// the last answers (the buckets' average density at first), doubling it
    /// until at least `k` are inside: those then include the `k` nearest.
    pub(crate) fn nearest_k(&mut self, q: [f64; 2], k: usize, out: &mut Vec<u128>) {
        out.clear();
        if k == 0 || self.len == 0 {
            return;
        }
        if k >= self.len {
            let all = [0, self.n[0] - 1, 0, self.n[1] - 1];
            self.scan(q, f64::INFINITY, all, out);
            return;
        }
        if !(self.density > 0.0 && self.density.is_finite()) {
            let hi = self.hi();
            self.density = self.len as f64 / ((hi[0] - self.lo[0]) * (hi[1] - self.lo[1]));
        }
        // Radius for k points at the guessed density (points per square metre).
        let mut radius = (k as f64 / (core::f64::consts::PI * self.density)).sqrt();
        loop {
            out.clear();
            if !(radius.is_finite() && self.scan_disc(q, radius, out)) {
                // The disc covers every bucket: take every point.
                out.clear();
                self.scan(q, f64::INFINITY, [0, self.n[0] - 1, 0, self.n[1] - 1], out);
                break;
            }
            if out.len() >= k {
                break;
            }
            radius *= 2.0;
        }
        if out.len() > k {
            out.select_nth_unstable(k - 1);
            out.truncate(k);
        }
        // Learn the density around the answers: what the k-th distance says,
        // blended into the guess (a guess only: the answer is exact anyway).
        let far2 = out.iter().copied().max().map_or(0.0, |m| unkey(m).1);
        if far2 > 0.0 && far2.is_finite() {
            let seen = k as f64 / (core::f64::consts::PI * far2);
            self.density = 0.5 * self.density + 0.5 * seen / 1.5;
        }
    }
}

/// The sort key of a point at squared distance `d2` (non-negative or NaN)
/// with index `id`: a non-negative `f64` orders as its bits, so keys order
/// by distance and then by index.
#[inline]
pub(crate) fn key(d2: f64, id: u32) -> u128 {
    (u128::from(d2.to_bits()) << 32) | u128::from(id)
}

/// The index and the squared distance of a [`key`].
#[inline]
pub(crate) fn unkey(k: u128) -> (u32, f64) {
    (k as u32, f64::from_bits((k >> 32) as u64))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::{Just, prop_oneof};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn filled(points: &[[f64; 2]], lo: [f64; 2], span: [f64; 2]) -> NeighbourBuckets {
        let mut g = NeighbourBuckets::new(lo, span);
        for id in 0..points.len() {
            g.insert(&points[..=id], id);
        }
        g
    }

    /// The `k` smallest keys, sorted.
    fn brute_k(points: &[[f64; 2]], q: [f64; 2], k: usize) -> Vec<u128> {
        let mut all: Vec<u128> = points
            .iter()
            .enumerate()
            .map(|(i, &p)| key(dist2(q, p), i as u32))
            .collect();
        all.sort_unstable();
        all.truncate(k);
        all
    }

    fn sorted(mut v: Vec<u128>) -> Vec<u128> {
        v.sort_unstable();
        v
    }

    #[test]
    fn queries_match_brute_force_inside_outside_and_on_duplicates() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // Points mostly in the 100 x 40 rectangle, some outside it (the
        // buckets must grow), and duplicates (ties broken by index).
        let mut points: Vec<[f64; 2]> = Vec::new();
        for i in 0..3000 {
            let p = if i % 97 == 0 {
                [rng.random_range(-80.0..180.0), rng.random_range(-50.0..90.0)]
            } else if i % 13 == 0 && !points.is_empty() {
                points[rng.random_range(0..points.len())]
            } else {
                [rng.random_range(10.0..110.0), rng.random_range(-5.0..35.0)]
            };
            points.push(p);
        }
        let mut g = filled(&points, [10.0, -5.0], [100.0, 40.0]);
        for _ in 0..400 {
            let q = [rng.random_range(-100.0..200.0), rng.random_range(-60.0..100.0)];
            let r = rng.random_range(0.0..12.0);
            let mut got = Vec::new();
            g.within(q, r, &mut got);
            let want: Vec<u128> = brute_k(&points, q, points.len())
                .into_iter()
                .filter(|&x| unkey(x).1 <= r * r)
                .collect();
            assert_eq!(sorted(got), want);
            // Queries far from the points and near them: the density guess
            // must not matter.
            for k in [1, 2, 36, 5000] {
                let mut got = Vec::new();
                g.nearest_k(q, k, &mut got);
                assert_eq!(sorted(got), brute_k(&points, q, k), "k = {k}, q = {q:?}");
            }
        }
    }

    #[test]
    fn degenerate_rectangles_and_points_on_one_line_work() {
        let points: Vec<[f64; 2]> = (0..500).map(|i| [0.0, f64::from(i) * 0.25]).collect();
        for (lo, span) in [
            ([0.0, 0.0], [0.0, 0.0]),
            ([0.0, 0.0], [f64::NAN, 1.0]),
            ([-1.0, 5.0], [0.0, 200.0]),
        ] {
            let mut g = filled(&points, lo, span);
            let mut got = Vec::new();
            g.nearest_k([0.1, 50.0], 3, &mut got);
            assert_eq!(sorted(got), brute_k(&points, [0.1, 50.0], 3));
            assert!(g.buckets.len() <= MAX_BUCKETS);
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Any finite points (clustered, spread, far outside the declared
        /// rectangle, huge), any query: the answers are the brute-force ones.
        #[test]
        fn answers_are_exact_for_any_points(
            raw in proptest::collection::vec((-1e6f64..1e6, -1e6f64..1e6, 0u8..4), 1..300),
            q in (-2e6f64..2e6, -2e6f64..2e6),
            radius in 0.0f64..1e5,
            k in 1usize..40,
            scale in prop_oneof![Just(1e-3), Just(1.0), Just(1e250)],
        ) {
            // Mode 0: spread; 1: a tight cluster; 2: duplicates of the first; 3: scaled far.
            let points: Vec<[f64; 2]> = raw.iter().map(|&(x, y, mode)| match mode {
                0 => [x, y],
                1 => [x * 1e-6, y * 1e-6],
                2 => [raw[0].0, raw[0].1],
                _ => [x * scale, y * scale],
            }).collect();
            let q = [q.0, q.1];
            let mut g = filled(&points, [-10.0, -10.0], [20.0, 20.0]);
            let mut got = Vec::new();
            g.within(q, radius, &mut got);
            let r2 = radius * radius;
            let want: Vec<u128> = brute_k(&points, q, points.len()).into_iter().filter(|&x| unkey(x).1 <= r2).collect();
            proptest::prop_assert_eq!(sorted(got), want);
            let mut got = Vec::new();
            g.nearest_k(q, k, &mut got);
            proptest::prop_assert_eq!(sorted(got), brute_k(&points, q, k));
        }
    }

    #[test]
    fn the_buckets_get_finer_as_points_arrive() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let points: Vec<[f64; 2]> = (0..20_000)
            .map(|_| [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)])
            .collect();
        let g = filled(&points, [0.0, 0.0], [100.0, 100.0]);
        let load = points.len() as f64 / g.buckets.len() as f64;
        assert!((0.25..=4.0).contains(&load), "load {load}");
    }
}
