//! The dispatch: rows of gains packed into passes of 1, [`TAIL_PASS`] or
//! [`PASS`] lanes, each pass run by the kernel compiled for the CPU's best
//! instruction set.

use ddmr_kinematics::DiffDrive;

use super::controllers::{KanayamaLanes, TrackingLanes};
use super::ise_lanes;
use super::pid::PidLanes;
use crate::lanes::{Arr, Lanes};
use crate::sim::cost::SampledReference;
use crate::{DIVERGED_COST, Kanayama, TrackingController};

/// Which controller a batch runs, with its template.
#[derive(Clone, Copy)]
pub(in crate::sim) enum Law<'a> {
    /// The paper's PID tracker; 6 gains per row.
    Tracking(&'a TrackingController),
    /// Kanayama's law; 3 gains per row.
    Kanayama(&'a Kanayama),
}

impl Law<'_> {
    /// Gains per row.
    pub(in crate::sim) fn dim(self) -> usize {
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
    reference: &SampledReference,
    plant: &DiffDrive,
    t: &TrackingController,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    let g = |j| gain::<L>(rows, 6, j);
    let mut ctrl = TrackingLanes {
        linear: PidLanes::new(t.linear_pid(), [g(0), g(1), g(2)], reference.dt),
        angular: PidLanes::new(t.angular_pid(), [g(3), g(4), g(5)], reference.dt),
        standoff: t.standoff(),
        drive: *t.drive(),
        dt: reference.dt,
        inv_dt: L::splat(1.0 / reference.dt),
    };
    store(ise_lanes(reference, plant, &mut ctrl), out)
}

/// Kanayama's costs of `L::WIDTH` rows of three gains, as [`run_tracking`].
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn run_kanayama<L: Lanes>(
    reference: &SampledReference,
    plant: &DiffDrive,
    k: &Kanayama,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    let g = |j| gain::<L>(rows, 3, j);
    let mut ctrl = KanayamaLanes {
        gains: [g(0), g(1), g(2)],
        drive: *k.drive(),
    };
    store(ise_lanes(reference, plant, &mut ctrl), out)
}

/// The rows of one pass, one lane wide or [`PASS`] lanes wide.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline)]
fn run_chunk<L: Lanes>(
    reference: &SampledReference,
    plant: &DiffDrive,
    law: Law<'_>,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    match law {
        Law::Tracking(t) => run_tracking::<L>(reference, plant, t, rows, out),
        Law::Kanayama(k) => run_kanayama::<L>(reference, plant, k, rows, out),
    }
}

/// [`run_tracking`] on `W` lanes ([`PASS`]), compiled
/// for the best instruction set the CPU has (AVX-512, AVX2, or the x86-64
/// baseline; detected once at run time). Every version runs the same
/// correctly rounded operations (Rust never fuses a multiply and an add by
/// itself, so an FMA-capable target changes nothing), so they give the
/// same bits.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn tracking_pass<const W: usize>(
    reference: &SampledReference,
    plant: &DiffDrive,
    t: &TrackingController,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    run_tracking::<Arr<W>>(reference, plant, t, rows, out)
}

/// [`run_kanayama`] on `W` lanes, dispatched as [`tracking_pass`].
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn kanayama_pass<const W: usize>(
    reference: &SampledReference,
    plant: &DiffDrive,
    k: &Kanayama,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    run_kanayama::<Arr<W>>(reference, plant, k, rows, out)
}

/// Rows per pass. Sixteen lanes keep two AVX-512 registers (four AVX2
/// ones) per value busy, enough independent work to hide the latency of
/// the loop's long dependency chain; measured fastest of 4, 8 and 16 on the
/// 2-core benchmark machine (CHANGELOG.md, 2026-12-22). Any width gives the same
/// bits.
pub(in crate::sim) const PASS: usize = 16;

/// One pass of `width` lanes (1 or [`PASS`]) over `width` rows (padded
/// already). A short last pass of 2 to 15 rows is padded to [`PASS`]
/// lanes: a narrower multiversioned kernel would halve such a tail's time
/// but double the crate's optimised build, which the kernels dominate.
fn pass(
    reference: &SampledReference,
    plant: &DiffDrive,
    law: Law<'_>,
    width: usize,
    rows: &[f64],
    out: &mut [f64],
) -> bool {
    match (law, width) {
        (_, 1) => run_chunk::<f64>(reference, plant, law, rows, out),
        (Law::Tracking(t), _) => tracking_pass::<PASS>(reference, plant, t, rows, out),
        (Law::Kanayama(k), _) => kanayama_pass::<PASS>(reference, plant, k, rows, out),
    }
}

/// The lane width for a pass with `left` rows still to run: one lane for
/// one row, [`PASS`] otherwise.
fn pass_width(left: usize) -> usize {
    if left <= 1 { 1 } else { PASS }
}

/// The costs of the rows of `gains` (row-major, `law.dim()` per row) into
/// `out`, [`PASS`] rows per pass; `false` (with `out` untouched) if the plant's
/// integrator has no lane form. Invalid rows cost [`DIVERGED_COST`]; a
/// short last pass is padded with copies of a valid row.
pub(in crate::sim) fn costs(
    reference: &SampledReference,
    plant: &DiffDrive,
    law: Law<'_>,
    gains: &[f64],
    out: &mut [f64],
) -> bool {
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
        if !pass(reference, plant, law, width, filled, &mut lanes) {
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
pub(in crate::sim) fn cost(
    reference: &SampledReference,
    plant: &DiffDrive,
    law: Law<'_>,
    gains: &[f64],
) -> Option<f64> {
    if gains.len() != law.dim() {
        return Some(DIVERGED_COST);
    }
    if !law.valid(gains) {
        return Some(DIVERGED_COST);
    }
    let mut out = [0.0];
    run_chunk::<f64>(reference, plant, law, gains, &mut out).then_some(out[0])
}
