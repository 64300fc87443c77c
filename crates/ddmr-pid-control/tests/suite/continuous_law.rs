//! A memoryless law in continuous time (`simulate_continuous_law`):
//! Kanayama's tracker on the paper's circle keeps its Lyapunov function
//! non-increasing and converges, and the discrete loop at a small step
//! tends to the continuous run at first order in the step.

use ddmr_kinematics::{DiffDrive, Pose2};
use ddmr_pid_control::ode::OdeOptions;
use ddmr_pid_control::{
    Circle, ContinuousConfig, ContinuousRun, Kanayama, KanayamaGains, Reference, SimConfig, simulate,
    simulate_continuous_law,
};

const START: Pose2 = Pose2 {
    x: 1.5,
    y: 0.0,
    theta: 1.0,
};

fn kanayama() -> Kanayama {
    Kanayama::new(KanayamaGains::default()).unwrap()
}

fn sim(duration: f64) -> SimConfig {
    SimConfig::default()
        .with_duration(duration)
        .unwrap()
        .with_initial_pose(START)
        .unwrap()
}

fn continuous(duration: f64, ode: OdeOptions) -> ContinuousRun {
    let config = ContinuousConfig::default().with_ode(ode);
    simulate_continuous_law(
        &DiffDrive::default(),
        &kanayama(),
        &Circle::paper(),
        &sim(duration),
        &config,
    )
    .unwrap()
}

/// Kanayama et al.'s Lyapunov function of the error in the robot's frame,
/// `V = (e_x² + e_y²) / 2 + (1 - cos e_theta) / ky`, whose derivative along
/// the unsaturated loop is `-kx e_x² - v_r ktheta sin² e_theta / ky <= 0`.
fn lyapunov(pose: &Pose2, t: f64) -> f64 {
    let e = pose.relative(&Circle::paper().sample(t).pose);
    let ky = KanayamaGains::default().ky;
    0.5 * (e.x * e.x + e.y * e.y) + (1.0 - libm::cos(e.theta)) / ky
}

#[test]
fn kanayama_keeps_its_lyapunov_function_non_increasing_and_converges_on_the_circle() {
    let v0 = lyapunov(&START, 0.0);
    let mut previous = v0;
    for k in 1..=40 {
        let t = 0.5 * f64::from(k);
        let run = continuous(t, OdeOptions::tight());
        assert!(!run.diverged);
        let v = lyapunov(&run.final_pose, t);
        // The tight tolerances (1e-10) bound the solver's error in V far below this.
        assert!(v <= previous + 1e-9, "V rose from {previous} to {v} at t = {t}");
        previous = v;
    }
    // Linearised, the errors decay at 0.5 /s at the slowest (kx = 2, the
    // cross-track pair critically damped at 5 v_r = 0.5 rad/s): after 20 s
    // V, quadratic in them, is at most about 1e-7 of its start.
    assert!(previous < 1e-6 * v0, "V(20) = {previous}, V(0) = {v0}");
    // A whole lap at ode45's default tolerances ends on the reference
    // (back at (2, 0)), the contracting loop keeping the solver's error
    // well inside its 1e-3 relative tolerance.
    let lap = continuous(Circle::paper().period(), OdeOptions::ode45());
    let end = Circle::paper().sample(Circle::paper().period()).pose;
    assert!(lap.final_pose.distance(&end) < 1e-4, "{:?}", lap.final_pose);
    assert!(lap.metrics.mean_position_error < 0.05, "{:?}", lap.metrics);
    assert!(lap.stats.switches == 0 && lap.stats.accepted > 0);
}

#[test]
fn the_discrete_loop_tends_to_the_continuous_run_at_first_order_in_the_step() {
    // During the transient (5 s), where the command changes fastest.
    let t = 5.0;
    let exact = continuous(t, OdeOptions::tight());
    let gap = |dt: f64| {
        let trace = simulate(
            &DiffDrive::default(),
            &mut kanayama(),
            &Circle::paper(),
            &sim(t).with_dt(dt).unwrap(),
        )
        .unwrap();
        let last = trace.last().unwrap();
        assert!((last.t - t).abs() < 1e-9);
        let m = trace.metrics();
        (
            last.pose.distance(&exact.final_pose),
            (m.ise - exact.metrics.ise).abs() / exact.metrics.ise,
        )
    };
    let (coarse, fine) = (gap(2e-3), gap(1e-3));
    // The discrete loop holds each command for dt (exactly integrated), the
    // continuous one follows it: the gap is O(dt), halving with the step.
    let ratio = coarse.0 / fine.0;
    assert!((1.6..2.4).contains(&ratio), "position gaps {coarse:?} {fine:?}");
    // Holding a command for dt lags the robot by about v dt / 2, 5e-5 m at
    // 0.1 m/s and dt = 1 ms: the pose is within 1e-4 m, and the ISE within
    // 0.1 % (the trapezoidal sum adds only O(dt²)).
    assert!(fine.0 < 1e-4 && fine.1 < 1e-3, "{fine:?}");
}
