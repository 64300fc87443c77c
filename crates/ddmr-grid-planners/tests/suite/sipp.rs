//! SIPP: a closed-form wait in a corridor, earliest arrival against a
//! brute-force time-expanded search, an independent dense collision check
//! of its timed paths, typed errors for bad inputs, a start between
//! lattice centres (a replan mid-move), and how long the goal must stay
//! safe after the arrival.

use std::f64::consts::{FRAC_PI_4, SQRT_2};

use ddmr_grid_planners::{GridAStar, GridSearchConfig, Sipp, SippConfig};
use ddmr_occupancy_grid::{
    MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, Path, PlanError, PlanRequest, Planner, Point, Pose2,
    World,
};
use proptest::prelude::*;

/// Whether the robot disc is free at its interpolated position every
/// `step` seconds along the timed path (and at every pose), by
/// [`World::is_free_at`].
fn densely_free(world: &World, path: &Path, step: f64) -> Result<(), String> {
    let (poses, times) = (path.poses(), path.times());
    for i in 0..poses.len() {
        let p = poses[i].position();
        if !world.is_free_at(p, times[i]) {
            return Err(format!("pose {i} at {p:?}, t = {}", times[i]));
        }
        if i + 1 == poses.len() {
            break;
        }
        let (a, b, ta, tb) = (p, poses[i + 1].position(), times[i], times[i + 1]);
        let n = ((tb - ta) / step).ceil().max(1.0) as usize;
        for k in 1..n {
            let u = k as f64 / n as f64;
            let (q, t) = (a + (b - a) * u, ta + (tb - ta) * u);
            if !world.is_free_at(q, t) {
                return Err(format!("segment {i} at {q:?}, t = {t}"));
            }
        }
    }
    Ok(())
}

/// Whether the path waits somewhere: two consecutive poses at the same
/// place and heading at increasing times.
fn waits(path: &Path) -> bool {
    path.poses()
        .windows(2)
        .zip(path.times().windows(2))
        .any(|(p, t)| p[0] == p[1] && t[1] > t[0])
}

/// A 10 m corridor, 1 m wide (y in [1, 2]) at 0.1 m cells, and a disc of
/// radius 0.3 m crossing it at x = 5.05 upwards at 0.5 m/s, at the row
/// y = 1.55 at t = 4 s: when a robot of radius 0.2 m driving along that row
/// at 1 m/s from x = 1.05 would be there.
fn corridor() -> World {
    let disc = ObstacleShape::disc(0.3).expect("valid radius");
    let crossing = MovingObstacle::new(disc, Point::new(5.05, -0.45), Point::new(5.05, 20.0), 0.5).expect("valid");
    walls().with_obstacle(crossing)
}

/// The corridor's walls alone: free for the robot's centre at y in
/// [1.2, 1.8] (walls below y = 1 and above y = 2, robot radius 0.2).
fn walls() -> World {
    let mut grid = OccupancyGrid::new(100, 31, 0.1, Point::origin()).expect("valid grid");
    grid.fill_rect(Point::new(0.0, 0.0), Point::new(10.0, 1.0), true)
        .expect("inside the map");
    grid.fill_rect(Point::new(0.0, 2.0), Point::new(10.0, 3.1), true)
        .expect("inside the map");
    World::new(grid, 0.2).expect("valid radius")
}

#[test]
fn sipp_waits_for_a_disc_crossing_the_corridor() {
    let world = corridor();
    let request =
        PlanRequest::new(&world, Pose2::new(1.05, 1.55, 0.0), Pose2::new(9.05, 1.55, 0.0)).with_goal_tolerance(0.01);
    // The map's own cells and a fine prediction step, for the closed form.
    let config = SippConfig::default()
        .with_cell_size(0.1)
        .and_then(|c| c.with_time_step(0.05))
        .expect("valid");
    let plan = Sipp::new(config).plan(&request).expect("waiting works");
    // Closed form: the robot (radius 0.2) must stay D = 0.5 m from the
    // disc's centre, which passes the row at t_c = 4 s at v_o = 0.5 m/s. At
    // u metres before the crossing the robot may be once the disc is
    // sqrt(D^2 - u^2) above the row, so it is at the crossing no earlier
    // than t_c + max over u of (sqrt(D^2 - u^2) / v_o + u / v) = t_c +
    // D sqrt(1 / v_o^2 + 1 / v^2), and at the goal 4 m later.
    let (d, v_o, v): (f64, f64, f64) = (0.5, 0.5, 1.0);
    let optimum = 4.0 + d * (1.0 / (v_o * v_o) + 1.0 / (v * v)).sqrt() + 4.0;
    // SIPP's cells cover the whole cell (0.071 m more reach, 0.16 s on that
    // bound), its moves enter the next cell at half a cell and its
    // prediction is conservative by about a time step (0.1 s for both).
    let arrival = plan.path.end_time();
    assert!(
        (optimum..optimum + 0.071 * 5f64.sqrt() + 0.1).contains(&arrival),
        "arrival {arrival}, closed form {optimum}"
    );
    assert!(waits(&plan.path), "{:?}", plan.path.poses());
    assert!(
        plan.path.length() < 8.0 + 1e-9,
        "straight along the row: {}",
        plan.path.length()
    );
    densely_free(&world, &plan.path, 0.002).expect("collision-free");
    // Grid A* times its paths by arc length: it never waits, and it arrives
    // no earlier (it goes round in the corridor, or fails).
    match GridAStar::new(GridSearchConfig::default()).plan(&request) {
        Ok(grid) => {
            assert!(!waits(&grid.path));
            assert!(
                grid.path.end_time() >= arrival - 1e-9,
                "{} < {arrival}",
                grid.path.end_time()
            );
        }
        Err(e) => assert!(matches!(e, PlanError::NoPathFound { .. }), "{e}"),
    }
}

/// The brute force's time step, seconds.
const DT: f64 = 0.01;

/// The earliest arrival at `goal_cell` (then safe until the horizon) by a
/// sweep over `(cell, heading bin, time step)` with waits, turns and moves
/// on a lattice of `k x k` map cells (free when all of them are free in
/// the inflated grid), timed at whole steps (each rounded up), a cell being
/// unsafe at a step when an obstacle is within `reach` of its centre.
fn brute_force(
    world: &World,
    k: usize,
    start: (usize, usize),
    goal_cell: (usize, usize),
    reach: f64,
    steps: usize,
) -> Option<f64> {
    let grid = world.inflated_grid();
    let (w, h, res) = (grid.width() / k, grid.height() / k, k as f64 * grid.resolution());
    let centre = |x: usize, y: usize| {
        Point::new(
            grid.origin().x + (x as f64 + 0.5) * res,
            grid.origin().y + (y as f64 + 0.5) * res,
        )
    };
    let free = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < w
            && (y as usize) < h
            && (0..k * k).all(|i| !grid.is_occupied_cell(x as usize * k + i % k, y as usize * k + i / k))
    };
    let cells = w * h;
    let mut safe = vec![true; cells * (steps + 1)];
    for y in 0..h {
        for x in 0..w {
            for k in 0..=steps {
                let t = k as f64 * DT;
                safe[k * cells + y * w + x] = world.obstacles().iter().all(|o| o.distance_at(centre(x, y), t) > reach);
            }
        }
    }
    let ok = |c: usize, k: usize| k <= steps && safe[k * cells + c];
    let dirs: [(i64, i64); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];
    let turn = (FRAC_PI_4 / DT - 1e-9).ceil() as usize;
    let axis = (res / DT - 1e-9).ceil() as usize;
    let diagonal = (SQRT_2 * res / DT - 1e-9).ceil() as usize;
    let mut reached = vec![false; cells * 8 * (steps + 1)];
    let at = |c: usize, hd: usize, k: usize| (k * cells + c) * 8 + hd;
    let s = start.1 * w + start.0;
    let statically = |(x, y): (usize, usize)| free(x as i64, y as i64);
    if !statically(start) || !statically(goal_cell) || !ok(s, 0) {
        return None;
    }
    reached[at(s, 0, 0)] = true;
    let g = goal_cell.1 * w + goal_cell.0;
    for k in 0..=steps {
        for c in 0..cells {
            for hd in 0..8 {
                if !reached[at(c, hd, k)] {
                    continue;
                }
                if c == g && (k..=steps).all(|j| ok(g, j)) {
                    return Some(k as f64 * DT);
                }
                let mut go = |c2: usize, h2: usize, k2: usize| {
                    if k2 <= steps {
                        reached[at(c2, h2, k2)] = true;
                    }
                };
                if ok(c, k + 1) {
                    go(c, hd, k + 1);
                }
                if (k..=k + turn).all(|j| ok(c, j)) {
                    go(c, (hd + 1) % 8, k + turn);
                    go(c, (hd + 7) % 8, k + turn);
                }
                let (x, y) = ((c % w) as i64, (c / w) as i64);
                let (dx, dy) = dirs[hd];
                let diag = dx != 0 && dy != 0;
                if !free(x + dx, y + dy) || (diag && !(free(x + dx, y) && free(x, y + dy))) {
                    continue;
                }
                let c2 = ((y + dy) as usize) * w + (x + dx) as usize;
                let len = if diag { diagonal } else { axis };
                let half = len / 2;
                if (k..=k + half).all(|j| ok(c, j)) && (k + half..=k + len).all(|j| ok(c2, j)) {
                    go(c2, hd, k + len);
                }
            }
        }
    }
    None
}

/// A 3 m x 3 m world at 0.25 m cells with a block and two discs on
/// straight tracks.
/// A straight track: from, to and speed.
type Track = ((f64, f64), (f64, f64), f64);

/// `fine` map cells per 0.25 m.
fn small_world(block: (f64, f64), tracks: [Track; 2], fine: usize) -> World {
    let n = 12 * fine;
    let mut grid = OccupancyGrid::new(n, n, 0.25 / fine as f64, Point::origin()).expect("valid grid");
    grid.fill_rect(
        Point::new(block.0, block.1),
        Point::new(block.0 + 0.5, block.1 + 0.75),
        true,
    )
    .expect("inside the map");
    let mut world = World::new(grid, 0.1).expect("valid radius");
    for (i, (a, b, v)) in tracks.into_iter().enumerate() {
        let policy = if i == 0 {
            MotionPolicy::PingPong
        } else {
            MotionPolicy::StopAtTarget
        };
        let disc = ObstacleShape::disc(0.25).expect("valid radius");
        let o = MovingObstacle::new(disc, Point::new(a.0, a.1), Point::new(b.0, b.1), v).expect("valid");
        world.add_obstacle(o.with_policy(policy));
    }
    world
}

fn point() -> impl Strategy<Value = (f64, f64)> {
    (0.0..3.0f64, 0.0..3.0f64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// SIPP is never later than the brute force, whose cells are unsafe
    /// from a reach grown by how far an obstacle moves in SIPP's time step
    /// and the brute force's (so every brute-force schedule is one SIPP
    /// allows), and its path is collision-free under a dense check: on the
    /// map's own 0.25 m cells, and on 0.25 m lattice cells of 2 x 2 map
    /// cells.
    #[test]
    fn sipp_is_no_later_than_a_time_expanded_brute_force(
        block in (1.0..1.5f64, 0.25..2.0f64),
        a in point(), b in point(), c in point(), d in point(),
        va in 0.2..0.8f64, vb in 0.2..0.8f64,
        fine in 1usize..=2,
    ) {
        let world = small_world(block, [(a, b, va), (c, d, vb)], fine);
        let (start, goal) = (Pose2::new(0.375, 0.375, 0.0), Pose2::new(2.625, 2.625, 0.0));
        prop_assume!(world.is_free_at(start.position(), 0.0));
        let horizon = 8.0;
        let config = SippConfig::default()
            .with_horizon(horizon)
            .and_then(|c| c.with_cell_size(0.25))
            .expect("valid");
        let request = PlanRequest::new(&world, start, goal).with_goal_tolerance(0.01);
        let reach = world.robot_radius() + 0.5 * SQRT_2 * 0.25;
        let grown = reach + 0.8 * (config.time_step() + DT) + 1e-6;
        let steps = (horizon / DT).round() as usize;
        let brute = brute_force(&world, fine, (1, 1), (10, 10), grown, steps);
        // The classic goal test (safe until the horizon, as the brute
        // force's), and the default one (safe for a while after the
        // arrival), which arrives no later.
        let classic = config.with_goal_hold(None).expect("valid");
        let mut arrivals = Vec::new();
        for config in [classic, config] {
            match Sipp::new(config).plan(&request) {
                Ok(plan) => {
                    let arrival = plan.path.end_time();
                    if let Some(t) = brute {
                        prop_assert!(arrival <= t + 1e-9, "SIPP {arrival} later than brute force {t}");
                    }
                    prop_assert!(densely_free(&world, &plan.path, 0.002).is_ok(), "{:?}", densely_free(&world, &plan.path, 0.002));
                    arrivals.push(arrival);
                }
                Err(e) => {
                    prop_assert!(brute.is_none(), "SIPP failed ({e}) where brute force arrives at {brute:?}");
                    arrivals.push(f64::INFINITY);
                }
            }
        }
        prop_assert!(arrivals[1] <= arrivals[0] + 1e-9, "{arrivals:?}");
    }
}

#[test]
fn bad_inputs_are_typed_errors() {
    let world = corridor();
    let start = Pose2::new(1.05, 1.55, 0.0);
    let goal = Pose2::new(9.05, 1.55, 0.0);
    let plan = |r: PlanRequest<'_>| Sipp::new(SippConfig::default()).plan(&r);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = plan(PlanRequest::new(&world, Pose2::new(bad, 1.55, 0.0), goal)).unwrap_err();
        assert!(e.to_string().contains("start.x"), "{e}");
        let e = plan(PlanRequest::new(&world, start, Pose2::new(9.05, bad, 0.0))).unwrap_err();
        assert!(e.to_string().contains("goal.y"), "{e}");
        let e = plan(PlanRequest::new(&world, start, goal).with_start_time(bad)).unwrap_err();
        assert!(e.to_string().contains("start_time"), "{e}");
    }
    let e = plan(PlanRequest::new(&world, start, goal).with_nominal_speed(0.0)).unwrap_err();
    assert!(e.to_string().contains("nominal_speed"), "{e}");
    let e = plan(PlanRequest::new(&world, Pose2::new(50.0, 1.5, 0.0), goal)).unwrap_err();
    assert!(matches!(e, PlanError::StartOutsideMap { .. }), "{e}");
    for (name, set) in [
        ("horizon", SippConfig::default().with_horizon(0.0)),
        ("horizon", SippConfig::default().with_horizon(f64::INFINITY)),
        ("time_step", SippConfig::default().with_time_step(-1.0)),
        ("max_turn_rate", SippConfig::default().with_max_turn_rate(f64::NAN)),
    ] {
        let e = set.unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    // A horizon of too many steps is refused when planning, by name.
    let config = SippConfig::default()
        .with_horizon(1e300)
        .and_then(|c| c.with_time_step(1e-3))
        .expect("each is valid alone");
    let e = Sipp::new(config)
        .plan(&PlanRequest::new(&world, start, goal))
        .unwrap_err();
    assert!(e.to_string().contains("time_step"), "{e}");
}

fn nasty() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(0.0),
        Just(5e-324),
        Just(f64::MAX),
        Just(1e154),
        0.0f64..10.0,
        prop::num::f64::ANY,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any numbers: a typed error or a path with finite poses and times.
    #[test]
    fn plans_are_refused_or_finite(
        sx in nasty(), sy in nasty(), gx in nasty(), gy in nasty(), theta in nasty(),
        tolerance in nasty(), t0 in nasty(), speed in nasty(), horizon in nasty(), step in nasty(),
    ) {
        let world = corridor();
        let config = SippConfig::default()
            .with_horizon(horizon)
            .and_then(|c| c.with_time_step(step.max(0.01)))
            .unwrap_or_default();
        let request = PlanRequest::new(&world, Pose2::new(sx, sy, theta), Pose2::new(gx, gy, 0.0))
            .with_goal_tolerance(tolerance)
            .with_start_time(t0)
            .with_nominal_speed(speed)
            .with_max_wall_time(std::time::Duration::from_secs(2));
        if let Ok(plan) = Sipp::new(config).plan(&request) {
            prop_assert!(plan.path.poses().iter().all(|p| p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()));
            prop_assert!(plan.path.times().windows(2).all(|t| t[0] <= t[1]));
        }
    }
}

#[test]
fn plans_are_deterministic() {
    let world = corridor();
    let request = PlanRequest::new(&world, Pose2::new(1.05, 1.55, 0.3), Pose2::new(9.0, 1.4, 0.0));
    let a = Sipp::new(SippConfig::default()).plan(&request).expect("a plan");
    let b = Sipp::new(SippConfig::default()).plan(&request).expect("a plan");
    assert_eq!(a.path, b.path);
    assert_eq!(a.stats.iterations, b.stats.iterations);
}

#[test]
fn a_start_between_centres_drives_on_to_the_next_centre() {
    let world = walls();
    // In the lattice cell [1.0, 1.2] x [1.4, 1.6] (centre (1.1, 1.5)),
    // ahead of its centre, heading along the corridor.
    let start = Pose2::new(1.15, 1.55, 0.0);
    let goal = Pose2::new(9.1, 1.5, 0.0);
    let request = PlanRequest::new(&world, start, goal).with_goal_tolerance(0.01);
    let plan = Sipp::new(SippConfig::default())
        .plan(&request)
        .expect("a free corridor");
    let poses = plan.path.poses();
    // Never behind the start: no drive back to the start cell's centre.
    assert!(poses.iter().all(|p| p.x >= start.x - 1e-9), "{poses:?}");
    // Closed form of the straight schedule: turn to face (1.3, 1.5), drive
    // there, turn back to the corridor's axis, drive 7.8 m to the goal
    // cell's centre (the goal), all at 1 m/s and 1 rad/s. SIPP arrives no
    // later (it is optimal on its lattice, this schedule is one of it) and
    // no earlier than the straight-line distance allows.
    let first = libm::atan2(-0.05, 0.15);
    let straight = first.abs() + libm::hypot(0.15, 0.05) + first.abs() + 7.8;
    let arrival = plan.path.end_time();
    let bound = (goal.position() - start.position()).norm();
    assert!(
        arrival <= straight + 1e-9,
        "arrival {arrival} after the schedule's {straight}"
    );
    assert!(
        arrival >= bound - 1e-9,
        "arrival {arrival} before the distance allows ({bound})"
    );
    // The old stub (turn 135 degrees to the centre behind, drive there,
    // turn back) alone takes 2 * 3 pi / 4 s: the start is now that much
    // sooner at least, less the schedule's two small turns.
    let stub = 2.0 * 0.75 * std::f64::consts::PI + libm::hypot(0.05, 0.05) + 0.2 + 7.8;
    assert!(arrival + 4.0 < stub, "arrival {arrival}, with the stub {stub}");
}

/// The corridor with a disc of radius 0.3 m that drives along it from
/// x = 11 (beyond the map's end) at 0.2 m/s and stops on the goal
/// (7.1, 1.5) at t = 19.5 s.
fn parked_on_the_goal() -> World {
    let disc = ObstacleShape::disc(0.3).expect("valid radius");
    let o = MovingObstacle::new(disc, Point::new(11.0, 1.5), Point::new(7.1, 1.5), 0.2).expect("valid");
    walls().with_obstacle(o)
}

#[test]
fn the_goal_needs_to_stay_safe_only_for_the_hold_after_the_arrival() {
    let world = parked_on_the_goal();
    let (start, goal) = (Pose2::new(1.1, 1.5, 0.0), Pose2::new(7.1, 1.5, 0.0));
    let request = PlanRequest::new(&world, start, goal).with_goal_tolerance(0.01);
    // The disc reaches within 0.2 + 0.3 + half a cell diagonal of the goal
    // cell's centre at 11 - 7.1 - 0.64 = 3.26 m travelled, t = 16.3 s:
    // after a 6 s drive and a 3 s hold. Classic SIPP (safe until the
    // horizon and after) finds no path, since the disc parks there for ever.
    let hold = SippConfig::default().with_horizon(30.0).expect("valid");
    let classic = hold.with_goal_hold(None).expect("valid");
    let e = Sipp::new(classic).plan(&request).unwrap_err();
    assert!(matches!(e, PlanError::NoPathFound { .. }), "{e}");
    let plan = match Sipp::new(hold).plan(&request) {
        Ok(plan) => plan,
        Err(e) => panic!("safe for 3 s after the arrival: {e}"),
    };
    let arrival = plan.path.end_time();
    assert!((arrival - 6.0).abs() < 1e-9, "a straight 6 m drive: {arrival}");
    // And the goal stays clear for the robot for the hold and beyond.
    for k in 0..=60 {
        let t = arrival + 0.05 * f64::from(k);
        assert!(world.is_free_at(goal.position(), t), "goal taken at {t}");
    }
    // A hold longer than the goal stays safe leaves no path either.
    let long = SippConfig::default().with_goal_hold(Some(20.0)).expect("valid");
    assert!(Sipp::new(long).plan(&request).is_err());
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = SippConfig::default().with_goal_hold(Some(bad)).unwrap_err();
        assert!(e.to_string().contains("goal_hold"), "{e}");
    }
}
