//! The unsafe spans of the cells of a block side by side, one lane per
//! cell: each of the block's steps is tested against every cell at once,
//! and a disc's step without a restart is refined for all of them in the
//! same pass, so the distances, square roots and speed cones of the 16
//! cells are computed together (vectorised where the CPU allows: the same
//! operations in the same order per lane as one cell at a time, so the same
//! bits); so is a disc's step with a restart. A step of another shape, or a
//! disc's without a restart whose speed bound is not positive and finite,
//! is refined one lane at a time by [`Timeline::step_span_at`].

use ddmr_occupancy_grid::Point;

use super::{CLOCK_SAMPLES, Step, Timeline};

/// The cells of a block: 4 x 4.
pub(in crate::sipp) const LANES: usize = 16;

/// The cells of a block side by side: their centres and the first step
/// each needs (`u32::MAX` for a lane without a cell: it takes no step).
#[derive(Debug, Clone, Copy)]
pub(in crate::sipp) struct Lanes {
    pub(in crate::sipp) x: [f64; LANES],
    pub(in crate::sipp) y: [f64; LANES],
    pub(in crate::sipp) first: [u32; LANES],
}

/// The span each lane is merging: where it starts and ends, and whether
/// the lane has one.
struct Runs {
    lo: [f64; LANES],
    hi: [f64; LANES],
    on: [bool; LANES],
}

impl Runs {
    /// Pushes every lane's span and leaves the lanes without one.
    fn flush(&mut self, out: &mut [Vec<(f64, f64)>; LANES]) {
        for (l, out) in out.iter_mut().enumerate() {
            if self.on[l] {
                out.push((self.lo[l], self.hi[l]));
            }
        }
        self.on = [false; LANES];
    }

    /// Merges each lane's span `(lo[l], hi[l])` (for the lanes `some`) into
    /// its run when it starts before the run ends; otherwise pushes the run
    /// and starts a new one.
    #[inline(always)]
    // Negated comparisons: a NaN bound merges as the reference's does.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn merge(
        &mut self,
        some: &[bool; LANES],
        lo: &[f64; LANES],
        hi: &[f64; LANES],
        out: &mut [Vec<(f64, f64)>; LANES],
    ) {
        let mut apart = [false; LANES];
        let mut any = false;
        for l in 0..LANES {
            apart[l] = some[l] & self.on[l] & !(lo[l] <= self.hi[l]);
            any |= apart[l];
        }
        if any {
            for (l, out) in out.iter_mut().enumerate() {
                if apart[l] {
                    out.push((self.lo[l], self.hi[l]));
                }
            }
        }
        for l in 0..LANES {
            let join = self.on[l] & (lo[l] <= self.hi[l]);
            let (a, b) = if join {
                (self.lo[l], self.hi[l].max(hi[l]))
            } else {
                (lo[l], hi[l])
            };
            self.lo[l] = if some[l] { a } else { self.lo[l] };
            self.hi[l] = if some[l] { b } else { self.hi[l] };
            self.on[l] |= some[l];
        }
    }
}

impl Timeline<'_> {
    /// Pushes into `out[l]` the unsafe spans of lane `l`'s cell, as
    /// [`unsafe_spans`](Self::unsafe_spans) finds them for its centre, its
    /// first step and the block's `steps`, for every lane at once; `false`
    /// when the wall-time limit passed (looked at every [`CLOCK_SAMPLES`]
    /// steps), with `out` partly filled.
    pub(super) fn block_spans(
        &self,
        lanes: &Lanes,
        reach: f64,
        steps: &[Step],
        out: &mut [Vec<(f64, f64)>; LANES],
    ) -> bool {
        block_spans(self, lanes, reach, steps, out)
    }
}

/// [`Timeline::block_spans`], compiled for the best instruction set the
/// CPU has.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx", "x86_64+avx2+avx"))]
// The lanes are indexed side by side so the loops vectorise; negated
// comparisons give NaN the reference's answer.
#[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
fn block_spans(
    timeline: &Timeline<'_>,
    lanes: &Lanes,
    reach: f64,
    steps: &[Step],
    out: &mut [Vec<(f64, f64)>; LANES],
) -> bool {
    let mut runs = Runs {
        lo: [0.0; LANES],
        hi: [0.0; LANES],
        on: [false; LANES],
    };
    let mut track = u32::MAX;
    // Every lane's distance at the end of the last step refined in lanes,
    // and that step's track and end sample.
    let mut carried = [0.0; LANES];
    let mut carried_at = None;
    let (mut lo, mut hi, mut some) = ([0.0; LANES], [0.0; LANES], [false; LANES]);
    for (i, &step) in steps.iter().enumerate() {
        if i % CLOCK_SAMPLES == CLOCK_SAMPLES - 1 && timeline.late() {
            return false;
        }
        let k = step.track();
        if k != track {
            runs.flush(out);
            track = k;
        }
        let mut d2 = [0.0; LANES];
        let mut near = [false; LANES];
        let mut any = false;
        for l in 0..LANES {
            let (dx, dy) = (lanes.x[l] - step.x, lanes.y[l] - step.y);
            d2[l] = dx * dx + dy * dy;
            near[l] = (step.j >= lanes.first[l]) & !(d2[l] > step.lim2);
            any |= near[l];
        }
        if !any {
            continue;
        }
        let j = step.j as usize;
        let t = &timeline.tracks[k as usize];
        let restart = step.restart();
        if !(t.disc && (restart || (t.v > 0.0 && t.v.is_finite()))) {
            for l in 0..LANES {
                some[l] = false;
                if near[l]
                    && let (Some((a, b)), _) =
                        timeline.step_span_at(step, Point::new(lanes.x[l], lanes.y[l]), reach, None)
                {
                    (lo[l], hi[l], some[l]) = (a, b, true);
                }
            }
            carried_at = None;
            runs.merge(&some, &lo, &hi, out);
            continue;
        }
        let (sa, sb) = (t.samples[j], t.samples[j + 1]);
        let (ta, tb) = (timeline.time(j), timeline.time(j + 1));
        let last = j + 1 == timeline.n;
        let mut da = [0.0; LANES];
        if carried_at == Some((k, step.j)) {
            da = carried;
        } else {
            for l in 0..LANES {
                let (dx, dy) = (lanes.x[l] - sa.p.x, lanes.y[l] - sa.p.y);
                da[l] = (dx * dx + dy * dy).sqrt() - t.radius - sa.growth;
            }
        }
        for l in 0..LANES {
            let (dx, dy) = (lanes.x[l] - sb.p.x, lanes.y[l] - sb.p.y);
            carried[l] = (dx * dx + dy * dy).sqrt() - t.radius - sb.growth;
        }
        carried_at = Some((k, step.j + 1));
        if restart {
            // Unsafe whole unless the obstacle stays beyond the reach at
            // both samples and at its restart point (its bounding circle
            // there, grown to its size at the step's end), less its travel.
            let travel = t.v * timeline.dt;
            for l in 0..LANES {
                let (dx, dy) = (lanes.x[l] - t.jump.x, lanes.y[l] - t.jump.y);
                let jump = (dx * dx + dy * dy).sqrt() - t.jump_radius - sb.growth;
                let low = da[l].min(carried[l]).min(jump);
                lo[l] = ta;
                hi[l] = if last { f64::INFINITY } else { tb };
                some[l] = near[l] & !(low - travel > reach);
            }
            runs.merge(&some, &lo, &hi, out);
            continue;
        }
        for l in 0..LANES {
            let deep = d2[l].sqrt() + t.half_step - t.radius - sa.growth <= reach;
            // Where both speed cones are within the reach.
            let a = ta + ((da[l] - reach) / t.v).max(0.0);
            let b = tb - ((carried[l] - reach) / t.v).max(0.0);
            let whole = deep | a.is_nan() | b.is_nan();
            lo[l] = if whole { ta } else { a };
            hi[l] = if last {
                f64::INFINITY
            } else if whole {
                tb
            } else {
                b
            };
            some[l] = near[l] & (whole | (a <= b));
        }
        runs.merge(&some, &lo, &hi, out);
    }
    runs.flush(out);
    true
}

#[cfg(test)]
mod tests {
    use ddmr_occupancy_grid::{MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, World};
    use proptest::prelude::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::super::testing::{all_steps, world};
    use super::*;

    /// The spans as bits (so `-0.0` and `0.0` differ).
    fn bits(spans: &[(f64, f64)]) -> Vec<(u64, u64)> {
        spans.iter().map(|(a, b)| (a.to_bits(), b.to_bits())).collect()
    }

    /// Checks [`Timeline::block_spans`] against
    /// [`Timeline::unsafe_spans`] lane by lane, bit for bit; the number of
    /// spans found.
    fn check(timeline: &Timeline<'_>, lanes: &Lanes, reach: f64, steps: &[Step]) -> usize {
        let mut out: [Vec<(f64, f64)>; LANES] = std::array::from_fn(|_| Vec::new());
        assert!(timeline.block_spans(lanes, reach, steps, &mut out));
        let mut found = 0;
        for (l, got) in out.iter().enumerate() {
            let p = Point::new(lanes.x[l], lanes.y[l]);
            let mut expected = Vec::new();
            assert!(timeline.unsafe_spans(p, reach, lanes.first[l] as usize, steps, &mut expected));
            assert_eq!(
                bits(got),
                bits(&expected),
                "lane {l} at {p:?}, first step {}",
                lanes.first[l]
            );
            found += expected.len();
        }
        found
    }

    #[test]
    fn lanes_find_each_cells_spans_bit_for_bit() {
        let world = world();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut found = 0;
        for (t0, n) in [(0.4, 150), (0.0, 61), (3.1, 7)] {
            let timeline = Timeline::new(&world, t0, 0.1, n, None).expect("a timeline");
            for reach in [0.2, 0.34, 0.61] {
                let steps = all_steps(&timeline, reach);
                for _ in 0..40 {
                    // Points anywhere on the map, some lanes without a cell.
                    let mut lanes = Lanes {
                        x: std::array::from_fn(|_| rng.random_range(-0.5..6.5)),
                        y: std::array::from_fn(|_| rng.random_range(-0.5..6.5)),
                        first: std::array::from_fn(|_| rng.random_range(0..n as u32 + 2)),
                    };
                    lanes.first[rng.random_range(0..LANES)] = u32::MAX;
                    found += check(&timeline, &lanes, reach, &steps);
                }
            }
        }
        assert!(found > 5000, "{found} spans");
    }

    #[test]
    fn a_lane_without_a_cell_has_no_span() {
        let world = world();
        let timeline = Timeline::new(&world, 0.0, 0.1, 150, None).expect("a timeline");
        let steps = all_steps(&timeline, 0.34);
        let lanes = Lanes {
            x: [3.0; LANES],
            y: [3.0; LANES],
            first: std::array::from_fn(|l| if l % 3 == 0 { u32::MAX } else { 0 }),
        };
        let mut out: [Vec<(f64, f64)>; LANES] = std::array::from_fn(|_| Vec::new());
        assert!(timeline.block_spans(&lanes, 0.34, &steps, &mut out));
        for (l, spans) in out.iter().enumerate() {
            assert_eq!(spans.is_empty(), l % 3 == 0, "lane {l}");
        }
    }

    /// A disc's straight track: from, to, speed, looping (else ping-pong),
    /// growing.
    type Line = ((f64, f64), (f64, f64), f64, bool, bool);

    /// A world of up to four discs on straight tracks, ping-pong or
    /// looping, some growing.
    fn discs(tracks: &[Line]) -> World {
        let grid = OccupancyGrid::new(40, 40, 0.1, Point::origin()).expect("valid grid");
        let mut world = World::new(grid, 0.2).expect("valid radius");
        for &(a, b, v, looping, growing) in tracks {
            let disc = ObstacleShape::disc(0.3).expect("valid radius");
            let policy = if looping {
                MotionPolicy::Loop
            } else {
                MotionPolicy::PingPong
            };
            let o = MovingObstacle::new(disc, Point::new(a.0, a.1), Point::new(b.0, b.1), v)
                .expect("valid motion")
                .with_policy(policy);
            let o = if growing {
                o.with_growth(0.04, 0.5).expect("valid growth")
            } else {
                o
            };
            world.add_obstacle(o);
        }
        world
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn lanes_match_one_cell_at_a_time_on_random_discs(
            tracks in prop::collection::vec(
                ((0.0..4.0f64, 0.0..4.0f64), (0.0..4.0f64, 0.0..4.0f64), 0.05..3.0f64, any::<bool>(), any::<bool>()),
                1..5,
            ),
            t0 in -2.0..5.0f64,
            dt in 0.03..0.4f64,
            n in 1usize..90,
            reach in 0.0..0.8f64,
            points in prop::collection::vec((-0.5..4.5f64, -0.5..4.5f64, 0u32..100), LANES),
        ) {
            let tracks: Vec<_> = tracks.into_iter().filter(|t| libm::hypot(t.0.0 - t.1.0, t.0.1 - t.1.1) > 1e-3).collect();
            let world = discs(&tracks);
            let timeline = Timeline::new(&world, t0, dt, n, None).expect("a timeline");
            let steps = all_steps(&timeline, reach);
            let lanes = Lanes {
                x: std::array::from_fn(|l| points[l].0),
                y: std::array::from_fn(|l| points[l].1),
                first: std::array::from_fn(|l| points[l].2.min(n as u32 + 1)),
            };
            check(&timeline, &lanes, reach, &steps);
        }
    }
}
