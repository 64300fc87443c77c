//! The figures of the tracking experiments: convergence curves per
//! optimizer and the response of the hypothesis optimizer's median run.

use ddmr_pid_control::Trace;

use super::{algorithms, capitalise, median_run, runs_of};
use crate::figure::{LineFigure, Series};
use crate::summary::quantile;
use crate::table::fmt_sig;
use crate::tracking::{ControllerKind, TrackingRun, TrackingSetup, Trajectory, applied_twist, paper, trace_of};
use crate::{ExperimentError, Figure};

/// Convergence curves of one trajectory: median and interquartile band over seeds per optimizer.
///
/// # Errors
/// [`ExperimentError::Figure`] if nothing can be drawn.
pub fn convergence_figure(runs: &[TrackingRun], t: Trajectory) -> Result<Figure, ExperimentError> {
    // The curves of all optimizers end within a fraction of a percent of one
    // another, so the figure shows the excess over the best cost any run
    // found (plus 1e-6 of it, so the best run stays on the log axis).
    let best = runs
        .iter()
        .filter(|r| r.trajectory == t && r.controller == ControllerKind::Pid)
        .map(|r| r.cost)
        .fold(f64::INFINITY, f64::min);
    let offset = 1e-6 * best.abs().max(1e-12);
    let mut fig = LineFigure::new(
        format!(
            "Convergence, {}: cost above the best found ({}), median and IQR",
            t.slug(),
            fmt_sig(best, 6)
        ),
        "iteration",
        "best-so-far cost - best found",
    )
    .log_y();
    for alg in algorithms(runs) {
        let curves: Vec<&Vec<f64>> = runs_of(runs, t, ControllerKind::Pid, alg)
            .map(|r| &r.convergence)
            .collect();
        let len = curves.iter().map(|c| c.len()).min().unwrap_or(0);
        let mut pts = Vec::with_capacity(len);
        let mut band = Vec::with_capacity(len);
        for k in 0..len {
            let col: Vec<f64> = curves.iter().map(|c| c[k] - best + offset).collect();
            let x = k as f64;
            pts.push((x, quantile(&col, 0.5).unwrap_or(f64::NAN)));
            band.push((
                x,
                quantile(&col, 0.25).unwrap_or(f64::NAN),
                quantile(&col, 0.75).unwrap_or(f64::NAN),
            ));
        }
        fig.series.push(Series::new(alg, pts).with_band(band));
    }
    Ok(Figure::new(format!("convergence_{}.svg", t.slug()), fig.to_svg()?))
}

/// The response figures of one trajectory for the HBPO median run (and the
/// Kanayama median run when present): x-y trajectory, step or theta
/// response, velocities, wheel speeds and errors.
///
/// # Errors
/// [`ExperimentError`] if a simulation or a figure fails.
pub fn response_figures(
    setup: &TrackingSetup,
    runs: &[TrackingRun],
    t: Trajectory,
) -> Result<Vec<Figure>, ExperimentError> {
    let mut out = Vec::new();
    let Some(hb) = median_run(runs, t, ControllerKind::Pid, paper::HYPOTHESIS) else {
        return Ok(out);
    };
    let trace = trace_of(setup, t, ControllerKind::Pid, &hb.gains)?;
    let kan = median_run(runs, t, ControllerKind::Kanayama, paper::HYPOTHESIS)
        .map(|r| trace_of(setup, t, ControllerKind::Kanayama, &r.gains))
        .transpose()?;
    let s = t.slug();
    let series = |tr: &Trace, f: &dyn Fn(&ddmr_pid_control::TraceSample) -> (f64, f64)| -> Vec<(f64, f64)> {
        tr.samples().iter().map(f).collect()
    };
    let mut xy = LineFigure::new(
        format!("{} trajectory: reference and robot (HBPO gains)", capitalise(s)),
        "x (m)",
        "y (m)",
    )
    .equal_aspect()
    .with(
        Series::new(
            "reference",
            series(&trace, &|p| (p.reference.pose.x, p.reference.pose.y)),
        )
        .dashed(),
    )
    .with(Series::new("PID (HBPO)", series(&trace, &|p| (p.pose.x, p.pose.y))));
    if let Some(k) = &kan {
        xy.series
            .push(Series::new("Kanayama (HBPO)", series(k, &|p| (p.pose.x, p.pose.y))));
    }
    out.push(Figure::new(format!("{s}_trajectory.svg"), xy.to_svg()?));
    if t == Trajectory::Step {
        let step = TrackingSetup::step_reference();
        let f = LineFigure::new("Step response: lateral offset (HBPO gains)", "t (s)", "y (m)")
            .with(Series::new("reference", series(&trace, &|p| (p.t, p.reference.pose.y))).dashed())
            .with(Series::new("robot", series(&trace, &|p| (p.t, p.pose.y))))
            .with(Series::new(
                "target",
                vec![
                    (step.step_time(), step.height()),
                    (trace.last().map_or(10.0, |l| l.t), step.height()),
                ],
            ));
        out.push(Figure::new("step_response.svg".to_string(), f.to_svg()?));
    }
    let th = LineFigure::new(format!("Theta response, {s} (HBPO gains)"), "t (s)", "θ (rad)")
        .with(Series::new("reference θ", series(&trace, &|p| (p.t, p.reference.pose.theta))).dashed())
        .with(Series::new("robot θ", series(&trace, &|p| (p.t, p.pose.theta))));
    out.push(Figure::new(format!("{s}_theta.svg"), th.to_svg()?));
    let robot = setup.robot()?;
    let vel = LineFigure::new(
        format!("Linear and angular velocity (applied), {s} (HBPO gains)"),
        "t (s)",
        "v (m/s), ω (rad/s)",
    )
    .with(Series::new("v", series(&trace, &|p| (p.t, applied_twist(&robot, p).v))))
    .with(Series::new(
        "ω",
        series(&trace, &|p| (p.t, applied_twist(&robot, p).omega)),
    ));
    out.push(Figure::new(format!("{s}_velocities.svg"), vel.to_svg()?));
    let wheels = LineFigure::new(format!("Wheel speeds, {s} (HBPO gains)"), "t (s)", "rad/s")
        .with(Series::new("right", series(&trace, &|p| (p.t, p.wheels.right))))
        .with(Series::new("left", series(&trace, &|p| (p.t, p.wheels.left))));
    out.push(Figure::new(format!("{s}_wheels.svg"), wheels.to_svg()?));
    let err = LineFigure::new(format!("Position and theta error, {s} (HBPO gains)"), "t (s)", "m, rad")
        .with(Series::new(
            "position error (m)",
            series(&trace, &|p| (p.t, p.position_error())),
        ))
        .with(Series::new(
            "θ error (rad)",
            series(&trace, &|p| (p.t, p.heading_error())),
        ));
    out.push(Figure::new(format!("{s}_errors.svg"), err.to_svg()?));
    Ok(out)
}
