//! Plans that wait: the follower's reference keeps the plan's own times,
//! holds the position during a wait, and the robot waits there.

use crate::strategies;

use ddmr_kinematics::{Direction, Pose2};
use ddmr_navigation::{Follower, NavConfig, Navigator, PurePursuit, TrackedPath, predicted_collision};
use ddmr_occupancy_grid::{Path, Plan, PlanError, PlanRequest, PlanStats, Planner, Point};
use strategies::{disc, empty_world, fixed_goal, robot};

/// From (2, 5) east to (7, 5) in 5 s, a wait there until 10 s, a turn in
/// place to north-east and back until 11 s, then to (12, 5) by 16 s (all at
/// 1 m/s while moving), from the request's start time.
struct Waiting;

fn waiting_path(t0: f64) -> Path {
    let e = Pose2::new(7.0, 5.0, 0.0);
    let poses = vec![
        Pose2::new(2.0, 5.0, 0.0),
        e,
        e,
        Pose2::new(7.0, 5.0, 0.5),
        e,
        Pose2::new(12.0, 5.0, 0.0),
    ];
    let times = [0.0, 5.0, 10.0, 10.5, 11.0, 16.0].map(|t| t0 + t).to_vec();
    Path::new(poses, vec![Direction::Forward; 5], times).unwrap()
}

impl Planner for Waiting {
    fn plan(&mut self, r: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        Ok(Plan::new(waiting_path(r.start_time), PlanStats::new()))
    }
}

#[test]
fn a_timed_path_is_detected_and_sampled_on_its_times() {
    let p = TrackedPath::new(waiting_path(0.0), 1.0).unwrap();
    assert!(p.is_timed());
    assert_eq!(p.end_time(), 16.0);
    assert_eq!(p.sample(2.5).pose.x, 4.5);
    assert_eq!(p.sample(2.5).v, 1.0);
    for t in [5.0, 7.5, 9.99, 10.2, 10.8] {
        assert!(p.is_waiting(t), "{t}");
        let r = p.sample(t);
        assert_eq!((r.pose.x, r.pose.y, r.v), (7.0, 5.0, 0.0), "{t}");
    }
    assert!((p.sample(10.25).pose.theta - 0.25).abs() < 1e-12);
    assert!((p.sample(10.25).omega - 1.0).abs() < 1e-12);
    assert!(!p.is_waiting(4.9) && !p.is_waiting(11.0));
    assert_eq!(p.sample(13.0).pose.x, 9.0);
    assert_eq!(p.arc_at_time(8.0), 5.0);
    assert_eq!(p.arc_at_time(13.0), 7.0);
    assert_eq!(p.time_at_arc(5.0), 5.0);
    assert_eq!(p.leave_time_at_arc(5.0), 11.0);
    assert_eq!(p.time_at_arc(7.0), 13.0);
    // A uniformly timed path keeps the nominal-speed reference.
    let uniform = Path::from_points(&[Point::new(0.0, 0.0), Point::new(5.0, 0.0)], 3.0, 1.0).unwrap();
    assert!(!TrackedPath::new(uniform, 1.0).unwrap().is_timed());
}

#[test]
fn the_predicted_collision_check_uses_the_plans_times() {
    let p = TrackedPath::new(waiting_path(0.0), 1.0).unwrap();
    // A disc (radius 0.3) resting 0.6 m north of the wait point, checked
    // with a robot radius of 0.35: in contact only near the wait point.
    let resting = disc(0.3, (7.0, 5.6), (7.0, 5.6), 1.0);
    let hit = predicted_collision(&p, 0.0, 0.0, 0.35, std::slice::from_ref(&resting), 20.0, 0.1).unwrap();
    // Contact within 0.65 m of (7, 5.6): from x = 6.75 (t = 4.75), the
    // first checked time (0.1 s apart) after that is 4.8.
    let at = hit.expect("the wait is next to the disc");
    assert!((4.75..4.85).contains(&at), "{at}");
    // From t = 6 on, within the wait, already in contact.
    let hit = predicted_collision(&p, 5.0, 6.0, 0.35, &[resting], 3.0, 0.1).unwrap();
    assert_eq!(hit, Some(6.0));
}

fn run_with<F: Follower>(follower: F) -> ddmr_navigation::NavigationRecord {
    let config = NavConfig::default()
        .with_replanning(false)
        .with_time_limit(30.0)
        .unwrap();
    Navigator::with_parts(empty_world(20.0, 10.0), robot(), Waiting, follower, config)
        .unwrap()
        .run(Pose2::new(2.0, 5.0, 0.0), &fixed_goal(12.0, 5.0))
        .unwrap()
}

/// The robot follows the reference at 1 m/s, trailing it by the stand-off
/// and the PID lag (~0.1 m), stops within the stop distance (0.1 m) of the
/// wait point and stays there until the wait ends at 11 s, then drives on:
/// x(t) = 2 + t up to 5 s, x = 7 until 11 s, x = 7 + (t - 11) after.
#[test]
fn the_reference_follower_waits_where_the_plan_waits() {
    let rec = run_with(ddmr_navigation::ReferenceFollower::paper(robot()).unwrap());
    assert!(rec.outcome.is_reached(), "{:?}", rec.outcome);
    let x_at = |t: f64| rec.trajectory.iter().find(|s| s.t >= t - 1e-9).unwrap().pose.x;
    for t in [2.0, 4.0] {
        assert!((x_at(t) - (2.0 + t)).abs() < 0.25, "t = {t}: x = {}", x_at(t));
    }
    for t in [6.0, 8.0, 10.0, 10.9] {
        assert!((x_at(t) - 7.0).abs() < 0.15, "t = {t}: x = {}", x_at(t));
    }
    let waiting: Vec<_> = rec.trajectory.iter().filter(|s| s.t > 6.5 && s.t < 10.9).collect();
    assert!(
        waiting.iter().all(|s| s.twist.v == 0.0),
        "the robot must stand still during the wait"
    );
    for t in [13.0, 15.0] {
        assert!((x_at(t) - (t - 4.0)).abs() < 0.3, "t = {t}: x = {}", x_at(t));
    }
    // Reached 0.5 m short of (12, 5), about 15.5 s.
    let t = rec.time_to_goal().unwrap();
    assert!((15.3..16.0).contains(&t), "{t}");
}

#[test]
fn pure_pursuit_stops_while_the_plan_waits() {
    let rec = run_with(PurePursuit::new(0.5, robot()).unwrap());
    assert!(rec.outcome.is_reached(), "{:?}", rec.outcome);
    let during: Vec<_> = rec.trajectory.iter().filter(|s| s.t > 5.01 && s.t < 10.99).collect();
    assert!(during.iter().all(|s| s.twist.v == 0.0 && s.twist.omega == 0.0));
    let x = during[0].pose.x;
    assert!((x - 7.0).abs() < 0.3, "{x}");
    assert!(rec.time_to_goal().unwrap() > 11.0);
}

/// On a plan on its own times, a reference behind the robot (here 1 m
/// behind, straight back) makes the follower turn on the spot toward it,
/// at `TURN_GAIN` times the heading error; on a uniformly timed plan the
/// paper's tracker drives as it always has.
#[test]
fn the_reference_follower_turns_on_the_spot_toward_a_reference_behind_on_a_timed_plan() {
    let mut follower = ddmr_navigation::ReferenceFollower::paper(robot()).unwrap();
    let timed = TrackedPath::new(waiting_path(0.0), 1.0).unwrap();
    let pose = Pose2::new(3.0, 5.0, 0.0);
    let twist = follower.command(&timed, &pose, 0.0, 0.01);
    assert_eq!(twist.v, 0.0);
    let expected =
        ddmr_navigation::ReferenceFollower::<ddmr_pid_control::TrackingController>::TURN_GAIN * std::f64::consts::PI;
    assert!((twist.omega.abs() - expected).abs() < 1e-9, "{twist:?}");
    // The reference at (2, 5) seen from (3, 6) lies at 225 degrees; facing
    // 0.1 rad short of it, the tracker drives.
    let ahead = Pose2::new(3.0, 6.0, 1.25 * std::f64::consts::PI - 0.1);
    assert!(follower.command(&timed, &ahead, 0.0, 0.01).v != 0.0);
    let uniform = Path::from_points(&[Point::new(2.0, 5.0), Point::new(12.0, 5.0)], 0.0, 1.0).unwrap();
    let uniform = TrackedPath::new(uniform, 1.0).unwrap();
    let mut follower = ddmr_navigation::ReferenceFollower::paper(robot()).unwrap();
    assert!(follower.command(&uniform, &pose, 0.0, 0.01).v != 0.0);
}
