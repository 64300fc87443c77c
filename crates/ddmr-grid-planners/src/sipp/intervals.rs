//! The safe intervals of a cell: the moving obstacles' predictions over the
//! horizon ([`Timeline`]) and the cell's unsafe spans under them.
//!
//! Each obstacle is sampled at `t_j = t0 + j dt`, `j = 0..=n`. Between two
//! samples its reference point moves at most `v dt` (`v` its speed bound,
//! [`speed_bound`]), so over the step `[t_j, t_j+1]` it stays within `v dt
//! / 2` of the midpoint of its two sampled positions, and its shape within
//! that plus its bounding radius: a circle per step. A circle holds each
//! group of 8 consecutive steps' circles, one each 8 groups', and one all
//! of them (the obstacle's reach over the whole horizon, the broad phase),
//! so a block of cells finds the few steps at which an obstacle comes near
//! it by testing the steps of the groups near it only.
//!
//! A step whose circle comes within the cell's reach (robot radius plus
//! half the cell's diagonal, so the robot anywhere in the cell is covered)
//! is refined with the exact distances `d_j`, `d_j+1` at its two ends
//! ([`MovingObstacle::distance_at`]): the obstacle cannot be nearer at `t`
//! than `d_j - v (t - t_j)` nor than `d_j+1 - v (t_j+1 - t)`, so the span
//! where both bounds are within the reach is unsafe, and the rest of the
//! step is safe. A disc that stays within the reach over a whole step
//! (its centre within `v dt / 2` of the middle of the two samples) makes
//! the step unsafe without refinement: the same span the refinement finds.
//! Steps that end before the earliest time the robot can be in the cell
//! (straight from the start cell's centre at the nominal speed, less half
//! a cell diagonal) are skipped, in the block's scan and per cell; and the
//! steps near a block are copied with their circles, and its cells test
//! them side by side ([`Timeline::block_spans`]).
//!
//! A [`MotionPolicy::Loop`](ddmr_occupancy_grid::MotionPolicy::Loop) line
//! and a [`TrackEnd::Jump`](ddmr_occupancy_grid::TrackEnd::Jump) track jump
//! back to their start at every restart
//! ([`Motion::jumps_between`](ddmr_occupancy_grid::Motion::jumps_between)).
//! A growing obstacle ([`MovingObstacle::with_growth`]) is taken at its
//! size at the end of each step for the circles, and at each sample for
//! the distances.
//! In a step with a restart every position is within `v dt` of one of the
//! two samples or of that jump point, so such a step's circle encloses all
//! three, and it is refined as wholly unsafe or wholly safe by the smallest
//! of the three distances less `v dt`.

mod cache;
mod lanes;
#[cfg(test)]
mod testing;

use std::cmp::Ordering;
use std::time::Instant;

use ddmr_occupancy_grid::{MovingObstacle, Point, World};

pub(super) use cache::{Interval, IntervalCache};

/// The most samples per obstacle (the horizon over the time step).
pub(super) const MAX_SAMPLES: usize = 1 << 20;

/// The most circles over all obstacles, counted as a binary tree over each
/// obstacle's steps would hold (twice the steps rounded up to a power of
/// two): the limit on the predictions' size.
const MAX_CIRCLES: usize = 1 << 26;

/// Samples (and step circles) of one obstacle's prediction computed
/// between two looks at the clock.
const CLOCK_SAMPLES: usize = 4096;

/// An upper bound on how fast `o`'s surface approaches a point, m/s (its
/// motion's speed bound plus its growth rate): the one place the planner
/// reads how fast an obstacle moves.
fn speed_bound(o: &MovingObstacle) -> f64 {
    o.speed_bound()
}

/// Where a jumping `o` jumps to at each restart: a looping line's start, a
/// jumping track's first keyframe.
fn restart_point(o: &MovingObstacle) -> Point {
    match o.motion().as_track().and_then(|t| t.keyframes().first()) {
        Some(k) => Point::new(k.x, k.y),
        None => o.position_at(0.0),
    }
}

/// Whether a distance is beyond the reach (NaN is not).
fn clear(distance: f64, reach: f64) -> bool {
    distance.partial_cmp(&reach) == Some(Ordering::Greater)
}

/// A disc: centre and radius (a negative radius is the empty disc).
#[derive(Debug, Clone, Copy)]
struct Circle {
    x: f64,
    y: f64,
    r: f64,
}

impl Circle {
    const EMPTY: Self = Self {
        x: 0.0,
        y: 0.0,
        r: f64::NEG_INFINITY,
    };

    /// Whether the disc comes within `reach` of `p` (NaN: it may).
    #[inline]
    fn near(&self, p: Point, reach: f64) -> bool {
        let (dx, dy) = (p.x - self.x, p.y - self.y);
        let lim = self.r + reach;
        lim >= 0.0 && (dx * dx + dy * dy).partial_cmp(&(lim * lim)) != Some(Ordering::Greater)
    }

    /// A disc holding the discs of centres `(xs[i], ys[i])` and radii
    /// `rs[i]` (empty without one), a millionth of a millimetre more: the
    /// broad phase of a track, so it may be a little larger than needed, but
    /// not smaller. An infinite or NaN radius or centre makes it infinite.
    fn holding(xs: &[f64], ys: &[f64], rs: &[f64]) -> Self {
        if xs.is_empty() {
            return Self::EMPTY;
        }
        let (mut lo, mut hi) = (Point::new(xs[0], ys[0]), Point::new(xs[0], ys[0]));
        for (&x, &y) in xs.iter().zip(ys) {
            lo = Point::new(lo.x.min(x), lo.y.min(y));
            hi = Point::new(hi.x.max(x), hi.y.max(y));
        }
        let c = Point::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
        let mut r = 0.0f64;
        for ((&x, &y), &q) in xs.iter().zip(ys).zip(rs) {
            let d = (Point::new(x, y) - c).norm() + q;
            r = if d.is_nan() { f64::INFINITY } else { r.max(d) };
        }
        if !(c.x.is_finite() && c.y.is_finite()) {
            r = f64::INFINITY;
        }
        Self {
            x: if c.x.is_finite() { c.x } else { 0.0 },
            y: if c.y.is_finite() { c.y } else { 0.0 },
            r: r * (1.0 + 1e-12) + 1e-9,
        }
    }

    /// A disc holding the points `ps`, grown by `pad`.
    fn around(ps: &[Point], pad: f64) -> Self {
        let (mut lo, mut hi) = (ps[0], ps[0]);
        for p in ps {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let c = Point::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
        let r = ps.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
        Self {
            x: c.x,
            y: c.y,
            r: r + pad,
        }
    }
}

/// A step near a block of cells: its circle's centre and the square of its
/// radius plus the cells' reach (copied, so a cell scans its block's steps
/// in order in memory), its track and flags in `meta` (bit 0:
/// the step may be found unsafe whole without refinement, a disc's step
/// without a restart; bit 1: the step has a restart; the track's index
/// above them), and its index.
#[derive(Debug, Clone, Copy)]
struct Step {
    x: f64,
    y: f64,
    lim2: f64,
    meta: u32,
    j: u32,
}

impl Step {
    /// Whether the step's circle comes within the cells' reach of `p`
    /// ([`Circle::near`] with that reach, whose radius plus reach is not
    /// negative; NaN: it may). The cells of a block test it side by side
    /// in [`Timeline::block_spans`].
    #[cfg(test)]
    fn near(self, p: Point) -> bool {
        let (dx, dy) = (p.x - self.x, p.y - self.y);
        (dx * dx + dy * dy).partial_cmp(&self.lim2) != Some(Ordering::Greater)
    }

    /// The index of the step's track.
    #[inline]
    fn track(self) -> u32 {
        self.meta >> 2
    }

    /// Whether the step has a restart.
    #[inline]
    fn restart(self) -> bool {
        self.meta & 2 == 2
    }

    /// Whether the step is a disc's without a restart.
    #[inline]
    fn whole(self) -> bool {
        self.meta & 1 == 1
    }
}

/// An obstacle at a sample: its reference point and its growth
/// ([`MovingObstacle::growth_at`]).
#[derive(Debug, Clone, Copy)]
struct Sample {
    p: Point,
    growth: f64,
}

/// One obstacle's prediction: its speed bound, the steps with a restart,
/// the steps' circles (side by side: centres and radii) and a circle
/// holding them all.
struct Track {
    obstacle: usize,
    v: f64,
    /// Half the distance the surface may approach in a step, `v dt / 2`.
    half_step: f64,
    /// The bounding radius, and whether the shape is that disc.
    radius: f64,
    disc: bool,
    /// The reference point and the growth at each sample.
    samples: Vec<Sample>,
    /// The restart point ([`restart_point`]) and the obstacle's bounding
    /// radius ([`MovingObstacle::bounding_radius`]), for the steps with a
    /// restart.
    jump: Point,
    jump_radius: f64,
    restarts: Vec<bool>,
    /// The circle of step `j`: centre `(xs[j], ys[j])`, radius `rs[j]`.
    xs: Vec<f64>,
    ys: Vec<f64>,
    rs: Vec<f64>,
    /// A circle holding every step's, and one per group of [`GROUP`]
    /// steps (`j / GROUP`) holding the group's.
    reach: Circle,
    groups: Vec<Circle>,
    /// A circle per [`GROUP`] groups (`j / GROUP / GROUP`) holding their
    /// steps' circles.
    supers: Vec<Circle>,
}

/// The steps of a group: a track's steps are scanned a group at a time,
/// each group's steps only when its circle is near.
const GROUP: usize = 8;

/// The obstacles' predictions over `[t0, t0 + n dt]`.
pub(super) struct Timeline<'w> {
    world: &'w World,
    t0: f64,
    dt: f64,
    n: usize,
    tracks: Vec<Track>,
    /// The planner's wall-time limit, looked at every [`CLOCK_SAMPLES`]
    /// steps of a block's scans as well.
    deadline: Option<Instant>,
}

impl<'w> Timeline<'w> {
    /// The end of the predictions, `t0 + n dt`.
    #[allow(clippy::cast_precision_loss)]
    pub(super) fn end(&self) -> f64 {
        self.t0 + self.n as f64 * self.dt
    }

    /// The predictions of `world`'s obstacles from `t0`, `n` steps of `dt`;
    /// `None` when the deadline passes (checked every [`CLOCK_SAMPLES`]
    /// samples and step circles of each obstacle) or the circles
    /// would exceed [`MAX_CIRCLES`] (the caller checked `n`).
    pub(super) fn new(world: &'w World, t0: f64, dt: f64, n: usize, deadline: Option<Instant>) -> Option<Self> {
        let size = n.checked_next_power_of_two()?;
        let circles = size.checked_mul(2)?.checked_mul(world.obstacles().len())?;
        if circles > MAX_CIRCLES {
            return None;
        }
        let mut tracks = Vec::with_capacity(world.obstacles().len());
        for (index, o) in world.obstacles().iter().enumerate() {
            if deadline.is_some_and(|d| Instant::now() >= d) {
                return None;
            }
            let v = speed_bound(o);
            let v = if v.is_finite() && v >= 0.0 { v } else { f64::INFINITY };
            let big = o.shape().bounding_radius();
            let late = |j: usize| j.is_multiple_of(CLOCK_SAMPLES) && deadline.is_some_and(|d| Instant::now() >= d);
            let mut positions: Vec<Point> = Vec::with_capacity(n + 1);
            let mut samples: Vec<Sample> = Vec::with_capacity(n + 1);
            for j in 0..=n {
                if late(j) {
                    return None;
                }
                let t = t0 + j as f64 * dt;
                let p = o.position_at(t);
                positions.push(p);
                samples.push(Sample {
                    p,
                    growth: o.growth_at(t),
                });
            }
            let jump = restart_point(o);
            let (mut xs, mut ys, mut rs) = (Vec::new(), Vec::new(), Vec::new());
            if xs.try_reserve_exact(n).is_err() || ys.try_reserve_exact(n).is_err() || rs.try_reserve_exact(n).is_err()
            {
                return None;
            }
            let mut restarts = vec![false; n];
            for j in 0..n {
                if late(j) {
                    return None;
                }
                let (a, b) = (positions[j], positions[j + 1]);
                let (ta, tb) = (t0 + j as f64 * dt, t0 + (j + 1) as f64 * dt);
                restarts[j] = o.motion().jumps_between(ta, tb);
                // A growing obstacle is at its largest at the step's end.
                let big = big + o.growth_at(tb);
                let c = if restarts[j] {
                    Circle::around(&[a, b, jump], v * dt + big)
                } else {
                    Circle::around(&[a, b], 0.5 * v * dt + big)
                };
                xs.push(c.x);
                ys.push(c.y);
                rs.push(c.r);
            }
            let reach = Circle::holding(&xs, &ys, &rs);
            let groups = (0..n.div_ceil(GROUP))
                .map(|g| {
                    let at = g * GROUP..((g + 1) * GROUP).min(n);
                    Circle::holding(&xs[at.clone()], &ys[at.clone()], &rs[at])
                })
                .collect();
            let supers = (0..n.div_ceil(GROUP * GROUP))
                .map(|g| {
                    let at = g * GROUP * GROUP..((g + 1) * GROUP * GROUP).min(n);
                    Circle::holding(&xs[at.clone()], &ys[at.clone()], &rs[at])
                })
                .collect();
            tracks.push(Track {
                obstacle: index,
                v,
                half_step: 0.5 * v * dt,
                radius: big,
                disc: o.shape().kind_name() == "disc",
                samples,
                jump,
                jump_radius: o.bounding_radius(),
                restarts,
                xs,
                ys,
                rs,
                reach,
                groups,
                supers,
            });
        }
        Some(Self {
            world,
            t0,
            dt,
            n,
            tracks,
            deadline,
        })
    }

    /// Whether the wall-time limit has passed.
    fn late(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// The time of sample `j`.
    #[inline]
    fn time(&self, j: usize) -> f64 {
        self.t0 + j as f64 * self.dt
    }

    /// Pushes the steps `(track, j)` from step `first` on whose circles come
    /// within `reach` of `p`, track by track, each in time order, but for
    /// those that come within `cell_reach` of no point (a radius plus
    /// `cell_reach` below zero or NaN); `false` when the wall-time limit
    /// passed (looked at every [`CLOCK_SAMPLES`] groups of groups scanned or
    /// steps pushed), with `out` partly filled. The tracks whose circle
    /// holding all their steps' is beyond the reach are skipped, and so are
    /// the groups of groups and the groups of steps whose circle is.
    fn candidates(&self, p: Point, (reach, cell_reach): (f64, f64), first: usize, out: &mut Vec<Step>) -> bool {
        let mut scanned = 0usize;
        for (k, track) in self.tracks.iter().enumerate() {
            if !track.reach.near(p, reach) {
                continue;
            }
            let n = track.xs.len();
            for (u, near) in track.supers.iter().enumerate().skip(first / GROUP / GROUP) {
                scanned += 1;
                if scanned.is_multiple_of(CLOCK_SAMPLES) && self.late() {
                    return false;
                }
                if !near.near(p, reach) {
                    continue;
                }
                let groups = (u * GROUP).max(first / GROUP)..((u + 1) * GROUP).min(track.groups.len());
                for g in groups {
                    if !track.groups[g].near(p, reach) {
                        continue;
                    }
                    for j in (g * GROUP).max(first)..((g + 1) * GROUP).min(n) {
                        let circle = Circle {
                            x: track.xs[j],
                            y: track.ys[j],
                            r: track.rs[j],
                        };
                        if !circle.near(p, reach) {
                            continue;
                        }
                        let lim = circle.r + cell_reach;
                        if lim.is_nan() || lim < 0.0 {
                            continue;
                        }
                        if out.len() % CLOCK_SAMPLES == CLOCK_SAMPLES - 1 && self.late() {
                            return false;
                        }
                        let restart = track.restarts[j];
                        let whole = track.disc && !restart;
                        // Fewer than 2^20 steps and 2^25 obstacles (the circle
                        // cap): exact casts.
                        out.push(Step {
                            x: circle.x,
                            y: circle.y,
                            lim2: lim * lim,
                            meta: ((k as u32) << 2) | (u32::from(restart) << 1) | u32::from(whole),
                            j: j as u32,
                        });
                    }
                }
            }
        }
        true
    }

    /// The first step that ends at or after `t` (less one, so rounding
    /// never drops a step that does).
    fn first_step(&self, t: f64) -> usize {
        let j = ((t - self.t0) / self.dt).floor() - 1.0;
        // NaN and negatives go to 0, large values to the step count.
        #[allow(clippy::cast_precision_loss)]
        let n = self.n as f64;
        if j >= 0.0 { j.min(n) as usize } else { 0 }
    }

    /// Pushes the spans `(lo, hi)` in which some obstacle may come within
    /// `reach` of `p` (`hi` infinite for a span reaching the horizon's end),
    /// from the `steps` that may (those of [`candidates`](Self::candidates)
    /// for a disc holding `p` and its reach, with `reach` their cells'
    /// reach), each obstacle's in time order with touching spans merged;
    /// `false` when the wall-time limit passed (looked at every
    /// [`CLOCK_SAMPLES`] steps), with `out` partly filled. One cell at a
    /// time: the reference of [`block_spans`](Self::block_spans), which
    /// finds the same spans for the cells of a block side by side.
    #[cfg(test)]
    fn unsafe_spans(&self, p: Point, reach: f64, first: usize, steps: &[Step], out: &mut Vec<(f64, f64)>) -> bool {
        let mut merged: Option<(u32, f64, f64)> = None;
        // The distance at the end of the last refined step: the start of
        // the next step of the same track.
        let mut carried: Option<(u32, usize, f64)> = None;
        for (i, &step) in steps.iter().enumerate() {
            if i % CLOCK_SAMPLES == CLOCK_SAMPLES - 1 && self.late() {
                return false;
            }
            let j = step.j as usize;
            if j < first || !step.near(p) {
                continue;
            }
            let k = step.track();
            let da = match carried {
                Some((m, i, d)) if m == k && i == j => Some(d),
                _ => None,
            };
            let (span, db) = self.step_span_at(step, p, reach, da);
            if let Some(db) = db {
                carried = Some((k, j + 1, db));
            }
            let Some((lo, hi)) = span else {
                continue;
            };
            merged = match merged {
                Some((m, a, b)) if m == k && lo <= b => Some((k, a, b.max(hi))),
                Some((_, a, b)) => {
                    out.push((a, b));
                    Some((k, lo, hi))
                }
                None => Some((k, lo, hi)),
            };
        }
        out.extend(merged.map(|(_, a, b)| (a, b)));
        true
    }

    /// The unsafe span of `step` for the point `p` it is near, `reach` the
    /// cell's reach, and the distance at the step's end when it was
    /// computed; `da` is the distance at its start when known. A disc's step
    /// without a restart whose surface stays within the reach over the whole
    /// step (it is within `v dt / 2` of the middle of its samples) is unsafe
    /// whole, as its refinement would find; every other step is refined.
    fn step_span_at(&self, step: Step, p: Point, reach: f64, da: Option<f64>) -> (Option<(f64, f64)>, Option<f64>) {
        let j = step.j as usize;
        let track = &self.tracks[step.track() as usize];
        let deep = step.whole() && {
            // The circle of a step without a restart is centred there.
            let mid = Point::new(step.x, step.y);
            (p - mid).norm() + track.half_step - track.radius - track.samples[j].growth <= reach
        };
        if deep {
            let end = if j + 1 == self.n {
                f64::INFINITY
            } else {
                self.time(j + 1)
            };
            return (Some((self.time(j), end)), None);
        }
        let da = da.unwrap_or_else(|| self.distance(track, p, reach, j));
        let db = self.distance(track, p, reach, j + 1);
        (self.step_span(track, p, reach, (j, step.restart()), da, db), Some(db))
    }

    /// The distance from `p` to `track`'s obstacle at sample `j`: from the
    /// bounding circle (exact for a disc), and for another shape exactly
    /// where that is near.
    #[inline(always)]
    fn distance(&self, track: &Track, p: Point, reach: f64, j: usize) -> f64 {
        let Sample { p: at, growth } = track.samples[j];
        let d = (p - at).norm() - track.radius - growth;
        if track.disc || d > reach + track.v * self.dt {
            d
        } else {
            d.max(self.world.obstacles()[track.obstacle].distance_at(p, self.time(j)))
        }
    }

    /// The unsafe span of step `j` of `track` (with a restart when
    /// `restart`) for the point `p`, from the distances `da`, `db` at its
    /// two ends.
    fn step_span(
        &self,
        track: &Track,
        p: Point,
        reach: f64,
        (j, restart): (usize, bool),
        da: f64,
        db: f64,
    ) -> Option<(f64, f64)> {
        let (ta, tb) = (self.time(j), self.time(j + 1));
        let v = track.v;
        let (lo, hi) = if restart {
            // A lower bound of the distance while the obstacle is at its
            // restart point (its bounding circle there, grown to its size
            // at the step's end).
            let jump = (p - track.jump).norm() - track.jump_radius - track.samples[j + 1].growth;
            let low = da.min(db).min(jump);
            if clear(low - v * self.dt, reach) {
                return None;
            }
            (ta, tb)
        } else if v > 0.0 && v.is_finite() {
            // Where both speed cones are within the reach.
            let lo = ta + ((da - reach) / v).max(0.0);
            let hi = tb - ((db - reach) / v).max(0.0);
            if lo.is_nan() || hi.is_nan() {
                (ta, tb)
            } else if lo <= hi {
                (lo, hi)
            } else {
                return None;
            }
        } else if v.is_infinite() || !clear(da, reach) || !clear(db, reach) {
            (ta, tb)
        } else {
            return None;
        };
        Some((lo, if j + 1 == self.n { f64::INFINITY } else { hi }))
    }
}
