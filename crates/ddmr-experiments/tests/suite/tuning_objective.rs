//! The tuning objectives as the experiments hand them to the optimizers:
//! they state their dimension, so a search box of the wrong size is a typed
//! error; the pid-control presets are the paper's published HBPO rows.

use ddmr_experiments::tracking::{TrackingSetup, Trajectory, paper};
use ddmr_metaheuristics::{Bounds, Budget, OptimizeError, Optimizer, Pso, WithDim};
use ddmr_pid_control::{Circle, TrackingCost, TrackingGains};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn pso_on_the_six_gain_cost_over_five_dimensional_bounds_is_a_dimension_mismatch() {
    let setup = TrackingSetup::quick(1);
    let config = setup.sim_config().expect("valid");
    let cost = TrackingCost::new(setup.robot().expect("valid"), &Circle::paper(), &config).expect("valid");
    let objective = WithDim::new(cost.gain_count(), cost.as_fn());
    let budget = Budget::new(5, 2).expect("valid");
    let wrong = Bounds::uniform(5, 0.0, 100.0).expect("valid");
    let e = Pso::default()
        .minimize(&objective, &wrong, &budget, &mut ChaCha8Rng::seed_from_u64(1))
        .unwrap_err();
    assert_eq!(
        e,
        OptimizeError::DimensionMismatch {
            objective: 6,
            bounds: 5
        }
    );
    // Without the stated dimension the same run "succeeds" on a cost that is +inf everywhere,
    // which the driver now also refuses.
    let e = Pso::default()
        .minimize(&cost.as_fn(), &wrong, &budget, &mut ChaCha8Rng::seed_from_u64(1))
        .unwrap_err();
    assert_eq!(e, OptimizeError::AllNonFinite { evaluations: 5 });
    // The right box runs.
    let right = Bounds::uniform(6, 0.0, 100.0).expect("valid");
    assert!(
        Pso::default()
            .minimize(&objective, &right, &budget, &mut ChaCha8Rng::seed_from_u64(1))
            .is_ok()
    );
}

#[test]
fn the_gain_presets_are_the_papers_hbpo_rows() {
    let presets = [
        (Trajectory::Step, TrackingGains::paper_hbpo_step()),
        (Trajectory::Circle, TrackingGains::paper_hbpo_circle()),
        (Trajectory::Infinity, TrackingGains::paper_hbpo_infinity()),
    ];
    for (t, preset) in presets {
        let published = paper::of(paper::gains(t), paper::HYPOTHESIS).expect("HBPO has a row");
        assert_eq!(preset.to_array(), published, "{t:?}");
    }
}

/// `--continuous`'s objective: its value is `simulate_continuous`'s ISE under
/// the declared set-up; a diverging run, a failing one and a wrong gain
/// vector cost +infinity, as the discrete cost.
#[test]
fn the_continuous_cost_is_the_continuous_loops_ise_and_infinite_when_it_diverges() {
    use ddmr_experiments::continuous_tuning::{ContinuousCost, ContinuousTuning};
    use ddmr_kinematics::DiffDrive;
    use ddmr_metaheuristics::Objective;
    use ddmr_pid_control::{TrackingController, simulate_continuous};

    let setup = TrackingSetup::quick(1);
    let robot = setup.robot().expect("valid");
    let sim = setup.sim_config().expect("valid");
    let config = ContinuousTuning::declared().config().expect("declared ids exist");
    let circle = Circle::paper();
    let cost = ContinuousCost::new(robot, &circle, sim, config);
    assert_eq!(cost.dim(), Some(6));
    let gains = [2.0, 0.1, 0.05, 5.0, 0.05, 0.05];
    let controller = TrackingController::new(TrackingGains::from(gains)).expect("finite");
    let direct = simulate_continuous(&robot, &controller, &circle, &sim, &config).expect("runs");
    assert!(!direct.diverged);
    let value = cost.evaluate(&gains);
    assert!(value.is_finite() && value > 0.0);
    assert_eq!(value.to_bits(), direct.metrics.ise.to_bits());
    // Negative distance gain without a wheel limit: the robot runs away from
    // the point (e_d grows like e^(5 t)) and leaves the 1 km divergence
    // distance, which costs +inf.
    let free = ContinuousCost::new(DiffDrive::default(), &circle, sim, config);
    let away = [-5.0, 0.0, 0.0, 5.0, 0.0, 0.0];
    let run = free.run(&away).expect("runs until it diverges");
    assert!(run.diverged);
    assert_eq!(free.evaluate(&away), f64::INFINITY);
    assert_eq!(cost.evaluate(&[1.0; 5]), f64::INFINITY);
    assert_eq!(cost.evaluate(&[f64::NAN; 6]), f64::INFINITY);
    // An id no axis has, or a discrete solver, is a typed error.
    let bad = ContinuousTuning {
        solver: "discrete".into(),
        ..ContinuousTuning::declared()
    };
    assert!(bad.config().is_err());
}
