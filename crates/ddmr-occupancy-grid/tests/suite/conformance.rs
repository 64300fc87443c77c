//! The conformance suite run on `StraightLine`, and on deliberately broken
//! planners to prove that its checks can fail.
#![cfg(feature = "testing")]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use ddmr_occupancy_grid::testing::{
    ConformanceOptions, ConformanceReport, MisbehavingPlanner, Misbehaviour, PathCheck, PathViolation, check_path,
    conformance, goal_ignoring_path, huge_jump_path, open_query, run_conformance, single_pose_path,
    unchecked_straight_path, walled_goal_query, zero_length_segment_path,
};
use ddmr_occupancy_grid::{Capabilities, Plan, PlanError, PlanRequest, Planner, StopReason, StraightLine};

fn straight() -> StraightLine {
    StraightLine::new(0.02).expect("a valid validation distance")
}

fn scenarios_failed(report: &ConformanceReport) -> Vec<&'static str> {
    let mut names: Vec<_> = report.failures.iter().map(|f| f.scenario).collect();
    names.dedup();
    names
}

#[test]
fn straight_line_passes_the_suite() {
    // Incomplete (the detour world may stay unsolved), deterministic, avoids moving obstacles.
    let report = conformance(|_| straight(), &ConformanceOptions::default()).unwrap();
    assert_eq!(report.planner, "straight-line");
    let random = report.scenario("random-worlds").unwrap();
    assert_eq!(random.calls, 16);
    assert!(random.solved >= 1, "{report}");
    assert_eq!(report.scenario("open-world").unwrap().solved, 1);
    assert_eq!(report.scenario("walled-off-goal").unwrap().solved, 0);
    assert_eq!(report.scenario("invalid-requests").unwrap().calls, 9);
}

#[test]
fn a_boxed_dyn_planner_runs_in_one_line() {
    let options = ConformanceOptions::default().with_random_worlds(3).with_first_seed(100);
    conformance(|_| Box::new(straight()) as Box<dyn Planner>, &options).unwrap();
}

#[test]
fn completeness_is_required_only_when_claimed() {
    let options = ConformanceOptions::default().with_random_worlds(0).with_min_solved(0);
    assert!(run_conformance(|_| straight(), &options).passed());
    let report = run_conformance(|_| straight(), &options.clone().with_complete(true));
    assert_eq!(scenarios_failed(&report), ["detour"], "{report}");
    // A planner that declares itself complete is held to it without the option.
    let report = run_conformance(|_| ClaimsComplete(straight()), &options);
    assert_eq!(scenarios_failed(&report), ["detour"], "{report}");
}

/// The straight-line planner, declaring a completeness it does not have.
struct ClaimsComplete(StraightLine);

impl Planner for ClaimsComplete {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        self.0.plan(request)
    }

    fn capabilities(&self) -> Capabilities {
        self.0.capabilities().complete()
    }
}

#[test]
fn every_misbehaviour_is_caught_where_expected() {
    let options = ConformanceOptions::default().with_random_worlds(8);
    let expected: [(Misbehaviour, &[&str]); 8] = [
        (
            Misbehaviour::SinglePose,
            &["random-worlds", "open-world", "walled-off-goal"],
        ),
        (Misbehaviour::ZeroLengthSegment, &["walled-off-goal", "time-limit"]),
        (
            Misbehaviour::HugeJump,
            &["random-worlds", "open-world", "walled-off-goal"],
        ),
        (
            Misbehaviour::IgnoresGoal,
            &["random-worlds", "open-world", "walled-off-goal"],
        ),
        (
            Misbehaviour::ThroughObstacles,
            &["random-worlds", "walled-off-goal", "time-limit"],
        ),
        (Misbehaviour::NoPathFound, &["random-worlds", "open-world"]),
        (Misbehaviour::IgnoresIterationLimit, &["iteration-limit"]),
        (Misbehaviour::WrongTiming, &["random-worlds", "open-world"]),
    ];
    for (m, scenarios) in expected {
        let report = run_conformance(|_| MisbehavingPlanner::new(m), &options);
        assert!(!report.passed(), "{m:?} passed");
        let failed = scenarios_failed(&report);
        for s in scenarios {
            assert!(failed.contains(s), "{m:?} not caught by {s}:\n{report}");
        }
        // Each failure names its scenario (and, for planner calls, the seed).
        for f in &report.failures {
            assert!(f.to_string().starts_with(&format!("[{}", f.scenario)));
        }
    }
}

#[test]
fn the_report_spells_out_scenario_seed_and_fault() {
    let options = ConformanceOptions::default().with_random_worlds(4);
    let err = conformance(|_| MisbehavingPlanner::new(Misbehaviour::HugeJump), &options).unwrap_err();
    let text = format!("{err:?}"); // what `.unwrap()` would print
    assert!(text.contains("FAILED"), "{text}");
    assert!(text.contains("[open-world, seed 0] open world: state ("), "{text}");
    assert!(text.contains("outside the map"), "{text}");
}

#[test]
fn skipping_validation_is_caught() {
    let options = ConformanceOptions::default().with_random_worlds(0).with_min_solved(0);
    let report = run_conformance(
        |_| MisbehavingPlanner::new(Misbehaviour::ThroughObstacles).without_validation(),
        &options,
    );
    let bad: Vec<_> = report.failures_in("invalid-requests").collect();
    // The two NaN/infinite cases still fail inside Path (PlanError::Path), also wrong.
    assert_eq!(bad.len(), 9, "{report}");
}

/// Straight line, but ignores a short wall-time limit and sleeps past it.
struct Sleeper;

impl Planner for Sleeper {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        if request
            .limits
            .max_wall_time
            .is_some_and(|w| w < Duration::from_millis(50))
        {
            std::thread::sleep(Duration::from_millis(150));
        }
        straight().plan(request)
    }
}

#[test]
fn overrunning_the_wall_time_is_caught() {
    let options = ConformanceOptions::default()
        .with_random_worlds(0)
        .with_min_solved(0)
        .with_time_tolerance(Duration::from_millis(20));
    let report = run_conformance(|_| Sleeper, &options);
    assert_eq!(scenarios_failed(&report), ["time-limit"], "{report}");
    assert_eq!(report.failures_in("time-limit").count(), 1, "{report}");
}

/// Reports a different node count on every call.
struct Drifter(&'static AtomicUsize);

impl Planner for Drifter {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let n = self.0.fetch_add(1, Ordering::Relaxed) % 2 + 1;
        match straight().plan(request) {
            Ok(mut plan) => {
                plan.stats.nodes = n;
                Ok(plan)
            }
            Err(PlanError::NoPathFound { reason, mut stats }) => {
                stats.nodes = n;
                Err(PlanError::NoPathFound { reason, stats })
            }
            Err(e) => Err(e),
        }
    }
}

#[test]
fn nondeterminism_is_caught_unless_declared() {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let options = ConformanceOptions::default().with_random_worlds(4);
    let report = run_conformance(|_| Drifter(&CALLS), &options);
    assert_eq!(scenarios_failed(&report), ["determinism"], "{report}");
    assert!(run_conformance(|_| Drifter(&CALLS), &options.with_deterministic(false)).passed());
}

struct Panicker;

impl Planner for Panicker {
    fn plan(&mut self, _: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        panic!("boom")
    }
}

#[test]
fn a_panicking_planner_fails_without_aborting_the_suite() {
    let options = ConformanceOptions::default().with_random_worlds(2);
    let report = run_conformance(|_| Panicker, &options);
    assert_eq!(report.scenarios.len(), ddmr_occupancy_grid::testing::SCENARIOS.len());
    assert!(report.failures.iter().any(|f| f.message.contains("panicked: boom")));
    // One failure per call, in the scenario that made it.
    let invalid = report.scenario("invalid-requests").unwrap();
    assert_eq!(invalid.failures, invalid.calls);
    assert!(
        report
            .failures_in("invalid-requests")
            .all(|f| f.message.contains("panicked"))
    );
}

#[test]
fn adversarial_paths_against_what_occupancy_grid_checks() {
    let q = open_query().unwrap();
    let request = q.request();
    let check = PathCheck::default();

    let single = single_pose_path(&request).unwrap();
    assert_eq!(single.len(), 1);
    assert!(q.world.path_is_free(&single, 0.01));
    assert!(!request.is_goal_reached(&single.last()));
    assert!(matches!(
        check_path(&request, &single, &check)[..],
        [PathViolation::GoalNotReached { .. }]
    ));

    let zero = zero_length_segment_path(&request).unwrap();
    assert_eq!(zero.arc_lengths()[..2], [0.0, 0.0]);
    assert_eq!(zero.times()[0], zero.times()[1]);
    assert!(zero.resample(0.1).is_ok());
    assert!(q.world.path_is_free(&zero, 0.01));
    assert!(q.world.path_clearance(&zero).is_finite());
    assert_eq!(check_path(&request, &zero, &check), vec![]); // valid, if odd

    let jump = huge_jump_path(&request, 1e6).unwrap();
    assert!(!q.world.path_is_free(&jump, 0.01));
    assert_eq!(q.world.path_clearance(&jump), 0.0);
    assert!(jump.end_time() > 1e6);
    let v = check_path(&request, &jump, &check);
    assert!(matches!(v[..], [PathViolation::OutsideMap { .. }]), "{v:?}");

    let away = goal_ignoring_path(&request).unwrap();
    assert!(q.world.path_is_free(&away, 0.01));
    assert!(!request.is_goal_reached(&away.last()));

    let walled = walled_goal_query(10.0).unwrap();
    let request = walled.request();
    let through = unchecked_straight_path(&request).unwrap();
    assert!(!walled.world.path_is_free(&through, 0.01));
    assert!(
        check_path(&request, &through, &check)
            .iter()
            .any(|v| matches!(v, PathViolation::StaticCollision { .. }))
    );
    let mut planner = MisbehavingPlanner::new(Misbehaviour::NoPathFound);
    assert!(matches!(
        planner.plan(&request),
        Err(PlanError::NoPathFound {
            reason: StopReason::Exhausted,
            ..
        })
    ));
}

/// `StraightLine` planning for a thinner robot than the world's: its paths
/// look free to it, but not to the dense check.
struct ThinRobot(f64);

impl Planner for ThinRobot {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let thin = request.world.clone().with_robot_radius(self.0).expect("a valid radius");
        let mut thin_request = request.clone();
        thin_request.world = &thin;
        straight().plan(&thin_request)
    }
}

#[test]
fn ignoring_the_robot_radius_is_caught_by_the_dense_check() {
    let options = ConformanceOptions::default().with_random_worlds(32);
    let report = run_conformance(|_| ThinRobot(0.0), &options);
    let collisions = report
        .failures_in("random-worlds")
        .filter(|f| f.message.contains("blocked by occupied cell") || f.message.contains("moving obstacle"))
        .count();
    assert!(collisions > 0, "{report}");
}
