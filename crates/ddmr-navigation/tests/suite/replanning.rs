//! Periodic replanning with an improvement threshold
//! (`NavConfig::replan_improvement`): a valid plan is kept unless a new one
//! arrives sooner by the threshold, and a plan that is no longer valid is
//! replaced whatever the new one's arrival.

use crate::strategies;

use ddmr_kinematics::Pose2;
use ddmr_navigation::{NavConfig, NavigationRecord, Navigator, ReferenceFollower, ReplanReason};
use ddmr_occupancy_grid::{Path, Plan, PlanError, PlanRequest, PlanStats, Planner, Point};
use strategies::{disc, empty_world, fixed_goal, robot};

/// Plans to the aim through a point `bulge(call)` metres north of the
/// midpoint of start and aim (straight when 0), timed at the nominal speed.
struct Bulging<F: FnMut(usize) -> f64> {
    bulge: F,
    calls: usize,
}

impl<F: FnMut(usize) -> f64> Planner for Bulging<F> {
    fn plan(&mut self, r: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let (a, b) = (r.start_point(), r.goal_point());
        let h = (self.bulge)(self.calls);
        self.calls += 1;
        let mid = Point::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y) + h);
        let points = if h == 0.0 { vec![a, b] } else { vec![a, mid, b] };
        Ok(Plan::new(
            Path::from_points(&points, r.start_time, r.nominal_speed).expect("finite"),
            PlanStats::new(),
        ))
    }
}

fn run(
    bulge: impl FnMut(usize) -> f64,
    improvement: Option<f64>,
    world: ddmr_occupancy_grid::World,
) -> NavigationRecord {
    let config = NavConfig::default()
        .with_replan_period(Some(1.0))
        .and_then(|c| c.with_replan_improvement(improvement))
        .and_then(|c| c.with_time_limit(40.0))
        .expect("valid");
    let planner = Bulging { bulge, calls: 0 };
    let follower = ReferenceFollower::paper(robot()).expect("valid");
    Navigator::with_parts(world, robot(), planner, follower, config)
        .expect("valid")
        .run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(22.0, 5.0))
        .expect("runs")
}

fn periods(rec: &NavigationRecord) -> usize {
    rec.plans.iter().filter(|p| p.reason == ReplanReason::Period).count()
}

#[test]
fn plans_of_about_the_same_arrival_do_not_replace_a_valid_one() {
    // Every replan bulges by 0.5 m or 0.6 m in turn: each arrives within
    // 0.05 s of the plan before it (an extra 2 (sqrt(10^2 + h^2) - 10)).
    let flip = |k: usize| if k.is_multiple_of(2) { 0.5 } else { 0.6 };
    let always = run(flip, None, empty_world(30.0, 10.0));
    let kept = run(flip, Some(1.0), empty_world(30.0, 10.0));
    assert!(always.outcome.is_reached() && kept.outcome.is_reached());
    // Without a threshold every period replaces the plan (about one a
    // second over the run of about 20 s); with it none does.
    assert!(periods(&always) >= 10, "{}", periods(&always));
    assert_eq!(
        periods(&kept),
        0,
        "{:?}",
        kept.plans.iter().map(|p| p.reason).collect::<Vec<_>>()
    );
    // The planner was still asked every period: the plans were made and
    // dropped, not skipped.
    assert!(kept.planning_time.calls >= 10, "{}", kept.planning_time.calls);
}

#[test]
fn a_plan_that_arrives_sooner_by_the_threshold_replaces_a_valid_one() {
    // The first plan bulges 6 m (2 (sqrt(136) - 10) = 3.3 m longer); every
    // later one is straight: the first period adopts it, later ones
    // (straight again, no sooner) do not.
    let kept = run(|k| if k == 0 { 6.0 } else { 0.0 }, Some(1.0), empty_world(30.0, 14.0));
    assert!(kept.outcome.is_reached(), "{:?}", kept.outcome);
    assert_eq!(
        periods(&kept),
        1,
        "{:?}",
        kept.plans.iter().map(|p| (p.t, p.reason)).collect::<Vec<_>>()
    );
    assert!((kept.plans[1].t - 1.0).abs() < 1e-9, "{}", kept.plans[1].t);
    // A threshold above the gain keeps the detour all the way.
    let detour = run(|k| if k == 0 { 6.0 } else { 0.0 }, Some(10.0), empty_world(30.0, 14.0));
    assert_eq!(periods(&detour), 0);
    assert!(detour.traveled_length > kept.traveled_length + 2.0);
}

#[test]
fn a_plan_with_a_predicted_collision_is_replaced_whatever_the_threshold() {
    // A disc parked on the straight line at x = 12 from t = 0: the straight
    // first plan is invalid at once, and the next plan (bulging round the
    // disc, later) replaces it although it arrives later.
    let world = empty_world(30.0, 14.0).with_obstacle(disc(0.5, (12.0, 5.0), (12.0, 5.0), 1.0));
    let rec = run(|k| if k == 0 { 0.0 } else { 3.0 }, Some(100.0), world);
    assert!(rec.outcome.is_reached(), "{:?}", rec.outcome);
    assert!(
        matches!(rec.plans[1].reason, ReplanReason::PredictedCollision { .. }),
        "{:?}",
        rec.plans[1].reason
    );
    assert!(rec.plans.iter().skip(1).all(|p| p.reason != ReplanReason::Period));
}

#[test]
fn a_negative_or_non_finite_threshold_is_refused_by_name() {
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = NavConfig::default().with_replan_improvement(Some(bad)).unwrap_err();
        assert!(e.to_string().contains("replan_improvement"), "{e}");
    }
    assert!(NavConfig::default().with_replan_improvement(Some(0.0)).is_ok());
}
