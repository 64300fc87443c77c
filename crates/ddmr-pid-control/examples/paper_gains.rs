//! Runs the paper's HBPO-tuned gains (Tables III, VI, VIII) through this
//! crate's simulation, without any tuning, and prints the paper's metrics
//! beside ours. `cargo run -p ddmr-pid-control --release --example paper_gains`.

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::{
    AntiWindup, Circle, ControlError, Infinity, Pid, PidGains, Reference, SimConfig, Step, TrackingController,
    TrackingGains, simulate, step_metrics,
};

struct Case {
    name: &'static str,
    gains: [f64; 6],
    reference: Box<dyn Reference>,
    /// The paper's ISE, mean |theta err|, RMS theta err, mean pos err, RMS pos err (NaN: not reported).
    paper: [f64; 5],
}

/// One simulation set-up: time step, wheel limit, derivative filter time constant.
struct Setup {
    label: &'static str,
    dt: f64,
    limit: Option<f64>,
    filter: f64,
    anti_windup: AntiWindup,
}

fn controller(gains: [f64; 6], drive: DiffDrive, setup: &Setup) -> Result<TrackingController, ControlError> {
    let g = TrackingGains::from(gains);
    let linear = Pid::new(PidGains::from(g.linear))?.with_derivative_filter(setup.filter)?;
    let angular = Pid::new(PidGains::from(g.angular))?.with_derivative_filter(setup.filter)?;
    TrackingController::from_pids(linear, angular)
        .with_drive(drive)
        .with_anti_windup(setup.anti_windup)
}

fn main() -> Result<(), ControlError> {
    let cases = [
        Case {
            name: "step (Table III/IV)",
            gains: [73.0033, 24.0381, 0.0, 45.6146, 0.0, 100.0],
            reference: Box::new(Step::default()),
            paper: [7.793504, f64::NAN, f64::NAN, 0.0163, f64::NAN],
        },
        Case {
            name: "circle (Table V/VI)",
            gains: [17.1237, 58.1017, 71.6045, 28.4260, 0.0, 82.3290],
            reference: Box::new(Circle::paper()),
            paper: [177.3844145, 4.8e-3, 0.018166, 0.06788, 0.421388],
        },
        Case {
            name: "infinity (Table VII/VIII)",
            gains: [3.1741, 85.5424, 69.1278, 100.0, 63.8467, 0.5572],
            reference: Box::new(Infinity::paper()),
            paper: [110.1002824, 7.955e-3, 0.01984, 0.105344, 0.47707],
        },
    ];
    let setups = [
        Setup {
            label: "dt 0.01, no wheel limit, plain PID",
            dt: 0.01,
            limit: None,
            filter: 0.0,
            anti_windup: AntiWindup::None,
        },
        Setup {
            label: "dt 0.01, wheels <= 40 rad/s, plain PID",
            dt: 0.01,
            limit: Some(40.0),
            filter: 0.0,
            anti_windup: AntiWindup::None,
        },
        Setup {
            label: "dt 1e-4, no wheel limit, derivative filter 0.01 s",
            dt: 1e-4,
            limit: None,
            filter: 0.01,
            anti_windup: AntiWindup::None,
        },
        Setup {
            label: "dt 1e-4, wheels <= 40 rad/s, derivative filter 0.01 s",
            dt: 1e-4,
            limit: Some(40.0),
            filter: 0.01,
            anti_windup: AntiWindup::None,
        },
        Setup {
            label: "dt 1e-4, wheels <= 40 rad/s, derivative filter 0.01 s, clamping anti-windup",
            dt: 1e-4,
            limit: Some(40.0),
            filter: 0.01,
            anti_windup: AntiWindup::Clamping,
        },
    ];
    println!(
        "| case | start | set-up | ISE | mean abs heading err | RMS heading err | mean pos err | RMS pos err | diverged |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for case in &cases {
        let p = case.paper;
        println!(
            "| {} | ? | **paper** | {} | {} | {} | {} | {} | |",
            case.name,
            fmt(p[0]),
            fmt(p[1]),
            fmt(p[2]),
            fmt(p[3]),
            fmt(p[4])
        );
        let on_reference = case.reference.sample(0.0).pose;
        for (start_name, start) in [("origin", Pose2::default()), ("on reference", on_reference)] {
            for s in &setups {
                let drive = match s.limit {
                    Some(l) => DiffDrive::default().with_max_wheel_speed(l)?,
                    None => DiffDrive::default(),
                };
                let mut ctrl = controller(case.gains, drive, s)?;
                let config = SimConfig::default().with_dt(s.dt)?.with_initial_pose(start)?;
                let trace = simulate(&drive, &mut ctrl, &case.reference, &config)?;
                let m = trace.metrics();
                let extra = if case.name.starts_with("step") {
                    let step = Step::default();
                    let (t, y) = step.response(trace.samples().iter().map(|s| (s.t, s.pose)));
                    match step_metrics(&t, &y, 0.0, step.height()) {
                        Ok(sm) => format!(
                            " (step: rise {} s, OS {:.3}%, SSE {:.2e} m)",
                            sm.rise_time.map_or("-".into(), |r| format!("{r:.3}")),
                            sm.overshoot_percent,
                            sm.steady_state_error
                        ),
                        Err(e) => format!(" (step metrics: {e})"),
                    }
                } else {
                    String::new()
                };
                println!(
                    "| {} | {} | {}{} | {} | {} | {} | {} | {} | {} |",
                    case.name,
                    start_name,
                    s.label,
                    extra,
                    fmt(m.ise),
                    fmt(m.mean_abs_heading_error),
                    fmt(m.rms_heading_error),
                    fmt(m.mean_position_error),
                    fmt(m.rms_position_error),
                    if trace.diverged() {
                        format!("yes, at t = {:.2} s", trace.last().map_or(0.0, |l| l.t))
                    } else {
                        "no".into()
                    }
                );
            }
        }
    }
    Ok(())
}

fn fmt(x: f64) -> String {
    if x.is_nan() {
        "n/r".into()
    } else if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e4) {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}
