//! The wait primitive: a closed-form corridor a door closes for a while
//! (with waits the plan waits and arrives when the door allows, without it
//! cannot do better than a detour), an independent dense check of the timed
//! paths, waits off reproducing the planner's paths bit for bit, the
//! smoother keeping the waits, bad settings and the wall-time limit.

use std::time::Duration;

use ddmr_hybrid_astar::{HybridAStar, HybridAStarConfig, HybridAStarError, SmootherConfig};
use ddmr_occupancy_grid::{
    Direction, Footprint, Interpolation, Keyframe, MovingObstacle, ObstacleShape, OccupancyGrid, Path, PlanError,
    PlanRequest, Planner, Point, Pose2, StopReason, Track, TrackEnd, World,
};

/// Worlds with moving obstacles (linear crossings, a keyframe track, a
/// growing disc) and requests through them: the waits-off fingerprints.
fn fingerprint_cases() -> Vec<(World, Pose2, Pose2, bool)> {
    let mut out = Vec::new();
    for (k, smooth) in [(0u32, false), (1, true), (2, false)] {
        let mut g = OccupancyGrid::new(200, 200, 0.1, Point::origin()).expect("valid grid");
        let kf = f64::from(k);
        g.fill_rect(Point::new(6.0, 3.0 + kf), Point::new(7.0, 12.0), true)
            .expect("in the map");
        g.fill_rect(Point::new(12.0, 8.0), Point::new(13.0, 17.0 - kf), true)
            .expect("in the map");
        let crossing = MovingObstacle::new(
            ObstacleShape::disc(0.6).expect("valid"),
            Point::new(9.5, 1.0),
            Point::new(9.5, 19.0),
            0.8 + 0.2 * kf,
        )
        .expect("valid");
        let track = Track::new(
            vec![
                Keyframe::new(0.0, 16.0, 2.0),
                Keyframe::new(6.0, 15.0, 10.0),
                Keyframe::new(14.0, 3.0, 16.0),
            ],
            Interpolation::Linear,
            TrackEnd::Stop,
        )
        .expect("valid track");
        let follower = MovingObstacle::with_motion(ObstacleShape::disc(0.5).expect("valid"), track);
        let grower = MovingObstacle::fixed(ObstacleShape::disc(0.3).expect("valid"), Point::new(15.5, 5.0))
            .expect("valid")
            .with_growth(0.05, 2.0)
            .expect("valid");
        let world = World::new(g, 0.3)
            .expect("valid")
            .with_obstacle(crossing)
            .with_obstacle(follower)
            .with_obstacle(grower);
        out.push((
            world,
            Pose2::new(2.0, 2.0 + 2.0 * kf, 0.3),
            Pose2::new(18.0, 17.0 - kf, 1.2),
            smooth,
        ));
    }
    out
}

/// FNV-1a over the bits of every pose, time and gear of a path.
fn fingerprint(path: &Path) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for (p, t) in path.poses().iter().zip(path.times()) {
        eat(p.x.to_bits());
        eat(p.y.to_bits());
        eat(p.theta.to_bits());
        eat(t.to_bits());
    }
    for d in path.directions() {
        eat(u64::from(*d == Direction::Forward));
    }
    h
}

fn plan_case(
    config: HybridAStarConfig,
    world: &World,
    start: Pose2,
    goal: Pose2,
    smooth: bool,
) -> Result<Path, PlanError> {
    let config = if smooth {
        config.with_smoother(Some(SmootherConfig::default()))
    } else {
        config
    };
    let mut planner = HybridAStar::new(config);
    let request = PlanRequest::new(world, start, goal)
        .with_goal_tolerance(0.3)
        .with_goal_heading_tolerance(Some(0.3))
        .with_max_iterations(30_000);
    planner.plan(&request).map(|p| p.path)
}

/// The door: a 1.5 m disc filling a 2 m corridor at x = 15 until `DOOR_OPENS`,
/// then leaving upwards at `DOOR_SPEED`.
const DOOR_OPENS: f64 = 12.0;
const DOOR_SPEED: f64 = 10.0;
const DOOR_RADIUS: f64 = 1.5;
const ROBOT_RADIUS: f64 = 0.3;
const START_X: f64 = 2.0;
const GOAL_X: f64 = 28.0;
const DOOR_X: f64 = 15.0;
const GOAL_TOLERANCE: f64 = 0.05;

/// A 30 m x 6 m map whose free corridor is 2 m <= y <= 4 m, with the door.
fn corridor() -> World {
    let mut g = OccupancyGrid::new(300, 60, 0.1, Point::origin()).expect("valid grid");
    g.fill_rect(Point::new(0.0, 0.0), Point::new(30.0 - 1e-9, 1.95), true)
        .expect("in the map");
    g.fill_rect(Point::new(0.0, 4.05), Point::new(30.0 - 1e-9, 6.0 - 1e-9), true)
        .expect("in the map");
    let rise = 10.0;
    let track = Track::new(
        vec![
            Keyframe::new(0.0, DOOR_X, 3.0),
            Keyframe::new(DOOR_OPENS, DOOR_X, 3.0),
            Keyframe::new(DOOR_OPENS + rise / DOOR_SPEED, DOOR_X, 3.0 + rise),
        ],
        Interpolation::Linear,
        TrackEnd::Stop,
    )
    .expect("valid track");
    let door = MovingObstacle::with_motion(ObstacleShape::disc(DOOR_RADIUS).expect("valid"), track);
    World::new(g, ROBOT_RADIUS).expect("valid").with_obstacle(door)
}

fn corridor_request(world: &World) -> PlanRequest<'_> {
    PlanRequest::new(world, Pose2::new(START_X, 3.0, 0.0), Pose2::new(GOAL_X, 3.0, 0.0))
        .with_goal_tolerance(GOAL_TOLERANCE)
        .with_goal_heading_tolerance(Some(0.1))
        .with_max_iterations(100_000)
}

fn waiting(step: f64) -> HybridAStarConfig {
    HybridAStarConfig::default()
        .with_wait_step(Some(step))
        .and_then(|c| c.with_max_wait(10.0))
        .expect("valid wait settings")
}

/// The independent check: the robot disc, at the pose interpolated in time
/// every `dt` seconds along the timed path, is free (`World::is_free_at`).
fn dense_free(path: &Path, world: &World, dt: f64) -> Result<(), String> {
    let (poses, times) = (path.poses(), path.times());
    for i in 0..poses.len().saturating_sub(1) {
        let (a, b, ta, tb) = (poses[i], poses[i + 1], times[i], times[i + 1]);
        let mut t = ta;
        loop {
            let u = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
            let p = Point::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y));
            if !world.is_free_at(p, t) {
                return Err(format!("segment {i} at t {t}: ({}, {}) collides", p.x, p.y));
            }
            if t >= tb {
                break;
            }
            t = (t + dt).min(tb);
        }
    }
    Ok(())
}

/// Total time spent at one position (consecutive poses that do not move).
fn waited(path: &Path) -> f64 {
    let (poses, times) = (path.poses(), path.times());
    (1..poses.len())
        .filter(|&i| poses[i].distance(&poses[i - 1]) == 0.0)
        .map(|i| times[i] - times[i - 1])
        .sum()
}

/// The earliest arrival of a robot that drives the straight corridor at
/// 1 m/s and waits once: at `DOOR_OPENS` it must be `d` short of the door's
/// centre, with `d` such that it stays clear while the door leaves. The
/// distance between them `tau` seconds later is `sqrt((d - tau)^2 + (u
/// tau)^2)`, least `d u / sqrt(1 + u^2)`, which must reach `R + r`.
fn closed_form_arrival() -> f64 {
    let clear = DOOR_RADIUS + ROBOT_RADIUS;
    let u = DOOR_SPEED;
    let d = clear * (1.0 + u * u).sqrt() / u;
    // Driven by then: (DOOR_X - d) - START_X; the rest of the wait is the difference.
    let wait = DOOR_OPENS - (DOOR_X - d - START_X);
    (GOAL_X - GOAL_TOLERANCE - START_X) + wait
}

#[test]
fn the_robot_waits_for_the_door_and_arrives_when_it_allows() {
    let world = corridor();
    let request = corridor_request(&world);
    // Whatever the path: at the door's opening the robot is at least R + r
    // short of its centre, and then has the rest of the corridor to drive.
    let lower = DOOR_OPENS + (GOAL_X - GOAL_TOLERANCE) - (DOOR_X - DOOR_RADIUS - ROBOT_RADIUS);
    let closed = closed_form_arrival();
    assert!(lower <= closed);
    // The planner's check of a chord between two samples (a cell apart)
    // against an obstacle closing at (1 + u / v) m per metre driven keeps
    // half that chord's closing as a margin: about 0.55 m, so 0.55 s here.
    let margin = 0.5 * 0.1 * (1.0 + DOOR_SPEED);
    for step in [0.5, 0.1] {
        let plan = HybridAStar::new(waiting(step))
            .plan(&request)
            .expect("a plan with waits");
        let path = &plan.path;
        let arrival = path.end_time();
        assert!(
            arrival >= lower - 1e-9,
            "step {step}: arrival {arrival} below the bound {lower}"
        );
        assert!(
            arrival <= closed + step + margin + 0.05,
            "step {step}: arrival {arrival}, closed form {closed} (+ one wait step and the margin)"
        );
        let w = waited(path);
        assert!(w >= step - 1e-9, "step {step}: waited {w}");
        assert!(
            (w / step - (w / step).round()).abs() < 1e-6,
            "waits of whole steps: {w}"
        );
        // It drives the corridor straight, and the rest of the time it waits.
        assert!(path.length() < GOAL_X - START_X + 0.2, "length {}", path.length());
        assert!((arrival - path.length() - w).abs() < 1e-9);
        dense_free(path, &world, 0.002).expect("collision-free under the dense check");
    }
}

#[test]
fn without_waits_it_cannot_do_better_than_a_detour() {
    let world = corridor();
    let request = corridor_request(&world);
    let lower = DOOR_OPENS + (GOAL_X - GOAL_TOLERANCE) - (DOOR_X - DOOR_RADIUS - ROBOT_RADIUS);
    match HybridAStar::default().plan(&request) {
        // Times are arc length over the speed: only a longer way arrives late enough.
        Ok(plan) => {
            assert_eq!(waited(&plan.path), 0.0);
            assert!(plan.path.end_time() >= lower - 1e-9);
            assert!(plan.path.length() >= lower - 1e-9, "length {}", plan.path.length());
            dense_free(&plan.path, &world, 0.002).expect("collision-free");
        }
        Err(PlanError::NoPathFound { .. }) => {}
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn the_smoother_keeps_the_waits() {
    let world = corridor();
    let request = corridor_request(&world);
    let raw = HybridAStar::new(waiting(0.5)).plan(&request).expect("a plan");
    let smoothed = HybridAStar::new(waiting(0.5).with_smoother(Some(SmootherConfig::default())))
        .plan(&request)
        .expect("a plan");
    let path = &smoothed.path;
    assert!(waited(path) >= 0.5 - 1e-9);
    // The wait's pose and the time it ends are the search's.
    let wait_end = |p: &Path| {
        (1..p.poses().len())
            .rev()
            .find(|&i| p.poses()[i].distance(&p.poses()[i - 1]) == 0.0)
            .map(|i| (p.poses()[i], p.times()[i]))
    };
    assert_eq!(wait_end(path), wait_end(&raw.path));
    dense_free(path, &world, 0.002).expect("collision-free under the dense check");
}

#[test]
fn waits_off_reproduce_the_planner_bit_for_bit() {
    // Fingerprints of the paths the planner found before it could wait.
    let expected: [Option<u64>; 3] = EXPECTED_FINGERPRINTS;
    let offs = [
        HybridAStarConfig::default(),
        HybridAStarConfig::default().with_wait_step(None).expect("valid"),
        HybridAStarConfig::default().with_wait_step(Some(0.0)).expect("valid"),
        waiting(0.5).with_max_wait(0.0).expect("valid"),
        waiting(0.5).with_max_wait(0.4).expect("valid"),
    ];
    for ((world, start, goal, smooth), want) in fingerprint_cases().into_iter().zip(expected) {
        for config in &offs {
            let got = plan_case(config.clone(), &world, start, goal, smooth)
                .ok()
                .map(|p| fingerprint(&p));
            assert_eq!(got, want, "{config:?}");
        }
        // In a static world waiting is off whatever the settings.
        let still = World::new(world.grid().clone(), world.robot_radius()).expect("valid");
        let a = plan_case(HybridAStarConfig::default(), &still, start, goal, smooth).ok();
        let b = plan_case(waiting(0.5), &still, start, goal, smooth).ok();
        assert_eq!(a, b);
    }
}

#[test]
fn waiting_plans_on_the_fingerprint_worlds_are_collision_free() {
    for (world, start, goal, smooth) in fingerprint_cases() {
        if let Ok(path) = plan_case(waiting(0.5), &world, start, goal, smooth) {
            dense_free(&path, &world, 0.002).expect("collision-free under the dense check");
        }
    }
}

#[test]
fn bad_wait_settings_are_typed_errors() {
    let name = |r: Result<HybridAStarConfig, HybridAStarError>| match r {
        Err(HybridAStarError::Param(p)) => p.name,
        other => panic!("expected a parameter error, got {other:?}"),
    };
    for bad in [-0.5, f64::NAN, f64::INFINITY, 1e9] {
        assert_eq!(
            name(HybridAStarConfig::default().with_wait_step(Some(bad))),
            "wait_step"
        );
        assert_eq!(name(HybridAStarConfig::default().with_max_wait(bad)), "max_wait");
    }
    // More than 65535 waits: rejected when planning, naming max_wait.
    let world = corridor();
    let config = HybridAStarConfig::default()
        .with_wait_step(Some(1e-4))
        .and_then(|c| c.with_max_wait(100.0))
        .expect("each value is valid");
    match HybridAStar::new(config).plan(&corridor_request(&world)) {
        Err(PlanError::Param(p)) => assert_eq!(p.name, "max_wait"),
        other => panic!("expected a max_wait error, got {other:?}"),
    }
}

#[test]
fn the_wall_time_limit_stops_a_waiting_search() {
    let world = corridor();
    let request = corridor_request(&world).with_max_wall_time(Duration::ZERO);
    match HybridAStar::new(waiting(0.5)).plan(&request) {
        Err(PlanError::NoPathFound { reason, .. }) => assert_eq!(reason, StopReason::TimeLimit),
        other => panic!("expected the time limit, got {other:?}"),
    }
}

/// `fingerprint` of `plan_case` with the default settings on each of
/// `fingerprint_cases`, as the planner gave before it could wait.
const EXPECTED_FINGERPRINTS: [Option<u64>; 3] = [
    Some(0x2555_a8f9_d8c8_906f),
    Some(0x3c87_17f7_96ea_d144),
    Some(0x7e24_a083_1843_370c),
];

#[test]
fn a_rectangular_robot_waits_too() {
    let door = corridor();
    let footprint = Footprint::rectangle(0.6, 0.4).expect("valid footprint");
    let mut world = World::from_footprint(door.grid().clone(), footprint);
    for o in door.obstacles() {
        world = world.with_obstacle(o.clone());
    }
    let plan = HybridAStar::new(waiting(0.5))
        .plan(&corridor_request(&world))
        .expect("a plan");
    let path = &plan.path;
    assert!(waited(path) >= 0.5 - 1e-9);
    // The footprint at the pose interpolated in time every 2 ms is free.
    let (poses, times) = (path.poses(), path.times());
    for i in 0..poses.len() - 1 {
        let (a, b, ta, tb) = (poses[i], poses[i + 1], times[i], times[i + 1]);
        let n = ((tb - ta) / 0.002).ceil().max(1.0);
        for k in 0..=n as u32 {
            let u = f64::from(k) / n;
            let theta = a.theta + u * ddmr_kinematics::angle_diff(b.theta, a.theta);
            let pose = Pose2::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), theta);
            let t = ta + u * (tb - ta);
            assert!(world.is_pose_free_at(pose, t), "segment {i} at t {t}: {pose:?}");
        }
    }
}
