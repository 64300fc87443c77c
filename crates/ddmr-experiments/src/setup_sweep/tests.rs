use std::collections::HashSet;

use super::report::{deviation, label, paper_values, reproduces};
use super::*;

#[test]
fn the_sweep_has_every_declared_combination_once() {
    // 3 solvers x 2 derivatives x 3 horizons x 2 starts x 2 wheel limits x 2
    // headings; the step has no implied horizon: 2 horizons.
    let circle = cells(&SweepScope::full(vec![Trajectory::Circle]));
    assert_eq!(circle.len(), 144);
    let step = cells(&SweepScope::full(vec![Trajectory::Step]));
    assert_eq!(step.len(), 96);
    assert!(step.iter().all(|c| c.horizon.id != "implied"));
    let all = cells(&SweepScope::full(Trajectory::ALL.to_vec()));
    assert_eq!(all.len(), 96 + 144 + 144);
    let unique: HashSet<CellSetup> = all.iter().map(Cell::setup).collect();
    assert_eq!(unique.len(), all.len());
    // The quick subset: discrete, ode45 and tight, one period, 40 rad/s,
    // wrapped: 3 x 2 x 1 x 2 x 1 x 1.
    let quick = cells(&SweepScope::quick(Trajectory::ALL.to_vec()));
    assert_eq!(quick.len(), 3 * 12);
    assert!(quick.iter().all(|c| c.horizon.id == "one-period"
        && c.wheels.limit == Some(40.0)
        && c.heading.heading == HeadingError::Wrapped));
    // Every cell's label names its entries.
    let l = label(&all[0].setup());
    assert_eq!(
        l,
        "discrete dt 0.01 s, filtered N = 100, one period, at the origin, wheels <= 40 rad/s, heading error wrapped"
    );
}

#[test]
fn horizons_follow_the_declaration() {
    let h = |id: &str, t| HORIZONS.iter().find(|e| e.id == id).unwrap().seconds(t);
    assert_eq!(h("one-period", Trajectory::Step), Some(10.0));
    assert!((h("one-period", Trajectory::Circle).unwrap() - 20.0 * std::f64::consts::PI).abs() < 1e-9);
    assert!((h("ten-periods", Trajectory::Infinity).unwrap() - 500.0).abs() < 1e-9);
    // By hand: 177.3844145 / (0.421388^2 + 0.018166^2) = 997.13 s and
    // 110.1002824 / (0.47707^2 + 0.01984^2) = 482.96 s.
    assert!((h("implied", Trajectory::Circle).unwrap() - 997.13).abs() < 0.05);
    assert!((h("implied", Trajectory::Infinity).unwrap() - 482.96).abs() < 0.05);
    assert_eq!(h("implied", Trajectory::Step), None);
}

fn run_with(t: Trajectory, scale: f64, diverged: bool) -> CellRun {
    let p = paper_values(t);
    let v = |name: &str| p.iter().find(|(k, _)| *k == name).map_or(f64::NAN, |(_, x)| x * scale);
    CellRun {
        setup: cells(&SweepScope::full(vec![t]))[0].setup(),
        horizon_s: 1.0,
        outcome: CellOutcome::Ran(CellMetrics {
            ise: v("ISE"),
            mean_position_error: v("mean pos"),
            rms_position_error: v("RMS pos"),
            mean_abs_heading_error: v("mean θ"),
            rms_heading_error: v("RMS θ"),
            diverged,
            duration: 1.0,
            steps: 1,
        }),
        wall_time_s: 0.0,
    }
}

#[test]
fn a_cell_reproduces_within_ten_percent_of_every_reported_value() {
    for t in [Trajectory::Circle, Trajectory::Infinity] {
        assert_eq!(paper_values(t).len(), 5);
        let near = run_with(t, 1.05, false);
        assert!((deviation(&near).unwrap() - 0.05).abs() < 1e-12);
        assert!(reproduces(&near));
        assert!(!reproduces(&run_with(t, 1.2, false)));
        assert!(!reproduces(&run_with(t, 0.85, false)));
        // A diverged run never reproduces, however close its numbers.
        assert_eq!(deviation(&run_with(t, 1.0, true)), Some(f64::INFINITY));
    }
    // The step's table reports the ISE only: the errors are not compared
    // (NaN in the cell, yet it reproduces).
    assert_eq!(paper_values(Trajectory::Step).len(), 1);
    let step = run_with(Trajectory::Step, 0.95, false);
    assert!(reproduces(&step));
    let failed = CellRun {
        outcome: CellOutcome::Failed("solver".into()),
        ..step
    };
    assert_eq!(deviation(&failed), None);
    assert!(!reproduces(&failed));
}

fn cell(t: Trajectory, ids: [&str; 6]) -> Cell {
    cells(&SweepScope::full(vec![t]))
        .into_iter()
        .find(|c| {
            [
                c.solver.id,
                c.derivative.id,
                c.horizon.id,
                c.start.id,
                c.wheels.id,
                c.heading.id,
            ] == ids
        })
        .unwrap()
}

fn ran(run: &CellRun) -> CellMetrics {
    match &run.outcome {
        CellOutcome::Ran(m) => *m,
        other => panic!("{other:?}"),
    }
}

#[test]
fn discrete_cells_agree_with_the_documented_runs_of_the_paper_gains() {
    // docs/paper-reproduction.md, "The paper's HBPO gains through our
    // simulation" (the paper_gains example, its own code path): dt 0.01,
    // wheels <= 40 rad/s, plain PID, from the origin: step ISE 5.0567,
    // circle ISE 1.144e5 (mean position error 36.0518 m).
    let step = ran(&run_cell(&cell(
        Trajectory::Step,
        ["discrete", "ideal", "one-period", "origin", "40", "wrapped"],
    ))
    .unwrap());
    assert!((step.ise - 5.0567).abs() < 1e-4, "{step:?}");
    assert_eq!(step.steps, 1000);
    let circle = ran(&run_cell(&cell(
        Trajectory::Circle,
        ["discrete", "ideal", "one-period", "origin", "40", "wrapped"],
    ))
    .unwrap());
    assert!((circle.ise / 1.144e5 - 1.0).abs() < 1e-3, "{circle:?}");
    assert!((circle.mean_position_error - 36.0518).abs() < 1e-4, "{circle:?}");
    // Without a wheel limit the plain discrete PID diverges (documented at
    // t = 0.02 s) and stops early.
    let free = ran(&run_cell(&cell(
        Trajectory::Circle,
        ["discrete", "ideal", "one-period", "origin", "none", "wrapped"],
    ))
    .unwrap());
    assert!(free.diverged && free.duration < 0.1, "{free:?}");
    // The discrete controller has no unwrapped heading error.
    let unwrapped = run_cell(&cell(
        Trajectory::Step,
        ["discrete", "ideal", "one-period", "origin", "40", "unwrapped"],
    ))
    .unwrap();
    assert!(matches!(unwrapped.outcome, CellOutcome::NotRun(_)));
}

#[test]
fn continuous_cells_agree_with_the_ideal_derivatives_closed_form_on_the_reference() {
    // Started on the circle without a wheel limit, the ideal-derivative
    // loop stays at the stand-off: the distance error is d_o = 0.05 m to
    // within the transient (mean position error close to 0.05 m).
    let m = ran(&run_cell(&cell(
        Trajectory::Circle,
        ["ode45", "ideal", "one-period", "on-reference", "none", "wrapped"],
    ))
    .unwrap());
    assert!(!m.diverged);
    assert!((m.mean_position_error - 0.05).abs() < 0.01, "{m:?}");
    assert!(m.ise < 0.05, "{m:?}");
}

#[test]
fn ode45_cells_are_judged_by_their_tight_twins() {
    use super::report::{Convergence, converged_deviation, convergence, reproducing, tolerance_limited, verdict_line};
    let t = Trajectory::Circle;
    let with_solver = |solver: &str, scale: f64| {
        let mut run = run_with(t, scale, false);
        run.setup.solver = solver.to_owned();
        run
    };
    // ode45 30 % above the paper, its tight twin 4 % above: the ode45 cell
    // is tolerance-limited and reproduces by its converged values.
    let sweep = SweepResults {
        scope: SweepScope::full(vec![t]),
        cells: vec![with_solver("ode45", 1.3), with_solver("tight", 1.04)],
    };
    let ode45 = &sweep.cells[0];
    match convergence(&sweep, ode45) {
        Convergence::Limited(gap, tight) => {
            assert!((gap - (1.3 / 1.04 - 1.0)).abs() < 1e-12, "{gap}");
            assert_eq!(CellOutcome::Ran(tight), sweep.cells[1].outcome);
        }
        other => panic!("{other:?}"),
    }
    assert!((deviation(ode45).unwrap() - 0.3).abs() < 1e-12);
    assert!((converged_deviation(&sweep, ode45).unwrap() - 0.04).abs() < 1e-12);
    assert_eq!(reproducing(&sweep, t).len(), 2);
    assert_eq!(tolerance_limited(&sweep, t).len(), 1);
    assert!(verdict_line(&sweep, t).contains("1 of 1 cells under ode45's defaults are tolerance-limited"));
    // Within 5 %: converged; the tight cell itself and a discrete cell are
    // not checked; without a finished twin, the cell's own values count.
    let close = SweepResults {
        scope: SweepScope::full(vec![t]),
        cells: vec![with_solver("ode45", 1.06), with_solver("tight", 1.04)],
    };
    assert!(matches!(convergence(&close, &close.cells[0]), Convergence::Converged(g) if g < 0.05));
    assert_eq!(convergence(&close, &close.cells[1]), Convergence::NotApplicable);
    let mut failed = with_solver("tight", 1.0);
    failed.outcome = CellOutcome::Failed("step cap".into());
    let unchecked = SweepResults {
        scope: SweepScope::full(vec![t]),
        cells: vec![with_solver("ode45", 1.3), failed],
    };
    assert!(matches!(
        convergence(&unchecked, &unchecked.cells[0]),
        Convergence::Unchecked(_)
    ));
    assert!((converged_deviation(&unchecked, &unchecked.cells[0]).unwrap() - 0.3).abs() < 1e-12);
}
