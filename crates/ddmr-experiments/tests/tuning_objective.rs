//! The tuning objectives as the experiments hand them to the optimizers:
//! they state their dimension, so a search box of the wrong size is a typed
//! error; the pid-control presets are the paper's published HBPO rows.

use ddmr_experiments::tracking::{TrackingSetup, Trajectory, paper};
use metaheuristics::{Bounds, Budget, OptimizeError, Optimizer, Pso, WithDim};
use pid_control::{Circle, TrackingCost, TrackingGains};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn pso_on_the_six_gain_cost_over_five_dimensional_bounds_is_a_dimension_mismatch() {
    let setup = TrackingSetup::quick(1);
    let config = setup.sim_config().expect("valid");
    let cost = TrackingCost::new(setup.robot().expect("valid"), &Circle::paper(), &config).expect("valid");
    let objective = WithDim::new(cost.dim(), cost.as_fn());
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
