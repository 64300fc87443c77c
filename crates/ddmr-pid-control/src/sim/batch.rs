//! The tracking costs on a [`DiffDrive`], several gain vectors per pass in
//! SIMD lanes ([`crate::lanes`]).
//!
//! Each lane runs the same closed loop as the scalar cost: the controller
//! step of [`TrackingController`] or [`Kanayama`] (PIDs with the template's
//! options, the controller's wheel saturation and the anti-windup feedback),
//! the plant's own saturation and integrator, the trapezoidal ISE and the
//! divergence test. The arithmetic differs from the scalar path in the
//! elementary functions (`atan2`, `sin`, `cos` of [`crate::lanes`]), in a
//! few divisions by constants turned into multiplications, and in how the
//! heading is kept: as a unit vector turned by each step's rotation (so the
//! plant takes the sine and cosine of half a step's turn, not of the
//! heading, and `sinc` comes from the same polynomial). The PID's heading
//! error is `atan2` of a cross and a dot product instead of a wrapped
//! angle difference; Kanayama's law takes its error's sine and cosine from
//! the two heading vectors, and its ISE the wrapped difference of the
//! angles, which the plant then keeps as well. Mathematically the same
//! loop; in floating point within 2e-10 relative of the scalar path (PID;
//! 1e-13 for Kanayama) on runs whose cost the model fixes
//! (docs/benchmarks.md). The lanes never interact, so a lane's cost is the
//! same in any lane, batch size or width (`f64` or 16-lane arrays,
//! whichever instruction set runs them), bit for bit.

use ddmr_kinematics::{DiffDrive, Integrator};

use super::cost::Grid;
use crate::controller::{COMMAND_CAP, LINE_OF_SIGHT_MIN_DISTANCE};
use crate::lanes::{Arr, Lanes, atan2, sin_cos, sinc_sin_cos, wrap_angle};
use crate::{DIVERGED_COST, Kanayama, ReferenceSample, TrackingController};
use pid::PidLanes;

/// A pose in lanes, its heading as a unit vector `(cos theta, sin theta)`:
/// the controllers need the heading's cosine and sine or its difference to
/// another angle, so the kernel turns the vector by each step's rotation
/// instead of adding to an angle, wrapping it and taking its sine and
/// cosine again. A controller whose error signal is an angle difference
/// (Kanayama's) also keeps the angle, wrapped into `(-pi, pi]` as the
/// scalar plant keeps it ([`LaneController::ANGLE`]); for the others
/// `theta` stays the start's and is never read.
#[derive(Clone, Copy)]
pub(super) struct PoseLanes<L> {
    x: L,
    y: L,
    c: L,
    s: L,
    theta: L,
}

impl<L: Lanes> PoseLanes<L> {
    /// The pose at `(x, y)` heading `theta` (its cosine and sine from the
    /// lanes' own `sin_cos`, the same bits on every CPU).
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    pub(super) fn new(x: f64, y: f64, theta: f64) -> Self {
        let (s, c) = sin_cos(theta);
        Self {
            x: L::splat(x),
            y: L::splat(y),
            c: L::splat(c),
            s: L::splat(s),
            theta: L::splat(theta),
        }
    }

    /// The heading vector scaled back to unit length by one Newton step
    /// (`(3 - |h|^2) / 2`): rounding lets the length drift by about an
    /// ulp per step, and this leaves it within an ulp or two of 1.
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn renormalised(self) -> Self {
        let k = L::splat(1.5) - L::splat(0.5) * (self.c * self.c + self.s * self.s);
        Self {
            c: self.c * k,
            s: self.s * k,
            ..self
        }
    }
}

/// Steps between two renormalisations of the heading vector.
const RENORMALISE_EVERY: usize = 64;

/// Steps between two tests of whether every lane of a pass has diverged.
const DEAD_CHECK_EVERY: usize = 8;

/// `NaN` lanes.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn is_nan<L: Lanes>(x: L) -> L::Mask {
    L::not(x.eq(x))
}

/// `TrackingController`'s `cap`: NaN to 0, then into ±[`COMMAND_CAP`].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn cap<L: Lanes>(x: L) -> L {
    if !L::any(L::not(x.abs().le(L::splat(COMMAND_CAP)))) {
        return x;
    }
    let c = x.clamp(L::splat(-COMMAND_CAP), L::splat(COMMAND_CAP));
    L::select(is_nan(x), L::splat(0.0), c)
}

/// `saturate(drive, cap(v), cap(omega))` (a controller's last stage), with
/// one test where the two caps and the saturation would take three: when
/// every lane's wheel speeds are within the limit, the command is within
/// [`COMMAND_CAP`] too (for any drive whose limit bounds `|v|` and
/// `|omega|` well below it), so both caps and the saturation pass it
/// unchanged. Otherwise the three run as they are. The same values either
/// way.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn cap_and_saturate<L: Lanes>(drive: &DiffDrive, v: L, omega: L) -> (L, L) {
    if let Some(limit) = drive.max_wheel_speed() {
        let (r, d) = (drive.wheel_radius(), drive.track_width());
        // Wheel speeds within `limit` bound `|v|` by `r limit` and
        // `|omega|` by `2 r limit / d`, up to a few roundings: a factor 2
        // covers them.
        if 2.0 * r * limit < COMMAND_CAP && 4.0 * r * limit / d < COMMAND_CAP {
            let (right, left) = wheel_speeds(drive, v, omega);
            let limit = L::splat(limit);
            // False for NaN lanes, which take the general path.
            let within = L::and(right.abs().le(limit), left.abs().le(limit));
            if !L::any(L::not(within)) {
                return (v, omega);
            }
        }
    }
    saturate(drive, cap(v), cap(omega))
}

/// The right and left wheel speeds of a twist, as `DiffDrive`'s inverse
/// kinematics computes them (the division by the wheel radius as a
/// multiplication by its inverse).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn wheel_speeds<L: Lanes>(drive: &DiffDrive, v: L, omega: L) -> (L, L) {
    let inv_r = L::splat(1.0 / drive.wheel_radius());
    let half = L::splat(0.5) * omega * L::splat(drive.track_width());
    ((v + half) * inv_r, (v - half) * inv_r)
}

/// [`DiffDrive::saturate_twist`] in lanes (the same operations, with the
/// division by the wheel radius as a multiplication by its inverse): a
/// twist within the limit passes unchanged.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn saturate<L: Lanes>(drive: &DiffDrive, v: L, omega: L) -> (L, L) {
    let Some(limit) = drive.max_wheel_speed() else {
        return (v, omega);
    };
    let (r, d) = (drive.wheel_radius(), drive.track_width());
    let (right, left) = wheel_speeds(drive, v, omega);
    let m = right.abs().max_of(left.abs());
    let limit = L::splat(limit);
    let over = m.gt(limit);
    if !L::any(over) {
        return (v, omega);
    }
    let k = limit / L::select(over, m, L::splat(1.0));
    let (right, left) = (right * k, left * k);
    let scaled_v = L::splat(0.5 * r) * (right + left);
    let scaled_omega = L::splat(r / d) * (right - left);
    // Within the limit the twist passes unchanged, as in `saturate_twist`.
    (L::select(over, scaled_v, v), L::select(over, scaled_omega, omega))
}

/// One step of the plant: its own saturation, then the exact arc
/// ([`Integrator::Exact`], the default; the kernel is only run for it, see
/// [`ise_lanes`]): the chord `v dt sinc(phi / 2)` along the heading turned
/// by half the step's rotation `phi = omega dt`, and the heading turned by
/// the other half. With `angle`, the heading angle too, as the scalar
/// plant updates it (`wrap(theta + phi)`).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn plant_step<L: Lanes>(drive: &DiffDrive, p: &PoseLanes<L>, v: L, omega: L, dt: f64, angle: bool) -> PoseLanes<L> {
    let (v, omega) = saturate(drive, v, omega);
    let dtl = L::splat(dt);
    let phi = omega * dtl;
    let half = L::splat(0.5) * phi;
    let (sinc, sh, ch) = sinc_sin_cos(half);
    let chord = v * dtl * sinc;
    let mc = p.c * ch - p.s * sh;
    let ms = p.s * ch + p.c * sh;
    PoseLanes {
        x: p.x + chord * mc,
        y: p.y + chord * ms,
        c: mc * ch - ms * sh,
        s: ms * ch + mc * sh,
        theta: if angle { wrap_angle(p.theta + phi) } else { p.theta },
    }
}

/// The angle from the heading `(c, s)` to the direction `(dx, dy)`, in
/// `[-pi, pi]`: `atan2` of their cross and dot products (the wrapped
/// difference of the two angles, without forming either).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn relative_angle<L: Lanes>(c: L, s: L, dx: L, dy: L) -> L {
    atan2(c * dy - s * dx, c * dx + s * dy)
}

/// A reference sample with its heading's `(cos, sin)`.
#[derive(Clone, Copy)]
pub(super) struct Target<'a> {
    pub(super) sample: &'a ReferenceSample,
    pub(super) heading: (f64, f64),
}

/// A controller in lanes: the command and the two error signals of the ISE.
trait LaneController<L: Lanes> {
    /// Whether the controller reads the heading angle ([`PoseLanes`]'s
    /// `theta`), so the plant must keep it.
    const ANGLE: bool;
    /// One step: `(v, omega, e1, e2)`.
    fn step(&mut self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L, L, L);
    /// The error signals at the last sample.
    fn final_errors(&self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L);
}

/// [`crate::paper_errors`] in lanes: the heading error is the angle from
/// the robot's heading to the line of sight, or to the reference's heading
/// when the reference is closer than [`LINE_OF_SIGHT_MIN_DISTANCE`].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn paper_errors<L: Lanes>(pose: &PoseLanes<L>, r: Target<'_>, standoff: f64) -> (L, L) {
    let dx = L::splat(r.sample.pose.x) - pose.x;
    let dy = L::splat(r.sample.pose.y) - pose.y;
    let d = (dx * dx + dy * dy).sqrt();
    let far = d.gt(L::splat(LINE_OF_SIGHT_MIN_DISTANCE));
    let mut e = relative_angle(pose.c, pose.s, dx, dy);
    if L::any(L::not(far)) {
        let (c, s) = r.heading;
        e = L::select(far, e, relative_angle(pose.c, pose.s, L::splat(c), L::splat(s)));
    }
    (d - L::splat(standoff), e)
}

/// The paper's two-PID controller in lanes.
struct TrackingLanes<L: Lanes> {
    linear: PidLanes<L>,
    angular: PidLanes<L>,
    standoff: f64,
    drive: DiffDrive,
    dt: f64,
    inv_dt: L,
}

impl<L: Lanes> LaneController<L> for TrackingLanes<L> {
    const ANGLE: bool = false;

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn step(&mut self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L, L, L) {
        let (e_d, e_theta) = paper_errors(pose, r, self.standoff);
        let v = self.linear.update(e_d, self.dt, self.inv_dt);
        let omega = self.angular.update(e_theta, self.dt, self.inv_dt);
        let (v, omega) = cap_and_saturate(&self.drive, v, omega);
        self.linear.track_applied(v);
        self.angular.track_applied(omega);
        (v, omega, e_d, e_theta)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn final_errors(&self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L) {
        paper_errors(pose, r, self.standoff)
    }
}

/// Kanayama's controller in lanes, with the pose errors of [`crate::KanayamaCost`].
struct KanayamaLanes<L> {
    gains: [L; 3],
    drive: DiffDrive,
}

/// Distance and wrapped heading error to the reference pose (needs the
/// heading angle: [`LaneController::ANGLE`]).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn pose_errors<L: Lanes>(pose: &PoseLanes<L>, r: Target<'_>) -> (L, L) {
    let dx = L::splat(r.sample.pose.x) - pose.x;
    let dy = L::splat(r.sample.pose.y) - pose.y;
    (
        (dx * dx + dy * dy).sqrt(),
        wrap_angle(L::splat(r.sample.pose.theta) - pose.theta),
    )
}

impl<L: Lanes> LaneController<L> for KanayamaLanes<L> {
    const ANGLE: bool = true;

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn step(&mut self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L, L, L) {
        let (c, s) = (pose.c, pose.s);
        let dx = L::splat(r.sample.pose.x) - pose.x;
        let dy = L::splat(r.sample.pose.y) - pose.y;
        let ex = c * dx + s * dy;
        let ey = -s * dx + c * dy;
        // The heading error's sine and cosine from the two heading vectors,
        // the error itself (for the ISE) from the two angles.
        let (rc, rs) = (L::splat(r.heading.0), L::splat(r.heading.1));
        let se = c * rs - s * rc;
        let ce = c * rc + s * rs;
        let e_theta = wrap_angle(L::splat(r.sample.pose.theta) - pose.theta);
        let [kx, ky, kt] = self.gains;
        let rv = L::splat(r.sample.v);
        let v = rv * ce + kx * ex;
        let omega = L::splat(r.sample.omega) + rv * (ky * ey + kt * se);
        let (v, omega) = cap_and_saturate(&self.drive, v, omega);
        (v, omega, (dx * dx + dy * dy).sqrt(), e_theta)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline)]
    fn final_errors(&self, pose: &PoseLanes<L>, r: Target<'_>) -> (L, L) {
        pose_errors(pose, r)
    }
}

/// The ISE of every lane's closed loop (as `Grid::ise`), `None` when the
/// plant does not integrate exactly: Euler and RK4 plants (teaching
/// choices, not what the experiments use) take the scalar path, which keeps
/// the kernel, and its compile time, small.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn ise_lanes<L: Lanes, C: LaneController<L>>(grid: &Grid, plant: &DiffDrive, ctrl: &mut C) -> Option<L> {
    if plant.integrator() != Integrator::Exact {
        return None;
    }
    let dt = grid.dt;
    let n = grid.samples.len() - 1;
    let mut pose = PoseLanes::new(grid.initial.x, grid.initial.y, grid.initial.theta);
    let limit = L::splat(grid.divergence * grid.divergence);
    let mut alive = L::mask(true);
    let mut sum = L::splat(0.0);
    let target = |k: usize| Target {
        sample: &grid.samples[k],
        heading: grid.headings[k],
    };
    for k in 0..n {
        let (v, omega, e1, e2) = ctrl.step(&pose, target(k));
        let sq = e1 * e1 + e2 * e2;
        sum = sum + if k == 0 { L::splat(0.5) * sq } else { sq };
        pose = plant_step(plant, &pose, v, omega, dt, C::ANGLE);
        // Every lane at the same steps, so a lane's bits never depend on
        // the others.
        if k % RENORMALISE_EVERY == RENORMALISE_EVERY - 1 {
            pose = pose.renormalised();
        }
        let next = &grid.samples[k + 1].pose;
        let dx = pose.x - L::splat(next.x);
        let dy = pose.y - L::splat(next.y);
        let d2 = dx * dx + dy * dy;
        // Alive while `d2 <= limit` (false beyond the limit and for NaN).
        // The scalar loop also stops on a non-finite heading; here the
        // heading vector can only become NaN (its lanes are products of
        // finite factors of magnitude about 1 or NaN), and a NaN heading
        // makes the position NaN by the next step and the cost NaN at the
        // end, so the lane costs `DIVERGED_COST` either way.
        alive = L::and(alive, d2.le(limit));
        // Whether every lane has stopped is asked every few steps only (a
        // dead lane's value is never used, so this costs at most a few
        // wasted steps, never a different result).
        if k % DEAD_CHECK_EVERY == DEAD_CHECK_EVERY - 1 && !L::any(alive) {
            return Some(L::splat(DIVERGED_COST));
        }
    }
    let (e1, e2) = ctrl.final_errors(&pose, target(n));
    let cost = (sum + L::splat(0.5) * (e1 * e1 + e2 * e2)) * L::splat(dt);
    Some(L::select(L::and(alive, cost.finite()), cost, L::splat(DIVERGED_COST)))
}

/// Which controller a batch runs, with its template.
#[derive(Clone, Copy)]
pub(super) enum Law<'a> {
    /// The paper's PID tracker; 6 gains per row.
    Tracking(&'a TrackingController),
    /// Kanayama's law; 3 gains per row.
    Kanayama(&'a Kanayama),
}

impl Law<'_> {
    /// Gains per row.
    pub(super) fn dim(self) -> usize {
        match self {
            Law::Tracking(_) => 6,
            Law::Kanayama(_) => 3,
        }
    }

    /// Whether a row of gains is one the scalar cost would simulate
    /// (finite; non-negative for Kanayama).
    fn valid(self, g: &[f64]) -> bool {
        match self {
            Law::Tracking(_) => g.iter().all(|v| v.is_finite()),
            Law::Kanayama(_) => g.iter().all(|v| v.is_finite() && *v >= 0.0),
        }
    }
}

/// Gain `j` of each lane from `rows` (row-major, `L::WIDTH` rows).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn gain<L: Lanes>(rows: &[f64], dim: usize, j: usize) -> L {
    let mut column = [0.0; PASS];
    for (lane, c) in column.iter_mut().enumerate().take(L::WIDTH) {
        *c = rows[lane * dim + j];
    }
    L::load(&column)
}

/// Lanes to an `out` slice.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn store<L: Lanes>(costs: Option<L>, out: &mut [f64]) -> bool {
    let Some(c) = costs else {
        return false;
    };
    let mut lanes = [0.0; PASS];
    c.store(&mut lanes);
    out[..L::WIDTH].copy_from_slice(&lanes[..L::WIDTH]);
    true
}

/// The PID tracker's costs of `L::WIDTH` rows of six gains (`rows`,
/// row-major, every row valid) into `out[..L::WIDTH]`; `false` if the plant
/// has no lane form.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn run_tracking<L: Lanes>(
    grid: &Grid,
    plant: &DiffDrive,
    t: &TrackingController,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    let g = |j| gain::<L>(rows, 6, j);
    let mut ctrl = TrackingLanes {
        linear: PidLanes::new(t.linear_pid(), [g(0), g(1), g(2)], grid.dt),
        angular: PidLanes::new(t.angular_pid(), [g(3), g(4), g(5)], grid.dt),
        standoff: t.standoff(),
        drive: *t.drive(),
        dt: grid.dt,
        inv_dt: L::splat(1.0 / grid.dt),
    };
    store(ise_lanes(grid, plant, &mut ctrl), out)
}

/// Kanayama's costs of `L::WIDTH` rows of three gains, as [`run_tracking`].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn run_kanayama<L: Lanes>(grid: &Grid, plant: &DiffDrive, k: &Kanayama, rows: &[f64], out: &mut [f64]) -> bool {
    let g = |j| gain::<L>(rows, 3, j);
    let mut ctrl = KanayamaLanes {
        gains: [g(0), g(1), g(2)],
        drive: *k.drive(),
    };
    store(ise_lanes(grid, plant, &mut ctrl), out)
}

/// The rows of one pass, one lane wide or [`PASS`] lanes wide.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn run_chunk<L: Lanes>(grid: &Grid, plant: &DiffDrive, law: Law<'_>, rows: &[f64], out: &mut [f64]) -> bool {
    match law {
        Law::Tracking(t) => run_tracking::<L>(grid, plant, t, rows, out),
        Law::Kanayama(k) => run_kanayama::<L>(grid, plant, k, rows, out),
    }
}

/// [`run_tracking`] on `W` lanes ([`PASS`] or [`TAIL_PASS`]), compiled
/// for the best instruction set the CPU has (AVX-512, AVX2, or the x86-64
/// baseline; detected once at run time). Every version runs the same
/// correctly rounded operations (Rust never fuses a multiply and an add by
/// itself, so an FMA-capable target changes nothing), so they give the
/// same bits.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn tracking_pass<const W: usize>(
    grid: &Grid,
    plant: &DiffDrive,
    t: &TrackingController,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    run_tracking::<Arr<W>>(grid, plant, t, rows, out)
}

/// [`run_kanayama`] on `W` lanes, dispatched as [`tracking_pass`].
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn kanayama_pass<const W: usize>(grid: &Grid, plant: &DiffDrive, k: &Kanayama, rows: &[f64], out: &mut [f64]) -> bool {
    run_kanayama::<Arr<W>>(grid, plant, k, rows, out)
}

/// Rows per pass. Sixteen lanes keep two AVX-512 registers (four AVX2
/// ones) per value busy, enough independent work to hide the latency of
/// the loop's long dependency chain; measured fastest of 4, 8 and 16 on the
/// 2-core benchmark machine (CHANGELOG.md, 2026-12-22). Any width gives the same
/// bits.
pub(super) const PASS: usize = 16;

/// Rows of a last pass that has at most this many rows left: eight lanes
/// cost about half of a sixteen-lane pass (measured on AVX2: 102.8 against
/// 101.5 us per row), so a short tail is not padded to sixteen.
pub(super) const TAIL_PASS: usize = 8;

/// One pass of `width` lanes (1, [`TAIL_PASS`] or [`PASS`]) over
/// `width` rows (padded already).
fn pass(grid: &Grid, plant: &DiffDrive, law: Law<'_>, width: usize, rows: &[f64], out: &mut [f64]) -> bool {
    match (law, width) {
        (_, 1) => run_chunk::<f64>(grid, plant, law, rows, out),
        (Law::Tracking(t), TAIL_PASS) => tracking_pass::<TAIL_PASS>(grid, plant, t, rows, out),
        (Law::Tracking(t), _) => tracking_pass::<PASS>(grid, plant, t, rows, out),
        (Law::Kanayama(k), TAIL_PASS) => kanayama_pass::<TAIL_PASS>(grid, plant, k, rows, out),
        (Law::Kanayama(k), _) => kanayama_pass::<PASS>(grid, plant, k, rows, out),
    }
}

/// The lane width for a pass with `left` rows still to run: one lane for
/// one row, [`TAIL_PASS`] lanes for a short tail, [`PASS`] otherwise.
fn pass_width(left: usize) -> usize {
    match left {
        0 | 1 => 1,
        n if n <= TAIL_PASS => TAIL_PASS,
        _ => PASS,
    }
}

/// The costs of the rows of `gains` (row-major, `law.dim()` per row) into
/// `out`, [`PASS`] rows per pass (a tail of at most [`TAIL_PASS`] rows in
/// a narrower pass); `false` (with `out` untouched) if the plant's
/// integrator has no lane form. Invalid rows cost [`DIVERGED_COST`]; a
/// short last pass is padded with copies of a valid row.
pub(super) fn costs(grid: &Grid, plant: &DiffDrive, law: Law<'_>, gains: &[f64], out: &mut [f64]) -> bool {
    let dim = law.dim();
    let rows = out.len();
    // The valid rows, packed, with where each one goes.
    let mut packed = Vec::with_capacity(rows * dim);
    let mut slot = Vec::with_capacity(rows);
    for (i, row) in gains.chunks_exact(dim).take(rows).enumerate() {
        if law.valid(row) {
            packed.extend_from_slice(row);
            slot.push(i);
        }
    }
    let mut values = vec![DIVERGED_COST; slot.len()];
    let mut buffer = [0.0; PASS * 6];
    let mut lanes = [0.0; PASS];
    let mut first = 0;
    while first < slot.len() {
        let width = pass_width(slot.len() - first);
        let live = width.min(slot.len() - first);
        let chunk = &packed[first * dim..(first + live) * dim];
        let filled = &mut buffer[..width * dim];
        filled[..chunk.len()].copy_from_slice(chunk);
        for pad in live..width {
            filled.copy_within((live - 1) * dim..live * dim, pad * dim);
        }
        if !pass(grid, plant, law, width, filled, &mut lanes) {
            return false;
        }
        values[first..first + live].copy_from_slice(&lanes[..live]);
        first += live;
    }
    out.fill(DIVERGED_COST);
    for (&i, &v) in slot.iter().zip(&values) {
        out[i] = v;
    }
    true
}

/// The cost of one row (the `f64` instantiation of the same kernel), `None`
/// if the integrator has no lane form.
pub(super) fn cost(grid: &Grid, plant: &DiffDrive, law: Law<'_>, gains: &[f64]) -> Option<f64> {
    if gains.len() != law.dim() {
        return Some(DIVERGED_COST);
    }
    if !law.valid(gains) {
        return Some(DIVERGED_COST);
    }
    let mut out = [0.0];
    run_chunk::<f64>(grid, plant, law, gains, &mut out).then_some(out[0])
}

mod pid;
#[cfg(test)]
mod tests;
