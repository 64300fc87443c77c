use super::system::{LoopSystem, STATES};
use super::*;
use crate::ode::{Dopri5, OdeOptions};
use crate::{Circle, Pid, PidGains, ReferenceSample, TrackingGains, TrackingMetrics, simulate};
use ddmr_kinematics::WheelSpeeds;

/// A point at rest at `(x, 0)`: with the robot at the origin facing it,
/// the heading error stays 0 and the distance loop is one-dimensional.
struct Fixed(f64);
impl Reference for Fixed {
    fn sample(&self, _t: f64) -> ReferenceSample {
        ReferenceSample {
            pose: Pose2::new(self.0, 0.0, 0.0),
            ..ReferenceSample::default()
        }
    }
}

const D_O: f64 = crate::DEFAULT_STANDOFF;

fn pid(linear: [f64; 3]) -> TrackingController {
    TrackingController::new(TrackingGains::new(linear, [0.0; 3])).unwrap()
}

fn run(
    plant: &DiffDrive,
    c: &TrackingController,
    r: &dyn Reference,
    t: f64,
    config: ContinuousConfig,
) -> ContinuousRun {
    let sim = SimConfig::default().with_duration(t).unwrap();
    simulate_continuous(plant, c, r, &sim, &config).unwrap()
}

fn tight() -> ContinuousConfig {
    ContinuousConfig::default().with_ode(OdeOptions::tight())
}

#[test]
fn proportional_approach_matches_its_closed_form() {
    // e' = -kp e: e = e0 exp(-kp t), ISE = e0² / (2 kp) (1 - exp(-2 kp T)).
    let (kp, t, e0) = (0.5, 10.0, 2.0 - D_O);
    let r = run(&DiffDrive::default(), &pid([kp, 0.0, 0.0]), &Fixed(2.0), t, tight());
    let ise = e0 * e0 / (2.0 * kp) * (1.0 - libm::exp(-2.0 * kp * t));
    assert!((r.metrics.ise - ise).abs() < 1e-8 * ise, "{} vs {ise}", r.metrics.ise);
    assert_eq!(r.metrics.ise_heading, 0.0);
    let x_end = 2.0 - D_O - e0 * libm::exp(-kp * t);
    assert!((r.final_pose.x - x_end).abs() < 1e-9);
    // Mean distance: d_o + e0 (1 - exp(-kp T)) / (kp T).
    let mean = D_O + e0 * (1.0 - libm::exp(-kp * t)) / (kp * t);
    assert!((r.metrics.mean_position_error - mean).abs() < 1e-8);
    assert_eq!(r.stats.switches, 0);
}

#[test]
fn ideal_derivative_divides_the_gain_by_one_plus_kd() {
    // v = kp e + kd e', e' = -v: e' = -kp / (1 + kd) e.
    let (kp, kd, t, e0) = (0.8, 0.6, 8.0, 3.0 - D_O);
    let config = tight().with_derivative(Derivative::Ideal).unwrap();
    let r = run(&DiffDrive::default(), &pid([kp, 0.0, kd]), &Fixed(3.0), t, config);
    let rate = kp / (1.0 + kd);
    let ise = e0 * e0 / (2.0 * rate) * (1.0 - libm::exp(-2.0 * rate * t));
    assert!((r.metrics.ise - ise).abs() < 1e-8 * ise, "{} vs {ise}", r.metrics.ise);
}

#[test]
fn filtered_derivative_matches_the_matrix_exponential() {
    // z = (e, x_f): e' = -(kp e + kd N (e - x_f)), x_f' = N (e - x_f).
    let (kp, kd, n, t, e0) = (0.8, 0.3, 20.0, 3.0, 2.0 - D_O);
    for start_at_error in [false, true] {
        let config = tight()
            .with_derivative(Derivative::Filtered { n, start_at_error })
            .unwrap();
        let r = run(&DiffDrive::default(), &pid([kp, 0.0, kd]), &Fixed(2.0), t, config);
        let a = nalgebra::Matrix2::new(-(kp + kd * n), kd * n, n, -n);
        let z0 = nalgebra::Vector2::new(e0, if start_at_error { e0 } else { 0.0 });
        let z = (a * t).exp() * z0;
        let x_end = 2.0 - D_O - z[0];
        assert!(
            (r.final_pose.x - x_end).abs() < 1e-8,
            "{start_at_error}: {} vs {x_end}",
            r.final_pose.x
        );
    }
}

#[test]
fn saturation_is_located_and_matches_its_closed_form() {
    // Far from the point the wheels saturate: e' = -v_max until
    // kp e = v_max at t_s, then e = (v_max / kp) exp(-kp (t - t_s)).
    let limit = 10.0;
    let plant = DiffDrive::default().with_max_wheel_speed(limit).unwrap();
    let v_max = plant
        .to_twist(WheelSpeeds {
            right: limit,
            left: limit,
        })
        .v;
    let (kp, t) = (2.0, 12.0);
    let target = 1.0 + D_O + 2.0 * v_max / kp * 4.0;
    let e0 = target - D_O;
    let r = run(&plant, &pid([kp, 0.0, 0.0]), &Fixed(target), t, tight());
    let t_s = (e0 - v_max / kp) / v_max;
    let e_s = v_max / kp;
    let ise =
        (e0.powi(3) - e_s.powi(3)) / (3.0 * v_max) + e_s * e_s / (2.0 * kp) * (1.0 - libm::exp(-2.0 * kp * (t - t_s)));
    assert!(t_s > 0.5 && t_s < t - 1.0);
    assert!((r.metrics.ise - ise).abs() < 1e-8 * ise, "{} vs {ise}", r.metrics.ise);
    assert_eq!(r.stats.switches, 1);
}

#[test]
fn default_tolerances_agree_with_tight_ones_on_the_circle() {
    let plant = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let c = TrackingController::new(TrackingGains::from([3.0, 0.5, 0.1, 8.0, 0.1, 0.2])).unwrap();
    let sim = SimConfig::default();
    let loose = simulate_continuous(&plant, &c, &Circle::paper(), &sim, &ContinuousConfig::default()).unwrap();
    let exact = simulate_continuous(&plant, &c, &Circle::paper(), &sim, &tight()).unwrap();
    let rel = (loose.metrics.ise - exact.metrics.ise).abs() / exact.metrics.ise;
    assert!(rel < 1e-2, "ode45 defaults off by {rel}");
    assert!(loose.stats.accepted < exact.stats.accepted);
}

#[test]
fn the_continuous_loop_is_the_limit_of_the_discrete_one() {
    // The discrete loop with the same filtered derivative (time constant
    // 1/N, no kick) and the wheel limit: its ISE approaches the continuous
    // one at first order in dt.
    let n = 100.0;
    let plant = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let gains = TrackingGains::from([3.0, 0.5, 0.1, 8.0, 0.1, 0.2]);
    let filtered = |g: [f64; 3]| {
        Pid::new(PidGains::from(g))
            .unwrap()
            .with_derivative_filter(1.0 / n)
            .unwrap()
    };
    let angular = filtered(gains.angular).with_angle_input(true);
    let discrete = TrackingController::from_pids(filtered(gains.linear), angular);
    let reference = Circle::paper();
    let sim = SimConfig::default()
        .with_duration(20.0)
        .unwrap()
        .with_initial_pose(Pose2::new(1.0, -0.5, 1.0))
        .unwrap();
    let config = tight()
        .with_derivative(Derivative::Filtered {
            n,
            start_at_error: true,
        })
        .unwrap();
    let cont = simulate_continuous(&plant, &discrete, &reference, &sim, &config).unwrap();
    assert!(cont.stats.switches >= 1, "the set-up should saturate: {:?}", cont.stats);
    let errors: Vec<f64> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&dt| {
            let mut c = discrete;
            let trace = simulate(&plant, &mut c, &reference, &sim.with_dt(dt).unwrap()).unwrap();
            (trace.metrics().ise - cont.metrics.ise).abs()
        })
        .collect();
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.6..2.5).contains(&ratio), "not first order: {errors:?}");
    }
    assert!(
        errors[2] < 5e-3 * cont.metrics.ise,
        "{errors:?} of {}",
        cont.metrics.ise
    );
}

#[test]
fn configuration_errors_are_typed() {
    assert!(
        ContinuousConfig::default()
            .with_derivative(Derivative::Filtered {
                n: 0.0,
                start_at_error: false
            })
            .is_err()
    );
    assert!(
        ContinuousConfig::default()
            .with_derivative(Derivative::Filtered {
                n: f64::NAN,
                start_at_error: false
            })
            .is_err()
    );
    // kd1 = 1 facing away from the point: 1 + kd1 cos(pi) = 0.
    let plant = DiffDrive::default();
    let sim = SimConfig::default()
        .with_duration(1.0)
        .unwrap()
        .with_initial_pose(Pose2::new(0.0, 0.0, core::f64::consts::PI))
        .unwrap();
    let config = ContinuousConfig::default().with_derivative(Derivative::Ideal).unwrap();
    let e = simulate_continuous(&plant, &pid([1.0, 0.0, 1.0]), &Fixed(2.0), &sim, &config).unwrap_err();
    assert!(matches!(e, ControlError::AlgebraicLoop { t, .. } if t == 0.0), "{e}");
}

/// Every reported metric of a run, in one array.
fn reported(m: &TrackingMetrics) -> [f64; 9] {
    [
        m.ise_distance,
        m.ise_heading,
        m.ise,
        m.iae,
        m.itae,
        m.mean_position_error,
        m.rms_position_error,
        m.mean_abs_heading_error,
        m.rms_heading_error,
    ]
}

/// The paper's circle gains, wheels limited to 40 rad/s, started on the
/// reference: the heading error `e_theta` is about 3e-3 rad, the ISE's
/// increments (about 5e-9 per step) far below the absolute tolerance 1e-6.
fn on_the_reference() -> (DiffDrive, TrackingController, Circle, SimConfig) {
    let plant = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let c = TrackingController::new(TrackingGains::paper_hbpo_circle()).unwrap();
    let circle = Circle::paper();
    let sim = SimConfig::default().with_initial_pose(circle.sample(0.0).pose).unwrap();
    (plant, c, circle, sim)
}

#[test]
fn integrals_are_those_of_the_computed_solution_under_default_tolerances() {
    // Independent quadratures of the same run: the solver driven here,
    // every step's dense output sampled at 32 midpoints (within 1 %), and
    // the trapezoidal rule on the accepted states alone (within 3 %). As a
    // state of the solver this integral drifts below zero here.
    let (plant, c, circle, sim) = on_the_reference();
    let config = ContinuousConfig::default();
    let run = simulate_continuous(&plant, &c, &circle, &sim, &config).unwrap();
    let system = LoopSystem::new(&plant, &c, &circle, &config);
    let y0 = system.initial_state(sim.initial_pose(), 0.0);
    let square = |e: f64| [e * e];
    let heading = |t: f64, y: &[f64; STATES]| square(system.signals(t, y).e_theta)[0];
    let (mut fine, mut trapezoid) = (0.0, 0.0);
    let mut previous = heading(0.0, &y0);
    let t_end = circle.duration().unwrap();
    Dopri5::new(*config.ode())
        .integrate(&system, 0.0, y0, t_end, |d| {
            let h = d.t_end() - d.t_start();
            for k in 0..32 {
                let t = d.t_start() + (f64::from(k) + 0.5) / 32.0 * h;
                fine += h / 32.0 * heading(t, &d.at(t));
            }
            let end = heading(d.t_end(), d.end_state());
            trapezoid += 0.5 * h * (previous + end);
            previous = end;
            true
        })
        .unwrap();
    let ise_heading = run.metrics.ise_heading;
    assert!(ise_heading > 0.0);
    assert!((ise_heading - fine).abs() < 1e-2 * fine, "{ise_heading:e} vs {fine:e}");
    // The accepted states jitter from step to step at the tolerance's level
    // (the steps sit at the stability limit of the filtered derivative), so
    // the rule on the states alone is the coarsest of the three.
    assert!(
        (ise_heading - trapezoid).abs() < 3e-2 * trapezoid,
        "{ise_heading:e} vs {trapezoid:e}"
    );
}

#[test]
fn default_tolerances_give_every_metric_of_the_tight_run() {
    // The pose's error is held to the absolute tolerance (under ode45's
    // relative rule the heading's tolerance grew with every turn, to 8e-3
    // rad after one period, above e_theta's 3e-3 rad, and the ISE of
    // e_theta came out 75 % low). Over one period and over 150 s (about
    // 2.4 turns), every reported metric under ode45's defaults is within
    // 1 % of the tight run, and each RMS error at least the mean.
    let (plant, c, circle, sim) = on_the_reference();
    for duration in [circle.duration().unwrap(), 150.0] {
        let sim = sim.with_duration(duration).unwrap();
        let exact = simulate_continuous(&plant, &c, &circle, &sim, &tight()).unwrap();
        let loose = simulate_continuous(&plant, &c, &circle, &sim, &ContinuousConfig::default()).unwrap();
        let (l, e) = (reported(&loose.metrics), reported(&exact.metrics));
        for k in 0..l.len() {
            assert!(
                e[k] > 0.0 && (l[k] - e[k]).abs() <= 1e-2 * e[k],
                "{duration} s, metric {k}: ode45 {:e}, tight {:e}",
                l[k],
                e[k]
            );
        }
        let m = loose.metrics;
        assert!(m.rms_position_error >= m.mean_position_error);
        assert!(m.rms_heading_error >= m.mean_abs_heading_error);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    #[test]
    fn rms_errors_are_never_below_the_mean_ones(
        kp1 in 0.1f64..10.0, ki1 in 0.0f64..2.0, kd1 in 0.0f64..1.0,
        kp2 in 0.1f64..20.0, ki2 in 0.0f64..2.0, kd2 in 0.0f64..1.0,
        x in -1.0f64..3.0, y in -1.0f64..1.0, theta in -3.0f64..3.0,
        rel_tol in 1e-6f64..0.1, limit in proptest::option::of(5.0f64..60.0),
    ) {
        let plant = match limit {
            Some(l) => DiffDrive::default().with_max_wheel_speed(l).unwrap(),
            None => DiffDrive::default(),
        };
        let c = TrackingController::new(TrackingGains::new([kp1, ki1, kd1], [kp2, ki2, kd2])).unwrap();
        let sim = SimConfig::default()
            .with_duration(10.0).unwrap()
            .with_initial_pose(Pose2::new(x, y, theta)).unwrap();
        let config = ContinuousConfig::default().with_ode(OdeOptions::ode45().with_tolerances(rel_tol, 1e-6).unwrap());
        if let Ok(run) = simulate_continuous(&plant, &c, &Circle::paper(), &sim, &config) {
            let m = run.metrics;
            for v in reported(&m) {
                proptest::prop_assert!(v >= 0.0, "{m:?}");
            }
            // Equal in exact arithmetic for a constant error; allow rounding.
            let slack = 1.0 - 1e-12;
            proptest::prop_assert!(m.rms_position_error >= slack * m.mean_position_error, "{m:?}");
            proptest::prop_assert!(m.rms_heading_error >= slack * m.mean_abs_heading_error, "{m:?}");
            proptest::prop_assert!(m.ise >= m.ise_distance && m.ise >= m.ise_heading);
        }
    }
}
