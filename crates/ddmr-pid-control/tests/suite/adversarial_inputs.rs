//! The continuous loops and the batched costs from adversarial numbers
//! (NaN, infinities, zero, subnormals, huge values, wrong lengths): every
//! constructor returns a typed error or a value, every run returns a typed
//! error or a checked result (a final pose that is finite unless the run
//! diverged), and no batched cost is NaN.

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::ode::OdeOptions;
use ddmr_pid_control::{
    Circle, ContinuousConfig, ContinuousRun, ControlError, Kanayama, KanayamaCost, KanayamaGains, SimConfig,
    TrackingController, TrackingCost, TrackingGains, simulate_continuous, simulate_continuous_law,
};
use proptest::prelude::*;

#[path = "../../../../tests/support/adversarial_floats.rs"]
mod adversarial_floats;

/// The shared adversarial values, with ordinary ones in `-50.0..50.0`.
fn nasty() -> impl Strategy<Value = f64> {
    adversarial_floats::nasty(-50.0..50.0)
}

fn robot() -> impl Strategy<Value = Option<DiffDrive>> {
    (nasty(), nasty(), prop::option::of(nasty())).prop_map(|(r, d, limit)| {
        let drive = DiffDrive::new(r, d).ok()?;
        match limit {
            Some(l) => drive.with_max_wheel_speed(l).ok(),
            None => Some(drive),
        }
    })
}

/// A short run (at most 1 s simulated) from adversarial settings, or `None`
/// when a setter refused one.
fn sim() -> impl Strategy<Value = Option<SimConfig>> {
    (nasty(), nasty(), nasty(), nasty(), nasty()).prop_map(|(duration, start, x, theta, divergence)| {
        let duration = if duration > 0.0 && duration <= 1.0 {
            duration
        } else {
            0.5
        };
        SimConfig::default()
            .with_duration(duration)
            .and_then(|c| c.with_start_time(start))
            .and_then(|c| c.with_initial_pose(Pose2::new(x, 0.5, theta)))
            .and_then(|c| c.with_divergence_distance(divergence))
            .ok()
    })
}

fn ode() -> impl Strategy<Value = OdeOptions> {
    (nasty(), nasty(), 1e-3f64..1.0).prop_map(|(rel, abs, max_step)| {
        let base = OdeOptions::ode45();
        let o = base.with_tolerances(rel.abs().max(1e-8), abs).unwrap_or(base);
        o.with_max_step(max_step).unwrap_or(o)
    })
}

fn check_run(r: &Result<ContinuousRun, ControlError>) -> Result<(), TestCaseError> {
    if let Ok(run) = r
        && !run.diverged
    {
        let p = run.final_pose;
        prop_assert!(p.x.is_finite() && p.y.is_finite() && p.theta.is_finite(), "{p:?}");
        prop_assert!(
            !run.metrics.ise_distance.is_nan() && !run.metrics.ise_heading.is_nan(),
            "{:?}",
            run.metrics
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn continuous_runs_are_refused_or_checked(
        drive in robot(), sim in sim(), ode in ode(), gains in prop::array::uniform6(nasty()),
        standoff in nasty(), n in nasty(),
    ) {
        let (Some(drive), Some(sim)) = (drive, sim) else { return Ok(()) };
        let config = ContinuousConfig::new().with_ode(ode);
        let config = config
            .with_derivative(ddmr_pid_control::Derivative::Filtered { n, start_at_error: false })
            .unwrap_or(config);
        let Ok(ctrl) = TrackingController::new(TrackingGains::from(gains)) else { return Ok(()) };
        let ctrl = ctrl.with_standoff(standoff).unwrap_or(ctrl).with_drive(drive);
        check_run(&simulate_continuous(&drive, &ctrl, &Circle::paper(), &sim, &config))?;
    }

    #[test]
    fn continuous_law_runs_are_refused_or_checked(
        drive in robot(), sim in sim(), ode in ode(), gains in prop::array::uniform3(nasty()),
    ) {
        let (Some(drive), Some(sim)) = (drive, sim) else { return Ok(()) };
        let Ok(law) = Kanayama::new(KanayamaGains { kx: gains[0], ky: gains[1], ktheta: gains[2] }) else { return Ok(()) };
        let law = law.with_drive(drive);
        let config = ContinuousConfig::new().with_ode(ode);
        check_run(&simulate_continuous_law(&drive, &law, &Circle::paper(), &sim, &config))?;
    }

    #[test]
    fn batched_costs_are_never_nan(
        drive in robot(), gains in prop::collection::vec(nasty(), 0..20), rows in 0usize..4,
    ) {
        let Some(drive) = drive else { return Ok(()) };
        let sim = SimConfig::default().with_duration(0.3).expect("valid");
        let Ok(tracking) = TrackingCost::new(drive, &Circle::paper(), &sim) else { return Ok(()) };
        let Ok(kanayama) = KanayamaCost::new(drive, &Circle::paper(), &sim) else { return Ok(()) };
        // Any slice against any number of outputs (the lengths need not match).
        let mut out = vec![0.0; rows];
        tracking.evaluate_batch(&gains, &mut out);
        prop_assert!(out.iter().all(|c| !c.is_nan()), "{out:?}");
        kanayama.evaluate_batch(&gains, &mut out);
        prop_assert!(out.iter().all(|c| !c.is_nan()), "{out:?}");
        prop_assert!(!tracking.evaluate(&gains).is_nan());
        prop_assert!(!kanayama.evaluate(&gains).is_nan());
        prop_assert!(!tracking.evaluate_reference(&gains).is_nan());
    }
}
