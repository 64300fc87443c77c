//! The sweep's section of REPORT.md and its verdict: which set-ups
//! reproduce each of the paper's Tables IV, V and VII.

use std::fmt::Write as _;

use super::{
    CellMetrics, CellOutcome, CellRun, CellSetup, DERIVATIVES, HEADINGS, HORIZONS, REPRODUCTION_TOLERANCE, SOLVERS,
    STARTS, SweepResults, TOLERANCE_LIMIT, WHEELS,
};
use crate::table::{Table, fmt_sig};
use crate::tracking::{Trajectory, paper};
use crate::tracking_report::{capitalise, table_names};

/// The paper's values a cell is compared with: the ISE, then (circle and
/// infinity) mean and RMS position error, mean and RMS heading error.
pub fn paper_values(t: Trajectory) -> Vec<(&'static str, f64)> {
    let alg = paper::HYPOTHESIS;
    let mut out = Vec::new();
    if let Some(ise) = paper::of(paper::ise(t), alg) {
        out.push(("ISE", ise));
    }
    if let Some([mean_th, rms_th, mean_pos, rms_pos]) = paper::errors(t).and_then(|e| paper::of(e, alg)) {
        out.extend([
            ("mean pos", mean_pos),
            ("RMS pos", rms_pos),
            ("mean θ", mean_th),
            ("RMS θ", rms_th),
        ]);
    }
    out
}

/// A cell's values in the order of [`paper_values`].
fn ours(m: &CellMetrics, n: usize) -> Vec<f64> {
    [
        m.ise,
        m.mean_position_error,
        m.rms_position_error,
        m.mean_abs_heading_error,
        m.rms_heading_error,
    ]
    .into_iter()
    .take(n)
    .collect()
}

/// The largest relative deviation `|ours - paper| / paper` over the values
/// the table reports, or `None` for a cell without metrics. A diverged run
/// counts as infinitely far.
pub fn deviation(run: &CellRun) -> Option<f64> {
    deviation_of(run.setup.trajectory, &run.outcome)
}

fn deviation_of(t: Trajectory, outcome: &CellOutcome) -> Option<f64> {
    let CellOutcome::Ran(m) = outcome else {
        return None;
    };
    if m.diverged {
        return Some(f64::INFINITY);
    }
    let paper = paper_values(t);
    let worst = ours(m, paper.len())
        .iter()
        .zip(&paper)
        .map(|(o, (_, p))| {
            let d = ((o - p) / p).abs();
            if d.is_nan() { f64::INFINITY } else { d }
        })
        .fold(0.0, f64::max);
    Some(worst)
}

/// Whether a cell reproduces its table: it ran without diverging and every
/// compared value is within [`REPRODUCTION_TOLERANCE`] of the paper's.
pub fn reproduces(run: &CellRun) -> bool {
    deviation(run).is_some_and(|d| d <= REPRODUCTION_TOLERANCE)
}

/// How a cell's result depends on the solver's tolerance.
#[derive(Debug, Clone, PartialEq)]
pub enum Convergence {
    /// Not a cell under ode45's defaults (discrete, or itself tight).
    NotApplicable,
    /// Its tight twin ran; every reported metric within [`TOLERANCE_LIMIT`]
    /// of it (the largest relative difference).
    Converged(f64),
    /// Its tight twin ran and some metric differs by more than
    /// [`TOLERANCE_LIMIT`] (the largest relative difference, and the tight
    /// run's metrics).
    Limited(f64, CellMetrics),
    /// The tight twin did not run to its end (or is not in the sweep): why.
    Unchecked(String),
}

/// The same set-up under the tight solver, for a cell under ode45's
/// defaults.
fn tight_twin<'a>(sweep: &'a SweepResults, run: &CellRun) -> Option<&'a CellRun> {
    let twin = CellSetup {
        solver: "tight".to_owned(),
        ..run.setup.clone()
    };
    sweep.cells.iter().find(|c| c.setup == twin)
}

/// The largest relative difference of the reported metrics of `a` from
/// those of `b` (infinite when one diverged and the other did not).
fn gap(a: &CellMetrics, b: &CellMetrics) -> f64 {
    if a.diverged != b.diverged {
        return f64::INFINITY;
    }
    ours(a, 5)
        .iter()
        .zip(ours(b, 5))
        .map(|(x, y)| {
            let d = if x == &y { 0.0 } else { ((x - y) / y).abs() };
            if d.is_nan() { f64::INFINITY } else { d }
        })
        .fold(0.0, f64::max)
}

/// Whether a cell's result is converged in the tolerance: compared with the
/// same set-up under the tight solver.
pub fn convergence(sweep: &SweepResults, run: &CellRun) -> Convergence {
    if run.setup.solver != "ode45" {
        return Convergence::NotApplicable;
    }
    let Some(twin) = tight_twin(sweep, run) else {
        return Convergence::Unchecked("no tight cell in this sweep".to_owned());
    };
    match (&run.outcome, &twin.outcome) {
        (_, CellOutcome::Failed(e) | CellOutcome::NotRun(e)) => Convergence::Unchecked(format!("the tight run: {e}")),
        (CellOutcome::Ran(own), CellOutcome::Ran(tight)) => {
            let g = gap(own, tight);
            if g > TOLERANCE_LIMIT {
                Convergence::Limited(g, *tight)
            } else {
                Convergence::Converged(g)
            }
        }
        (_, CellOutcome::Ran(tight)) => Convergence::Limited(f64::INFINITY, *tight),
    }
}

/// The outcome a cell is compared with the paper by: the tight twin's for a
/// cell under ode45's defaults whose twin ran (the converged values), its
/// own otherwise.
fn converged_outcome<'a>(sweep: &'a SweepResults, run: &'a CellRun) -> &'a CellOutcome {
    match tight_twin(sweep, run) {
        Some(twin) if run.setup.solver == "ode45" && matches!(twin.outcome, CellOutcome::Ran(_)) => &twin.outcome,
        _ => &run.outcome,
    }
}

/// [`deviation`] of the converged values ([`convergence`]).
pub fn converged_deviation(sweep: &SweepResults, run: &CellRun) -> Option<f64> {
    deviation_of(run.setup.trajectory, converged_outcome(sweep, run))
}

/// [`reproduces`] by the converged values.
pub fn converged_reproduces(sweep: &SweepResults, run: &CellRun) -> bool {
    converged_deviation(sweep, run).is_some_and(|d| d <= REPRODUCTION_TOLERANCE)
}

/// The cells that reproduce `t`'s table by their converged values, in the
/// sweep's order.
pub fn reproducing(sweep: &SweepResults, t: Trajectory) -> Vec<&CellRun> {
    sweep
        .cells
        .iter()
        .filter(|c| c.setup.trajectory == t && converged_reproduces(sweep, c))
        .collect()
}

/// The tolerance-limited cells of `t`, in the sweep's order.
pub fn tolerance_limited(sweep: &SweepResults, t: Trajectory) -> Vec<&CellRun> {
    sweep
        .cells
        .iter()
        .filter(|c| c.setup.trajectory == t && matches!(convergence(sweep, c), Convergence::Limited(..)))
        .collect()
}

/// A readable description of a cell's set-up (its entries' labels).
pub fn label(setup: &CellSetup) -> String {
    fn find<E>(entries: &'static [E], id: &str, key: fn(&E) -> (&'static str, &'static str)) -> &'static str {
        entries.iter().map(key).find(|(i, _)| *i == id).map_or("?", |(_, l)| l)
    }
    [
        find(&SOLVERS, &setup.solver, |e| (e.id, e.label)),
        find(&DERIVATIVES, &setup.derivative, |e| (e.id, e.label)),
        find(&HORIZONS, &setup.horizon, |e| (e.id, e.label)),
        find(&STARTS, &setup.start, |e| (e.id, e.label)),
        find(&WHEELS, &setup.wheels, |e| (e.id, e.label)),
        find(&HEADINGS, &setup.heading, |e| (e.id, e.label)),
    ]
    .join(", ")
}

/// The cells of `t`, closest to the paper by their converged values first
/// (cells without metrics last, in the sweep's order).
fn sorted(sweep: &SweepResults, t: Trajectory) -> Vec<&CellRun> {
    let mut cells: Vec<&CellRun> = sweep.cells.iter().filter(|c| c.setup.trajectory == t).collect();
    cells.sort_by(|a, b| {
        let key = |c: &CellRun| converged_deviation(sweep, c).unwrap_or(f64::NAN);
        key(a).total_cmp(&key(b))
    });
    cells
}

/// The tolerance column of a cell's row.
fn tolerance_cell(sweep: &SweepResults, run: &CellRun) -> String {
    match convergence(sweep, run) {
        Convergence::NotApplicable => "—".to_owned(),
        Convergence::Converged(g) => format!("converged (tight within {:.2} %)", 100.0 * g),
        Convergence::Limited(g, tight) => {
            let values: Vec<String> = ours(&tight, 5).into_iter().map(|v| fmt_sig(v, 4)).collect();
            let by = if g.is_finite() {
                format!("{} %", fmt_sig(100.0 * g, 3))
            } else {
                "one run diverged or failed".to_owned()
            };
            format!("**tolerance-limited** ({by}); tight: {}", values.join(" / "))
        }
        Convergence::Unchecked(why) => format!("not checked ({why})"),
    }
}

fn row(sweep: &SweepResults, run: &CellRun) -> Vec<String> {
    let mut r = vec![label(&run.setup), fmt_sig(run.horizon_s, 4)];
    match &run.outcome {
        CellOutcome::Ran(m) => {
            r.extend(ours(m, 5).into_iter().map(|v| fmt_sig(v, 4)));
            let d = converged_deviation(sweep, run).unwrap_or(f64::NAN);
            r.push(if d.is_finite() {
                format!("{:.1} %", 100.0 * d)
            } else {
                "—".to_owned()
            });
            r.push(if m.diverged {
                format!("diverged at {} s", fmt_sig(m.duration, 4))
            } else if converged_reproduces(sweep, run) {
                "**yes**".to_owned()
            } else {
                "no".to_owned()
            });
        }
        CellOutcome::Failed(e) | CellOutcome::NotRun(e) => {
            r.extend((0..6).map(|_| "—".to_owned()));
            r.push(e.clone());
        }
    }
    r.push(tolerance_cell(sweep, run));
    r
}

fn table(sweep: &SweepResults, cells: &[&CellRun], t: Trajectory) -> Table {
    let mut tab = Table::new([
        "Set-up",
        "horizon (s)",
        "ISE",
        "mean pos (m)",
        "RMS pos (m)",
        "mean θ (rad)",
        "RMS θ (rad)",
        "max deviation (converged)",
        "reproduces",
        "tolerance",
    ]);
    let paper = paper_values(t);
    let mut p = vec!["**paper (HBPO row)**".to_owned(), "?".to_owned()];
    let names = ["ISE", "mean pos", "RMS pos", "mean θ", "RMS θ"];
    for name in names {
        p.push(
            paper
                .iter()
                .find(|(k, _)| *k == name)
                .map_or_else(|| "n/r".to_owned(), |(_, v)| fmt_sig(*v, 4)),
        );
    }
    p.extend(["".to_owned(), "".to_owned(), "".to_owned()]);
    tab.push(p);
    for c in cells {
        tab.push(row(sweep, c));
    }
    tab
}

/// How many of the closest cells the report shows outside the collapsed
/// full table.
const SHOWN: usize = 8;

/// The sweep's section of REPORT.md: per reference, the verdict, the cells
/// closest to the paper and (collapsed) every cell.
pub fn sweep_section(sweep: &SweepResults) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "### Declared set-up grid: the paper's own gains\n");
    let _ = writeln!(
        out,
        "The HBPO gains of Tables III, VI and VIII under every declared set-up ({} grid; declared in \
         docs/paper-reproduction.md before it was run, not tuned). A set-up reproduces a table when the run does not \
         diverge and the ISE and each error the table reports are within {:.0} % of the paper's (\"max deviation\" is \
         the largest relative deviation; \"n/r\": not reported, not compared). Errors: distance to the reference \
         point and |wrap(θ_r − θ)|, as time means over the horizon. Each cell under ode45's defaults is checked \
         against the same set-up under the tight solver (RelTol = AbsTol = 1e-10): \"tolerance-limited\" when a \
         metric differs by more than {:.0} % (the tight values follow, in the order of the columns), and the \
         comparison with the paper (\"max deviation\", \"reproduces\", the closest cell) uses the tight values \
         whenever the tight run finished.\n",
        match sweep.scope.subset {
            super::Subset::Full => "full",
            super::Subset::Quick => {
                "declared quick subset (`--full-grid` runs all 384 cells; docs/paper-reproduction.md has the full \
                 run's findings) of the"
            }
        },
        100.0 * REPRODUCTION_TOLERANCE,
        100.0 * TOLERANCE_LIMIT
    );
    for &t in &sweep.scope.trajectories {
        let (_, cost_table, _) = table_names(t);
        let cells = sorted(sweep, t);
        if cells.is_empty() {
            continue;
        }
        let _ = writeln!(out, "#### {} (Table {cost_table})\n", capitalise(t.slug()));
        let _ = writeln!(out, "{}\n", verdict_line(sweep, t));
        let shown = &cells[..cells.len().min(SHOWN)];
        out.push_str(&table(sweep, shown, t).to_markdown());
        let _ = writeln!(
            out,
            "\n<details><summary>All {} cells of the {} grid</summary>\n",
            cells.len(),
            t.slug()
        );
        out.push_str(&table(sweep, &cells, t).to_markdown());
        let _ = writeln!(out, "\n</details>\n");
    }
    out
}

/// One sentence: which set-ups reproduce `t`'s table, or that none does,
/// with the closest cell.
pub fn verdict_line(sweep: &SweepResults, t: Trajectory) -> String {
    let (_, cost_table, _) = table_names(t);
    let hits = reproducing(sweep, t);
    let closest = sorted(sweep, t)
        .into_iter()
        .find(|c| converged_deviation(sweep, c).is_some_and(f64::is_finite));
    let closest = closest.map_or_else(
        || "no cell ran to its end".to_owned(),
        |c| {
            format!(
                "the closest is {} (largest deviation {:.1} %, converged values)",
                label(&c.setup),
                100.0 * converged_deviation(sweep, c).unwrap_or(f64::NAN)
            )
        },
    );
    let limited = tolerance_limited(sweep, t).len();
    let continuous = sweep
        .cells
        .iter()
        .filter(|c| c.setup.trajectory == t && c.setup.solver == "ode45")
        .count();
    let limited = format!(
        " {limited} of {continuous} cells under ode45's defaults are tolerance-limited (a metric more than {:.0} % \
         from the same set-up under the tight solver).",
        100.0 * TOLERANCE_LIMIT
    );
    if hits.is_empty() {
        format!(
            "**Table {cost_table}: no set-up of the grid reproduces it** within {:.0} %; {closest}.{limited}",
            100.0 * REPRODUCTION_TOLERANCE
        )
    } else {
        let names: Vec<String> = hits.iter().map(|c| label(&c.setup)).collect();
        format!(
            "**Table {cost_table} is reproduced by {} set-up(s)**: {}.{limited}",
            hits.len(),
            names.join("; ")
        )
    }
}

/// The sweep's verdict, one line per reference (for the report's verdict
/// section).
pub fn verdict(sweep: &SweepResults) -> String {
    let mut out = String::new();
    for &t in &sweep.scope.trajectories {
        if sweep.cells.iter().any(|c| c.setup.trajectory == t) {
            let _ = writeln!(
                out,
                "- Paper's own gains, declared set-up grid: {}",
                verdict_line(sweep, t)
            );
        }
    }
    if !out.is_empty() {
        out.push('\n');
    }
    out
}
