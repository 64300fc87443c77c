//! The named gain presets and the costs' stated dimensions.

use ddmr_kinematics::DiffDrive;
use ddmr_pid_control::{
    Circle, ControlError, DIVERGED_COST, Infinity, KanayamaCost, Pid, PidGains, Reference, SimConfig, Step,
    TrackingController, TrackingCost, TrackingGains,
};

fn robot() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(40.0).expect("valid")
}

#[test]
fn the_costs_state_their_dimension_and_reject_every_other_length() {
    let config = SimConfig::default().with_duration(2.0).expect("valid");
    let pid = TrackingCost::new(robot(), &Circle::paper(), &config).expect("valid");
    let kan = KanayamaCost::new(robot(), &Circle::paper(), &config).expect("valid");
    assert_eq!(pid.gain_count(), 6);
    assert_eq!(kan.gain_count(), 3);
    for n in 0..9 {
        let g = vec![1.0; n];
        assert_eq!(pid.evaluate(&g).is_finite(), n == 6, "PID, {n} gains");
        assert_eq!(kan.evaluate(&g).is_finite(), n == 3, "Kanayama, {n} gains");
        if n != 6 {
            assert_eq!(pid.evaluate(&g), DIVERGED_COST);
        }
        // try_evaluate: the same bits for the right length, otherwise an
        // error naming both lengths.
        for (name, expected, result, value) in [
            ("tracking gains", 6, pid.try_evaluate(&g), pid.evaluate(&g)),
            ("Kanayama gains", 3, kan.try_evaluate(&g), kan.evaluate(&g)),
        ] {
            match result {
                Ok(v) => {
                    assert_eq!(n, expected, "{name}");
                    assert_eq!(v.to_bits(), value.to_bits(), "{name}");
                }
                Err(ControlError::WrongLength {
                    name: got_name,
                    expected: e,
                    got,
                    ..
                }) => {
                    assert_ne!(n, expected, "{name}");
                    assert_eq!((got_name, e, got), (name, expected, n));
                }
                Err(other) => panic!("{name}, {n} gains: {other:?}"),
            }
        }
    }
    // Wrong-length, non-finite gains are a length error; right-length ones cost infinity.
    assert!(pid.try_evaluate(&[f64::NAN; 5]).is_err());
    assert_eq!(pid.try_evaluate(&[f64::NAN; 6]).ok(), Some(DIVERGED_COST));
    assert_eq!(kan.try_evaluate(&[-1.0, 1.0, 1.0]).ok(), Some(DIVERGED_COST));
    let message = kan
        .try_evaluate(&[1.0; 4])
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(message.contains("needs 3 values, got 4"), "{message}");
}

#[cfg(feature = "metaheuristics")]
#[test]
fn the_objective_dimension_is_the_gain_count() {
    use ddmr_metaheuristics::Objective;
    let config = SimConfig::default().with_duration(1.0).expect("valid");
    let pid = TrackingCost::new(robot(), &Circle::paper(), &config).expect("valid");
    let kan = KanayamaCost::new(robot(), &Circle::paper(), &config).expect("valid");
    assert_eq!(Objective::dim(&pid), Some(6));
    assert_eq!(Objective::dim(&kan), Some(3));
    let gains = [2.0, 0.5, 0.0, 6.0, 0.0, 0.1];
    assert_eq!(
        Objective::evaluate(&pid, &gains).to_bits(),
        pid.evaluate(&gains).to_bits()
    );
    assert_eq!(Objective::evaluate(&pid, &gains[..5]), DIVERGED_COST);
}

/// A batch whose rows are not a cost's gain count gets, row by row, what
/// `evaluate` gives each row (it was read as rows of the gain count).
#[cfg(feature = "metaheuristics")]
#[test]
fn a_batch_of_another_dimension_gets_what_evaluate_gives_each_row() {
    use ddmr_metaheuristics::{Batch, Objective};
    let config = SimConfig::default().with_duration(1.0).expect("valid");
    let pid = TrackingCost::new(robot(), &Circle::paper(), &config).expect("valid");
    let kan = KanayamaCost::new(robot(), &Circle::paper(), &config).expect("valid");
    let rows = [2.0, 0.5, 0.0, 6.0, 0.0, 0.1];
    for dim in [1, 2, 3, 6] {
        for (name, cost, gains) in [("PID", &pid as &dyn Objective, 6), ("Kanayama", &kan, 3)] {
            let mut out = vec![0.0; rows.len() / dim];
            cost.evaluate_batch(Batch::new(&rows, dim).expect("a valid batch"), &mut out);
            for (row, value) in rows.chunks(dim).zip(&out) {
                assert_eq!(value.to_bits(), cost.evaluate(row).to_bits(), "{name}, rows of {dim}");
                if dim != gains {
                    assert_eq!(*value, DIVERGED_COST, "{name}, rows of {dim}");
                }
            }
        }
    }
}

#[test]
fn the_paper_presets_are_the_hbpo_rows_and_valid() {
    assert_eq!(
        TrackingGains::paper_hbpo_step().to_array(),
        [73.0033, 24.0381, 0.0, 45.6146, 0.0, 100.0]
    );
    assert_eq!(
        TrackingGains::paper_hbpo_circle().to_array(),
        [17.1237, 58.1017, 71.6045, 28.4260, 0.0, 82.3290]
    );
    assert_eq!(
        TrackingGains::paper_hbpo_infinity().to_array(),
        [3.1741, 85.5424, 69.1278, 100.0, 63.8467, 0.5572]
    );
    assert_eq!(TrackingGains::ZERO.to_array(), [0.0; 6]);
    for g in [
        TrackingGains::paper_hbpo_step(),
        TrackingGains::paper_hbpo_circle(),
        TrackingGains::paper_hbpo_infinity(),
    ] {
        assert!(TrackingController::new(g).is_ok(), "{g:?}");
    }
}

/// The set-up under which the published gains track (documented on
/// `TrackingGains`): derivative filter 0.01 s, dt = 1e-4 s, start on the reference.
fn filtered(g: TrackingGains) -> TrackingController {
    let linear = Pid::new(PidGains::from(g.linear))
        .expect("finite")
        .with_derivative_filter(0.01)
        .expect("valid");
    let angular = Pid::new(PidGains::from(g.angular))
        .expect("finite")
        .with_derivative_filter(0.01)
        .expect("valid");
    TrackingController::from_pids(linear, angular)
}

#[test]
fn the_curve_presets_track_their_reference_with_a_derivative_filter() {
    let references: [(TrackingGains, Box<dyn Reference>); 2] = [
        (TrackingGains::paper_hbpo_circle(), Box::new(Circle::paper())),
        (TrackingGains::paper_hbpo_infinity(), Box::new(Infinity::paper())),
    ];
    for (gains, reference) in references {
        let config = SimConfig::default()
            .with_dt(1e-4)
            .expect("valid")
            .with_initial_pose(reference.sample(0.0).pose)
            .expect("valid");
        let cost = TrackingCost::new(robot(), reference.as_ref(), &config)
            .expect("valid")
            .with_template(filtered(gains));
        let tuned = cost.evaluate_gains(&gains);
        let zero = cost.evaluate_gains(&TrackingGains::ZERO);
        assert!(tuned.is_finite() && tuned < zero, "{gains:?}: {tuned} vs {zero}");
    }
}

#[test]
fn the_step_preset_tracks_the_step_with_a_plain_pid() {
    let cost = TrackingCost::new(robot(), &Step::default(), &SimConfig::default()).expect("valid");
    let tuned = cost.evaluate_gains(&TrackingGains::paper_hbpo_step());
    let zero = cost.evaluate_gains(&TrackingGains::ZERO);
    assert!(tuned.is_finite() && tuned < zero, "{tuned} vs {zero}");
}
