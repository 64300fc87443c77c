//! The metrics of a tuned controller: its full simulation with the tuned
//! gains and what is measured on the trace.

use ddmr_kinematics::DiffDrive;
use ddmr_pid_control::{Kanayama, KanayamaGains, Trace, TrackingController, TrackingGains, simulate, step_metrics};
use serde::{Deserialize, Serialize};

use super::{ControllerKind, TrackingSetup, Trajectory};
use crate::ExperimentError;

/// The metrics of one tuned controller, from one full simulation with its gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// The paper's ISE (eq. 24) of the PID's error signals over the run.
    #[serde(with = "crate::json_float")]
    pub ise: f64,
    /// Mean |theta_r - theta|, rad.
    #[serde(with = "crate::json_float")]
    pub mean_abs_theta_error: f64,
    /// RMS of theta_r - theta, rad.
    #[serde(with = "crate::json_float")]
    pub rms_theta_error: f64,
    /// Mean distance to the reference point, m.
    #[serde(with = "crate::json_float")]
    pub mean_position_error: f64,
    /// RMS distance to the reference point, m.
    #[serde(with = "crate::json_float")]
    pub rms_position_error: f64,
    /// Step only: |1 m - final lateral offset|, m.
    #[serde(with = "crate::json_float::option")]
    pub steady_state_error: Option<f64>,
    /// Step only: overshoot, % of the step.
    #[serde(with = "crate::json_float::option")]
    pub overshoot_percent: Option<f64>,
    /// Step only: 10-90% rise time, s.
    #[serde(with = "crate::json_float::option")]
    pub rise_time: Option<f64>,
    /// Step only: 2% settling time, s.
    #[serde(with = "crate::json_float::option")]
    pub settling_time: Option<f64>,
    /// Mean applied linear velocity (after the wheel limit), m/s.
    #[serde(with = "crate::json_float")]
    pub mean_v: f64,
    /// Mean applied angular velocity (after the wheel limit), rad/s.
    #[serde(with = "crate::json_float")]
    pub mean_omega: f64,
}

/// Simulates `controller` with the set-up's robot and returns the trace.
///
/// # Errors
/// [`ExperimentError`] if the simulation cannot be configured.
pub fn trace_of(
    setup: &TrackingSetup,
    trajectory: Trajectory,
    controller: ControllerKind,
    gains: &[f64],
) -> Result<Trace, ExperimentError> {
    let robot = setup.robot()?;
    let reference = TrackingSetup::reference(trajectory);
    let config = setup.sim_config()?;
    let trace = match controller {
        ControllerKind::Pid => {
            let g = TrackingGains::try_from(gains)?;
            let mut c = TrackingController::new(g)?;
            simulate(&robot, &mut c, reference.as_ref(), &config)?
        }
        ControllerKind::Kanayama => {
            let arr: [f64; 3] = gains.try_into().map_err(|_| ExperimentError::GainCount(gains.len()))?;
            let mut c = Kanayama::new(KanayamaGains::from(arr))?.with_drive(robot);
            simulate(&robot, &mut c, reference.as_ref(), &config)?
        }
    };
    Ok(trace)
}

/// The body velocity the wheels actually produced at a sample (the
/// controller's command after the wheel limit).
pub fn applied_twist(robot: &DiffDrive, sample: &ddmr_pid_control::TraceSample) -> ddmr_kinematics::Twist {
    robot.to_twist(sample.wheels)
}

/// The metrics of a simulation trace (velocities as applied by `robot`'s wheels).
pub fn metrics_of(robot: &DiffDrive, trajectory: Trajectory, trace: &Trace) -> RunMetrics {
    let m = trace.metrics();
    let n = trace.samples().len().max(1) as f64;
    let mean_v = trace.samples().iter().map(|s| applied_twist(robot, s).v).sum::<f64>() / n;
    let mean_omega = trace
        .samples()
        .iter()
        .map(|s| applied_twist(robot, s).omega)
        .sum::<f64>()
        / n;
    let mut out = RunMetrics {
        ise: if trace.diverged() { f64::INFINITY } else { m.ise },
        mean_abs_theta_error: m.mean_abs_heading_error,
        rms_theta_error: m.rms_heading_error,
        mean_position_error: m.mean_position_error,
        rms_position_error: m.rms_position_error,
        steady_state_error: None,
        overshoot_percent: None,
        rise_time: None,
        settling_time: None,
        mean_v,
        mean_omega,
    };
    if trajectory == Trajectory::Step {
        let step = TrackingSetup::step_reference();
        let (t, y) = step.response(trace.samples().iter().map(|s| (s.t, s.pose)));
        if let Ok(sm) = step_metrics(&t, &y, 0.0, step.height()) {
            out.steady_state_error = Some(sm.steady_state_error);
            out.overshoot_percent = Some(sm.overshoot_percent);
            out.rise_time = sm.rise_time;
            out.settling_time = sm.settling_time;
        }
    }
    out
}
