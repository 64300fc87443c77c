use super::*;
use crate::{NavConfig, Navigator, Outcome, ReferenceFollower};
use ddmr_kinematics::Plant;
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{
    Goal, MovingObstacle, ObstacleShape, OccupancyGrid, Path, Plan, PlanError, PlanRequest, PlanStats, Planner, World,
};

fn straight(len: f64) -> TrackedPath {
    TrackedPath::new(
        Path::from_points(&[Point::new(1.0, 5.0), Point::new(1.0 + len, 5.0)], 0.0, 1.0).unwrap(),
        1.0,
    )
    .unwrap()
}

fn empty_world() -> World {
    World::new(OccupancyGrid::new(200, 100, 0.1, Point::origin()).unwrap(), 0.2).unwrap()
}

fn drive() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(40.0).unwrap()
}

fn small() -> MppiConfig {
    MppiConfig::default()
        .with_batch_size(64)
        .unwrap()
        .with_time_steps(20)
        .unwrap()
        .with_vx_max(1.0)
        .unwrap()
}

fn ctx<'a>(path: &'a TrackedPath, pose: &'a Pose2, map: &'a World, t: f64, twist: Twist) -> FollowContext<'a> {
    FollowContext {
        path,
        pose,
        twist,
        t,
        dt: 0.01,
        map,
        obstacles: &[],
        goal: path.end(),
    }
}

/// With zero noise every rollout is the nominal one, bit for bit (the
/// kernel's own single rollout), and the weighted mean is the nominal
/// sequence again.
#[test]
fn zero_noise_reproduces_the_nominal_rollout() {
    let cfg = small()
        .with_vx_std(0.0)
        .unwrap()
        .with_wz_std(0.0)
        .unwrap()
        .with_smoothing(false);
    let mut m = Mppi::new(cfg, drive()).unwrap();
    let steps = cfg.time_steps();
    // A nominal sequence within the bounds and acceleration limits.
    for k in 0..steps {
        m.uv[k] = (0.1 * (k + 1) as f64).min(0.8);
        m.uw[k] = 0.3 * libm::sin(0.2 * k as f64);
    }
    let (nv, nw) = (m.uv.clone(), m.uw.clone());
    let (path, map) = (straight(10.0), empty_world());
    let pose = Pose2::new(1.0, 5.0, 0.1);
    m.optimise(&ctx(&path, &pose, &map, 0.0, Twist::new(0.0, 0.0)), true);
    let mut nominal = RolloutStates::new(1, steps).unwrap();
    nominal.simulate(&drive(), &pose, cfg.model_dt(), &nv, &nw).unwrap();
    let batch = cfg.batch_size();
    let r = m.rollouts();
    for k in 0..steps {
        for i in 0..batch {
            let at = k * batch + i;
            assert_eq!(r.x()[at].to_bits(), nominal.x()[k].to_bits());
            assert_eq!(r.y()[at].to_bits(), nominal.y()[k].to_bits());
            assert_eq!(r.sin()[at].to_bits(), nominal.sin()[k].to_bits());
        }
        assert!((m.uv[k] - nv[k]).abs() < 1e-12 && (m.uw[k] - nw[k]).abs() < 1e-12);
    }
}

/// The same seed gives the same commands bit for bit, on another thread
/// and after a reset; another seed gives other commands.
#[test]
fn same_seed_same_commands_on_any_thread() {
    let run = |seed: u64| {
        let mut m = Mppi::new(small().with_seed(seed), drive()).unwrap();
        let (path, map) = (straight(10.0), empty_world());
        let mut pose = Pose2::new(1.0, 5.3, 0.2);
        let mut twist = Twist::new(0.0, 0.0);
        let mut out = Vec::new();
        for round in 0..2 {
            m.reset();
            for k in 0..60 {
                let t = f64::from(k) * 0.01;
                twist = m.command_with(&ctx(&path, &pose, &map, t, twist));
                pose = drive().step(&pose, &twist, 0.01);
                out.push((round, twist.v.to_bits(), twist.omega.to_bits()));
            }
            pose = Pose2::new(1.0, 5.3, 0.2);
            twist = Twist::new(0.0, 0.0);
        }
        out
    };
    let here = run(3);
    let there = std::thread::spawn(move || run(3)).join().unwrap();
    assert_eq!(here, there);
    // The second round after reset repeats the first.
    let (a, b) = here.split_at(60);
    assert!(a.iter().zip(b).all(|(x, y)| (x.1, x.2) == (y.1, y.2)));
    assert_ne!(here, run(4));
}

/// Driving along a straight plan from 0.4 m off the path, facing away from
/// it: the robot turns, joins it and drives on, within the speed bound
/// (at about 0.4 m/s of the 1 m/s bound over the 8 s, turn included, with
/// Nav2's control cost: the term penalises noise along the sequence). With
/// 64 rollouts the distance varies with the noise: every one of four seeds
/// drives at least 2 m, their mean at least 3 m.
#[test]
fn follows_a_straight_plan() {
    let mut xs = Vec::new();
    for seed in 0..4 {
        let mut m = Mppi::new(small().with_seed(seed), drive()).unwrap();
        let (path, map) = (straight(15.0), empty_world());
        let mut pose = Pose2::new(1.0, 5.4, 0.3);
        let mut twist = Twist::new(0.0, 0.0);
        m.reset();
        for k in 0..800 {
            let t = f64::from(k) * 0.01;
            twist = drive().saturate_twist(m.command_with(&ctx(&path, &pose, &map, t, twist)));
            assert!(twist.v <= 1.0 + 1e-12 && twist.omega.abs() <= 1.9 + 1e-12);
            pose = drive().step(&pose, &twist, 0.01);
        }
        assert!(pose.x > 3.0, "{seed}: {pose:?}");
        assert!(
            (pose.y - 5.0).abs() < 0.05 && pose.theta.abs() < 0.2,
            "{seed}: {pose:?}"
        );
        assert!(m.cycles() >= 159, "{}", m.cycles());
        xs.push(pose.x);
    }
    assert!(xs.iter().sum::<f64>() / 4.0 > 4.0, "{xs:?}");
}

/// A planner that draws the straight segment and checks nothing.
struct Blind;
impl Planner for Blind {
    fn plan(&mut self, r: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let path = Path::from_points(&[r.start_point(), r.goal_point()], r.start_time, r.nominal_speed)?;
        Ok(Plan::new(path, PlanStats::new()))
    }
}

/// A disc crosses the robot's line: behind a plan that ignores it, with no
/// replanning and no safety layer, the PID follower drives into it and
/// MPPI, which sees it at each rollout state's time, gets past.
#[test]
fn a_crossing_obstacle_is_avoided_where_the_pid_follower_collides() {
    let disc = MovingObstacle::new(
        ObstacleShape::disc(0.5).unwrap(),
        Point::new(8.0, 0.5),
        Point::new(8.0, 9.5),
        0.8,
    )
    .unwrap();
    let world = empty_world().with_obstacle(disc);
    let config = NavConfig::default()
        .with_replanning(false)
        .with_safety_layer(false)
        .with_time_limit(40.0)
        .unwrap();
    let goal = Goal::fixed(Point::new(18.0, 5.0), 0.5).unwrap();
    let start = Pose2::new(2.0, 5.0, 0.0);
    let pid = ReferenceFollower::paper(drive()).unwrap();
    let mut nav = Navigator::with_parts(world.clone(), drive(), Blind, pid, config).unwrap();
    let record = nav.run(start, &goal).unwrap();
    assert!(
        matches!(record.outcome, Outcome::Collided { .. }),
        "{:?}",
        record.outcome
    );
    // A quarter of the default batch: enough rollouts to find the gap, and
    // a quarter of the cost in the unoptimised test build.
    let mppi = Mppi::new(
        MppiConfig::default()
            .with_vx_max(1.2)
            .unwrap()
            .with_batch_size(250)
            .unwrap(),
        drive(),
    )
    .unwrap();
    let mut nav = Navigator::with_parts(world, drive(), Blind, mppi, config).unwrap();
    let record = nav.run(start, &goal).unwrap();
    assert!(record.outcome.is_reached(), "{:?}", record.outcome);
    assert!(record.min_gap() > 0.0);
}

#[test]
fn every_value_is_validated() {
    let c = MppiConfig::default();
    let name = |r: Result<MppiConfig, NavError>| match r {
        Err(NavError::Param(ParamError { name, .. })) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(c.with_batch_size(0)), "batch_size");
    assert_eq!(name(c.with_time_steps(0)), "time_steps");
    assert_eq!(name(c.with_time_steps(MAX_TIME_STEPS + 1)), "time_steps");
    assert_eq!(name(c.with_iteration_count(0)), "iteration_count");
    assert_eq!(name(c.with_trajectory_point_step(0)), "trajectory_point_step");
    assert_eq!(name(c.with_vx_std(-0.1)), "vx_std");
    assert_eq!(name(c.with_wz_std(f64::NAN)), "wz_std");
    assert_eq!(name(c.with_model_dt(0.0)), "model_dt");
    assert_eq!(name(c.with_control_period(f64::INFINITY)), "control_period");
    assert_eq!(name(c.with_temperature(0.0)), "temperature");
    assert_eq!(name(c.with_gamma(-1.0)), "gamma");
    assert_eq!(name(c.with_vx_max(f64::NAN)), "vx_max");
    assert_eq!(name(c.with_vx_min(0.1)), "vx_min");
    assert_eq!(name(c.with_wz_max(-1.0)), "wz_max");
    assert_eq!(name(c.with_ax_max(0.0)), "ax_max");
    assert_eq!(name(c.with_ax_brake(f64::NAN)), "ax_brake");
    assert_eq!(name(c.with_az_max(-3.0)), "az_max");
    assert_eq!(name(c.with_offset_from_furthest(-1.0)), "offset_from_furthest");
    assert_eq!(name(c.with_max_angle_to_furthest(f64::NAN)), "max_angle_to_furthest");
    assert_eq!(name(c.with_threshold_to_consider(-1.0)), "threshold_to_consider");
    assert_eq!(
        name(c.with_collision_margin_distance(f64::NAN)),
        "collision_margin_distance"
    );
    assert_eq!(name(c.with_moving_obstacle_margin(-0.5)), "moving_obstacle_margin");
    for (n, r) in [
        ("constraint_weight", c.with_constraint_weight(f64::NAN)),
        ("collision_cost", c.with_collision_cost(-1.0)),
        ("critical_weight", c.with_critical_weight(-1.0)),
        ("cost_weight", c.with_cost_weight(f64::INFINITY)),
        ("moving_obstacle_weight", c.with_moving_obstacle_weight(-1.0)),
        ("path_follow_weight", c.with_path_follow_weight(-1.0)),
        ("path_align_weight", c.with_path_align_weight(-1.0)),
        ("path_angle_weight", c.with_path_angle_weight(-1.0)),
        ("goal_weight", c.with_goal_weight(-1.0)),
        ("goal_angle_weight", c.with_goal_angle_weight(-1.0)),
        ("prefer_forward_weight", c.with_prefer_forward_weight(-1.0)),
        ("twirling_weight", c.with_twirling_weight(f64::NAN)),
    ] {
        assert_eq!(name(r), n);
    }
    // Spanning checks: batch x steps capped (no allocation first), the
    // control period within the horizon.
    let huge = c.with_batch_size(usize::MAX).unwrap();
    assert!(matches!(
        Mppi::new(huge, drive()),
        Err(NavError::Param(ParamError {
            name: "batch_size",
            expected: Expected::AtMost { .. },
            ..
        }))
    ));
    let over = c.with_batch_size(MAX_MPPI_STATES / 56 + 1).unwrap();
    assert!(Mppi::new(over, drive()).is_err());
    let long = c.with_control_period(10.0).unwrap();
    assert!(matches!(
        Mppi::new(long, drive()),
        Err(NavError::Param(ParamError {
            name: "control_period",
            ..
        }))
    ));
    assert!(Mppi::new(c, drive()).is_ok());
}

/// While the plan waits the follower stops, and a shifted sequence keeps
/// its tail.
#[test]
fn waits_and_shifts() {
    let mut m = Mppi::new(small(), drive()).unwrap();
    let pose = Pose2::new(1.0, 5.0, 0.0);
    let poses = vec![pose, pose, Pose2::new(3.0, 5.0, 0.0)];
    let dirs = vec![ddmr_kinematics::Direction::Forward; 2];
    let path = TrackedPath::new(Path::new(poses, dirs, vec![0.0, 2.0, 4.0]).unwrap(), 1.0).unwrap();
    assert!(path.is_waiting(0.5) && !path.is_waiting(3.0));
    let map = empty_world();
    let tw = m.command_with(&ctx(&path, &pose, &map, 0.5, Twist::new(0.3, 0.1)));
    assert_eq!((tw.v, tw.omega), (0.0, 0.0));
    for k in 0..m.uv.len() {
        m.uv[k] = k as f64;
    }
    m.shift(3);
    let n = m.uv.len();
    assert_eq!(m.uv[0], 3.0);
    assert_eq!(m.uv[n - 4], (n - 1) as f64);
    assert_eq!(m.uv[n - 1], (n - 1) as f64);
    assert_eq!(m.history.0, [0.0, 0.0, 1.0, 2.0]);
}

/// A timed plan: 0.25 m/s from (1, 5) to (3, 5) in 8 s, a wait there
/// until 12 s, then on to (5, 5) by 20 s.
fn waiting_plan() -> TrackedPath {
    let at = |x: f64| Pose2::new(x, 5.0, 0.0);
    let poses = vec![at(1.0), at(3.0), at(3.0), at(5.0)];
    let dirs = vec![ddmr_kinematics::Direction::Forward; 3];
    TrackedPath::new(Path::new(poses, dirs, vec![0.0, 8.0, 12.0, 20.0]).unwrap(), 0.25).unwrap()
}

/// MPPI, faster than a timed plan, reaches the place of the plan's wait
/// before the wait begins and stays there until it ends (without the
/// wait's limit on its aim it drives on past it until the wait begins),
/// then goes on.
#[test]
fn drives_no_further_than_a_wait_before_it_ends() {
    let path = waiting_plan();
    assert_eq!(path.next_wait_arc(0.0, 0.0, WAIT_SLACK), Some(2.0));
    let map = empty_world();
    for seed in 0..3 {
        let mut m = Mppi::new(small().with_seed(seed), drive()).unwrap();
        let mut pose = Pose2::new(1.0, 5.0, 0.0);
        let mut twist = Twist::new(0.0, 0.0);
        let mut furthest: f64 = 0.0;
        for k in 0..1600 {
            let t = f64::from(k) * 0.01;
            twist = drive().saturate_twist(m.command_with(&ctx(&path, &pose, &map, t, twist)));
            pose = drive().step(&pose, &twist, 0.01);
            if t < 12.0 {
                furthest = furthest.max(pose.x);
            }
            if (8.0..12.0).contains(&t) {
                assert!((pose.x - 3.0).abs() < WAIT_SLACK, "{seed}: at {t} s {pose:?}");
            }
        }
        assert!(furthest < 3.0 + WAIT_SLACK, "{seed}: {furthest}");
        // After the wait it goes on.
        assert!(pose.x > 3.8, "{seed}: {pose:?}");
    }
}
