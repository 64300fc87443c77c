//! Scripted scenarios: replanning round an obstacle that moves onto the
//! path, an escaping goal, interception of a moving goal, collisions that
//! must be reported, and input errors.

use crate::strategies;

use approx::assert_abs_diff_eq;
use ddmr_kinematics::Pose2;
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_navigation::{
    Event, NavConfig, NavError, Navigator, Outcome, Prediction, PurePursuit, ReplanReason, TrackedPath,
};
use ddmr_occupancy_grid::{Goal, MotionPolicy, PlanError, Point};
use strategies::{BlindPlanner, DetourPlanner, FailingPlanner, disc, empty_world, fixed_goal, robot};

fn cv_config(replanning: bool) -> NavConfig {
    NavConfig::default()
        .with_prediction(Prediction::ConstantVelocity)
        .with_replanning(replanning)
        .with_replan_period(None)
        .unwrap()
        .with_time_limit(60.0)
        .unwrap()
}

/// A disc moves down towards the robot's line and stops on it at t = 4 s.
/// Predicting constant velocity, the first plan expects it to have crossed
/// the line long before the robot gets there.
fn parking_obstacle_nav(replanning: bool) -> Navigator<DetourPlanner> {
    parking_obstacle_nav_with(cv_config(replanning).with_safety_layer(false))
}

fn parking_obstacle_nav_with(config: NavConfig) -> Navigator<DetourPlanner> {
    let world = empty_world(20.0, 10.0).with_obstacle(disc(1.0, (10.0, 9.0), (10.0, 5.0), 1.0));
    Navigator::new(world, robot(), DetourPlanner::new())
        .unwrap()
        .with_config(config)
        .unwrap()
}

/// Without replanning the safety layer stops the robot short of the parked
/// disc (contact at x = 8.8, the layer's disc 0.05 m wider) instead.
#[test]
fn the_safety_layer_stops_short_of_an_obstacle_parked_on_the_path() {
    let start = Pose2::new(2.0, 5.0, 0.0);
    // The robot stops before t = 10 s; 20 s shows it stays stopped.
    let rec = parking_obstacle_nav_with(cv_config(false).with_time_limit(20.0).unwrap())
        .run(start, &fixed_goal(18.0, 5.0))
        .unwrap();
    assert!(matches!(rec.outcome, Outcome::TimedOut { .. }), "{:?}", rec.outcome);
    assert!(!rec.safety_events.is_empty());
    let x = rec.trajectory.last().unwrap().pose.x;
    assert!((8.6..8.8).contains(&x), "stopped at x = {x}");
    assert!(rec.min_gap() > 0.0);
}

#[test]
fn obstacle_stopping_on_the_path_is_avoided_only_with_replanning() {
    let start = Pose2::new(2.0, 5.0, 0.0);
    let goal = fixed_goal(18.0, 5.0);
    // The first plan is the straight line in both runs.
    let off = parking_obstacle_nav(false).run(start, &goal).unwrap();
    assert_eq!(off.plans.len(), 1);
    assert_eq!(
        off.plans[0].plan.path.len(),
        2,
        "the first plan should be the straight line"
    );
    match off.outcome {
        // The disc (radius 1) sits at (10, 5): contact at x = 10 - 1.2.
        Outcome::Collided { x, y, clearance, .. } => {
            assert!((8.7..8.81).contains(&x), "collided at x = {x}");
            assert_abs_diff_eq!(y, 5.0, epsilon = 0.05);
            assert!(clearance <= 0.2);
        }
        ref o => panic!("expected a collision, got {o:?}"),
    }
    assert!(off.trajectory.last().unwrap().clearance <= off.robot_radius);

    let on = parking_obstacle_nav(true).run(start, &goal).unwrap();
    assert!(on.outcome.is_reached(), "{:?}", on.outcome);
    assert!(on.min_gap() > 0.0);
    let reasons: Vec<_> = on.plans.iter().map(|p| p.reason).collect();
    assert!(
        reasons
            .iter()
            .any(|r| matches!(r, ReplanReason::PredictedCollision { .. })),
        "{reasons:?}"
    );
    // The replan comes once the disc has stopped (t = 4 s) and before the robot gets there.
    let replan_t = on.plans[1].t;
    assert!((4.0..6.8).contains(&replan_t), "replanned at {replan_t}");
    assert!(on.replans() >= 1);
}

#[test]
fn reversing_obstacle_is_avoided_only_with_replanning() {
    // A disc bouncing between (10, 5) and (10, 9) at 1 m/s: moving up at t = 0,
    // back on the line at t = 8 s, when the robot gets there.
    let world = || {
        empty_world(20.0, 12.0)
            .with_obstacle(disc(1.0, (10.0, 5.0), (10.0, 9.0), 1.0).with_policy(MotionPolicy::PingPong))
    };
    let start = Pose2::new(2.0, 5.0, 0.0);
    let goal = fixed_goal(18.0, 5.0);
    // Without replanning (and without the safety layer, which would evade).
    let mut off = Navigator::new(world(), robot(), DetourPlanner::new())
        .unwrap()
        .with_config(cv_config(false).with_safety_layer(false))
        .unwrap();
    let off = off.run(start, &goal).unwrap();
    assert!(off.outcome.is_collided(), "{:?}", off.outcome);
    let mut on = Navigator::new(world(), robot(), DetourPlanner::new())
        .unwrap()
        .with_config(cv_config(true))
        .unwrap();
    let on = on.run(start, &goal).unwrap();
    assert!(on.outcome.is_reached(), "{:?}", on.outcome);
    assert!(on.replans() >= 1);
}

#[test]
fn escaping_goal_times_out() {
    // The goal runs along a 100 m corridor at 3 m/s, the robot drives at 1 m/s.
    let world = empty_world(100.0, 10.0);
    let goal = Goal::moving(Point::new(10.0, 5.0), Point::new(95.0, 5.0), 3.0, 0.5).unwrap();
    for prediction in [Prediction::Exact, Prediction::ConstantVelocity, Prediction::Static] {
        let config = NavConfig::default()
            .with_prediction(prediction)
            .with_time_limit(25.0)
            .unwrap();
        let mut nav = Navigator::new(world.clone(), robot(), DetourPlanner::new())
            .unwrap()
            .with_config(config)
            .unwrap();
        let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &goal).unwrap();
        assert!(
            matches!(record.outcome, Outcome::TimedOut { .. }),
            "{prediction:?}: {:?}",
            record.outcome
        );
        assert_abs_diff_eq!(record.duration(), 25.0, epsilon = 1e-9);
        assert_eq!(record.trajectory.len(), 2501);
        // It drove after the goal all the time, at no more than the top speed.
        let last = record.trajectory.last().unwrap().pose;
        assert!(last.x > 20.0 && last.x < 2.0 + 25.0 * 1.32, "{prediction:?}: {last:?}");
        assert!(record.replans() >= 1, "{prediction:?}");
    }
}

/// The goal starts 18 m away and moves perpendicular to the line of sight
/// at half the robot's speed: the robot meets it after
/// `T = 18 / sqrt(1 - 0.25) = 20.78 s` (on `|(18, 0.5 T)| = T`), within the
/// tolerance a little earlier. Chasing its current position instead takes
/// longer (a pursuit curve: `18 / (1 - 0.25) = 24 s`).
#[test]
fn moving_goal_is_intercepted() {
    let world = empty_world(30.0, 40.0);
    let goal = Goal::moving(Point::new(20.0, 2.0), Point::new(20.0, 38.0), 0.5, 0.5).unwrap();
    let start = Pose2::new(2.0, 2.0, 0.0);
    let meet = 18.0 / 0.75f64.sqrt();
    let run = |iterations: usize| {
        let config = NavConfig::default()
            .with_intercept_iterations(iterations)
            .with_replan_period(None)
            .unwrap();
        let mut nav = Navigator::new(world.clone(), robot(), DetourPlanner::new())
            .unwrap()
            .with_config(config)
            .unwrap();
        nav.run(start, &goal).unwrap()
    };
    let intercepting = run(NavConfig::DEFAULT_INTERCEPT_ITERATIONS);
    let t = intercepting.time_to_goal().expect("reached");
    assert!(
        t > meet - 1.0 && t < meet + 0.5,
        "intercepted after {t} s, meeting time {meet}"
    );
    // The first aim is already close to the meeting point (20, 2 + 0.5 T).
    let aim = intercepting.plans[0].aim;
    assert_abs_diff_eq!(aim.x, 20.0, epsilon = 1e-9);
    assert!((aim.y - (2.0 + 0.5 * meet)).abs() < 0.2, "aim {aim:?}");
    let chasing = run(0);
    let t_chase = chasing.time_to_goal().expect("reached");
    assert!(t_chase > t + 2.0, "chasing took {t_chase} s, intercepting {t} s");
    // Replanning to the current position every 0.5 s approximates the pursuit curve.
    assert!(
        (22.5..25.0).contains(&t_chase),
        "chasing took {t_chase} s, the pursuit curve 24 s"
    );
    assert!(
        chasing
            .plans
            .iter()
            .skip(1)
            .all(|p| matches!(p.reason, ReplanReason::GoalMoved { .. }))
    );
}

#[test]
fn collision_with_a_wall_is_reported() {
    let mut grid = ddmr_occupancy_grid::OccupancyGrid::new(200, 100, 0.1, Point::origin()).unwrap();
    grid.fill_rect(Point::new(10.0, 0.0), Point::new(10.5, 10.0), true)
        .unwrap();
    let world = ddmr_occupancy_grid::World::new(grid, 0.2).unwrap();
    // The safety layer, which would stop short of the wall, off.
    let mut nav = Navigator::new(world.clone(), robot(), BlindPlanner)
        .unwrap()
        .with_config(NavConfig::default().with_safety_layer(false))
        .unwrap();
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    match record.outcome {
        Outcome::Collided { x, clearance, .. } => {
            // Cell-level inflation: blocked from the cell whose centre is within 0.2 m of x = 10.05.
            assert!(x > 9.7 && x < 9.9, "x = {x}");
            assert!(clearance <= 0.2 + 1e-12);
        }
        ref o => panic!("{o:?}"),
    }
    // Every sample but the last is free, the last is not.
    let (last, rest) = record.trajectory.split_last().unwrap();
    assert!(
        rest.iter()
            .all(|s| world.is_free_at(Point::new(s.pose.x, s.pose.y), s.t))
    );
    assert!(!world.is_free_at(Point::new(last.pose.x, last.pose.y), last.t));
    assert!(record.min_gap() <= 0.0);
    // With the layer the blind robot stops short of the wall instead (it
    // gets there within 10 s; 30 s shows it stays stopped).
    let mut nav = Navigator::new(world.clone(), robot(), BlindPlanner)
        .unwrap()
        .with_config(NavConfig::default().with_time_limit(30.0).unwrap())
        .unwrap();
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    assert!(!record.outcome.is_collided(), "{:?}", record.outcome);
    assert!(
        record
            .safety_events
            .iter()
            .any(|e| matches!(e.reason, ddmr_navigation::SafetyReason::StaticMap { .. }))
    );
}

#[test]
fn collision_with_a_moving_obstacle_is_reported() {
    // The blind planner drives straight into a disc that crosses the line.
    let world = empty_world(20.0, 10.0).with_obstacle(disc(1.0, (10.0, 0.0), (10.0, 10.0), 0.625));
    // The safety layer off: it would evade the disc.
    let config = NavConfig::default().with_replanning(false).with_safety_layer(false);
    let mut nav = Navigator::new(world.clone(), robot(), BlindPlanner)
        .unwrap()
        .with_config(config)
        .unwrap();
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    let Outcome::Collided { t, x, y, clearance, .. } = record.outcome else {
        panic!("{:?}", record.outcome);
    };
    // Independent check of the contact: the disc's centre is at (10, 0.625 t).
    let d = libm::hypot(x - 10.0, y - 0.625 * t);
    assert!(d - 1.0 <= 0.2 + 1e-9, "distance to the disc {d}");
    assert_abs_diff_eq!(clearance, d - 1.0, epsilon = 1e-9);
    // With the layer (braking and evasion), the same blind run is clear.
    let config = NavConfig::default().with_replanning(false);
    let mut nav = Navigator::new(world, robot(), BlindPlanner)
        .unwrap()
        .with_config(config)
        .unwrap();
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    assert!(!record.outcome.is_collided(), "{:?}", record.outcome);
    assert!(!record.safety_events.is_empty());
    assert!(record.min_gap() > 0.0);
}

#[test]
fn no_path_ends_the_run() {
    let mut nav = Navigator::new(empty_world(10.0, 10.0), robot(), FailingPlanner).unwrap();
    let record = nav.run(Pose2::new(2.0, 2.0, 0.0), &fixed_goal(8.0, 8.0)).unwrap();
    assert!(
        matches!(record.outcome, Outcome::NoPath { t, .. } if t == 0.0),
        "{:?}",
        record.outcome
    );
    assert_eq!(record.trajectory.len(), 1);
    assert_eq!(record.failed_plans, 1);
    assert_eq!(record.planning_time.calls, 1);
    assert_eq!(record.final_planned_length(), 0.0);
}

#[test]
fn goal_at_the_start_is_reached_at_once() {
    let mut nav = Navigator::new(empty_world(10.0, 10.0), robot(), FailingPlanner).unwrap();
    let record = nav.run(Pose2::new(2.0, 2.0, 0.0), &fixed_goal(2.2, 2.0)).unwrap();
    assert_eq!(record.outcome, Outcome::Reached { t: 0.0 });
    assert_eq!(record.planning_time.calls, 0);
}

#[test]
fn bad_starts_and_goals_are_errors() {
    let world = empty_world(10.0, 10.0).with_obstacle(disc(1.0, (5.0, 5.0), (5.0, 5.0), 0.0));
    let mut nav = Navigator::new(world, robot(), DetourPlanner::new()).unwrap();
    let goal = fixed_goal(8.0, 8.0);
    assert!(matches!(
        nav.run(Pose2::new(f64::NAN, 1.0, 0.0), &goal),
        Err(NavError::Param(ParamError {
            name: "start.x",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        nav.run(Pose2::new(-1.0, 1.0, 0.0), &goal),
        Err(NavError::Plan(PlanError::StartOutsideMap { .. }))
    ));
    assert!(matches!(
        nav.run(Pose2::new(5.5, 5.0, 0.0), &goal),
        Err(NavError::Plan(PlanError::StartInCollision { .. }))
    ));
    assert!(matches!(
        nav.run(Pose2::new(1.0, 1.0, 0.0), &fixed_goal(12.0, 1.0)),
        Err(NavError::Plan(PlanError::GoalOutsideMap { .. }))
    ));
    let slow = ddmr_kinematics::DiffDrive::default()
        .with_max_wheel_speed(10.0)
        .unwrap();
    assert!(matches!(
        Navigator::new(empty_world(10.0, 10.0), slow, DetourPlanner::new()),
        Err(NavError::Param(ParamError {
            name: "nominal_speed",
            ..
        }))
    ));
}

#[test]
fn observer_sees_every_event() {
    let world = empty_world(20.0, 10.0).with_obstacle(disc(1.0, (10.0, 9.0), (10.0, 5.0), 1.0));
    let mut nav = Navigator::new(world, robot(), DetourPlanner::new())
        .unwrap()
        .with_config(cv_config(true))
        .unwrap();
    let (mut planned, mut steps, mut finished) = (0, 0, 0);
    let mut observer = |e: &Event<'_>| match e {
        Event::Planned(_) => planned += 1,
        Event::Step(_) => steps += 1,
        Event::Finished(_) => finished += 1,
        _ => {}
    };
    let record = nav
        .run_observed(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0), &mut observer)
        .unwrap();
    assert_eq!(planned, record.plans.len());
    assert_eq!(steps, record.trajectory.len());
    assert_eq!(finished, 1);
}

#[test]
fn pure_pursuit_follows_the_plans_too() {
    let world = empty_world(20.0, 10.0).with_obstacle(disc(1.0, (10.0, 9.0), (10.0, 5.0), 1.0));
    let nav = Navigator::new(world, robot(), DetourPlanner::new())
        .unwrap()
        .with_config(cv_config(true))
        .unwrap();
    let mut nav = nav.with_follower(PurePursuit::new(0.5, robot()).unwrap());
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    assert!(record.outcome.is_reached(), "{:?}", record.outcome);
    assert_eq!(record.follower, "pure-pursuit");
}

#[test]
fn record_lengths_and_times() {
    // Straight 16 m run in an empty world: traveled length = chord sum, the
    // final plan is the 16 m line, time about 16 s less the tolerance.
    let mut nav = Navigator::new(empty_world(20.0, 10.0), robot(), DetourPlanner::new()).unwrap();
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    assert!(record.outcome.is_reached());
    let chords: f64 = record
        .trajectory
        .windows(2)
        .map(|w| w[0].pose.distance(&w[1].pose))
        .sum();
    assert_abs_diff_eq!(record.traveled_length, chords, epsilon = 1e-9);
    assert!(record.traveled_length > 15.5 - 1e-9 && record.traveled_length < 15.6);
    // Replanned every 10 s: the last plan starts about 10 m along.
    assert_eq!(record.replans(), 1);
    assert!(matches!(record.plans[1].reason, ReplanReason::Period));
    assert_abs_diff_eq!(
        record.final_planned_length(),
        18.0 - record.plans[1].start.x,
        epsilon = 1e-9
    );
    let t = record.time_to_goal().unwrap();
    assert!(t > 15.5 && t < 15.8, "{t}");
    // The planner was asked for half the goal tolerance.
    let tracked = TrackedPath::new(record.plans[0].plan.path.clone(), 1.0).unwrap();
    assert!((tracked.end() - Point::new(18.0, 5.0)).norm() <= 0.25);
}

#[test]
fn any_pid_control_controller_can_follow() {
    // Kanayama's feedforward tracker through the same replanning scenario.
    let world = empty_world(20.0, 10.0).with_obstacle(disc(1.0, (10.0, 9.0), (10.0, 5.0), 1.0));
    let kanayama = ddmr_pid_control::Kanayama::new(ddmr_pid_control::KanayamaGains::default())
        .unwrap()
        .with_drive(robot());
    let nav = Navigator::new(world, robot(), DetourPlanner::new())
        .unwrap()
        .with_config(cv_config(true))
        .unwrap();
    let mut nav = nav.with_follower(ddmr_navigation::ReferenceFollower::new(kanayama));
    let record = nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    assert!(record.outcome.is_reached(), "{:?}", record.outcome);
    assert!(record.replans() >= 1);
    assert!(record.min_gap() > 0.0);
}

/// Records the footprint of every world it plans in, and drives straight.
#[derive(Default)]
struct FootprintRecorder {
    seen: Vec<ddmr_occupancy_grid::Footprint>,
}

impl ddmr_occupancy_grid::Planner for FootprintRecorder {
    fn plan(&mut self, request: &ddmr_occupancy_grid::PlanRequest<'_>) -> Result<ddmr_occupancy_grid::Plan, PlanError> {
        self.seen.push(request.world.footprint().clone());
        strategies::BlindPlanner.plan(request)
    }
}

#[test]
fn the_safety_margin_pads_a_footprint_instead_of_replacing_it_by_a_disc() {
    use ddmr_occupancy_grid::Footprint;
    let rect = Footprint::rectangle(0.8, 0.4).unwrap();
    let world = empty_world(20.0, 10.0).with_footprint(rect.clone());
    let nav = Navigator::new(world.clone(), robot(), FootprintRecorder::default()).unwrap();
    let margin = NavConfig::default().safety_margin();
    assert_eq!(nav.planning_world().footprint(), &rect.padded(margin).unwrap());
    let nav = nav
        .with_config(NavConfig::default().with_safety_margin(0.1).unwrap())
        .unwrap();
    assert_eq!(nav.planning_world().footprint(), &rect.padded(0.1).unwrap());
    // Under a prediction the planner gets the static worlds: padded first.
    let mut nav = nav
        .with_config(cv_config(false).with_safety_margin(0.1).unwrap())
        .unwrap();
    nav.run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(18.0, 5.0)).unwrap();
    let seen = &nav.planner().seen;
    assert!(!seen.is_empty());
    assert_eq!(seen[0], rect.padded(0.1).unwrap());
    assert!(
        seen.iter().all(|f| *f == rect.padded(0.1).unwrap() || *f == rect),
        "{seen:?}"
    );
    // A disc robot's planning radius is its radius plus the margin.
    let disc_nav = Navigator::new(empty_world(20.0, 10.0), robot(), FootprintRecorder::default()).unwrap();
    assert_eq!(disc_nav.planning_world().robot_radius(), 0.2 + margin);
    assert!(disc_nav.planning_world().footprint().is_disc());
}
