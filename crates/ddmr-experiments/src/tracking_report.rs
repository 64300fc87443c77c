//! Tables, figures and verdicts of the tracking experiments, computed from
//! the runs alone (so a test can recompute REPORT.md from results.json).

use std::fmt::Write as _;

use ddmr_metaheuristics::mann_whitney_u;

use crate::ExperimentError;
use crate::summary::{med_iqr, median, quantile};
use crate::table::{Table, fmt_sig};
use crate::tracking::{ControllerKind, TrackingRun, TrackingSetup, Trajectory, metrics_of, paper, trace_of};

mod consistency;
mod cost_verdict;
mod figures;

pub use consistency::paper_consistency;
pub use cost_verdict::{EQUIVALENCE_CONFIDENCE, EQUIVALENCE_MARGIN};
pub use figures::{convergence_figure, response_figures};

fn runs_of<'a>(
    runs: &'a [TrackingRun],
    t: Trajectory,
    kind: ControllerKind,
    alg: &str,
) -> impl Iterator<Item = &'a TrackingRun> + Clone {
    let alg = alg.to_string();
    runs.iter()
        .filter(move |r| r.trajectory == t && r.controller == kind && r.algorithm == alg)
}

/// The run whose cost is the (lower) median of its group: the
/// representative run whose gains the tables show and the figures plot.
pub fn median_run<'a>(
    runs: &'a [TrackingRun],
    t: Trajectory,
    kind: ControllerKind,
    alg: &str,
) -> Option<&'a TrackingRun> {
    let mut group: Vec<&TrackingRun> = runs_of(runs, t, kind, alg).collect();
    group.sort_by(|a, b| a.cost.total_cmp(&b.cost).then(a.seed.cmp(&b.seed)));
    let n = group.len();
    if n == 0 { None } else { Some(group[(n - 1) / 2]) }
}

/// The algorithms the report shows, in its order: the paper's, in the
/// order of its tables (they have published numbers to compare with), then
/// every other algorithm that has runs, in the order of the runs (the
/// registry's), so that a newly registered optimizer appears without an edit here.
fn algorithms(runs: &[TrackingRun]) -> Vec<&str> {
    let mut out: Vec<&str> = paper::ALGORITHMS.to_vec();
    for r in runs {
        if !out.contains(&r.algorithm.as_str()) {
            out.push(&r.algorithm);
        }
    }
    out
}

/// A published number, or "—" where the paper has none for the algorithm.
fn paper_cell(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "—".to_string(), |v| fmt_sig(v, sig))
}

fn opt(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// The paper's table numbers for trajectory `t`.
pub(crate) fn table_names(t: Trajectory) -> (&'static str, &'static str, &'static str) {
    match t {
        Trajectory::Step => ("III", "IV", "11 to 17"),
        Trajectory::Circle => ("VI", "V", "18 to 23"),
        Trajectory::Infinity => ("VIII", "VII", "24 to 29"),
    }
}

/// The Markdown section of one trajectory: gains table, cost and error
/// table (ours as median [interquartile range] over seeds, the paper's
/// beside), Mann-Whitney p-values of HBPO against each optimizer, the
/// Kanayama baseline, and the paper's own gains run through our simulation.
///
/// # Errors
/// [`ExperimentError`] if a re-simulation cannot be configured.
pub fn trajectory_section(
    setup: &TrackingSetup,
    runs: &[TrackingRun],
    t: Trajectory,
) -> Result<String, ExperimentError> {
    let (gains_table, cost_table, figs) = table_names(t);
    let mut out = String::new();
    let seeds = runs_of(runs, t, ControllerKind::Pid, paper::HYPOTHESIS).count();
    let algorithms = algorithms(runs);
    let _ = writeln!(
        out,
        "### {} trajectory (paper Tables {gains_table} and {cost_table}, Figs. {figs})\n",
        capitalise(t.slug())
    );
    let _ = writeln!(
        out,
        "Population {}, {} iterations, {seeds} seeds per optimizer. Ours: median [first quartile, third quartile] over seeds.\n",
        setup.population, setup.iterations
    );

    // Gains (Table III / VI / VIII)
    let _ = writeln!(
        out,
        "**Tuned gains (Table {gains_table}).** Ours: the median-cost run of each optimizer; paper: as published.\n"
    );
    let mut g = Table::new(["Algorithm", "source", "Kp1", "Ki1", "Kd1", "Kp2", "Ki2", "Kd2"]);
    for alg in &algorithms {
        if let Some(r) = median_run(runs, t, ControllerKind::Pid, alg) {
            let mut row = vec![alg.to_string(), "ours".to_string()];
            row.extend(r.gains.iter().map(|v| fmt_sig(*v, 4)));
            g.push(row);
        }
        let mut row = vec![alg.to_string(), "paper".to_string()];
        match paper::of(paper::gains(t), alg) {
            Some(gains) => row.extend(gains.iter().map(|v| fmt_sig(*v, 4))),
            None => row.extend(std::iter::repeat_n("—".to_string(), 6)),
        }
        g.push(row);
    }
    out.push_str(&g.to_markdown());
    out.push('\n');

    // Cost and metrics (Table IV / V / VII)
    let _ = writeln!(out, "**Cost, errors and time (Table {cost_table}).**\n");
    let mut c = if t == Trajectory::Step {
        Table::new([
            "Algorithm",
            "ISE ours",
            "ISE paper",
            "SSE (m) ours",
            "SSE paper",
            "OS % ours",
            "OS % paper",
            "rise (s) ours",
            "rise paper",
            "time/run (s) ours",
            "time paper",
        ])
    } else {
        Table::new([
            "Algorithm",
            "ISE ours",
            "ISE paper",
            "mean abs θ err ours",
            "paper",
            "RMS θ err ours",
            "paper",
            "mean pos err (m) ours",
            "paper",
            "RMS pos err ours",
            "paper",
            "time/run (s) ours",
            "time paper",
        ])
    };
    for alg in &algorithms {
        let group: Vec<&TrackingRun> = runs_of(runs, t, ControllerKind::Pid, alg).collect();
        if group.is_empty() {
            continue;
        }
        let col = |f: &dyn Fn(&TrackingRun) -> f64| -> Vec<f64> { group.iter().map(|r| f(r)).collect() };
        let mut row = vec![
            alg.to_string(),
            med_iqr(&col(&|r| r.cost), 4, true),
            paper_cell(paper::of(paper::ise(t), alg), 7),
        ];
        if t == Trajectory::Step {
            let pm = paper::of(paper::STEP_METRICS, alg);
            row.extend([
                med_iqr(&col(&|r| opt(r.metrics.steady_state_error)), 3, true),
                paper_cell(pm.map(|m| m[0]), 4),
                med_iqr(&col(&|r| opt(r.metrics.overshoot_percent)), 3, true),
                paper_cell(pm.map(|m| m[1]), 3),
                med_iqr(&col(&|r| opt(r.metrics.rise_time)), 4, true),
                paper_cell(pm.map(|m| m[2]), 5),
            ]);
        } else {
            let pe = paper::errors(t).and_then(|e| paper::of(e, alg));
            row.extend([
                med_iqr(&col(&|r| r.metrics.mean_abs_theta_error), 3, true),
                paper_cell(pe.map(|e| e[0]), 4),
                med_iqr(&col(&|r| r.metrics.rms_theta_error), 3, true),
                paper_cell(pe.map(|e| e[1]), 4),
                med_iqr(&col(&|r| r.metrics.mean_position_error), 3, true),
                paper_cell(pe.map(|e| e[2]), 4),
                med_iqr(&col(&|r| r.metrics.rms_position_error), 3, true),
                paper_cell(pe.map(|e| e[3]), 4),
            ]);
        }
        row.push(med_iqr(&col(&|r| r.wall_time_s), 3, true));
        row.push(paper_cell(paper::of(paper::computation_time(t), alg), 5));
        c.push(row);
    }
    out.push_str(&c.to_markdown());
    out.push('\n');

    // Mann-Whitney
    let _ = writeln!(
        out,
        "**HBPO against each optimizer** (two-sided Mann-Whitney U on the final costs; U counts the pairs in which HBPO's \
         cost is the higher one, so U below n²/2 means HBPO tends lower).\n"
    );
    let mut mw = Table::new(["vs", "median cost HBPO", "median cost other", "U", "p-value"]);
    let hb: Vec<f64> = runs_of(runs, t, ControllerKind::Pid, paper::HYPOTHESIS)
        .map(|r| r.cost)
        .collect();
    for alg in algorithms.iter().filter(|a| **a != paper::HYPOTHESIS) {
        let other: Vec<f64> = runs_of(runs, t, ControllerKind::Pid, alg).map(|r| r.cost).collect();
        if let Ok(test) = mann_whitney_u(&hb, &other) {
            mw.push([
                alg.to_string(),
                fmt_sig(median(&hb), 6),
                fmt_sig(median(&other), 6),
                fmt_sig(test.u, 4),
                fmt_sig(test.p_value, 3),
            ]);
        }
    }
    out.push_str(&mw.to_markdown());
    out.push('\n');

    // Kanayama baseline
    if runs
        .iter()
        .any(|r| r.trajectory == t && r.controller == ControllerKind::Kanayama)
    {
        let _ = writeln!(
            out,
            "**Baseline beyond the paper: Kanayama's controller** (three gains in [0, {}], tuned by the same optimizers on the ISE of its pose error). \
             The error columns are comparable with the PID rows above; the cost is not (different objective).\n",
            setup.gain_upper
        );
        let mut k = Table::new([
            "Algorithm",
            "cost (pose ISE)",
            "mean abs θ err",
            "RMS θ err",
            "mean pos err (m)",
            "RMS pos err (m)",
            "kx, ky, kθ (median run)",
        ]);
        for alg in &algorithms {
            let group: Vec<&TrackingRun> = runs_of(runs, t, ControllerKind::Kanayama, alg).collect();
            if group.is_empty() {
                continue;
            }
            let col = |f: &dyn Fn(&TrackingRun) -> f64| -> Vec<f64> { group.iter().map(|r| f(r)).collect() };
            let gains = median_run(runs, t, ControllerKind::Kanayama, alg)
                .map(|r| r.gains.iter().map(|v| fmt_sig(*v, 3)).collect::<Vec<_>>().join(", "))
                .unwrap_or_default();
            k.push([
                alg.to_string(),
                med_iqr(&col(&|r| r.cost), 4, true),
                med_iqr(&col(&|r| r.metrics.mean_abs_theta_error), 3, true),
                med_iqr(&col(&|r| r.metrics.rms_theta_error), 3, true),
                med_iqr(&col(&|r| r.metrics.mean_position_error), 3, true),
                med_iqr(&col(&|r| r.metrics.rms_position_error), 3, true),
                gains,
            ]);
        }
        out.push_str(&k.to_markdown());
        out.push('\n');
    }

    // The paper's gains through our simulation
    let _ = writeln!(
        out,
        "**The paper's own gains (Table {gains_table}) in our simulation**, same set-up as our runs:\n"
    );
    let mut pg = Table::new([
        "Algorithm",
        "ISE paper",
        "ISE of paper's gains here",
        "mean pos err (m)",
        "RMS pos err (m)",
    ]);
    for (alg, (gains, ise)) in paper::ALGORITHMS.iter().zip(paper::gains(t).iter().zip(paper::ise(t))) {
        let trace = trace_of(setup, t, ControllerKind::Pid, gains)?;
        let m = metrics_of(&setup.robot()?, t, &trace);
        pg.push([
            alg.to_string(),
            fmt_sig(ise, 7),
            fmt_sig(m.ise, 5),
            fmt_sig(m.mean_position_error, 3),
            fmt_sig(m.rms_position_error, 3),
        ]);
    }
    out.push_str(&pg.to_markdown());
    out.push('\n');
    Ok(out)
}

pub(crate) fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// The verdict lines on the paper's claims about trajectory `t`: does HBPO
/// reach a lower cost than every other optimizer, by more than the declared
/// margin of practical equivalence ([`EQUIVALENCE_MARGIN`]), and does it
/// converge fastest?
pub fn trajectory_verdict(runs: &[TrackingRun], t: Trajectory) -> String {
    let hypothesis = paper::HYPOTHESIS;
    let algorithms = algorithms(runs);
    let Some(mut out) = cost_verdict::tunes_better_line(runs, t) else {
        return String::new();
    };
    // Convergence speed: the median best-so-far cost of each optimizer at
    // 10%, 25% and 50% of the budget; HBPO "converges faster" where its
    // median is the lowest at every checkpoint.
    let iterations = runs
        .iter()
        .filter(|r| r.trajectory == t && r.controller == ControllerKind::Pid)
        .map(|r| r.convergence.len())
        .min()
        .unwrap_or(0);
    if iterations < 2 {
        return out;
    }
    let last = iterations - 1;
    let checkpoints: Vec<usize> = [0.1, 0.25, 0.5]
        .iter()
        .map(|f| ((last as f64 * f).round() as usize).clamp(1, last))
        .collect();
    let mut lowest_at = Vec::new();
    let mut cells = Vec::new();
    for &k in &checkpoints {
        let medians: Vec<(&str, f64)> = algorithms
            .iter()
            .map(|a| {
                let v: Vec<f64> = runs_of(runs, t, ControllerKind::Pid, a)
                    .map(|r| r.convergence[k])
                    .collect();
                (*a, quantile(&v, 0.5).unwrap_or(f64::INFINITY))
            })
            .collect();
        let hb = medians
            .iter()
            .find(|m| m.0 == hypothesis)
            .map_or(f64::INFINITY, |m| m.1);
        let others_min = medians
            .iter()
            .filter(|m| m.0 != hypothesis)
            .map(|m| m.1)
            .fold(f64::INFINITY, f64::min);
        let best = medians.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map_or("—", |m| m.0);
        lowest_at.push(hb < others_min);
        cells.push(format!("iteration {k}: lowest median {best}, HBPO {}", fmt_sig(hb, 5)));
    }
    let verdict = if lowest_at.iter().all(|&b| b) {
        "supported"
    } else if lowest_at.iter().any(|&b| b) {
        "partly supported"
    } else {
        "not supported by our data"
    };
    let _ = writeln!(
        out,
        "- **{}: \"HBPO converges faster\" — {verdict}.** Median best-so-far cost at 10%, 25% and 50% of the budget: {}.",
        capitalise(t.slug()),
        cells.join("; ")
    );
    out
}

fn list(v: &[&str]) -> String {
    if v.is_empty() { "none".to_string() } else { v.join(", ") }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracking::RunMetrics;

    /// A PID run on the step reference with the given cost (metrics made up).
    fn run(algorithm: &str, seed: u64, cost: f64) -> TrackingRun {
        TrackingRun {
            trajectory: Trajectory::Step,
            controller: ControllerKind::Pid,
            algorithm: algorithm.to_string(),
            seed,
            cost,
            gains: vec![1.0; 6],
            convergence: vec![cost + 2.0, cost + 1.0, cost + 0.5, cost],
            evaluations: 40,
            wall_time_s: 0.1,
            metrics: RunMetrics {
                ise: cost,
                mean_abs_theta_error: 0.1,
                rms_theta_error: 0.2,
                mean_position_error: 0.3,
                rms_position_error: 0.4,
                steady_state_error: Some(0.01),
                overshoot_percent: Some(1.0),
                rise_time: Some(1.2),
                settling_time: Some(2.0),
                mean_v: 1.0,
                mean_omega: 0.0,
            },
        }
    }

    #[test]
    fn an_algorithm_without_paper_values_is_reported_with_dashes() {
        let mut runs = Vec::new();
        for (k, alg) in ["PSO", "NEWOPT", "HBPO"].iter().enumerate() {
            for seed in 0..3 {
                runs.push(run(alg, seed, 10.0 + k as f64 + seed as f64));
            }
        }
        assert_eq!(
            algorithms(&runs),
            ["BWOA", "SSA", "CSA", "FPA", "PSO", "HBPO", "NEWOPT"]
        );
        let md = trajectory_section(&TrackingSetup::quick(3), &runs, Trajectory::Step).expect("section");
        let tables: Vec<Table> = md.split("\n\n").filter_map(Table::parse_markdown).collect();
        let gains = &tables[0];
        let paper_row = gains
            .rows
            .iter()
            .find(|r| r[0] == "NEWOPT" && r[1] == "paper")
            .expect("a paper row for the new optimizer");
        assert!(paper_row[2..].iter().all(|c| c == "—"), "{paper_row:?}");
        assert!(gains.rows.iter().any(|r| r[0] == "NEWOPT" && r[1] == "ours"));
        let cost = &tables[1];
        let row = cost.rows.iter().find(|r| r[0] == "NEWOPT").expect("a cost row");
        assert!(row[1].starts_with("12.00 [11.50, 12.50]"), "{row:?}");
        for column in [2, 4, 6, 8, 10] {
            assert_eq!(row[column], "—", "column {column} of {row:?}");
        }
        // Only algorithms that ran have a cost row; HBPO is compared with the new one.
        assert_eq!(cost.rows.len(), 3);
        assert!(tables[2].rows.iter().any(|r| r[0] == "NEWOPT"));
        // The verdict names it among those HBPO is compared with.
        let verdict = trajectory_verdict(&runs, Trajectory::Step);
        assert!(verdict.contains("NEWOPT"), "{verdict}");
    }
}
