//! The sweep's section of REPORT.md and its verdict: which set-ups
//! reproduce each of the paper's Tables IV, V and VII.

use std::fmt::Write as _;

use super::{
    CellMetrics, CellOutcome, CellRun, CellSetup, DERIVATIVES, HEADINGS, HORIZONS, REPRODUCTION_TOLERANCE, SOLVERS,
    STARTS, SweepResults, WHEELS,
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
    let CellOutcome::Ran(m) = &run.outcome else {
        return None;
    };
    if m.diverged {
        return Some(f64::INFINITY);
    }
    let paper = paper_values(run.setup.trajectory);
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

/// The cells that reproduce `t`'s table, in the sweep's order.
pub fn reproducing(sweep: &SweepResults, t: Trajectory) -> Vec<&CellRun> {
    sweep
        .cells
        .iter()
        .filter(|c| c.setup.trajectory == t && reproduces(c))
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

/// The cells of `t`, closest to the paper first (cells without metrics
/// last, in the sweep's order).
fn sorted(sweep: &SweepResults, t: Trajectory) -> Vec<&CellRun> {
    let mut cells: Vec<&CellRun> = sweep.cells.iter().filter(|c| c.setup.trajectory == t).collect();
    cells.sort_by(|a, b| {
        let key = |c: &CellRun| deviation(c).unwrap_or(f64::NAN);
        key(a).total_cmp(&key(b))
    });
    cells
}

fn row(run: &CellRun) -> Vec<String> {
    let mut r = vec![label(&run.setup), fmt_sig(run.horizon_s, 4)];
    match &run.outcome {
        CellOutcome::Ran(m) => {
            r.extend(ours(m, 5).into_iter().map(|v| fmt_sig(v, 4)));
            let d = deviation(run).unwrap_or(f64::NAN);
            r.push(if d.is_finite() {
                format!("{:.1} %", 100.0 * d)
            } else {
                "—".to_owned()
            });
            r.push(if m.diverged {
                format!("diverged at {} s", fmt_sig(m.duration, 4))
            } else if reproduces(run) {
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
    r
}

fn table(cells: &[&CellRun], t: Trajectory) -> Table {
    let mut tab = Table::new([
        "Set-up",
        "horizon (s)",
        "ISE",
        "mean pos (m)",
        "RMS pos (m)",
        "mean θ (rad)",
        "RMS θ (rad)",
        "max deviation",
        "reproduces",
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
    p.extend(["".to_owned(), "".to_owned()]);
    tab.push(p);
    for c in cells {
        tab.push(row(c));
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
         point and |wrap(θ_r − θ)|, as time means over the horizon.\n",
        match sweep.scope.subset {
            super::Subset::Full => "full",
            super::Subset::Quick => {
                "declared quick subset (`--full-grid` runs all 384 cells; docs/paper-reproduction.md has the full \
                 run's findings) of the"
            }
        },
        100.0 * REPRODUCTION_TOLERANCE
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
        out.push_str(&table(shown, t).to_markdown());
        let _ = writeln!(
            out,
            "\n<details><summary>All {} cells of the {} grid</summary>\n",
            cells.len(),
            t.slug()
        );
        out.push_str(&table(&cells, t).to_markdown());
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
        .find(|c| deviation(c).is_some_and(f64::is_finite));
    let closest = closest.map_or_else(
        || "no cell ran to its end".to_owned(),
        |c| {
            format!(
                "the closest is {} (largest deviation {:.1} %)",
                label(&c.setup),
                100.0 * deviation(c).unwrap_or(f64::NAN)
            )
        },
    );
    if hits.is_empty() {
        format!(
            "**Table {cost_table}: no set-up of the grid reproduces it** within {:.0} %; {closest}.",
            100.0 * REPRODUCTION_TOLERANCE
        )
    } else {
        let names: Vec<String> = hits.iter().map(|c| label(&c.setup)).collect();
        format!(
            "**Table {cost_table} is reproduced by {} set-up(s)**: {}.",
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
